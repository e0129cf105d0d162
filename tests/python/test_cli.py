"""The ``mrrt`` command line: exit codes, help, summaries, and writing only what is named."""

from __future__ import annotations

import os
import subprocess
import sys
from importlib.metadata import entry_points
from pathlib import Path

import pytest

import mrrt
from conftest import enclosed_goal_dict
from mrrt.cli import main

pytestmark = pytest.mark.cli


def _run(*args: str, cwd: os.PathLike | str | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "mrrt", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        stdin=subprocess.DEVNULL,
        timeout=120,
    )


def test_console_script_is_declared():
    scripts = {e.name: e.value for e in entry_points(group="console_scripts")}
    assert scripts.get("mrrt") == "mrrt.cli:console"


def test_version(capsys):
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"mrrt {mrrt.__version__}"


@pytest.mark.parametrize("command", [[], ["plan"], ["show"], ["params"]])
def test_help_on_every_command(capsys, command):
    assert main([*command, "--help"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("usage: mrrt")
    if command:
        assert command[0] in out.splitlines()[0]


def test_no_command_is_a_usage_error(capsys):
    assert main([]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "error" in err


def test_default_plan_exits_0_with_summary_and_writes_nothing(tmp_path):
    # In an empty directory: the default job must leave it empty.
    p = _run("plan", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert p.stderr == ""
    out = p.stdout
    for key in ("planner", "status", "length", "curvature_ok", "timing", "rounds"):
        assert key in out
    assert "mrrt" in out
    assert "exact" in out
    assert list(tmp_path.iterdir()) == []


def test_plan_summary_matches_the_api(capsys, paper_result):
    assert main(["plan", "--seed", "0"]) == 0
    out = capsys.readouterr().out
    assert f"{paper_result.length:.3f} m" in out
    assert "curvature_ok    true" in out


def test_plan_writes_named_files(tmp_path, capsys):
    out, fig, scen = (
        tmp_path / "r" / "result.json",
        tmp_path / "f" / "plan.png",
        tmp_path / "s.yaml",
    )
    code = main(
        [
            "plan",
            "--planner",
            "rrt",
            "--seed",
            "4",
            "--out",
            str(out),
            "--plot",
            str(fig),
            "--save-scenario",
            str(scen),
        ]
    )
    assert code == 0
    r = mrrt.Result.load(out)
    assert r.planner == "rrt"
    assert r.seed == 4
    assert r.ok
    assert fig.stat().st_size > 10_000
    assert mrrt.Scenario.load(scen) == mrrt.Scenario.paper_default(seed=0)
    assert sorted(p.name for p in tmp_path.rglob("*") if p.is_file()) == [
        "plan.png",
        "result.json",
        "s.yaml",
    ]
    printed = capsys.readouterr().out
    assert str(out) in printed
    assert str(fig) in printed


def test_set_reaches_the_planner(tmp_path):
    out = tmp_path / "r.json"
    assert (
        main(
            [
                "plan",
                "--set",
                "step=2.5",
                "--set",
                "smoothing=paper",
                "--set",
                "tighten=false",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    p = mrrt.Result.load(out).params
    assert p["step"] == 2.5
    assert p["smoothing"] == "paper"
    assert p["tighten"] is False


def test_paper_worlds_from_the_command_line(tmp_path, capsys):
    scen = tmp_path / "h.json"
    assert (
        main(["plan", "--map", "hundred", "--world-seed", "1", "--save-scenario", str(scen), "-q"])
        == 0
    )
    assert mrrt.Scenario.load(scen) == mrrt.Scenario.paper_default(seed=1, map="hundred")
    assert main(["plan", str(scen), "--map", "hundred"]) == 2
    assert main(["plan", "--map", "dense"]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 2 and "SCENARIO" in err[0] and "map" in err[1]


def test_dpi_sets_the_picture_size(tmp_path):
    fig = tmp_path / "small.png"
    assert main(["plan", "--plot", str(fig), "--dpi", "50", "-q"]) == 0
    from matplotlib.image import imread

    assert imread(fig).shape[:2] == (375, 550)  # 11 x 7.5 inches at 50 dpi
    assert main(["plan", "--plot", str(fig), "--dpi", "0"]) == 2


def test_no_path_exits_1(tmp_path, capsys):
    scen = tmp_path / "enclosed.json"
    mrrt.Scenario.from_dict(enclosed_goal_dict()).save(scen)
    out = tmp_path / "r.json"
    assert main(["plan", str(scen), "--set", "max_iterations=2000", "--out", str(out)]) == 1
    printed = capsys.readouterr().out
    assert "timeout" in printed
    assert "no path" in printed
    assert mrrt.Result.load(out).status == "timeout"  # the named file is still written


def test_exit_codes_as_a_subprocess(tmp_path):
    scen = tmp_path / "enclosed.yaml"
    mrrt.Scenario.from_dict(enclosed_goal_dict()).save(scen)
    assert _run("plan", str(scen), "--set", "max_iterations=2000", "-q").returncode == 1
    bad = _run("plan", "--set", "step=-3")
    assert bad.returncode == 2
    assert bad.stdout == ""
    assert bad.stderr.count("\n") == 1
    assert "step" in bad.stderr
    assert "Traceback" not in bad.stderr
    assert _run("plan", "--seed", "x").returncode == 2
    assert _run("plan", "--planner", "astar").returncode == 2
    assert _run("frobnicate").returncode == 2


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["plan", "--seed", "-1"], "--seed"),
        (["plan", "--seed", "1.5"], "--seed"),
        (["plan", "--set", "step"], "KEY=VALUE"),
        (["plan", "--set", "=3"], "KEY=VALUE"),
        (["plan", "--planner", "astar"], "planner"),
        (["plan", "--bogus"], "--bogus"),
        (["show", "x.json"], "x.json"),
        (["params", "astar"], "planner"),
    ],
)
def test_usage_errors_are_one_line_exit_2(capsys, argv, needle):
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.count("\n") == 1 and needle in captured.err, captured.err


def test_unwritable_output_is_refused_before_planning(tmp_path, capsys):
    assert main(["plan", "--out", str(tmp_path)]) == 2  # a directory
    err = capsys.readouterr().err
    assert "directory" in err
    assert err.count("\n") == 1
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert main(["plan", "--plot", str(blocker / "fig.png")]) == 2
    assert err.count("\n") == 1


def test_params_lists_the_declared_parameters(capsys):
    assert main(["params"]) == 0
    out = capsys.readouterr().out
    for planner in mrrt.planner_names():
        assert f"{planner}:" in out
        for spec in mrrt.param_specs(planner):
            assert f"  {spec['name']} = " in out
    assert main(["params", "rrt"]) == 0
    only = capsys.readouterr().out
    assert only.startswith("rrt:")
    assert "mrrt:" not in only
    step = next(s for s in mrrt.param_specs("rrt") if s["name"] == "step")
    assert f"step = {step['default']} m" in only


def test_show_draws_scenario_and_result(tmp_path, capsys):
    scen, res, fig1, fig2 = (tmp_path / n for n in ("s.json", "r.json", "a.png", "b.png"))
    assert main(["plan", "--save-scenario", str(scen), "--out", str(res), "-q"]) == 0
    assert main(["show", str(scen), "-o", str(fig1)]) == 0
    assert main(["show", str(scen), str(res), "-o", str(fig2)]) == 0
    assert fig1.stat().st_size > 10_000
    assert fig2.stat().st_size > fig1.stat().st_size  # the tree and paths add ink
    assert capsys.readouterr().err == ""


def test_show_bad_result_file_exits_2(tmp_path, capsys, small):
    scen, res = tmp_path / "s.json", tmp_path / "r.json"
    small.save(scen)
    res.write_text('{"format": "mrrt-result/1"}')
    assert main(["show", str(scen), str(res), "-o", str(tmp_path / "f.png")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "r.json" in err
    assert not (tmp_path / "f.png").exists()


@pytest.mark.parametrize(
    "command", ["plan", "show", "params", "bench", "reproduce", "wsn", "simulate"]
)
def test_every_command_takes_quiet(capsys, command):
    assert main([command, "--help"]) == 0
    assert "-q, --quiet" in capsys.readouterr().out


def test_show_without_output_writes_a_new_picture_when_there_is_no_display(
    tmp_path, monkeypatch, capsys
):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(sys, "platform", "linux")
    monkeypatch.chdir(tmp_path)
    assert main(["plan", "--save-scenario", "world.json", "-q"]) == 0
    capsys.readouterr()
    assert main(["show", "world.json"]) == 0
    assert main(["show", "world.json"]) == 0  # the first picture is kept
    said = capsys.readouterr().out.splitlines()
    assert [line.split()[2] for line in said] == ["world.png", "world-1.png"]
    assert all("no display" in line for line in said)
    assert (tmp_path / "world.png").stat().st_size > 10_000
    assert (tmp_path / "world-1.png").read_bytes() == (tmp_path / "world.png").read_bytes()
    assert main(["show", "world.json", "-q"]) == 0
    assert capsys.readouterr().out == "" and (tmp_path / "world-2.png").is_file()


def test_a_failed_plan_prints_a_short_summary(capsys):
    assert main(["plan", "--map", "hundred", "--set", "max_iterations=3000"]) in (0, 1)
    out = capsys.readouterr().out
    assert all(len(line) < 200 for line in out.splitlines()), out
    for n, word in ((1, "mobile nodes"), (1, "replans"), (1, "stops")):
        assert f" {n} {word}" not in out


def test_every_status_is_documented():
    root = Path(__file__).resolve().parents[2]
    cli_doc = (root / "docs" / "cli.md").read_text(encoding="utf-8")
    record_doc = (root / "docs" / "result-format.md").read_text(encoding="utf-8")
    statuses = mrrt._core.statuses()
    assert statuses[0] == "exact" and "no_path" in statuses
    for status in statuses:
        assert f"`{status}`" in cli_doc, status
        assert f"`{status}`" in record_doc, status


def test_outputs_replace_a_file_whole_or_not_at_all(tmp_path, monkeypatch):
    """A write that fails halfway leaves the old file as it was and no temporary file."""
    import os

    from mrrt import io as mio

    target = tmp_path / "r.json"
    target.write_text("the good file")
    real = os.fsync

    def full_disk(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fsync", full_disk)
    with pytest.raises(mio.DocumentError, match=r"r\.json: cannot write \(No space left on device"):
        mio.write_text(target, "x" * 100_000)
    monkeypatch.setattr(os, "fsync", real)
    assert target.read_text() == "the good file"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.json"]
    mio.write_text(target, "new")
    assert target.read_text() == "new" and sorted(p.name for p in tmp_path.iterdir()) == ["r.json"]


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full (Linux)")
def test_a_write_to_a_full_device_is_reported(tmp_path):
    p = subprocess.run(
        [sys.executable, "-m", "mrrt", "plan", "--out", "/dev/full"],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert p.returncode == 2 and "/dev/full: cannot write" in p.stderr, p.stderr


@pytest.mark.parametrize(
    ("name", "text", "says"),
    [
        ("bomb.yaml", "a: &a [1, 1]\nb: &b [*a, *a]\nc: [*b, *b]\n", "an alias (*name)"),
        ("twice.yaml", "format: mrrt-scenario/1\nbounds: [0, 0, 1, 1]\nbounds: [0, 0, 9, 9]\n",
         "the key 'bounds' given twice"),
        ("twice.json", '{"format": "mrrt-scenario/1", "start": [1, 1], "start": [2, 2]}',
         "the key 'start' is given twice"),
    ],
)  # fmt: skip
def test_aliases_and_keys_given_twice_are_refused(tmp_path, name, text, says):
    f = tmp_path / name
    f.write_text(text)
    with pytest.raises(mrrt.ScenarioError) as e:
        mrrt.Scenario.load(f)
    assert str(e.value).startswith(f"{f}: ") and says in str(e.value)


def test_every_planner_returns_a_piece_when_start_is_goal():
    s = mrrt.Scenario(bounds=[0, 0, 10, 10], start=[1, 1], goal=[1, 1])
    for planner in mrrt.planner_names():
        r = mrrt.plan(s, planner=planner)
        assert r.ok and r.length == 0.0 and len(r.pieces) == 1, planner
        assert r.sample(5).shape == (5, 2)


@pytest.mark.cli
@pytest.mark.parametrize(
    "args",
    [
        ["bench", "--out", "{file}", "--seeds", "1", "--planners", "rrt", "--maps", "series1",
         "--ompl", "none"],
        ["reproduce", "--out", "{file}", "--reps", "1"],
        ["bench", "--dynamic", "--out", "{file}", "--reps", "1"],
    ],
    ids=["bench", "reproduce", "dynamic"],
)  # fmt: skip
def test_an_output_folder_that_is_a_file_is_refused_before_any_work(tmp_path, args):
    f = tmp_path / "a-file"
    f.write_text("keep me")
    p = subprocess.run(
        [sys.executable, "-m", "mrrt", *[a.format(file=f) for a in args]],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert p.returncode == 2 and "is a file; --out names a folder" in p.stderr, p.stderr
    assert f.read_text() == "keep me"


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="needs /dev/zero (POSIX)")
def test_a_device_as_a_scenario_is_refused_at_once():
    p = subprocess.run(
        [sys.executable, "-m", "mrrt", "plan", "/dev/zero"], capture_output=True, text=True,
        timeout=60,
    )  # fmt: skip
    assert p.returncode == 2 and "/dev/zero: not a regular file" in p.stderr
