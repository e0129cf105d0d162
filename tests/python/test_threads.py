"""The GIL is released while the core plans: threads plan in parallel and get the results
they would get one after another."""

from __future__ import annotations

import threading
import time
from concurrent.futures import ThreadPoolExecutor

import mrrt
from conftest import enclosed_goal_dict, without_timing


def test_thread_pool_gives_the_serial_results(paper):
    jobs = [("mrrt", seed) for seed in range(4)] + [("rrt", seed) for seed in range(2)]
    serial = [without_timing(mrrt.plan(paper, planner=p, seed=s).to_dict()) for p, s in jobs]
    with ThreadPoolExecutor(max_workers=2) as pool:
        futures = [pool.submit(mrrt.plan, paper, planner=p, seed=s) for p, s in jobs]
        threaded = [without_timing(f.result().to_dict()) for f in futures]
    assert threaded == serial


def _watch_a_plan(s: mrrt.Scenario, iterations: int) -> tuple[mrrt.Result, float, list[float]]:
    """Plan on a thread while this one records how often it gets to run."""
    done = threading.Event()
    out: list[mrrt.Result] = []
    started: list[float] = []

    def work() -> None:
        started.append(time.perf_counter())
        out.append(mrrt.plan(s, planner="rrt", seed=0, max_iterations=iterations, time_limit=30.0))
        done.set()

    t = threading.Thread(target=work)
    t.start()
    stamps = [time.perf_counter()]
    while not done.is_set():
        stamps.append(time.perf_counter())
    t.join()
    assert out
    return out[0], started[0], stamps


def test_python_runs_while_the_core_plans():
    # A search that cannot succeed runs its whole iteration budget. Were the GIL held, this
    # thread would stall for all of it: its longest pause between two steps of its loop, within
    # the search, would be the length of the search. The pause is measured within the search
    # only: the call also turns the tree into Python objects, with the GIL, rightly. The budget
    # grows until the search lasts long enough to tell, whatever the machine's speed.
    s = mrrt.Scenario.from_dict(enclosed_goal_dict())
    for iterations in (60_000, 240_000, 960_000):
        result, start, stamps = _watch_a_plan(s, iterations)
        assert result.status == "timeout"
        search = result.timing["search"]
        if search > 0.05:
            break
    assert search > 0.05, "the plan was too short to tell"
    # The search is the first `search` seconds of the call; look at the first 80% of it.
    lo, hi = start, start + 0.8 * search
    inside = [x for x in stamps if lo <= x <= hi]
    before = [x for x in stamps if x < lo][-1:]
    after = [x for x in stamps if x > hi][:1]
    window = before + inside + after
    longest_pause = max(b - a for a, b in zip(window, window[1:]))
    assert longest_pause < 0.5 * search, (longest_pause, search)
