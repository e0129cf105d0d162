"""Hostile scenario files made at random: a valid scenario's leaves and fields mutated (types
swapped, NaN and infinities, huge and tiny numbers, deletions, duplicated list items and
keys), or its bytes cut and corrupted, and planned on with ``mrrt plan`` in process. The
contract: exit 0, 1 or 2; one line on stderr, naming the file, when 2; a path that is free and
inside the bounds when 0. The outcome must also be the one the format requires
(tests/hostile/oracle.py): refused exactly when the scenario is bad. Bounded: a fixed number
of derandomized examples, each plan under a short time limit."""

from __future__ import annotations

import contextlib
import copy
import io
import json
import math
import sys
import tempfile
import warnings
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from mrrt import cli

HOSTILE = Path(__file__).resolve().parents[1] / "hostile"
sys.path.insert(0, str(HOSTILE))
import make_corpus  # noqa: E402
import oracle  # noqa: E402
import pathcheck  # noqa: E402

pytestmark = pytest.mark.cli

FUZZ = settings(
    max_examples=250,
    derandomize=True,
    database=None,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)

# The corpus's base scenario (a small world with every kind of field), named for this suite.
BASE: dict[str, Any] = {**make_corpus.BASE, "name": "fuzz"}


def _paths(d: Any, where: str = "") -> list[str]:
    """Every field and leaf of ``d``, as ``a.b[2].c``."""
    out = [where] if where else []
    if isinstance(d, dict):
        for k, v in d.items():
            out += _paths(v, f"{where}.{k}" if where else k)
    elif isinstance(d, list):
        for i, v in enumerate(d):
            out += _paths(v, f"{where}[{i}]")
    return out


PATHS = _paths(BASE)
DELETE, DUPLICATE = "<delete>", "<duplicate>"

_values = st.one_of(
    st.sampled_from(["x", "", "1", True, False, None, [], {}, [1, 2], [1, 2, 3], {"a": 1}]),
    st.sampled_from([math.nan, math.inf, -math.inf]),
    st.sampled_from([1e308, -1e308, 1e155, -1e155, 1e300, 1e100, 1e-300, 5e-324, -0.0, 0]),
    st.sampled_from([2**63, 2**64 - 1, -(2**63), 10**19]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(10**6), max_value=10**6),
    # Numbers of the world's own size, so that many mutants stay valid and are planned on.
    st.floats(min_value=-1.0, max_value=21.0),
    st.floats(min_value=0.0, max_value=3.0),
    st.floats(min_value=0.0, max_value=3.0),
    st.just(DELETE),
    st.just(DUPLICATE),
)


def _mutate(d: dict[str, Any], path: str, value: Any) -> tuple[dict[str, Any], str | None]:
    """``d`` with ``value`` at ``path`` (deleted, or its list item or key duplicated); also
    the key to write twice in the file, if that is the mutation."""
    import re

    keys: list[Any] = [int(k) if k.isdigit() else k for k in re.findall(r"[^.\[\]]+", path)]
    node: Any = d
    for k in keys[:-1]:
        if (isinstance(node, dict) and k in node) or (
            isinstance(node, list) and isinstance(k, int) and k < len(node)
        ):
            node = node[k]
        else:
            return d, None  # an earlier edit removed the parent
    last = keys[-1]
    present = (isinstance(node, dict) and last in node) or (
        isinstance(node, list) and isinstance(last, int) and last < len(node)
    )
    if not present or not isinstance(node, (dict, list)):
        return d, None
    if value == DELETE:
        del node[last]
    elif value == DUPLICATE:
        if isinstance(node, list):
            node.insert(last, copy.deepcopy(node[last]))
        else:
            return d, str(last)
    else:
        node[last] = value
    return d, None


def _json_with_twice(data: dict[str, Any], twice: str | None) -> tuple[str, bool]:
    """JSON text of ``data`` with the first key named ``twice`` written twice, and whether
    there was one to write twice."""
    text = json.dumps(data)
    if twice is None:
        return text, False
    needle = json.dumps(twice) + ": "
    at = text.find(needle)
    if at < 0:
        return text, False
    rest = text[at + len(needle) :]
    value, end = json.JSONDecoder().raw_decode(rest)  # the value's text ends at `end`
    return text[: at + len(needle) + end] + ", " + needle + json.dumps(value) + rest[end:], True


@contextlib.contextmanager
def _parser_once():
    build = cli._parser
    parser = build()
    cli._parser = lambda: parser
    try:
        yield
    finally:
        cli._parser = build


def _plan(path: Path, out: Path) -> tuple[int, str]:
    err = io.StringIO()
    with warnings.catch_warnings():
        warnings.simplefilter("always")
        warnings.showwarning = lambda m, c, f, n, file=None, line=None: err.write(
            warnings.formatwarning(m, c, f, n, line)
        )
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            argv = ["plan", str(path), "--set", "time_limit=0.3", "--out", str(out)]
            code = cli.main(argv)
    return code, err.getvalue()


def _judge(path: Path, out: Path, code: int, err: str, refused: bool) -> None:
    event(f"exit {code}")
    lines = err.splitlines()
    assert code in (0, 1, 2), (code, err)
    assert "Traceback" not in err and "panicked" not in err, err
    if code == 2:
        assert len(lines) == 1, err
        assert path.name in err, err
    else:
        assert len(lines) == 0, err
    assert (code == 2) == refused, (code, err)
    if code == 0:
        result = json.loads(out.read_text(encoding="utf-8"))
        args = pathcheck._plan_args(["plan", str(path)])
        world = pathcheck._world(args, path.parent)
        assert pathcheck.check_path(result, world) == []


@FUZZ
@given(
    edits=st.lists(st.tuples(st.sampled_from(PATHS), _values), min_size=1, max_size=4),
    as_yaml=st.booleans(),
)
def test_mutated_scenario_files(edits: list[tuple[str, Any]], as_yaml: bool) -> None:
    data = copy.deepcopy(BASE)
    twice, doubled = None, False
    for path, value in edits:
        data, key = _mutate(data, path, value)
        twice = twice or key
    with tempfile.TemporaryDirectory() as folder, _parser_once():
        if as_yaml and twice is None:
            path = Path(folder) / "fuzz.yaml"
            path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
            parsed = pathcheck.parse(path)
        else:
            path = Path(folder) / "fuzz.json"
            text, doubled = _json_with_twice(data, twice)
            path.write_text(text, encoding="utf-8")
            parsed = json.loads(text)
        refused = doubled or oracle.refusal(parsed) is not None
        out = Path(folder) / "result.json"
        code, err = _plan(path, out)
        _judge(path, out, code, err, refused)


@FUZZ
@given(
    cut=st.integers(min_value=0, max_value=2000),
    flips=st.lists(
        st.tuples(st.integers(min_value=0, max_value=2000), st.integers(0, 255)), max_size=4
    ),
    as_yaml=st.booleans(),
)
def test_corrupted_scenario_bytes(cut: int, flips: list[tuple[int, int]], as_yaml: bool) -> None:
    text = (yaml.safe_dump(BASE, sort_keys=False) if as_yaml else json.dumps(BASE)).encode()
    data = bytearray(text[: max(1, len(text) - cut)])
    for at, byte in flips:
        data[at % len(data)] = byte
    with tempfile.TemporaryDirectory() as folder, _parser_once():
        path = Path(folder) / ("fuzz.yaml" if as_yaml else "fuzz.json")
        path.write_bytes(bytes(data))
        try:
            parsed: Any = pathcheck.parse(path)
            refused = not isinstance(parsed, dict) or oracle.refusal(parsed) is not None
        except (ValueError, yaml.YAMLError, UnicodeDecodeError):
            refused = True
        out = Path(folder) / "result.json"
        code, err = _plan(path, out)
        if not refused and code == 2 and ("alias" in err or "given twice" in err):
            refused = True  # YAML the strict reader refuses (an alias, a key twice)
        _judge(path, out, code, err, refused)


NUMERIC_LEAVES = [p for p in PATHS if p.endswith("]") or p.split(".")[-1] in ("radius", "speed")]
NUMERIC_LEAVES += ["robot.max_angular_speed", "static_nodes.sensing_radius"]


@FUZZ
@given(
    moves=st.lists(
        st.tuples(st.sampled_from(NUMERIC_LEAVES), st.floats(min_value=-2.0, max_value=22.0)),
        min_size=1,
        max_size=6,
    ),
    planner=st.sampled_from(["mrrt", "rrt_connect", "rrt", "visibility"]),
)
def test_moved_geometry(moves: list[tuple[str, float]], planner: str) -> None:
    """Obstacles, nodes, start, goal, bounds and radii moved anywhere near the world: a path
    returned must never cross an inflated disk or leave the bounds."""
    data = copy.deepcopy(BASE)
    for path, value in moves:
        data, _ = _mutate(data, path, value)
    with tempfile.TemporaryDirectory() as folder, _parser_once():
        path = Path(folder) / "moved.json"
        path.write_text(json.dumps(data), encoding="utf-8")
        out = Path(folder) / "result.json"
        err = io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            limit = [] if planner == "visibility" else ["--set", "max_iterations=3000"]
            argv = ["plan", str(path), "--planner", planner, *limit, "--out", str(out)]
            code = cli.main([*argv, "--set", "time_limit=0.3"])
        _judge(path, out, code, err.getvalue(), oracle.refusal(data) is not None)
