"""Closed-loop simulation: a mobile node drives its plan among moving obstacles and replans.

The API half of ``mrrt simulate`` (docs/simulate.md). Like :mod:`mrrt.api`, this module talks
to the Rust core, which does all the work (the unicycle tracker of Eqs. 9-10, the obstacle
prediction, the replanning); here the ``mrrt-sim/1`` log it returns becomes a :class:`SimLog`
of numpy arrays, and :meth:`SimLog.check` re-checks the driven trajectory with the
independent :mod:`mrrt.timecheck`.

>>> import mrrt
>>> scenario = mrrt.dynamic_scenario("series1", n_moving=5, max_speed=1.0, seed=1)
>>> log = mrrt.simulate(scenario, planner="mrrt", seed=0)
>>> log.outcome, log.check(scenario).ok
('reached', True)
"""

from __future__ import annotations

import copy
import json
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from . import _convert, _core, _records, simcheck
from ._convert import PathLike, Piece, RecordFile
from ._core import ParameterError
from .scenario import Scenario, scenario_dict

SimCheck = simcheck.SimCheck

SIM_FORMAT = _records.SIM_FORMAT
OUTCOMES = _records.OUTCOMES


def sim_param_specs() -> list[dict[str, Any]]:
    """The simulator's declared parameters (control rate, horizon, margins, ...): one dict
    per parameter with ``name``, ``kind``, ``default``, ``min``, ``max``, ``unit``, ``doc``."""
    return list(_core.sim_param_specs())


def dynamic_scenario(
    map: str = "low_density", n_moving: int = 10, max_speed: float = 1.0, seed: int = 0
) -> Scenario:
    """One of the paper's worlds (``map`` as in :meth:`Scenario.paper_default`) with
    ``n_moving`` moving obstacles at speeds up to ``max_speed`` m/s, drawn by the core with
    ``seed`` (the same seed gives the same world everywhere)."""
    return Scenario.from_dict(_core.dynamic_scenario(map, n_moving, max_speed, seed))


def simulate(
    scenario: Scenario | Mapping[str, Any] | PathLike,
    planner: str = "mrrt",
    seed: int = 0,
    **params: Any,
) -> SimLog:
    """Drive the scenario's robot from start to goal among its moving obstacles, replanning
    with ``planner`` (``mrrt`` or ``rrt``) whenever a collision is predicted inside the
    horizon. ``params`` are the simulator's and the planner's declared parameters
    (``mrrt params simulate`` lists the simulator's). The GIL is released while the core runs.

    The log keeps the scenario it ran on (``SimLog.scenario``), so a saved log can be
    re-checked from the file alone.
    """
    data = scenario_dict(scenario)
    record, samples, positions, k = _core.simulate(data, planner, seed, _convert.plain(params))
    record.setdefault("scenario", copy.deepcopy(data))
    table = np.frombuffer(samples, dtype=np.float64).reshape(-1, 5).copy()
    obstacles = np.frombuffer(positions, dtype=np.float64).reshape(len(table), k, 2).copy()
    return SimLog._from_arrays(record, table, obstacles)


# --- The log --------------------------------------------------------------------------------


class SimLog(RecordFile):
    """A ``mrrt-sim/1`` log (docs/simulate.md) with its samples as numpy arrays.

    ``t`` (n,), ``xy`` (n, 2), ``theta`` (n,), ``u`` (n,) are the driven trajectory;
    ``obstacles`` (n, k, 2) the moving obstacles at each sample; ``replans`` a list of
    ``{"t", "latency_s", "reason"}``; ``plans`` a list of ``(t, pieces)``, the plan in force
    from time ``t`` on; ``outcome`` one of ``reached``, ``collision``, ``timeout``,
    ``stuck``. Construction validates the record and raises :class:`mrrt.ScenarioError`
    naming the bad field.
    """

    _FRESH = _records.ARRAYS

    def __init__(self, record: Mapping[str, Any]) -> None:
        samples, obstacles = _records.validate_log(record)
        rest = {k: copy.deepcopy(v) for k, v in record.items() if k not in _records.ARRAYS}
        self._adopt(rest, samples, obstacles)

    @classmethod
    def _from_arrays(
        cls, record: dict[str, Any], samples: np.ndarray, obstacles: np.ndarray
    ) -> SimLog:
        """A log from a record no one else holds (fresh from the core), its samples and
        obstacle centres given as arrays: validated, not copied."""
        _records.validate_log_arrays(record, samples, obstacles)
        obj = cls.__new__(cls)
        obj._adopt({k: v for k, v in record.items() if k not in _records.ARRAYS}, samples,
                   obstacles)  # fmt: skip
        return obj

    def _adopt(self, record: dict[str, Any], samples: np.ndarray, obstacles: np.ndarray) -> None:
        """Keep every field but the two long ones, which live as arrays only."""
        self._record = record
        self._samples = samples
        self.obstacles = obstacles
        self.t, self.theta, self.u = samples[:, 0], samples[:, 3], samples[:, 4]
        self.xy = samples[:, 1:3].copy()
        self.plans = [
            (float(p["t"]), _convert.pieces(p["pieces"])) for p in self._record.get("plans") or []
        ]

    def _file_record(self) -> dict[str, Any]:
        """The ``mrrt-sim/1`` object, samples and obstacle centres as lists, keys in the
        order the format lists them."""
        out: dict[str, Any] = {"format": self._record["format"]}
        out["samples"] = [dict(zip(_records.SAMPLE_KEYS, row)) for row in self._samples.tolist()]
        out["obstacle_positions"] = self.obstacles.tolist()
        out.update((k, v) for k, v in self._record.items() if k != "format")
        return out

    def _json_parts(self) -> list[bytes]:
        """The log's file as UTF-8 pieces; the samples and obstacle centres are written by the
        core straight from the arrays (a long run's log in a fraction of a second, not tens)."""
        samples, positions = _core.log_arrays_json(
            np.ascontiguousarray(self._samples, dtype=np.float64).tobytes(),
            np.ascontiguousarray(self.obstacles, dtype=np.float64).tobytes(),
            self.obstacles.shape[1],
        )
        rest = {k: v for k, v in self._record.items() if k != "format"}  # outcome at least
        tail = json.dumps(rest, separators=(",", ":"), allow_nan=False)[1:]
        head = json.dumps({"format": self._record["format"]}, separators=(",", ":"))[:-1]
        return [
            f'{head},"samples":'.encode(),
            samples,
            b',"obstacle_positions":',
            positions,
            f",{tail}".encode(),
        ]

    # Fields.
    @property
    def outcome(self) -> str:
        return self._record["outcome"]

    @property
    def reached(self) -> bool:
        return self.outcome == "reached"

    @property
    def replans(self) -> list[dict[str, Any]]:
        return copy.deepcopy(self._record["replans"])

    @property
    def latencies(self) -> np.ndarray:
        """Seconds each replan took, in order."""
        return np.array([r["latency_s"] for r in self._record["replans"]], dtype=float)

    @property
    def min_clearance(self) -> float:
        """Smallest clearance to any obstacle over the run, metres (``inf`` with nothing near)."""
        mc = self._record["min_clearance"]
        return math.inf if mc is None else float(mc)

    @property
    def contacts(self) -> list[dict[str, Any]]:
        return copy.deepcopy(self._record.get("contacts") or [])

    @property
    def stops(self) -> list[Any]:
        return copy.deepcopy(self._record.get("stops") or [])

    @property
    def config(self) -> dict[str, Any]:
        return copy.deepcopy(self._record.get("config") or {})

    def _real_field(self, key: str) -> float:
        value = self._record.get(key)
        return math.nan if value is None else float(value)

    @property
    def speed(self) -> float:
        """Forward speed v the node drove with, m/s (``nan`` if the log does not say)."""
        return self._real_field("speed")

    @property
    def max_angular_speed(self) -> float:
        """U_max the tracker had to respect, rad/s (``nan`` if the log does not say)."""
        return self._real_field("max_angular_speed")

    @property
    def dt(self) -> float:
        """The control period, seconds (``nan`` if the log does not say)."""
        return self._real_field("dt")

    @property
    def max_cross_track(self) -> float:
        """The simulator's own largest cross-track error while driving, metres."""
        return self._real_field("max_cross_track")

    @property
    def planner(self) -> str | None:
        return self._record.get("planner")

    @property
    def seed(self) -> int | None:
        return self._record.get("seed")

    @property
    def scenario(self) -> Scenario | None:
        """The scenario the log was made on, when the log holds it."""
        data = self._record.get("scenario")
        return None if data is None else Scenario.from_dict(data)

    @property
    def driven_length(self) -> float:
        """Metres driven (the log's own figure, else the chord length of the samples)."""
        value = self._record.get("driven_length")
        if value is not None:
            return float(value)
        return float(np.sum(np.linalg.norm(np.diff(self.xy, axis=0), axis=1)))

    @property
    def time_to_goal(self) -> float:
        """Seconds from start to goal (``nan`` unless the goal was reached)."""
        value = self._record.get("time_to_goal")
        if value is None:
            return float(self.t[-1]) if self.reached else math.nan
        return float(value)

    def position_at(self, t: float) -> np.ndarray:
        """The node's position at time ``t`` (linear between samples)."""
        return np.array([np.interp(t, self.t, self.xy[:, 0]), np.interp(t, self.t, self.xy[:, 1])])

    def plan_at(self, t: float) -> list[Piece]:
        """The pieces of the plan in force at time ``t`` (empty before the first)."""
        current: list[Piece] = []
        for start, pieces in self.plans:
            if start <= t:
                current = pieces
        return current

    def stats(self) -> dict[str, float]:
        """The figures a summary or a benchmark reports: ``time_to_goal``, ``driven_length``,
        ``replans``, ``latency_median``, ``latency_p99`` (seconds; ``nan`` with no replan),
        ``min_clearance``, ``max_abs_u``."""
        lat = self.latencies
        return {
            "time_to_goal": self.time_to_goal,
            "driven_length": self.driven_length,
            "replans": float(len(lat)),
            "latency_median": float(np.median(lat)) if lat.size else math.nan,
            "latency_p99": float(np.percentile(lat, 99)) if lat.size else math.nan,
            "min_clearance": self.min_clearance,
            "max_abs_u": float(np.max(np.abs(self.u))),
        }

    def check(self, scenario: Scenario | Mapping[str, Any] | None = None) -> simcheck.SimCheck:
        """Re-check the driven trajectory with :mod:`mrrt.timecheck`, which shares no code
        with the core (:func:`mrrt.simcheck.check_log` says how). ``scenario`` defaults to the
        one the log holds."""
        if scenario is None:
            if "scenario" not in self._record:
                raise ParameterError("scenario: this log holds none; pass the scenario")
            data: Mapping[str, Any] = self._record["scenario"]
        else:
            data = scenario_dict(scenario)
        return simcheck.check_log(self.t, self.xy, self.obstacles, self.speed, data)

    # Files: to_dict, to_json, save and load come from RecordFile, the pieces from above.

    def __eq__(self, other: object) -> bool:
        return (
            isinstance(other, SimLog)
            and self._record == other._record
            and np.array_equal(self._samples, other._samples)
            and np.array_equal(self.obstacles, other.obstacles)
        )

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return (
            f"SimLog(planner={self.planner!r}, seed={self.seed}, outcome={self.outcome!r}, "
            f"samples={len(self.t)}, replans={len(self._record['replans'])})"
        )
