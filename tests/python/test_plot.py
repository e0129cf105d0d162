"""Pictures are written, have the size asked for, and carry ink where the paths are."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.image import imread

import mrrt
from conftest import FAST, enclosed_goal_dict
from mrrt import plot


def _image(path) -> np.ndarray:
    img = imread(path)
    assert img.ndim == 3
    assert img.shape[2] in (3, 4)
    return img[..., :3]


def test_result_png(tmp_path, paper, paper_result):
    path = tmp_path / "deep" / "er" / "fig.png"
    plot.save(path, paper, paper_result, dpi=100, size=(11, 7.5))
    assert path.stat().st_size > 30_000
    img = _image(path)
    assert img.shape[:2] == (750, 1100)
    # not blank: plenty of non-white pixels, and the smoothed path's red among them
    assert np.mean(np.any(img < 0.95, axis=2)) > 0.05
    red = (img[..., 0] > 0.6) & (img[..., 1] < 0.3) & (img[..., 2] < 0.3)
    assert red.sum() > 500


def test_scenario_only_and_rrt_pictures(tmp_path, paper):
    a = tmp_path / "scenario.png"
    plot.save(a, paper)
    assert a.stat().st_size > 20_000
    rrt = mrrt.plan(paper, planner="rrt", seed=0)
    b = tmp_path / "rrt.svg"
    plot.save(b, paper, rrt)
    assert b.read_text().lstrip().startswith("<?xml")


def test_failed_plan_still_draws(tmp_path):
    s = mrrt.Scenario.from_dict(enclosed_goal_dict())
    r = mrrt.plan(s, planner="mrrt", seed=0, max_iterations=1500)
    assert not r.ok
    path = tmp_path / "failed.png"
    plot.save(path, s, r)
    assert _image(path).shape[0] > 100
    assert "no path" in plot.title(s, r)


def test_title_names_planner_length_and_time(small):
    r = mrrt.plan(small, planner="mrrt", seed=0, **FAST)
    t = plot.title(small, r)
    assert t.startswith("M-RRT (seed 0): length ")
    assert f"{r.length:.2f} m" in t
    assert "ms" in t or " s" in t


def test_corner_note_of_a_corner_that_doubles_back(small):
    # A corner where the path doubles back needs an unbounded cut, null in the record (as
    # mrrt.smooth reports it); the note compared that null with the largest cut.
    reversal = mrrt.smooth(small, [[1.0, 5.0], [3.0, 5.0], [1.5, 5.0]], repair=False).corners[0]
    assert reversal["required_cut"] is None and not reversal["feasible"]
    record = mrrt.plan(small, planner="mrrt", seed=0, **FAST).to_dict()
    record["corners"] = [reversal]
    note = plot.corner_note(mrrt.Result(record))
    assert note is not None and "leave less room than R_min needs" in note


def test_bad_picture_path(tmp_path, small):
    with pytest.raises(mrrt.ScenarioError, match="directory"):
        plot.save(tmp_path, small)
    with pytest.raises(mrrt.ScenarioError, match=r"fig\.xyz"):
        plot.save(tmp_path / "fig.xyz", small)


def test_plot_does_not_touch_pyplot():
    import sys

    assert "matplotlib.pyplot" not in sys.modules
