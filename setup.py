"""The build of `pip install .`: the C++ extension grasp_planner._core is the CMake target
grasp_planner_core (python/CMakeLists.txt), built by this project's CMake against the
interpreter pip runs (sys.executable) and copied where setuptools puts the extension. The
pure-Python package and the metadata are in pyproject.toml.

The CMake tree is a fresh one under setuptools' build_temp (the libraries and the extension
only: no tests, benchmarks or tools' executables), unless GRASP_BUILD_DIR names a tree that
is already configured with the Python package (scripts/build.sh's build/): then only its
grasp_planner_core target is brought up to date, and the tree is not reconfigured.
"""
import os
import pathlib
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        given = os.environ.get("GRASP_BUILD_DIR")
        tree = pathlib.Path(given).resolve() if given else pathlib.Path(self.build_temp).resolve() / "cmake"
        if not given:
            subprocess.run(["cmake", "-S", str(ROOT), "-B", str(tree), "-DCMAKE_BUILD_TYPE=Release",
                            "-DGRASP_BUILD_TESTS=OFF", "-DGRASP_BUILD_BENCHMARKS=OFF", "-DGRASP_PYTHON=ON",
                            "-DPython3_EXECUTABLE=" + sys.executable], check=True)
        elif not (tree / "CMakeCache.txt").is_file():
            sys.exit("setup.py: GRASP_BUILD_DIR=%s is not a configured CMake tree" % given)
        subprocess.run(["cmake", "--build", str(tree), "-j", str(os.cpu_count() or 1), "--target",
                        "grasp_planner_core"], check=True)
        built = sorted((tree / "python" / "grasp_planner").glob("_core*.so"))
        if len(built) != 1:
            sys.exit("setup.py: expected one _core*.so in %s, found %d" % (tree / "python" / "grasp_planner", len(built)))
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)


setup(ext_modules=[Extension("grasp_planner._core", sources=[])], cmdclass={"build_ext": CMakeBuild})
