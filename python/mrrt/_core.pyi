"""Type stubs of the Rust extension module ``mrrt._core`` (crates/mrrt-py).

Values cross as plain Python objects shaped like the JSON files: a scenario is the dict of a
``mrrt-scenario/1`` file, points are ``[x, y]`` lists, a result is the ``mrrt-result/1``
record (``None`` where the file has ``null``).
"""

from collections.abc import Mapping, Sequence
from typing import Any

__version__: str

class ScenarioError(ValueError):
    """A scenario is invalid; the message reads ``field: what is wrong and what is allowed``."""

class ParameterError(ValueError):
    """A planner name, parameter, seed or path is invalid; the message names it."""

_Point = Sequence[float]

def planner_names() -> list[str]: ...
def param_specs(planner: str) -> list[dict[str, Any]]: ...
def paper_scenario(seed: int, map: str | None = None) -> dict[str, Any]:
    """A built-in scenario drawn with ``seed``: ``low_density`` (default), ``hundred``,
    ``series1`` .. ``series5``, the hard families ``walls``, ``dense200``, ``dense400``,
    ``trap``, ``wsn`` (the mission of ``mrrt wsn``), or ``scaled<N>`` (the ``hundred`` map's
    density with N obstacles)."""

def validate_scenario(scenario: Mapping[str, Any]) -> dict[str, Any]: ...
def world_info(scenario: Mapping[str, Any]) -> dict[str, Any]: ...
def plan(
    scenario: Mapping[str, Any],
    planner: str,
    seed: int,
    params: Mapping[str, Any] | None = None,
) -> dict[str, Any]: ...
def prune(scenario: Mapping[str, Any], path: Sequence[_Point]) -> list[list[float]]: ...
def tighten(scenario: Mapping[str, Any], path: Sequence[_Point]) -> list[list[float]]: ...
def smooth(
    scenario: Mapping[str, Any],
    path: Sequence[_Point],
    params: Mapping[str, Any] | None = None,
) -> dict[str, Any]: ...

class World:
    """A scenario built for planning (inflated, indexed) and kept in the core; immutable and
    safe to plan in from several threads."""

    def __init__(self, scenario: Mapping[str, Any]) -> None: ...
    def prepare(self, planner: str, params: Mapping[str, Any] | None = None) -> None:
        """Build what a plan with these parameters would build on its first call."""
    def plan(self, planner: str, seed: int, params: Mapping[str, Any] | None = None) -> Plan: ...

class Plan:
    """A finished plan held by the core."""

    def summary(self) -> dict[str, Any]:
        """The result record without ``raw_path``, ``tree``, ``areas``, ``params`` and
        ``corners``."""
    def record(self) -> dict[str, Any]:
        """The whole ``mrrt-result/1`` record."""

# Sensor-network missions (mrrt wsn).
def wsn(scenario: Mapping[str, Any], params: Mapping[str, Any] | None = None) -> str:
    """Run a mission; the ``mrrt-wsn/1`` report as JSON text."""

def coverage(discs: Sequence[Sequence[float]], bounds: Sequence[float]) -> float:
    """Fraction of ``bounds`` covered by the union of ``[x, y, r]`` discs (exact)."""

def assign(cost: Sequence[Sequence[float | None]]) -> list[int | None]:
    """Minimum-cost assignment of rows to distinct columns (``None``/``inf``: infeasible)."""

def wsn_param_specs() -> list[dict[str, Any]]: ...

# --- Moving obstacles and the closed-loop simulation (issue 4) ---
def simulate(
    scenario: Mapping[str, Any],
    planner: str,
    seed: int,
    params: Mapping[str, Any] | None = None,
) -> str:
    """The ``mrrt-sim/1`` log as JSON text; ``params`` mixes simulation parameters
    (``sim_param_specs``) and planner parameters."""

def sim_param_specs() -> list[dict[str, Any]]: ...
def dynamic_scenario(map: str, n_moving: int, max_speed: float, seed: int) -> dict[str, Any]:
    """A built-in map plus ``n_moving`` moving obstacles (speed up to ``max_speed`` m/s)."""
