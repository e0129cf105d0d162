"""What the three formats check alike: the format and the required keys, keys a format does
not define, declared parameters, and an embedded scenario."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from .. import _core
from .._core import ScenarioError
from ..scenario import Scenario
from .fields import COORD, DEPTH, at, bad, got, mapping, nested_deeper, number, plain_json, point


def head(record: Any, fmt: str, what: str, required: Sequence[str]) -> Mapping[str, Any]:
    """The record as an object of format ``fmt`` with every key of ``required``."""
    if not isinstance(record, Mapping):
        raise bad(what.split()[-1], f"must be a JSON object, got {got(record)}")
    if record.get("format") != fmt:
        raise bad("format", f"{what} must have format {fmt!r}, got {record.get('format')!r}")
    for key in required:
        if key not in record:
            raise bad(key, f"missing from {what}")
    return record


def extras(record: Mapping[str, Any], known: Sequence[str], path: str = "") -> None:
    for key, value in record.items():
        if key not in known:
            plain_json(value, at(path, key))


def specs(planner: Any) -> list[dict[str, Any]]:
    """The declared parameters of ``planner`` (none for a name this version does not know)."""
    return _core.param_specs(planner) if planner in _core.planner_names() else []


def scenario(value: Any, path: str, *, endpoints: bool = True) -> Mapping[str, Any]:
    """A scenario the core accepts (its check, the start and goal free). Without ``endpoints``
    (a mission's, which never reads its start and goal, docs/wsn.md) they are left out of the
    check; a grid's map file is not read here (it is when the scenario is used)."""
    data = mapping(value, path)
    for key, v in data.items():
        if nested_deeper(v, DEPTH):
            raise bad(at(path, key), f"nested more than {DEPTH} deep")
        if key != "failures":  # node indices and a seed, not lengths
            magnitudes(v, at(path, key))
    probe = dict(data)
    grid = data.get("grid")
    if isinstance(grid, Mapping) and "file" in grid:
        del probe["grid"]
    if not endpoints:
        b = data.get("bounds")
        ok = isinstance(b, (list, tuple)) and len(b) == 4
        nums = ok and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in b)
        centre = [0.5 * (b[0] + b[2]), 0.5 * (b[1] + b[3])] if nums else [0.0, 0.0]
        probe["start"] = probe["goal"] = centre
        for key in ("start", "goal"):
            if key in data:
                point(data[key], f"{path}.{key}")
    try:
        Scenario.from_dict(probe)
    except ScenarioError as e:
        # The core names the field first; start and goal come last in its order of checks.
        field, _, reason = str(e).partition(": ")
        if endpoints or field not in ("start", "goal"):
            where = path if field == "scenario" else f"{path}.{field}"
            raise bad(where, reason) from None
    return data


def magnitudes(value: Any, path: str) -> None:
    """Every number in ``value`` (through objects and lists) finite and at most COORD in
    magnitude: the core asks finiteness, a reader drawing or re-checking the scenario more."""
    if isinstance(value, Mapping):
        for key, v in value.items():
            magnitudes(v, at(path, key))
    elif isinstance(value, (list, tuple)):
        for i, v in enumerate(value):
            magnitudes(v, f"{path}[{i}]")
    elif (
        isinstance(value, (int, float)) and not isinstance(value, bool) and not abs(value) <= COORD
    ):
        number(value, path)
