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


def test_python_runs_while_the_core_plans():
    # A search that cannot succeed runs its whole iteration budget (a few tenths of a second).
    # Were the GIL held, this thread would stall for all of it: its longest pause between two
    # steps of the loop below, within the search, would be the length of the search.
    # Regression: the pause used to be measured over the whole call, which includes turning a
    # 60,000-node tree into Python objects (with the GIL, rightly), and failed on a busy machine.
    s = mrrt.Scenario.from_dict(enclosed_goal_dict())
    done = threading.Event()
    out: list[mrrt.Result] = []
    started: list[float] = []

    def work() -> None:
        started.append(time.perf_counter())
        out.append(mrrt.plan(s, planner="rrt", seed=0, max_iterations=60_000, time_limit=30.0))
        done.set()

    t = threading.Thread(target=work)
    t.start()
    stamps = [time.perf_counter()]
    while not done.is_set():
        stamps.append(time.perf_counter())
    t.join()
    assert out
    assert out[0].status == "timeout"
    search = out[0].timing["search"]
    assert search > 0.05, "the plan was too short to tell"
    # The search is the first `search` seconds of the call; look at the first 80% of it.
    lo, hi = started[0], started[0] + 0.8 * search
    inside = [x for x in stamps if lo <= x <= hi]
    before = [x for x in stamps if x < lo][-1:]
    after = [x for x in stamps if x > hi][:1]
    window = before + inside + after
    longest_pause = max(b - a for a, b in zip(window, window[1:]))
    assert longest_pause < 0.5 * search, (longest_pause, search)
