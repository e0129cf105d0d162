"""The examples in docstrings and in examples/ run as written."""

from __future__ import annotations

import doctest
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import mrrt
import mrrt._text
import mrrt.api
import mrrt.scenario
import mrrt.sim
import mrrt.timecheck

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "examples").glob("*.py"))


@pytest.mark.parametrize(
    "module",
    [mrrt, mrrt._text, mrrt.api, mrrt.scenario, mrrt.sim, mrrt.timecheck],
    ids=lambda m: m.__name__,
)
def test_docstring_examples(module):
    failures, tried = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert tried > 0 and failures == 0


@pytest.mark.slow
@pytest.mark.parametrize("example", EXAMPLES, ids=lambda p: p.name)
def test_examples_run(tmp_path, example):
    p = subprocess.run(
        [sys.executable, str(example), str(tmp_path)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        stdin=subprocess.DEVNULL,
        timeout=120,
    )
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip()


# -- the docs against the code (scripts/docs.py) ----------------------------------------------

REPO = Path(__file__).resolve().parents[2]


def _docs_tool():
    """scripts/docs.py as a module (it is a script, not part of the package)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("mrrt_docs_tool", REPO / "scripts" / "docs.py")
    module = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    sys.modules[spec.name] = module  # dataclasses look their module up by name
    spec.loader.exec_module(module)
    return module


@pytest.mark.slow
def test_docs_agree_with_the_code():
    """Every command in README.md and docs/ runs, prints what the doc shows, and every picture
    is the one its caption's command draws (`python3 scripts/docs.py check`)."""
    problems = _docs_tool().check()
    assert not problems, "\n".join(problems)


def test_ci_runs_exactly_the_readme_test_command():
    readme = (REPO / "README.md").read_text()
    block = readme.split("**Run every test**", 1)[1].split("```sh\n", 1)[1].split("\n```", 1)[0]
    ci = [
        ln
        for ln in (REPO / ".ci" / "run").read_text().splitlines()
        if ln.strip() and not ln.startswith(("#", "set ", "cd "))
    ]
    assert ci == [block.strip()]


def _fake_repo(tmp_path: Path, doc: str) -> Path:
    """A repository holding only examples/ and a README.md with `doc` in it."""
    shutil.copytree(REPO / "examples", tmp_path / "examples")
    (tmp_path / "docs" / "img").mkdir(parents=True)
    (tmp_path / "README.md").write_text(doc)
    return tmp_path


_SHOWN = """# a doc

<!-- doc: volatile timing -->
```console
$ mrrt plan --planner rrt --seed 4 --set step=3
{output}
```
"""


def _plan_output() -> str:
    p = subprocess.run(
        [
            sys.executable,
            "-m",
            "mrrt",
            "plan",
            "--planner",
            "rrt",
            "--seed",
            "4",
            "--set",
            "step=3",
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    return p.stdout.rstrip("\n")


def test_the_docs_check_catches_a_changed_output(tmp_path, monkeypatch):
    tool = _docs_tool()
    output = _plan_output()
    monkeypatch.setattr(tool, "ROOT", _fake_repo(tmp_path, _SHOWN.format(output=output)))
    monkeypatch.setattr(tool, "PICTURES", tmp_path / "docs" / "img" / "pictures.json")
    assert tool.check() == []  # as printed: agrees, the timing line masked
    length = next(ln for ln in output.splitlines() if ln.startswith("length"))
    wrong = output.replace(length, length.replace(".", ",", 1))
    (tmp_path / "README.md").write_text(_SHOWN.format(output=wrong))
    problems = tool.check()
    assert len(problems) == 1 and "prints something else" in problems[0], problems
    (tmp_path / "README.md").write_text(_SHOWN.format(output=output).replace("--seed 4", "--sed 4"))
    assert any("exited 2" in p for p in tool.check())


def test_the_docs_check_catches_a_false_caption_and_a_stale_picture(tmp_path, monkeypatch):
    tool = _docs_tool()
    monkeypatch.setattr(tool, "ROOT", tmp_path)
    (tmp_path / "docs" / "img").mkdir(parents=True)
    picture = tmp_path / "docs" / "img" / "p.png"
    picture.write_bytes(b"drawn")
    command = "mrrt plan --plot docs/img/p.png"
    output = ["length          127.279 m", "tree            34 nodes"]
    recorded = {
        "docs/img/p.png": {"command": command, "sha256": tool._sha256(picture), "output": output}
    }

    def pic(caption: str):
        return tool.Picture(tmp_path / "README.md", 3, "docs/img/p.png", caption, command, set())

    assert tool.picture_problems(pic("*`x`: 127.279 m from 34 nodes*"), output, recorded) == []
    problems = tool.picture_problems(pic("*`x`: 127.3 m from 35 nodes*"), output, recorded)
    assert [p.split("says ")[1].split(",")[0] for p in problems] == ["127.3", "35"]
    assert tool.picture_problems(pic("*`x`*"), ["length 1.0 m"], recorded)  # output changed
    picture.write_bytes(b"edited by hand")
    assert tool.picture_problems(pic("*`x`*"), output, recorded)
