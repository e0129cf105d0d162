"""mrrt: M-RRT path planning for mobile robots and mobile sensor nodes.

The planner of Tang, Ma and Xue (2024): a search corridor sized from obstacle coverage
density, RRT restricted to it and widened on failure, greedy node deletion, and
quadratic-Bézier smoothing with a guaranteed turning radius. The algorithm is the Rust crate
``mrrt-core``; this package is its Python front.

>>> import mrrt
>>> result = mrrt.plan(mrrt.Scenario.paper_default(seed=0), planner="mrrt", seed=0)
>>> result.status
'exact'
"""

from . import _deadline  # noqa: F401  (first: it notes when the process started)
from ._core import __version__
from .api import (
    RESULT_FORMAT,
    SCENARIO_FORMAT,
    ParameterError,
    Piece,
    Result,
    Scenario,
    ScenarioError,
    Smoothed,
    assign,
    coverage,
    param_specs,
    plan,
    planner_names,
    prune,
    smooth,
    tighten,
    wsn_param_specs,
)
from .sim import (
    SIM_FORMAT,
    SimCheck,
    SimLog,
    dynamic_scenario,
    sim_param_specs,
    simulate,
)
from .wsn import WsnReport, wsn_mission

__all__ = [
    "RESULT_FORMAT",
    "SCENARIO_FORMAT",
    "SIM_FORMAT",
    "ParameterError",
    "Piece",
    "Result",
    "Scenario",
    "ScenarioError",
    "SimCheck",
    "SimLog",
    "Smoothed",
    "WsnReport",
    "__version__",
    "assign",
    "coverage",
    "dynamic_scenario",
    "param_specs",
    "plan",
    "planner_names",
    "prune",
    "sim_param_specs",
    "simulate",
    "smooth",
    "tighten",
    "wsn_mission",
    "wsn_param_specs",
]
