"""Ctrl-C stops a running plan (issue 34): plan() raises KeyboardInterrupt soon after SIGINT,
and the package plans on afterwards."""
import os
import signal
import threading
import time

import pytest

import grasp_planner as gp


def test_ctrl_c_stops_a_running_plan(mustard):
    # Five fingers on 5000 sites with a budget of 5 million candidates: about 10 million sets
    # proposed and ranked, some 30 s uninterrupted.
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        gp.plan(mustard, gp.Hand(fingers=5, friction=0.5), target_sites=5000, candidates=5_000_000)
    elapsed = time.monotonic() - start
    timer.join()
    # The plan stops at its next check (a voxel of proposals, a block of candidates). Not a
    # timing test: the bound only tells "stopped" from "ran on".
    assert elapsed < 5, elapsed
    plan = gp.plan(mustard, gp.Hand(), top=1)
    assert plan.is_success and plan.grasps
