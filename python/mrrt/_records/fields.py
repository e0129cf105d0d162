"""The checks a record read back is made of, one field at a time (the formats put them
together: :mod:`.result`, :mod:`.log`, :mod:`.report`).

Each check takes a value and its field path (``pieces[3].end_angle``), returns the value in
the form a reader wants (a float, an (n, 2) array, ...) and raises :class:`ScenarioError`
whose message starts with that path when the value is not what the field holds. Numbers are
plain ints and floats (never ``bool``), finite, and at most :data:`COORD` in magnitude unless
a field says otherwise. Arrays are checked with numpy, about as fast as they convert (a
100,000-point tree in a tenth of a second or so); only a bad array is walked in Python, to
name its first bad entry.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Iterable, Mapping, Sequence
from itertools import chain
from typing import Any

import numpy as np

from .._core import ScenarioError

COORD = 1e12
"""Metres (and seconds): the largest magnitude a coordinate, length or time may have."""
U64 = 2**64 - 1
"""The largest seed or count a record may hold."""
DEPTH = 32
"""The deepest lists and objects may nest where a format does not say how deep they do."""

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_PLAIN = frozenset((int, float))
_WHAT = {2: "a point [x, y]", 3: "a row [t, x, y]"}


def at(path: str, key: str | int) -> str:
    """The path of ``key`` inside the field at ``path`` (``pieces[3]``, ``tree.points``)."""
    if isinstance(key, int):
        return f"{path}[{key}]"
    if not isinstance(key, str):  # a dict built in Python may have any key
        return f"{path}[{key!r}]"
    name = key if _NAME.fullmatch(key) else f"[{key!r}]"
    if not path:
        return name
    return f"{path}{name}" if name.startswith("[") else f"{path}.{name}"


def bad(path: str, reason: str) -> ScenarioError:
    """The error of the field at ``path``."""
    return ScenarioError(f"{path}: {reason}")


def got(value: Any) -> str:
    """``value`` as a message shows it: short, and on one line."""
    if isinstance(value, Mapping):
        return "an object"
    if isinstance(value, (list, tuple)):
        return f"a list of {len(value)}"
    if value is None:
        return "null"
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _span(lo: float, hi: float, above: bool) -> str:
    if hi == math.inf:
        return f"> {lo:g}" if above else f">= {lo:g}"
    return f"in ({lo:g}, {hi:g}]" if above else f"in [{lo:g}, {hi:g}]"


# --- scalars -------------------------------------------------------------------------------


def number(
    value: Any,
    path: str,
    lo: float = -COORD,
    hi: float = COORD,
    *,
    above: bool = False,
    null: bool = False,
) -> float | None:
    """A finite number in ``[lo, hi]`` (``(lo, hi]`` when ``above``); ``None`` for ``null``
    when the field allows it."""
    if value is None and null:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        what = "a number or null" if null else "a number"
        raise bad(path, f"must be {what}, got {got(value)}")
    if isinstance(value, int) and abs(value) > COORD:  # float() of a huge int overflows
        raise bad(path, f"must be {_span(lo, hi, above)}, got {got(value)}")
    x = float(value)
    if not math.isfinite(x):
        unbounded = " (null when unbounded)" if null else ""
        raise bad(path, f"must be a finite number{unbounded}, got {x}")
    if x < lo or x > hi or (above and x <= lo):
        raise bad(path, f"must be {_span(lo, hi, above)}, got {got(value)}")
    return x


def integer(
    value: Any, path: str, lo: float = 0, hi: float = U64, *, null: bool = False
) -> int | None:
    """An integer (not a bool, not a float) in ``[lo, hi]``; ``None`` for ``null`` when the
    field allows it."""
    if value is None and null:
        return None
    if isinstance(value, bool) or not isinstance(value, int):
        what = "an integer or null" if null else "an integer"
        raise bad(path, f"must be {what}, got {got(value)}")
    if not lo <= value <= hi:
        raise bad(path, f"must be an integer {_span(lo, hi, False)}, got {got(value)}")
    return int(value)


def boolean(value: Any, path: str) -> bool:
    if not isinstance(value, bool):
        raise bad(path, f"must be true or false, got {got(value)}")
    return value


def string(
    value: Any, path: str, choices: Sequence[str] | None = None, *, null: bool = False
) -> str | None:
    """A string (one of ``choices`` when given); ``None`` for ``null`` when allowed."""
    if value is None and null:
        return None
    if not isinstance(value, str):
        raise bad(path, f"must be a string, got {got(value)}")
    if choices is not None and value not in choices:
        raise bad(path, f"must be one of {', '.join(choices)}, got {got(value)}")
    return value


def scalar(value: Any, path: str) -> None:
    """A JSON scalar: a finite number, a string, a bool or null."""
    if value is None or isinstance(value, (str, bool)):
        return
    if isinstance(value, (int, float)):
        number(value, path, -math.inf, math.inf)
        return
    raise bad(path, f"must be a number, a string, true, false or null, got {got(value)}")


def mapping(value: Any, path: str) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise bad(path, f"must be an object, got {got(value)}")
    return value


def listing(value: Any, path: str, what: str = "a list", size: int | None = None) -> Sequence[Any]:
    """A list (or tuple), of ``size`` entries when given."""
    if not isinstance(value, (list, tuple)):
        raise bad(path, f"must be {what}, got {got(value)}")
    if size is not None and len(value) != size:
        raise bad(path, f"must hold {size} entries, got {len(value)}")
    return value


def get(record: Mapping[str, Any], key: str, path: str) -> Any:
    """``record[key]``, which the field at ``path`` must have."""
    if key not in record:
        raise bad(at(path, key), "missing")
    return record[key]


def plain_json(value: Any, path: str) -> None:
    """Plain JSON, no NaN or infinity, nested at most :data:`DEPTH` deep (a key a format does
    not define must hold such, so that the record copies and saves as it was read)."""
    if nested_deeper(value, DEPTH):
        raise bad(path, f"nested more than {DEPTH} deep")
    try:
        json.dumps(value, allow_nan=False)
    except (TypeError, ValueError) as e:
        raise bad(path, f"must hold plain JSON values, no NaN or infinity ({e})") from None


def nested_deeper(value: Any, depth: int) -> bool:
    """Whether lists and objects in ``value`` nest more than ``depth`` deep (found without
    recursion: Python's own limit is not much deeper)."""
    stack = [(value, 0)]
    while stack:
        v, d = stack.pop()
        if isinstance(v, Mapping):
            inner: Iterable[Any] = v.values()
        elif isinstance(v, (list, tuple)):
            inner = v
        else:
            continue
        if d == depth:
            return True
        stack.extend((x, d + 1) for x in inner)
    return False


# --- arrays --------------------------------------------------------------------------------


def numeric(seq: Sequence[Any]) -> np.ndarray | None:
    """``seq`` (nested lists of plain ints and floats) as a float array; ``None`` when it is
    ragged or holds anything else (numpy reads ``True`` as 1: a bool is found by type)."""
    try:
        arr = np.array(seq)
    except (ValueError, TypeError, OverflowError):
        return None
    if arr.dtype.kind not in "iuf" or arr.ndim == 0:
        return None
    flat: Iterable[Any] = seq
    for _ in range(arr.ndim - 1):
        flat = chain.from_iterable(flat)
    if not set(map(type, flat)) <= _PLAIN:
        return None
    return arr.astype(float, copy=False)


def rows(
    value: Any,
    path: str,
    width: int = 2,
    *,
    lo: Sequence[float] | float = -COORD,
    hi: float = COORD,
) -> np.ndarray:
    """A list of rows of ``width`` numbers (``[x, y]`` points by default) as an (n, width)
    float array; ``lo`` may give each column its own lower bound."""
    seq = listing(value, path, f"a list of {_WHAT.get(width, f'{width} numbers')}")
    if not seq:
        return np.empty((0, width))
    lows = [lo] * width if isinstance(lo, (int, float)) else [float(v) for v in lo]
    arr = numeric(seq)
    if arr is None or arr.shape != (len(seq), width):
        arr = _rows_slowly(seq, path, width, lows, hi)
    ok = (arr >= np.array(lows)) & (arr <= hi)  # NaN fails both
    if not ok.all():
        i, k = (int(v) for v in np.argwhere(~ok)[0])
        number(seq[i][k], f"{path}[{i}][{k}]", lows[k], hi)
    return arr


def _rows_slowly(
    seq: Sequence[Any], path: str, width: int, lows: Sequence[float], hi: float
) -> np.ndarray:
    """What :func:`rows` could not read at once, entry by entry: raises naming the first bad
    one (or returns the array, when every entry is a number numpy did not read as one)."""
    for i, row in enumerate(seq):
        where = f"{path}[{i}]"
        if not isinstance(row, (list, tuple)) or len(row) != width:
            what = _WHAT.get(width, f"a list of {width} numbers")
            raise bad(where, f"must be {what}, got {got(row)}")
        for k, c in enumerate(row):
            number(c, f"{where}[{k}]", lows[k], hi)
    return np.array(seq, dtype=float)


def xy(value: Any, path: str) -> tuple[float, float]:
    """A point ``[x, y]`` as two floats."""
    seq = listing(value, path, "a point [x, y]")
    if len(seq) != 2:
        raise bad(path, f"must be a point [x, y], got {got(seq)}")
    x, y = number(seq[0], f"{path}[0]"), number(seq[1], f"{path}[1]")
    assert x is not None and y is not None
    return x, y


def point(value: Any, path: str) -> np.ndarray:
    """A point ``[x, y]`` as a (2,) array."""
    return np.array(xy(value, path))


def numbers(value: Any, path: str, lo: float = -COORD, hi: float = COORD) -> np.ndarray:
    """A list of numbers in ``[lo, hi]`` as an (n,) float array."""
    seq = listing(value, path, "a list of numbers")
    arr = numeric(seq) if seq else np.empty(0)
    if arr is None or arr.ndim != 1:
        for i, v in enumerate(seq):
            number(v, f"{path}[{i}]", lo, hi)
        arr = np.array(seq, dtype=float)
    ok = (arr >= lo) & (arr <= hi)
    if not ok.all():
        i = int(np.flatnonzero(~ok)[0])
        number(seq[i], f"{path}[{i}]", lo, hi)
    return arr


def integers(value: Any, path: str, lo: int = 0, hi: int = 2**63 - 1) -> np.ndarray:
    """A list of integers in ``[lo, hi]`` as an (n,) int64 array."""
    seq = listing(value, path, "a list of integers")
    if not seq:
        return np.empty(0, dtype=np.int64)
    try:
        arr = np.array(seq)
    except (ValueError, TypeError, OverflowError):
        arr = None
    if arr is None or arr.dtype.kind not in "iu" or arr.ndim != 1 or set(map(type, seq)) != {int}:
        for i, v in enumerate(seq):
            integer(v, f"{path}[{i}]", lo, hi)
        arr = np.array(seq)
    ok = (arr >= lo) & (arr <= hi)
    if not ok.all():
        i = int(np.flatnonzero(~ok)[0])
        integer(seq[i], f"{path}[{i}]", lo, hi)
    return arr.astype(np.int64)


# --- parameters ----------------------------------------------------------------------------


def params(value: Any, path: str, specs: Iterable[Mapping[str, Any]] = ()) -> Mapping[str, Any]:
    """Parameters as resolved: an object of JSON scalars, each declared one (``specs``, as
    :func:`mrrt.param_specs` lists them) of its kind and in its range."""
    m = mapping(value, path)
    declared = {s["name"]: s for s in specs}
    for key, v in m.items():
        where = at(path, key)
        spec = declared.get(key)
        kind = spec["kind"] if spec is not None else None
        if kind == "bool":
            boolean(v, where)
        elif kind in ("int", "float"):
            assert spec is not None
            lo = -math.inf if spec["min"] is None else spec["min"]
            hi = math.inf if spec["max"] is None else spec["max"]
            if kind == "int":
                integer(v, where, lo, min(hi, U64))
            else:
                number(v, where, lo, hi)
        elif isinstance(kind, str) and kind.startswith("one of: "):
            string(v, where, kind[len("one of: ") :].split())
        else:  # undeclared, or a kind described in words: any scalar
            scalar(v, where)
    return m


def timing(value: Any, path: str, phases: Sequence[str]) -> Mapping[str, Any]:
    """Wall-clock seconds per phase: an object of finite numbers >= 0, ``phases`` among them."""
    m = mapping(value, path)
    for phase in phases:
        get(m, phase, path)
    for key, v in m.items():
        number(v, at(path, key), 0.0, COORD)
    return m
