"""The Python API: planning, post-processing and results.

With :mod:`mrrt.scenario` (the planning problem) this is the module that talks to the Rust
core (:mod:`mrrt._core`) for planning. Every rule about what a valid scenario or parameter is
lives in the core; this module converts values (numpy arrays to lists, result records to
arrays, by :mod:`mrrt._convert`) and turns file problems into :class:`ScenarioError`.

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
import math
import os
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from . import _convert, _core, _records
from . import io as _io
from ._convert import FileRecord, PathLike, Piece, RecordFile
from .scenario import SCENARIO_FORMAT, Scenario, as_scenario, scenario_dict

ScenarioError = _core.ScenarioError
ParameterError = _core.ParameterError

RESULT_FORMAT = _records.RESULT_FORMAT

__all__ = [
    "RESULT_FORMAT",
    "SCENARIO_FORMAT",
    "ParameterError",
    "PathLike",
    "Piece",
    "Result",
    "Scenario",
    "ScenarioError",
    "Smoothed",
    "assign",
    "coverage",
    "param_specs",
    "plan",
    "planner_names",
    "prune",
    "smooth",
    "tighten",
    "wsn_param_specs",
    "wsn_record",
]


def planner_names() -> list[str]:
    """The planners, by the names :func:`plan` takes (``rrt``, ``mrrt``, ...)."""
    return list(_core.planner_names())


def param_specs(planner: str) -> list[dict[str, Any]]:
    """The declared parameters of ``planner``: one dict per parameter with ``name``,
    ``kind``, ``default``, ``min``, ``max``, ``unit`` and ``doc`` (read from the core, where
    each parameter is declared once)."""
    return _core.param_specs(planner)


class _Piecewise:
    """Dense sampling of a chain of pieces (shared by :class:`Result` and :class:`Smoothed`)."""

    pieces: list[Piece]

    def points(self, step: float = 0.05) -> np.ndarray:
        """An (m, 2) array of points along the smoothed path, start and goal included, at
        most ``step`` metres apart. Empty when there is no path."""
        if not (step > 0 and math.isfinite(step)):
            raise ParameterError(f"step: must be a positive finite number of metres, got {step}")
        return _convert.dense(self.pieces, step)

    def sample(self, n: int = 200) -> np.ndarray:
        """``n`` points evenly spaced by arc length along the smoothed path (an (n, 2)
        array; empty when there is no path). Every point lies on the path itself (each is
        its piece evaluated at the parameter of that arc length), not on a chord.

        >>> import mrrt
        >>> mrrt.plan(mrrt.Scenario.paper_default(), seed=0).sample(3).shape
        (3, 2)
        """
        if not isinstance(n, (int, np.integer)) or n < 2:
            raise ParameterError(f"n: must be an integer >= 2, got {n!r}")
        if not self.pieces:
            return np.empty((0, 2))
        # Per piece, arc length against its parameter on a fine table.
        tables = []
        total = 0.0
        for piece in self.pieces:
            t = np.linspace(0.0, 1.0, 513)
            pts = piece.eval(t)
            s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
            tables.append((piece, t, total + s))
            total += float(s[-1])
        out = np.empty((int(n), 2))
        at = np.linspace(0.0, total, int(n))
        starts = np.array([tb[2][0] for tb in tables])
        which = np.clip(np.searchsorted(starts, at, side="right") - 1, 0, len(tables) - 1)
        for k, (piece, t, s) in enumerate(tables):
            mask = which == k
            if mask.any():
                out[mask] = piece.eval(np.interp(at[mask], s, t))
        return out

    def poses(self, step: float = 0.05) -> np.ndarray:
        """An (n, 5) array of ``x, y, yaw, curvature, s`` along the smoothed path, rows at most
        ``step`` metres of arc apart, start and goal included: yaw in radians (continuous),
        curvature in 1/m (positive turning left), ``s`` the arc length from the start
        (:mod:`mrrt.poses`). Empty (0, 5) when there is no path.

        >>> import mrrt
        >>> r = mrrt.plan(mrrt.Scenario.paper_default(), seed=0)
        >>> p = r.poses(0.5)
        >>> p.shape[1], bool(abs(p[-1, 4] - r.length) < 1e-9)
        (5, True)
        """
        return self._poses(step)

    def _poses(self, step: float) -> np.ndarray:
        """:meth:`poses`; a path of length zero (standing at the goal) faces the start yaw."""
        from . import poses

        table = poses.poses(self.pieces, step)
        if self.length == 0.0 and len(table) and self.start_yaw is not None:
            table[:, 2] = self.start_yaw
        return table

    def to_nav_path(
        self, frame_id: str = "map", step: float = 0.05, stamp: float = 0.0
    ) -> dict[str, Any]:
        """The path as the fields of a ROS 2 ``nav_msgs/Path`` (``header``, ``poses`` of
        ``geometry_msgs/PoseStamped`` with position and quaternion orientation), a plain dict
        ready for ``json.dump``: a ROS node can publish it without mrrt on the robot."""
        from . import poses

        return poses.nav_path(self._poses(step), frame_id, stamp)

    def _span(self) -> float:
        return float(sum(p.span() for p in self.pieces))


# --- Results -------------------------------------------------------------------------------


class Result(_Piecewise, RecordFile):
    """What :func:`plan` produced: the ``mrrt-result/1`` record (docs/result-format.md) with
    its paths as numpy arrays.

    ``ok`` is true when a path was found (``status == "exact"``); ``length`` and
    ``max_curvature`` are ``inf`` when unbounded or when there is no path.

    Every field is read from one source: the core's plan (a result :func:`plan` returned) or
    a :class:`~mrrt._convert.FileRecord` (a result read from a file), which answer the same
    getters. Nothing converts until it is read: the scalars come one getter at a time, the
    paths flat, the statistics with the summary, and the tree, areas, raw path, parameters and
    corner reports with the whole record.

    A result of :func:`plan` keeps the scenario it was planned on, so that Jupyter shows it
    as a picture (:meth:`_repr_png_`); one read from a file has none and shows as text. A
    result pickles (for :mod:`multiprocessing`) as its record and that scenario.
    """

    _scenario: Scenario | None = None

    def __init__(self, record: Mapping[str, Any]) -> None:
        # Every field is checked here (mrrt._records), so that a bad file fails at once,
        # naming the field, and its arrays are kept as the check read them.
        arrays = _records.validate_result(record)
        self._source: Any = FileRecord(dict(record))
        self.__dict__.update(arrays)

    @classmethod
    def _from_plan(cls, plan: Any, scenario: Scenario | None = None) -> Result:
        """A result held by the core (a ``_core.Plan``), planned on ``scenario``."""
        obj = cls.__new__(cls)
        obj._source = plan
        obj._scenario = scenario
        return obj

    def __reduce__(self) -> tuple[Any, ...]:
        return (_unpickle_result, (self._record, self._scenario))

    def _json_parts(self) -> list[bytes]:
        """A result held by the core is written as the core's text of its record, so that a
        large tree is not converted to Python values and back to be saved; one read from a
        file is written from its dict."""
        if isinstance(self._source, FileRecord):
            return super()._json_parts()
        return [self._source.record_json()]

    def _repr_png_(self) -> bytes | None:
        """The result over its scenario, drawn by :func:`mrrt.plot.png` (``None``, so shown
        as text, when the scenario is not known)."""
        if self._scenario is None:
            return None
        from . import plot

        return plot.png(self._scenario, self)

    @functools.cached_property
    def _summary(self) -> dict[str, Any]:
        """The record without its bulk (fetched from the source on first use)."""
        return self._source.summary()

    @functools.cached_property
    def _record(self) -> dict[str, Any]:
        """The whole record (fetched from the source on first use)."""
        return self._source.record()

    @functools.cached_property
    def pruned_path(self) -> np.ndarray:
        """The polyline the smoother rounded (pruned, and tightened when on), an (k, 2) array."""
        return np.array(self._source.pruned_xy, dtype=float).reshape(-1, 2)

    @functools.cached_property
    def pieces(self) -> list[Piece]:
        """The smoothed path: lines, quadratic Béziers (and arcs, from ``visibility``)."""
        return _convert.pieces_flat(*self._source.pieces_flat)

    @functools.cached_property
    def start(self) -> np.ndarray:
        return np.array(self._source.ends_xy[:2], dtype=float)

    @functools.cached_property
    def goal(self) -> np.ndarray:
        return np.array(self._source.ends_xy[2:], dtype=float)

    @functools.cached_property
    def raw_path(self) -> np.ndarray:
        """The path the post-processing started from (the tree's, or the guide's way when
        ``stats["guided"]``), an (n, 2) array."""
        return np.array(self._source.raw_xy, dtype=float).reshape(-1, 2)

    @functools.cached_property
    def tree_points(self) -> np.ndarray:
        """The search tree's nodes (start tree, then any goal tree), an (n, 2) array."""
        return _convert.array(self._record["tree"]["points"])

    @functools.cached_property
    def tree_parents(self) -> np.ndarray:
        """Each tree node's parent index (-1 for a root)."""
        return np.asarray(self._record["tree"]["parents"], dtype=np.int64)

    @functools.cached_property
    def areas(self) -> list[np.ndarray]:
        """The search-area polygon of each round."""
        return [_convert.array(a) for a in self._record["areas"]]

    @property
    def status(self) -> str:
        """``exact``, ``timeout``, ``invalid_start``, ``invalid_goal`` or ``no_path`` (see
        :attr:`reason`)."""
        return self._source.status

    @property
    def ok(self) -> bool:
        """Whether a path was found."""
        return self.status == "exact"

    @property
    def planner(self) -> str:
        return self._source.planner

    @property
    def seed(self) -> int:
        return self._source.seed

    @property
    def params(self) -> dict[str, Any]:
        """The resolved parameters (every declared one, defaults included)."""
        return copy.deepcopy(self._record["params"])

    @property
    def length(self) -> float:
        """Exact length of the smoothed path, metres (``inf`` when there is none)."""
        return self._source.length

    @property
    def max_curvature(self) -> float:
        """Largest curvature along the smoothed path, 1/m (``inf`` at a sharp corner)."""
        return self._source.max_curvature

    @property
    def min_turn_radius(self) -> float:
        return self._source.min_turn_radius

    @property
    def curvature_ok(self) -> bool:
        """Whether every corner meets the turning radius and is collision-free."""
        return self._source.curvature_ok

    @property
    def min_clearance(self) -> float:
        """The path's smallest distance to the grown obstacles, metres (exact to disks,
        to within 1e-4 m below to grid cells; ``inf`` without a path or with no obstacle)."""
        c = self._summary.get("min_clearance")
        return math.inf if c is None else float(c)

    @property
    def start_yaw(self) -> float | None:
        """The heading asked for at the start, radians (``None``: none)."""
        return self._summary.get("start_yaw")

    @property
    def goal_yaw(self) -> float | None:
        """The heading asked for at the goal, radians (``None``: none)."""
        return self._summary.get("goal_yaw")

    @property
    def reason(self) -> str | None:
        """Why there is no path when a heading could not be met (``None`` otherwise)."""
        return self._summary.get("reason")

    @property
    def corners(self) -> list[dict[str, Any]]:
        return copy.deepcopy(self._record.get("corners", []))

    @property
    def repair(self) -> dict[str, Any]:
        return copy.deepcopy(self._summary.get("repair", {}))

    @property
    def timing(self) -> dict[str, float]:
        """Seconds: ``search``, ``prune``, ``smooth``, ``total``."""
        return dict(self._source.timing)

    @property
    def stats(self) -> dict[str, Any]:
        """``iterations``, ``tree_nodes``, ``rounds``, ``round_widths``, ``collision_checks``,
        ``guided`` (the search's path is M-RRT's guide's, a chain through a raster of the free
        space, not a tree's)."""
        return copy.deepcopy(self._summary["stats"])

    @property
    def rho(self) -> float:
        """The obstacle coverage density of Eq. 1."""
        return self._source.rho

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Result) and self._record == other._record

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return (
            f"Result(planner={self.planner!r}, seed={self.seed}, status={self.status!r}, "
            f"length={self.length:.3f}, curvature_ok={self.curvature_ok})"
        )


def _unpickle_result(record: dict[str, Any], scenario: Scenario | None) -> Result:
    result = Result(record)
    result._scenario = scenario
    return result


class Smoothed(_Piecewise):
    """What :func:`smooth` produced: ``pieces``, ``length``, ``max_curvature``,
    ``min_turn_radius``, ``curvature_ok``, ``corners``, ``repair`` and the ``polyline`` that
    was smoothed (after any repair)."""

    def __init__(self, record: Mapping[str, Any]) -> None:
        self._record = dict(record)
        self.pieces = _convert.pieces(record["pieces"])
        self.polyline = _convert.array(record["polyline"])
        self.length = _convert.real(record["length"])
        self.max_curvature = _convert.real(record["max_curvature"])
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
    if isinstance(seed, (bool, np.bool_)):
        # A bool is an int to Python (True == 1): refused, as the core refuses any non-integer.
        raise ParameterError(f"seed: must be an integer in [0, {2**64 - 1}], got {seed!r}")
    problem = as_scenario(scenario)
    return Result._from_plan(
        problem._compiled().plan(planner, seed, _convert.plain(params)), problem
    )


def prune(scenario: Scenario | Mapping[str, Any] | PathLike, path: Any) -> np.ndarray:
    """Greedy node deletion (§3.4) of a free polyline (an (n, 2) array or a sequence of
    pairs): an (k, 2) array of the kept points.

    Like :func:`tighten` and :func:`smooth`, it refuses a polyline with a leg that is not free
    (the world's exact segment check, the robot's radius included): :class:`ParameterError`
    names the first such leg, its index and its two ends."""
    world = as_scenario(scenario)._compiled()
    return _convert.array(world.prune(_convert.points_arg(path)))


def tighten(scenario: Scenario | Mapping[str, Any] | PathLike, path: Any) -> np.ndarray:
    """Pull a free polyline (as :func:`prune` takes it) toward the locally shortest path: an
    (k, 2) array."""
    world = as_scenario(scenario)._compiled()
    return _convert.array(world.tighten(_convert.points_arg(path)))


def smooth(scenario: Scenario | Mapping[str, Any] | PathLike, path: Any, **params: Any) -> Smoothed:
    """Smooth a free polyline (as :func:`prune` takes it) with quadratic Béziers (§3.5).
    ``params`` are the post-processing parameters (``smoothing``, ``repair``,
    ``min_turn_radius``, ``prune``, ``tighten``)."""
    world = as_scenario(scenario)._compiled()
    return Smoothed(world.smooth(_convert.points_arg(path), _convert.plain(params)))


# --- Sensor-network missions (mrrt.wsn builds on these) ----------------------------------------


def wsn_record(scenario: Scenario | Mapping[str, Any] | PathLike, **params: Any) -> dict[str, Any]:
    """Run a sensor-network mission in the core; the ``mrrt-wsn/1`` report as a dict
    (:func:`mrrt.wsn_mission` wraps it). A mission file or dict may leave ``start`` and
    ``goal`` out: a mission never reads them."""
    record, tracks = wsn_parts(scenario, **params)
    record["trajectories"] = [t.tolist() for t in tracks]
    return record


def wsn_parts(
    scenario: Scenario | Mapping[str, Any] | PathLike, **params: Any
) -> tuple[dict[str, Any], list[np.ndarray]]:
    """:func:`wsn_record` with the trajectories apart, one (n, 3) array of ``[t, x, y]`` per
    mobile node (the record's own ``trajectories`` left empty)."""
    if isinstance(scenario, (str, os.PathLike)):
        try:
            data = _io.read_document(scenario)
        except _io.DocumentError as e:
            raise ScenarioError(str(e)) from None
        try:
            record, tracks = _core.wsn(_convert.plain(data), _convert.plain(params))
        except ScenarioError as e:
            raise ScenarioError(f"{os.fspath(scenario)}: {e}") from None
    else:
        record, tracks = _core.wsn(scenario_dict(scenario), _convert.plain(params))
    arrays = [np.frombuffer(b, dtype=np.float64).reshape(-1, 3).copy() for b in tracks]
    return record, arrays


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
    arr = _convert.disk_rows(discs, "discs")
    return _core.coverage(arr.tolist(), _convert.bounds_arg(bounds))


def assign(cost: Any) -> list[int | None]:
    """Minimum-cost assignment (the Hungarian algorithm) of the rows of ``cost`` to distinct
    columns; ``None`` or ``inf`` entries mark infeasible pairs (``nan`` is refused). Returns
    each row's column or ``None``; as many rows as feasible pairs allow are assigned, at the
    least total cost among such matchings.

    >>> assign([[4.0, 1.0], [2.0, None]])
    [1, 0]
    """
    return list(_core.assign(_convert.cost_table(cost)))
