"""The independent check of a simulation log (:meth:`mrrt.SimLog.check`).

The driven trajectory against everything the scenario says, with :mod:`mrrt.timecheck`
(numpy only, no code shared with the core): the node's disk against each moving obstacle,
recomputed from the scenario's motion spec at the log's sample times, against the static
obstacles and nodes, and against the walls; conservative between samples. A contact with a
moving obstacle during which the node did not move at all is *unavoidable* (it was rammed
while stopped); any other is *avoidable*.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import timecheck
from .api import ScenarioError


@dataclass(frozen=True)
class SimCheck:
    """What :meth:`SimLog.check` found: every :class:`~mrrt.timecheck.Contact` of the node
    (track 0) with a moving obstacle (``pair``, ``j`` = 1 + obstacle index), a static disk or
    the walls, split into ``avoidable`` ones and ``unavoidable`` ones (a moving obstacle
    reaching the node while it stood still for the whole contact); and
    ``obstacle_deviation``, the largest distance (m) between the obstacle positions in the log
    and the ones recomputed here from the scenario's motion spec."""

    avoidable: list[timecheck.Contact] = field(default_factory=list)
    unavoidable: list[timecheck.Contact] = field(default_factory=list)
    obstacle_deviation: float = 0.0

    @property
    def ok(self) -> bool:
        """No avoidable contact, and the log's obstacles where the scenario puts them."""
        return not self.avoidable and self.obstacle_deviation <= 1e-6

    def verdict(self) -> str:
        """One line: ``ok`` or ``FAIL`` and why."""
        parts = []
        if self.avoidable:
            c = self.avoidable[0]
            parts.append(
                f"{len(self.avoidable)} avoidable contact(s), first {_what(c)} in "
                f"[{c.t0:.2f}, {c.t1:.2f}] s (clearance >= {c.lower_bound_clearance:.3f} m)"
            )
        if self.obstacle_deviation > 1e-6:
            parts.append(f"logged obstacles off by up to {self.obstacle_deviation:.3g} m")
        if parts:
            return "FAIL: " + "; ".join(parts)
        extra = f", {len(self.unavoidable)} unavoidable (node stopped)" if self.unavoidable else ""
        return "ok: no avoidable contact" + extra


def _what(c: timecheck.Contact) -> str:
    if c.kind == "pair":
        return f"with moving obstacle {c.j - 1}"
    if c.kind == "static":
        return f"with static disk {c.j}"
    if c.kind == "cell":
        return "with a blocked cell of the grid"
    if c.kind == "polygon":
        return "with a polygon"
    return "with the walls"


def check_log(
    t: np.ndarray,
    xy: np.ndarray,
    obstacles: np.ndarray,
    log_speed: float,
    scenario: Mapping[str, Any],
) -> SimCheck:
    """Check the trajectory (``t`` (n,), ``xy`` (n, 2)) of a log whose moving obstacles were
    logged at ``obstacles`` (n, k, 2), in the scenario dict ``scenario``. The node's disk has
    the scenario robot's radius; its speed bound is the larger of the speed it drove at (the
    log's ``log_speed``; the scenario robot's when the log does not say, ``nan``) and the
    fastest chord between samples, and zero between two samples at one place (the node stood
    still). The scenario's own speed is not used when the log gives one: a run with ``--set
    speed`` drives at that speed, and a bound 100 times too large would report contacts the
    node never came near."""
    robot = scenario.get("robot") or {}
    radius = float(robot.get("radius", 0.2))
    chord = np.linalg.norm(np.diff(xy, axis=0), axis=1) / np.diff(t)
    driven = log_speed if math.isfinite(log_speed) else float(robot.get("speed", 1.0))
    speeds = [driven, float(chord.max()) if chord.size else 0.0]
    try:
        moving = timecheck.moving_obstacle_tracks(scenario, t)
    except ValueError as e:
        raise ScenarioError(str(e)) from None
    recomputed = np.stack([m[1] for m in moving], axis=1) if moving else obstacles
    if recomputed.shape != obstacles.shape:
        raise ScenarioError(
            f"obstacle_positions: the log has {obstacles.shape[1]} moving obstacles, "
            f"the scenario {len(moving)}"
        )
    deviation = float(np.max(np.abs(recomputed - obstacles), initial=0.0))
    # The node drives at its speed or stands still: where two samples are at one place, it
    # did not move between them.
    held = np.all(np.diff(xy, axis=0) == 0.0, axis=1)
    node_speed = np.where(held, 0.0, max(speeds))
    contacts = timecheck.check_tracks(
        [(t, xy, radius, node_speed), *moving],
        static_disks=timecheck.static_disks(scenario),
        grid=timecheck.static_grid(scenario),
        polygons=timecheck.static_polygons(scenario),
        bounds=scenario["bounds"],
        pairs="first",
        static_for=[0],
        bounds_for=[0],
    )
    avoidable, unavoidable = [], []
    for c in contacts:
        (unavoidable if c.kind == "pair" and _still(t, xy, c.t0, c.t1) else avoidable).append(c)
    return SimCheck(avoidable, unavoidable, deviation)


def _still(t: np.ndarray, xy: np.ndarray, t0: float, t1: float) -> bool:
    """Whether the node did not move during [t0, t1] (all samples there, and the ones
    bounding the span, at one place)."""
    lo = max(int(np.searchsorted(t, t0, side="right")) - 1, 0)
    hi = min(int(np.searchsorted(t, t1, side="left")), len(t) - 1)
    span = xy[lo : hi + 1]
    return bool(np.all(np.abs(span - span[0]) <= 1e-9))
