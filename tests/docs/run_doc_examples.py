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
import subprocess
import sys
import tempfile

MARKER = re.compile(r'^<!-- doc-test((?:\s+mask="[^"]*")*)\s*-->\s*$')
MASK = re.compile(r'mask="([^"]*)"')


def blocks(path):
    """(line number, marker masks or None, language, lines) of every fenced block."""
    lines = path.read_text().splitlines()
    i = 0
    while i < len(lines):
        if lines[i].startswith("```"):
            marker = MARKER.match(lines[i - 1]) if i > 0 else None
            masks = MASK.findall(marker.group(1)) if marker else None
            lang, start, body = lines[i][3:].strip(), i + 1, []
            i += 1
            while i < len(lines) and not lines[i].startswith("```"):
                body.append(lines[i])
                i += 1
            yield start, masks, lang, body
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


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--source", type=pathlib.Path, required=True)
    parser.add_argument("--build", type=pathlib.Path, required=True)
    parser.add_argument("files", nargs="+", type=pathlib.Path)
    args = parser.parse_args()
    source, build = args.source.resolve(), args.build.resolve()
    cwd = scratch(source, build)
    env = dict(os.environ, PATH=str(build / "apps") + os.pathsep + os.environ["PATH"],
               PYTHONPATH=str(build / "python"), OMP_NUM_THREADS=os.environ.get("OMP_NUM_THREADS", "2"))
    has_python = (build / "python" / "grasp_planner").is_dir()
    failures, ran, skipped = [], 0, 0

    def run(where, command, expected=None, masks=()):
        done = subprocess.run(["bash", "-c", command], cwd=cwd, env=env, capture_output=True, text=True)
        if done.returncode != 0:
            failures.append("%s: `%s` exited %d: %s" % (where, command, done.returncode, done.stderr.strip()[-400:]))
        elif expected and not re.fullmatch(expected_pattern(masked("\n".join(expected), masks).splitlines()),
                                          masked(done.stdout, masks)):
            failures.append("%s: `%s` printed what the doc does not quote:\n--- quoted\n%s\n--- printed\n%s" % (
                where, command, "\n".join(expected), done.stdout))

    for path in args.files:
        for start, masks, lang, body in blocks(path.resolve()):
            if masks is None:
                skipped += 1
                continue
            ran += 1
            where = "%s:%d" % (path, start)
            if lang == "python":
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
    print("doc examples: %d blocks run, %d not marked (%s)" % (ran, skipped, " ".join(map(str, args.files))))
    for failure in failures:
        print("FAIL " + failure)
    return 1 if failures or ran == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
