"""The examples in docstrings and in examples/ run as written."""

from __future__ import annotations

import doctest
import subprocess
import sys
from pathlib import Path

import pytest

import mrrt
import mrrt.api
import mrrt.scenario
import mrrt.sim
import mrrt.timecheck

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "examples").glob("*.py"))


@pytest.mark.parametrize(
    "module", [mrrt, mrrt.api, mrrt.scenario, mrrt.sim, mrrt.timecheck], ids=lambda m: m.__name__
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
