"""What the documented contract says a scenario file must produce, read from
docs/scenario-format.md and nothing else: the field the one line of a refusal must name, or
``None`` for a valid scenario (then ``mrrt plan`` may find a path or not, exit 0 or 1).

The checks run in the order the format's validation runs: the Python front's own checks (no
``true``/``false`` for a number, obstacles given as ``[x, y, r]`` rows), then every field's type
in the order the file gives them (a missing field after the others), then the values (format,
bounds, robot, obstacles, grid, moving obstacles, nodes, failures, start and goal inside the
bounds), then start and goal outside every obstacle and node grown by the robot radius.

Used by make_corpus.py to write the expected outcome of each generated scenario, and by the
hypothesis suite to judge a mutated one. Nothing here imports mrrt.
"""

from __future__ import annotations

import math
from typing import Any

DEFAULT_MOBILE_RADIUS = 0.2
DEFAULT_STATIC_RADIUS = 0.1
TEXT_FIELDS = frozenset({"format", "name", "type", "file", "unknown", "rows"})


class Refused(Exception):
    """The scenario is bad input; ``field`` is what the one line of stderr must name."""

    def __init__(self, field: str) -> None:
        super().__init__(field)
        self.field = field


def refusal(data: Any) -> str | None:
    """The field a refusal of ``data`` (a parsed scenario file) must name, or ``None``."""
    try:
        check(data)
    except Refused as e:
        return e.field
    return None


def check(data: Any) -> None:
    """Raise :class:`Refused` naming the first problem of ``data``."""
    if not isinstance(data, dict):
        raise Refused("scenario")
    data = _rows_as_circles(data)
    _no_booleans(data)
    s = _typed(data)
    _values(s)
    _endpoints(s)


# --- the front's own checks ------------------------------------------------------------------


def _rows_as_circles(data: dict[str, Any]) -> dict[str, Any]:
    """``obstacles`` may be a list of ``[x, y, r]`` rows (the Python API's form)."""
    obs = data.get("obstacles")
    if not isinstance(obs, list) or not obs or any(isinstance(o, dict) for o in obs):
        return data
    if not _numeric_array(obs):
        return data
    if not all(isinstance(o, list) and len(o) == 3 for o in obs):
        raise Refused("obstacles")
    out = dict(data)
    out["obstacles"] = [
        {"type": "circle", "center": [float(x), float(y)], "radius": float(r)} for x, y, r in obs
    ]
    return out


def _numeric_array(value: Any) -> bool:
    """Whether ``value`` is numbers nested as a rectangular array (numpy would read it as
    one of ints or floats)."""

    def shape(v: Any) -> tuple[int, ...] | None:
        if isinstance(v, list):
            if not v:
                return (0,)
            inner = [shape(x) for x in v]
            if any(i is None for i in inner) or len(set(inner)) != 1:
                return None
            return (len(v), *inner[0])  # type: ignore[misc]
        if isinstance(v, (int, float)):
            return ()
        return None

    def has_number(v: Any) -> bool:
        if isinstance(v, list):
            return any(has_number(x) for x in v)
        return isinstance(v, (int, float)) and not isinstance(v, bool)

    def all_bool(v: Any) -> bool:
        if isinstance(v, list):
            return all(all_bool(x) for x in v)
        return isinstance(v, bool)

    return shape(value) is not None and has_number(value) and not all_bool(value)


def _no_booleans(data: dict[str, Any]) -> None:
    def walk(where: str, value: Any) -> None:
        if isinstance(value, bool):
            key = where.rsplit(".", 1)[-1].split("[", 1)[0]
            if key not in TEXT_FIELDS:
                raise Refused(where)
        elif isinstance(value, dict):
            for k, v in value.items():
                walk(f"{where}.{k}", v)
        elif isinstance(value, list):
            for i, v in enumerate(value):
                walk(f"{where}[{i}]", v)

    for k, v in data.items():
        walk(str(k), v)


# --- types -----------------------------------------------------------------------------------


def _num(v: Any, field: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise Refused(field)
    try:
        return float(v)
    except OverflowError:
        raise Refused(field) from None


def _opt_num(v: Any, field: str) -> float | None:
    return None if v is None else _num(v, field)


def _uint(v: Any, field: str) -> int:
    if isinstance(v, bool) or not isinstance(v, int) or not 0 <= v < 2**64:
        raise Refused(field)
    return v


def _point(v: Any, field: str) -> tuple[float, float]:
    if not isinstance(v, list) or len(v) != 2:
        raise Refused(field)
    return (_num(v[0], f"{field}[0]"), _num(v[1], f"{field}[1]"))


def _end(v: Any, field: str) -> tuple[tuple[float, float], float | None]:
    """A start or goal: a point ``[x, y]`` or a pose ``[x, y, yaw]``."""
    if isinstance(v, list) and len(v) == 3:
        return _point(v[:2], field), _num(v[2], f"{field}[2]")
    return _point(v, field), None


def _str(v: Any, field: str) -> str:
    if not isinstance(v, str):
        raise Refused(field)
    return v


def _obj(v: Any, field: str, allowed: tuple[str, ...]) -> list[tuple[str, Any]]:
    """The entries of an object, in the file's order; an unknown key is refused where it
    comes."""
    if not isinstance(v, dict):
        raise Refused(field)
    out = []
    for k, x in v.items():
        if k not in allowed:
            raise Refused(str(k))
        out.append((k, x))
    return out


def _typed(data: dict[str, Any]) -> dict[str, Any]:
    """The scenario with every field checked for its type, in the file's order."""
    s: dict[str, Any] = {}
    for key, v in data.items():
        if key == "format":
            s[key] = _str(v, "format")
        elif key == "name":
            s[key] = None if v is None else _str(v, "name")
        elif key == "bounds":
            if not isinstance(v, list) or len(v) != 4:
                raise Refused("bounds")
            s[key] = [_num(x, f"bounds[{i}]") for i, x in enumerate(v)]
        elif key == "robot":
            s[key] = None if v is None else _robot(v)
        elif key == "obstacles":
            if not isinstance(v, list):
                raise Refused("obstacles")
            s[key] = [_obstacle(o, i) for i, o in enumerate(v)]
        elif key in ("static_nodes", "mobile_nodes"):
            s[key] = None if v is None else _nodes(v, key)
        elif key in ("start", "goal"):
            s[key], s[f"{key}_yaw"] = _end(v, key)
        elif key == "failures":
            s[key] = None if v is None else _failures(v)
        elif key == "moving_obstacles":
            if not isinstance(v, list):
                raise Refused("moving_obstacles")
            s[key] = [_moving(m, i) for i, m in enumerate(v)]
        elif key == "grid":
            s[key] = None if v is None else _grid(v)
        else:
            raise Refused(str(key))
    for key in ("format", "bounds", "start", "goal"):
        if key not in s:
            raise Refused(key)
    return s


def _robot(v: Any) -> dict[str, Any]:
    keys = ("radius", "speed", "max_angular_speed", "min_turn_radius")
    out: dict[str, Any] = {"radius": DEFAULT_MOBILE_RADIUS}
    for k, x in _obj(v, "robot", keys):
        out[k] = _num(x, f"robot.{k}") if k == "radius" else _opt_num(x, f"robot.{k}")
    return out


def _obstacle(v: Any, i: int) -> dict[str, Any]:
    where = f"obstacles[{i}]"
    if not isinstance(v, dict):
        raise Refused(where)
    if "type" not in v:
        raise Refused(f"{where}.type")
    if v["type"] != "circle":
        raise Refused(f"{where}.type")
    out: dict[str, Any] = {}
    for k, x in v.items():
        if k == "type":
            continue
        if k == "center":
            out[k] = _point(x, f"{where}.center")
        elif k == "radius":
            out[k] = _num(x, f"{where}.radius")
        else:
            raise Refused(str(k))
    for k in ("center", "radius"):
        if k not in out:
            raise Refused(f"{where}.{k}")
    return out


def _nodes(v: Any, name: str) -> dict[str, Any]:
    out: dict[str, Any] = {"radius": None, "positions": [], "sensing_radius": None}
    for k, x in _obj(v, name, ("radius", "positions", "sensing_radius")):
        if k == "positions":
            if not isinstance(x, list):
                raise Refused(f"{name}.positions")
            out[k] = [_point(p, f"{name}.positions[{j}]") for j, p in enumerate(x)]
        else:
            out[k] = _opt_num(x, f"{name}.{k}")
    return out


def _failures(v: Any) -> dict[str, Any]:
    out: dict[str, Any] = {"nodes": None, "count": None, "seed": None}
    for k, x in _obj(v, "failures", ("nodes", "count", "seed")):
        if x is None:
            continue
        if k == "nodes":
            if not isinstance(x, list):
                raise Refused("failures.nodes")
            out[k] = [_uint(n, f"failures.nodes[{j}]") for j, n in enumerate(x)]
        else:
            out[k] = _uint(x, f"failures.{k}")
    return out


def _moving(v: Any, i: int) -> dict[str, Any]:
    where = f"moving_obstacles[{i}]"
    out: dict[str, Any] = {"center": None, "velocity": None, "waypoints": None, "speed": None}
    for k, x in _obj(v, where, ("radius", "center", "velocity", "waypoints", "speed")):
        if k == "radius":
            out[k] = _num(x, f"{where}.radius")
        elif k in ("center", "velocity"):
            out[k] = None if x is None else _point(x, f"{where}.{k}")
        elif k == "waypoints":
            if x is None:
                continue
            if not isinstance(x, list):
                raise Refused(f"{where}.waypoints")
            out[k] = [_point(p, f"{where}.waypoints[{j}]") for j, p in enumerate(x)]
        else:
            out[k] = _opt_num(x, f"{where}.speed")
    if "radius" not in out:
        raise Refused(f"{where}.radius")
    return out


def _grid(v: Any) -> dict[str, Any]:
    keys = ("file", "rows", "resolution", "origin", "unknown")
    out: dict[str, Any] = dict.fromkeys(keys)
    for k, x in _obj(v, "grid", keys):
        if x is None:
            continue
        if k == "file":
            out[k] = _str(x, "grid.file")
        elif k == "rows":
            if not isinstance(x, list):
                raise Refused("grid.rows")
            out[k] = [_str(r, f"grid.rows[{j}]") for j, r in enumerate(x)]
        elif k == "resolution":
            out[k] = _num(x, "grid.resolution")
        elif k == "origin":
            out[k] = _point(x, "grid.origin")
        elif x not in ("blocked", "free"):
            raise Refused("grid.unknown")
        else:
            out[k] = x
    return out


# --- values ----------------------------------------------------------------------------------


# The scenario format's range: every coordinate, size, speed and turning radius within
# +/-1e6, the bounds at least 1e-3 across, a turning radius of at least 1e-6.
MAX_MAGNITUDE, MIN_EXTENT, MIN_TURN_RADIUS = 1e6, 1e-3, 1e-6


def _finite(v: float, field: str) -> None:
    if not (math.isfinite(v) and abs(v) <= MAX_MAGNITUDE):
        raise Refused(field)


def _turn_radius(r: float, field: str) -> None:
    if not MIN_TURN_RADIUS <= r <= MAX_MAGNITUDE:
        raise Refused(field)


def _positive(v: float, field: str) -> None:
    _finite(v, field)
    if not v > 0:
        raise Refused(field)


def _finite_point(p: tuple[float, float], field: str) -> None:
    _finite(p[0], f"{field}[0]")
    _finite(p[1], f"{field}[1]")


def _shrunk(box: list[float], m: float) -> tuple[float, float, float, float]:
    return (box[0] + m, box[1] + m, box[2] - m, box[3] - m)


def _inside(box: tuple[float, float, float, float], p: tuple[float, float]) -> bool:
    return box[0] <= p[0] <= box[2] and box[1] <= p[1] <= box[3]


def _values(s: dict[str, Any]) -> None:
    if s["format"] != "mrrt-scenario/1":
        raise Refused("format")
    b = s["bounds"]
    for i, v in enumerate(b):
        _finite(v, f"bounds[{i}]")
    if b[2] <= b[0] or b[3] <= b[1] or b[2] - b[0] < MIN_EXTENT or b[3] - b[1] < MIN_EXTENT:
        raise Refused("bounds")
    robot = s.get("robot")
    if robot is not None:
        _finite(robot["radius"], "robot.radius")
        if robot["radius"] < 0:
            raise Refused("robot.radius")
        for k in ("speed", "max_angular_speed"):
            if robot.get(k) is not None:
                _positive(robot[k], f"robot.{k}")
        if robot.get("min_turn_radius") is not None:
            _positive(robot["min_turn_radius"], "robot.min_turn_radius")
            _turn_radius(robot["min_turn_radius"], "robot.min_turn_radius")
            if robot.get("max_angular_speed") is not None:
                raise Refused("robot.min_turn_radius")
        if robot.get("max_angular_speed") is not None and robot.get("speed") is None:
            raise Refused("robot.speed")
        if robot.get("max_angular_speed") is not None:
            _turn_radius(robot["speed"] / robot["max_angular_speed"], "robot.max_angular_speed")
    for i, o in enumerate(s.get("obstacles", [])):
        _finite_point(o["center"], f"obstacles[{i}].center")
        _positive(o["radius"], f"obstacles[{i}].radius")
    if s.get("grid") is not None:
        _grid_values(s["grid"])
    for i, m in enumerate(s.get("moving_obstacles", [])):
        _moving_values(m, f"moving_obstacles[{i}]", b)
    for name in ("static_nodes", "mobile_nodes"):
        n = s.get(name)
        if n is None:
            continue
        if n["radius"] is not None:
            _positive(n["radius"], f"{name}.radius")
        if n["sensing_radius"] is not None:
            _positive(n["sensing_radius"], f"{name}.sensing_radius")
        for j, p in enumerate(n["positions"]):
            _finite_point(p, f"{name}.positions[{j}]")
    if s.get("failures") is not None:
        static = s.get("static_nodes")
        _failure_values(s["failures"], len(static["positions"]) if static else 0)
    rr = _robot_radius(s)
    free = _shrunk(b, rr)
    if free[2] - free[0] < 0 or free[3] - free[1] < 0:
        raise Refused("robot.radius")
    for name in ("start", "goal"):
        if s.get(f"{name}_yaw") is not None:
            _finite(s[f"{name}_yaw"], f"{name}[2]")
    for name in ("start", "goal"):
        _finite_point(s[name], name)
        if not _inside(free, s[name]):
            raise Refused(name)


def _grid_values(g: dict[str, Any]) -> None:
    if (g["file"] is None) == (g["rows"] is None):
        raise Refused("grid")
    if g["file"] is not None:
        if not g["file"]:
            raise Refused("grid.file")
        if g["resolution"] is not None or g["origin"] is not None:
            raise Refused("grid")
        return
    rows = g["rows"]
    w = len(rows[0]) if rows else 0
    if w == 0:
        raise Refused("grid.rows")
    for i, r in enumerate(rows):
        if len(r) != w or any(c not in "#." for c in r):
            raise Refused(f"grid.rows[{i}]")
    if g["resolution"] is not None:
        _positive(g["resolution"], "grid.resolution")
    if g["origin"] is not None:
        _finite_point(g["origin"], "grid.origin")


def _moving_values(m: dict[str, Any], where: str, b: list[float]) -> None:
    r = m["radius"]
    _positive(r, f"{where}.radius")
    inside = _shrunk(b, r)
    if inside[2] - inside[0] < 0 or inside[3] - inside[1] < 0:
        raise Refused(f"{where}.radius")

    def check_inside(name: str, p: tuple[float, float]) -> None:
        _finite_point(p, name)
        if not _inside(inside, p):
            raise Refused(name)

    kinds = tuple(m[k] is not None for k in ("center", "velocity", "waypoints", "speed"))
    if kinds == (True, True, False, False):
        check_inside(f"{where}.center", m["center"])
        _finite_point(m["velocity"], f"{where}.velocity")
    elif kinds == (False, False, True, True):
        _positive(m["speed"], f"{where}.speed")
        w = m["waypoints"]
        if len(w) < 2:
            raise Refused(f"{where}.waypoints")
        for k, p in enumerate(w):
            check_inside(f"{where}.waypoints[{k}]", p)
        if all(p == w[0] for p in w):
            raise Refused(f"{where}.waypoints")
    else:
        raise Refused(where)


def _failure_values(f: dict[str, Any], n_static: int) -> None:
    if (f["nodes"] is None) == (f["count"] is None):
        raise Refused("failures")
    if f["nodes"] is not None:
        if f["seed"] is not None:
            raise Refused("failures.seed")
        for k, i in enumerate(f["nodes"]):
            if i >= n_static or i in f["nodes"][:k]:
                raise Refused(f"failures.nodes[{k}]")
    elif f["count"] > n_static:
        raise Refused("failures.count")


def _robot_radius(s: dict[str, Any]) -> float:
    robot = s.get("robot")
    return DEFAULT_MOBILE_RADIUS if robot is None else robot["radius"]


def _endpoints(s: dict[str, Any]) -> None:
    """Start and goal outside every obstacle and node grown by the robot radius (touching is
    allowed)."""
    rr = _robot_radius(s)
    disks = [(o["center"], o["radius"] + rr) for o in s.get("obstacles", [])]
    for name, default in (
        ("static_nodes", DEFAULT_STATIC_RADIUS),
        ("mobile_nodes", DEFAULT_MOBILE_RADIUS),
    ):
        n = s.get(name)
        if n is not None:
            r = default if n["radius"] is None else n["radius"]
            disks += [(p, r + rr) for p in n["positions"]]
    for name in ("start", "goal"):
        px, py = s[name]
        for (cx, cy), r in disks:
            dx, dy = px - cx, py - cy
            if dx * dx + dy * dy < r * r:
                raise Refused(name)


def simulate_refusal(data: Any) -> str | None:
    """As :func:`refusal`, plus what ``mrrt simulate`` refuses: a moving obstacle that
    overlaps the robot at the start at t = 0."""
    field = refusal(data)
    if field is not None:
        return field
    s = _typed(_rows_as_circles(data))
    rr = _robot_radius(s)
    sx, sy = s["start"]
    for j, m in enumerate(s.get("moving_obstacles", [])):
        cx, cy = m["center"] if m["center"] is not None else m["waypoints"][0]
        if math.hypot(sx - cx, sy - cy) - m["radius"] - rr < 0:
            return f"moving_obstacles[{j}]"
    return None
