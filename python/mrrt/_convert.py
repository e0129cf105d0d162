"""Values between Python and the core, and between records and files.

Into the core: :func:`plain` (numpy values, tuples and mappings as plain lists, numbers and
dicts), :func:`scenario_fields` (a scenario's fields, numpy arrays of points and disks in the
file's shapes), :func:`points_arg` (a polyline), :func:`disk_rows`, :func:`bounds_arg` and
:func:`cost_table`. An array of the wrong shape is refused here in one line naming the argument
and the shape it must have; everything else is checked by the core. Out of it: :func:`array`
(points as an (n, 2) array), :func:`real` (``null`` as ``inf``), :class:`Piece` with
:func:`pieces` (from a record's piece objects) and :func:`pieces_flat` (from the core's flat
form), :func:`dense` (points along pieces). :class:`FileRecord` answers a result record read
from a file as the core's ``Plan`` answers one it holds, and :class:`RecordFile` gives a record
class its file methods.
"""

from __future__ import annotations

import copy
import json
import math
import os
from collections.abc import Mapping, Sequence
from typing import Any, NamedTuple, Union

import numpy as np

from . import io as _io
from ._core import ParameterError, ScenarioError

PathLike = Union[str, "os.PathLike[str]"]

_SCALARS = (str, int, float, bool, type(None))


def plain(value: Any) -> Any:
    """Numpy arrays and scalars, tuples and mappings as plain lists, numbers and dicts."""
    kind = type(value)
    if kind in _SCALARS:
        return value
    if kind is dict:
        return {k: v if type(v) in _SCALARS else plain(v) for k, v in value.items()}
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Mapping):
        return {k: plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    return value


def _numbers(value: Any) -> np.ndarray | None:
    """``value`` as a float array when it is numbers (an array, or nested lists of ints and
    floats, no bools); ``None`` otherwise, and the core names what is wrong."""
    if isinstance(value, (str, bytes, Mapping)) or value is None:
        return None
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError):  # ragged
        return None
    if arr.dtype.kind not in "iuf":
        return None
    if not isinstance(value, np.ndarray) and _holds_bool(value):
        return None
    return arr.astype(float)


def _holds_bool(value: Any) -> bool:
    """Whether nested lists hold a ``bool`` (numpy turns ``[1, True]`` into ``[1, 1]``)."""
    if isinstance(value, (bool, np.bool_)):
        return True
    if isinstance(value, (list, tuple)):
        return any(_holds_bool(v) for v in value)
    return False


def _shape(arr: np.ndarray) -> str:
    return str(tuple(arr.shape))


def _empty(arr: np.ndarray) -> bool:
    """Whether ``arr`` holds no rows (shape (0,) or (0, k))."""
    return arr.ndim >= 1 and arr.shape[0] == 0


def points_arg(path: Any, name: str = "path") -> list[list[float]]:
    """A polyline as a list of [x, y] lists: an (n, 2) array or a sequence of pairs (the core
    checks finiteness and the number of points)."""
    arr = _numbers(path)
    if arr is None:
        raise ParameterError(f"{name}: must be a sequence of [x, y] pairs of numbers")
    if _empty(arr):
        return []
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ParameterError(
            f"{name}: must be an (n, 2) array of [x, y] points, got shape {_shape(arr)}"
        )
    return arr.tolist()


def disk_rows(value: Any, name: str, error: type[ValueError] = ParameterError) -> np.ndarray:
    """Disks as an (n, 3) float array of ``[x, y, r]`` rows (from an array or a sequence of
    triples); ``error`` names ``name`` and the shape otherwise."""
    arr = _numbers(value)
    if arr is None:
        raise error(f"{name}: must be an (n, 3) array of [x, y, r] disks")
    if _empty(arr):
        return np.empty((0, 3))
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise error(f"{name}: must be an (n, 3) array of [x, y, r] disks, got shape {_shape(arr)}")
    return arr


def bounds_arg(bounds: Any, name: str = "bounds") -> list[float]:
    """A box ``[xmin, ymin, xmax, ymax]`` (a sequence or an array of shape (4,))."""
    arr = _numbers(bounds)
    if arr is None or arr.shape != (4,):
        got = "" if arr is None else f", got shape {_shape(arr)}"
        raise ParameterError(f"{name}: must be [xmin, ymin, xmax, ymax], shape (4,){got}")
    return arr.tolist()


def cost_table(cost: Any) -> list[list[float | None]]:
    """An assignment's cost table (rows of numbers, ``None`` for an infeasible pair; a 2-D
    array) as lists of floats and ``None``."""
    if isinstance(cost, np.ndarray):
        if cost.ndim != 2:
            raise ParameterError(f"cost: must be a 2-D table, got shape {_shape(cost)}")
        cost = cost.tolist()
    if isinstance(cost, (str, bytes, Mapping)) or not isinstance(cost, Sequence):
        raise ParameterError("cost: must be a 2-D table (a list of rows of numbers or None)")
    rows: list[list[float | None]] = []
    for i, row in enumerate(cost):
        if isinstance(row, (str, bytes, Mapping)) or not isinstance(row, (Sequence, np.ndarray)):
            raise ParameterError(f"cost[{i}]: must be a row of numbers or None")
        try:
            rows.append([None if c is None else float(c) for c in row])
        except (TypeError, ValueError):
            raise ParameterError(f"cost[{i}]: must be a row of numbers or None") from None
    return rows


# --- Scenario fields -----------------------------------------------------------------------


def _point_field(value: Any, name: str, size: int = 2, what: str = "a point [x, y]") -> Any:
    """A point-like field: an array must have shape (size,); anything else goes to the core
    as it is."""
    if isinstance(value, np.ndarray):
        arr = _numbers(value)
        if arr is None or arr.shape != (size,):
            raise ScenarioError(
                f"{name}: must be {what}, shape ({size},), got {_array_kind(value)}"
            )
        return arr.tolist()
    return plain(value)


def _array_kind(value: np.ndarray) -> str:
    if value.dtype.kind not in "iuf":
        return f"an array of {value.dtype}"
    return f"shape {_shape(value)}"


def _positions_field(value: Any, name: str) -> Any:
    """An (n, 2) array of positions as [x, y] lists; anything else to the core as it is."""
    if isinstance(value, np.ndarray):
        arr = _numbers(value)
        if arr is None or not (_empty(arr) or (arr.ndim == 2 and arr.shape[1] == 2)):
            raise ScenarioError(
                f"{name}: must be an (n, 2) array of [x, y] points, got {_array_kind(value)}"
            )
        return arr.reshape(-1, 2).tolist()
    return plain(value)


def _disks_field(value: Any, name: str) -> Any:
    """Obstacles: an (n, 3) array (or a list of [x, y, r] triples) as circle objects; a list
    of objects to the core as it is."""
    rows = isinstance(value, np.ndarray) or (
        isinstance(value, (list, tuple))
        and len(value) > 0
        and not any(isinstance(v, Mapping) for v in value)
        and _numbers(value) is not None
    )
    if not rows:
        return plain(value)
    disks = disk_rows(value, name, ScenarioError)
    return [{"type": "circle", "center": [x, y], "radius": r} for x, y, r in disks.tolist()]


def _nodes_field(value: Any, name: str) -> Any:
    """Static or mobile nodes: an object whose ``positions`` may be an array, or an (n, 2)
    array of positions alone (the default radius)."""
    if isinstance(value, Mapping):
        out = plain(value)
        if "positions" in value:
            out["positions"] = _positions_field(value["positions"], f"{name}.positions")
        return out
    if isinstance(value, np.ndarray):
        return {"positions": _positions_field(value, name)}
    return plain(value)


def _moving_field(value: Any, name: str) -> Any:
    """Moving obstacles: a list of objects, or an (n, 5) array of ``[x, y, r, vx, vy]``
    (constant velocities)."""
    if not isinstance(value, np.ndarray):
        return plain(value)
    arr = _numbers(value)
    if arr is None or not (_empty(arr) or (arr.ndim == 2 and arr.shape[1] == 5)):
        raise ScenarioError(
            f"{name}: must be an (n, 5) array of [x, y, r, vx, vy] obstacles, "
            f"got {_array_kind(value)}"
        )
    return [
        {"center": [x, y], "radius": r, "velocity": [vx, vy]}
        for x, y, r, vx, vy in arr.reshape(-1, 5).tolist()
    ]


_FIELDS: dict[str, Any] = {
    "bounds": lambda v, n: _point_field(v, n, 4, "[xmin, ymin, xmax, ymax]"),
    "start": _point_field,
    "goal": _point_field,
    "obstacles": _disks_field,
    "static_nodes": _nodes_field,
    "mobile_nodes": _nodes_field,
    "moving_obstacles": _moving_field,
}


def scenario_fields(data: Mapping[str, Any]) -> dict[str, Any]:
    """A scenario's fields as the core reads them: arrays of the file's shapes as lists
    (``obstacles`` an (n, 3) array of ``[x, y, r]``, node ``positions`` (n, 2), ``start`` and
    ``goal`` (2,), ``bounds`` (4,), ``moving_obstacles`` (n, 5) of ``[x, y, r, vx, vy]``),
    numpy scalars as numbers. A wrong shape raises :class:`ScenarioError` naming the field."""
    return {
        k: _FIELDS[k](v, k) if k in _FIELDS else plain(v)  # type: ignore[index]
        for k, v in data.items()
    }


def array(points: Any) -> np.ndarray:
    """Points from the core as an (n, 2) float array ((0, 2) when there are none)."""
    return np.asarray(points, dtype=float).reshape(-1, 2)


def real(value: float | None) -> float:
    """A JSON number that may be ``null`` (unbounded) as a float."""
    return math.inf if value is None else float(value)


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


def _arc(r: Mapping[str, Any]) -> tuple[tuple[float, float, float, float, float], np.ndarray]:
    """An arc record's ``(cx, cy, radius, start_angle, end_angle)`` and its two ends."""
    (cx, cy), radius = r["center"], float(r["radius"])
    a0, a1 = float(r["start_angle"]), float(r["end_angle"])
    ends = np.array([[cx + radius * math.cos(a), cy + radius * math.sin(a)] for a in (a0, a1)])
    return (float(cx), float(cy), radius, a0, a1), ends


def _piece(r: Mapping[str, Any]) -> Piece:
    if r["type"] == "arc":
        arc, ends = _arc(r)
        return Piece("arc", ends, arc)
    return Piece(str(r["type"]), array(r["points"]))


def pieces(records: Sequence[Mapping[str, Any]]) -> list[Piece]:
    """Pieces from a record's piece objects (``{"type": "line", "points": ...}``, ...)."""
    return [_piece(r) for r in records]


def _points_per_piece(kind: str) -> int:
    return 3 if kind == "quad_bezier" else 2


def pieces_flat(kinds: Sequence[str], xy: Sequence[float], arcs: Sequence[float]) -> list[Piece]:
    """Pieces from the core's flat form (``Plan.pieces_flat``): one array of all the points,
    each piece's points a slice of it (the slices do not overlap)."""
    pts = np.array(xy, dtype=float).reshape(-1, 2)
    out: list[Piece] = []
    i = k = 0
    for kind in kinds:
        n = _points_per_piece(kind)
        arc = None
        if kind == "arc":
            cx, cy, r, a0, a1 = arcs[5 * k : 5 * k + 5]
            arc = (cx, cy, r, a0, a1)
            k += 1
        out.append(Piece(kind, pts[i : i + n], arc))
        i += n
    return out


def dense(chain: Sequence[Piece], step: float) -> np.ndarray:
    """Points along a chain of pieces, its start included, chords at most ``step`` long."""
    if not chain:
        return np.empty((0, 2))
    chunks = [chain[0].points[:1]]
    for p in chain:
        # The control polygon is at least as long as the curve, so chords stay <= step.
        n = max(1, math.ceil(p.span() / step))
        chunks.append(p.eval(np.linspace(0.0, 1.0, n + 1)[1:]))
    return np.concatenate(chunks)


# --- Records -------------------------------------------------------------------------------


class FileRecord:
    """A ``mrrt-result/1`` record read from a file, answering what the core's ``Plan``
    answers (the same getters, ``summary()`` and ``record()``), so that a result reads its
    fields one way wherever it came from. Fields a record may lack read as an older file
    meant them: no curvature bound (``inf``), no radius or density (``nan``), not verified."""

    __slots__ = ("_r",)

    def __init__(self, record: dict[str, Any]) -> None:
        self._r = record

    def summary(self) -> dict[str, Any]:
        return self._r

    def record(self) -> dict[str, Any]:
        return self._r

    @property
    def status(self) -> str:
        return self._r["status"]

    @property
    def planner(self) -> str:
        return self._r["planner"]

    @property
    def seed(self) -> int:
        return self._r["seed"]

    @property
    def length(self) -> float:
        return real(self._r["length"])

    @property
    def max_curvature(self) -> float:
        return real(self._r.get("max_curvature"))

    @property
    def min_turn_radius(self) -> float:
        return float(self._r.get("min_turn_radius", math.nan))

    @property
    def curvature_ok(self) -> bool:
        return bool(self._r.get("curvature_ok", False))

    @property
    def rho(self) -> float:
        return float(self._r.get("rho", math.nan))

    @property
    def raw_xy(self) -> np.ndarray:
        return array(self._r["raw_path"]).ravel()

    @property
    def pruned_xy(self) -> np.ndarray:
        return array(self._r["pruned_path"]).ravel()

    @property
    def ends_xy(self) -> np.ndarray:
        ends = [np.asarray(self._r[k], dtype=float) for k in ("start", "goal")]
        if any(e.shape != (2,) for e in ends):
            raise ValueError("start and goal must be [x, y]")
        return np.concatenate(ends)

    @property
    def pieces_flat(self) -> tuple[list[str], list[float], list[float]]:
        kinds: list[str] = []
        xy: list[float] = []
        arcs: list[float] = []
        for i, r in enumerate(self._r["pieces"]):
            kind = str(r["type"])
            if kind == "arc":
                arc, points = _arc(r)
                arcs.extend(arc)
            else:
                points = array(r["points"])
                if len(points) != _points_per_piece(kind):
                    raise ValueError(f"pieces[{i}]: a {kind} has {_points_per_piece(kind)} points")
            kinds.append(kind)
            xy.extend(points.ravel().tolist())
        return kinds, xy, arcs

    @property
    def timing(self) -> list[tuple[str, float]]:
        return list(self._r["timing"].items())


class RecordFile:
    """``to_dict``, ``to_json``, ``save`` and ``load`` of a record class kept as one JSON object
    (:class:`~mrrt.Result`, :class:`~mrrt.SimLog`, :class:`~mrrt.WsnReport`). A subclass is
    built from the record's dict (raising :class:`ScenarioError` naming the field) and keeps it
    in ``_record``, or overrides :meth:`_file_record`. A subclass holding long fields as arrays
    names them in ``_FRESH`` (its ``_file_record`` builds them anew, so ``to_dict`` need not copy
    them) and may write its file in pieces (:meth:`_json_parts`). An object pickles as its
    record."""

    _record: Any
    _FRESH: tuple[str, ...] = ()

    def _file_record(self) -> dict[str, Any]:
        return self._record

    def _json_parts(self) -> list[bytes]:
        """The record's file as UTF-8 pieces, written one after another."""
        return [json.dumps(self._file_record(), separators=(",", ":"), allow_nan=False).encode()]

    def __reduce__(self) -> tuple[Any, ...]:
        """Pickled as the record; the copy is rebuilt (and validated) from it."""
        return (type(self), (self._file_record(),))

    def to_dict(self) -> dict[str, Any]:
        """The record as plain Python values."""
        out = self._file_record()
        return {k: v if k in self._FRESH else copy.deepcopy(v) for k, v in out.items()}

    def to_json(self) -> str:
        """The text of the record's file."""
        return b"".join(self._json_parts()).decode()

    def save(self, path: PathLike) -> None:
        """Write the record's file (JSON) to ``path``, piece by piece (a long record's text is
        never held twice)."""
        try:
            _io.write_bytes(path, [*self._json_parts(), b"\n"])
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


def settings(pairs: Sequence[tuple[str, str]]) -> dict[str, str]:
    """The ``--set KEY=VALUE`` pairs as a dict; a key given twice is refused, naming both
    values (the last one winning silently would hide a typo)."""
    out: dict[str, str] = {}
    for key, value in pairs:
        if key in out:
            raise ParameterError(
                f"--set {key}: given twice ({out[key]!r} and {value!r}); give each parameter once"
            )
        out[key] = value
    return out
