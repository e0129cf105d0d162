"""Shared fixtures and the independent geometry the tests check results against.

Nothing here uses ``mrrt._core``: the oracle is plain numpy over the scenario dict, so a bug in
the core's collision checks cannot hide itself.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

import mrrt

settings.register_profile(
    "default",
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
# CI replays the same examples on every run; a local run keeps exploring.
settings.register_profile(
    "ci",
    parent=settings.get_profile("default"),
    derandomize=True,
    database=None,
    print_blob=True,
)
settings.load_profile("ci" if os.environ.get("CI") else "default")


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """In CI a skipped test is a test that did not run: it fails, saying why it skipped."""
    outcome = yield
    report = outcome.get_result()
    if os.environ.get("CI") and report.skipped and not hasattr(report, "wasxfail"):
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else report.longrepr
        report.outcome = "failed"
        report.longrepr = f"skipped in CI (install what it needs instead): {reason}"


# Budgets that keep a plan on a small world well under a second.
FAST = {"max_iterations": 4000, "time_limit": 5.0}


def small_scenario_dict(**overrides: Any) -> dict[str, Any]:
    """A 20 m x 12 m world with a wall of three disks between start and goal."""
    d: dict[str, Any] = {
        "format": "mrrt-scenario/1",
        "name": "small",
        "bounds": [0.0, 0.0, 20.0, 12.0],
        "robot": {"radius": 0.2, "speed": 1.0, "max_angular_speed": 2.0},
        "obstacles": [
            {"type": "circle", "center": [10.0, 3.0], "radius": 2.0},
            {"type": "circle", "center": [10.0, 6.0], "radius": 1.5},
            {"type": "circle", "center": [6.0, 9.0], "radius": 1.0},
        ],
        "static_nodes": {"radius": 0.1, "positions": [[4.0, 2.0], [15.0, 9.0], [12.5, 1.0]]},
        "mobile_nodes": {"radius": 0.2, "positions": [[16.0, 4.0]]},
        "start": [2.0, 5.0],
        "goal": [18.0, 6.0],
    }
    d.update(overrides)
    return d


def enclosed_goal_dict() -> dict[str, Any]:
    """The goal sits inside a closed ring of overlapping disks: no path exists."""
    ring = [
        {
            "type": "circle",
            "center": [15.0 + 3.0 * np.cos(a), 10.0 + 3.0 * np.sin(a)],
            "radius": 1.0,
        }
        for a in np.linspace(0.0, 2.0 * np.pi, 16, endpoint=False)
    ]
    return {
        "format": "mrrt-scenario/1",
        "name": "enclosed-goal",
        "bounds": [0.0, 0.0, 20.0, 20.0],
        "obstacles": ring,
        "start": [2.0, 2.0],
        "goal": [15.0, 10.0],
    }


@pytest.fixture
def small() -> mrrt.Scenario:
    return mrrt.Scenario.from_dict(small_scenario_dict())


@pytest.fixture(scope="session")
def paper() -> mrrt.Scenario:
    return mrrt.Scenario.paper_default(seed=0)


@pytest.fixture(scope="session")
def paper_result(paper: mrrt.Scenario) -> mrrt.Result:
    return mrrt.plan(paper, planner="mrrt", seed=0)


# --- the independent oracle ------------------------------------------------------------------


def inflated_disks(d: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    """Centres (n, 2) and radii (n,) of every obstacle and node grown by the robot radius,
    read straight from the scenario dict."""
    rr = (d.get("robot") or {}).get("radius", 0.2)
    centres, radii = [], []
    for o in d.get("obstacles", []):
        centres.append(o["center"])
        radii.append(o["radius"] + rr)
    for key in ("static_nodes", "mobile_nodes"):
        nodes = d.get(key)
        if nodes:
            for p in nodes["positions"]:
                centres.append(p)
                radii.append(nodes.get("radius", 0.1) + rr)
    return np.asarray(centres, dtype=float).reshape(-1, 2), np.asarray(radii, dtype=float)


def dense_points(pieces: list[dict[str, Any]], step: float = 0.01) -> np.ndarray:
    """Points along line and quadratic-Bezier pieces, at most ``step`` apart."""
    out = []
    for piece in pieces:
        p = np.asarray(piece["points"], dtype=float)
        polygon = float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))
        t = np.linspace(0.0, 1.0, max(2, int(np.ceil(polygon / step)) + 1))[:, None]
        if piece["type"] == "line":
            out.append(p[0] + t * (p[1] - p[0]))
        else:
            assert piece["type"] == "quad_bezier", piece["type"]
            out.append((1 - t) ** 2 * p[0] + 2 * (1 - t) * t * p[1] + t**2 * p[2])
    return np.concatenate(out) if out else np.empty((0, 2))


def clearance(points: np.ndarray, d: dict[str, Any]) -> float:
    """Smallest signed distance from ``points`` to the inflated disks and to the edge of the
    bounds shrunk by the robot radius (negative: inside an obstacle or outside)."""
    rr = (d.get("robot") or {}).get("radius", 0.2)
    x0, y0, x1, y1 = d["bounds"]
    edge = np.min(
        np.stack(
            [
                points[:, 0] - (x0 + rr),
                (x1 - rr) - points[:, 0],
                points[:, 1] - (y0 + rr),
                (y1 - rr) - points[:, 1],
            ]
        )
    )
    centres, radii = inflated_disks(d)
    if len(radii) == 0:
        return float(edge)
    dist = np.linalg.norm(points[:, None, :] - centres[None, :, :], axis=2) - radii[None, :]
    return float(min(edge, dist.min()))


def max_curvature(piece: dict[str, Any], samples: int = 2001) -> float:
    """Largest sampled curvature |B' x B''| / |B'|^3 of one piece (0 on a line)."""
    if piece["type"] == "line":
        return 0.0
    p0, p1, p2 = np.asarray(piece["points"], dtype=float)
    t = np.linspace(0.0, 1.0, samples)[:, None]
    d1 = 2 * (1 - t) * (p1 - p0) + 2 * t * (p2 - p1)
    d2 = 2 * (p2 - 2 * p1 + p0)
    cross = np.abs(d1[:, 0] * d2[1] - d1[:, 1] * d2[0])
    speed = np.linalg.norm(d1, axis=1)
    return float(np.max(cross / np.maximum(speed, 1e-300) ** 3))


def without_timing(record: dict[str, Any]) -> dict[str, Any]:
    """A result record without its wall-clock fields (everything else is seeded)."""
    r = dict(record)
    r.pop("timing", None)
    return r


# -- OMPL's Dubins anchors ----------------------------------------------------------------------


@pytest.fixture(scope="module")
def dubins_python() -> Any:
    """OMPL's Dubins RRTConnect from pip (skipped where it is not installed)."""
    from mrrt.bench import ompl_dubins, ompl_py

    ok, why = ompl_py.available()
    if not ok:
        pytest.skip(f"Python OMPL not available: {why}")
    return ompl_dubins.run_py


@pytest.fixture(scope="module")
def dubins_native() -> Any:
    """OMPL's Dubins RRTConnect in Debian's C++ OMPL (skipped where it cannot be built)."""
    from mrrt.bench import ompl_dubins

    try:
        ompl_dubins.binary()
    except ompl_dubins.OmplUnavailableError as e:
        pytest.skip(f"native OMPL not available: {e}")
    return ompl_dubins.run_native


@pytest.fixture(scope="module", params=["native", "python"])
def dubins_anchor(request: pytest.FixtureRequest) -> Any:
    """Each of the two Dubins anchors in turn."""
    return request.getfixturevalue(f"dubins_{request.param}")
