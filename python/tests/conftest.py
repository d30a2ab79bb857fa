"""Shared fixtures of the Python tests: where the sources, the tools and the meshes are.
ctest sets GRASP_SOURCE_DIR and GRASP_BUILD_DIR (python/CMakeLists.txt)."""
import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("GRASP_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BUILD_DIR = pathlib.Path(os.environ.get("GRASP_BUILD_DIR", SOURCE_DIR / "build"))
SHARED_MESHES = SOURCE_DIR.parent / "shared" / "meshes"
MUSTARD = SHARED_MESHES / "ycb_006_mustard_bottle.obj"


def run_tool(tool, *args, ok=(0,)):
    """Runs build/apps/TOOL with `args`; returns the completed process (checked exit code)."""
    done = subprocess.run([str(BUILD_DIR / "apps" / tool), *map(str, args)], capture_output=True, text=True)
    assert done.returncode in ok, "%s %s: exit %d\n%s" % (tool, args, done.returncode, done.stderr)
    return done


def without_timings(plan):
    """A plan dict without what differs between two runs of the same plan: stats.seconds."""
    plan = json.loads(json.dumps(plan))
    plan["stats"].pop("seconds")
    return plan


@pytest.fixture(scope="session")
def mustard():
    import grasp_planner as gp
    return gp.load_mesh(str(MUSTARD))
