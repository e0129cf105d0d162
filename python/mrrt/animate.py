"""Animations of simulation logs (``mrrt simulate --gif/--mp4``): plot's sibling for moving
pictures, drawn the same way (a bare Agg :class:`~matplotlib.figure.Figure`, no pyplot).

Each frame shows the static map (:func:`mrrt.plot.draw`), the moving obstacles where the log
has them, each with a faint segment to where it will be one prediction horizon later at its
current velocity (what the node predicts), the node as a disk with a heading arrow, the trail
it drove, the plan in force, a cross where each replan happened (with a caption, reason and
latency, for a second after it), the time in the corner and the outcome at the end.

Frames are rendered by blitting (the static map drawn once); GIFs are written with Pillow
(always there, matplotlib needs it), MP4s by piping the frames to ffmpeg (needs it on PATH).
"""

from __future__ import annotations

import math
import shutil
import subprocess
import textwrap
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, FancyArrowPatch
from PIL import Image

from . import io as _io
from . import plot
from ._convert import PathLike
from ._core import ScenarioError
from ._text import count
from .scenario import Scenario, scenario_dict
from .sim import SimLog

_MOVING = "#1e88e5"
_NODE = "#d81b60"
_TRAIL = "#5d4037"
_PLAN = "#c62828"
_REPLAN = "#ff6f00"
_OUTCOME_COLOR = {"reached": "#2e7d32", "collision": "#b71c1c", "timeout": "#e65100"}
_CAPTION = "#ffe0b2"
_FLASH_S = 1.0  # seconds a replan caption stays up


def has_ffmpeg() -> bool:
    """Whether MP4s can be written (ffmpeg on PATH)."""
    return shutil.which("ffmpeg") is not None


def frame_times(log: SimLog, max_frames: int = 200) -> np.ndarray:
    """The sample times drawn: at most ``max_frames``, evenly spread, the last one included,
    and the sample at each replan kept so that every replan is seen when it happens (when
    there are more replans than frames, an evenly spread share of them)."""
    n = len(log.t)
    picks = np.linspace(0, n - 1, min(max_frames, n)).round().astype(int)
    at_replans = np.unique(np.searchsorted(log.t, [r["t"] for r in log.replans]).clip(0, n - 1))
    keep = np.union1d(picks, at_replans)
    if len(keep) > max_frames:  # make room: fewer evenly spread frames (and replans if need be)
        if len(at_replans) > max_frames - 2:
            thin = np.linspace(0, len(at_replans) - 1, max_frames - 2).round().astype(int)
            at_replans = at_replans[thin]
        picks = np.linspace(0, n - 1, max_frames - len(at_replans)).round().astype(int)
        keep = np.union1d(picks, at_replans)
    return log.t[keep]


class _Scene:
    """The artists of one animation, updated in place from frame to frame."""

    def __init__(self, fig: Figure, log: SimLog, scenario: Mapping[str, Any]) -> None:
        self.log = log
        ax = fig.add_subplot()
        self.ax = ax
        static = {k: v for k, v in scenario.items() if k != "moving_obstacles"}
        plot.draw(ax, Scenario.from_dict(static))
        x0, y0, x1, y1 = (float(b) for b in scenario["bounds"])
        self.size = max(x1 - x0, y1 - y0)
        moving = scenario.get("moving_obstacles") or []
        radii = [float(m["radius"]) for m in moving]
        if len(radii) != log.obstacles.shape[1]:
            raise ScenarioError(
                f"moving_obstacles: the scenario has {len(radii)}, the log "
                f"{log.obstacles.shape[1]}: animate a log with the scenario it was made on"
            )
        self.discs = [Circle((0, 0), r) for r in radii]
        ax.add_collection(
            coll := PatchCollection(
                self.discs, facecolor=_MOVING, edgecolor="#0d47a1", alpha=0.75, zorder=6
            )
        )
        self.disc_coll = coll
        self.horizon = float(log.config.get("horizon_s", 3.0))
        self.ahead = LineCollection([], colors=_MOVING, linewidths=1.0, alpha=0.35, zorder=5)
        ax.add_collection(self.ahead)
        robot = scenario.get("robot") or {}
        # To scale, but never smaller than a readable dot.
        self.node = Circle((0, 0), max(float(robot.get("radius", 0.2)), 0.008 * self.size))
        self.node.set(facecolor=_NODE, edgecolor="black", linewidth=0.6, zorder=10)
        ax.add_patch(self.node)
        self.arrow = FancyArrowPatch(
            (0, 0), (1, 1), arrowstyle="-|>", mutation_scale=9, color=_NODE, zorder=9
        )
        ax.add_patch(self.arrow)
        (self.trail,) = ax.plot([], [], color=_TRAIL, linewidth=1.2, zorder=7)
        (self.plan,) = ax.plot([], [], color=_PLAN, linewidth=1.4, linestyle="--", zorder=7)
        (self.marks,) = ax.plot(
            [], [], linestyle="none", marker="X", markersize=6, color=_REPLAN, zorder=8,
            markeredgecolor="black", markeredgewidth=0.5,
        )  # fmt: skip
        self.clock = ax.text(
            0.02, 0.98, "", transform=ax.transAxes, va="top", ha="left", fontsize=9,
            family="monospace", bbox={"facecolor": "white", "alpha": 0.8, "edgecolor": "none"},
            zorder=12,
        )  # fmt: skip
        # Beside the map, under the legend, so that it hides nothing.
        self.caption = ax.text(
            1.03, 0.05, "", transform=ax.transAxes, va="bottom", ha="left", fontsize=8,
            zorder=12, bbox={"facecolor": _CAPTION, "edgecolor": _REPLAN, "alpha": 0.95},
        )  # fmt: skip
        self.banner = ax.text(
            0.5, 0.5, "", transform=ax.transAxes, va="center", ha="center", fontsize=18,
            weight="bold", zorder=13, visible=False,
            bbox={"facecolor": "white", "alpha": 0.85, "edgecolor": "none"},
        )  # fmt: skip
        self.replan_t = np.array([r["t"] for r in log.replans], dtype=float)
        self.replan_xy = np.array([log.position_at(t) for t in self.replan_t]).reshape(-1, 2)
        fig.legend(
            handles=[
                Line2D([], [], marker="o", ls="none", color=_MOVING, label="moving obstacle"),
                Line2D([], [], color=_MOVING, alpha=0.35, label=f"its next {self.horizon:g} s"),
                Line2D([], [], marker="o", linestyle="none", color=_NODE, label="robot"),
                Line2D([], [], color=_TRAIL, label="driven"),
                Line2D([], [], color=_PLAN, linestyle="--", label="current plan"),
                Line2D([], [], marker="X", linestyle="none", color=_REPLAN, label="replan"),
            ],
            loc="outside right upper", fontsize=7.5, frameon=False,
        )  # fmt: skip
        ax.set_title(_title(log), fontsize=10)
        self.moving = [
            self.ahead, self.disc_coll, self.trail, self.plan, self.marks, self.node,
            self.arrow, self.clock, self.caption, self.banner,
        ]  # fmt: skip

    def update(self, t: float, final: bool) -> None:
        log = self.log
        i = int(np.clip(np.searchsorted(log.t, t, side="right") - 1, 0, len(log.t) - 1))
        # Moving obstacles and where they head (finite difference of the logged positions).
        pos = log.obstacles[i]
        for disc, p in zip(self.discs, pos):
            disc.center = (float(p[0]), float(p[1]))
        self.disc_coll.set_paths(self.discs)
        if len(pos):
            j = max(i - 1, 0)
            dt = log.t[i] - log.t[j]
            vel = (pos - log.obstacles[j]) / dt if dt > 0 else np.zeros_like(pos)
            self.ahead.set_segments(np.stack([pos, pos + vel * self.horizon], axis=1))
        # The node, its heading, its trail and its plan.
        x, y = log.xy[i]
        self.node.center = (float(x), float(y))
        arrow = 0.04 * self.size
        head = (x + arrow * math.cos(log.theta[i]), y + arrow * math.sin(log.theta[i]))
        self.arrow.set_positions((float(x), float(y)), head)
        self.trail.set_data(log.xy[: i + 1, 0], log.xy[: i + 1, 1])
        pieces = log.plan_at(log.t[i])
        if pieces:
            pts = np.concatenate([p.eval(np.linspace(0, 1, 12)) for p in pieces])
            self.plan.set_data(pts[:, 0], pts[:, 1])
        else:
            self.plan.set_data([], [])
        done = self.replan_t <= log.t[i] + 1e-9
        self.marks.set_data(self.replan_xy[done, 0], self.replan_xy[done, 1])
        self.clock.set_text(
            f"t = {log.t[i]:6.1f} s\nreplans {int(done.sum())}\nu = {log.u[i]:+.2f} rad/s"
        )
        recent = np.flatnonzero(done & (self.replan_t > log.t[i] - _FLASH_S))
        if recent.size:
            r = log.replans[int(recent[-1])]
            result = f"\nresult: {r['result']}" if r.get("result") else ""
            self.caption.set_text(
                f"replan at {r['t']:.1f} s\n{textwrap.fill(r['reason'], 30)}\n"
                f"latency {r['latency_s'] * 1e3:.2f} ms{result}"
            )
            self.caption.set_visible(True)
        else:
            self.caption.set_visible(False)
        if final:
            self.banner.set_text(log.outcome.upper())
            self.banner.set_color(_OUTCOME_COLOR.get(log.outcome, "#424242"))
            self.banner.set_visible(True)
        else:
            self.banner.set_visible(False)


def _title(log: SimLog) -> str:
    name = plot.planner_label(log.planner or "?")
    st = log.stats()
    tail = f"time to goal {st['time_to_goal']:.1f} s" if log.reached else log.outcome
    return f"{name} (seed {log.seed}): {tail}, {count(int(st['replans']), 'replan')}"


def _figure(
    log: SimLog, scenario: Mapping[str, Any], size: Sequence[float] | None
) -> tuple[Figure, _Scene]:
    if size is None:  # 8.4 inches wide (the legend on the right), as tall as the map needs
        x0, y0, x1, y1 = (float(b) for b in scenario["bounds"])
        size = (8.4, min(max(5.2 * (y1 - y0) / (x1 - x0) + 1.2, 3.4), 7.5))
    fig = Figure(figsize=tuple(size), layout="constrained")
    FigureCanvasAgg(fig)
    return fig, _Scene(fig, log, scenario)


def _scenario_of(log: SimLog, scenario: Any) -> Mapping[str, Any]:
    if scenario is not None:
        return scenario_dict(scenario)
    data = log.to_dict().get("scenario")
    if data is None:
        raise ScenarioError("scenario: this log holds none; pass the scenario it was made on")
    return data


def animate(
    path: PathLike,
    log: SimLog,
    scenario: Scenario | Mapping[str, Any] | None = None,
    *,
    max_frames: int = 200,
    fps: float = 10.0,
    dpi: float = 72,
    size: Sequence[float] | None = None,
    hold: int = 10,
) -> Path:
    """Write the animation of ``log`` to ``path``: GIF by a ``.gif`` suffix, MP4 by
    ``.mp4`` (needs ffmpeg). At most ``max_frames`` frames plus ``hold`` copies of the last
    (with the outcome), at ``fps``. ``scenario`` defaults to the one the log holds."""
    target = Path(path)
    suffix = target.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise ScenarioError(f"{path}: an animation is a .gif or an .mp4, got {suffix or 'none'!r}")
    if suffix == ".mp4" and not has_ffmpeg():
        raise ScenarioError(f"{path}: writing MP4 needs ffmpeg on PATH (a .gif does not)")
    if not (isinstance(max_frames, int) and max_frames >= 2):
        raise ScenarioError(f"max_frames: must be an integer >= 2, got {max_frames!r}")
    try:
        target = _io.prepare_output(target)
    except _io.DocumentError as e:
        raise ScenarioError(str(e)) from None
    fig, scene = _figure(log, _scenario_of(log, scenario), size)
    times = frame_times(log, max_frames)
    frames = _frames(fig, scene, times, max(hold, 1), dpi)
    if suffix == ".gif":
        first = next(frames)
        palette = _palette(first)
        # One palette for every frame: mapping to it is fast, an adaptive one per frame is not.
        images = [im.quantize(palette=palette, dither=Image.Dither.NONE) for im in (first, *frames)]
        images[0].save(
            target,
            save_all=True,
            append_images=images[1:],
            duration=round(1000.0 / fps),
            loop=0,
            optimize=False,
        )
    else:
        _ffmpeg(target, frames, fps)
    return target


def _frames(
    fig: Figure, scene: _Scene, times: np.ndarray, hold: int, dpi: float
) -> Iterator[Image.Image]:
    """The frames as RGB images: the static map is drawn once (layout included), each frame
    restores it and draws only the artists that move (blitting)."""
    fig.set_dpi(dpi)
    for a in scene.moving:
        a.set_animated(True)
    canvas = fig.canvas
    canvas.draw()
    fig.set_layout_engine("none")
    background = canvas.copy_from_bbox(fig.bbox)
    size = canvas.get_width_height()
    last = len(times) - 1
    for k in range(len(times) + hold):
        if k <= last:
            scene.update(float(times[k]), final=False)
        elif k == last + 1:
            scene.update(float(times[last]), final=True)
        canvas.restore_region(background)
        for a in scene.moving:
            fig.draw_artist(a)
        yield Image.frombuffer("RGBA", size, bytes(canvas.buffer_rgba())).convert("RGB")


def _palette(first: Image.Image) -> Image.Image:
    """A 255-colour palette from the first frame and swatches of every colour that may appear
    only later (captions, banners)."""
    colors = [_MOVING, _NODE, _TRAIL, _PLAN, _REPLAN, _CAPTION, *_OUTCOME_COLOR.values()]
    swatch = Image.new("RGB", (first.width, first.height + 12), "white")
    swatch.paste(first, (0, 0))
    for k, c in enumerate(colors):
        swatch.paste(c, (12 * k, first.height, 12 * k + 12, first.height + 12))
    return swatch.quantize(colors=255, method=Image.Quantize.MEDIANCUT)


def _ffmpeg(target: Path, frames: Iterator[Image.Image], fps: float) -> None:
    first = next(frames)
    w, h = first.size
    cmd = [
        "ffmpeg", "-v", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", f"{w}x{h}",
        "-r", f"{fps:g}", "-i", "-", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2",
        "-pix_fmt", "yuv420p", str(target),
    ]  # fmt: skip
    proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stderr=subprocess.PIPE)
    assert proc.stdin is not None
    try:
        for im in (first, *frames):
            proc.stdin.write(im.tobytes())
        proc.stdin.close()
    except BrokenPipeError:
        pass
    err = proc.stderr.read().decode(errors="replace") if proc.stderr else ""
    if proc.wait() != 0:
        raise ScenarioError(f"{target}: ffmpeg failed: {err.strip().splitlines()[-1:]}")


def snapshot(
    path: PathLike,
    log: SimLog,
    t: float,
    scenario: Scenario | Mapping[str, Any] | None = None,
    *,
    dpi: float = 72,
    size: Sequence[float] | None = None,
) -> Path:
    """One frame of the animation, at time ``t``, as a picture (png, svg, pdf)."""
    fig, scene = _figure(log, _scenario_of(log, scenario), size)
    scene.update(float(t), final=t >= log.t[-1])
    try:
        target = _io.prepare_output(path)
        fig.savefig(target, dpi=dpi)
    except _io.DocumentError as e:
        raise ScenarioError(str(e)) from None
    return target
