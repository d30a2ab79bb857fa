"""The GIL is released while the library works, the output does not depend on `threads`,
and Python threads may plan at once on one prepared object."""
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import grasp_planner as gp
from conftest import without_timings


def test_another_python_thread_runs_while_plan_runs(mustard):
    obj = gp.Object(mustard)
    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    thread = threading.Thread(target=ticker)
    thread.start()
    time.sleep(0.02)
    start = time.perf_counter()
    plan = gp.plan(obj, gp.Hand(fingers=4), threads=1, candidates=4000)
    end = time.perf_counter()
    stop.set()
    thread.join()
    assert plan.grasps
    during = [t for t in ticks if start < t < end]
    # With the GIL held the ticker would stop for the whole plan (hundreds of ms); it ticks
    # every ~1 ms, so demand a tick in every 50 ms of the plan.
    assert end - start > 0.05
    assert len(during) >= (end - start) / 0.05, (len(during), end - start)
    gaps = [b - a for a, b in zip([start] + during, during + [end])]
    assert max(gaps) < 0.05, max(gaps)


def test_output_does_not_depend_on_threads(mustard):
    hand = gp.Hand(fingers=3, friction=0.5)
    one = gp.plan(mustard, hand, top=5, threads=1)
    two = gp.plan(mustard, hand, top=5, threads=2)
    assert one.grasps and one.frictional_grasps
    assert without_timings(one.data) == without_timings(two.data)


def test_concurrent_plans_on_one_object_equal_sequential_ones(mustard):
    obj = gp.Object(mustard)
    jobs = [(gp.Hand(fingers=f), seed) for f in (2, 3, 4) for seed in (1, 2)]
    sequential = [without_timings(gp.plan(obj, hand, seed=seed, top=3, threads=1).data) for hand, seed in jobs]
    with ThreadPoolExecutor(max_workers=3) as pool:
        concurrent = list(pool.map(lambda job: without_timings(gp.plan(obj, job[0], seed=job[1], top=3, threads=1).data),
                                   jobs))
    assert concurrent == sequential
