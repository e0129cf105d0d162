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
    # steps of the loop below would be the length of the plan.
    s = mrrt.Scenario.from_dict(enclosed_goal_dict())
    done = threading.Event()
    out: list[mrrt.Result] = []

    def work() -> None:
        out.append(mrrt.plan(s, planner="rrt", seed=0, max_iterations=60_000, time_limit=30.0))
        done.set()

    t = threading.Thread(target=work)
    t.start()
    last = time.perf_counter()
    longest_pause = 0.0
    while not done.is_set():
        now = time.perf_counter()
        longest_pause = max(longest_pause, now - last)
        last = now
    t.join()
    assert out
    assert out[0].status == "timeout"
    search = out[0].timing["search"]
    assert search > 0.05, "the plan was too short to tell"
    assert longest_pause < 0.5 * search, (longest_pause, search)
