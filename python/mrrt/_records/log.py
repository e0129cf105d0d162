"""A ``mrrt-sim/1`` log read back (docs/simulate.md): every field, the samples' times
increasing, one list of obstacle centres per sample, as many as the scenario's moving ones."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .. import _core
from .._core import ScenarioError
from .common import extras, head, scenario, specs
from .fields import (
    COORD,
    bad,
    boolean,
    get,
    got,
    integer,
    listing,
    mapping,
    number,
    numeric,
    params,
    rows,
    string,
)
from .pieces import pieces

SIM_FORMAT = "mrrt-sim/1"
SIM_REQUIRED = ("samples", "obstacle_positions", "replans", "outcome", "min_clearance")
OUTCOMES = ("reached", "collision", "timeout", "stuck", "wall_time")
SAMPLE_KEYS = ("t", "x", "y", "theta", "u")
ARRAYS = ("samples", "obstacle_positions")
_SIM_NUMBERS = (
    "driven_length",
    "speed",
    "max_angular_speed",
    "min_turn_radius",
    "plan_turn_radius",
    "robot_radius",
    "dt",
    "initial_plan_latency_s",
    "max_cross_track",
    "time_to_goal",
)
_SIM_KEYS = (
    "format",
    *SIM_REQUIRED,
    *_SIM_NUMBERS,
    "plans",
    "contacts",
    "stops",
    "config",
    "planner_params",
    "planner",
    "seed",
    "scenario",
)
_REPLAN_RESULTS = ("detour", "full", "none")


def validate_log(record: Any) -> tuple[np.ndarray, np.ndarray]:
    """Check a simulation log read from a file; returns its samples as an (n, 5) array of
    ``t, x, y, theta, u`` and the moving obstacles' centres as an (n, k, 2) array."""
    r = head(record, SIM_FORMAT, "a log", SIM_REQUIRED)
    samples = _samples(r["samples"])
    obstacles = _obstacle_positions(r["obstacle_positions"], len(samples))
    _fields(r, samples, obstacles)
    return samples, obstacles


def validate_log_arrays(record: Any, samples: np.ndarray, obstacles: np.ndarray) -> None:
    """Check a log whose samples and obstacle centres come as arrays (the core's), against
    the same rules as :func:`validate_log`; ``record`` holds every other field."""
    r = head(record, SIM_FORMAT, "a log", tuple(k for k in SIM_REQUIRED if k not in ARRAYS))
    if samples.ndim != 2 or samples.shape[1] != 5 or not len(samples):
        raise bad("samples", "must be a non-empty list of {t, x, y, theta, u}")
    _in_range(samples, "samples", SAMPLE_KEYS)
    _times(samples)
    if obstacles.ndim != 3 or obstacles.shape[0] != len(samples) or obstacles.shape[2] != 2:
        raise bad("obstacle_positions", f"must hold one list per sample ({len(samples)})")
    _in_range(obstacles.reshape(len(samples), -1), "obstacle_positions", None)
    _fields(r, samples, obstacles)


def _in_range(table: np.ndarray, path: str, keys: Sequence[str] | None) -> None:
    ok = np.abs(table) <= COORD  # NaN fails
    if not ok.all():
        i, j = (int(v) for v in np.argwhere(~ok)[0])
        where = f"{path}[{i}].{keys[j]}" if keys else f"{path}[{i}][{j // 2}][{j % 2}]"
        raise bad(where, f"must be a finite number within +/-{COORD:g}, got {table[i, j]}")


def _times(table: np.ndarray) -> None:
    early = table[:, 0] < 0
    if early.any():
        i = int(np.flatnonzero(early)[0])
        raise bad(f"samples[{i}].t", f"must be >= 0, got {table[i, 0]}")
    back = np.diff(table[:, 0]) <= 0
    if back.any():
        raise bad(f"samples[{int(np.flatnonzero(back)[0]) + 1}].t", "times must increase strictly")


def _fields(r: Mapping[str, Any], samples: np.ndarray, obstacles: np.ndarray) -> None:
    """Every field but the samples and the obstacle centres (given as arrays)."""
    if "scenario" in r:
        s = scenario(r["scenario"], "scenario")
        moving = len(s.get("moving_obstacles") or [])
        if obstacles.shape[1] != moving:
            raise bad(
                "obstacle_positions",
                f"{obstacles.shape[1]} obstacles per sample, but the scenario has {moving} moving",
            )
    _replans(r["replans"])
    string(r["outcome"], "outcome", OUTCOMES)
    number(r["min_clearance"], "min_clearance", null=True)
    if r.get("plans") is not None:
        _plans(r["plans"])
    if r.get("contacts") is not None:
        _contacts(r["contacts"], obstacles.shape[1])
    if r.get("stops") is not None:
        stops = rows(r["stops"], "stops", lo=0.0)
        backwards = stops[:, 1] < stops[:, 0]
        if backwards.any():
            i = int(np.flatnonzero(backwards)[0])
            raise bad(f"stops[{i}]", f"ends before it starts: {stops[i].tolist()}")
    if r.get("config") is not None:
        params(r["config"], "config", _core.sim_param_specs())
    if "planner" in r:
        string(r["planner"], "planner", null=True)
    if r.get("planner_params") is not None:
        params(r["planner_params"], "planner_params", specs(r.get("planner")))
    if "seed" in r:
        integer(r["seed"], "seed", null=True)
    for key in _SIM_NUMBERS:
        if key in r:
            number(r[key], key, 0.0, COORD, null=True)
    extras(r, _SIM_KEYS)


def _samples(value: Any) -> np.ndarray:
    seq = listing(value, "samples", "a non-empty list of {t, x, y, theta, u}")
    if not seq:
        raise bad("samples", "must be a non-empty list of {t, x, y, theta, u}")
    try:
        table = rows([[s[k] for k in SAMPLE_KEYS] for s in seq], "samples", 5, lo=-COORD)
    except (TypeError, KeyError, IndexError, ScenarioError):
        table = _samples_slowly(seq)
    early = table[:, 0] < 0
    if early.any():
        i = int(np.flatnonzero(early)[0])
        number(seq[i]["t"], f"samples[{i}].t", 0.0, COORD)
    _times(table)
    return table


def _samples_slowly(seq: Sequence[Any]) -> np.ndarray:
    """The samples entry by entry, to name the first bad one."""
    table = np.empty((len(seq), 5))
    for i, s in enumerate(seq):
        where = f"samples[{i}]"
        if not isinstance(s, Mapping):
            raise bad(where, f"must be an object with t, x, y, theta, u, got {got(s)}")
        for k, key in enumerate(SAMPLE_KEYS):
            table[i, k] = number(get(s, key, where), f"{where}.{key}")
    return table


def _obstacle_positions(value: Any, n: int) -> np.ndarray:
    seq = listing(value, "obstacle_positions", "a list with one list of [x, y] per sample")
    if len(seq) != n:
        raise bad("obstacle_positions", f"must hold one list per sample ({n}), got {len(seq)}")
    k = len(rows(seq[0], "obstacle_positions[0]"))
    arr = numeric(seq) if k else None
    if arr is not None and arr.shape == (n, k, 2) and bool(np.all(np.abs(arr) <= COORD)):
        return arr
    out = np.zeros((n, k, 2))
    for i, p in enumerate(seq):
        where = f"obstacle_positions[{i}]"
        arr = rows(p, where)
        if len(arr) != k:
            raise bad(where, f"every sample must list the same {k} [x, y] points, got {len(arr)}")
        out[i] = arr
    return out


def _replans(value: Any) -> None:
    for i, r in enumerate(listing(value, "replans", "a list of {t, latency_s, reason}")):
        where = f"replans[{i}]"
        m = mapping(r, where)
        number(get(m, "t", where), f"{where}.t", 0.0, COORD)
        number(get(m, "latency_s", where), f"{where}.latency_s", 0.0, COORD)
        string(get(m, "reason", where), f"{where}.reason")
        if "result" in m:
            string(m["result"], f"{where}.result", _REPLAN_RESULTS)
        for key in ("planner_calls", "rounds"):
            if key in m:
                integer(m[key], f"{where}.{key}")
        if "planner_s" in m:
            number(m["planner_s"], f"{where}.planner_s", 0.0, COORD)
        extras(m, ("t", "latency_s", "reason", "result", "planner_calls", "rounds",
                    "planner_s"), where)  # fmt: skip


def _plans(value: Any) -> None:
    last = -math.inf
    for i, p in enumerate(listing(value, "plans", "a list of {t, pieces}")):
        where = f"plans[{i}]"
        m = mapping(p, where)
        t = number(get(m, "t", where), f"{where}.t", 0.0, COORD)
        assert t is not None
        if t < last:
            raise bad(f"{where}.t", f"{t} is before the previous plan's {last}")
        last = t
        pieces(get(m, "pieces", where), f"{where}.pieces")
        extras(m, ("t", "pieces"), where)


def _contacts(value: Any, k: int) -> None:
    for i, c in enumerate(listing(value, "contacts", "a list of {t, kind, obstacle, unavoidable}")):
        where = f"contacts[{i}]"
        m = mapping(c, where)
        number(get(m, "t", where), f"{where}.t", 0.0, COORD)
        string(get(m, "kind", where), f"{where}.kind", ("moving", "static"))
        integer(get(m, "obstacle", where), f"{where}.obstacle", 0, k - 1, null=True)
        boolean(get(m, "unavoidable", where), f"{where}.unavoidable")
        extras(m, ("t", "kind", "obstacle", "unavoidable"), where)
