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
