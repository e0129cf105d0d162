"""Python values in and out: numpy arrays wherever the files have lists, records that pickle
(so they cross process boundaries), pictures for Jupyter, and post-processing that refuses a
polyline whose legs are not free."""

from __future__ import annotations

import multiprocessing
import pickle
from pathlib import Path

import numpy as np
import pytest

import mrrt
from conftest import small_scenario_dict

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _disk_array(d):
    return np.array([[*o["center"], o["radius"]] for o in d["obstacles"]])


def test_numpy_arrays_build_the_same_scenario():
    d = small_scenario_dict()
    as_lists = mrrt.Scenario.from_dict(d)
    as_arrays = mrrt.Scenario(
        bounds=np.array(d["bounds"]),
        start=np.array(d["start"], dtype=np.float32),
        goal=np.array(d["goal"]),
        obstacles=_disk_array(d),
        static_nodes={
            "radius": d["static_nodes"]["radius"],
            "positions": np.array(d["static_nodes"]["positions"]),
        },
        mobile_nodes={
            "radius": d["mobile_nodes"]["radius"],
            "positions": np.array(d["mobile_nodes"]["positions"]),
        },
        robot=d["robot"],
        name=d["name"],
    )
    assert as_arrays == as_lists
    triples = mrrt.Scenario(
        bounds=d["bounds"], start=d["start"], goal=d["goal"], obstacles=_disk_array(d).tolist()
    )
    assert [o["radius"] for o in triples.to_dict()["obstacles"]] == [2.0, 1.5, 1.0]
    integers = mrrt.Scenario(bounds=[0, 0, 10, 10], start=[1, 1], goal=[9, 9],
                             obstacles=np.array([[5, 5, 1]]))  # fmt: skip
    assert integers.to_dict()["obstacles"][0]["radius"] == 1.0


@pytest.mark.parametrize(
    ("field", "value", "needle"),
    [
        ("obstacles", np.zeros((2, 2)), "obstacles: must be an (n, 3) array"),
        ("start", np.zeros(3), "start: must be a point [x, y], shape (2,), got shape (3,)"),
        ("static_nodes", np.zeros((2, 3)), "static_nodes: must be an (n, 2) array"),
        ("obstacles", np.array([["a", "b", "c"]]), "obstacles"),
    ],
)
def test_arrays_of_the_wrong_shape_are_named(field, value, needle):
    fields = {"bounds": [0, 0, 10, 10], "start": [1, 1], "goal": [9, 9], field: value}
    with pytest.raises(mrrt.ScenarioError) as e:
        mrrt.Scenario(**fields)
    assert needle in str(e.value)
    assert "\n" not in str(e.value)


def test_numpy_polylines_and_disks_in_the_functions(small):
    path = np.array([[2.0, 5.0], [4.0, 11.0], [18.0, 11.0], [18.0, 6.0]])
    assert np.allclose(mrrt.prune(small, path), mrrt.prune(small, path.tolist()))
    assert mrrt.smooth(small, path).length == mrrt.smooth(small, path.tolist()).length
    assert mrrt.coverage(np.array([[0.0, 0.0, 2.0]]), np.array([0, 0, 10, 10])) == pytest.approx(
        np.pi / 100
    )
    assert mrrt.assign(np.array([[4.0, 1.0], [2.0, 3.0]])) == [1, 0]


def test_results_and_scenarios_pickle(small, tmp_path):
    result = mrrt.plan(small, seed=3)
    again = pickle.loads(pickle.dumps(result))
    assert again.to_dict() == result.to_dict()
    assert again.length == result.length and again.status == result.status
    assert pickle.loads(pickle.dumps(small)) == small
    result.save(tmp_path / "r.json")
    from_file = mrrt.Result.load(tmp_path / "r.json")
    assert pickle.loads(pickle.dumps(from_file)).to_dict() == result.to_dict()


def test_logs_and_reports_pickle():
    log = mrrt.simulate(EXAMPLES / "crossing.json", t_max=5.0)
    assert pickle.loads(pickle.dumps(log)).to_dict() == log.to_dict()
    report = mrrt.wsn_mission(mrrt.Scenario.paper_default(seed=0, map="wsn"))
    assert pickle.loads(pickle.dumps(report)).to_dict() == report.to_dict()


def _plan_length(args):
    scenario, seed = args
    return seed, mrrt.plan(scenario, seed=seed)


def test_plans_cross_process_boundaries(small):
    seeds = [0, 1, 2]
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        got = dict(pool.map(_plan_length, [(small, s) for s in seeds]))
    for s in seeds:
        assert got[s].to_dict()["length"] == mrrt.plan(small, seed=s).length


def test_jupyter_draws_results_and_scenarios(small, tmp_path):
    result = mrrt.plan(small, seed=0)
    for picture in (small._repr_png_(), result._repr_png_()):
        assert picture.startswith(PNG_MAGIC) and len(picture) > 5_000
    assert result._repr_png_() != small._repr_png_()  # the paths are drawn
    result.save(tmp_path / "r.json")
    assert mrrt.Result.load(tmp_path / "r.json")._repr_png_() is None  # no scenario: text
    assert pickle.loads(pickle.dumps(result))._repr_png_() == result._repr_png_()


def _leg_hits_a_disk(a, b, disks, grow):
    """Whether segment ab comes within ``grow`` of a disk, by dense sampling."""
    t = np.linspace(0.0, 1.0, 2001)[:, None]
    pts = np.asarray(a) * (1 - t) + np.asarray(b) * t
    return any((np.hypot(pts[:, 0] - x, pts[:, 1] - y) < r + grow).any() for x, y, r in disks)


@pytest.mark.parametrize("step", ["prune", "tighten", "smooth"])
def test_post_processing_refuses_a_blocked_leg_and_names_it(small, step):
    d = small_scenario_dict()
    path = [[2.0, 5.0], [4.0, 11.0], [18.0, 11.0], [18.0, 6.0], [2.0, 6.0]]
    disks = [(*o["center"], o["radius"]) for o in d["obstacles"]]
    blocked = [
        i for i in range(len(path) - 1) if _leg_hits_a_disk(path[i], path[i + 1], disks, 0.2)
    ]
    assert blocked == [3]  # the independent check: the last leg crosses the wall
    with pytest.raises(mrrt.ParameterError) as e:
        getattr(mrrt, step)(small, path)
    message = str(e.value)
    assert message.startswith("path: leg 3 from [18, 6] to [2, 6] is not free"), message
    assert getattr(mrrt, step)(small, path[:-1]) is not None  # the free part is accepted
