"""Type stubs of the Rust extension module ``mrrt._core`` (crates/mrrt-py).

Values cross as plain Python objects shaped like the JSON files: a scenario is the dict of a
``mrrt-scenario/1`` file, points are ``[x, y]`` lists, a result is the ``mrrt-result/1``
record, a log the ``mrrt-sim/1`` one, a report the ``mrrt-wsn/1`` one (``None`` where the file
has ``null``, keys in the file's order).
"""

import os
from collections.abc import Mapping, Sequence
from typing import Any

__version__: str

class ScenarioError(ValueError):
    """A scenario is invalid; the message reads ``field: what is wrong and what is allowed``."""

class ParameterError(ValueError):
    """A planner name, parameter, seed or path is invalid; the message names it."""

_Point = Sequence[float]
_Params = Mapping[str, Any] | None

# --- Scenarios and built worlds
def set_deadline(seconds: float | None) -> None: ...
def _file_text(obj: Any) -> str:
    """Plain values as the compact JSON text Python's ``json.dumps`` writes (for tests)."""

def validate_scenario(scenario: Mapping[str, Any]) -> dict[str, Any]:
    """The scenario validated (start and goal free) and normalised (defaults filled in)."""

def read_map(
    path: str | os.PathLike[str], unknown: str | None = None, cells: bool = False
) -> dict[str, Any]:
    """A map file (Nav2 map_server YAML or MovingAI ``.map``) described: ``width``, ``height``,
    ``resolution``, ``origin``, ``bounds``, ``blocked``, and with ``cells`` its cells (bytes,
    1 blocked, top row first)."""

def read_polygons(path: str | os.PathLike[str]) -> dict[str, Any]:
    """A polygon file (GeoJSON or WKT) read: ``shapes`` (each polygon a list of rings, the
    shell first, each ring a list of ``(x, y)``) and ``bounds`` (the file's ``bbox``, or
    ``None``)."""

def padded_bounds(shapes: Sequence[Any], robot_radius: float) -> list[float]:
    """The polygons' bounding box grown by 5 % of its larger side plus the robot's diameter."""

def paper_scenario(seed: int, map: str | None = None) -> dict[str, Any]:
    """A built-in scenario drawn with ``seed``: ``low_density`` (default), ``hundred``,
    ``series1`` .. ``series5``, the hard families ``walls``, ``dense200``, ``dense400``,
    ``trap``, ``wsn`` (the mission of ``mrrt wsn``), or ``scaled<N>`` (the ``hundred`` map's
    density with N obstacles)."""

class World:
    """A scenario built for planning (inflated, indexed) and kept in the core; immutable and
    safe to plan in from several threads. Every method reuses the built world."""

    def __init__(self, scenario: Mapping[str, Any]) -> None: ...
    def info(self) -> dict[str, Any]:
        """``rho``, ``robot_radius``, ``min_turn_radius``, ``free_bounds`` and the inflated
        ``disks`` (``center``, ``radius``, ``kind``, ``index``)."""
    def grid(self) -> dict[str, Any] | None:
        """The occupancy grid (as :func:`read_map` with ``cells``), or ``None``."""
    def polygons(self) -> dict[str, Any] | None:
        """The polygon obstacles (``shapes`` as :func:`read_polygons`, ``radius`` of growth),
        or ``None``."""
    def prepare(self, planner: str, params: _Params = None) -> None:
        """Build what a plan with these parameters would build on its first call."""
    def plan(self, planner: str, seed: int, params: _Params = None) -> Plan: ...
    def prune(self, path: Sequence[_Point]) -> list[list[float]]: ...
    def tighten(self, path: Sequence[_Point]) -> list[list[float]]: ...
    def smooth(self, path: Sequence[_Point], params: _Params = None) -> dict[str, Any]:
        """``pieces``, ``length``, ``max_curvature``, ``min_turn_radius``, ``curvature_ok``,
        ``corners``, ``repair`` and the ``polyline`` smoothed."""

# --- Planning
def planner_names() -> list[str]: ...
def statuses() -> list[str]: ...
def param_specs(planner: str) -> list[dict[str, Any]]: ...

class Plan:
    """A finished plan held by the core: scalars and flat paths by getter, the rest by
    ``summary()`` and ``record()``."""

    def summary(self) -> dict[str, Any]:
        """The result record without ``raw_path``, ``tree``, ``areas``, ``params`` and
        ``corners``."""
    def record(self) -> dict[str, Any]:
        """The whole ``mrrt-result/1`` record."""
    def record_json(self) -> bytes:
        """The whole ``mrrt-result/1`` record as the UTF-8 text of its file."""
    @property
    def status(self) -> str: ...
    @property
    def length(self) -> float:
        """Metres; ``inf`` when there is no path."""
    @property
    def max_curvature(self) -> float:
        """1/m; ``inf`` when unbounded or no path."""
    @property
    def min_turn_radius(self) -> float: ...
    @property
    def curvature_ok(self) -> bool: ...
    @property
    def planner(self) -> str: ...
    @property
    def seed(self) -> int: ...
    @property
    def rho(self) -> float: ...
    @property
    def raw_xy(self) -> list[float]:
        """The path the post-processing started from, flat: ``[x0, y0, x1, y1, ...]``."""
    @property
    def pruned_xy(self) -> list[float]:
        """The pruned polyline, flat: ``[x0, y0, x1, y1, ...]``."""
    @property
    def pieces_flat(self) -> tuple[list[str], list[float], list[float]]:
        """The pieces' kinds, all their points flat (2, 3 and 2 points for a line, a
        quadratic Bézier and an arc's ends) and each arc's ``(cx, cy, radius, start_angle,
        end_angle)`` flat."""
    @property
    def ends_xy(self) -> list[float]:
        """``[sx, sy, gx, gy]``."""
    @property
    def timing(self) -> list[tuple[str, float]]:
        """``(phase, seconds)`` pairs: ``search``, ``prune``, ``smooth``, ``total``."""

# --- Sensor-network missions (mrrt wsn)
def wsn(scenario: Mapping[str, Any], params: _Params = None) -> tuple[dict[str, Any], list[bytes]]:
    """Run a mission; the ``mrrt-wsn/1`` report without its trajectories, and those as the
    bytes of one (n, 3) float64 array of ``[t, x, y]`` per mobile node."""

def rows_json(data: bytes, width: int) -> bytes:
    """The JSON text (UTF-8) of the rows of an (n, ``width``) float64 array's bytes."""

def coverage(discs: Sequence[Sequence[float]], bounds: Sequence[float]) -> float:
    """Fraction of ``bounds`` covered by the union of ``[x, y, r]`` discs (exact)."""

def assign(cost: Sequence[Sequence[float | None]]) -> list[int | None]:
    """Minimum-cost assignment of rows to distinct columns (``None``/``inf``: infeasible)."""

def wsn_param_specs() -> list[dict[str, Any]]: ...

# --- Dubins curves: a pose is (x, y, yaw), metres and radians; a path (word, length, lengths)
def dubins_shortest(
    start: Sequence[float], goal: Sequence[float], radius: float
) -> tuple[str, float, list[float]]:
    """The shortest Dubins path at turning radius ``radius``: its word (``"LSL"``), length
    and the lengths of its three pieces, metres."""

def dubins_paths(
    start: Sequence[float], goal: Sequence[float], radius: float
) -> list[tuple[str, float, list[float]]]:
    """Every Dubins word joining the two poses, shortest first."""

# --- Moving obstacles and the closed-loop simulation (mrrt simulate)
def simulate(
    scenario: Mapping[str, Any], planner: str, seed: int, params: _Params = None
) -> tuple[dict[str, Any], bytes, bytes, int]:
    """The ``mrrt-sim/1`` log as ``(record, samples, obstacle_positions, k)``: the record
    without its two long fields, which come as the bytes of (n, 5) and (n, k, 2) float64
    arrays; ``params`` mixes simulation parameters (``sim_param_specs``) and planner
    parameters."""

def log_arrays_json(samples: bytes, positions: bytes, k: int) -> tuple[bytes, bytes]:
    """The JSON text (UTF-8) of a log's ``samples`` and ``obstacle_positions`` from the
    bytes of their arrays."""

def sim_param_specs() -> list[dict[str, Any]]: ...
def dynamic_scenario(map: str, n_moving: int, max_speed: float, seed: int) -> dict[str, Any]:
    """A built-in map plus ``n_moving`` moving obstacles (speed up to ``max_speed`` m/s)."""
