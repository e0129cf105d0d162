"""`mrrt reproduce`: every figure and table of the paper's section 4, from nothing."""

from __future__ import annotations

import csv
import struct
from pathlib import Path

import pytest

from mrrt import cli

pytestmark = pytest.mark.cli

FIGURES = (
    "fig15_mrrt_paper_low_density.png",
    "fig15_mrrt_default_low_density.png",
    "fig16_rrt_low_density.png",
    "fig17_mrrt_paper_hundred.png",
    "fig17_mrrt_default_hundred.png",
    "fig18_rrt_hundred.png",
    "fig19_search_time.png",
    "fig20_path_length.png",
)


def png_size(path: Path) -> tuple[int, int]:
    """Width and height from the PNG header (IHDR comes first)."""
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n" and head[12:16] == b"IHDR", path
    return struct.unpack(">II", head[16:24])


def test_reproduce_writes_every_figure_and_table(tmp_path: Path, capsys) -> None:
    out = tmp_path / "tmp"
    assert cli.main(["reproduce", "--reps", "2", "--out", str(out)]) == 0
    for name in FIGURES:
        w, h = png_size(out / name)
        assert w >= 800 and h >= 400, (name, w, h)
        assert (out / name).stat().st_size > 20_000, name
    rows = list(csv.DictReader((out / "table.csv").read_text().splitlines()))
    assert {r["planner"] for r in rows} == {"rrt", "mrrt_paper", "mrrt_default"}
    assert len(rows) == 3 * 7  # two figure maps and the five maps of Figs 19-20
    for r in rows:
        assert r["runs"] == "2" and float(r["success_rate"]) == 1.0
        assert float(r["time_median"]) > 0 and float(r["length_median"]) > 0
    text = (out / "table.md").read_text()
    assert "mrrt_paper" in text and "mrrt_default" in text and "p95" in text
    assert "table.md" in capsys.readouterr().out
