"""Pictures of scenarios and results (the paper's Figs 15-18, readable).

The only module that imports matplotlib. It draws on a bare :class:`~matplotlib.figure.Figure`
with the Agg canvas, so it needs no display and never switches the pyplot backend of the
program that imports it.
"""

from __future__ import annotations

import io
import math
import textwrap
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib import colormaps
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, PathPatch, Polygon, Rectangle
from matplotlib.path import Path as MplPath

from . import io as _io
from ._convert import PathLike, real
from ._core import ScenarioError

if TYPE_CHECKING:  # drawn from, never imported at run time (they import this module lazily)
    from .api import Result
    from .scenario import Scenario

_DISPLAY_NAMES = {
    "mrrt": "M-RRT",
    "rrt": "RRT",
    "rrt_connect": "RRT-Connect",
    "rrt_star": "RRT*",
    "informed_rrt_star": "Informed RRT*",
}

#: matplotlib's backends that only write files (its non-interactive ones).
_FILE_BACKENDS = ("agg", "cairo", "pdf", "pgf", "ps", "svg", "template")

_RHO = "\N{GREEK SMALL LETTER RHO}"  # the coverage density of Eq. 1
_OBSTACLE = "#9e9e9e"
_OBSTACLE_EDGE = "#616161"
_INFLATED = "#424242"
_STATIC = "#2e7d32"
_MOBILE = "#6a1b9a"
_TREES = ("#6d4c41", "#00838f")  # the tree from the start, the tree from the goal
_RAW = "#ef6c00"
_PRUNED = "#1565c0"
_SMOOTH = "#c62828"


def planner_label(name: str) -> str:
    """How a planner is named in titles (``mrrt`` is M-RRT)."""
    return _DISPLAY_NAMES.get(name, name)


def draw(ax: Axes, scenario: Scenario, result: Result | None = None) -> list[Any]:
    """Draw ``scenario`` (and ``result`` over it) on ``ax``; returns the legend handles."""
    handles: list[Any] = []
    x0, y0, x1, y1 = scenario.bounds
    ax.add_patch(
        Polygon(
            [(x0, y0), (x1, y0), (x1, y1), (x0, y1)],
            closed=True,
            fill=False,
            edgecolor="black",
            linewidth=0.8,
        )
    )
    if result is not None:
        handles += _draw_areas(ax, result)
        handles += _draw_tree(ax, result)
    handles += _draw_grid(ax, scenario)
    handles += _draw_polygons(ax, scenario)
    handles += _draw_obstacles(ax, scenario)
    handles += _draw_nodes(ax, scenario)
    if result is not None:
        handles += _draw_paths(ax, result)
    handles += _draw_ends(ax, scenario)
    pad = 0.02 * max(x1 - x0, y1 - y0)
    ax.set_xlim(x0 - pad, x1 + pad)
    ax.set_ylim(y0 - pad, y1 + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, linewidth=0.3, alpha=0.4)
    return handles


def _draw_areas(ax: Axes, result: Result) -> list[Any]:
    areas = [a for a in result.areas if len(a) >= 3]
    if not areas:
        return []
    widths = result.stats.get("round_widths", [])
    cmap = colormaps["Blues"]
    handles: list[Any] = []
    for k, area in enumerate(areas):
        color = cmap(0.45 + 0.4 * k / max(1, len(areas) - 1))
        # Rounds are nested, so the fills add up: the first corridor is the darkest.
        ax.add_patch(
            Polygon(area, closed=True, facecolor=color, alpha=0.18, edgecolor="none", zorder=1)
        )
        ax.add_patch(
            Polygon(area, closed=True, fill=False, edgecolor=color, linewidth=1.4, zorder=1)
        )
        # Label the first rounds and the last one; a legend of forty rounds reads as none.
        if k < 3 or k == len(areas) - 1:
            width = f", d_free = {widths[k]:.1f} m" if k < len(widths) else ""
            handles.append(
                Patch(
                    facecolor=(*color[:3], 0.3),
                    edgecolor=color,
                    linewidth=1.4,
                    label=f"search area, round {k + 1}{width}",
                )
            )
        elif k == 3:
            handles.append(Patch(facecolor="none", edgecolor="none", label="  ..."))
    s, g = result.start, result.goal
    style = {"color": "#0d47a1", "linewidth": 0.9, "linestyle": ":"}
    ax.plot([s[0], g[0]], [s[1], g[1]], zorder=1.5, **style)
    handles.append(Line2D([], [], label="baseline start-goal", **style))
    return handles


def _draw_tree(ax: Axes, result: Result) -> list[Any]:
    """The search tree, one colour per root (two trees grow from start and goal)."""
    pts, parents = result.tree_points, result.tree_parents
    child = np.nonzero(parents >= 0)[0]
    if child.size == 0:
        return []
    root = _roots(parents)
    handles: list[Any] = []
    for k, r in enumerate(np.unique(root)):
        mine = root == r
        edges = child[mine[child]]
        color = _TREES[k % len(_TREES)]
        segments = np.stack([pts[edges], pts[parents[edges]]], axis=1)
        ax.add_collection(
            LineCollection(segments, colors=color, linewidths=0.8, alpha=0.9, zorder=2)
        )
        ax.plot(pts[mine, 0], pts[mine, 1], linestyle="none", marker="o", markersize=1.8,
                color=color, zorder=2)  # fmt: skip
        where = _end_name(pts[r], result)
        handles.append(
            Line2D([], [], color=color, linewidth=0.8, marker="o", markersize=1.8,
                   label=f"tree{where} ({int(mine.sum())} nodes)")
        )  # fmt: skip
    return handles


def _roots(parents: np.ndarray) -> np.ndarray:
    """The root of every tree node (a node whose parent is negative is a root), by pointer
    doubling: O(n log d) for depth d, where walking up one step at a time is O(n d)."""
    root = np.where(parents >= 0, parents, np.arange(len(parents)))
    for _ in range(max(len(parents), 1).bit_length() + 1):
        up = root[root]
        if np.array_equal(up, root):
            break
        root = up
    return root


def _end_name(point: np.ndarray, result: Result) -> str:
    if np.allclose(point, result.start):
        return " from the start"
    if np.allclose(point, result.goal):
        return " from the goal"
    return ""


def _draw_grid(ax: Axes, scenario: Scenario) -> list[Any]:
    """The occupancy grid as an image over its extent (blocked cells dark), and the band the
    robot radius grows them by (light), drawn cell by cell."""
    cells = scenario.grid_cells()
    if cells is None:
        return []
    g = scenario.grid
    assert g is not None
    x0, y0, x1, y1 = g["bounds"]
    robot_r = scenario.world_info()["robot_radius"]
    band = _grown(cells, robot_r / g["resolution"]) & ~cells
    rgba = np.zeros((*cells.shape, 4), dtype=float)
    rgba[band] = (*_hex_rgb(_INFLATED), 0.35)
    rgba[cells] = (*_hex_rgb(_OBSTACLE_EDGE), 1.0)
    ax.imshow(rgba, extent=(x0, x1, y0, y1), origin="upper", interpolation="nearest", zorder=2)
    size = f"{g['width']} x {g['height']}, {g['resolution']:g} m"
    return [
        Patch(facecolor=_OBSTACLE_EDGE, label=f"blocked cell ({g['blocked']:,} of {size})"),
        Patch(facecolor=_INFLATED, alpha=0.35, label=f"cells within robot radius {robot_r:g} m"),
    ]


def _draw_polygons(ax: Axes, scenario: Scenario) -> list[Any]:
    """The polygon obstacles filled (their holes open), and the outline of the region the
    robot radius grows them to (dashed; drawn from shapely's buffer, for the picture: the
    planner's test is exact)."""
    polygons = scenario.polygons
    if polygons is None:
        return []
    import shapely

    def path_of(rings: list[Any]) -> MplPath:
        verts: list[Any] = []
        codes: list[int] = []
        for ring in rings:
            pts = list(ring)
            verts += [*pts, pts[0]]
            codes += [MplPath.MOVETO] + [MplPath.LINETO] * (len(pts) - 1) + [MplPath.CLOSEPOLY]
        return MplPath(verts, codes)

    shapes = polygons["shapes"]
    for rings in shapes:
        ax.add_patch(
            PathPatch(
                path_of(rings),
                facecolor=_OBSTACLE,
                edgecolor=_OBSTACLE_EDGE,
                linewidth=0.6,
                zorder=3,
            )
        )
    robot_r = scenario.world_info()["robot_radius"]
    if robot_r > 0:
        union = shapely.union_all([shapely.Polygon(r[0], r[1:]) for r in shapes])
        grown = union.buffer(robot_r, quad_segs=16)
        parts = getattr(grown, "geoms", [grown])
        for part in parts:
            rings = [part.exterior.coords[:-1]] + [h.coords[:-1] for h in part.interiors]
            ax.add_patch(
                PathPatch(
                    path_of(rings),
                    facecolor="none",
                    edgecolor=_INFLATED,
                    linestyle="--",
                    linewidth=0.8,
                    zorder=3,
                )
            )
    handles: list[Any] = [
        Patch(facecolor=_OBSTACLE, edgecolor=_OBSTACLE_EDGE, label=f"polygon ({len(shapes)})")
    ]
    if robot_r > 0:
        handles.append(
            Line2D(
                [],
                [],
                color=_INFLATED,
                linestyle="--",
                label=f"grown by robot radius {robot_r:g} m",
            )
        )
    return handles


def _grown(cells: np.ndarray, radius_cells: float) -> np.ndarray:
    """The cells whose centre lies within ``radius_cells`` (in cells) of a blocked cell's
    square: a dilation by the disk, for the picture (the planner's test is exact)."""
    k = int(np.ceil(radius_cells))
    out = cells.copy()
    if k <= 0:
        return out
    h, w = cells.shape
    for dy in range(-k, k + 1):
        for dx in range(-k, k + 1):
            # Distance from a cell centre to the square of the cell (dx, dy) away.
            gap = np.hypot(max(abs(dx) - 0.5, 0.0), max(abs(dy) - 0.5, 0.0))
            if (dx == 0 and dy == 0) or gap >= radius_cells:
                continue
            src = cells[max(0, -dy) : h - max(0, dy), max(0, -dx) : w - max(0, dx)]
            out[max(0, dy) : h - max(0, -dy), max(0, dx) : w - max(0, -dx)] |= src
    return out


def _hex_rgb(color: str) -> tuple[float, float, float]:
    from matplotlib.colors import to_rgb

    r, g, b = to_rgb(color)
    return (r, g, b)


def _draw_obstacles(ax: Axes, scenario: Scenario) -> list[Any]:
    obstacles = scenario.obstacles
    if not obstacles:
        return []
    raw = [Circle(o["center"], o["radius"]) for o in obstacles]
    inflated = [
        Circle(d["center"], d["radius"])
        for d in scenario.world_info()["disks"]
        if d["kind"] == "obstacles"
    ]
    ax.add_collection(
        PatchCollection(raw, facecolor=_OBSTACLE, edgecolor=_OBSTACLE_EDGE, linewidth=0.6, zorder=3)
    )
    ax.add_collection(
        PatchCollection(
            inflated,
            facecolor="none",
            edgecolor=_INFLATED,
            linewidth=0.7,
            linestyle=(0, (3, 2)),
            zorder=3,
        )
    )
    robot_r = scenario.world_info()["robot_radius"]
    return [
        Patch(facecolor=_OBSTACLE, edgecolor=_OBSTACLE_EDGE, label=f"obstacle ({len(obstacles)})"),
        Line2D(
            [],
            [],
            color=_INFLATED,
            linewidth=0.7,
            linestyle=(0, (3, 2)),
            label=f"inflated by robot radius {robot_r:g} m",
        ),
    ]


def _draw_nodes(ax: Axes, scenario: Scenario) -> list[Any]:
    handles: list[Any] = []
    size = max(b - a for a, b in zip(scenario.bounds[:2], scenario.bounds[2:]))
    info = scenario.world_info()
    for kind, nodes, marker, color, ms, label in (
        ("static_nodes", scenario.static_nodes, "o", _STATIC, 3.0, "static node"),
        ("mobile_nodes", scenario.mobile_nodes, "^", _MOBILE, 7.0, "mobile node"),
    ):
        if not nodes or not nodes["positions"]:
            continue
        pos = np.asarray(nodes["positions"], dtype=float)
        inflated = [d for d in info["disks"] if d["kind"] == kind]
        # Node disks are drawn to scale only where they would be visible.
        if inflated and inflated[0]["radius"] > 0.004 * size:
            ax.add_collection(
                PatchCollection(
                    [Circle(d["center"], d["radius"]) for d in inflated],
                    facecolor="none",
                    edgecolor=color,
                    linewidth=0.5,
                    linestyle=(0, (3, 2)),
                    zorder=4,
                )
            )
        ax.plot(
            pos[:, 0],
            pos[:, 1],
            linestyle="none",
            marker=marker,
            markersize=ms,
            color=color,
            markeredgecolor="black" if kind == "mobile_nodes" else color,
            markeredgewidth=0.5,
            zorder=4,
        )
        handles.append(
            Line2D(
                [],
                [],
                linestyle="none",
                marker=marker,
                markersize=ms,
                color=color,
                markeredgecolor="black" if kind == "mobile_nodes" else color,
                markeredgewidth=0.5,
                label=f"{label} ({len(pos)}, r = {nodes['radius']:g} m)",
            )
        )
    return handles


def _draw_paths(ax: Axes, result: Result) -> list[Any]:
    handles: list[Any] = []
    raw, pr = result.raw_path, result.pruned_path
    pruned_differs = len(pr) >= 2 and not np.array_equal(pr, raw)
    if len(raw) >= 2:
        ax.plot(raw[:, 0], raw[:, 1], color=_RAW, linewidth=1.2, zorder=5)
        note = "" if pruned_differs else ", not pruned"
        handles.append(
            Line2D(
                [], [], color=_RAW, linewidth=1.2, label=f"raw tree path ({len(raw)} nodes{note})"
            )
        )
    if result.pieces:
        step = max(1e-3, result.length / 2000) if math.isfinite(result.length) else 0.05
        sm = result.points(step=step)
        ax.plot(sm[:, 0], sm[:, 1], color=_SMOOTH, linewidth=2.6, solid_capstyle="round", zorder=6)
        curved = any(p.kind != "line" for p in result.pieces)
        what = "smoothed path" if curved else "final path, not smoothed"
        label = f"{what} ({result.length:.2f} m)"
        off = _off_baseline(result, sm)
        if off is not None:
            label += (
                ":\nthe straight start-goal line"
                if off < 1e-9
                else f",\nwithin {off:.2g} m of the start-goal line"
            )
        handles.append(Line2D([], [], color=_SMOOTH, linewidth=2.6, label=label))
    if pruned_differs:
        # The line under the final path, its anchors over it: they stay visible where the two
        # coincide.
        line = {"color": _PRUNED, "linewidth": 1.1, "linestyle": "--"}
        dots = {"color": _PRUNED, "linestyle": "none", "marker": "o", "markersize": 3.5}
        ax.plot(pr[:, 0], pr[:, 1], zorder=5.5, **line)
        ax.plot(pr[:, 0], pr[:, 1], zorder=7, markeredgecolor="white", markeredgewidth=0.5,
                **dots)  # fmt: skip
        handles.append(
            Line2D([], [], marker="o", markersize=3.5, label=f"pruned path ({len(pr)} anchors)",
                   **line)
        )  # fmt: skip
    if result.pieces:
        bad = [c["point"] for c in _sharp_corners(result)]
        if bad:
            b = np.asarray(bad, dtype=float)
            style = {
                "linestyle": "none",
                "marker": "o",
                "markersize": 9,
                "markerfacecolor": "none",
                "markeredgewidth": 1.4,
            }
            ax.plot(b[:, 0], b[:, 1], color="black", zorder=8, **style)
            r_min = f" {result.min_turn_radius:g} m" if result.min_turn_radius > 0 else ""
            handles.append(
                Line2D(
                    [], [], color="black", label=f"corner sharper than R_min{r_min} ({len(bad)})",
                    **style,
                )
            )  # fmt: skip
    return handles


def _off_baseline(result: Result, points: np.ndarray) -> float | None:
    """How far the final path strays from the start-goal segment, when that is at most 0.2%
    of the segment's length (the path is, to the eye, the straight line); else ``None``."""
    a, b = result.start, result.goal
    direct = float(np.hypot(*(b - a)))
    if not result.ok or direct <= 0:
        return None
    u = (b - a) / direct
    rel = points - a
    along = rel @ u
    across = np.abs(rel @ np.array([-u[1], u[0]]))
    off = float(np.max(np.maximum(across, np.maximum(-along, along - direct))))
    return off if off <= 2e-3 * direct else None


def _sharp_corners(result: Result) -> list[dict[str, Any]]:
    return [c for c in result.corners if not c.get("feasible", True)]


def corner_note(result: Result) -> str | None:
    """Why the final path has corners sharper than R_min (``None`` when it has none): counted
    from the corner reports and stated for the smoothing that produced them."""
    bad = _sharp_corners(result)
    if not bad:
        return None
    n = len(bad)
    corners = f"{n} corner{'s' if n != 1 else ''}"
    mode = result.params.get("smoothing")
    if mode == "none":
        return (
            f"{corners} sharper than R_min: this planner's path is not smoothed "
            "(smoothing = none), so every turn stays a sharp corner."
        )
    # A cut a reversal would need is unbounded: null in the record.
    squeezed = [c for c in bad if real(c["max_cut"]) < real(c["required_cut"])]
    crowded = [c for c in bad if real(c["max_cut"]) >= real(c["required_cut"])]
    are = "is" if n == 1 else "are"
    if mode == "paper":
        parts = [
            f"Why {corners} {are} sharper than R_min: the paper's smoothing (§3.5) rounds "
            "the corners sharpest first, each with the largest Bézier cut its obstacles and "
            "the still-free part of its legs allow, and checks the turning radius only "
            "afterwards."
        ]
    else:
        parts = [f"Why {corners} {are} sharper than R_min:"]
    if crowded:
        left = sum(1 for c in crowded if c["cut"] <= 0)
        how = "left sharp" if left == len(crowded) else "left sharp or cut too small"
        parts.append(
            f"{_count(crowded)} a neighbouring corner's cut had already used the leg "
            f"they share, so {'it was' if len(crowded) == 1 else 'they were'} {how}."
        )
    if squeezed:
        parts.append(
            f"{_count(squeezed)} obstacles or short legs leave less room than R_min needs."
        )
    if mode == "paper":
        parts.append(
            "The default smoothing (optimal) chooses all cuts together, each at least what "
            "R_min needs where there is room."
        )
    return " ".join(parts)


def _count(corners: Sequence[Any]) -> str:
    return "At 1 corner," if len(corners) == 1 else f"At {len(corners)} corners,"


def _draw_ends(ax: Axes, scenario: Scenario) -> list[Any]:
    s, g = scenario.start, scenario.goal
    ax.plot(*s, marker="o", markersize=10, color="#43a047", markeredgecolor="black", zorder=9)
    ax.plot(*g, marker="*", markersize=16, color="#fdd835", markeredgecolor="black", zorder=9)
    return [
        Line2D(
            [],
            [],
            linestyle="none",
            marker="o",
            markersize=10,
            color="#43a047",
            markeredgecolor="black",
            label=f"start ({s[0]:g}, {s[1]:g})",
        ),
        Line2D(
            [],
            [],
            linestyle="none",
            marker="*",
            markersize=16,
            color="#fdd835",
            markeredgecolor="black",
            label=f"goal ({g[0]:g}, {g[1]:g})",
        ),
    ]


def title(scenario: Scenario, result: Result | None = None) -> str:
    """The figure title: planner, length and time (or the scenario when there is no result)."""
    if result is None:
        info = scenario.world_info()
        name = scenario.name or "scenario"
        return f"{name}\n{_RHO} = {info['rho']:.4f}, R_min = {info['min_turn_radius']:g} m"
    t = result.timing["total"]
    head = f"{planner_label(result.planner)} (seed {result.seed})"
    if result.ok:
        head += f": length {result.length:.2f} m in {_seconds(t)}"
    else:
        head += f": no path ({result.status}) after {_seconds(t)}"
    curv = "curvature ok" if result.curvature_ok else "curvature NOT ok"
    tail = [f"{_RHO} = {result.rho:.4f}"]
    # Rounds belong to the planners that widen a corridor (they record its widths).
    if result.stats.get("round_widths"):
        rounds = result.stats.get("rounds", 0)
        tail.insert(0, f"{rounds} round{'s' if rounds != 1 else ''}")
    if result.ok:
        tail.append(f"{curv} (R_min {result.min_turn_radius:g} m)")
    return head + "\n" + ", ".join(tail)


def _seconds(t: float) -> str:
    return f"{t * 1e3:.1f} ms" if t < 1.0 else f"{t:.2f} s"


def figure(
    scenario: Scenario, result: Result | None = None, *, size: Sequence[float] = (11.0, 7.5)
) -> Figure:
    """A figure of ``scenario`` with ``result`` over it, legend on the right."""
    fig = Figure(figsize=tuple(size), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    handles = draw(ax, scenario, result)
    ax.set_title(title(scenario, result), fontsize=11)
    ax.legend(
        handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8.5, frameon=False
    )
    note = None if result is None else corner_note(result)
    if note is not None:
        ax.text(
            1.03, 0.0, textwrap.fill(note, 46), transform=ax.transAxes, ha="left", va="bottom",
            fontsize=8, linespacing=1.3,
            bbox={"boxstyle": "round", "facecolor": "#fafafa", "edgecolor": "#9e9e9e"},
        )  # fmt: skip
    return fig


def save(
    path: PathLike,
    scenario: Scenario,
    result: Result | None = None,
    *,
    dpi: float = 110,
    size: Sequence[float] = (11.0, 7.5),
) -> None:
    """Draw ``scenario`` (and ``result``) and write the picture to ``path`` (format by
    suffix: png, svg, pdf)."""
    fig = figure(scenario, result, size=size)
    try:
        _io.save_figure(fig, _io.prepare_output(path), dpi)
    except _io.DocumentError as e:
        raise ScenarioError(str(e)) from None
    except OSError as e:
        raise ScenarioError(f"{path}: cannot write ({e.strerror or e})") from None
    except ValueError as e:
        # matplotlib names the formats it knows when the suffix is none of them.
        raise ScenarioError(f"{path}: {e}") from None


def has_display() -> bool:
    """Whether a window can be opened here: a display (macOS or Windows, or ``DISPLAY`` /
    ``WAYLAND_DISPLAY`` set) and an interactive matplotlib backend to draw on it."""
    import os
    import sys

    if sys.platform not in ("darwin", "win32") and not (
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    ):
        return False
    import matplotlib

    # Resolving the backend falls back to Agg (non-interactive) when no GUI toolkit loads.
    return matplotlib.get_backend().lower() not in _FILE_BACKENDS


def show(
    scenario: Scenario, result: Result | None = None, *, size: Sequence[float] = (11.0, 7.5)
) -> None:
    """Draw ``scenario`` (and ``result``) in a window and wait until it is closed."""
    from matplotlib import pyplot as plt

    fig = plt.figure(figsize=tuple(size), layout="constrained")
    ax = fig.add_subplot()
    handles = draw(ax, scenario, result)
    ax.set_title(title(scenario, result), fontsize=11)
    ax.legend(
        handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8.5, frameon=False
    )
    plt.show()


def png(
    scenario: Scenario,
    result: Result | None = None,
    *,
    dpi: float = 72,
    size: Sequence[float] = (9.0, 6.0),
) -> bytes:
    """The picture of :func:`save` as PNG bytes, 648 x 432 pixels by default (what
    ``Scenario._repr_png_`` and ``Result._repr_png_`` show in Jupyter)."""
    buffer = io.BytesIO()
    figure(scenario, result, size=size).savefig(buffer, format="png", dpi=dpi)
    return buffer.getvalue()


# --- benchmark charts (mrrt.bench) ---------------------------------------------------------


def _chart(size: Sequence[float]) -> tuple[Figure, Axes]:
    fig = Figure(figsize=tuple(size), layout="constrained")
    FigureCanvasAgg(fig)
    return fig, fig.add_subplot()


def _write(fig: Figure, path: PathLike, dpi: float) -> None:
    try:
        _io.save_figure(fig, _io.prepare_output(path), dpi)
    except _io.DocumentError as e:
        raise ScenarioError(str(e)) from None
    except OSError as e:
        raise ScenarioError(f"{path}: cannot write ({e.strerror or e})") from None


def strips(
    path: PathLike,
    groups: Sequence[str],
    series: dict[str, Sequence[Sequence[float]]],
    *,
    ylabel: str,
    title: str,
    log: bool = False,
    reference: Sequence[float] | None = None,
    reference_label: str = "reference",
    zoom: Sequence[str] = (),
    dpi: float = 110,
) -> None:
    """Spread per group and series: for each entry of ``groups`` (e.g. maps) and each series
    (e.g. planners; ``{name: one sequence of runs per group}``) every run as a point, the
    interquartile range as a box and the median as a bar across it. Non-finite values are
    left out and counted under the group as failed runs. ``reference`` (one value per group,
    e.g. the exact optimum) is a level bar across its group. ``zoom`` names series drawn again
    in a second panel below, on their own scale (differences small next to the others').
    Nothing joins one group to the next: the groups are categories, not a scale."""
    panels = 2 if zoom else 1
    fig = Figure(figsize=(10.0, 5.0 + 3.5 * (panels - 1)), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(panels, 1, squeeze=False)[:, 0]
    colors = {name: colormaps["tab10"](k) for k, name in enumerate(series)}
    handles, failed = _strip_panel(axes[0], groups, series, colors, reference, reference_label)
    if zoom:
        part = {name: series[name] for name in zoom}
        _strip_panel(axes[1], groups, part, colors, reference, reference_label)
        axes[1].set_title(f"the same, {' and '.join(zoom)} only", fontsize=9.5)
    handles += [
        Line2D([], [], color="black", linewidth=2.0, label="median"),
        Patch(facecolor="#e0e0e0", edgecolor="#616161", label="interquartile range (25-75%)"),
        Line2D([], [], linestyle="none", marker="o", markersize=3.5, color="#616161",
               alpha=0.7, label="one run"),
    ]  # fmt: skip
    labels = [
        name if g not in failed else name + "\n" + "\n".join(failed[g])
        for g, name in enumerate(groups)
    ]
    for ax in axes:
        ax.set_xticks(np.arange(len(groups), dtype=float), labels)
        ax.set_xlim(-0.5, len(groups) - 0.5)
        for g in range(1, len(groups)):
            ax.axvline(g - 0.5, color="#bdbdbd", linewidth=0.6, zorder=0)
        if log:
            ax.set_yscale("log")
        ax.set_ylabel(ylabel)
        ax.grid(True, axis="y", which="major", linewidth=0.4, alpha=0.7, zorder=0)
        ax.grid(True, axis="y", which="minor", linewidth=0.2, alpha=0.4, zorder=0)
    axes[0].set_title(title, fontsize=11)
    axes[0].legend(handles=handles, fontsize=8.5, frameon=False, loc="upper left",
                   bbox_to_anchor=(1.01, 1.0))  # fmt: skip
    _write(fig, path, dpi)


def _strip_panel(
    ax: Axes,
    groups: Sequence[str],
    series: dict[str, Sequence[Sequence[float]]],
    colors: dict[str, Any],
    reference: Sequence[float] | None,
    reference_label: str,
) -> tuple[list[Any], dict[int, list[str]]]:
    """One panel of :func:`strips`; returns the legend handles and the failed runs per group."""
    width = 0.8 / max(1, len(series))
    rng = np.random.default_rng(0)  # the points' horizontal spread only
    handles: list[Any] = []
    failed: dict[int, list[str]] = {}
    for k, (name, per_group) in enumerate(series.items()):
        color = colors[name]
        for g, values in enumerate(per_group[: len(groups)]):
            v = np.asarray(values, dtype=float)
            ok = v[np.isfinite(v)]
            if ok.size < v.size:
                failed.setdefault(g, []).append(f"{name}: {v.size - ok.size} of {v.size} failed")
            if ok.size == 0:
                continue
            x = g - 0.4 + width * (k + 0.5)
            q1, med, q3 = np.percentile(ok, [25, 50, 75])
            ax.add_patch(
                Rectangle((x - 0.4 * width, q1), 0.8 * width, q3 - q1, facecolor=(*color[:3], 0.2),
                          edgecolor=color, linewidth=1.2, zorder=2)
            )  # fmt: skip
            jitter = rng.uniform(-0.3 * width, 0.3 * width, ok.size)
            ax.plot(x + jitter, ok, linestyle="none", marker="o", markersize=2.6, alpha=0.55,
                    color=color, markeredgewidth=0, zorder=3)  # fmt: skip
            ax.plot([x - 0.45 * width, x + 0.45 * width], [med, med], color="black",
                    linewidth=2.0, solid_capstyle="butt", zorder=4)  # fmt: skip
        handles.append(Patch(facecolor=(*color[:3], 0.2), edgecolor=color, label=name))
    if reference is not None:
        ref = np.asarray(reference, dtype=float)
        g = np.arange(len(ref), dtype=float)
        ax.hlines(ref, g - 0.45, g + 0.45, colors="#2e7d32", linewidth=1.4, linestyles="--",
                  zorder=5)  # fmt: skip
        handles.append(
            Line2D([], [], color="#2e7d32", linewidth=1.4, linestyle="--", label=reference_label)
        )
    return handles, failed


def distributions(
    path: PathLike,
    panels: dict[str, dict[str, Sequence[float]]],
    *,
    xlabel: str,
    title: str,
    log: bool = False,
    reference: float | None = None,
    dpi: float = 110,
) -> None:
    """Horizontal box plots, one panel per entry of ``panels`` (e.g. map families), one box
    per planner (``{planner: values}``; non-finite values are left out and counted beside the
    box as failed runs); ``reference`` draws a vertical line (e.g. ratio 1)."""
    names = list(panels)
    cols = min(2, max(1, len(names)))
    rows = math.ceil(len(names) / cols)
    tallest = max((len(p) for p in panels.values()), default=1)
    fig = Figure(figsize=(7.0 * cols, (0.28 * tallest + 1.3) * rows), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(rows, cols, squeeze=False)
    for ax, name in zip(axes.flat, names):
        labels = list(panels[name])[::-1]  # first planner on top
        data = [np.asarray(panels[name][k], dtype=float) for k in labels]
        finite = [d[np.isfinite(d)] for d in data]
        for i, f in enumerate(finite, start=1):
            _box(ax, i, f)
        ax.set_yticks(range(1, len(labels) + 1), labels)
        ax.set_ylim(0.4, len(labels) + 0.6)
        for i, (d, f) in enumerate(zip(data, finite), start=1):
            missing = d.size - f.size
            if missing:
                ax.annotate(
                    f"{missing} of {d.size} failed",
                    (1.0, i),
                    xycoords=("axes fraction", "data"),
                    xytext=(-3, 0),
                    textcoords="offset points",
                    ha="right",
                    va="center",
                    fontsize=7.5,
                    color="#c62828",
                    bbox={"facecolor": "white", "edgecolor": "none", "alpha": 0.85, "pad": 1},
                )
        if reference is not None:
            ax.axvline(reference, color="#2e7d32", linewidth=0.8, linestyle="--")
        if log:
            ax.set_xscale("log")
        ax.set_title(name, fontsize=10)
        ax.set_xlabel(xlabel)
        ax.tick_params(axis="y", labelsize=8)
        ax.grid(True, axis="x", which="both", linewidth=0.3, alpha=0.6)
    for ax in list(axes.flat)[len(names) :]:
        ax.set_visible(False)
    fig.suptitle(title, fontsize=11)
    _write(fig, path, dpi)


def _box(ax: Axes, y: float, values: np.ndarray) -> None:
    """One horizontal box at height ``y``: quartiles, median, whiskers to the farthest values
    within 1.5 IQR of the box, the rest as points. (Drawn from primitives: Axes.boxplot reads
    every rcParam, which makes matplotlib import pyplot to resolve the backend.)"""
    if values.size == 0:
        return
    q1, med, q3 = np.percentile(values, [25, 50, 75])
    iqr = q3 - q1
    inside = values[(values >= q1 - 1.5 * iqr) & (values <= q3 + 1.5 * iqr)]
    lo, hi = float(inside.min()), float(inside.max())
    h = 0.5
    ax.add_patch(
        Rectangle((q1, y - h / 2), q3 - q1, h, facecolor="#e3f2fd", edgecolor="black", lw=0.8)
    )
    ax.plot([med, med], [y - h / 2, y + h / 2], color="#c62828", linewidth=1.6)
    ax.plot([lo, q1], [y, y], [q3, hi], [y, y], color="black", linewidth=0.8)
    ax.plot(
        [lo, lo], [y - h / 4, y + h / 4], [hi, hi], [y - h / 4, y + h / 4], color="black", lw=0.8
    )
    out = values[(values < lo) | (values > hi)]
    if out.size:
        ax.plot(out, np.full(out.size, y), linestyle="none", marker="o", markersize=3,
                markerfacecolor="none", markeredgecolor="black")  # fmt: skip


def scaling(
    path: PathLike,
    x: Sequence[float],
    series: dict[str, Sequence[float]],
    *,
    xlabel: str,
    ylabel: str,
    title: str,
    dpi: float = 110,
) -> None:
    """Lines on log-log axes, one per series, with a marker at each measured point."""
    fig, ax = _chart((7.5, 5.0))
    for name, y in series.items():
        ax.plot(x, y, marker="o", label=name)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=11)
    ax.grid(True, which="both", linewidth=0.3, alpha=0.6)
    ax.legend(fontsize=9, frameon=False)
    _write(fig, path, dpi)
