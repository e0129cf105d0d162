"""One time limit bounds the whole search: a tiny step makes every CONNECT march long, and the
fallback without the clearance margin shares what is left of the limit."""

from __future__ import annotations

import time

import pytest

import mrrt


@pytest.mark.parametrize(
    ("planner", "extra"),
    [("rrt_connect", {}), ("mrrt", {"try_direct": False}), ("rrt", {"connect": True})],
)
def test_a_tiny_step_still_ends_at_the_time_limit(planner, extra):
    s = mrrt.Scenario.paper_default(seed=1, map="hundred")
    t0 = time.perf_counter()
    r = mrrt.plan(s, planner=planner, step=1e-5, time_limit=0.3, **extra)
    wall = time.perf_counter() - t0
    assert r.status == "timeout"
    # The search stops within a few clock reads of the limit (generous for a loaded machine).
    assert r.timing["search"] < 0.3 + 0.5 and wall < 3.0, (r.timing, wall)


@pytest.mark.cli
@pytest.mark.parametrize(
    "command",
    [
        ["plan", "--map", "hundred", "--planner", "rrt_connect", "--set", "step=1e-4",
         "--set", "time_limit=600"],
        ["plan", "--map", "hundred", "--set", "try_direct=false", "--set", "step=1e-4",
         "--set", "time_limit=600"],
    ],
    ids=["rrt_connect", "mrrt"],
)  # fmt: skip
def test_ctrl_c_stops_a_long_search_at_once(command):
    import signal
    import subprocess
    import sys

    p = subprocess.Popen(
        [sys.executable, "-m", "mrrt", *command],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    time.sleep(2.0)  # well into the search (imports and world building take < 1 s)
    assert p.poll() is None, p.communicate()
    t0 = time.perf_counter()
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=30)
    waited = time.perf_counter() - t0
    assert p.returncode == 130, (p.returncode, err)
    assert err.strip().splitlines() == ["mrrt plan: interrupted"], err
    assert waited < 1.0, waited
