"""The picture of a sensor-network mission: coverage after the failures and after the repair.

Left: the coverage the failures leave (green), what they took away (orange), the holes
(white), the working static nodes, the failed ones (red crosses), the mobile nodes at their
starts and the chosen targets. Right: the coverage after the repair (blue: added by the mobile
nodes), each mobile node's path to its target (the assignment), and the waits. Drawn on a
bare Agg figure (no display needed), like :mod:`mrrt.plot`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import PatchCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch

from . import _convert
from . import io as _io
from ._convert import PathLike
from ._core import ScenarioError
from .plot import _draw_grid, _draw_polygons
from .scenario import Scenario
from .wsn import WsnReport

_COVERED = "#c8e6c9"
_LOST = "#ffcc80"
_ADDED = "#90caf9"
_HOLE = "#ffffff"
_OBSTACLE = "#9e9e9e"
_STATIC = "#2e7d32"
_FAILED = "#d32f2f"
_MOBILE = "#6a1b9a"
_TARGET = "#f9a825"
_PATHS = ["#1565c0", "#c62828", "#ef6c00", "#00838f", "#6a1b9a", "#558b2f", "#ad1457"]


def _rgb(color: str) -> np.ndarray:
    return np.array([int(color[k : k + 2], 16) for k in (1, 3, 5)]) / 255.0


def _raster(discs: np.ndarray, bounds: Any, n: int = 500) -> np.ndarray:
    """An (n, n) boolean picture of the union of ``discs`` (for drawing only)."""
    x0, y0, x1, y1 = bounds
    xs = np.linspace(x0, x1, n)
    ys = np.linspace(y0, y1, n)
    cov = np.zeros((n, n), dtype=bool)
    for x, y, r in discs:
        i0, i1 = np.searchsorted(xs, [x - r, x + r])
        j0, j1 = np.searchsorted(ys, [y - r, y + r])
        gx, gy = np.meshgrid(xs[i0:i1], ys[j0:j1])
        cov[j0:j1, i0:i1] |= (gx - x) ** 2 + (gy - y) ** 2 <= r * r
    return cov


def _map_only(s: dict[str, Any], radius: float) -> Scenario:
    """The mission's grid or polygons alone, as a scenario to draw (grown by the node
    radius): the nodes' own places need not be free of each other to draw the map."""
    at = (s.get("mobile_nodes") or {}).get("positions") or [s["start"]]
    data = {
        "format": s["format"],
        "bounds": s["bounds"],
        "robot": {"radius": radius},
        "start": at[0],
        "goal": at[0],
    }
    for key in ("grid", "polygons"):
        if s.get(key):
            data[key] = s[key]
    return Scenario.from_dict(data)


def _panel(ax: Any, report: WsnReport, repaired: bool) -> list[Any]:
    s = report.scenario
    x0, y0, x1, y1 = s["bounds"]
    st = s.get("static_nodes") or {}
    statics = np.asarray(st.get("positions", []), float).reshape(-1, 2)
    rs = float(st["sensing_radius"])
    mob = s.get("mobile_nodes") or {}
    rm = float(mob.get("sensing_radius", rs))
    starts = np.asarray(mob.get("positions", []), float).reshape(-1, 2)
    failed = np.zeros(len(statics), dtype=bool)
    failed[report.failed] = True
    box = (x0, y0, x1, y1)
    working = _raster(np.asarray([[x, y, rs] for x, y in statics[~failed]]).reshape(-1, 3), box)
    targets = report.targets
    reached = [j for j in report.assignment if j is not None]
    picture = np.ones((*working.shape, 3))
    picture[working] = _rgb(_COVERED)
    if repaired:
        added = _raster(np.asarray([[x, y, rm] for x, y in targets[reached]]).reshape(-1, 3), box)
        picture[added & ~working] = _rgb(_ADDED)
    else:
        before = _raster(np.asarray([[x, y, rs] for x, y in statics]).reshape(-1, 3), box)
        picture[before & ~working] = _rgb(_LOST)
    ax.imshow(picture, origin="lower", extent=(x0, x1, y0, y1), interpolation="nearest")
    grid_handles: list[Any] = []
    if s.get("grid") or s.get("polygons"):
        floor = _map_only(s, float(report._record["node_radius"]))
        grid_handles = _draw_grid(ax, floor) + _draw_polygons(ax, floor)
        for h in grid_handles:  # the map is grown by the node's radius here
            h.set_label(h.get_label().replace("robot radius", "node radius"))
    obstacles = [
        Circle(o["center"], o["radius"]) for o in s.get("obstacles", []) if o["type"] == "circle"
    ]
    ax.add_collection(PatchCollection(obstacles, facecolor=_OBSTACLE, edgecolor="#616161", lw=0.5))
    ax.plot(*statics[~failed].T, "o", color=_STATIC, ms=2.5, zorder=3)
    ax.plot(*statics[failed].T, "x", color=_FAILED, ms=6, mew=1.8, zorder=4)
    handles: list[Any] = [
        Patch(facecolor=_COVERED, edgecolor="#9e9e9e", label="covered by working static nodes"),
        Patch(facecolor=_LOST, edgecolor="#9e9e9e", label="lost to the failures"),
        Patch(facecolor=_ADDED, edgecolor="#9e9e9e", label="added by the mobile nodes"),
        Patch(facecolor=_HOLE, edgecolor="#9e9e9e", label="hole"),
        Line2D([], [], ls="", marker="o", color=_STATIC, ms=4, label="static node"),
        Line2D([], [], ls="", marker="x", color=_FAILED, ms=6, mew=1.8, label="failed node"),
        Line2D([], [], ls="", marker="s", color=_MOBILE, ms=5, label="mobile node (start)"),
        Line2D([], [], ls="", marker="*", color=_TARGET, mec="black", ms=10, label="target"),
        *grid_handles,
    ]
    if repaired:
        for i, node in enumerate(report.nodes):
            if node["status"] != "moved":
                continue
            color = _PATHS[i % len(_PATHS)]
            pts = _convert.dense(report.pieces(i), 0.1)
            ax.plot(pts[:, 0], pts[:, 1], "-", color=color, lw=1.8, zorder=5)
            j = node["target"]
            wait = f", waits {node['wait']:.1f} s" if node["wait"] > 0 else ""
            handles.append(
                Line2D(
                    [],
                    [],
                    color=color,
                    lw=1.8,
                    label=f"node {i} -> target {j} ({node['length']:.1f} m{wait})",
                )
            )
            ax.add_patch(Circle(targets[j], rm, fill=False, ec=color, lw=0.8, ls="--"))
    ax.plot(*starts.T, "s", color=_MOBILE, ms=5, zorder=6)
    for i, p in enumerate(starts):
        ax.annotate(str(i), p, xytext=(3, 3), textcoords="offset points", fontsize=7, color=_MOBILE)
    if len(targets):
        ax.plot(*targets.T, "*", color=_TARGET, mec="black", mew=0.6, ms=11, zorder=7)
        for j, p in enumerate(targets):
            ax.annotate(f"T{j}", p, xytext=(4, -9), textcoords="offset points", fontsize=7)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    return handles


def figure(report: WsnReport) -> Figure:
    """The two-panel figure of ``report``."""
    fig = Figure(figsize=(13.5, 6.8), layout="constrained")
    FigureCanvasAgg(fig)
    left, right = fig.subplots(1, 2)
    handles = _panel(left, report, repaired=False)
    left.set_title(
        f"after {len(report.failed)} failures: coverage {100 * report.coverage_after_failure:.2f}%"
        f" (before: {100 * report.coverage_before:.2f}%)"
    )
    handles = _panel(right, report, repaired=True)
    right.set_title(f"after the repair: coverage {100 * report.coverage_after_repair:.2f}%")
    fig.legend(handles=handles, loc="outside right upper", fontsize=8, frameon=False)
    name = report.scenario.get("name") or "mission"
    fig.suptitle(f"mrrt wsn: {name}", fontsize=11)
    return fig


def save(path: PathLike, report: WsnReport, dpi: float = 110) -> None:
    """Draw ``report`` to ``path`` (.png, .svg, .pdf)."""
    try:
        _io.save_figure(figure(report), _io.prepare_output(path), dpi)
    except (_io.DocumentError, OSError) as e:
        raise ScenarioError(f"{path}: cannot write the picture ({e})") from None
