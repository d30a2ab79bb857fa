#!/usr/bin/env python3
"""Runs the examples the docs show, so that what they show is what the tools do (issue 37).

A fenced block is run when the line before its opening fence is a marker:

    <!-- doc-test -->                    run it; compare the output it quotes
    <!-- doc-test mask="REGEX" ... -->   the same, each REGEX match replaced by '#' on both
                                         sides first (what varies between runs: seconds)

Shell blocks: a line starting with "$ " is a command and the lines after it, up to the next
command, the stdout it quotes ("..." stands for any lines, none included); a block without
"$ " lines is a list of commands whose output is not quoted. Every command must exit 0.
Python blocks (```python) run with the build tree's package and must exit 0.

C++ blocks (```cpp) are left to the --cpp-prefix run (the ctest doc_examples_cpp), which
builds each marked one against the package installed at PREFIX, as a consumer would
(find_package(grasp_planner)), and runs it; a marker with the word compile
(<!-- doc-test compile -->) builds it only (a fragment whose inputs the reader fills in). A
block is a fragment: its #include and using-namespace lines go to file scope, the rest into
a function that main() calls (an exception fails it). The names the docs leave to the reader
are defined first: V and F (the bundled mustard bottle's vertices, m, and faces), centroid
(its reference point, the origin), and use(), report() and execute(), which take anything.
It runs in a folder holding mesh.obj, the bottle in millimetres.

Everything runs in a scratch copy of the project's layout (symlinks to meshes/, hands/,
examples/, python/, the build tree as build/ and the shared meshes as ../shared), so paths
read as the docs write them and outputs land in the scratch folder. Unmarked blocks
(fragments, the hour-long experiments, cluster scripts) are not run; the summary counts both.

Usage: run_doc_examples.py --source SRC --build BUILD FILE.md...
"""
import argparse
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile

MARKER = re.compile(r'^<!-- doc-test(\s+compile)?((?:\s+mask="[^"]*")*)\s*-->\s*$')
MASK = re.compile(r'mask="([^"]*)"')


def blocks(path):
    """(line number, marker masks or None, language, lines, compile only) of every fenced block."""
    lines = path.read_text().splitlines()
    i = 0
    while i < len(lines):
        if lines[i].startswith("```"):
            marker = MARKER.match(lines[i - 1]) if i > 0 else None
            masks = MASK.findall(marker.group(2)) if marker else None
            compile_only = bool(marker and marker.group(1))
            lang, start, body = lines[i][3:].strip(), i + 1, []
            i += 1
            while i < len(lines) and not lines[i].startswith("```"):
                body.append(lines[i])
                i += 1
            yield start, masks, lang, body, compile_only
        i += 1


def expected_pattern(lines):
    """A regex for quoted output lines: '...' matches any lines, others themselves."""
    pattern = ""
    for line in lines:
        pattern += r"(?:[^\n]*\n)*?" if line.strip() == "..." else re.escape(line.rstrip()) + r"\n"
    return pattern


def masked(text, masks):
    lines = [line.rstrip() for line in text.splitlines()]
    for mask in masks:
        lines = [re.sub(mask, "#", line) for line in lines]
    return "\n".join(lines) + "\n" if lines else ""


def scratch(source, build):
    """A folder laid out as the project (cwd for the examples) with ../shared beside it."""
    root = pathlib.Path(tempfile.mkdtemp(prefix="doc-examples-"))
    main = root / "main"
    main.mkdir()
    for name in ("meshes", "hands", "examples", "python"):
        (main / name).symlink_to(source / name)
    (main / "build").symlink_to(build)
    (root / "shared").symlink_to((source / ".." / "shared").resolve())
    return main


CPP_PRELUDE = r"""// A docs example (%(where)s), as tests/docs/run_doc_examples.py wraps it.
#include <grasp_planner/geometry/mesh_loader.h>

#include <Eigen/Core>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

// The names the docs leave to the reader.
Eigen::MatrixX3d V;  // the bundled mustard bottle's vertices (m)
Eigen::MatrixX3i F;  // and faces
const Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
int sunk = 0;
template <class... T> void use(const T&...) { ++sunk; }
template <class... T> void report(const T&...) { ++sunk; }
template <class... T> void execute(const T&...) { ++sunk; }
"""

CPP_MAIN = r"""
int main(int argc, char** argv) {
  try {
    const grasp::geometry::LoadedMesh bottle = grasp::geometry::LoadMesh(argv[argc - 1]);
    V = bottle.mesh.V;
    F = bottle.mesh.F;
    Example();
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  std::cout << "ok (" << sunk << " results used)\n";
  return 0;
}
"""


def build_cpp(examples, prefix, source, failures):
    """Builds the C++ examples [(where, body, compile only)] against the package at prefix
    and runs those that are not compile only, in a folder with mesh.obj (the bottle in mm)."""
    with tempfile.TemporaryDirectory(prefix="doc-cpp-") as folder:
        build_cpp_in(pathlib.Path(folder), examples, prefix, source, failures)


def build_cpp_in(root, examples, prefix, source, failures):
    """build_cpp() in the folder root."""
    cmake = ["cmake_minimum_required(VERSION 3.22)", "project(doc_examples LANGUAGES CXX)",
             "set(CMAKE_CXX_STANDARD 17)", "find_package(grasp_planner REQUIRED)"]
    for k, (where, body, _) in enumerate(examples):
        top = [line for line in body if line.startswith("#include") or line.startswith("using namespace")]
        rest = [line for line in body if line not in top]
        code = CPP_PRELUDE % {"where": where} + "\n".join(top) + "\n\nvoid Example() {\n" + \
            "\n".join("  " + line for line in rest) + "\n}\n" + CPP_MAIN
        (root / ("example_%d.cc" % k)).write_text(code)
        cmake.append("add_executable(example_%d example_%d.cc)" % (k, k))
        cmake.append("target_link_libraries(example_%d PRIVATE grasp::planner grasp::io)" % k)
    (root / "CMakeLists.txt").write_text("\n".join(cmake) + "\n")
    for step in (["cmake", "-S", str(root), "-B", str(root / "build"), "-DCMAKE_BUILD_TYPE=Release",
                  "-DCMAKE_PREFIX_PATH=%s" % prefix],
                 ["cmake", "--build", str(root / "build"), "-j", str(os.cpu_count() or 2), "--", "-k"]):
        done = subprocess.run(step, capture_output=True, text=True)
        if done.returncode != 0:
            failures.append("C++ examples: `%s` failed:\n%s" % (" ".join(step), (done.stdout + done.stderr)[-3000:]))
            return
    bottle = source / "meshes" / "ycb_006_mustard_bottle.obj"
    with open(root / "mesh.obj", "w") as out:  # the bottle in millimetres, for LoadMesh("mesh.obj", mm)
        for line in bottle.read_text().splitlines():
            if line.startswith("v "):
                line = "v " + " ".join("%.17g" % (1000 * float(x)) for x in line.split()[1:4])
            out.write(line + "\n")
    for k, (where, _, compile_only) in enumerate(examples):
        if compile_only:
            continue
        done = subprocess.run([str(root / "build" / ("example_%d" % k)), str(bottle)], cwd=root,
                              capture_output=True, text=True)
        if done.returncode != 0:
            failures.append("%s: the C++ example exited %d: %s" % (where, done.returncode, done.stderr.strip()[-400:]))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--source", type=pathlib.Path, required=True)
    parser.add_argument("--build", type=pathlib.Path, required=True)
    parser.add_argument("--cpp-prefix", type=pathlib.Path,
                        help="build and run the C++ blocks (only) against the package installed here")
    parser.add_argument("files", nargs="+", type=pathlib.Path)
    args = parser.parse_args()
    source, build = args.source.resolve(), args.build.resolve()
    cwd = scratch(source, build)
    env = dict(os.environ, PATH=str(build / "apps") + os.pathsep + os.environ["PATH"],
               PYTHONPATH=str(build / "python"), OMP_NUM_THREADS=os.environ.get("OMP_NUM_THREADS", "2"))
    has_python = (build / "python" / "grasp_planner").is_dir()
    failures, ran, skipped, cpp = [], 0, 0, []

    def run(where, command, expected=None, masks=()):
        done = subprocess.run(["bash", "-c", command], cwd=cwd, env=env, capture_output=True, text=True)
        if done.returncode != 0:
            failures.append("%s: `%s` exited %d: %s" % (where, command, done.returncode, done.stderr.strip()[-400:]))
        elif expected and not re.fullmatch(expected_pattern(masked("\n".join(expected), masks).splitlines()),
                                          masked(done.stdout, masks)):
            failures.append("%s: `%s` printed what the doc does not quote:\n--- quoted\n%s\n--- printed\n%s" % (
                where, command, "\n".join(expected), done.stdout))

    for path in args.files:
        for start, masks, lang, body, compile_only in blocks(path.resolve()):
            if masks is None:
                skipped += 1
                continue
            where = "%s:%d" % (path, start)
            if (lang == "cpp") != bool(args.cpp_prefix):
                continue  # the other run's
            ran += 1
            if lang == "cpp":
                cpp.append((where, body, compile_only))
            elif lang == "python":
                if not has_python:
                    print("%s: skipped (no Python package in %s)" % (where, build))
                    continue
                script = cwd / ("example_%d.py" % ran)
                script.write_text("\n".join(body) + "\n")
                run(where, "%s %s" % (sys.executable, script))  # the interpreter with numpy and the build
            elif any(line.startswith("$ ") for line in body):
                command, quoted = None, []
                for line in body + ["$ "]:
                    if line.startswith("$ "):
                        if command:
                            run(where, command, quoted, masks)
                        command, quoted = line[2:].strip(), []
                    else:
                        quoted.append(line)
            else:
                for line in body:
                    if line.strip() and not line.lstrip().startswith("#"):
                        run(where, line)
    if cpp:
        build_cpp(cpp, args.cpp_prefix.resolve(), source, failures)
    shutil.rmtree(cwd.parent, ignore_errors=True)
    print("doc examples: %d %sblocks run, %d not marked (%s)" % (
        ran, "C++ " if args.cpp_prefix else "", skipped, " ".join(map(str, args.files))))
    for failure in failures:
        print("FAIL " + failure)
    return 1 if failures or ran == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
