"""The independent in-time collision check: timed disk tracks against each other, against
static disks, against the blocked cells of an occupancy grid and against the workspace walls.

Plain numpy over plain values. It shares no code with the Rust core (nor with the rest of this
package), so a bug in the core's moving-obstacle model or its time-indexed collision queries
cannot hide itself: moving obstacles are recomputed here from the scenario's motion spec
(:func:`moving_obstacle_tracks`), and a node's logged trajectory is checked against them at the
same instants, not against their swept area.

A *track* is a tuple ``(t, xy, radius, max_speed)``: sample times ``t`` (n,), increasing;
centres ``xy`` (n, 2); the disk's radius; and an upper bound of its speed between samples
(metres per second): one number, or one per sample interval (n - 1,). Before its first
sample and after its last, a track is held still.

**Conservative between samples.** On an interval [t_k, t_{k+1}] of length dt, two disks whose
centres are d_k and d_{k+1} apart at its ends, moving at most v_i and v_j, are at every instant
at least ``(d_k + d_{k+1} - (v_i + v_j) * dt) / 2 - (r_i + r_j)`` apart (the largest gap the
speeds allow to be closed in the middle of the interval). A :class:`Contact` is reported
wherever that lower bound is negative, so a collision between samples is never missed; the
price is that a near miss closer than about ``(v_i + v_j) * dt / 2`` is reported too.

Two tracks are compared on the union of their time stamps. At a stamp that is not one of a
track's own, its position is interpolated linearly, and the interpolation may be off the true
position by up to ``sqrt(a (1 - a) (D^2 - L^2))`` (``a`` the fraction of the way through its own
interval, ``D = v dt`` the distance it may travel in it, ``L`` the distance it did); that amount
is taken off the distance, so the check stays conservative when tracks are sampled at different
instants. (Tracks sampled at the same instants, as a simulation log and the obstacle positions
recomputed at its sample times are, lose nothing.)

>>> import numpy as np
>>> t = np.array([0.0, 1.0, 2.0])
>>> a = (t, np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]), 0.2, 1.0)   # east along y = 0
>>> b = (t, np.array([[1.0, -1.0], [1.0, 0.0], [1.0, 1.0]]), 0.2, 1.0)  # north along x = 1
>>> [c.kind for c in check_tracks([a, b])]
['pair']
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Union

import numpy as np

Track = tuple[np.ndarray, np.ndarray, float, float]
Pairs = Union[str, Iterable[tuple[int, int]]]

__all__ = [
    "Contact",
    "Track",
    "cell_distance",
    "check_tracks",
    "moving_obstacle_tracks",
    "obstacle_positions",
    "static_disks",
    "static_grid",
    "static_polygons",
]


@dataclass(frozen=True)
class Contact:
    """A time span where a disk may touch or overlap something.

    ``kind`` is ``"pair"`` (track ``i`` against track ``j``), ``"static"`` (track ``i``
    against static disk ``j``), ``"cell"`` (a blocked cell of a grid), ``"polygon"`` (a
    polygon obstacle) or ``"bounds"`` (track ``i`` leaves the workspace); ``j`` is -1 but for
    the first two.
    [``t0``, ``t1``] is the union of the consecutive sample intervals where the lower bound of
    the clearance is negative, and ``lower_bound_clearance`` its smallest value there (metres;
    negative).
    """

    kind: str
    i: int
    j: int
    t0: float
    t1: float
    lower_bound_clearance: float


def _track(track: Sequence[Any], index: int) -> tuple[np.ndarray, np.ndarray, float, float]:
    try:
        t, xy, radius, max_speed = track
    except (TypeError, ValueError):
        raise ValueError(f"tracks[{index}]: must be a tuple (t, xy, radius, max_speed)") from None
    t = np.asarray(t, dtype=float).reshape(-1)
    xy = np.asarray(xy, dtype=float)
    if xy.ndim != 2 or xy.shape[1] != 2 or len(xy) != len(t) or len(t) == 0:
        raise ValueError(
            f"tracks[{index}]: xy must be an (n, 2) array with n = len(t) >= 1, "
            f"got t {t.shape} and xy {xy.shape}"
        )
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(xy))):
        raise ValueError(f"tracks[{index}]: t and xy must be finite")
    if np.any(np.diff(t) <= 0):
        raise ValueError(f"tracks[{index}]: t must be strictly increasing")
    radius = float(radius)
    if not (radius >= 0 and math.isfinite(radius)):
        raise ValueError(f"tracks[{index}]: radius must be finite and >= 0, got {radius}")
    speed = np.asarray(max_speed, dtype=float)
    if speed.ndim == 0:
        speed = np.full(max(len(t) - 1, 0), float(speed))
    if speed.shape != (max(len(t) - 1, 0),):
        raise ValueError(
            f"tracks[{index}]: max_speed must be a number or one per sample interval "
            f"({max(len(t) - 1, 0)}), got shape {speed.shape}"
        )
    if not (np.all(speed >= 0) and np.all(np.isfinite(speed))):
        raise ValueError(f"tracks[{index}]: max_speed must be finite and >= 0")
    return t, xy, radius, speed


def _speeds_at(t: np.ndarray, speed: np.ndarray, at: np.ndarray) -> np.ndarray:
    """The speed bound of a track on each interval of the stamps ``at`` (a refinement of the
    track's own stamps ``t``): its own interval's bound, zero outside its time span."""
    if len(at) < 2:
        return np.zeros(0)
    mid = (at[:-1] + at[1:]) / 2.0
    k = np.searchsorted(t, mid, side="right") - 1
    inside = (k >= 0) & (k < len(t) - 1)
    out = np.zeros(len(mid))
    out[inside] = speed[k[inside]]
    return out


def _resample(
    t: np.ndarray, xy: np.ndarray, speed: np.ndarray, at: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Positions at ``at`` (linear between samples, held outside them) and how far each may be
    from the true position (zero at the track's own stamps and outside its time span)."""
    pos = np.column_stack([np.interp(at, t, xy[:, 0]), np.interp(at, t, xy[:, 1])])
    err = np.zeros(len(at))
    if len(t) > 1:
        k = np.clip(np.searchsorted(t, at, side="right") - 1, 0, len(t) - 2)
        dt = t[k + 1] - t[k]
        a = np.clip((at - t[k]) / dt, 0.0, 1.0)
        travel = np.linalg.norm(xy[k + 1] - xy[k], axis=1)
        slack = np.maximum((speed[k] * dt) ** 2 - travel**2, 0.0)
        err = np.sqrt(a * (1.0 - a) * slack)
    return pos, err


def _spans(at: np.ndarray, bound: np.ndarray, kind: str, i: int, j: int) -> list[Contact]:
    """Contacts for the runs of consecutive intervals whose lower bound is negative."""
    bad = np.concatenate([[False], bound < 0, [False]])
    edges = np.flatnonzero(bad[1:] != bad[:-1])  # a run covers edges[2k] to edges[2k + 1] - 1
    out: list[Contact] = []
    for k, e in zip(edges[0::2].tolist(), (edges[1::2] - 1).tolist()):
        t1 = at[e + 1] if len(at) > e + 1 else at[e]
        low = float(np.min(bound[k : e + 1]))
        out.append(Contact(kind, i, j, float(at[k]), float(t1), low))
    return out


_CHUNK = 256


def _static_contacts(
    i: int, t: np.ndarray, xy: np.ndarray, r: float, v: np.ndarray, disks: np.ndarray
) -> list[Contact]:
    """Track ``i`` against every static disk, ``_CHUNK`` sample intervals at a time: a disk
    farther from a chunk's bounding box than the track can close within one interval cannot
    give a negative bound there and is skipped (the bound is computed exactly for the rest).
    Spans that meet at a chunk's end are joined, so the contacts are those of one pass over
    the whole track."""
    if len(t) == 1:
        gap = np.hypot(xy[0, 0] - disks[:, 0], xy[0, 1] - disks[:, 1]) - disks[:, 2] - r
        return [Contact("static", i, int(c), float(t[0]), float(t[0]), float(gap[c]))
                for c in np.flatnonzero(gap < 0)]  # fmt: skip
    step = v * np.diff(t)
    found: dict[int, list[Contact]] = {}
    for c0 in range(0, len(t) - 1, _CHUNK):
        c1 = min(c0 + _CHUNK, len(t) - 1)  # intervals c0 .. c1 - 1, samples c0 .. c1
        seg = xy[c0 : c1 + 1]
        lo, hi = seg.min(axis=0), seg.max(axis=0)
        dx = np.maximum(np.maximum(lo[0] - disks[:, 0], disks[:, 0] - hi[0]), 0.0)
        dy = np.maximum(np.maximum(lo[1] - disks[:, 1], disks[:, 1] - hi[1]), 0.0)
        reach = float(step[c0:c1].max())
        near = np.flatnonzero(np.hypot(dx, dy) - disks[:, 2] - r <= reach)
        if not len(near):
            continue
        block = disks[near]
        gap = (
            np.hypot(seg[:, None, 0] - block[None, :, 0], seg[:, None, 1] - block[None, :, 1])
            - block[None, :, 2]
            - r
        )
        bound = (gap[:-1] + gap[1:] - step[c0:c1, None]) / 2.0
        for c in np.flatnonzero(np.any(bound < 0, axis=0)):
            spans = found.setdefault(int(near[c]), [])
            for span in _spans(t[c0 : c1 + 1], bound[:, c], "static", i, int(near[c])):
                if spans and spans[-1].t1 == span.t0 and span.t0 == t[c0]:
                    last = spans.pop()
                    low = min(last.lower_bound_clearance, span.lower_bound_clearance)
                    span = Contact("static", i, last.j, last.t0, span.t1, low)
                spans.append(span)
    return [c for j in sorted(found) for c in found[j]]


def _interval_bound(gap: np.ndarray, at: np.ndarray, speed: Any) -> np.ndarray:
    """Lower bounds on each sample interval of a clearance known at the stamps ``at`` that
    changes no faster than ``speed`` (one bound per interval, or a number; one bound per
    stamp when there is a single stamp)."""
    if len(at) == 1:
        return gap
    dt = np.diff(at)
    return (gap[:-1] + gap[1:] - speed * dt) / 2.0


def _pair_list(pairs: Pairs, n: int) -> list[tuple[int, int]]:
    if isinstance(pairs, str):
        if pairs == "all":
            return [(i, j) for i in range(n) for j in range(i + 1, n)]
        if pairs == "first":
            return [(0, j) for j in range(1, n)]
        if pairs == "none":
            return []
        raise ValueError(f"pairs: must be 'all', 'first', 'none' or (i, j) pairs, got {pairs!r}")
    out = []
    for p in pairs:
        i, j = (int(v) for v in p)
        if not (0 <= i < n and 0 <= j < n) or i == j:
            raise ValueError(f"pairs: ({i}, {j}) is not a pair of two of the {n} tracks")
        out.append((i, j))
    return out


def _indices(which: Iterable[int] | None, n: int, field: str) -> list[int]:
    if which is None:
        return list(range(n))
    out = [int(i) for i in which]
    bad = [i for i in out if not 0 <= i < n]
    if bad:
        raise ValueError(f"{field}: track index {bad[0]} is not one of the {n} tracks")
    return out


def check_tracks(
    tracks: Sequence[Track],
    static_disks: Any = None,
    bounds: Sequence[float] | None = None,
    pairs: Pairs = "all",
    *,
    static_for: Iterable[int] | None = None,
    bounds_for: Iterable[int] | None = None,
    grid: tuple[np.ndarray, float, tuple[float, float]] | None = None,
    polygons: Any = None,
) -> list[Contact]:
    """Every span where a track may touch another track, a static disk or the walls.

    ``tracks`` are ``(t, xy, radius, max_speed)`` tuples; ``static_disks`` an (m, 3) array of
    ``[x, y, r]``; ``bounds`` ``(xmin, ymin, xmax, ymax)``: a disk must stay inside. ``pairs``
    is ``"all"`` (every two tracks), ``"first"`` (track 0 against each other one: a node among
    obstacles that may overlap each other), ``"none"``, or a list of ``(i, j)``.
    ``static_for`` and ``bounds_for`` restrict the static and wall checks to some tracks
    (default: all; obstacles that reflect off the walls touch them by design, so a caller
    checking a node among them passes ``bounds_for=[0]``).

    ``grid`` is ``(cells, resolution, origin)`` (:func:`static_grid`): the tracks of
    ``static_for`` must keep their disk off every blocked square (a ``"cell"`` contact; ``j``
    is -1).

    ``polygons`` is a shapely geometry (:func:`static_polygons`): the tracks of ``static_for``
    must keep their disk off it (a ``"polygon"`` contact; ``j`` is -1).

    A contact is reported where the lower bound is ``< 0``: exact tangency passes. Cost: O(n m)
    per track against m static disks and O(n) per pair, for n samples.
    """
    parsed = [_track(tr, k) for k, tr in enumerate(tracks)]
    contacts: list[Contact] = []

    for i, j in _pair_list(pairs, len(parsed)):
        ti, xi, ri, vi = parsed[i]
        tj, xj, rj, vj = parsed[j]
        at = np.union1d(ti, tj)
        pi, ei = _resample(ti, xi, vi, at)
        pj, ej = _resample(tj, xj, vj, at)
        gap = np.linalg.norm(pi - pj, axis=1) - ei - ej - (ri + rj)
        closing = _speeds_at(ti, vi, at) + _speeds_at(tj, vj, at)
        contacts += _spans(at, _interval_bound(gap, at, closing), "pair", i, j)

    if static_disks is not None:
        disks = np.asarray(static_disks, dtype=float).reshape(-1, 3)
        if not np.all(np.isfinite(disks)) or np.any(disks[:, 2] < 0):
            raise ValueError("static_disks: must be finite [x, y, r] rows with r >= 0")
        for i in _indices(static_for, len(parsed), "static_for"):
            contacts += _static_contacts(i, *parsed[i], disks)

    if grid is not None:
        cells, res, origin = grid
        for i in _indices(static_for, len(parsed), "static_for"):
            t, xy, r, v = parsed[i]
            reach = float(np.max(v * np.diff(t))) if len(t) > 1 else 0.0
            d = cell_distance(xy, cells, float(res), origin, r + reach + float(res))
            gap = d - r
            contacts += _spans(t, _interval_bound(gap, t, v), "cell", i, -1)

    if polygons is not None:
        import shapely

        for i in _indices(static_for, len(parsed), "static_for"):
            t, xy, r, v = parsed[i]
            points = shapely.points(xy)
            d = shapely.distance(polygons, points)
            d = np.where(shapely.contains_properly(polygons, points), -1.0, d)
            contacts += _spans(t, _interval_bound(d - r, t, v), "polygon", i, -1)

    if bounds is not None:
        x0, y0, x1, y1 = (float(b) for b in bounds)
        if not (x0 < x1 and y0 < y1):
            raise ValueError(
                f"bounds: must be (xmin, ymin, xmax, ymax) with min < max, got {bounds}"
            )
        for i in _indices(bounds_for, len(parsed), "bounds_for"):
            t, xy, r, v = parsed[i]
            wall = np.minimum.reduce([xy[:, 0] - x0, x1 - xy[:, 0], xy[:, 1] - y0, y1 - xy[:, 1]])
            contacts += _spans(t, _interval_bound(wall - r, t, v), "bounds", i, -1)
    return contacts


# --- Moving obstacles, recomputed from the scenario ---------------------------------------


def _field(spec: Mapping[str, Any], key: str, where: str) -> Any:
    if key not in spec:
        raise ValueError(f"{where}.{key}: missing")
    return spec[key]


def _reflect(p0: float, v: float, lo: float, hi: float, t: np.ndarray) -> np.ndarray:
    """A point moving at ``v`` from ``p0`` in [lo, hi], bouncing off both ends (unfolded:
    the free motion folded back into the interval, period 2 (hi - lo))."""
    width = hi - lo
    if width <= 0:
        return np.full(len(t), lo)
    u = np.mod(p0 - lo + v * t, 2.0 * width)
    return lo + np.where(u > width, 2.0 * width - u, u)


def _loop(waypoints: np.ndarray, speed: float, t: np.ndarray) -> np.ndarray:
    """Positions on the closed polygon through ``waypoints`` (back to the first), at constant
    ``speed``, starting at the first waypoint at t = 0."""
    ring = np.vstack([waypoints, waypoints[:1]])
    seg = np.linalg.norm(np.diff(ring, axis=0), axis=1)
    total = float(seg.sum())
    if total == 0.0:
        return np.repeat(waypoints[:1], len(t), axis=0)
    s = np.mod(speed * t, total)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    k = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(seg) - 1)
    frac = np.where(seg[k] > 0, (s - cum[k]) / np.where(seg[k] > 0, seg[k], 1.0), 0.0)
    return ring[k] + frac[:, None] * (ring[k + 1] - ring[k])


def _scenario_mapping(scenario: Any) -> Mapping[str, Any]:
    if isinstance(scenario, Mapping):
        return scenario
    to_dict = getattr(scenario, "to_dict", None)
    if callable(to_dict):
        return to_dict()
    raise ValueError(f"scenario: must be a scenario dict, got {type(scenario).__name__}")


def obstacle_positions(scenario: Any, times: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The moving obstacles of ``scenario`` at ``times``: positions (n_times, k, 2), radii (k,)
    and speeds (k,), in the order of its ``moving_obstacles``.

    A ``{"center", "radius", "velocity"}`` obstacle moves at constant velocity and reflects
    off the walls so that its disk stays inside ``bounds``; a ``{"radius", "waypoints",
    "speed"}`` one goes round the closed loop of its waypoints at constant speed, at the first
    waypoint at t = 0.
    """
    data = _scenario_mapping(scenario)
    t = np.asarray(times, dtype=float).reshape(-1)
    x0, y0, x1, y1 = (float(b) for b in _field(data, "bounds", "scenario"))
    specs = data.get("moving_obstacles") or []
    pos = np.zeros((len(t), len(specs), 2))
    radii = np.zeros(len(specs))
    speeds = np.zeros(len(specs))
    for k, spec in enumerate(specs):
        where = f"moving_obstacles[{k}]"
        r = float(_field(spec, "radius", where))
        radii[k] = r
        if "waypoints" in spec:
            w = np.asarray(spec["waypoints"], dtype=float).reshape(-1, 2)
            if len(w) == 0:
                raise ValueError(f"{where}.waypoints: needs at least one point")
            speeds[k] = float(_field(spec, "speed", where))
            pos[:, k] = _loop(w, speeds[k], t)
        else:
            cx, cy = (float(c) for c in _field(spec, "center", where))
            vx, vy = (float(c) for c in _field(spec, "velocity", where))
            if not (x0 + r <= cx <= x1 - r and y0 + r <= cy <= y1 - r):
                raise ValueError(f"{where}.center: the disk must start inside the bounds")
            speeds[k] = math.hypot(vx, vy)
            pos[:, k, 0] = _reflect(cx, vx, x0 + r, x1 - r, t)
            pos[:, k, 1] = _reflect(cy, vy, y0 + r, y1 - r, t)
    return pos, radii, speeds


def static_disks(scenario: Any) -> np.ndarray:
    """The scenario's static disks as an (m, 3) array of ``[x, y, r]``: its circular
    obstacles, then its static nodes, then its other mobile nodes (not grown by the robot's
    radius; :func:`check_tracks` adds the track's own)."""
    data = _scenario_mapping(scenario)
    rows = []
    for k, ob in enumerate(data.get("obstacles") or []):
        where = f"obstacles[{k}]"
        cx, cy = (float(c) for c in _field(ob, "center", where))
        rows.append([cx, cy, float(_field(ob, "radius", where))])
    for key, default in (("static_nodes", 0.1), ("mobile_nodes", 0.2)):
        nodes = data.get(key) or {}
        r = float(nodes.get("radius", default))
        rows += [[float(x), float(y), r] for x, y in nodes.get("positions", [])]
    return np.asarray(rows, dtype=float).reshape(-1, 3)


def cell_distance(
    xy: np.ndarray, cells: np.ndarray, res: float, origin: Sequence[float], reach: float
) -> np.ndarray:
    """Distance from each point to the nearest blocked square, exact up to ``reach`` (every
    blocked cell within it is looked at; farther ones count as ``reach``: a lower bound)."""
    h, w = cells.shape
    ox, oy = float(origin[0]), float(origin[1])
    col = np.floor((xy[:, 0] - ox) / res).astype(np.int64)
    row = np.floor((xy[:, 1] - oy) / res).astype(np.int64)  # from the bottom
    best = np.full(len(xy), reach)
    k = math.ceil(reach / res) + 1
    zero = np.zeros(len(xy))
    for dy in range(-k, k + 1):
        for dx in range(-k, k + 1):
            c, r = col + dx, row + dy
            inside = (c >= 0) & (c < w) & (r >= 0) & (r < h)
            blocked = np.zeros(len(xy), dtype=bool)
            blocked[inside] = cells[h - 1 - r[inside], c[inside]]
            if not blocked.any():
                continue
            x0, y0 = ox + c * res, oy + r * res
            ex = np.maximum.reduce([x0 - xy[:, 0], zero, xy[:, 0] - x0 - res])
            ey = np.maximum.reduce([y0 - xy[:, 1], zero, xy[:, 1] - y0 - res])
            best = np.where(blocked, np.minimum(best, np.hypot(ex, ey)), best)
    return best


def static_grid(scenario: Any) -> tuple[np.ndarray, float, tuple[float, float]] | None:
    """The scenario's occupancy grid, read here from its own description: ``(cells,
    resolution, origin)`` with ``cells`` a (height, width) boolean array, ``True`` blocked,
    row 0 the top; ``None`` without one. Inline ``rows`` are read as they are; a MovingAI
    ``.map`` by its characters (``@ O T W`` blocked); a Nav2 map_server YAML by map_server's
    rule (occupancy ``1 - shade``, or ``shade`` with ``negate``; above ``occupied_thresh``
    occupied, below ``free_thresh`` free, else unknown, which is blocked unless the grid says
    ``unknown: free``)."""
    data = _scenario_mapping(scenario)
    spec = data.get("grid")
    if not spec:
        return None
    if "rows" in spec:
        rows = spec["rows"]
        cells = np.array([[ch == "#" for ch in row] for row in rows], dtype=bool)
        o = spec.get("origin") or [0.0, 0.0]
        return cells, float(spec.get("resolution", 1.0)), (float(o[0]), float(o[1]))
    path = str(spec["file"])
    if path.lower().endswith(".map"):
        with open(path) as f:
            lines = f.read().splitlines()
        h = int(lines[1].split()[1])
        body = lines[4 : 4 + h]
        return np.array([[ch in "@OTW" for ch in row] for row in body], dtype=bool), 1.0, (0.0, 0.0)
    return _nav2_cells(path, spec.get("unknown", "blocked") == "free")


def static_polygons(scenario: Any) -> Any:
    """The scenario's polygon obstacles as one shapely geometry (their union), read here from
    its own description (inline ``shapes``, or a GeoJSON or WKT file read by shapely);
    ``None`` without any."""
    import json

    import shapely
    from shapely.geometry import shape

    data = _scenario_mapping(scenario)
    spec = data.get("polygons")
    if not spec:
        return None
    if "shapes" in spec:
        parts = [shapely.Polygon(rings[0], rings[1:]) for rings in spec["shapes"]]
        return shapely.union_all(parts)
    path = str(spec["file"])
    with open(path) as f:
        text = f.read()
    if path.lower().endswith(".wkt"):
        return shapely.union_all([shapely.from_wkt(text.strip())])
    doc = json.loads(text)
    if doc.get("type") == "FeatureCollection":
        geoms = [shape(f["geometry"]) for f in doc["features"] if f.get("geometry")]
    elif doc.get("type") == "Feature":
        geoms = [shape(doc["geometry"])] if doc.get("geometry") else []
    else:
        geoms = [shape(doc)]
    return shapely.union_all(geoms)


def _nav2_cells(path: str, unknown_free: bool) -> tuple[np.ndarray, float, tuple[float, float]]:
    import os

    import yaml
    from PIL import Image

    with open(path) as f:
        meta = yaml.safe_load(f)
    image = Image.open(os.path.join(os.path.dirname(path), meta["image"]))
    mode = meta.get("mode", "trinary")
    has_alpha = image.mode in ("RGBA", "LA") or "transparency" in image.info
    rgba = np.asarray(image.convert("RGBA"), dtype=float) / 255.0
    colour = rgba[..., :3].mean(axis=2)
    shade = (
        (rgba[..., :3].sum(axis=2) + rgba[..., 3]) / 4
        if mode == "trinary" and has_alpha
        else colour
    )
    occ = shade if int(meta["negate"]) else 1.0 - shade
    hi, lo = float(meta["occupied_thresh"]), float(meta["free_thresh"])
    if mode == "raw":
        value = np.round(shade * 255.0)
        occupied = value == 100
        unknown = value > 100
    elif mode == "scale":
        # Between the thresholds a value of 1..99: a cost, not an obstacle.
        unknown = has_alpha & (rgba[..., 3] < 1.0)
        occupied = (occ > hi) & ~unknown
    else:
        occupied = occ > hi
        unknown = ~occupied & ~(occ < lo)
    cells = occupied | (unknown & (not unknown_free))
    ox, oy = float(meta["origin"][0]), float(meta["origin"][1])
    return cells, float(meta["resolution"]), (ox, oy)


def moving_obstacle_tracks(scenario: Any, times: Any) -> list[Track]:
    """One track per moving obstacle of ``scenario`` (a scenario dict, or anything with
    ``to_dict()``), sampled at ``times``, with its radius and speed."""
    t = np.asarray(times, dtype=float).reshape(-1)
    pos, radii, speeds = obstacle_positions(scenario, t)
    return [(t, pos[:, k].copy(), float(radii[k]), float(speeds[k])) for k in range(len(radii))]
