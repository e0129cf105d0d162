"""The Python API: scenarios, planning, post-processing and results.

This is the only module that talks to the Rust core (:mod:`mrrt._core`). Every rule about what
a valid scenario or parameter is lives in the core; this module converts values (numpy arrays
to lists, result records to arrays) and turns file problems into :class:`ScenarioError`.

>>> import mrrt
>>> result = mrrt.plan(mrrt.Scenario.paper_default(seed=0), planner="mrrt", seed=0)
>>> result.ok, result.status
(True, 'exact')
>>> result.sample(50).shape
(50, 2)
"""

from __future__ import annotations

import copy
import functools
import json
import math
import os
from collections.abc import Mapping, Sequence
from typing import Any, NamedTuple, Union

import numpy as np

from . import _core
from . import io as _io

ScenarioError = _core.ScenarioError
ParameterError = _core.ParameterError

SCENARIO_FORMAT = "mrrt-scenario/1"
RESULT_FORMAT = "mrrt-result/1"

PathLike = Union[str, "os.PathLike[str]"]


def planner_names() -> list[str]:
    """The planners, by the names :func:`plan` takes (``rrt``, ``mrrt``, ...)."""
    return list(_core.planner_names())


def param_specs(planner: str) -> list[dict[str, Any]]:
    """The declared parameters of ``planner``: one dict per parameter with ``name``,
    ``kind``, ``default``, ``min``, ``max``, ``unit`` and ``doc`` (read from the core, where
    each parameter is declared once)."""
    return _core.param_specs(planner)


_SCALARS = (str, int, float, bool, type(None))


def _plain(value: Any) -> Any:
    """Numpy arrays and scalars, tuples and mappings as plain lists, numbers and dicts."""
    kind = type(value)
    if kind in _SCALARS:
        return value
    if kind is dict:
        return {k: v if type(v) in _SCALARS else _plain(v) for k, v in value.items()}
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def _points_arg(path: Any) -> Any:
    """A path argument as a list of [x, y] lists (the core checks shape and finiteness)."""
    try:
        return np.asarray(path, dtype=float).tolist()
    except (TypeError, ValueError):
        raise ParameterError("path: must be a sequence of [x, y] pairs of numbers") from None


def _array(points: Any) -> np.ndarray:
    """Points from the core as an (n, 2) float array ((0, 2) when there are none)."""
    return np.asarray(points, dtype=float).reshape(-1, 2)


# --- Scenario ------------------------------------------------------------------------------


class Scenario:
    """A planning problem: workspace bounds, circular obstacles, static and mobile sensor
    nodes (obstacles too), the robot, start and goal.

    The keyword arguments mirror the fields of a ``mrrt-scenario/1`` file
    (docs/scenario-format.md); numpy arrays are accepted wherever the file has lists. The
    scenario is validated on construction (start and goal must be free) and raises
    :class:`ScenarioError` naming the bad field.

    >>> s = Scenario(bounds=[0, 0, 10, 10], start=[1, 1], goal=[9, 9],
    ...              obstacles=[{"type": "circle", "center": [5, 5], "radius": 1.5}])
    >>> s.world_info()["rho"] > 0
    True
    """

    __slots__ = ("_data", "_world")

    def __init__(
        self,
        *,
        bounds: Sequence[float],
        start: Sequence[float],
        goal: Sequence[float],
        obstacles: Sequence[Mapping[str, Any]] = (),
        static_nodes: Mapping[str, Any] | None = None,
        mobile_nodes: Mapping[str, Any] | None = None,
        robot: Mapping[str, Any] | None = None,
        name: str | None = None,
        failures: Mapping[str, Any] | None = None,
        moving_obstacles: Sequence[Mapping[str, Any]] = (),
    ) -> None:
        data: dict[str, Any] = {"format": SCENARIO_FORMAT}
        if name is not None:
            data["name"] = name
        data["bounds"] = bounds
        if robot is not None:
            data["robot"] = robot
        data["obstacles"] = obstacles
        if static_nodes is not None:
            data["static_nodes"] = static_nodes
        if mobile_nodes is not None:
            data["mobile_nodes"] = mobile_nodes
        data["start"] = start
        data["goal"] = goal
        if failures is not None:
            data["failures"] = failures
        if len(moving_obstacles) > 0:
            data["moving_obstacles"] = moving_obstacles
        self._data = _core.validate_scenario(_plain(data))
        self._world: Any = None

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Scenario:
        """A scenario from the dict of a scenario file (``format`` included)."""
        if not isinstance(data, Mapping):
            kind = type(data).__name__
            raise ScenarioError(
                f"scenario: must be a mapping of fields (a JSON object), got {kind}"
            )
        obj = cls.__new__(cls)
        obj._data = _core.validate_scenario(_plain(data))
        obj._world = None
        return obj

    @classmethod
    def load(cls, path: PathLike) -> Scenario:
        """Read a scenario file (JSON, or YAML by its ``.yaml``/``.yml`` suffix)."""
        try:
            data = _io.read_document(path)
        except _io.DocumentError as e:
            raise ScenarioError(str(e)) from None
        try:
            return cls.from_dict(data)
        except ScenarioError as e:
            raise ScenarioError(f"{os.fspath(path)}: {e}") from None

    def save(self, path: PathLike) -> None:
        """Write the scenario to ``path`` (YAML by a ``.yaml``/``.yml`` suffix, else JSON)."""
        try:
            _io.write_text(path, _io.scenario_text(self._data, path))
        except _io.DocumentError as e:
            raise ScenarioError(str(e)) from None

    def to_dict(self) -> dict[str, Any]:
        """The scenario as the dict of its file, defaults filled in."""
        return copy.deepcopy(self._data)

    def to_json(self) -> str:
        """The scenario as the JSON text of its file."""
        return _io.scenario_text(self._data, "scenario.json")

    def _compiled(self) -> Any:
        """The core's built world for this scenario (built on first use, then reused: a
        scenario never changes after construction)."""
        if self._world is None:
            self._world = _core.World(self._data)
        return self._world

    def world_info(self) -> dict[str, Any]:
        """What the planner sees: ``rho`` (Eq. 1), ``robot_radius``, ``min_turn_radius``,
        ``free_bounds`` and the inflated ``disks`` (``center``, ``radius``, ``kind``,
        ``index``)."""
        return _core.world_info(self._data)

    @classmethod
    def paper_default(cls, seed: int = 0, *, map: str = "low_density") -> Scenario:
        """The built-in default world of the paper's section 4, drawn with ``seed``:
        [0, 100]², 120 static nodes (r = 0.1 m), the robot and 4 other mobile nodes
        (R = 0.2 m), low-density circular obstacles, start (5, 5), goal (95, 95).

        ``map`` picks another of the paper's worlds: ``hundred`` (100 obstacles, Figs 17-18)
        or ``series1`` .. ``series5`` (20 to 100 obstacles, Figs 19-20). The worlds are
        drawn by the core (docs/scenario-format.md says how); the same seed gives the same
        world on every machine.
        """
        return cls.from_dict(_core.paper_scenario(seed, map))

    # Read-only views of the fields.
    @property
    def name(self) -> str | None:
        return self._data.get("name")

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        x0, y0, x1, y1 = self._data["bounds"]
        return (x0, y0, x1, y1)

    @property
    def start(self) -> np.ndarray:
        return np.array(self._data["start"], dtype=float)

    @property
    def goal(self) -> np.ndarray:
        return np.array(self._data["goal"], dtype=float)

    @property
    def robot(self) -> dict[str, Any] | None:
        return copy.deepcopy(self._data.get("robot"))

    @property
    def obstacles(self) -> list[dict[str, Any]]:
        return copy.deepcopy(self._data.get("obstacles", []))

    @property
    def static_nodes(self) -> dict[str, Any] | None:
        return copy.deepcopy(self._data.get("static_nodes"))

    @property
    def mobile_nodes(self) -> dict[str, Any] | None:
        return copy.deepcopy(self._data.get("mobile_nodes"))

    @property
    def failures(self) -> dict[str, Any] | None:
        """The failed static nodes of a sensor-network mission (docs/wsn.md), if any."""
        return copy.deepcopy(self._data.get("failures"))

    @property
    def moving_obstacles(self) -> list[dict[str, Any]]:
        """The obstacles that move (docs/closed-loop.md); the planners never see them."""
        return copy.deepcopy(self._data.get("moving_obstacles", []))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scenario) and self._data == other._data

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        n_static = len((self._data.get("static_nodes") or {}).get("positions", []))
        n_mobile = len((self._data.get("mobile_nodes") or {}).get("positions", []))
        return (
            f"Scenario(name={self.name!r}, bounds={list(self.bounds)}, "
            f"obstacles={len(self._data.get('obstacles', []))}, static_nodes={n_static}, "
            f"mobile_nodes={n_mobile}, start={self._data['start']}, goal={self._data['goal']})"
        )


def _as_scenario(scenario: Scenario | Mapping[str, Any] | PathLike) -> Scenario:
    """A :class:`Scenario` (which keeps its built world) from any accepted form."""
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, (str, os.PathLike)):
        return Scenario.load(scenario)
    return Scenario.from_dict(_scenario_dict(scenario))


def _scenario_dict(scenario: Scenario | Mapping[str, Any] | PathLike) -> dict[str, Any]:
    if isinstance(scenario, Scenario):
        return scenario._data
    if isinstance(scenario, Mapping):
        return _plain(scenario)
    if isinstance(scenario, (str, os.PathLike)):
        return Scenario.load(scenario)._data
    kind = type(scenario).__name__
    raise ScenarioError(f"scenario: must be a Scenario, a scenario dict or a file path, got {kind}")


# --- Paths made of pieces ------------------------------------------------------------------


class Piece(NamedTuple):
    """One piece of a path: ``kind`` is ``"line"`` (2 points), ``"quad_bezier"`` (3 control
    points) or ``"arc"`` (the exact planner's circle arcs: ``arc`` holds ``(cx, cy, radius,
    start_angle, end_angle)``, counter-clockwise positive, and ``points`` its two ends)."""

    kind: str
    points: np.ndarray
    arc: tuple[float, float, float, float, float] | None = None

    def eval(self, t: Any) -> np.ndarray:
        """Points at parameters ``t`` in [0, 1] (an (n, 2) array for n parameters)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))[:, None]
        p = self.points
        if self.kind == "arc" and self.arc is not None:
            cx, cy, r, a0, a1 = self.arc
            a = a0 + (a1 - a0) * t[:, 0]
            return np.column_stack([cx + r * np.cos(a), cy + r * np.sin(a)])
        if self.kind == "line":
            return (1.0 - t) * p[0] + t * p[1]
        return (1.0 - t) ** 2 * p[0] + 2.0 * (1.0 - t) * t * p[1] + t**2 * p[2]

    def span(self) -> float:
        """An upper bound of the piece's length (its control polygon; an arc's own length)."""
        if self.kind == "arc" and self.arc is not None:
            return abs(self.arc[2] * (self.arc[4] - self.arc[3]))
        return float(np.sum(np.linalg.norm(np.diff(self.points, axis=0), axis=1)))

    def to_dict(self) -> dict[str, Any]:
        if self.kind == "arc" and self.arc is not None:
            cx, cy, r, a0, a1 = self.arc
            return {
                "type": "arc",
                "center": [cx, cy],
                "radius": r,
                "start_angle": a0,
                "end_angle": a1,
            }
        return {"type": self.kind, "points": self.points.tolist()}


def _piece(r: Mapping[str, Any]) -> Piece:
    if r["type"] == "arc":
        (cx, cy), radius = r["center"], float(r["radius"])
        a0, a1 = float(r["start_angle"]), float(r["end_angle"])
        arc = (float(cx), float(cy), radius, a0, a1)
        ends = np.array([[cx + radius * math.cos(a), cy + radius * math.sin(a)] for a in (a0, a1)])
        return Piece("arc", ends, arc)
    return Piece(str(r["type"]), _array(r["points"]))


def _pieces(records: Sequence[Mapping[str, Any]]) -> list[Piece]:
    return [_piece(r) for r in records]


def _pieces_flat(kinds: Sequence[str], xy: Sequence[float], arcs: Sequence[float]) -> list[Piece]:
    """Pieces from the core's flat form (``Plan.pieces_flat``): one array of all the points,
    each piece's points a slice of it (the slices do not overlap)."""
    pts = np.array(xy, dtype=float).reshape(-1, 2)
    out: list[Piece] = []
    i = k = 0
    for kind in kinds:
        n = 3 if kind == "quad_bezier" else 2
        arc = None
        if kind == "arc":
            cx, cy, r, a0, a1 = arcs[5 * k : 5 * k + 5]
            arc = (cx, cy, r, a0, a1)
            k += 1
        out.append(Piece(kind, pts[i : i + n], arc))
        i += n
    return out


def _dense(pieces: Sequence[Piece], step: float) -> np.ndarray:
    if not pieces:
        return np.empty((0, 2))
    chunks = [pieces[0].points[:1]]
    for p in pieces:
        # The control polygon is at least as long as the curve, so chords stay <= step.
        n = max(1, math.ceil(p.span() / step))
        chunks.append(p.eval(np.linspace(0.0, 1.0, n + 1)[1:]))
    return np.concatenate(chunks)


class _RecordFile:
    """``to_dict``, ``to_json``, ``save`` and ``load`` of a record class kept as one JSON object
    (:class:`Result`, :class:`~mrrt.SimLog`, :class:`~mrrt.WsnReport`). A subclass is built
    from the record's dict (raising :class:`ScenarioError` naming the field) and keeps it in
    ``_record``, or overrides :meth:`_file_record`."""

    _record: Any

    def _file_record(self) -> dict[str, Any]:
        return self._record

    def to_dict(self) -> dict[str, Any]:
        """The record as plain Python values."""
        return copy.deepcopy(self._file_record())

    def to_json(self) -> str:
        """The text of the record's file."""
        return json.dumps(self._file_record(), separators=(",", ":"), allow_nan=False)

    def save(self, path: PathLike) -> None:
        """Write the record's file (JSON) to ``path``."""
        try:
            _io.write_text(path, self.to_json() + "\n")
        except _io.DocumentError as e:
            raise ScenarioError(str(e)) from None

    @classmethod
    def load(cls, path: PathLike) -> Any:
        """Read a file written by :meth:`save` (or the command's ``--out``)."""
        try:
            data = _io.read_document(path)
        except _io.DocumentError as e:
            raise ScenarioError(str(e)) from None
        if not isinstance(data, Mapping):
            raise ScenarioError(f"{os.fspath(path)}: the file must hold a JSON object")
        try:
            return cls(data)  # type: ignore[call-arg]
        except ScenarioError as e:
            raise ScenarioError(f"{os.fspath(path)}: {e}") from None


class _Piecewise:
    """Dense sampling of a chain of pieces (shared by :class:`Result` and :class:`Smoothed`)."""

    pieces: list[Piece]

    def points(self, step: float = 0.05) -> np.ndarray:
        """An (m, 2) array of points along the smoothed path, start and goal included, at
        most ``step`` metres apart. Empty when there is no path."""
        if not (step > 0 and math.isfinite(step)):
            raise ParameterError(f"step: must be a positive finite number of metres, got {step}")
        return _dense(self.pieces, step)

    def sample(self, n: int = 200) -> np.ndarray:
        """``n`` points evenly spaced by arc length along the smoothed path (an (n, 2)
        array; empty when there is no path)."""
        if not isinstance(n, (int, np.integer)) or n < 2:
            raise ParameterError(f"n: must be an integer >= 2, got {n!r}")
        if not self.pieces:
            return np.empty((0, 2))
        dense = _dense(self.pieces, step=1e-3 * max(self._span(), 1e-9))
        s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(dense, axis=0), axis=1))])
        at = np.linspace(0.0, s[-1], int(n))
        return np.column_stack([np.interp(at, s, dense[:, 0]), np.interp(at, s, dense[:, 1])])

    def _span(self) -> float:
        return float(sum(p.span() for p in self.pieces))


def _real(value: float | None) -> float:
    """A JSON number that may be ``null`` (unbounded) as a float."""
    return math.inf if value is None else float(value)


# --- Results -------------------------------------------------------------------------------


_RESULT_KEYS = (
    "planner",
    "seed",
    "status",
    "params",
    "start",
    "goal",
    "raw_path",
    "pruned_path",
    "pieces",
    "length",
    "timing",
    "stats",
    "tree",
    "areas",
)


class Result(_Piecewise, _RecordFile):
    """What :func:`plan` produced: the ``mrrt-result/1`` record (docs/result-format.md) with
    its paths as numpy arrays.

    ``ok`` is true when a path was found (``status == "exact"``); ``length`` and
    ``max_curvature`` are ``inf`` when unbounded or when there is no path.
    """

    def __init__(self, record: Mapping[str, Any]) -> None:
        if record.get("format") != RESULT_FORMAT:
            raise ScenarioError(
                f"format: a result must have format {RESULT_FORMAT!r}, got {record.get('format')!r}"
            )
        missing = [k for k in _RESULT_KEYS if k not in record]
        if missing:
            raise ScenarioError(f"{missing[0]}: missing from the result record")
        self._plan: Any = None
        self._summary: dict[str, Any] | None = None
        self._record: dict[str, Any] | None = dict(record)
        try:
            # A file is read whole, so that a malformed one fails here and not later.
            _ = (self.pruned_path, self.pieces, self.start, self.goal)
            _ = (self.raw_path, self.tree_points, self.tree_parents, self.areas)
        except (KeyError, TypeError, ValueError) as e:
            raise ScenarioError(f"result: malformed record ({e})") from None

    @classmethod
    def _from_plan(cls, plan: Any) -> Result:
        """A result held by the core. Nothing converts until it is read: the scalars come
        straight from the core's plan, the paths, pieces, timing and statistics with its
        summary, and the tree, areas, raw path, parameters and corner reports with the whole
        record."""
        obj = cls.__new__(cls)
        obj._plan = plan
        obj._summary = None
        obj._record = None
        return obj

    @property
    def _meta(self) -> dict[str, Any]:
        """The record if fetched (or read from a file), else the core's summary."""
        if self._record is not None:
            return self._record
        if self._summary is None:
            self._summary = self._plan.summary()
        return self._summary

    def _held(self) -> bool:
        """Whether the scalars can be read from the core's plan directly."""
        return self._record is None

    def _full(self) -> dict[str, Any]:
        """The whole record (fetched from the core on first use)."""
        if self._record is None:
            self._record = self._plan.record()
        return self._record

    @functools.cached_property
    def pruned_path(self) -> np.ndarray:
        """The polyline the smoother rounded (pruned, and tightened when on), an (k, 2) array."""
        if self._held():
            return np.array(self._plan.pruned_xy, dtype=float).reshape(-1, 2)
        return _array(self._meta["pruned_path"])

    @functools.cached_property
    def pieces(self) -> list[Piece]:
        """The smoothed path: lines, quadratic Béziers (and arcs, from ``visibility``)."""
        if self._held():
            return _pieces_flat(*self._plan.pieces_flat)
        return _pieces(self._meta["pieces"])

    @functools.cached_property
    def start(self) -> np.ndarray:
        if self._held():
            return np.array(self._plan.ends_xy[:2], dtype=float)
        return np.asarray(self._meta["start"], dtype=float)

    @functools.cached_property
    def goal(self) -> np.ndarray:
        if self._held():
            return np.array(self._plan.ends_xy[2:], dtype=float)
        return np.asarray(self._meta["goal"], dtype=float)

    @functools.cached_property
    def raw_path(self) -> np.ndarray:
        """The tree path, an (n, 2) array."""
        return _array(self._full()["raw_path"])

    @functools.cached_property
    def tree_points(self) -> np.ndarray:
        """The search tree's nodes (start tree, then any goal tree), an (n, 2) array."""
        return _array(self._full()["tree"]["points"])

    @functools.cached_property
    def tree_parents(self) -> np.ndarray:
        """Each tree node's parent index (-1 for a root)."""
        return np.asarray(self._full()["tree"]["parents"], dtype=np.int64)

    @functools.cached_property
    def areas(self) -> list[np.ndarray]:
        """The search-area polygon of each round."""
        return [_array(a) for a in self._full()["areas"]]

    @property
    def status(self) -> str:
        """``exact``, ``timeout``, ``invalid_start`` or ``invalid_goal``."""
        return self._plan.status if self._held() else self._meta["status"]

    @property
    def ok(self) -> bool:
        """Whether a path was found."""
        return self.status == "exact"

    @property
    def planner(self) -> str:
        return self._plan.planner if self._held() else self._meta["planner"]

    @property
    def seed(self) -> int:
        return self._plan.seed if self._held() else self._meta["seed"]

    @property
    def params(self) -> dict[str, Any]:
        """The resolved parameters (every declared one, defaults included)."""
        return copy.deepcopy(self._full()["params"])

    @property
    def length(self) -> float:
        """Exact length of the smoothed path, metres (``inf`` when there is none)."""
        return self._plan.length if self._held() else _real(self._meta["length"])

    @property
    def max_curvature(self) -> float:
        """Largest curvature along the smoothed path, 1/m (``inf`` at a sharp corner)."""
        if self._held():
            return self._plan.max_curvature
        return _real(self._meta.get("max_curvature"))

    @property
    def min_turn_radius(self) -> float:
        if self._held():
            return self._plan.min_turn_radius
        return float(self._meta.get("min_turn_radius", math.nan))

    @property
    def curvature_ok(self) -> bool:
        """Whether every corner meets the turning radius and is collision-free."""
        if self._held():
            return self._plan.curvature_ok
        return bool(self._meta.get("curvature_ok", False))

    @property
    def corners(self) -> list[dict[str, Any]]:
        return copy.deepcopy(self._full().get("corners", []))

    @property
    def repair(self) -> dict[str, Any]:
        return copy.deepcopy(self._meta.get("repair", {}))

    @property
    def timing(self) -> dict[str, float]:
        """Seconds: ``search``, ``prune``, ``smooth``, ``total``."""
        if self._held():
            return dict(self._plan.timing)
        return dict(self._meta["timing"])

    @property
    def stats(self) -> dict[str, Any]:
        """``iterations``, ``tree_nodes``, ``rounds``, ``round_widths``, ``collision_checks``."""
        return copy.deepcopy(self._meta["stats"])

    @property
    def rho(self) -> float:
        """The obstacle coverage density of Eq. 1."""
        if self._held():
            return self._plan.rho
        return float(self._meta.get("rho", math.nan))

    def _file_record(self) -> dict[str, Any]:
        return self._full()

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Result) and self._full() == other._full()

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return (
            f"Result(planner={self.planner!r}, seed={self.seed}, status={self.status!r}, "
            f"length={self.length:.3f}, curvature_ok={self.curvature_ok})"
        )


class Smoothed(_Piecewise):
    """What :func:`smooth` produced: ``pieces``, ``length``, ``max_curvature``,
    ``min_turn_radius``, ``curvature_ok``, ``corners``, ``repair`` and the ``polyline`` that
    was smoothed (after any repair)."""

    def __init__(self, record: Mapping[str, Any]) -> None:
        self._record = dict(record)
        self.pieces = _pieces(record["pieces"])
        self.polyline = _array(record["polyline"])
        self.length = _real(record["length"])
        self.max_curvature = _real(record["max_curvature"])
        self.min_turn_radius = float(record["min_turn_radius"])
        self.curvature_ok = bool(record["curvature_ok"])
        self.corners = list(record["corners"])
        self.repair = dict(record["repair"])

    def to_dict(self) -> dict[str, Any]:
        return copy.deepcopy(self._record)

    def __repr__(self) -> str:
        return (
            f"Smoothed(pieces={len(self.pieces)}, length={self.length:.3f}, "
            f"curvature_ok={self.curvature_ok})"
        )


# --- Functions -----------------------------------------------------------------------------


def plan(
    scenario: Scenario | Mapping[str, Any] | PathLike,
    planner: str = "mrrt",
    seed: int = 0,
    **params: Any,
) -> Result:
    """Plan from the scenario's start to its goal.

    ``planner`` is one of :func:`planner_names`; ``params`` are the planner's declared
    parameters (``mrrt params`` lists them, with defaults and ranges). The same scenario,
    planner, seed and parameters give the same result (``time_limit`` aside). The GIL is
    released while the core plans, so threads plan in parallel.
    """
    return Result._from_plan(_as_scenario(scenario)._compiled().plan(planner, seed, _plain(params)))


def prune(scenario: Scenario | Mapping[str, Any] | PathLike, path: Any) -> np.ndarray:
    """Greedy node deletion (§3.4) of a free polyline: an (k, 2) array of the kept points."""
    return _array(_core.prune(_scenario_dict(scenario), _points_arg(path)))


def tighten(scenario: Scenario | Mapping[str, Any] | PathLike, path: Any) -> np.ndarray:
    """Pull a free polyline toward the locally shortest path: an (k, 2) array."""
    return _array(_core.tighten(_scenario_dict(scenario), _points_arg(path)))


def smooth(scenario: Scenario | Mapping[str, Any] | PathLike, path: Any, **params: Any) -> Smoothed:
    """Smooth a free polyline with quadratic Béziers (§3.5). ``params`` are the
    post-processing parameters (``smoothing``, ``repair``, ``min_turn_radius``, ``prune``,
    ``tighten``)."""
    return Smoothed(_core.smooth(_scenario_dict(scenario), _points_arg(path), _plain(params)))


# --- Sensor-network missions (mrrt.wsn builds on these) ----------------------------------------


def wsn_record(scenario: Scenario | Mapping[str, Any] | PathLike, **params: Any) -> dict[str, Any]:
    """Run a sensor-network mission in the core; the ``mrrt-wsn/1`` report as a dict
    (:func:`mrrt.wsn_mission` wraps it)."""
    return json.loads(_core.wsn(_scenario_dict(scenario), _plain(params)))


def wsn_param_specs() -> list[dict[str, Any]]:
    """The declared parameters of a mission (its own, then the M-RRT planner's)."""
    return _core.wsn_param_specs()


def coverage(discs: Any, bounds: Sequence[float]) -> float:
    """The fraction of ``bounds`` (``[xmin, ymin, xmax, ymax]``) covered by the union of
    ``discs`` (an (n, 3) array of ``[x, y, r]``), exact up to round-off (Green's theorem over
    the union's boundary; docs/wsn.md).

    >>> round(coverage([[0.0, 0.0, 2.0]], [0, 0, 10, 10]) * 100 / math.pi, 12)  # a quarter disc
    1.0
    """
    arr = np.asarray(discs, dtype=float).reshape(-1, 3)
    return _core.coverage(arr.tolist(), [float(b) for b in bounds])


def assign(cost: Any) -> list[int | None]:
    """Minimum-cost assignment (the Hungarian algorithm) of the rows of ``cost`` to distinct
    columns; ``None`` or ``inf`` entries mark infeasible pairs (``nan`` is refused). Returns
    each row's column or ``None``; as many rows as feasible pairs allow are assigned, at the
    least total cost among such matchings.

    >>> assign([[4.0, 1.0], [2.0, None]])
    [1, 0]
    """
    rows = [[None if c is None else float(c) for c in row] for row in cost]
    return list(_core.assign(rows))
