"""The ``mrrt`` command line (docs/cli.md).

Exit status: 0 when a path was found, 1 when none was, 2 on bad input (one line on stderr
naming the field and what is allowed), 3 on an internal error (a bug).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import sys
import textwrap
import threading
from collections.abc import Sequence
from typing import Any, NoReturn

import numpy as np

from . import __version__, _convert, cli_simulate
from . import io as _io
from ._deadline import (
    WallTimeExceeded,
    count_from_process_start,
    limit_wall_time,
    wall_time_exceeded,
    wall_time_passed,
)
from ._text import count, runs, short
from .api import (
    ParameterError,
    Result,
    Scenario,
    ScenarioError,
    param_specs,
    plan,
    planner_names,
    wsn_param_specs,
)
from .sim import sim_param_specs

EXIT_FOUND, EXIT_NOT_FOUND, EXIT_BAD_INPUT, EXIT_BUG = 0, 1, 2, 3
#: Interrupted (Ctrl-C): 128 + SIGINT, as shells report it.
EXIT_INTERRUPTED = 130


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line on stderr and exit status 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _parser() -> _Parser:
    p = _Parser(
        prog="mrrt",
        description="M-RRT path planning for mobile robots and mobile sensor nodes "
        "(Tang, Ma, Xue 2024).",
        epilog="Exit status: 0 path found, 1 no path, 2 bad input, 3 internal error.",
    )
    p.add_argument("--version", action="version", version=f"mrrt {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True

    _add_plan(sub)
    _add_show(sub)
    _add_params(sub)
    _add_bench(sub)
    _add_reproduce(sub)
    _add_wsn(sub)
    # mrrt simulate (docs/simulate.md): its arguments and its run live in cli_simulate.py.
    cli_simulate.add(sub, seed=_seed, assignment=_assignment, dpi=_dpi)
    return p


def _add_quiet(parser: argparse.ArgumentParser) -> None:
    """``-q/--quiet``, which every command takes: nothing on stdout, no progress on stderr;
    errors are still one line on stderr, and the exit status tells."""
    parser.add_argument(
        "-q", "--quiet", action="store_true", help="print nothing; the exit status tells"
    )


def _add_plan(sub: Any) -> None:
    """``mrrt plan``: plan a path and print a summary."""
    pl = sub.add_parser(
        "plan",
        help="plan a path and print a summary",
        description="Plan from the scenario's start to its goal and print a summary. Without "
        "SCENARIO, plan on a built-in world of the paper's section 4: by default its "
        "low-density map drawn with seed 0 (Scenario.paper_default(seed=0)).",
    )
    pl.add_argument(
        "scenario",
        nargs="?",
        metavar="SCENARIO",
        help="scenario file (.json, .yaml, .yml), or a map file: a Nav2 map_server YAML, a "
        "MovingAI .map, or polygons in GeoJSON (.geojson) or WKT (.wkt) (then --start and "
        "--goal are needed)",
    )
    _add_endpoints(pl)
    pl.add_argument(
        "--planner",
        default="mrrt",
        metavar="NAME",
        help="planner: " + ", ".join(planner_names()) + " (default: mrrt)",
    )
    pl.add_argument(
        "--seed",
        type=_seed,
        default=0,
        metavar="N",
        help="random seed, an integer >= 0 (default: 0)",
    )
    pl.add_argument(
        "--set",
        action="append",
        default=[],
        type=_assignment,
        metavar="KEY=VALUE",
        help="set a planner parameter (repeatable); 'mrrt params' lists them",
    )
    pl.add_argument(
        "--map",
        metavar="NAME",
        help="without SCENARIO: the paper world to plan on, low_density (default; Figs 15-16), "
        "hundred (Figs 17-18) or series1 .. series5 (Figs 19-20)",
    )
    pl.add_argument(
        "--world-seed",
        type=_seed,
        metavar="N",
        help="without SCENARIO: the seed the paper world is drawn with (default: 0)",
    )
    pl.add_argument("--out", metavar="RESULT.json", help="write the result file here")
    pl.add_argument("--plot", metavar="FIG.png", help="draw the scenario and the result here")
    pl.add_argument("--dpi", type=_dpi, default=110, help="resolution of --plot (default: 110)")
    pl.add_argument("--save-scenario", metavar="FILE", help="write the scenario planned on here")
    pl.add_argument(
        "--poses-out",
        metavar="F.csv",
        help="write poses along the path here: x, y, yaw, curvature, s (docs/cli.md)",
    )
    pl.add_argument(
        "--nav-path",
        metavar="F.json",
        help="write the path as a ROS 2 nav_msgs/Path's fields (JSON) here, frame 'map'",
    )
    pl.add_argument(
        "--pose-step",
        type=_positive_float,
        default=0.05,
        metavar="S",
        help="with --poses-out/--nav-path: metres of arc between poses (default 0.05)",
    )
    _add_quiet(pl)
    pl.set_defaults(run=_plan)


def _add_show(sub: Any) -> None:
    """``mrrt show``: draw a scenario, and a result over it."""
    sh = sub.add_parser(
        "show",
        help="draw a scenario, and a result over it",
        description="Draw SCENARIO, and RESULT (a file from 'mrrt plan --out') over it: in a "
        "window when there is a display, else (or with -o) to a picture file. Without -o and "
        "without a display the picture is SCENARIO's name with .png in the current folder "
        "(world.png; world-1.png, world-2.png, ... when that exists: nothing is replaced).",
    )
    sh.add_argument("scenario", metavar="SCENARIO", help="scenario file (.json, .yaml, .yml)")
    sh.add_argument("result", nargs="?", metavar="RESULT", help="result file (.json)")
    sh.add_argument(
        "-o",
        "--output",
        metavar="FIG.png",
        help="picture to write (.png, .svg, .pdf), replacing a file of that name",
    )
    sh.add_argument("--dpi", type=_dpi, default=110, help="resolution (default: 110)")
    _add_quiet(sh)
    sh.set_defaults(run=_show)


def _add_params(sub: Any) -> None:
    """``mrrt params``: list the planners' parameters."""
    pa = sub.add_parser(
        "params",
        help="list the planners' parameters",
        description="List every declared parameter of PLANNER (default: all planners) with its "
        "default, range, unit and meaning.",
    )
    pa.add_argument(
        "planner",
        nargs="?",
        metavar="PLANNER",
        help="one of: "
        + ", ".join(planner_names())
        + "; or wsn (the mission's), simulate (the simulator's)",
    )
    pa.add_argument(
        "--names",
        action="store_true",
        help="list only the names: the planners, then wsn and simulate",
    )
    _add_quiet(pa)
    pa.set_defaults(run=_params)


def _add_bench(sub: Any) -> None:
    """``mrrt bench``: the benchmark, its report, the closed-loop runs."""
    be = sub.add_parser(
        "bench",
        help="benchmark planners on the paper's maps and the hard families",
        description="Run planners x maps x seeds with a time limit per run and write, in DIR: "
        "runs.csv, summary.md, times.png and length_ratio.png, OMPL benchmark logs "
        "(ompl_logs/) and benchmark.db (OMPL's schema; open it in Planner Arena). Every path "
        "is checked for collisions independently; a collision of ours (or of OMPL with exact "
        "motion checks) exits with status 3; OMPL's discrete motion checks are only reported. "
        "docs/benchmarks.md says what is measured and how.",
    )
    be.add_argument("--out", default="out/bench", metavar="DIR", help="output folder")
    be.add_argument("--seeds", type=_run_count, metavar="N", help="seeds 0..N-1 (default 3)")
    be.add_argument(
        "--time-limit", type=float, default=2.0, metavar="S", help="seconds per run (default 2)"
    )
    be.add_argument(
        "--planners",
        type=_names,
        metavar="A,B",
        help="our planners (default: all the core has): "
        "rrt, rrt_post, mrrt_paper, mrrt_default, rrt_connect, informed_rrt_star, visibility",
    )
    be.add_argument(
        "--maps",
        type=_names,
        metavar="A,B",
        help="maps (default: series1..series5 walls dense200 dense400 trap gaps nested maze "
        "corridors walls500 scatter)",
    )
    be.add_argument(
        "--jobs", type=_positive_int, metavar="N", help="parallel runs (default: cores)"
    )
    be.add_argument("--scheduler", metavar="ADDRESS", help="run on this Dask scheduler")
    be.add_argument(
        "--ompl",
        default="native,python",
        type=_ompl_backends,
        metavar="native,python|none",
        help="OMPL anchors to run when installed (default: native,python)",
    )
    be.add_argument(
        "--full",
        action="store_true",
        help="the full run: 20 seeds (unless --seeds) and OMPL's RRTstar / InformedRRTstar "
        "refining until the time limit instead of stopping at their first solution",
    )
    be.add_argument(
        "--report",
        metavar="FILE.md",
        help="instead: run the documented protocol (all planners, OMPL, scale study) and "
        "write FILE.md (docs/benchmarks.md), its figures beside it",
    )
    be.add_argument(
        "--dynamic",
        action="store_true",
        help="instead: closed-loop runs among moving obstacles, M-RRT against RRT replanning "
        "(docs/dynamic.md); with --report FILE.md, write that document",
    )
    from .bench.grids import REPS as GRID_REPS

    be.add_argument(
        "--reps",
        type=_run_count,
        metavar="N",
        help="with --dynamic: runs per map (100); with --grids: runs of each query by each "
        f"planner, timed by their median ({GRID_REPS})",
    )
    be.add_argument(
        "--grids",
        nargs="*",
        metavar="MAP",
        help="instead: real maps (docs/maps.md): M-RRT and RRT-Connect against the exact "
        "shortest path and pyastar2d on these map files (default: every map under "
        "examples/maps); with --report FILE.md, write the table there",
    )
    be.add_argument(
        "--queries",
        type=_run_count,
        default=10,
        metavar="N",
        help="with --grids: far-apart queries drawn per map (default 10)",
    )
    be.add_argument(
        "--scen",
        action="append",
        default=[],
        metavar="FILE.scen",
        help="with --grids: also run the queries of this MovingAI scenario file (repeatable)",
    )
    be.add_argument(
        "--poses",
        action="store_true",
        help="instead: random start and goal headings on the built-in maps (--maps; none: "
        "no built-in map) and the real maps (--real-maps), M-RRT against Dubins baselines "
        "(ours, OMPL), every path of ours judged independently, and the preferred clearance "
        "on the paper maps (default 5 seeds); writes poses.json, summary.md and plots in DIR",
    )
    be.add_argument(
        "--real-maps",
        type=_names,
        metavar="A,B",
        help="with --poses: the real maps by file name (default: every map under "
        "examples/maps; none: no real map)",
    )
    _add_wall_time(be, 3600)
    _add_quiet(be)
    be.set_defaults(run=_bench)


def _add_wall_time(p: Any, default: float) -> None:
    """``--wall-time``: the whole command's wall-clock limit."""
    p.add_argument(
        "--wall-time",
        type=_positive_float,
        default=default,
        metavar="S",
        help=f"stop the whole command after S seconds, writing nothing more (default {default:g})",
    )


def _add_reproduce(sub: Any) -> None:
    """``mrrt reproduce``: the paper's Figs 15-20 and their table."""
    rp = sub.add_parser(
        "reproduce",
        help="regenerate the paper's Figs 15-20 and their table",
        description="Regenerate the paper's Figs 15-18 (paths of M-RRT and RRT), 19 (plan "
        "time) and 20 (path length), every run with medians and quartiles, and a table "
        "(table.md, table.csv) in DIR (docs/reproduce.md). --reps 100 is the paper's protocol.",
    )
    rp.add_argument("--out", default="out/reproduce", metavar="DIR", help="output folder")
    rp.add_argument(
        "--reps", type=_run_count, default=10, metavar="N", help="runs per map (default 10)"
    )
    rp.add_argument(
        "--jobs", type=_positive_int, metavar="N", help="parallel runs (default: cores)"
    )
    _add_wall_time(rp, 7200)
    _add_quiet(rp)
    rp.set_defaults(run=_reproduce)


def _seed(text: str) -> int:
    try:
        value = int(text, 10)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer >= 0, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be an integer >= 0, got {text!r}")
    return value


def _positive_int(text: str) -> int:
    value = _seed(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be an integer >= 1, got {text!r}")
    return value


#: Most seeds, repetitions or queries a benchmark takes: its list of runs is made up front,
#: and ten thousand per map and planner keep it near 150 MB.
MAX_RUN_COUNT = 10_000


def _run_count(text: str) -> int:
    value = _positive_int(text)
    if value > MAX_RUN_COUNT:
        raise argparse.ArgumentTypeError(
            f"must be at most {MAX_RUN_COUNT:,} (runs per map and planner), got {text!r}"
        )
    return value


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number > 0, got {text!r}") from None
    if not (value > 0 and math.isfinite(value)):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text!r}")
    return value


def _names(text: str) -> list[str]:
    names = [t.strip() for t in text.split(",") if t.strip()]
    if not names:
        raise argparse.ArgumentTypeError(f"expected comma-separated names, got {text!r}")
    return names


def _ompl_backends(text: str) -> list[str]:
    names = _names(text)
    if names == ["none"]:
        return []
    bad = [n for n in names if n not in ("native", "python")]
    if bad:
        raise argparse.ArgumentTypeError(f"expected native, python or none, got {bad[0]!r}")
    return names


def _dpi(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not 10 <= value <= 1000:
        raise argparse.ArgumentTypeError(f"must be a number in [10, 1000], got {text!r}")
    return value


def _assignment(text: str) -> tuple[str, str]:
    key, sep, value = text.partition("=")
    if not sep or not key.strip():
        raise argparse.ArgumentTypeError(f"expected KEY=VALUE, got {text!r}")
    return key.strip(), value.strip()


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line with ``argv`` (default: ``sys.argv[1:]``); returns the exit status."""
    args = _parse(argv)
    if isinstance(args, int):
        return args
    try:
        return _run(args)
    except WallTimeExceeded as e:  # the in-process timer, fired as the command was ending
        return _stopped(args, str(e), EXIT_NOT_FOUND)


def _parse(argv: Sequence[str] | None) -> argparse.Namespace | int:
    """The parsed arguments, or the exit status of ``--help``, ``--version`` or a usage
    error (already printed)."""
    try:
        return _parser().parse_args(argv)
    except SystemExit as e:
        return e.code if isinstance(e.code, int) else EXIT_BAD_INPUT


def _run(args: argparse.Namespace) -> int:
    """Run the parsed command; every way it can fail becomes one line and an exit status."""
    with _END_LOCK:
        _ENDED.clear()
    try:
        return args.run(args)
    except (ScenarioError, ParameterError, _io.DocumentError) as e:
        _last_line(f"mrrt {args.command}: error: {e}")
        return EXIT_BAD_INPUT
    except RuntimeError as e:
        _last_line(f"mrrt {args.command}: {e}")
        return EXIT_BUG
    except BrokenPipeError:
        # The reader went away (`mrrt params | head`): stop quietly, as other tools do.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_FOUND
    except KeyboardInterrupt:
        return _stopped(args, "interrupted", EXIT_INTERRUPTED)
    except WallTimeExceeded as e:
        return _stopped(args, str(e), EXIT_NOT_FOUND)
    finally:
        limit_wall_time(None)


def _stopped(args: argparse.Namespace, why: str, code: int) -> int:
    """A command stopped by Ctrl-C or its wall-clock limit: its one line, and ``code``."""
    _STOPPED_EARLY.append(True)
    _last_line(f"mrrt {args.command}: {why}")
    return code


#: Set when Ctrl-C or the wall-clock limit stopped the command.
_STOPPED_EARLY: list[bool] = []
#: Set once the command's closing line (its error, or why it stopped) is written.
_ENDED: list[bool] = []
_END_LOCK = threading.Lock()


def _last_line(line: str) -> None:
    """Write the command's one closing line on stderr, unless one was written already (by
    the command's thread or by :func:`console`'s watch, whichever came first)."""
    with _END_LOCK:
        if not _ENDED:
            _ENDED.append(True)
            print(line, file=sys.stderr)


def console() -> NoReturn:
    """The ``mrrt`` command. The command runs on a thread of its own while the main thread
    watches it: Ctrl-C (SIGINT) and the ``--wall-time`` limit end the process at once, with
    one line, whatever the command is doing (the core's calls under way see the same stop;
    their results are not wanted, child processes are killed and temporary files removed,
    so nothing half-written is left). ``--wall-time`` counts from the process's start,
    imports included."""
    _STOPPED_EARLY.clear()
    count_from_process_start()
    args = _parse(None)
    if isinstance(args, int):
        sys.exit(args)
    box: list[int] = []
    worker = threading.Thread(
        target=lambda: box.append(_run(args)), name=f"mrrt {args.command}", daemon=True
    )
    try:
        worker.start()
        while worker.is_alive():
            worker.join(0.01)
            if worker.is_alive() and wall_time_passed():
                worker.join(0.05)  # the command's own stop, naming what it was doing
                if worker.is_alive():
                    _last_line(f"mrrt {args.command}: {wall_time_exceeded()}")
                    _exit_now(EXIT_NOT_FOUND)
    except KeyboardInterrupt:
        _last_line(f"mrrt {args.command}: interrupted")
        _exit_now(EXIT_INTERRUPTED)
    code = box[0] if box else EXIT_BUG
    if _STOPPED_EARLY:
        _exit_now(code)
    sys.exit(code)


def _exit_now(code: int) -> NoReturn:
    """End the process with ``code`` without waiting for threads still at work."""
    from .bench import pool

    pool.kill_children()
    _io.remove_temporaries()
    with contextlib.suppress(Exception):
        sys.stdout.flush()
        sys.stderr.flush()
    os._exit(code)


class _EndAction(argparse.Action):
    """``X Y`` or ``X Y YAW``: any other count is a usage error naming the option."""

    def __call__(self, parser: Any, namespace: Any, values: Any, option: Any = None) -> None:
        if len(values) not in (2, 3):
            parser.error(f"{option}: expected X Y or X Y YAW, got {len(values)} numbers")
        setattr(namespace, self.dest, list(values))


def _add_endpoints(p: Any) -> None:
    """``--start``, ``--goal``, ``--robot-radius`` and ``--unknown``: what a map file needs,
    and overrides of any scenario's own."""
    for end in ("start", "goal"):
        p.add_argument(
            f"--{end}",
            nargs="+",
            type=float,
            action=_EndAction,
            metavar=("X", "Y [YAW]"),
            help=f"the {end}, metres, and optionally the heading there, radians (needed with a "
            f"map file; overrides a scenario's {end})",
        )
    p.add_argument(
        "--robot-radius",
        type=float,
        metavar="R",
        help="the robot's radius, metres (default 0.2; overrides a scenario's)",
    )
    p.add_argument(
        "--unknown",
        choices=["blocked", "free"],
        help="with a Nav2 map: what its unknown cells are (default: blocked)",
    )


def _is_map_file(path: str) -> bool:
    """A MovingAI ``.map``, or a YAML file that is a Nav2 map (it has ``image``)."""
    suffix = os.path.splitext(path)[1].lower()
    if suffix == ".map":
        return True
    if suffix not in (".yaml", ".yml"):
        return False
    try:
        data = _io.read_document(path)
    except _io.DocumentError:
        return False  # Scenario.load reports it
    return isinstance(data, dict) and "image" in data and "format" not in data


def _is_polygon_file(path: str) -> bool:
    """A WKT file (``.wkt``), or a GeoJSON one: ``.geojson``, or ``.json`` holding a GeoJSON
    object (its ``type`` a FeatureCollection, Feature or geometry) rather than a scenario."""
    suffix = os.path.splitext(path)[1].lower()
    if suffix in (".geojson", ".wkt"):
        return True
    if suffix != ".json":
        return False
    try:
        data = _io.read_document(path)
    except _io.DocumentError:
        return False  # Scenario.load reports it
    geojson = ("FeatureCollection", "Feature", "Polygon", "MultiPolygon", "GeometryCollection")
    return isinstance(data, dict) and "format" not in data and data.get("type") in geojson


def _scenario_with_endpoints(args: argparse.Namespace, scenario: Scenario | None) -> Scenario:
    """The scenario with ``--start``/``--goal``/``--robot-radius`` applied, or the scenario on
    the map or polygon file ``args.scenario``."""
    if scenario is None:
        missing = [f"--{e}" for e in ("start", "goal") if getattr(args, e) is None]
        if missing:
            raise ScenarioError(
                f"{args.scenario}: a map file has no start or goal: give "
                + " and ".join(f"{m} X Y" for m in missing)
            )
        if _is_polygon_file(args.scenario):
            if args.unknown is not None:
                raise ParameterError("--unknown: applies to a Nav2 map file given as SCENARIO")
            return Scenario.from_polygons(
                args.scenario,
                start=args.start,
                goal=args.goal,
                robot_radius=args.robot_radius,
            )
        return Scenario.from_map(
            args.scenario,
            start=args.start,
            goal=args.goal,
            robot_radius=args.robot_radius,
            unknown=args.unknown or "blocked",
        )
    if args.unknown is not None:
        raise ParameterError("--unknown: applies to a Nav2 map file given as SCENARIO")
    if args.start is None and args.goal is None and args.robot_radius is None:
        return scenario
    data = scenario.to_dict()
    for end in ("start", "goal"):
        if getattr(args, end) is not None:
            data[end] = list(getattr(args, end))
    if args.robot_radius is not None:
        data["robot"] = {**(data.get("robot") or {}), "radius": args.robot_radius}
    return Scenario.from_dict(data)


def _plan(args: argparse.Namespace) -> int:
    if args.scenario is None:
        world_seed = 0 if args.world_seed is None else args.world_seed
        scenario = Scenario.paper_default(seed=world_seed, map=args.map or "low_density")
        scenario = _scenario_with_endpoints(args, scenario)
    elif args.map is not None or args.world_seed is not None:
        raise ParameterError("--map/--world-seed: choose a paper world or give SCENARIO, not both")
    elif _is_map_file(args.scenario) or _is_polygon_file(args.scenario):
        scenario = _scenario_with_endpoints(args, None)
    else:
        scenario = _scenario_with_endpoints(args, Scenario.load(args.scenario))
    # Refuse unwritable outputs, and outputs that name an input, before planning, not after.
    outputs = {
        "--out": args.out,
        "--plot": args.plot,
        "--save-scenario": args.save_scenario,
        "--poses-out": args.poses_out,
        "--nav-path": args.nav_path,
    }
    grid = scenario.get("grid") or {}
    polygons = scenario.get("polygons") or {}
    _io.refuse_overwriting(
        outputs, _io.input_files(args.scenario, grid.get("file"), polygons.get("file"))
    )
    for target in outputs.values():
        if target is not None:
            _io.prepare_output(target)
    # The core parses the text of each value against its declaration.
    params = _convert.settings(args.set)
    result = plan(scenario, planner=args.planner, seed=args.seed, **params)
    table = None
    if result.ok and (args.poses_out or args.nav_path):
        from . import poses

        try:
            table = result.poses(args.pose_step)
        except ParameterError as e:
            raise ParameterError(f"--pose-step: {e}") from None
    if args.save_scenario is not None:
        scenario.save(args.save_scenario)
    if args.out is not None:
        result.save(args.out)
    if args.plot is not None:
        from . import plot

        plot.save(args.plot, scenario, result, dpi=args.dpi)
    if table is not None:
        if args.poses_out:
            poses.write_csv(args.poses_out, table)
        if args.nav_path:
            _io.write_text(args.nav_path, json.dumps(poses.nav_path(table), indent=1) + "\n")
    if not args.quiet:
        print(summary(scenario, result))
        for label, target in (
            ("result", args.out),
            ("plot", args.plot),
            ("scenario", args.save_scenario),
            ("poses", args.poses_out if result.ok else None),
            ("ros", args.nav_path if result.ok else None),
        ):
            if target is not None:
                print(f"{label + ' written':<16}{target}")
    return EXIT_FOUND if result.ok else EXIT_NOT_FOUND


def summary(scenario: Scenario, result: Result) -> str:
    """A few lines on what a plan did."""
    info = scenario.world_info()
    counts = []
    for key, label in (
        ("obstacles", "obstacle"),
        ("static_nodes", "static node"),
        ("mobile_nodes", "mobile node"),
    ):
        counts.append(count(sum(1 for d in info["disks"] if d["kind"] == key), label))
    grid = scenario.grid
    if grid is not None:
        share = grid["blocked"] / (grid["width"] * grid["height"])
        counts.insert(
            0,
            f"grid of {grid['width']} x {grid['height']} cells of {grid['resolution']:g} m "
            f"({share:.1%} blocked)",
        )
    polygons = scenario.polygons
    if polygons is not None:
        shapes = polygons["shapes"]
        holes = sum(len(rings) - 1 for rings in shapes)
        edges = sum(len(ring) for rings in shapes for ring in rings)
        counts.insert(0, f"{count(len(shapes), 'polygon')} ({holes} holes, {edges} edges)")
    t = result.timing
    st = result.stats
    lines = [
        (
            "scenario",
            f"{scenario.name or 'unnamed'}: " + ", ".join(counts) + f", rho {info['rho']:.4f}",
        ),
        ("planner", f"{result.planner} (seed {result.seed})"),
        (
            "status",
            result.status + ("" if result.ok else f"  ({result.reason or 'no path found'})"),
        ),
    ]
    yaws = [
        (e, y) for e, y in (("start", result.start_yaw), ("goal", result.goal_yaw)) if y is not None
    ]
    if yaws:
        lines.append(("headings", ", ".join(f"{e} {y:.4g} rad" for e, y in yaws)))
    if result.ok:
        lines.append(
            (
                "length",
                f"{result.length:.3f} m (raw {_polyline(result.raw_path):.3f} m, "
                f"pruned {_polyline(result.pruned_path):.3f} m)",
            )
        )
        k = result.max_curvature
        kmax = "unbounded (sharp corner)" if k == float("inf") else f"{k:.4f} 1/m"
        lines.append(
            (
                "curvature_ok",
                f"{str(result.curvature_ok).lower()} (max curvature {kmax}, "
                f"R_min {result.min_turn_radius:g} m)",
            )
        )
        if math.isfinite(result.min_clearance):
            lines.append(
                ("clearance", f"{result.min_clearance:.4f} m (smallest, to the obstacles)")
            )
    widths = runs(st.get("round_widths", []), "{:.2f}")
    rounds = f"{st.get('rounds', 0)}" + (f" (d_free {widths} m)" if widths else "")
    if st.get("guided"):
        rounds += ", then the guide's path (A* through a raster of the free space)"
    lines += [
        ("rounds", rounds),
        (
            "tree",
            f"{count(st.get('tree_nodes', 0), 'node')}, "
            f"{count(st.get('iterations', 0), 'iteration')}, "
            f"{count(st.get('collision_checks', 0), 'collision check')}",
        ),
        (
            "timing",
            f"search {_ms(t['search'])}, prune {_ms(t['prune'])}, "
            f"smooth {_ms(t['smooth'])}, total {_ms(t['total'])}",
        ),
    ]
    return "\n".join(f"{k:<16}{v}" for k, v in lines)


def _ms(seconds: float) -> str:
    return f"{seconds * 1e3:.3g} ms" if seconds < 1.0 else f"{seconds:.3f} s"


def _polyline(points: Any) -> float:
    pts = np.asarray(points, dtype=float)
    return float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1))) if len(pts) > 1 else 0.0


def _show(args: argparse.Namespace) -> int:
    scenario = Scenario.load(args.scenario)
    result = Result.load(args.result) if args.result is not None else None
    from . import plot

    if args.output is None and plot.has_display():
        plot.show(scenario, result)
        return EXIT_FOUND
    target = args.output if args.output is not None else free_name(args.scenario, ".png")
    _io.refuse_overwriting(
        {"-o": target},
        [
            *_io.input_files(args.scenario),
            *(() if args.result is None else [("the result file", args.result)]),
        ],
    )
    plot.save(target, scenario, result, dpi=args.dpi)
    if not args.quiet:
        why = "" if args.output is not None else " (no display to open a window on)"
        print(f"{'plot written':<16}{target}{why}")
    return EXIT_FOUND


def free_name(source: str, suffix: str) -> str:
    """A file name in the current folder for a picture of ``source``: its stem with
    ``suffix``, or with ``-1``, ``-2``, ... before the suffix when that file exists."""
    from pathlib import Path

    stem = Path(source).stem or "mrrt"
    name, k = f"{stem}{suffix}", 0
    while os.path.lexists(name):
        k += 1
        name = f"{stem}-{k}{suffix}"
    return name


def _bench_grids(args: argparse.Namespace) -> int:
    from .bench import grids

    maps = args.grids or grids.default_maps()
    for m in maps:
        if not os.path.exists(m):
            raise ScenarioError(f"{m}: no such map file")
    queries = [q for i, m in enumerate(maps) for q in grids.draw_queries(m, args.queries, i)]
    for scen in args.scen:
        queries += grids.read_scen(scen)
    reps = args.reps if args.reps is not None else grids.REPS
    records = grids.run(queries, time_limit=args.time_limit, reps=reps)
    text = grids.summary(records)
    if args.report is not None:
        _io.prepare_output(args.report)
        _io.write_text(args.report, grids.report(records, maps, args.queries, reps))
    if not args.quiet:
        print(text)
        if args.report is not None:
            print(f"{'report written':<16}{args.report}")
    bad = [r for r in records if not (r["mrrt_valid"] and r["rrt_connect_valid"])]
    return 3 if bad else EXIT_FOUND


def _bench_poses(args: argparse.Namespace) -> int:
    from pathlib import Path

    from .bench import poses, poses_report

    for flag, value in (("--planners", args.planners), ("--report", args.report)):
        if value is not None:
            raise ParameterError(f"{flag}: not an option of --poses (it runs a fixed set)")
    built_in = list(poses.BUILT_IN) if args.maps is None else [m for m in args.maps if m != "none"]
    for m in built_in:
        Scenario.paper_default(0, map=m)  # the core names a bad map
    names = None if args.real_maps is None else [n for n in args.real_maps if n != "none"]
    maps = poses.real_maps(names)
    missing = sorted(set(names or ()) - {os.path.basename(m) for m in maps})
    if missing:
        raise ScenarioError(f"--real-maps: {missing[0]}: no such map under examples/maps")
    _io.prepare_folder(args.out)
    rows, files, notes = poses_report.bench(
        Path(args.out),
        built_in=built_in,
        maps=maps,
        seeds=range(args.seeds or 5),
        time_limit=args.time_limit,
        ompl=args.ompl,
    )
    bad = poses_report.failed(rows)
    if not args.quiet:
        for note in notes:
            print(f"{'note':<16}{note}")
        for path in files.values():
            print(f"{'written':<16}{path}")
    for r in bad:
        print(
            f"mrrt bench: FAILED CHECK: {r['planner']} on {r['world']} seed {r['seed']}: "
            + "; ".join(r["failures"]),
            file=sys.stderr,
        )
    return EXIT_BUG if bad else EXIT_FOUND


def _bench(args: argparse.Namespace) -> int:
    from pathlib import Path

    from .bench import doc, report, runner

    limit_wall_time(args.wall_time)
    if args.dynamic:
        from .bench import dynamic

        return dynamic.cli(args)
    if args.grids is not None:
        return _bench_grids(args)
    if args.poses:
        return _bench_poses(args)
    if args.report is not None:
        doc.write_doc(Path(args.report), jobs=args.jobs, quiet=args.quiet)
        if not args.quiet:
            print(f"{'report written':<16}{args.report}")
        return EXIT_FOUND
    seeds = args.seeds or (20 if args.full else 3)
    _io.prepare_folder(args.out)
    records, files, notes = report.bench(
        Path(args.out),
        planners=args.planners or runner.default_planners(),
        maps=args.maps or list(runner.ALL_MAPS),
        seeds=range(seeds),
        time_limit=args.time_limit,
        ompl=args.ompl,
        first_solution=not args.full,
        jobs=args.jobs,
        scheduler=args.scheduler,
        progress=None if args.quiet else "bench",
    )
    if not args.quiet:
        for note in notes:
            print(f"{'note':<16}{note}")
        for path in files.values():
            print(f"{'written':<16}{path}")
    bad = runner.violations(records)
    if bad:
        for r in bad:
            print(
                f"mrrt bench: COLLISION: {r['planner']} on {r['map']} seed {r['seed']}: "
                f"{r['collision_detail']}",
                file=sys.stderr,
            )
        print(
            f"mrrt bench: {count(len(bad), 'path')} in collision (see summary.md)", file=sys.stderr
        )
        return EXIT_BUG
    return EXIT_FOUND


def _reproduce(args: argparse.Namespace) -> int:
    from pathlib import Path

    from .bench import reproduce

    _io.prepare_folder(args.out)
    limit_wall_time(args.wall_time)
    files = reproduce.reproduce(Path(args.out), reps=args.reps, jobs=args.jobs, quiet=args.quiet)
    if not args.quiet:
        for path in files:
            print(f"{'written':<16}{path}")
    return EXIT_FOUND


def _params(args: argparse.Namespace) -> int:
    if args.names:
        if args.planner is not None:
            raise ParameterError("--names: lists every name; give it or PLANNER, not both")
        if not args.quiet:
            print("\n".join([*planner_names(), "wsn", "simulate"]))
        return EXIT_FOUND
    names = [args.planner] if args.planner is not None else [*planner_names(), "simulate", "wsn"]
    blocks = []
    for name in names:
        if name == "wsn":
            specs, call = wsn_param_specs(), "mrrt.wsn_mission"
        elif name == "simulate":
            # The simulator's own parameters (mrrt simulate --set, mrrt.simulate).
            specs, call = sim_param_specs(), "mrrt.simulate"
        else:
            specs, call = param_specs(name), "mrrt.plan"
        lines = [f"{name}: set with --set NAME=VALUE, or {call}(..., NAME=VALUE)"]
        for s in specs:
            lines.append("  " + _spec_head(s))
            lines += textwrap.wrap(
                s["doc"], width=96, initial_indent="      ", subsequent_indent="      "
            )
        blocks.append("\n".join(lines))
    if not args.quiet:
        print("\n\n".join(blocks))
    return EXIT_FOUND


def _spec_head(spec: dict[str, Any]) -> str:
    unit = f" {spec['unit']}" if spec.get("unit") else ""
    head = f"{spec['name']} = {json.dumps(spec['default'])}{unit}   ({spec['kind'].strip()}"
    lo, hi = spec.get("min"), spec.get("max")
    if spec["kind"] != "bool" and (lo is not None or hi is not None):
        head += f" in [{_num(lo, '-inf')}, {_num(hi, 'inf')}]"
    return head + ")"


def _num(x: float | None, missing: str) -> str:
    if x is None:
        return missing
    return f"{int(x)}" if float(x).is_integer() and abs(x) < 1e15 else f"{x:g}"


# --- mrrt wsn: sensor-network missions (docs/wsn.md) ------------------------------------------


def _add_wsn(sub: Any) -> None:
    ws = sub.add_parser(
        "wsn",
        help="send the mobile nodes to repair the coverage holes of failed sensors",
        description="Run a sensor-network mission: static nodes fail (the scenario's failures), "
        "greedy targets restore the most coverage, the Hungarian algorithm assigns the mobile "
        "nodes to them by planned M-RRT length, and time-indexed reservations let them move "
        "at once without touching. Without SCENARIO: the built-in wsn map (the paper's "
        "low-density world, 120 static nodes with an 8 m sensing radius, 5 mobile nodes, 20 "
        "failures). Prints the coverage before, after the failures and after the repair, the "
        "assignment, and each node's length, time and energy. Exit status 0 when every target "
        "was reached, 1 when some was not, 2 on bad input. docs/wsn.md says how.",
    )
    ws.add_argument(
        "scenario", nargs="?", metavar="SCENARIO", help="scenario file (.json, .yaml, .yml)"
    )
    ws.add_argument(
        "--world-seed",
        type=_seed,
        metavar="N",
        help="without SCENARIO: the seed the built-in wsn map is drawn with (default: 0)",
    )
    ws.add_argument(
        "--set",
        action="append",
        default=[],
        type=_assignment,
        metavar="KEY=VALUE",
        help="set a mission or M-RRT parameter (repeatable); 'mrrt params wsn' lists them",
    )
    ws.add_argument("--out", metavar="REPORT.json", help="write the mrrt-wsn/1 report here")
    ws.add_argument("--plot", metavar="FIG.png", help="draw the coverage and the paths here")
    ws.add_argument("--dpi", type=_dpi, default=110, help="resolution of --plot (default: 110)")
    ws.add_argument("--check", action="store_true", help="re-check the report independently")
    _add_quiet(ws)
    ws.set_defaults(run=_wsn)


def _wsn(args: argparse.Namespace) -> int:
    from .scenario import _with_map_path_from
    from .wsn import wsn_mission

    scenario: Scenario | Any
    if args.scenario is None:
        world_seed = 0 if args.world_seed is None else args.world_seed
        scenario = Scenario.paper_default(seed=world_seed, map="wsn")
    elif args.world_seed is not None:
        raise ParameterError("--world-seed: only applies to the built-in map; give it or SCENARIO")
    else:
        # A mission file, read as it is: its start and goal may be left out (docs/wsn.md);
        # a map file it names is taken from its own folder.
        scenario = _with_map_path_from(_io.read_document(args.scenario), args.scenario)
    _io.refuse_overwriting({"--out": args.out, "--plot": args.plot}, _io.input_files(args.scenario))
    for target in (args.out, args.plot):
        if target is not None:
            _io.prepare_output(target)
    try:
        report = wsn_mission(scenario, **_convert.settings(args.set))
    except ScenarioError as e:
        if args.scenario is None:
            raise
        raise ScenarioError(f"{args.scenario}: {e}") from None
    if args.out is not None:
        report.save(args.out)
    if args.plot is not None:
        from . import plot_wsn

        plot_wsn.save(args.plot, report, dpi=args.dpi)
    problems: list[str] = report.check().problems if args.check else []
    if not args.quiet:
        print(wsn_summary(report))
        if args.check:
            verdict = count(len(problems), "problem") if problems else "passed"
            print(f"{'check':<16}{verdict}")
        for label, target in (("report", args.out), ("plot", args.plot)):
            if target is not None:
                print(f"{label + ' written':<16}{target}")
    for p in problems:
        print(f"mrrt wsn: check: {p}", file=sys.stderr)
    if problems:
        return EXIT_BUG
    reached = sum(1 for n in report.nodes if n["status"] == "moved")
    return EXIT_FOUND if reached == len(report.targets) else EXIT_NOT_FOUND


def wsn_summary(report: Any) -> str:
    """A few lines on what a mission did."""
    lines = [
        ("scenario", report.scenario.get("name") or "unnamed"),
        ("failed", f"{count(len(report.failed), 'static node')}: {short(report.failed)}"),
        (
            "coverage",
            f"before {100 * report.coverage_before:.3f}%, after failure "
            f"{100 * report.coverage_after_failure:.3f}%, after repair "
            f"{100 * report.coverage_after_repair:.3f}% (of the workspace area, exact)",
        ),
        (
            "targets",
            short([f"T{j} ({x:.2f}, {y:.2f})" for j, (x, y) in enumerate(report.targets)], 6),
        ),
    ]
    for n in report.nodes:
        if n["status"] == "moved":
            text = (
                f"-> T{n['target']}: length {n['length']:.2f} m, time {n['time']:.2f} s "
                f"(wait {n['wait']:.2f} s), energy {n['energy']:.2f}, "
                f"turning {n['turning']:.2f} rad"
            )
        else:
            text = f"stays ({n['status']})"
        lines.append((f"node {n['index']}", text))
    k = report.params.get("turn_weight")
    lines += [
        (
            "total",
            f"length {report.total_length:.2f} m, energy {report.total_energy:.2f} "
            f"(e = L + {k} m/rad x turning), last arrival {report.makespan:.2f} s",
        ),
        ("timing", f"{_ms(report.timing.get('total', 0.0))}"),
    ]
    return "\n".join(f"{a:<16}{b}" for a, b in lines)


if __name__ == "__main__":  # pragma: no cover - `python -m mrrt.cli`
    sys.exit(main())
