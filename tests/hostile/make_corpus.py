"""Write the hostile corpus: input files that try to break the ``mrrt`` command, and
``cases.json``, the command line of each case with the outcome the contract requires.

The contract (docs/cli.md): exit 0 (done), 1 (no path found, mission failed), 2 (bad input:
exactly one line on stderr naming the file and the field), 130 (interrupted); never a
traceback, a panic, an abort or a hang; never a path through an obstacle or outside the
bounds; nothing the user gave is overwritten. Expected outcomes are what the contract
requires, not what the code does today: tests/hostile/known_failures.txt lists the cases the
product fails, and tests/python/test_hostile.py runs every case.

A case is ``{"id", "kind", "probe", "argv", "exit", "stderr"}`` and, where needed, ``setup``
(files made at test time in the case's temporary folder: huge, sparse, pipes, links, copies),
``max_seconds`` (the wall-clock bound of the run), ``mode: "subprocess"`` (run as its own
process, with a memory limit), ``signal_after`` (seconds before SIGINT is sent),
``saved`` (a file the run writes and the scenario name it must hold, exactly) and
``unchanged`` (files the run must leave as they were, besides its inputs). ``argv`` paths are
relative to the corpus folder; ``{tmp}`` is the case's temporary folder. ``exit`` is one
status or the list of those allowed (a valid but hard problem may or may not be solved);
``stderr`` the substrings the one line of stderr must contain.

Deterministic: the same repository gives the same files, byte for byte (the test checks).
Run ``python3 tests/hostile/make_corpus.py`` (with the package importable) to rewrite them.
"""

from __future__ import annotations

import copy
import json
import math
import random
import re
import shutil
import struct
import sys
import zlib
from pathlib import Path
from typing import Any

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
import oracle

import mrrt

SEED = 20240613
HERE = Path(__file__).resolve().parent
NAN, INF = math.nan, math.inf
OK = [0, 1]  # valid input: a path found or not
TMP = "{tmp}"


# --- writing files and cases -----------------------------------------------------------------


class Raw:
    """Text written into a JSON or YAML file as it is (``1e400``, ``-0``, ``yes``)."""

    def __init__(self, text: str) -> None:
        self.text = text


def _with_raws(data: Any) -> tuple[Any, dict[str, str]]:
    raws: dict[str, str] = {}

    def sub(v: Any) -> Any:
        if isinstance(v, Raw):
            key = f"RAWVALUE{len(raws)}X"
            raws[key] = v.text
            return key
        if isinstance(v, dict):
            return {k: sub(x) for k, x in v.items()}
        if isinstance(v, list):
            return [sub(x) for x in v]
        return v

    return sub(data), raws


def json_text(data: Any, indent: int | None = 1) -> str:
    """``data`` as JSON, NaN and infinities as JavaScript's literals, :class:`Raw` as given."""
    plain, raws = _with_raws(data)
    text = json.dumps(plain, indent=indent, allow_nan=True)
    for key, raw in raws.items():
        text = text.replace(f'"{key}"', raw)
    return text + "\n"


class _Loader(yaml.SafeLoader):
    """YAML as the contract reads it: YAML 1.2 exponents (``1e-3``) are numbers."""


class _Dumper(yaml.SafeDumper):
    """YAML written so that :class:`_Loader` reads it back: text like ``1e5`` quoted."""


for _cls in (_Loader, _Dumper):
    _cls.add_implicit_resolver(
        "tag:yaml.org,2002:float",
        re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
        list("-+0123456789"),
    )


def yaml_text(data: Any) -> str:
    """``data`` as YAML (block style, flow lists of numbers), :class:`Raw` as given."""
    plain, raws = _with_raws(data)
    text = yaml.dump(plain, Dumper=_Dumper, sort_keys=False, default_flow_style=None, width=1000)
    for key, raw in raws.items():
        text = text.replace(key, raw)
    return text


def parse(text: str, yaml_file: bool) -> Any:
    return yaml.load(text, Loader=_Loader) if yaml_file else json.loads(text)


class Corpus:
    def __init__(self, root: Path) -> None:
        self.root = root
        self.cases: list[dict[str, Any]] = []
        self.ids: set[str] = set()
        self.rng = random.Random(SEED)

    def file(self, rel: str, content: str | bytes) -> str:
        path = self.root / "corpus" / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        data = content.encode("utf-8") if isinstance(content, str) else content
        assert not path.exists(), rel
        path.write_bytes(data)
        return rel

    def case(
        self,
        id: str,
        kind: str,
        probe: str,
        argv: list[str],
        exit: int | list[int],
        stderr: list[str] | str = (),
        **extra: Any,
    ) -> None:
        assert id not in self.ids, id
        assert re.fullmatch(r"[A-Za-z0-9_.+-]+", id), id
        self.ids.add(id)
        needles = [stderr] if isinstance(stderr, str) else list(stderr)
        entry = {"id": id, "kind": kind, "probe": probe, "argv": argv, "exit": exit}
        entry["stderr"] = needles
        entry.update(extra)
        self.cases.append(entry)

    def scenario_case(
        self,
        id: str,
        kind: str,
        probe: str,
        data: Any,
        yaml_file: bool = False,
        command: str = "plan",
        extra_argv: list[str] = (),
        **extra: Any,
    ) -> None:
        """A scenario file and the outcome the contract requires of it (tests/hostile/oracle.py
        judges the file as it parses)."""
        suffix = ".yaml" if yaml_file else ".json"
        text = yaml_text(data) if yaml_file else json_text(data)
        rel = self.file(f"{kind}/{id}{suffix}", text)
        parsed = parse(text, yaml_file)
        if command == "simulate":
            field = oracle.simulate_refusal(parsed)
            argv = ["simulate", rel, "--set", "t_max=2", *extra_argv]
        else:
            field = oracle.refusal(parsed)
            argv = ["plan", rel, "--set", "time_limit=0.5", "--out", f"{TMP}/result.json"]
            argv += list(extra_argv)
        if field is None:
            self.case(id, kind, probe, argv, OK, [], **extra)
        else:
            self.case(id, kind, probe, argv, 2, [Path(rel).name, field], **extra)


def slug(path: str) -> str:
    return re.sub(r"[^A-Za-z0-9_+]+", "-", path).strip("-")


# --- the base scenario -----------------------------------------------------------------------

BASE: dict[str, Any] = {
    "format": "mrrt-scenario/1",
    "name": "hostile base",
    "bounds": [0, 0, 20, 12],
    "robot": {"radius": 0.2, "speed": 1.0, "max_angular_speed": 2.0},
    "obstacles": [
        {"type": "circle", "center": [10, 3], "radius": 2.0},
        {"type": "circle", "center": [10, 9], "radius": 1.5},
    ],
    "static_nodes": {"radius": 0.1, "positions": [[4, 2], [15, 9]], "sensing_radius": 3.0},
    "mobile_nodes": {"radius": 0.2, "positions": [[16, 4]]},
    "start": [2, 5],
    "goal": [18, 6],
}


def leaves(d: Any, where: str = "") -> list[str]:
    if isinstance(d, dict):
        return [p for k, v in d.items() for p in leaves(v, f"{where}.{k}" if where else k)]
    if isinstance(d, list):
        return [p for i, v in enumerate(d) for p in leaves(v, f"{where}[{i}]")]
    return [where]


def _keys(path: str) -> list[Any]:
    return [int(k) if k.isdigit() else k for k in re.findall(r"[^.\[\]]+", path)]


def put(d: Any, path: str, value: Any) -> Any:
    """``d`` with the value at ``path`` (``a.b[2].c``) replaced; ``...`` deletes it."""
    d = copy.deepcopy(d)
    keys = _keys(path)
    node = d
    for k in keys[:-1]:
        node = node[k]
    if value is ...:
        del node[keys[-1]]
    else:
        node[keys[-1]] = value
    return d


def get(d: Any, path: str) -> Any:
    for k in _keys(path):
        d = d[k]
    return d


# Wrong types and extreme numbers, put at every numeric leaf.
NUMBER_KINDS: list[tuple[str, Any]] = [
    ("str-num", "1"),
    ("str", "abc"),
    ("true", True),
    ("false", False),
    ("null", None),
    ("list-empty", []),
    ("list", [1]),
    ("object", {}),
    ("nan", NAN),
    ("inf", INF),
    ("neg-inf", -INF),
    ("1e308", 1e308),
    ("neg-1e308", -1e308),
    ("1e400", Raw("1e400")),
    ("neg-zero-int", Raw("-0")),
    ("neg-zero", -0.0),
    ("1e100", 1e100),
    ("1e155", 1e155),
    ("neg-1e155", -1e155),
    ("1e300", 1e300),
    ("1e-300", 1e-300),
    ("denormal", 5e-324),
    ("int-1e30", 10**30),
    ("int-1e400", Raw("1" + "0" * 400)),
    ("zero", 0),
    ("negative", -1),
]
# The kinds put at every numeric leaf of a JSON scenario; the second obstacle, the YAML files
# and the simulator's leaves get fewer (one of each family).
JSON_KINDS = {"str", "true", "null", "list", "object", "nan", "inf", "1e308", "1e400"}
JSON_KINDS |= {"neg-zero-int", "1e155", "1e300", "1e-300", "int-1e30", "negative", "zero"}
SHORT_KINDS = {"str", "true", "null", "list", "object", "nan", "inf", "1e308", "neg-zero"}
SHORT_KINDS |= {"1e155", "1e-300", "int-1e30", "negative"}
YAML_KINDS = {"str", "true", "null", "nan", "1e308", "neg-zero", "number", "empty"}
SIM_KINDS = {"str", "true", "null", "nan", "inf", "1e308", "neg-zero", "negative", "1e300"}
TEXT_KINDS: list[tuple[str, Any]] = [
    ("number", 1),
    ("true", True),
    ("null", None),
    ("list", ["a"]),
    ("object", {}),
    ("empty", ""),
    ("nan", NAN),
    ("other", "mrrt-scenario/2"),
]


def gen_leaf_mutations(c: Corpus) -> None:
    """Every leaf of the base scenario replaced by a wrong type or an extreme number."""
    for path in leaves(BASE):
        text_leaf = isinstance(get(BASE, path), str)
        for kind, value in TEXT_KINDS if text_leaf else NUMBER_KINDS:
            if not text_leaf and kind not in JSON_KINDS:
                continue
            if path.startswith("obstacles[1]") and kind not in SHORT_KINDS:
                continue
            c.scenario_case(
                f"json-{slug(path)}-{kind}",
                "leaf-json",
                f"{path} = {kind} in a JSON scenario",
                put(BASE, path, value),
            )
    for path in leaves(BASE):
        text_leaf = isinstance(get(BASE, path), str)
        if path.startswith("obstacles[1]"):
            continue
        for kind, value in TEXT_KINDS if text_leaf else NUMBER_KINDS:
            if kind not in YAML_KINDS:
                continue
            c.scenario_case(
                f"yaml-{slug(path)}-{kind}",
                "leaf-yaml",
                f"{path} = {kind} in a YAML scenario",
                put(BASE, path, value),
                yaml_file=True,
            )
    # YAML's own spellings of numbers, booleans and nothing at numeric leaves.
    spellings = [
        ("yes", "yes"),
        ("off", "off"),
        ("tilde", "~"),
        ("exp", "1e-3"),
        ("exp-big", "2E+1"),
        ("hex", "0x1"),
        ("octal", "0o7"),
        ("sexagesimal", "1:30"),
        ("dot-nan", ".NaN"),
        ("dot-inf", "-.inf"),
        ("underscore", "1_0"),
        ("quoted", "'1.5'"),
    ]
    for path in ("robot.radius", "start[0]"):
        for kind, text in spellings:
            c.scenario_case(
                f"yaml-spelling-{slug(path)}-{kind}",
                "leaf-yaml",
                f"{path} written `{text}` in YAML",
                put(BASE, path, Raw(text)),
                yaml_file=True,
            )


def gen_containers(c: Corpus) -> None:
    """Whole fields replaced: wrong types, empty, wrong lengths; missing and unknown fields."""
    values: list[tuple[str, Any]] = [
        ("null", None),
        ("true", True),
        ("number", 3),
        ("str", "abc"),
        ("list-empty", []),
        ("object", {}),
        ("list-of-str", ["a", "b"]),
        ("short", [1]),
        ("long", [1, 2, 3, 4, 5]),
        ("nested", [[1, 2], [3, 4]]),
    ]
    fields = [
        "bounds",
        "robot",
        "obstacles",
        "obstacles[0]",
        "obstacles[0].center",
        "static_nodes",
        "static_nodes.positions",
        "static_nodes.positions[0]",
        "mobile_nodes",
        "mobile_nodes.positions[0]",
        "start",
        "goal",
    ]
    for path in fields:
        for kind, value in values:
            c.scenario_case(
                f"field-{slug(path)}-{kind}",
                "field",
                f"{path} replaced by {kind}",
                put(BASE, path, value),
            )
    for path in [
        *leaves(BASE),
        "robot",
        "obstacles[0]",
        "static_nodes",
        "static_nodes.positions",
        "mobile_nodes",
        "obstacles",
    ]:
        if re.search(r"\[\d+\]$", path):
            continue  # deleting a list item is not a missing field
        c.scenario_case(
            f"missing-{slug(path)}",
            "missing",
            f"{path} left out",
            put(BASE, path, ...),
        )
    for where in ("", "robot", "obstacles[0]", "static_nodes", "mobile_nodes"):
        for key in ("raduis", "colour", "", "RADIUS", "type "):
            d = copy.deepcopy(BASE)
            node = get(d, where) if where else d
            node[key] = 1
            c.scenario_case(
                f"unknown-{slug(where) or 'top'}-{slug(key) or 'empty'}"
                + ("-space" if key.endswith(" ") else ""),
                "unknown-field",
                f"an unknown field {key!r} in {where or 'the scenario'}",
                d,
            )
    for kind in ("square", "Circle", "", "circle ", "polygon", "disk"):
        c.scenario_case(
            f"obstacle-kind-{slug(kind.strip()) or 'empty'}" + ("-space" if " " in kind else ""),
            "obstacle-kind",
            f"obstacle type {kind!r}",
            put(BASE, "obstacles[0].type", kind),
        )
    # Obstacles as the Python API's [x, y, r] rows, well and badly shaped.
    for kind, value in [
        ("rows", [[10, 3, 2.0], [10, 9, 1.5]]),
        ("rows-short", [[10, 3]]),
        ("rows-flat", [10, 3, 2.0]),
        ("rows-ragged", [[10, 3, 2.0], [1, 2]]),
        ("rows-nan", [[10, 3, NAN]]),
        ("rows-negative", [[10, 3, -2.0]]),
    ]:
        c.scenario_case(
            f"obstacles-{kind}",
            "field",
            f"obstacles as {kind}",
            put(BASE, "obstacles", value),
        )


def gen_geometry(c: Corpus) -> None:
    """Valid types, bad places: out of bounds, inside obstacles, touching, degenerate."""
    cases: list[tuple[str, str, Any]] = [
        ("start-outside-left", "start", [-1, 5]),
        ("start-outside-far", "start", [1e300, 5]),
        ("start-on-wall", "start", [0, 5]),
        ("start-in-wall-band", "start", [0.1, 5]),
        ("start-at-band", "start", [0.2, 5]),
        ("goal-outside-top", "goal", [18, 12.5]),
        ("goal-on-corner", "goal", [20, 12]),
        ("goal-in-band-corner", "goal", [19.9, 11.9]),
        ("start-in-obstacle", "start", [10, 3]),
        ("start-in-inflation", "start", [10, 5.1]),
        ("start-touching-inflation", "start", [10, 5.2]),
        ("goal-in-obstacle-1", "goal", [10, 9]),
        ("goal-in-static-node", "goal", [15, 9.1]),
        ("goal-touching-static-node", "goal", [15, 9.3]),
        ("start-in-mobile-node", "start", [16, 4.2]),
        ("start-is-goal", "start", [18, 6]),
        ("bounds-empty", "bounds", [0, 0, 0, 12]),
        ("bounds-inverted-x", "bounds", [20, 0, 0, 12]),
        ("bounds-inverted-y", "bounds", [0, 12, 20, 0]),
        ("bounds-tiny", "bounds", [0, 0, 1e-9, 1e-9]),
        ("bounds-huge", "bounds", [-1e300, -1e300, 1e300, 1e300]),
        ("bounds-1e155", "bounds", [-1e155, -1e155, 1e155, 1e155]),
        ("bounds-overflow-span", "bounds", [-1.7e308, -1.7e308, 1.7e308, 1.7e308]),
        ("bounds-shifted", "bounds", [1e15, 0, 1e15 + 20, 12]),
        ("robot-fills-world", "robot.radius", 6.0),
        ("robot-exactly-fits", "robot.radius", 5.0),
        ("robot-zero", "robot.radius", 0),
        ("robot-huge", "robot.radius", 1e300),
        ("obstacle-covers-all", "obstacles[0].radius", 1e6),
        ("obstacle-far-away", "obstacles[0].center", [1e300, 1e300]),
        ("obstacle-tiny", "obstacles[0].radius", 1e-300),
        ("node-far-away", "static_nodes.positions[0]", [-1e308, 1e308]),
        ("node-radius-huge", "static_nodes.radius", 1e300),
        ("turn-radius-given", "robot", {"radius": 0.2, "min_turn_radius": 0.5}),
        ("turn-radius-huge", "robot", {"radius": 0.2, "min_turn_radius": 1e300}),
        (
            "turn-radius-and-angular",
            "robot",
            {"radius": 0.2, "speed": 1, "max_angular_speed": 1, "min_turn_radius": 1},
        ),
        ("angular-without-speed", "robot", {"radius": 0.2, "max_angular_speed": 1}),
        ("angular-tiny", "robot", {"radius": 0.2, "speed": 1, "max_angular_speed": 1e-300}),
        ("speed-huge", "robot", {"radius": 0.2, "speed": 1e300, "max_angular_speed": 1e-300}),
        ("no-obstacles", "obstacles", []),
        ("no-positions", "static_nodes.positions", []),
    ]
    for name, path, value in cases:
        c.scenario_case(f"geom-{name}", "geometry", f"{path} = {value!r}", put(BASE, path, value))
    # A wall of disks between start and goal, with and without a gap.
    wall = [{"type": "circle", "center": [10, y], "radius": 0.8} for y in range(13)]
    c.scenario_case(
        "geom-wall-closed",
        "geometry",
        "a closed wall of disks between start and goal: no path",
        {**BASE, "obstacles": wall, "static_nodes": None, "mobile_nodes": None},
    )
    c.scenario_case(
        "geom-wall-gap",
        "geometry",
        "a wall with one gap just wider than the robot",
        {
            **BASE,
            "obstacles": [o for o in wall if o["center"][1] != 6],
            "static_nodes": None,
            "mobile_nodes": None,
        },
    )
    many = [
        {"type": "circle", "center": [c.rng.uniform(0, 20), c.rng.uniform(0, 12)], "radius": 0.05}
        for _ in range(3000)
    ]
    many = [
        o
        for o in many
        if math.dist(o["center"], (2, 5)) > 0.5 and math.dist(o["center"], (18, 6)) > 0.5
    ]
    c.scenario_case(
        "geom-many-small",
        "geometry",
        "thousands of small obstacles",
        {**BASE, "obstacles": many, "static_nodes": None, "mobile_nodes": None},
        extra_argv=["--planner", "rrt_connect"],
    )


def gen_duplicates(c: Corpus) -> None:
    """A key given twice, at every level, in JSON and YAML."""
    base_json = json_text(BASE, indent=None)
    for where, key, needle, twice in [
        ("top", "name", '"name": "hostile base"', '"name": "hostile base", "name": "again"'),
        (
            "bounds",
            "bounds",
            '"bounds": [0, 0, 20, 12]',
            '"bounds": [0, 0, 20, 12], "bounds": [1, 1, 5, 5]',
        ),
        ("robot", "radius", '"radius": 0.2, "speed"', '"radius": 0.2, "radius": 0.3, "speed"'),
        ("obstacle", "radius", '"radius": 2.0}', '"radius": 2.0, "radius": 3.0}'),
        (
            "obstacle-type",
            "type",
            '"type": "circle", "center": [10, 3]',
            '"type": "circle", "type": "circle", "center": [10, 3]',
        ),
        (
            "nodes",
            "sensing_radius",
            '"sensing_radius": 3.0',
            '"sensing_radius": 3.0, "sensing_radius": 3.0',
        ),
        ("start", "start", '"start": [2, 5]', '"start": [2, 5], "start": [2, 5]'),
    ]:
        assert needle in base_json, needle
        rel = c.file(f"duplicate/dup-{where}.json", base_json.replace(needle, twice, 1))
        c.case(
            f"dup-json-{where}",
            "duplicate-key",
            f"the key {key} given twice ({where}), JSON",
            ["plan", rel],
            2,
            [Path(rel).name, key],
        )
    base_yaml = yaml_text(BASE)
    for where, key, needle, twice in [
        ("top", "name", "name: hostile base\n", "name: hostile base\nname: again\n"),
        ("robot", "radius", "robot: {radius: 0.2,", "robot: {radius: 0.2, radius: 0.3,"),
        ("obstacle", "radius", "  radius: 2.0\n", "  radius: 2.0\n  radius: 2.0\n"),
        ("goal", "goal", "goal: [18, 6]\n", "goal: [18, 6]\ngoal: [18, 6]\n"),
        ("int-key", "1", "name: hostile base\n", "name: hostile base\n1: a\n1: b\n"),
    ]:
        assert needle in base_yaml, (needle, base_yaml)
        rel = c.file(f"duplicate/dup-{where}.yaml", base_yaml.replace(needle, twice, 1))
        c.case(
            f"dup-yaml-{where}",
            "duplicate-key",
            f"the key {key} given twice ({where}), YAML",
            ["plan", rel],
            2,
            [Path(rel).name, key],
        )


def gen_file_level(c: Corpus) -> None:
    """Files that are not scenarios: empty, truncated, wrong encoding, wrong top level."""
    base_json = json_text(BASE)
    base_yaml = yaml_text(BASE)
    files: list[tuple[str, str, bytes, int, list[str]]] = [
        ("empty.json", "an empty JSON file", b"", 2, ["not valid JSON"]),
        ("empty.yaml", "an empty YAML file", b"", 2, ["empty"]),
        ("blank.json", "only blanks", b"  \n\t\n", 2, ["not valid JSON"]),
        ("comment.yaml", "only a comment", b"# nothing here\n", 2, ["empty"]),
        ("null.json", "the JSON value null", b"null", 2, ["scenario"]),
        ("tilde.yaml", "the YAML value ~", b"~\n", 2, ["empty"]),
        ("array.json", "a JSON array", b"[1, 2, 3]", 2, ["scenario"]),
        ("string.json", "a JSON string", b'"mrrt-scenario/1"', 2, ["scenario"]),
        ("number.json", "a JSON number", b"42", 2, ["scenario"]),
        ("true.json", "the JSON value true", b"true", 2, ["scenario"]),
        ("list.yaml", "a YAML list", b"- 1\n- 2\n", 2, ["scenario"]),
        ("scalar.yaml", "a YAML scalar", b"hello\n", 2, ["scenario"]),
        (
            "bom.json",
            "a UTF-8 byte-order mark before JSON",
            b"\xef\xbb\xbf" + base_json.encode(),
            OK,
            [],
        ),
        (
            "bom.yaml",
            "a UTF-8 byte-order mark before YAML",
            b"\xef\xbb\xbf" + base_yaml.encode(),
            OK,
            [],
        ),
        ("bom-only.json", "only a byte-order mark", b"\xef\xbb\xbf", 2, ["not valid JSON"]),
        ("utf16.json", "UTF-16 with its byte-order mark", base_json.encode("utf-16"), 2, ["UTF-8"]),
        (
            "latin1.json",
            "a Latin-1 name",
            base_json.replace("hostile base", "h\u00f4te").encode("latin-1"),
            2,
            ["UTF-8"],
        ),
        ("ff.json", "bytes 0xff 0xfe", b"\xff\xfe{}", 2, ["UTF-8"]),
        (
            "overlong.json",
            "an overlong UTF-8 encoding of /",
            base_json.replace("hostile", "\x00").encode().replace(b"\x00", b"\xc0\xaf"),
            2,
            ["UTF-8"],
        ),
        (
            "surrogate.json",
            "an encoded lone surrogate",
            base_json.encode().replace(b"hostile", b"\xed\xa0\x80"),
            2,
            ["UTF-8"],
        ),
        (
            "nul.json",
            "a NUL byte in the text",
            base_json.encode().replace(b"hostile", b"ho\x00stile"),
            2,
            ["JSON"],
        ),
        (
            "escaped-nul.json",
            "an escaped NUL in the name",
            base_json.replace("hostile", "ho\\u0000stile").encode(),
            OK,
            [],
        ),
        (
            "lone-surrogate-escape.json",
            "an escaped lone surrogate (not Unicode) in the name",
            base_json.replace("hostile", "\\ud800").encode(),
            2,
            ["name"],
        ),
        (
            "int-5000-digits.json",
            "an integer of 5000 digits",
            base_json.replace("2.0", "9" * 5000, 1).encode(),
            2,
            ["not valid JSON"],
        ),
        (
            "int-5000-digits.yaml",
            "an integer of 5000 digits in YAML",
            base_yaml.replace("2.0", "9" * 5000, 1).encode(),
            2,
            ["not valid YAML"],
        ),
        (
            "float-5000-digits.json",
            "a number of 5000 digits with a point (infinite as a float)",
            base_json.replace("2.0", "9" * 5000 + ".5", 1).encode(),
            2,
            ["robot.max_angular_speed"],
        ),
        ("crlf.json", "CRLF line ends", base_json.replace("\n", "\r\n").encode(), OK, []),
        ("crlf.yaml", "CRLF line ends in YAML", base_yaml.replace("\n", "\r\n").encode(), OK, []),
        ("no-newline.yaml", "no final newline", base_yaml.rstrip("\n").encode(), OK, []),
        (
            "comments.json",
            "JavaScript comments",
            base_json.replace("{", "{ // x\n", 1).encode(),
            2,
            ["not valid JSON"],
        ),
        (
            "trailing-comma.json",
            "a trailing comma",
            base_json.replace('"goal": [\n  18,\n  6\n ]', '"goal": [18, 6],').encode(),
            2,
            ["not valid JSON"],
        ),
        (
            "single-quotes.json",
            "single quotes",
            base_json.replace('"', "'").encode(),
            2,
            ["not valid JSON"],
        ),
        (
            "two-objects.json",
            "two objects back to back",
            (base_json + base_json).encode(),
            2,
            ["not valid JSON"],
        ),
        (
            "trailing-garbage.json",
            "text after the object",
            (base_json + "x").encode(),
            2,
            ["not valid JSON"],
        ),
        (
            "lowercase-nan.json",
            "nan written lowercase",
            base_json.replace("2.0", "nan", 1).encode(),
            2,
            ["not valid JSON"],
        ),
        (
            "hex-number.json",
            "a hex number",
            base_json.replace("2.0", "0x2", 1).encode(),
            2,
            ["not valid JSON"],
        ),
        (
            "leading-zero.json",
            "a leading zero",
            base_json.replace("2.0", "02.0", 1).encode(),
            2,
            ["not valid JSON"],
        ),
        (
            "plus-sign.json",
            "a plus sign",
            base_json.replace("2.0", "+2.0", 1).encode(),
            2,
            ["not valid JSON"],
        ),
        (
            "bare-dot.json",
            "a number starting with a dot",
            base_json.replace("2.0", ".5", 1).encode(),
            2,
            ["not valid JSON"],
        ),
        (
            "yaml-as-json.json",
            "YAML text in a .json file",
            base_yaml.encode(),
            2,
            ["not valid JSON"],
        ),
        ("json-as-yaml.yaml", "JSON text in a .yaml file", base_json.encode(), OK, []),
        ("no-suffix", "a JSON scenario with no suffix", base_json.encode(), OK, []),
        ("upper.JSON", "an upper-case suffix", base_json.encode(), OK, []),
        ("upper.YML", "an upper-case YAML suffix", base_yaml.encode(), OK, []),
        ("tab-indent.yaml", "tab indentation", b"robot:\n\tradius: 1\n", 2, ["not valid YAML"]),
        (
            "bad-indent.yaml",
            "a bad indentation",
            base_yaml.replace("bounds", " bounds").encode(),
            2,
            ["not valid YAML"],
        ),
        ("unclosed.yaml", "an unclosed flow list", b"bounds: [0, 0, 20\n", 2, ["not valid YAML"]),
        (
            "two-docs.yaml",
            "two YAML documents",
            (base_yaml + "---\n" + base_yaml).encode(),
            2,
            ["not valid YAML"],
        ),
        ("doc-end.yaml", "an explicit document end", (base_yaml + "...\n").encode(), OK, []),
        ("directive.yaml", "a %YAML directive", ("%YAML 1.1\n---\n" + base_yaml).encode(), OK, []),
    ]
    for name, probe, content, code, needles in files:
        rel = c.file(f"files/{name}", content)
        c.case(
            f"file-{slug(name)}",
            "file",
            probe,
            ["plan", rel, "--out", f"{TMP}/result.json"],
            code,
            [name, *needles] if code == 2 else needles,
        )
    for frac in (0.05, 0.2, 0.35, 0.5, 0.65, 0.8, 0.95, 0.99):
        cut = int(len(base_json) * frac)
        rel = c.file(f"files/truncated-{int(frac * 100)}.json", base_json[:cut])
        c.case(
            f"file-truncated-json-{int(frac * 100)}",
            "file",
            f"a JSON scenario cut at {frac:.0%}",
            ["plan", rel],
            2,
            [Path(rel).name, "not valid JSON"],
        )
    for frac in (0.1, 0.3, 0.5, 0.7, 0.9):
        cut = int(len(base_yaml) * frac)
        text = base_yaml[:cut]
        rel = c.file(f"files/truncated-{int(frac * 100)}.yaml", text)
        # A YAML file cut between lines is still YAML; what it misses decides the outcome.
        try:
            parsed = parse(text, True)
        except yaml.YAMLError:
            parsed = ...
        if parsed is ...:
            code, needles = 2, [Path(rel).name, "not valid YAML"]
        elif parsed is None:
            code, needles = 2, [Path(rel).name, "empty"]
        else:
            field = oracle.refusal(parsed)
            code, needles = (OK, []) if field is None else (2, [Path(rel).name, field])
        c.case(
            f"file-truncated-yaml-{int(frac * 100)}",
            "file",
            f"a YAML scenario cut at {frac:.0%}",
            ["plan", rel],
            code,
            needles,
        )
    c.case(
        "file-directory",
        "file",
        "a directory as the scenario",
        ["plan", "files"],
        2,
        ["files", "directory"],
    )
    c.case(
        "file-missing",
        "file",
        "a file that does not exist",
        ["plan", "files/absent.json"],
        2,
        ["absent.json", "no such file"],
    )
    c.case(
        "file-dev-null",
        "file",
        "/dev/null as the scenario",
        ["plan", "/dev/null"],
        2,
        ["/dev/null", "not a regular file"],
    )
    c.case(
        "file-dev-zero",
        "file",
        "/dev/zero as the scenario (endless)",
        ["plan", "/dev/zero"],
        2,
        ["/dev/zero", "not a regular file"],
        max_seconds=2,
    )
    c.case(
        "file-fifo",
        "file",
        "a named pipe as the scenario (no writer: reading it would block)",
        ["plan", f"{TMP}/pipe.json"],
        2,
        ["pipe.json", "not a regular file"],
        setup=[{"fifo": f"{TMP}/pipe.json"}],
        max_seconds=2,
    )
    c.case(
        "file-oversize",
        "file",
        "a scenario file over the size cap (sparse, made at test time)",
        ["plan", f"{TMP}/big.json"],
        2,
        ["big.json", "bytes"],
        setup=[{"sparse": f"{TMP}/big.json", "size": 600 * 2**20}],
        max_seconds=2,
    )
    c.case(
        "file-newline-in-name",
        "file",
        "a file name holding a newline (the error must stay on one line)",
        ["plan", f"{TMP}/two\nlines.json"],
        2,
        ["lines.json", "not valid JSON"],
        setup=[{"write": f"{TMP}/two\nlines.json", "text": "{"}],
    )
    c.case(
        "file-newline-in-missing-name",
        "file",
        "a missing file whose name holds a newline",
        ["plan", f"{TMP}/no\nsuch.json"],
        2,
        ["such.json", "no such file"],
    )


def gen_yaml_specials(c: Corpus) -> None:
    """Anchors, aliases and bombs, tags, merge keys, non-string keys."""
    head = "format: mrrt-scenario/1\nbounds: [0, 0, 20, 12]\nstart: [2, 5]\ngoal: [18, 6]\n"
    lol = "a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n"
    for k in "bcdefghi":
        prev = chr(ord(k) - 1)
        lol += f"{k}: &{k} [" + ", ".join([f"*{prev}"] * 9) + "]\n"
    cases: list[tuple[str, str, str, int | list[int], list[str]]] = [
        (
            "alias",
            "an anchor and an alias",
            head.replace("goal: [18, 6]", "goal: &g [18, 6]") + "name: *g\n",
            2,
            ["alias"],
        ),
        (
            "alias-bounds",
            "bounds given by an alias",
            "format: mrrt-scenario/1\nb: &b [0, 0, 20, 12]\nbounds: *b\n"
            "start: [2, 5]\ngoal: [18, 6]\n",
            2,
            ["alias"],
        ),
        ("anchor-only", "an anchor without an alias", head.replace("goal:", "goal: &g"), OK, []),
        ("billion-laughs", "the billion laughs bomb", lol, 2, ["alias"]),
        ("self-alias", "an alias of its own anchor", "a: &a [*a]\n", 2, ["alias"]),
        ("merge-key", "a merge key <<", head + "robot: {<<: {radius: 0.2}}\n", 2, ["merge"]),
        (
            "python-object",
            "a !!python/object/apply tag",
            head + 'name: !!python/object/apply:os.system ["echo pwned"]\n',
            2,
            ["python/object"],
        ),
        (
            "python-name",
            "a !!python/name tag",
            head + "name: !!python/name:os.system\n",
            2,
            ["python/name"],
        ),
        (
            "python-tuple",
            "a !!python/tuple tag",
            head.replace("start: [2, 5]", "start: !!python/tuple [2, 5]"),
            2,
            ["python/tuple"],
        ),
        ("custom-tag", "a custom tag", head + "name: !mine x\n", 2, ["!mine"]),
        (
            "binary",
            "a !!binary value as the start",
            head.replace("start: [2, 5]", "start: !!binary aGVsbG8="),
            2,
            ["start"],
        ),
        ("set", "a !!set as the name", head + "name: !!set {a, b}\n", 2, ["name"]),
        ("omap", "an !!omap robot", head + "robot: !!omap [{radius: 0.2}]\n", 2, ["robot"]),
        ("timestamp", "a date as the name", head + "name: 2001-12-14\n", 2, ["name"]),
        (
            "str-tag-number",
            "!!str on a radius",
            head + "robot: {radius: !!str 0.2}\n",
            2,
            ["robot.radius"],
        ),
        ("float-tag", "!!float on a bound", head.replace("20, 12", "!!float 20, 12"), OK, []),
        (
            "int-tag-bad",
            "!!int on a word",
            head + "robot: {radius: !!int abc}\n",
            2,
            ["not valid YAML"],
        ),
        ("int-key", "an integer key", head + "1: one\n", 2, ["1"]),
        ("list-key", "a list as a key", head + "? [1, 2]\n: x\n", 2, ["not valid YAML"]),
        ("null-key", "a null key", head + "~: x\n", 2, ["scenario"]),
        ("bool-key", "a boolean key", head + "true: x\n", 2, ["scenario"]),
        ("float-key", "a float key", head + "1.5: x\n", 2, ["1.5"]),
        (
            "block-scalar-name",
            "a literal block scalar as the name",
            head + "name: |\n  two\n  lines\n",
            OK,
            [],
        ),
        (
            "folded-format",
            "the format as a folded scalar",
            head.replace("format: mrrt-scenario/1\n", "format: >\n  mrrt-scenario/1\n"),
            2,
            ["format"],
        ),
        (
            "flow-mapping",
            "the whole file as one flow mapping",
            "{format: mrrt-scenario/1, bounds: [0, 0, 20, 12], start: [2, 5], goal: [18, 6]}\n",
            OK,
            [],
        ),
        (
            "complex-key-format",
            "an explicit ? key",
            "? format\n: mrrt-scenario/1\nbounds: [0, 0, 20, 12]\nstart: [2, 5]\ngoal: [18, 6]\n",
            OK,
            [],
        ),
        ("version-1-2", "a %YAML 1.2 directive", "%YAML 1.2\n---\n" + head, OK, []),
        ("version-2", "a %YAML 2.0 directive", "%YAML 2.0\n---\n" + head, 2, ["not valid YAML"]),
        (
            "tag-directive",
            "a %TAG directive to python",
            "%TAG !p! tag:yaml.org,2002:python/\n---\n" + head + "name: !p!object:os.system {}\n",
            2,
            ["python/object"],
        ),
    ]
    for name, probe, text, code, needles in cases:
        rel = c.file(f"yaml/{name}.yaml", text)
        c.case(
            f"yaml-special-{name}",
            "yaml-special",
            probe,
            ["plan", rel, "--out", f"{TMP}/result.json"],
            code,
            [f"{name}.yaml", *needles] if code == 2 else needles,
            max_seconds=2,
        )


def gen_nesting(c: Corpus) -> None:
    """Lists nested deeply, where a string, a list of obstacles or an unknown field is."""
    base = json_text(BASE, indent=None)
    for depth in (10, 60, 70, 200, 500, 900, 990, 1100, 5000, 100_000):
        for where, needle, wrap in [
            ("name", '"name": "hostile base"', lambda n: '"name": ' + "[" * n + "]" * n),
            ("unknown", '"name": "hostile base"', lambda n: '"deep": ' + "[" * n + "]" * n),
            ("obstacles", '"obstacles": [', lambda n: '"obstacles": [' + "[" * n + "]" * n + ", "),
            (
                "objects",
                '"name": "hostile base"',
                lambda n: '"deep": ' + '{"a": ' * n + "1" + "}" * n,
            ),
        ]:
            if depth == 100_000 and where != "name":
                continue
            if depth in (60, 990, 1100) and where in ("objects", "obstacles"):
                continue
            text = base.replace(needle, wrap(depth), 1)
            rel = c.file(f"nesting/{where}-{depth}.json", text)
            field = oracle.refusal(parse_json_deep(text))
            c.case(
                f"nest-json-{where}-{depth}",
                "nesting",
                f"{depth} levels of nesting at {where}, JSON",
                ["plan", rel],
                2,
                [Path(rel).name, "nested" if depth > 63 else field],
                max_seconds=2,
            )
    head = "format: mrrt-scenario/1\nbounds: [0, 0, 20, 12]\nstart: [2, 5]\ngoal: [18, 6]\n"
    for depth in (10, 70, 300, 2000, 100_000):
        rel = c.file(
            f"nesting/flow-{depth}.yaml", head + "name: " + "[" * depth + "]" * depth + "\n"
        )
        c.case(
            f"nest-yaml-flow-{depth}",
            "nesting",
            f"{depth} levels of [ ] in YAML",
            ["plan", rel],
            2,
            [Path(rel).name, "name" if depth < 64 else "nested"],
            max_seconds=2,
        )
    for depth in (10, 70, 300):
        body = "".join("  " * i + "a:\n" for i in range(depth)) + "  " * depth + "b: 1\n"
        rel = c.file(
            f"nesting/block-{depth}.yaml",
            head + "deep:\n" + "".join("  " + line + "\n" for line in body.splitlines()),
        )
        c.case(
            f"nest-yaml-block-{depth}",
            "nesting",
            f"{depth} levels of block mappings in YAML",
            ["plan", rel],
            2,
            [Path(rel).name, "deep" if depth < 63 else "nested"],
            max_seconds=2,
        )
    rel = c.file("nesting/dashes-5000.yaml", head + "deep:\n" + "- " * 5000 + "x\n")
    c.case(
        "nest-yaml-dashes-5000",
        "nesting",
        "5000 block sequences on one line",
        ["plan", rel],
        2,
        ["dashes-5000.yaml", "nested"],
        max_seconds=2,
    )


def parse_json_deep(text: str) -> Any:
    try:
        return json.loads(text)
    except RecursionError:
        return None


def gen_strings(c: Corpus) -> None:
    """Long and strange text: names that must come back exactly, keys and values that must
    not break the one line."""
    names = [
        ("json-list", "[1,   2]"),
        ("json-list-tight", "[1,2]"),
        ("json-nested", "[[1, 2],  [3,4]]"),
        ("json-object", '{"a": [1,   2]}'),
        ("number-text", "1e5"),
        ("quotes", 'say "hi"'),
        ("backslash", "a\\b\\\\c"),
        ("newline", "two\nlines"),
        ("tab", "a\tb"),
        ("control", "a\u0001b\u001fc"),
        ("unicode", "h\u00f4te \u2014 \u6f22\u5b57 \U0001f600"),
        ("rtl", "\u202eevil"),
        ("spaces", "   "),
        ("yaml-like", "key: value"),
        ("yaml-bool", "yes"),
        ("yaml-null", "~"),
        ("yaml-anchor", "&a *a"),
        ("long", "x" * 20_000),
    ]
    json_like = {"json-list", "json-list-tight", "json-nested", "json-object"}
    for name, value in names:
        for suffix in (".json", ".yaml"):
            d = put(BASE, "name", value)
            ext = suffix.lstrip(".")
            rel = c.file(
                f"strings/name-{name}{suffix}", yaml_text(d) if ext == "yaml" else json_text(d)
            )
            for out in (".json", ".yaml"):
                if out == suffix and name not in json_like:
                    continue  # the same format in and out: the JSON-like names only
                saved = f"{TMP}/saved{out}"
                c.case(
                    f"name-{name}-{ext}-to-{out.lstrip('.')}",
                    "strings",
                    f"the name {value[:40]!r} read from {ext}, saved as {out}, must come back "
                    "exactly",
                    ["plan", rel, "--save-scenario", saved, "--out", f"{TMP}/result.json"],
                    OK,
                    [],
                    saved={"path": saved, "name": value},
                )
    long_key = "k" * 50_000
    for name, d, needle in [
        ("long-unknown-key", {**BASE, long_key: 1}, long_key[:100]),
        ("long-format", put(BASE, "format", "f" * 50_000), "format"),
        ("long-type", put(BASE, "obstacles[0].type", "t" * 50_000), "obstacles[0].type"),
        ("newline-key", {**BASE, "bad\nkey": 1}, "key"),
        ("newline-robot-key", put(BASE, "robot", {"radius": 0.2, "x\ny": 1}), "robot"),
        ("newline-type", put(BASE, "obstacles[0].type", "cir\ncle"), "obstacles[0].type"),
        ("newline-format", put(BASE, "format", "mrrt\nscenario"), "format"),
        ("cr-key", {**BASE, "bad\rkey": 1}, "key"),
        ("nul-key", {**BASE, "bad\u0000key": 1}, "key"),
        ("unicode-key", {**BASE, "r\u00e4dius": 1}, "dius"),
    ]:
        rel = c.file(f"strings/{name}.json", json_text(d))
        c.case(
            f"string-{name}",
            "strings",
            f"{name}: refused on one line",
            ["plan", rel],
            2,
            [f"{name}.json", needle],
        )


# --- planner parameters ----------------------------------------------------------------------


def _bad_values(spec: dict[str, Any]) -> list[tuple[str, str]]:
    """Values of the wrong kind or out of the declared range for one parameter."""
    kind = spec["kind"].strip()
    lo, hi = spec.get("min"), spec.get("max")
    out: list[tuple[str, str]] = []
    if kind == "bool":
        return [("word", "maybe"), ("number", "2"), ("empty", "")]
    if kind.startswith("one of"):
        return [("unknown", "nope"), ("case", spec["default"].upper() + "X"), ("number", "1")]
    out.append(("word", "abc"))
    if kind == "int":
        out.append(("fraction", "1.5"))
        out.append(("exponent", "1e3"))
    else:
        out.append(("nan", "nan"))
        out.append(("inf", "inf"))
    if lo is not None:
        below = lo - 1 if lo >= 1 or kind == "int" else -1
        out.append(("below", repr(below) if kind != "int" else str(int(below))))
    if hi is not None and math.isfinite(hi) and hi < 1e15:
        out.append(("above", repr(hi * 10) if kind != "int" else str(int(hi) * 10)))
    return out


def gen_params(c: Corpus) -> None:
    """Every declared parameter of every planner given a bad value; extreme valid values
    under a time limit; unknown names."""
    scen = "base/base.json"
    for planner in mrrt.planner_names():
        for spec in mrrt.param_specs(planner):
            for kind, value in _bad_values(spec):
                c.case(
                    f"set-{planner}-{spec['name']}-{kind}",
                    "param",
                    f"--set {spec['name']}={value} for {planner}",
                    ["plan", scen, "--planner", planner, "--set", f"{spec['name']}={value}"],
                    2,
                    [spec["name"]],
                )
        for name in ("stepsize", "STEP", "step.x", "__class__", "max_iterations2"):
            c.case(
                f"set-{planner}-unknown-{slug(name)}",
                "param",
                f"an unknown parameter {name} for {planner}",
                ["plan", scen, "--planner", planner, "--set", f"{name}=1"],
                2,
                [name],
            )
    for bad in ("=3", "step", "", " =1"):
        c.case(
            f"set-malformed-{slug(bad) or 'empty'}" + ("-space" if " " in bad else ""),
            "param",
            f"--set {bad!r}: not KEY=VALUE",
            ["plan", scen, "--set", bad],
            2,
            ["--set"],
        )
    c.case(
        "set-rrt-corridor",
        "param",
        "a corridor parameter for plain RRT",
        ["plan", scen, "--planner", "rrt", "--set", "d_free_init=5"],
        2,
        ["d_free_init"],
    )
    c.case(
        "set-visibility-step",
        "param",
        "a search step for the exact planner",
        ["plan", scen, "--planner", "visibility", "--set", "step=1"],
        2,
        ["step"],
    )
    # Extreme but valid: the time limit must hold.
    hard = "base/maze.json"
    for planner in ("mrrt", "rrt", "rrt_connect", "rrt_star", "informed_rrt_star"):
        c.case(
            f"set-{planner}-tiny-step",
            "param-extreme",
            f"{planner} with step=1e-5 and time_limit=0.5 returns within a few seconds",
            [
                "plan",
                hard,
                "--planner",
                planner,
                "--set",
                "step=1e-5",
                "--set",
                "time_limit=0.5",
                "--out",
                f"{TMP}/result.json",
            ],
            OK,
            [],
            # The search stops at its limit; a plan found in it may then write a tree of some
            # 400,000 steps of 1e-5 m (M-RRT's guide finds a path after the first round).
            max_seconds=3.0,
        )
        c.case(
            f"set-{planner}-min-time",
            "param-extreme",
            f"{planner} with the smallest time limit",
            [
                "plan",
                hard,
                "--planner",
                planner,
                "--set",
                "time_limit=1e-6",
                "--out",
                f"{TMP}/result.json",
            ],
            OK,
            [],
            max_seconds=1.0,
        )
        c.case(
            f"set-{planner}-max-iterations",
            "param-extreme",
            f"{planner} with the largest iteration budget under a time limit",
            [
                "plan",
                hard,
                "--planner",
                planner,
                "--set",
                "max_iterations=1000000000000",
                "--set",
                "time_limit=0.5",
                "--out",
                f"{TMP}/result.json",
            ],
            OK,
            [],
            max_seconds=1.5,
        )
    c.case(
        "set-visibility-min-time",
        "param-extreme",
        "the exact planner with the smallest time limit",
        [
            "plan",
            hard,
            "--planner",
            "visibility",
            "--set",
            "time_limit=1e-6",
            "--out",
            f"{TMP}/result.json",
        ],
        OK,
        [],
        max_seconds=1.0,
    )
    extremes = [
        ("mrrt", "iterations_per_round=1"),
        ("mrrt", "d_free_init=0"),
        ("mrrt", "d_free_init=1000000000"),
        ("mrrt", "d_exp=0"),
        ("mrrt", "d_free_init=density"),
        ("mrrt", "d_exp=density"),
        ("mrrt", "r_exp=1000000000000"),
        ("mrrt", "s_max=1000000000000"),
        ("mrrt", "density_m=1000000000000"),
        ("mrrt", "cross_margin=1000000000"),
        ("mrrt", "goal_bias=1"),
        ("mrrt", "goal_bias=0"),
        ("mrrt", "turn_margin=100"),
        ("mrrt", "preferred_clearance=1000000"),
        ("mrrt", "goal_radius=1000000"),
        ("mrrt", "goal_yaw_tolerance=3.141592653589793"),
        ("mrrt", "min_turn_radius=1000000"),
        ("mrrt", "step=1000000000"),
        ("mrrt", "preset=paper"),
        ("mrrt", "smoothing=none"),
        ("mrrt", "try_direct=0"),
        ("mrrt", "merge_touching=no"),
        ("rrt", "goal_bias=1"),
        ("rrt", "step=1000000000"),
        ("rrt", "prune=yes"),
        ("rrt_star", "rewire_factor=100"),
        ("rrt_star", "informed=true"),
        ("rrt_connect", "turn_margin=100"),
        ("rrt_connect", "steering=dubins"),
        ("visibility", "min_turn_radius=1000000"),
    ]
    for planner, setting in extremes:
        name, _, value = setting.partition("=")
        limit = [] if planner == "visibility" else ["--set", "time_limit=0.2"]
        c.case(
            f"set-{planner}-extreme-{name}-{slug(value)}",
            "param-extreme",
            f"{planner} with {setting}: valid, bounded, and any path it returns is free",
            [
                "plan",
                hard,
                "--planner",
                planner,
                "--set",
                setting,
                *limit,
                "--out",
                f"{TMP}/result.json",
            ],
            OK,
            [],
            max_seconds=2.0,
        )


# --- the command line ------------------------------------------------------------------------


def gen_argv(c: Corpus) -> None:
    s = "base/base.json"
    cases: list[tuple[str, list[str], int | list[int], list[str]]] = [
        ("no-command", [], 2, ["error"]),
        ("unknown-command", ["plot"], 2, ["plot"]),
        ("unknown-option", ["plan", s, "--fast"], 2, ["--fast"]),
        ("seed-negative", ["plan", s, "--seed", "-1"], 2, ["--seed"]),
        ("seed-fraction", ["plan", s, "--seed", "1.5"], 2, ["--seed"]),
        ("seed-exponent", ["plan", s, "--seed", "1e3"], 2, ["--seed"]),
        ("seed-empty", ["plan", s, "--seed", ""], 2, ["--seed"]),
        ("seed-word", ["plan", s, "--seed", "true"], 2, ["--seed"]),
        ("seed-too-big", ["plan", s, "--seed", str(2**64)], 2, ["seed"]),
        ("seed-huge", ["plan", s, "--seed", "9" * 5000], 2, ["seed"]),
        (
            "seed-largest",
            ["plan", s, "--seed", str(2**64 - 1), "--out", f"{TMP}/result.json"],
            OK,
            [],
        ),
        ("seed-underscore", ["plan", s, "--seed", "1_000"], [0, 1, 2], []),
        ("planner-unknown", ["plan", s, "--planner", "rrt*"], 2, ["planner"]),
        ("planner-empty", ["plan", s, "--planner", ""], 2, ["planner"]),
        ("planner-case", ["plan", s, "--planner", "MRRT"], 2, ["planner"]),
        ("dpi-zero", ["plan", s, "--plot", f"{TMP}/f.png", "--dpi", "0"], 2, ["--dpi"]),
        ("dpi-nan", ["plan", s, "--plot", f"{TMP}/f.png", "--dpi", "nan"], 2, ["--dpi"]),
        ("dpi-huge", ["plan", s, "--plot", f"{TMP}/f.png", "--dpi", "1e9"], 2, ["--dpi"]),
        ("dpi-word", ["show", s, "-o", f"{TMP}/f.png", "--dpi", "high"], 2, ["--dpi"]),
        (
            "pose-step-zero",
            ["plan", s, "--poses-out", f"{TMP}/p.csv", "--pose-step", "0"],
            2,
            ["--pose-step"],
        ),
        (
            "pose-step-negative",
            ["plan", s, "--poses-out", f"{TMP}/p.csv", "--pose-step", "-1"],
            2,
            ["--pose-step"],
        ),
        (
            "pose-step-nan",
            ["plan", s, "--poses-out", f"{TMP}/p.csv", "--pose-step", "nan"],
            2,
            ["--pose-step"],
        ),
        (
            "pose-step-inf",
            ["plan", s, "--poses-out", f"{TMP}/p.csv", "--pose-step", "inf"],
            2,
            ["--pose-step"],
        ),
        ("start-one-number", ["plan", s, "--start", "1"], 2, ["--start"]),
        ("start-word", ["plan", s, "--start", "a", "b"], 2, ["--start"]),
        ("start-nan", ["plan", s, "--start", "nan", "5"], 2, ["start"]),
        ("start-inf", ["plan", s, "--start", "inf", "5"], 2, ["start"]),
        ("start-outside", ["plan", s, "--start", "-5", "5"], 2, ["start"]),
        ("start-in-obstacle", ["plan", s, "--start", "10", "3"], 2, ["start"]),
        ("goal-huge", ["plan", s, "--goal", "1e308", "1e308"], 2, ["goal"]),
        ("goal-overflow", ["plan", s, "--goal", "1e400", "6"], 2, ["goal"]),
        ("robot-radius-negative", ["plan", s, "--robot-radius", "-1"], 2, ["radius"]),
        ("robot-radius-nan", ["plan", s, "--robot-radius", "nan"], 2, ["radius"]),
        ("robot-radius-huge", ["plan", s, "--robot-radius", "1e308"], 2, ["radius"]),
        (
            "robot-radius-zero",
            ["plan", s, "--robot-radius", "0", "--out", f"{TMP}/result.json"],
            OK,
            [],
        ),
        ("unknown-with-scenario", ["plan", s, "--unknown", "free"], 2, ["--unknown"]),
        ("unknown-bad-choice", ["plan", s, "--unknown", "maybe"], 2, ["--unknown"]),
        ("map-unknown", ["plan", "--map", "nope"], 2, ["nope"]),
        ("map-with-scenario", ["plan", s, "--map", "hundred"], 2, ["--map"]),
        ("world-seed-negative", ["plan", "--world-seed", "-1"], 2, ["--world-seed"]),
        ("world-seed-too-big", ["plan", "--world-seed", str(2**64)], 2, ["seed"]),
        ("map-scaled-zero", ["plan", "--map", "scaled0"], 2, ["scaled"]),
        ("map-scaled-huge", ["plan", "--map", "scaled10000000"], 2, ["scaled"]),
        ("map-scaled-word", ["plan", "--map", "scaledx"], 2, ["scaled"]),
        ("params-unknown", ["params", "nope"], 2, ["nope"]),
        ("params-names-and-planner", ["params", "mrrt", "--names"], 2, ["--names"]),
        ("show-nothing", ["show"], 2, ["SCENARIO"]),
        ("show-missing", ["show", "base/absent.json", "-o", f"{TMP}/f.png"], 2, ["absent.json"]),
        (
            "show-map-as-scenario",
            ["show", "maps/nav2/ok.yaml", "-o", f"{TMP}/f.png"],
            2,
            ["ok.yaml", "Nav2 map"],
        ),
        ("bench-seeds-zero", ["bench", "--seeds", "0"], 2, ["--seeds"]),
        ("bench-jobs-zero", ["bench", "--jobs", "0"], 2, ["--jobs"]),
        ("bench-ompl-bad", ["bench", "--ompl", "java"], 2, ["--ompl"]),
        ("bench-planners-empty", ["bench", "--planners", ","], 2, ["--planners"]),
        (
            "bench-time-limit-nan",
            [
                "bench",
                "--time-limit",
                "nan",
                "--planners",
                "rrt",
                "--maps",
                "series1",
                "--seeds",
                "1",
                "--ompl",
                "none",
                "--out",
                f"{TMP}/bench",
            ],
            2,
            ["time_limit"],
        ),
        (
            "bench-time-limit-negative",
            [
                "bench",
                "--time-limit",
                "-1",
                "--planners",
                "rrt",
                "--maps",
                "series1",
                "--seeds",
                "1",
                "--ompl",
                "none",
                "--out",
                f"{TMP}/bench",
            ],
            2,
            ["time"],
        ),
        (
            "bench-planner-unknown",
            [
                "bench",
                "--planners",
                "nope",
                "--maps",
                "series1",
                "--seeds",
                "1",
                "--ompl",
                "none",
                "--out",
                f"{TMP}/bench",
            ],
            2,
            ["nope"],
        ),
        (
            "bench-map-unknown",
            [
                "bench",
                "--planners",
                "rrt",
                "--maps",
                "nope",
                "--seeds",
                "1",
                "--ompl",
                "none",
                "--out",
                f"{TMP}/bench",
            ],
            2,
            ["nope"],
        ),
        (
            "bench-queries-zero",
            ["bench", "--grids", "maps/movingai/ok.map", "--queries", "0"],
            2,
            ["--queries"],
        ),
        ("reproduce-reps-zero", ["reproduce", "--reps", "0"], 2, ["--reps"]),
        ("wsn-world-seed-word", ["wsn", "--world-seed", "x"], 2, ["--world-seed"]),
        (
            "wsn-world-seed-and-file",
            ["wsn", "wsn/base.json", "--world-seed", "1"],
            2,
            ["--world-seed"],
        ),
        ("simulate-frames-one", ["simulate", "sim/base.json", "--frames", "1"], 2, ["--frames"]),
        ("simulate-moving-negative", ["simulate", "--moving", "-1"], 2, ["--moving"]),
        ("simulate-max-speed-negative", ["simulate", "--max-speed", "-1"], 2, ["--max-speed"]),
        ("simulate-max-speed-nan", ["simulate", "--max-speed", "nan"], 2, ["--max-speed"]),
        ("simulate-max-speed-inf", ["simulate", "--max-speed", "inf"], 2, ["--max-speed"]),
        ("simulate-map-unknown", ["simulate", "--map", "nope"], 2, ["--map"]),
        ("simulate-map-and-file", ["simulate", "sim/base.json", "--map", "hundred"], 2, ["--map"]),
        (
            "simulate-planner-unknown",
            ["simulate", "sim/base.json", "--planner", "nope", "--set", "t_max=1"],
            2,
            ["planner"],
        ),
        (
            "simulate-gif-suffix",
            ["simulate", "sim/base.json", "--gif", f"{TMP}/a.png"],
            2,
            ["--gif"],
        ),
        (
            "simulate-world-seed-huge",
            ["simulate", "--world-seed", str(2**64 - 1), "--set", "t_max=1"],
            OK,
            [],
        ),
        ("simulate-moving-zero", ["simulate", "--moving", "0", "--set", "t_max=1"], OK, []),
        ("simulate-moving-many", ["simulate", "--moving", "300", "--set", "t_max=0.5"], OK, []),
        ("simulate-moving-too-many", ["simulate", "--moving", "100000000"], 2, ["--moving"]),
        ("simulate-max-speed-huge", ["simulate", "--max-speed", "1e6", "--set", "t_max=1"], OK, []),
        (
            "simulate-max-speed-1e308",
            ["simulate", "--max-speed", "1e308", "--set", "t_max=1"],
            2,
            ["--max-speed"],
        ),
    ]
    for name, argv, code, needles in cases:
        c.case(
            f"argv-{name}",
            "argv",
            f"mrrt {' '.join(argv)[:80]}",
            argv,
            code,
            needles,
            max_seconds=3,
        )
    c.case(
        "argv-pose-step-tiny",
        "argv",
        "--pose-step 1e-300: poses at 1e-300 m would be more than memory holds",
        ["plan", s, "--poses-out", f"{TMP}/p.csv", "--pose-step", "1e-300"],
        2,
        ["--pose-step"],
        mode="subprocess",
        max_seconds=10,
    )
    c.case(
        "argv-pose-step-1e-9",
        "argv",
        "--pose-step 1e-9: tens of gigabytes of poses",
        ["plan", s, "--poses-out", f"{TMP}/p.csv", "--pose-step", "1e-9"],
        2,
        ["--pose-step"],
        mode="subprocess",
        max_seconds=10,
    )


# --- maps ------------------------------------------------------------------------------------


def pgm(width: int, height: int, pixels: bytes, maxval: int = 255, magic: bytes = b"P5") -> bytes:
    return magic + f"\n{width} {height}\n{maxval}\n".encode() + pixels


def room_pixels(width: int = 40, height: int = 24) -> bytes:
    """White, with a black block in the middle columns leaving a gap at the top."""
    rows = []
    for r in range(height):
        row = bytearray([254] * width)
        if r >= 8:
            for x in range(18, 22):
                row[x] = 0
        rows.append(bytes(row))
    return b"".join(rows)


def png_gray(width: int, height: int, pixels: bytes) -> bytes:
    def chunk(tag: bytes, data: bytes) -> bytes:
        body = tag + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

    raw = b"".join(b"\x00" + pixels[r * width : (r + 1) * width] for r in range(height))
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", ihdr)
        + chunk(b"IDAT", zlib.compress(raw, 9))
        + chunk(b"IEND", b"")
    )


NAV2 = {
    "image": "room.pgm",
    "mode": "trinary",
    "resolution": 0.5,
    "origin": [0.0, 0.0, 0],
    "negate": 0,
    "occupied_thresh": 0.65,
    "free_thresh": 0.25,
}
MAP_ENDS = ["--start", "2", "2", "--goal", "18", "2"]


def movingai(rows: list[str], header: str | None = None) -> str:
    h = (
        header
        if header is not None
        else f"type octile\nheight {len(rows)}\nwidth {len(rows[0])}\nmap\n"
    )
    return h + "".join(r + "\n" for r in rows)


MAI_ROWS = ["." * 20] * 3 + ["." * 9 + "@@" + "." * 9] * 9


def gen_maps(c: Corpus) -> None:
    c.file("maps/nav2/room.pgm", pgm(40, 24, room_pixels()))
    nav = "maps/nav2"

    def nav_case(
        name: str,
        probe: str,
        text: str,
        code: Any,
        needles: list[str],
        ends=MAP_ENDS,
        named: bool = True,
        **kw: Any,
    ) -> None:
        rel = c.file(f"{nav}/{name}.yaml", text)
        argv = ["plan", rel, *ends, "--out", f"{TMP}/result.json"]
        file = [f"{name}.yaml"] if code == 2 and named else []
        c.case(f"nav2-{name}", "map-nav2", probe, argv, code, [*file, *needles], **kw)

    base_text = yaml_text(NAV2)
    nav_case("ok", "a valid Nav2 map", base_text, OK, [])
    nav_case(
        "ok-unknown-free",
        "a valid Nav2 map, unknown cells free",
        base_text,
        OK,
        [],
        ends=[*MAP_ENDS, "--unknown", "free"],
    )
    variants: list[tuple[str, str, Any, Any, list[str]]] = [
        ("image-missing", "image", "absent.pgm", 2, ["image:"]),
        ("image-empty", "image", "", 2, ["image:"]),
        ("image-number", "image", 12, 2, ["image:"]),
        ("image-list", "image", ["a.pgm"], 2, ["image:"]),
        ("image-null", "image", None, 2, ["image:"]),
        ("image-directory", "image", ".", 2, ["image:"]),
        ("image-self", "image", "image-self.yaml", 2, ["image:"]),
        ("image-text", "image", "notes.txt", 2, ["image:"]),
        ("image-dev-zero", "image", "/dev/zero", 2, ["image:"]),
        ("image-absolute-missing", "image", "/nonexistent/map.pgm", 2, ["image:"]),
        ("image-traversal", "image", "../../../../../../../../etc/hostname", 2, ["image:"]),
        ("resolution-zero", "resolution", 0, 2, ["resolution:"]),
        ("resolution-negative", "resolution", -0.5, 2, ["resolution:"]),
        ("resolution-string", "resolution", "fine", 2, ["resolution:"]),
        ("resolution-nan", "resolution", NAN, 2, ["resolution:"]),
        ("resolution-inf", "resolution", INF, 2, ["resolution:"]),
        ("resolution-true", "resolution", True, 2, ["resolution:"]),
        ("resolution-null", "resolution", None, 2, ["resolution:"]),
        ("resolution-list", "resolution", [0.5], 2, ["resolution:"]),
        ("resolution-tiny", "resolution", 1e-300, 2, ["resolution:"]),
        ("resolution-huge", "resolution", 1e300, 2, ["resolution:"]),
        ("resolution-overflow", "resolution", 1e307, 2, ["resolution:"]),
        ("origin-short", "origin", [0.0, 0.0], 2, ["origin:"]),
        ("origin-long", "origin", [0.0, 0.0, 0.0, 0.0], 2, ["origin:"]),
        ("origin-yaw", "origin", [0.0, 0.0, 0.5], 2, ["origin:"]),
        ("origin-string", "origin", ["a", 0, 0], 2, ["origin[0]:"]),
        ("origin-nan", "origin", [NAN, 0, 0], 2, ["origin[0]:"]),
        ("origin-yaw-nan", "origin", [0, 0, NAN], 2, ["origin[2]:"]),
        ("origin-huge", "origin", [1e308, 1e308, 0], 2, ["origin[0]:"]),
        ("origin-scalar", "origin", 0, 2, ["origin:"]),
        ("origin-shifted", "origin", [-10.0, -6.0, 0], 2, ["goal:"]),
        ("negate-two", "negate", 2, 2, ["negate:"]),
        ("negate-word", "negate", "yes", 2, ["negate:"]),
        ("negate-null", "negate", None, 2, ["negate:"]),
        ("negate-one", "negate", 1, 2, ["start:"]),
        ("negate-true", "negate", True, 2, ["start:"]),
        ("occupied-above-one", "occupied_thresh", 1.5, 2, ["occupied_thresh:"]),
        ("occupied-negative", "occupied_thresh", -0.1, 2, ["occupied_thresh:"]),
        ("occupied-nan", "occupied_thresh", NAN, 2, ["occupied_thresh:"]),
        ("occupied-string", "occupied_thresh", "high", 2, ["occupied_thresh:"]),
        ("free-above-occupied", "free_thresh", 0.9, 2, ["free_thresh:"]),
        ("free-equal-occupied", "free_thresh", 0.65, 2, ["free_thresh:"]),
        ("free-negative", "free_thresh", -0.5, 2, ["free_thresh:"]),
        ("free-inf", "free_thresh", INF, 2, ["free_thresh:"]),
        ("mode-unknown", "mode", "fancy", 2, ["mode:"]),
        ("mode-number", "mode", 3, 2, ["mode:"]),
        ("mode-case", "mode", "Trinary", 2, ["mode:"]),
        ("mode-scale", "mode", "scale", OK, []),
        ("mode-raw", "mode", "raw", 2, ["start:"]),
    ]
    c.file(f"{nav}/notes.txt", "not an image\n")
    for name, key, value, code, needles in variants:
        nav_case(name, f"Nav2 {key} = {value!r}", yaml_text({**NAV2, key: value}), code, needles)
    for key in ("image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"):
        d = dict(NAV2)
        del d[key]
        nav_case(
            f"missing-{key.replace('_', '-')}",
            f"Nav2 map without {key}",
            yaml_text(d),
            2,
            [f"{key}:"] if key != "image" else ["image: missing", "Nav2 map"],
        )
    nav_case(
        "missing-mode",
        "Nav2 map without mode (trinary)",
        yaml_text({k: v for k, v in NAV2.items() if k != "mode"}),
        OK,
        [],
    )
    nav_case(
        "extra-field",
        "a Nav2 map with a field it does not know",
        yaml_text({**NAV2, "colour": "red"}),
        OK,
        [],
    )
    nav_case(
        "duplicate-key",
        "a Nav2 map with a key given twice",
        base_text + "resolution: 0.1\n",
        2,
        ["resolution"],
    )
    nav_case(
        "alias",
        "a Nav2 map with an alias",
        base_text.replace("free_thresh: 0.25", "free_thresh: &f 0.25\nother: *f"),
        2,
        ["alias"],
    )
    nav_case(
        "python-tag",
        "a Nav2 map with a python tag",
        base_text + "x: !!python/object/apply:os.system [echo]\n",
        2,
        ["python"],
    )
    nav_case("not-mapping", "a Nav2 map that is a list", "- image\n- room.pgm\n", 2, ["scenario"])
    nav_case(
        "no-start", "a map without --start", base_text, 2, ["--start"], ends=["--goal", "18", "2"]
    )
    nav_case(
        "start-blocked",
        "start on a blocked pixel",
        base_text,
        2,
        ["start"],
        ends=["--start", "10", "2", "--goal", "18", "2"],
    )
    nav_case(
        "start-outside",
        "start outside the map",
        base_text,
        2,
        ["start"],
        ends=["--start", "-1", "2", "--goal", "18", "2"],
    )
    nav_case(
        "robot-huge",
        "a robot wider than the map",
        base_text,
        2,
        ["radius"],
        ends=[*MAP_ENDS, "--robot-radius", "100"],
    )
    nav_case(
        "unknown-bad",
        "--unknown neither blocked nor free",
        base_text,
        2,
        ["--unknown"],
        ends=[*MAP_ENDS, "--unknown", "maybe"],
        named=False,
    )
    images: list[tuple[str, str, bytes, Any, list[str]]] = [
        (
            "p5-truncated",
            "a PGM with half its pixels",
            pgm(40, 24, room_pixels()[:400]),
            2,
            ["image:"],
        ),
        ("p5-header-only", "a PGM header and no pixels", pgm(40, 24, b""), 2, ["image:"]),
        ("p5-zero-size", "a PGM of 0 x 0 pixels", pgm(0, 0, b""), 2, ["image:"]),
        (
            "p5-huge-header",
            "a PGM claiming 100000 x 100000 pixels",
            pgm(100000, 100000, b"\xfe" * 64),
            2,
            ["image:"],
        ),
        (
            "p5-maxval-zero",
            "a PGM with maxval 0",
            pgm(40, 24, room_pixels(), maxval=0),
            2,
            ["image:"],
        ),
        (
            "p5-16bit",
            "a 16-bit PGM",
            pgm(40, 24, b"".join(bytes([p, p]) for p in room_pixels()), maxval=65535),
            OK,
            [],
        ),
        (
            "p5-bad-magic",
            "a file starting P9",
            pgm(40, 24, room_pixels(), magic=b"P9"),
            2,
            ["image:"],
        ),
        (
            "p2-ascii",
            "an ASCII PGM",
            b"P2\n40 24\n255\n" + " ".join(str(p) for p in room_pixels()).encode() + b"\n",
            OK,
            [],
        ),
        (
            "p2-bad-number",
            "an ASCII PGM with a word for a pixel",
            b"P2\n2 1\n255\n0 x\n",
            2,
            ["image:"],
        ),
        ("png-ok", "a grey PNG", png_gray(40, 24, room_pixels()), OK, []),
        ("png-truncated", "a PNG cut short", png_gray(40, 24, room_pixels())[:60], 2, ["image:"]),
        (
            "png-bad-crc",
            "a PNG with a broken checksum",
            png_gray(40, 24, room_pixels())[:-5] + b"\x00\x00\x00\x00\x00",
            [0, 1, 2],
            [],
        ),
        ("empty-image", "an empty image file", b"", 2, ["image:"]),
        (
            "gif-image",
            "a GIF (not a map_server format mrrt reads)",
            b"GIF89a\x01\x00\x01\x00\x00\x00\x00;",
            2,
            ["image:"],
        ),
    ]
    for name, probe, content, code, needles in images:
        ext = "png" if name.startswith("png") else "pgm"
        c.file(f"{nav}/{name}.{ext}", content)
        nav_case(f"img-{name}", probe, yaml_text({**NAV2, "image": f"{name}.{ext}"}), code, needles)
    c.case(
        "nav2-image-fifo",
        "map-nav2",
        "a Nav2 map whose image is a named pipe (opening it would block)",
        ["plan", f"{TMP}/pipe.yaml", *MAP_ENDS],
        2,
        ["pipe.yaml", "image", "not a regular file"],
        setup=[
            {"fifo": f"{TMP}/pipe.pgm"},
            {"write": f"{TMP}/pipe.yaml", "text": yaml_text({**NAV2, "image": "pipe.pgm"})},
        ],
        max_seconds=2,
    )
    gen_movingai(c)
    gen_inline_grids(c)
    gen_scen(c)


def gen_movingai(c: Corpus) -> None:
    mai = "maps/movingai"
    ends = ["--start", "1.5", "1.5", "--goal", "18.5", "1.5", "--robot-radius", "0.2"]

    def mai_case(
        name: str,
        probe: str,
        text: str | bytes,
        code: Any,
        needles: list[str],
        argv_ends=ends,
        **kw: Any,
    ) -> None:
        rel = c.file(f"{mai}/{name}.map", text)
        argv = ["plan", rel, *argv_ends, "--out", f"{TMP}/result.json"]
        c.case(
            f"movingai-{name}",
            "map-movingai",
            probe,
            argv,
            code,
            [f"{name}.map", *needles] if code == 2 else needles,
            **kw,
        )

    ok = movingai(MAI_ROWS)
    mai_case("ok", "a valid MovingAI map", ok, OK, [])
    head = "type octile\nheight 12\nwidth 20\nmap\n"
    body = "".join(r + "\n" for r in MAI_ROWS)
    variants: list[tuple[str, str, str | bytes, Any, list[str]]] = [
        ("empty", "an empty .map", "", 2, ["type:"]),
        ("no-type", "no type line", head.replace("type octile\n", "") + body, 2, ["line 1"]),
        (
            "order",
            "height and width swapped",
            head.replace("height 12\nwidth 20", "width 20\nheight 12") + body,
            2,
            ["line 2"],
        ),
        ("height-zero", "height 0", head.replace("height 12", "height 0") + body, 2, ["height:"]),
        (
            "height-negative",
            "height -1",
            head.replace("height 12", "height -1") + body,
            2,
            ["height:"],
        ),
        ("height-word", "height x", head.replace("height 12", "height x") + body, 2, ["height:"]),
        (
            "height-missing-value",
            "height with no number",
            head.replace("height 12", "height") + body,
            2,
            ["height:"],
        ),
        (
            "height-huge",
            "height 65537",
            head.replace("height 12", "height 65537") + body,
            2,
            ["height:"],
        ),
        (
            "height-largest-no-rows",
            "height 65536 and width 65536 with no rows",
            "type octile\nheight 65536\nwidth 65536\nmap\n",
            2,
            ["rows, the header"],
        ),
        ("width-float", "width 20.0", head.replace("width 20", "width 20.0") + body, 2, ["width:"]),
        ("no-map-line", "no map line", head.replace("map\n", "") + body, 2, ["line 4"]),
        (
            "row-short",
            "a row one cell short",
            head + body.replace("." * 20 + "\n", "." * 19 + "\n", 1),
            2,
            ["line 5"],
        ),
        (
            "row-long",
            "a row one cell long",
            head + body.replace("." * 20 + "\n", "." * 21 + "\n", 1),
            2,
            ["line 5"],
        ),
        (
            "rows-missing",
            "fewer rows than the header",
            head + "".join(r + "\n" for r in MAI_ROWS[:5]),
            2,
            ["rows, the header"],
        ),
        ("rows-extra", "more rows than the header", head + body + "." * 20 + "\n", 2, ["line 17"]),
        ("trailing-blank", "blank lines after the rows", head + body + "\n\n", OK, []),
        (
            "unknown-cell",
            "an unknown cell character",
            head + body.replace("@", "?", 1),
            2,
            ["line 8"],
        ),
        ("tab-cell", "a tab as a cell", head + body.replace(".", "\t", 1), 2, ["line 5"]),
        ("crlf", "CRLF line ends", (head + body).replace("\n", "\r\n"), OK, []),
        (
            "trailing-space",
            "a space after a row",
            head + body.replace("." * 20 + "\n", "." * 20 + " \n", 1),
            2,
            ["line 5"],
        ),
        ("unicode-cell", "a non-ASCII cell", head + body.replace(".", "\u00b7", 1), 2, ["line 5"]),
        (
            "not-utf8",
            "bytes that are not UTF-8",
            (head + body).encode().replace(b".", b"\xff", 1),
            2,
            ["file:"],
        ),
        (
            "all-blocked",
            "every cell blocked",
            head + "".join("@" * 20 + "\n" for _ in range(12)),
            2,
            ["start"],
        ),
        (
            "other-chars",
            "every documented cell character",
            head + "".join(("GS.TOW@" * 3)[:20] + "\n" for _ in range(12)),
            2,
            ["blocked cell"],
        ),
        ("type-other", "type other than octile", head.replace("octile", "hex") + body, OK, []),
    ]
    for name, probe, text, code, needles in variants:
        mai_case(name, probe, text, code, needles)
    for name, probe, argv_ends, code, needles in [
        (
            "start-blocked",
            "start in a blocked cell",
            ["--start", "9.5", "5.5", "--goal", "18.5", "1.5"],
            2,
            ["start"],
        ),
        (
            "goal-outside",
            "goal outside the map",
            ["--start", "1.5", "1.5", "--goal", "25", "1.5"],
            2,
            ["goal"],
        ),
        (
            "goal-near-cell",
            "goal closer to a cell than the robot radius",
            ["--start", "1.5", "1.5", "--goal", "11.1", "5.5", "--robot-radius", "0.2"],
            2,
            ["goal"],
        ),
        (
            "point-robot",
            "a point robot along the wall",
            ["--start", "1.5", "1.5", "--goal", "18.5", "1.5", "--robot-radius", "0"],
            OK,
            [],
        ),
        ("no-goal", "no --goal", ["--start", "1.5", "1.5"], 2, ["--goal"]),
    ]:
        rel = f"{mai}/ok.map"
        c.case(
            f"movingai-{name}",
            "map-movingai",
            probe,
            ["plan", rel, *argv_ends, "--out", f"{TMP}/result.json"],
            code,
            needles,
        )
    c.case(
        "movingai-fifo",
        "map-movingai",
        "a named pipe called .map (would block)",
        ["plan", f"{TMP}/pipe.map", *ends],
        2,
        ["pipe.map", "not a regular file"],
        setup=[{"fifo": f"{TMP}/pipe.map"}],
        max_seconds=2,
    )
    c.case(
        "movingai-dev-zero-link",
        "map-movingai",
        "a .map that links to /dev/zero (endless)",
        ["plan", f"{TMP}/zero.map", *ends],
        2,
        ["zero.map", "not a regular file"],
        setup=[{"symlink": "/dev/zero", "to": f"{TMP}/zero.map"}],
        mode="subprocess",
        max_seconds=10,
    )
    c.case(
        "movingai-oversize",
        "map-movingai",
        "a .map over the size cap (sparse)",
        ["plan", f"{TMP}/big.map", *ends],
        2,
        ["big.map", "bytes"],
        setup=[{"sparse": f"{TMP}/big.map", "size": 600 * 2**20}],
        mode="subprocess",
        max_seconds=10,
    )


def gen_inline_grids(c: Corpus) -> None:
    rows = [
        "....................",
        "....................",
        "..........##........",
        "..........##........",
        "..........##........",
        "..........##........",
    ]
    grid = {"rows": rows, "resolution": 1.0, "origin": [0, 0]}
    g0 = {
        "format": "mrrt-scenario/1",
        "bounds": [0, 0, 20, 6],
        "grid": grid,
        "start": [2, 3],
        "goal": [18, 3],
    }
    cases: list[tuple[str, dict[str, Any], Any, list[str]]] = [
        ("ok", g0, OK, []),
        ("ragged", put(g0, "grid.rows[2]", "...."), 2, ["grid.rows[2]"]),
        ("bad-char", put(g0, "grid.rows[1]", "." * 19 + "x"), 2, ["grid.rows[1]"]),
        ("empty-rows", put(g0, "grid.rows", []), 2, ["grid.rows"]),
        ("empty-row", put(g0, "grid.rows", [""]), 2, ["grid.rows"]),
        ("rows-string", put(g0, "grid.rows", "...."), 2, ["grid.rows"]),
        ("rows-numbers", put(g0, "grid.rows", [0, 1]), 2, ["grid.rows[0]"]),
        ("resolution-zero", put(g0, "grid.resolution", 0), 2, ["grid.resolution"]),
        ("resolution-negative", put(g0, "grid.resolution", -1), 2, ["grid.resolution"]),
        ("resolution-nan", put(g0, "grid.resolution", NAN), 2, ["grid.resolution"]),
        ("resolution-true", put(g0, "grid.resolution", True), 2, ["grid.resolution"]),
        ("resolution-string", put(g0, "grid.resolution", "1"), 2, ["grid.resolution"]),
        ("resolution-huge", put(g0, "grid.resolution", 1e300), 2, ["grid.resolution"]),
        ("origin-nan", put(g0, "grid.origin", [NAN, 0]), 2, ["grid.origin[0]"]),
        ("origin-short", put(g0, "grid.origin", [0]), 2, ["grid.origin"]),
        ("origin-far", put(g0, "grid.origin", [1e300, 1e300]), 2, ["grid.origin[0]"]),
        ("file-and-rows", put(g0, "grid.file", "x.map"), 2, ["grid:"]),
        ("neither", put(g0, "grid", {"resolution": 1.0}), 2, ["grid:"]),
        ("grid-null", put(g0, "grid", None), OK, []),
        ("grid-list", put(g0, "grid", [1]), 2, ["grid:"]),
        ("unknown-bad", put(g0, "grid.unknown", "maybe"), 2, ["grid.unknown"]),
        ("unknown-field", put(g0, "grid.colour", "red"), 2, ["colour"]),
        ("start-in-cell", put(g0, "start", [10.5, 1.5]), 2, ["start"]),
        ("goal-near-cell", put(g0, "goal", [12.1, 1.5]), 2, ["goal"]),
        ("closed-wall", put(g0, "grid.rows", [r[:10] + "##" + r[12:] for r in rows]), OK, []),
        ("file-empty", {**g0, "grid": {"file": ""}}, 2, ["grid.file"]),
        ("file-missing", {**g0, "grid": {"file": "absent.map"}}, 2, ["absent.map"]),
        ("file-txt", {**g0, "grid": {"file": "notes.txt"}}, 2, ["notes.txt", "map file"]),
        ("file-directory", {**g0, "grid": {"file": "."}}, 2, ["grid.file", "directory"]),
        ("file-self", {**g0, "grid": {"file": "file-self.json"}}, 2, ["map file"]),
        (
            "file-with-resolution",
            {**g0, "grid": {"file": "../movingai/ok.map", "resolution": 1}},
            2,
            ["grid:", "resolution"],
        ),
        (
            "file-relative",
            {
                **g0,
                "bounds": [0, 0, 20, 12],
                "grid": {"file": "../movingai/ok.map"},
                "start": [1.5, 1.5],
                "goal": [18.5, 1.5],
            },
            OK,
            [],
        ),
        (
            "file-bad-map",
            {**g0, "grid": {"file": "../movingai/row-short.map"}},
            2,
            ["row-short.map"],
        ),
        (
            "file-nav2",
            {
                **g0,
                "bounds": [0, 0, 20, 12],
                "grid": {"file": "../nav2/ok.yaml"},
                "start": [2, 2],
                "goal": [18, 2],
            },
            OK,
            [],
        ),
        ("file-nav2-bad", {**g0, "grid": {"file": "../nav2/mode-unknown.yaml"}}, 2, ["mode"]),
    ]
    c.file("maps/grid/notes.txt", "not a map\n")
    for name, d, code, needles in cases:
        rel = c.file(f"maps/grid/{name}.json", json_text(d))
        argv = ["plan", rel, "--set", "time_limit=1", "--out", f"{TMP}/result.json"]
        c.case(
            f"grid-{name}",
            "map-grid",
            f"inline grid: {name}",
            argv,
            code,
            [f"{name}.json", *needles] if code == 2 else needles,
        )
    c.case(
        "grid-file-fifo",
        "map-grid",
        "grid.file names a named pipe (opening it would block)",
        ["plan", f"{TMP}/s.json"],
        2,
        ["grid.file", "not a regular file"],
        setup=[
            {"fifo": f"{TMP}/pipe.map"},
            {"write": f"{TMP}/s.json", "text": json_text({**g0, "grid": {"file": "pipe.map"}})},
        ],
        max_seconds=2,
    )


def gen_scen(c: Corpus) -> None:
    """MovingAI .scen files for ``mrrt bench --grids``."""
    folder = "maps/scen"
    c.file(f"{folder}/ok.map", movingai(MAI_ROWS))
    line = "0\tok.map\t20\t12\t{sx}\t{sy}\t{gx}\t{gy}\t20.0\n"
    good = line.format(sx=1, sy=10, gx=18, gy=10)
    variants: list[tuple[str, str, str | bytes, Any, list[str]]] = [
        ("ok", "a valid .scen", "version 1\n" + good, 0, []),
        ("no-version", "no version line", good, 0, []),
        ("empty", "an empty .scen", "", 0, []),
        (
            "fields-missing",
            "a line with 7 fields",
            "version 1\n0\tok.map\t20\t12\t1\t10\t18\n",
            2,
            ["line 2", "9 fields"],
        ),
        (
            "height-word",
            "a word for the height",
            "version 1\n" + good.replace("\t12\t", "\tXX\t"),
            2,
            ["line 2"],
        ),
        (
            "x-word",
            "a word for a coordinate",
            "version 1\n" + good.replace("\t1\t", "\tone\t", 1),
            2,
            ["line 2"],
        ),
        (
            "x-negative",
            "a negative coordinate",
            "version 1\n" + line.format(sx=-1, sy=10, gx=18, gy=10),
            2,
            ["line 2"],
        ),
        (
            "x-outside",
            "a coordinate past the width",
            "version 1\n" + line.format(sx=100, sy=10, gx=18, gy=10),
            2,
            ["line 2"],
        ),
        (
            "start-blocked",
            "a start on a blocked cell",
            "version 1\n" + line.format(sx=9, sy=10, gx=18, gy=10),
            2,
            ["line 2", "start"],
        ),
        (
            "size-mismatch",
            "width and height that are not the map's",
            "version 1\n" + good.replace("\t20\t12\t", "\t30\t30\t"),
            2,
            ["line 2"],
        ),
        (
            "map-missing",
            "a map that does not exist",
            "version 1\n" + good.replace("ok.map", "absent.map"),
            2,
            ["absent.map"],
        ),
        (
            "map-bad",
            "a map that is malformed",
            "version 1\n" + good.replace("ok.map", "../movingai/row-short.map"),
            2,
            ["row-short.map"],
        ),
        (
            "optimal-word",
            "a word for the optimal length",
            "version 1\n" + good.replace("20.0", "far"),
            2,
            ["line 2"],
        ),
        ("not-utf8", "bytes that are not UTF-8", b"version 1\n\xff\xfe\n", 2, ["UTF-8"]),
    ]
    for name, probe, text, code, needles in variants:
        rel = c.file(f"{folder}/{name}.scen", text)
        argv = [
            "bench",
            "--grids",
            f"{folder}/ok.map",
            "--queries",
            "1",
            "--scen",
            rel,
            "--time-limit",
            "0.5",
            "-q",
        ]
        c.case(
            f"scen-{name}",
            "scen",
            probe,
            argv,
            code,
            [f"{name}.scen", *needles] if code == 2 else needles,
            max_seconds=10,
        )
    c.case(
        "scen-missing",
        "scen",
        "a .scen that does not exist",
        [
            "bench",
            "--grids",
            f"{folder}/ok.map",
            "--queries",
            "1",
            "--scen",
            f"{folder}/absent.scen",
            "-q",
        ],
        2,
        ["absent.scen"],
    )
    c.case(
        "scen-directory",
        "scen",
        "a directory as the .scen",
        ["bench", "--grids", f"{folder}/ok.map", "--queries", "1", "--scen", folder, "-q"],
        2,
        ["directory"],
    )
    for name, probe, m, needles in [
        (
            "grids-missing-map",
            "--grids with a map that does not exist",
            f"{folder}/absent.map",
            ["absent.map"],
        ),
        (
            "grids-bad-map",
            "--grids with a malformed map",
            "maps/movingai/row-short.map",
            ["row-short.map"],
        ),
        (
            "grids-bad-nav2",
            "--grids with a bad Nav2 map",
            "maps/nav2/resolution-zero.yaml",
            ["resolution"],
        ),
        ("grids-not-map", "--grids with a scenario file", "base/base.json", ["base.json"]),
        (
            "grids-blocked-map",
            "--grids with a map with no free cell",
            "maps/movingai/all-blocked.map",
            ["all-blocked.map"],
        ),
    ]:
        c.case(
            f"scen-{name}",
            "scen",
            probe,
            ["bench", "--grids", m, "--queries", "1", "-q"],
            2 if "blocked" not in name else [0, 1, 2],
            needles if "blocked" not in name else [],
            max_seconds=10,
        )


# --- results for mrrt show -------------------------------------------------------------------

RESULT: dict[str, Any] = {
    "format": "mrrt-result/1",
    "planner": "mrrt",
    "seed": 0,
    "status": "exact",
    "params": {"step": 5.0},
    "start": [2.0, 5.0],
    "goal": [18.0, 6.0],
    "raw_path": [[2.0, 5.0], [10.0, 6.0], [18.0, 6.0]],
    "pruned_path": [[2.0, 5.0], [10.0, 6.0], [18.0, 6.0]],
    "pieces": [
        {"type": "line", "points": [[2.0, 5.0], [9.0, 5.875]]},
        {"type": "quad_bezier", "points": [[9.0, 5.875], [10.0, 6.0], [11.0, 6.0]]},
        {"type": "line", "points": [[11.0, 6.0], [18.0, 6.0]]},
    ],
    "length": 16.06,
    "max_curvature": 0.12,
    "min_turn_radius": 0.5,
    "curvature_ok": True,
    "corners": [],
    "repair": {"needed": False, "succeeded": True, "attempts": 0, "actions": []},
    "timing": {"search": 0.001, "prune": 0.001, "smooth": 0.001, "total": 0.003},
    "stats": {
        "iterations": 3,
        "tree_nodes": 3,
        "rounds": 1,
        "round_widths": [10.0],
        "collision_checks": 9,
    },
    "tree": {"points": [[2.0, 5.0], [10.0, 6.0], [18.0, 6.0]], "parents": [-1, 0, 1]},
    "areas": [[[2.0, 0.0], [18.0, 0.0], [18.0, 12.0], [2.0, 12.0]]],
    "rho": 0.05,
}
OPTIONAL_RESULT_FIELDS = {"max_curvature", "min_turn_radius", "curvature_ok", "corners"}
OPTIONAL_RESULT_FIELDS |= {"repair", "rho"}


def gen_results(c: Corpus) -> None:
    c.file("results/ok.json", json_text(RESULT, indent=None))

    def show(name: str, probe: str, data: Any, code: Any, needles: list[str]) -> None:
        rel = c.file(f"results/{name}.json", json_text(data, indent=None))
        argv = ["show", "base/base.json", rel, "-o", f"{TMP}/fig.png", "--dpi", "10", "-q"]
        c.case(
            f"show-{name}",
            "result",
            probe,
            argv,
            code,
            [f"{name}.json", *needles] if code == 2 else needles,
            max_seconds=5,
        )

    c.case(
        "show-ok",
        "result",
        "a valid result",
        ["show", "base/base.json", "results/ok.json", "-o", f"{TMP}/fig.png", "--dpi", "10", "-q"],
        0,
        [],
        max_seconds=5,
    )
    wrong: dict[str, list[tuple[str, Any]]] = {
        "format": [("other", "mrrt-result/2")],
        "planner": [("list", [])],
        "seed": [("word", "x")],
        "status": [("unknown", "great")],
        "start": [("short", [1])],
        "raw_path": [("flat", [1, 2, 3])],
        "pieces": [("object", {})],
        "length": [("word", "x")],
        "min_turn_radius": [("null", None)],
        "timing": [("empty", {})],
        "stats": [("null", None)],
        "tree": [("null", None)],
        "rho": [("word", "x")],
    }
    for key, values in wrong.items():
        for kind, value in values:
            show(
                f"{key.replace('_', '-')}-{kind}",
                f"result {key} = {value!r}",
                {**RESULT, key: value},
                2,
                [key],
            )
    for key in RESULT:
        d = dict(RESULT)
        del d[key]
        if key in OPTIONAL_RESULT_FIELDS:
            if key == "rho":
                show(
                    f"missing-{key.replace('_', '-')}",
                    f"a result without {key} (an older file)",
                    d,
                    0,
                    [],
                )
        else:
            show(f"missing-{key.replace('_', '-')}", f"a result without {key}", d, 2, [key])
    pieces = RESULT["pieces"]
    for name, probe, value in [
        (
            "piece-type",
            "a piece of an unknown type",
            [{**pieces[0], "type": "spline"}, *pieces[1:]],
        ),
        (
            "piece-points",
            "a line with one point",
            [{"type": "line", "points": [[1, 2]]}, *pieces[1:]],
        ),
        (
            "piece-bezier-short",
            "a Bezier with two points",
            [pieces[0], {"type": "quad_bezier", "points": [[9, 5.875], [11, 6]]}, pieces[2]],
        ),
        (
            "piece-nan",
            "a NaN in a piece",
            [{"type": "line", "points": [[2, 5], [NAN, 5.875]]}, *pieces[1:]],
        ),
        (
            "piece-arc-huge-angle",
            "an arc spanning 1e308 radians",
            [
                {
                    "type": "arc",
                    "center": [10, 6],
                    "radius": 1,
                    "start_angle": 0,
                    "end_angle": 1e308,
                },
                *pieces[1:],
            ],
        ),
        ("piece-gap", "pieces that do not join", [pieces[0], pieces[2]]),
        (
            "piece-coords-huge",
            "a piece reaching 1e308",
            [{"type": "line", "points": [[2, 5], [1e308, 1e308]]}, *pieces[1:]],
        ),
    ]:
        show(name, probe, {**RESULT, "pieces": value}, 2, ["pieces"])
    for name, probe, value in [
        (
            "parents-out-of-range",
            "tree parents pointing past the nodes",
            {"points": RESULT["tree"]["points"], "parents": [-1, 7, 9]},
        ),
        (
            "parents-count",
            "fewer parents than nodes",
            {"points": RESULT["tree"]["points"], "parents": [-1]},
        ),
    ]:
        show(name, probe, {**RESULT, "tree": value}, 2, ["tree"])
    for name, probe, text, needles in [
        ("array", "a result that is a JSON array", "[]", ["object"]),
        ("empty", "an empty result file", "", ["not valid JSON"]),
        (
            "truncated",
            "a result cut short",
            json_text(RESULT, indent=None)[:200],
            ["not valid JSON"],
        ),
        ("scenario-as-result", "a scenario given as the result", json_text(BASE), ["format"]),
    ]:
        rel = c.file(f"results/file-{name}.json", text)
        c.case(
            f"show-file-{name}",
            "result",
            probe,
            ["show", "base/base.json", rel, "-o", f"{TMP}/fig.png", "-q"],
            2,
            [f"file-{name}.json", *needles],
        )
    c.case(
        "show-result-oversize",
        "result",
        "a result file over the size cap",
        ["show", "base/base.json", f"{TMP}/big.json", "-o", f"{TMP}/fig.png"],
        2,
        ["big.json", "bytes"],
        setup=[{"sparse": f"{TMP}/big.json", "size": 600 * 2**20}],
        max_seconds=2,
    )


# --- where the output goes -------------------------------------------------------------------


def gen_outputs(c: Corpus) -> None:
    s = "base/base.json"
    ok = [0, 1]
    cases: list[tuple[str, str, list[str], Any, list[str], dict[str, Any]]] = [
        (
            "plan-out-dir",
            "--out names a directory",
            ["plan", s, "--out", f"{TMP}/d"],
            2,
            ["directory"],
            {"setup": [{"mkdir": f"{TMP}/d"}]},
        ),
        (
            "plan-out-dev-full",
            "--out /dev/full (a full disk)",
            ["plan", s, "--out", "/dev/full"],
            2,
            ["/dev/full"],
            {},
        ),
        ("plan-out-dev-null", "--out /dev/null", ["plan", s, "--out", "/dev/null"], 0, [], {}),
        (
            "plan-out-under-file",
            "--out under a file",
            ["plan", s, "--out", f"{s}/r.json"],
            2,
            ["r.json"],
            {},
        ),
        ("plan-out-empty", "--out ''", ["plan", s, "--out", ""], 2, ["--out"], {}),
        (
            "plan-out-existing",
            "--out replaces an existing result",
            ["plan", s, "--out", f"{TMP}/old.json"],
            0,
            [],
            {"setup": [{"write": f"{TMP}/old.json", "text": "old"}]},
        ),
        (
            "plan-out-is-input",
            "--out names the scenario file itself",
            ["plan", f"{TMP}/in.json", "--out", f"{TMP}/in.json"],
            2,
            ["in.json"],
            {"setup": [{"copy": s, "to": f"{TMP}/in.json"}]},
        ),
        (
            "plan-out-is-input-dotted",
            "--out names the scenario as ./in.json",
            ["plan", f"{TMP}/in.json", "--out", f"{TMP}/./in.json"],
            2,
            ["in.json"],
            {"setup": [{"copy": s, "to": f"{TMP}/in.json"}]},
        ),
        (
            "plan-save-is-input",
            "--save-scenario names the scenario file itself",
            ["plan", f"{TMP}/in.json", "--save-scenario", f"{TMP}/in.json"],
            2,
            ["in.json"],
            {"setup": [{"copy": s, "to": f"{TMP}/in.json"}]},
        ),
        (
            "plan-plot-is-input",
            "--plot names the scenario file itself",
            ["plan", f"{TMP}/in.json", "--plot", f"{TMP}/in.json"],
            2,
            ["in.json"],
            {"setup": [{"copy": s, "to": f"{TMP}/in.json"}]},
        ),
        (
            "plan-poses-is-input",
            "--poses-out names the scenario file itself",
            ["plan", f"{TMP}/in.json", "--poses-out", f"{TMP}/in.json"],
            2,
            ["in.json"],
            {"setup": [{"copy": s, "to": f"{TMP}/in.json"}]},
        ),
        (
            "plan-nav-path-is-map",
            "--nav-path names the map file itself",
            [
                "plan",
                f"{TMP}/m.map",
                *["--start", "1.5", "1.5", "--goal", "18.5", "1.5"],
                "--nav-path",
                f"{TMP}/m.map",
            ],
            2,
            ["m.map"],
            {"setup": [{"copy": "maps/movingai/ok.map", "to": f"{TMP}/m.map"}]},
        ),
        (
            "plan-out-is-image",
            "--out names the Nav2 map's image",
            ["plan", f"{TMP}/n.yaml", *MAP_ENDS, "--out", f"{TMP}/room.pgm"],
            2,
            ["room.pgm"],
            {
                "setup": [
                    {"copy": "maps/nav2/ok.yaml", "to": f"{TMP}/n.yaml"},
                    {"copy": "maps/nav2/room.pgm", "to": f"{TMP}/room.pgm"},
                ]
            },
        ),
        (
            "plan-plot-dev-full",
            "--plot /dev/full",
            ["plan", s, "--plot", "/dev/full", "--dpi", "10"],
            2,
            ["/dev/full"],
            {},
        ),
        (
            "plan-plot-bad-suffix",
            "--plot with a format matplotlib lacks",
            ["plan", s, "--plot", f"{TMP}/f.txt", "--dpi", "10"],
            2,
            ["f.txt"],
            {},
        ),
        (
            "plan-plot-dir",
            "--plot names a directory",
            ["plan", s, "--plot", f"{TMP}/d"],
            2,
            ["directory"],
            {"setup": [{"mkdir": f"{TMP}/d"}]},
        ),
        (
            "plan-save-dev-full",
            "--save-scenario /dev/full",
            ["plan", s, "--save-scenario", "/dev/full"],
            2,
            ["/dev/full"],
            {},
        ),
        (
            "plan-save-yaml-dev-full",
            "--save-scenario to a full disk as YAML",
            ["plan", s, "--save-scenario", f"{TMP}/full.yaml"],
            2,
            ["full.yaml"],
            {"setup": [{"symlink": "/dev/full", "to": f"{TMP}/full.yaml"}]},
        ),
        (
            "plan-poses-dev-full",
            "--poses-out /dev/full",
            ["plan", s, "--poses-out", "/dev/full"],
            2,
            ["/dev/full"],
            {},
        ),
        (
            "plan-nav-path-dev-full",
            "--nav-path /dev/full",
            ["plan", s, "--nav-path", "/dev/full"],
            2,
            ["/dev/full"],
            {},
        ),
        (
            "plan-poses-dir",
            "--poses-out names a directory",
            ["plan", s, "--poses-out", f"{TMP}/d"],
            2,
            ["directory"],
            {"setup": [{"mkdir": f"{TMP}/d"}]},
        ),
        (
            "simulate-out-dev-full",
            "simulate --out /dev/full",
            ["simulate", "sim/base.json", "--set", "t_max=1", "--out", "/dev/full"],
            2,
            ["/dev/full"],
            {},
        ),
        (
            "simulate-out-dir",
            "simulate --out names a directory",
            ["simulate", "sim/base.json", "--set", "t_max=1", "--out", f"{TMP}/d"],
            2,
            ["directory"],
            {"setup": [{"mkdir": f"{TMP}/d"}]},
        ),
        (
            "simulate-out-is-input",
            "simulate --out names the scenario",
            ["simulate", f"{TMP}/in.json", "--set", "t_max=1", "--out", f"{TMP}/in.json"],
            2,
            ["in.json"],
            {"setup": [{"copy": "sim/base.json", "to": f"{TMP}/in.json"}]},
        ),
        (
            "simulate-save-is-input",
            "simulate --save-scenario names the scenario",
            ["simulate", f"{TMP}/in.json", "--set", "t_max=1", "--save-scenario", f"{TMP}/in.json"],
            2,
            ["in.json"],
            {"setup": [{"copy": "sim/base.json", "to": f"{TMP}/in.json"}]},
        ),
        (
            "simulate-gif-dir",
            "simulate --gif names a directory",
            ["simulate", "sim/base.json", "--set", "t_max=1", "--gif", f"{TMP}/d.gif"],
            2,
            ["directory"],
            {"setup": [{"mkdir": f"{TMP}/d.gif"}]},
        ),
        (
            "simulate-gif-is-input",
            "simulate --gif names the scenario (a .gif)",
            ["simulate", f"{TMP}/in.gif", "--set", "t_max=1", "--gif", f"{TMP}/in.gif"],
            2,
            ["in.gif"],
            {"setup": [{"copy": "sim/base.json", "to": f"{TMP}/in.gif"}]},
        ),
        (
            "wsn-out-dev-full",
            "wsn --out /dev/full",
            ["wsn", "wsn/base.json", "--out", "/dev/full"],
            2,
            ["/dev/full"],
            {},
        ),
        (
            "wsn-out-is-input",
            "wsn --out names the scenario",
            ["wsn", f"{TMP}/in.json", "--out", f"{TMP}/in.json"],
            2,
            ["in.json"],
            {"setup": [{"copy": "wsn/base.json", "to": f"{TMP}/in.json"}]},
        ),
        (
            "show-out-dev-full",
            "show -o /dev/full",
            ["show", s, "-o", "/dev/full", "--dpi", "10"],
            2,
            ["/dev/full"],
            {},
        ),
        (
            "show-out-is-scenario",
            "show -o names the scenario",
            ["show", f"{TMP}/in.json", "-o", f"{TMP}/in.json", "--dpi", "10"],
            2,
            ["in.json"],
            {"setup": [{"copy": s, "to": f"{TMP}/in.json"}]},
        ),
        (
            "show-out-is-result",
            "show -o names the result (as .png)",
            ["show", s, f"{TMP}/r.png", "-o", f"{TMP}/r.png", "--dpi", "10"],
            2,
            ["r.png"],
            {"setup": [{"copy": "results/ok.json", "to": f"{TMP}/r.png"}]},
        ),
        ("bench-out-file", "bench --out names a file", ["bench", "--out", s], 2, ["base.json"], {}),
        (
            "reproduce-out-dev-full",
            "reproduce --out /dev/full",
            ["reproduce", "--out", "/dev/full"],
            2,
            ["/dev/full"],
            {},
        ),
        (
            "bench-dynamic-out-file",
            "bench --dynamic --out names a file",
            ["bench", "--dynamic", "--out", s],
            2,
            ["base.json"],
            {},
        ),
        (
            "plan-out-ok-existing-dirs",
            "--out in folders that do not exist yet",
            ["plan", s, "--out", f"{TMP}/a/b/c/result.json"],
            ok,
            [],
            {},
        ),
    ]
    for name, probe, argv, code, needles, extra in cases:
        c.case(f"out-{name}", "output", probe, argv, code, needles, max_seconds=5, **extra)


# --- simulate --------------------------------------------------------------------------------

SIM: dict[str, Any] = {
    "format": "mrrt-scenario/1",
    "name": "hostile crossing",
    "bounds": [0, 0, 30, 12],
    "robot": {"radius": 0.2, "speed": 1.0, "max_angular_speed": 1.0},
    "obstacles": [{"type": "circle", "center": [8, 4.5], "radius": 2.5}],
    "moving_obstacles": [
        {"center": [15, 1.45], "radius": 1.0, "velocity": [0, 0.35]},
        {"radius": 0.5, "waypoints": [[20, 9], [25, 9], [25, 11]], "speed": 0.5},
    ],
    "start": [2, 6],
    "goal": [28, 6],
}


def gen_simulate(c: Corpus) -> None:
    kinds = [k for k in NUMBER_KINDS if k[0] in SIM_KINDS]
    for path in leaves(SIM):
        if not path.startswith("moving_obstacles"):
            continue
        for kind, value in kinds:
            c.scenario_case(
                f"sim-{slug(path)}-{kind}",
                "simulate",
                f"simulate with {path} = {kind}",
                put(SIM, path, value),
                command="simulate",
                max_seconds=5,
            )
    structural = [
        ("both-kinds", put(SIM, "moving_obstacles[0].speed", 1.0)),
        ("no-kind", put(SIM, "moving_obstacles[0]", {"radius": 1.0})),
        ("center-no-velocity", put(SIM, "moving_obstacles[0]", {"radius": 1.0, "center": [15, 2]})),
        ("one-waypoint", put(SIM, "moving_obstacles[1].waypoints", [[20, 9]])),
        ("same-waypoints", put(SIM, "moving_obstacles[1].waypoints", [[20, 9], [20, 9]])),
        ("no-waypoints", put(SIM, "moving_obstacles[1].waypoints", [])),
        ("over-start", put(SIM, "moving_obstacles[0].center", [2.5, 6])),
        ("touching-start", put(SIM, "moving_obstacles[0].center", [3.2, 6])),
        ("waypoint-over-start", put(SIM, "moving_obstacles[1].waypoints[0]", [2, 6.5])),
        ("radius-half-world", put(SIM, "moving_obstacles[0].radius", 6.5)),
        ("outside-bounds", put(SIM, "moving_obstacles[0].center", [15, 0.5])),
        ("not-a-list", put(SIM, "moving_obstacles", {"radius": 1})),
        ("item-number", put(SIM, "moving_obstacles[0]", 3)),
        ("unknown-field", put(SIM, "moving_obstacles[0].colour", "red")),
        ("standing-still", put(SIM, "moving_obstacles[0].velocity", [0, 0])),
        ("fast", put(SIM, "moving_obstacles[0].velocity", [0, 50])),
        ("very-fast", put(SIM, "moving_obstacles[0].velocity", [1e6, 1e6])),
        ("velocity-1e200", put(SIM, "moving_obstacles[0].velocity", [1e200, 0])),
        ("tiny-loop", put(SIM, "moving_obstacles[1].waypoints", [[20, 9], [20, 9.000001]])),
        ("fast-loop", put(SIM, "moving_obstacles[1].speed", 1e6)),
        ("slow-loop", put(SIM, "moving_obstacles[1].speed", 1e-300)),
        (
            "many-moving",
            {
                **SIM,
                "moving_obstacles": [
                    {
                        "center": [5 + i * 0.45, 10.5],
                        "radius": 0.2,
                        "velocity": [0.1 * (i % 3), -0.2],
                    }
                    for i in range(50)
                ],
            },
        ),
        ("goal-blocked-by-loop", put(SIM, "moving_obstacles[1].waypoints", [[28, 6], [28, 6.01]])),
        ("no-moving", {k: v for k, v in SIM.items() if k != "moving_obstacles"}),
    ]
    for name, d in structural:
        c.scenario_case(
            f"sim-{name}", "simulate", f"simulate: {name}", d, command="simulate", max_seconds=5
        )
    c.scenario_case(
        "sim-yaml",
        "simulate",
        "simulate a YAML scenario",
        SIM,
        yaml_file=True,
        command="simulate",
        max_seconds=5,
    )
    settings = [
        "control_hz=1000",
        "control_hz=1",
        "horizon_s=120",
        "horizon_s=0.1",
        "margin0=10",
        "margin0=0",
        "margin_growth=10",
        "speed=100",
        "speed=0.001",
        "goal_tolerance=100",
        "goal_tolerance=0.001",
        "retry_s=0",
        "retry_s=60",
        "stuck_s=0",
        "track_gain=100",
        "track_gain=0.01",
        "track_margin=10",
        "turn_headroom=10",
        "conflict_rounds=50",
        "replan_max_iterations=1",
        "max_planner_calls=1",
        "max_planner_calls=1000",
        "predict_window_s=60",
        "predict_window_s=0",
        "predict_step_s=0.01",
        "table_spacing=0.001",
        "table_spacing=10",
        "detour=false",
        "replan_tighten=true",
        "t_max=0.1",
    ]
    for setting in settings:
        name, _, value = setting.partition("=")
        t_max = [] if name == "t_max" else ["--set", "t_max=1"]
        t_max += ["--set", "time_limit=0.3"]
        c.case(
            f"sim-set-{name}-{slug(value)}",
            "simulate-extreme",
            f"simulate with {setting} (extreme, in range): reached or not, never an avoidable "
            "collision",
            ["simulate", "sim/base.json", "--set", setting, *t_max],
            OK,
            [],
            max_seconds=5,
        )
    for spec in mrrt.sim_param_specs():
        for kind, value in _bad_values(spec):
            c.case(
                f"sim-set-bad-{spec['name']}-{kind}",
                "simulate-param",
                f"simulate --set {spec['name']}={value}",
                ["simulate", "sim/base.json", "--set", f"{spec['name']}={value}"],
                2,
                [spec["name"]],
            )
    c.case(
        "sim-set-unknown",
        "simulate-param",
        "an unknown simulator parameter",
        ["simulate", "sim/base.json", "--set", "warp=9"],
        2,
        ["warp"],
    )
    c.case(
        "sim-set-planner-param",
        "simulate-param",
        "a planner parameter out of range in simulate",
        ["simulate", "sim/base.json", "--set", "step=-1"],
        2,
        ["step"],
    )


# --- sensor-network missions -----------------------------------------------------------------

WSN: dict[str, Any] = {
    "format": "mrrt-scenario/1",
    "name": "hostile field",
    "bounds": [0, 0, 30, 20],
    "robot": {"radius": 0.2, "speed": 1.0},
    "obstacles": [{"type": "circle", "center": [15, 10], "radius": 2.0}],
    "static_nodes": {
        "radius": 0.1,
        "sensing_radius": 4.0,
        "positions": [[x, y] for x in (4, 11, 19, 26) for y in (4, 10, 16)],
    },
    "mobile_nodes": {"radius": 0.2, "positions": [[2, 2], [28, 18]]},
    "failures": {"nodes": [0, 7]},
}


def gen_wsn(c: Corpus) -> None:
    def wsn(
        name: str, probe: str, d: Any, code: Any, needles: list[str], extra: list[str] = ()
    ) -> None:
        rel = c.file(f"wsn/{name}.json", json_text(d))
        c.case(
            f"wsn-{name}",
            "wsn",
            probe,
            ["wsn", rel, *extra],
            code,
            [f"{name}.json", *needles] if code == 2 else needles,
            max_seconds=5,
        )

    wsn("base", "a valid mission", WSN, OK, [])
    cases: list[tuple[str, Any, Any, list[str]]] = [
        (
            "no-sensing",
            put(WSN, "static_nodes.sensing_radius", ...),
            2,
            ["static_nodes.sensing_radius"],
        ),
        ("sensing-zero", put(WSN, "static_nodes.sensing_radius", 0), 2, ["sensing_radius"]),
        ("sensing-nan", put(WSN, "static_nodes.sensing_radius", NAN), 2, ["sensing_radius"]),
        ("sensing-true", put(WSN, "static_nodes.sensing_radius", True), 2, ["sensing_radius"]),
        (
            "sensing-huge",
            put(WSN, "static_nodes.sensing_radius", 1e300),
            2,
            ["static_nodes.sensing_radius"],
        ),
        ("failure-out-of-range", put(WSN, "failures.nodes", [12]), 2, ["failures.nodes[0]"]),
        ("failure-twice", put(WSN, "failures.nodes", [1, 1]), 2, ["failures.nodes[1]"]),
        ("failure-negative", put(WSN, "failures.nodes", [-1]), 2, ["failures.nodes[0]"]),
        ("failure-fraction", put(WSN, "failures.nodes", [1.5]), 2, ["failures.nodes[0]"]),
        ("failure-true", put(WSN, "failures.nodes", [True]), 2, ["failures.nodes[0]"]),
        ("failure-huge", put(WSN, "failures.nodes", [10**30]), 2, ["failures.nodes[0]"]),
        ("failures-both", put(WSN, "failures", {"nodes": [1], "count": 1}), 2, ["failures"]),
        ("failures-neither", put(WSN, "failures", {}), 2, ["failures"]),
        (
            "failures-count-over",
            put(WSN, "failures", {"count": 13, "seed": 0}),
            2,
            ["failures.count"],
        ),
        ("failures-count-all", put(WSN, "failures", {"count": 12, "seed": 0}), OK, []),
        ("failures-count-true", put(WSN, "failures", {"count": True}), 2, ["failures.count"]),
        (
            "failures-seed-with-nodes",
            put(WSN, "failures", {"nodes": [1], "seed": 3}),
            2,
            ["failures.seed"],
        ),
        (
            "failures-seed-huge",
            put(WSN, "failures", {"count": 2, "seed": 2**64}),
            2,
            ["failures.seed"],
        ),
        ("failures-seed-largest", put(WSN, "failures", {"count": 2, "seed": 2**64 - 1}), OK, []),
        ("failures-list", put(WSN, "failures", [0, 7]), 2, ["failures"]),
        ("no-mobile", put(WSN, "mobile_nodes", ...), 2, ["mobile_nodes"]),
        ("no-failures", put(WSN, "failures", ...), OK, []),
        (
            "mobile-in-obstacle",
            put(WSN, "mobile_nodes.positions[0]", [15, 10]),
            2,
            ["mobile_nodes"],
        ),
        ("no-static", put(WSN, "static_nodes", ...), 2, ["static node"]),
        ("unknown-field", {**WSN, "budget": 3}, 2, ["budget"]),
        ("array", [WSN], 2, ["scenario"]),
    ]
    for name, d, code, needles in cases:
        wsn(name, f"mission: {name}", d, code, needles)
    # A workspace whose rasters could not be held (a 40 km field at 25 cm cells: 2e10 cells).
    huge = put(WSN, "bounds", [0, 0, 40000, 30000])
    rel = c.file("wsn/huge-workspace.json", json_text(huge))
    c.case(
        "wsn-huge-workspace",
        "wsn",
        "mission: a 40 km workspace (the setting to change is named)",
        ["wsn", rel],
        2,
        ["raster_cell", "at least"],
        max_seconds=5,
    )
    wsn(
        "huge-coarse",
        "mission: a 40 km workspace with coarse rasters",
        huge,
        2,
        ["bounds", "at most"],
        ["--set", "raster_cell=10", "--set", "candidate_spacing=100"],
    )
    for spec in mrrt.wsn_param_specs()[:8]:
        for kind, value in _bad_values(spec)[:3]:
            c.case(
                f"wsn-set-{spec['name']}-{kind}",
                "wsn-param",
                f"wsn --set {spec['name']}={value}",
                ["wsn", "wsn/base.json", "--set", f"{spec['name']}={value}"],
                2,
                [spec["name"]],
            )


# --- interrupts and other cases run as their own process -------------------------------------


def gen_processes(c: Corpus) -> None:
    c.case(
        "interrupt-plan",
        "interrupt",
        "Ctrl-C during a long search: exit 130 at once, one line, the old result kept",
        [
            "plan",
            "base/maze.json",
            "--planner",
            "rrt_star",
            "--set",
            "max_iterations=1000000000000",
            "--set",
            "time_limit=60",
            "--out",
            f"{TMP}/result.json",
        ],
        130,
        ["interrupted"],
        mode="subprocess",
        signal_after=2.5,
        max_seconds=8,
        setup=[{"write": f"{TMP}/result.json", "text": "the result of an earlier run\n"}],
        unchanged=[f"{TMP}/result.json"],
    )
    c.case(
        "interrupt-simulate",
        "interrupt",
        "Ctrl-C during a long simulation",
        [
            "simulate",
            "--map",
            "hundred",
            "--moving",
            "2",
            "--set",
            "control_hz=1000",
            "--set",
            "t_max=1100",
            "--set",
            "speed=0.001",
            "--set",
            "stuck_s=1000000",
            "--set",
            "max_log_numbers=10000000",
            "--out",
            f"{TMP}/log.json",
        ],
        130,
        ["interrupted"],
        mode="subprocess",
        signal_after=2.5,
        max_seconds=8,
    )


# --- the whole corpus ------------------------------------------------------------------------


def maze() -> dict[str, Any]:
    """A hard world for the time-limit cases: staggered walls of disks."""
    obstacles = []
    for k, x in enumerate(range(4, 40, 4)):
        gap = 2 if k % 2 else 18
        obstacles += [
            {"type": "circle", "center": [x, y], "radius": 0.75}
            for y in range(21)
            if abs(y - gap) > 1
        ]
    return {
        "format": "mrrt-scenario/1",
        "name": "hostile maze",
        "bounds": [0, 0, 40, 20],
        "robot": {"radius": 0.2},
        "obstacles": obstacles,
        "start": [1, 10],
        "goal": [39, 10],
    }


def build(root: Path) -> None:
    """Write the corpus and cases.json under ``root`` (replacing what is there)."""
    shutil.rmtree(root / "corpus", ignore_errors=True)
    (root / "corpus").mkdir(parents=True)
    c = Corpus(root)
    c.file("base/base.json", json_text(BASE))
    c.file("base/base.yaml", yaml_text(BASE))
    c.file("base/maze.json", json_text(maze(), indent=None))
    c.file("sim/base.json", json_text(SIM))
    c.case(
        "base-plan",
        "base",
        "the base scenario plans",
        ["plan", "base/base.json", "--out", f"{TMP}/result.json"],
        0,
        [],
    )
    c.case(
        "base-plan-yaml",
        "base",
        "the base scenario in YAML plans",
        ["plan", "base/base.yaml", "--out", f"{TMP}/result.json"],
        0,
        [],
    )
    c.case(
        "base-simulate",
        "base",
        "the simulation base reaches the goal",
        ["simulate", "sim/base.json"],
        0,
        [],
        max_seconds=5,
    )
    gen_leaf_mutations(c)
    gen_containers(c)
    gen_geometry(c)
    gen_duplicates(c)
    gen_file_level(c)
    gen_yaml_specials(c)
    gen_nesting(c)
    gen_strings(c)
    gen_params(c)
    gen_maps(c)
    gen_argv(c)
    gen_results(c)
    gen_outputs(c)
    gen_simulate(c)
    gen_wsn(c)
    gen_processes(c)
    text = "[\n" + ",\n".join(json.dumps(case, ensure_ascii=True) for case in c.cases) + "\n]\n"
    (root / "cases.json").write_text(text, encoding="utf-8")


if __name__ == "__main__":
    build(Path(sys.argv[1]) if len(sys.argv) > 1 else HERE)
