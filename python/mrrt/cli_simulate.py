"""``mrrt simulate``: its arguments, its run and its summary (docs/simulate.md).

Kept apart from :mod:`mrrt.cli`, which adds the subcommand with :func:`add` and shares its
argument parsers (seed, KEY=VALUE, dpi) so that every subcommand reads its input the same way.

Exit status: 0 when the node reached the goal, 1 when it did not (collision, timeout, stuck,
wall_time),
2 on bad input, 3 when the independent check finds an avoidable collision in a run the core
called collision-free (a bug).
"""

from __future__ import annotations

import argparse
import inspect
import math
import sys
from collections.abc import Callable
from typing import Any

from . import _convert
from . import io as _io
from ._text import count
from .api import ParameterError, Scenario, ScenarioError
from .sim import SimCheck, SimLog, dynamic_scenario, simulate

EXIT_REACHED, EXIT_NOT_REACHED, EXIT_BAD_INPUT, EXIT_BUG = 0, 1, 2, 3

_WORLD = {k: v.default for k, v in inspect.signature(dynamic_scenario).parameters.items()}


def add(
    sub: Any,
    *,
    seed: Callable[[str], int],
    assignment: Callable[[str], tuple[str, str]],
    dpi: Callable[[str], float],
) -> None:
    """Add the ``simulate`` subcommand to the subparsers ``sub``."""
    si = sub.add_parser(
        "simulate",
        help="drive a plan among moving obstacles, replanning; animate and log it",
        description="Simulate the robot driving from start to goal under the paper's unicycle "
        "model (Eqs. 9-10), predicting the moving obstacles and replanning whenever a "
        "collision is predicted inside the horizon; then re-check the driven trajectory "
        "independently (mrrt.timecheck). Without SCENARIO, a built-in world: the paper's map "
        f"({_WORLD['map']}) with {_WORLD['n_moving']} moving obstacles at up to "
        f"{_WORLD['max_speed']:g} m/s (mrrt.dynamic_scenario). Exit status: 0 goal reached, "
        "1 not reached, 2 bad input, 3 an avoidable collision the simulator did not report.",
    )
    si.add_argument(
        "scenario", nargs="?", metavar="SCENARIO", help="scenario file (.json, .yaml, .yml)"
    )
    si.add_argument("--planner", default="mrrt", metavar="NAME", help="mrrt or rrt (default: mrrt)")
    si.add_argument("--seed", type=seed, default=0, metavar="N", help="random seed (default: 0)")
    si.add_argument(
        "--set",
        action="append",
        default=[],
        type=assignment,
        metavar="KEY=VALUE",
        help="set a simulator or planner parameter (repeatable); 'mrrt params simulate' "
        "lists the simulator's",
    )
    si.add_argument(
        "--map", metavar="NAME", help=f"without SCENARIO: the paper map ({_WORLD['map']})"
    )
    si.add_argument(
        "--moving",
        type=seed,
        metavar="N",
        help=f"without SCENARIO: number of moving obstacles ({_WORLD['n_moving']})",
    )
    si.add_argument(
        "--max-speed",
        type=float,
        metavar="V",
        help=f"without SCENARIO: their top speed, m/s ({_WORLD['max_speed']:g})",
    )
    si.add_argument(
        "--world-seed",
        type=seed,
        metavar="N",
        help=f"without SCENARIO: the seed the world is drawn with ({_WORLD['seed']})",
    )
    si.add_argument("--out", metavar="LOG.json", help="write the log (mrrt-sim/1) here")
    si.add_argument("--gif", metavar="OUT.gif", help="write an animation here")
    si.add_argument("--mp4", metavar="OUT.mp4", help="write an MP4 too (needs ffmpeg on PATH)")
    si.add_argument(
        "--frames", type=seed, default=200, metavar="N", help="most frames in an animation (200)"
    )
    si.add_argument("--dpi", type=dpi, default=72, help="animation resolution (default: 72)")
    si.add_argument("--save-scenario", metavar="FILE", help="write the scenario simulated here")
    si.add_argument(
        "-q", "--quiet", action="store_true", help="print nothing; the exit status tells"
    )
    si.set_defaults(run=run)


def _scenario(args: argparse.Namespace) -> Scenario:
    world = {"map": args.map, "n_moving": args.moving, "max_speed": args.max_speed}
    world["seed"] = args.world_seed
    given = [k for k, v in world.items() if v is not None]
    if args.scenario is not None:
        if given:
            raise ParameterError(
                "--map/--moving/--max-speed/--world-seed: they draw the built-in world; "
                "give them or SCENARIO, not both"
            )
        return Scenario.load(args.scenario)
    if args.max_speed is not None and not (args.max_speed >= 0 and math.isfinite(args.max_speed)):
        raise ParameterError(f"--max-speed: must be a finite number >= 0, got {args.max_speed}")
    try:
        return dynamic_scenario(**{k: v for k, v in world.items() if v is not None})
    except ParameterError as e:  # the core names its arguments; say which flag that is
        field, sep, rest = str(e).partition(":")
        flag = {"map": "--map", "n_moving": "--moving", "max_speed": "--max-speed"}.get(field)
        if flag is None or not sep:
            raise
        raise ParameterError(f"{flag}:{rest}") from None


def run(args: argparse.Namespace) -> int:
    """Run ``mrrt simulate``; returns the exit status."""
    if args.frames < 2:
        raise ParameterError(f"--frames: must be an integer >= 2, got {args.frames}")
    if args.mp4 is not None:
        from . import animate

        if not animate.has_ffmpeg():
            raise ParameterError("--mp4: writing MP4 needs ffmpeg on PATH (--gif does not)")
    for flag, target, suffix in (("--gif", args.gif, ".gif"), ("--mp4", args.mp4, ".mp4")):
        if target is not None and not target.lower().endswith(suffix):
            raise ParameterError(f"{flag}: the file name must end in {suffix}, got {target!r}")
    scenario = _scenario(args)
    outputs = {
        "--out": args.out,
        "--gif": args.gif,
        "--mp4": args.mp4,
        "--save-scenario": args.save_scenario,
    }
    _refuse_overwriting_inputs(args, scenario, outputs)
    # Refuse unwritable outputs before simulating, not after.
    for target in outputs.values():
        if target is not None:
            _io.prepare_output(target)
    try:
        settings = _convert.settings(args.set)
        log = simulate(scenario, planner=args.planner, seed=args.seed, **settings)
    except ScenarioError as e:
        if args.scenario is None:
            raise
        raise ScenarioError(f"{_io.shown(args.scenario)}: {e}") from None
    report = log.check(scenario)
    written = []
    if args.save_scenario is not None:
        scenario.save(args.save_scenario)
        written.append(("scenario", args.save_scenario))
    if args.out is not None:
        log.save(args.out)
        written.append(("log", args.out))
    for target in (args.gif, args.mp4):
        if target is not None:
            from . import animate

            animate.animate(target, log, scenario, max_frames=args.frames, dpi=args.dpi)
            written.append(("animation", target))
    if not args.quiet:
        print(summary(scenario, log, report))
        for label, target in written:
            print(f"{label + ' written':<18}{target}")
    if not report.ok and log.outcome != "collision":
        print(f"mrrt simulate: independent check: {report.verdict()}", file=sys.stderr)
        return EXIT_BUG
    return EXIT_REACHED if log.reached else EXIT_NOT_REACHED


def _refuse_overwriting_inputs(
    args: argparse.Namespace, scenario: Scenario, outputs: dict[str, str | None]
) -> None:
    """No output may be the scenario file, the map file it names or that map's image: what
    the user gave is never overwritten."""
    grid = scenario.get("grid") or {}
    _io.refuse_overwriting(outputs, _io.input_files(args.scenario, grid.get("file")))


def summary(scenario: Scenario, log: SimLog, report: SimCheck) -> str:
    """A few lines on what a simulation did."""
    data = scenario._data  # read only: a copy of a large world costs more than the summary
    st = log.stats()
    n_static = len(data.get("obstacles") or [])
    n_moving = len(data.get("moving_obstacles") or [])
    unavoidable = sum(1 for c in log.contacts if c.get("unavoidable"))
    lines = [
        (
            "scenario",
            f"{scenario.name or 'unnamed'}: {count(n_static, 'obstacle')}, {n_moving} moving",
        ),
        ("planner", f"{log.planner} (seed {log.seed})"),
        ("outcome", log.outcome),
        ("time to goal", f"{st['time_to_goal']:.2f} s" if log.reached else "-"),
        ("driven length", f"{st['driven_length']:.2f} m over {log.t[-1]:.1f} s"),
        ("replans", f"{int(st['replans'])}" + _latency(st)),
        ("min clearance", _metres(st["min_clearance"])),
        ("max |u|", f"{st['max_abs_u']:.3f} rad/s (U_max {log.max_angular_speed:.3f})"),
        ("stops", str(len(log.stops))),
        ("contacts", f"{len(log.contacts)} logged ({unavoidable} unavoidable)"),
        ("check", report.verdict() + " (independent: mrrt.timecheck)"),
    ]
    return "\n".join(f"{k:<18}{v}" for k, v in lines)


def _latency(st: dict[str, float]) -> str:
    if not math.isfinite(st["latency_median"]):
        return ""
    return f" (latency median {_ms(st['latency_median'])}, p99 {_ms(st['latency_p99'])})"


def _ms(seconds: float) -> str:
    return f"{seconds * 1e3:.3g} ms"


def _metres(value: float) -> str:
    return "no obstacle near" if not math.isfinite(value) else f"{value:.3f} m"
