"""The independent in-time check (mrrt.timecheck) on hand-made cases with known answers.

Crossing tracks must be caught, near misses just outside must pass, a collision that happens
between two samples must be caught, and the moving-obstacle positions must agree with a
brute-force time stepping of the same motion.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from mrrt import timecheck as tc


def line_track(p0, p1, t0, t1, n, radius=0.2):
    """A disk moving at constant speed from p0 at t0 to p1 at t1, sampled n times."""
    t = np.linspace(t0, t1, n)
    a = ((t - t0) / (t1 - t0))[:, None]
    xy = (1 - a) * np.asarray(p0, float) + a * np.asarray(p1, float)
    speed = math.dist(p0, p1) / (t1 - t0)
    return (t, xy, radius, speed)


def test_two_tracks_crossing_at_the_same_time_collide():
    a = line_track((0, 5), (10, 5), 0, 10, 101)  # east, at (5, 5) at t = 5
    b = line_track((5, 0), (5, 10), 0, 10, 101)  # north, at (5, 5) at t = 5
    contacts = tc.check_tracks([a, b])
    assert len(contacts) == 1
    c = contacts[0]
    assert (c.kind, c.i, c.j) == ("pair", 0, 1)
    assert c.t0 < 5.0 < c.t1
    assert c.lower_bound_clearance <= -0.4 + 1e-9  # centres coincide: -(r_a + r_b)


def test_the_same_crossing_at_different_times_is_free():
    # b passes (5, 5) at t = 5 + 3: by then a is 3 m further east, far clear of it.
    a = line_track((0, 5), (10, 5), 0, 10, 101)
    b = line_track((5, 0), (5, 10), 3, 13, 101)
    assert tc.check_tracks([a, b]) == []


def test_near_miss_just_outside_passes_and_just_inside_fails():
    # Parallel tracks held still: clearance = gap - 0.4 exactly, nothing moves.
    t = np.linspace(0, 1, 11)
    for gap, hit in ((0.41, False), (0.4, False), (0.39, True)):
        a = (t, np.zeros((11, 2)), 0.2, 0.0)
        b = (t, np.tile([gap, 0.0], (11, 1)), 0.2, 0.0)
        assert bool(tc.check_tracks([a, b])) == hit, gap


def test_a_collision_between_two_samples_is_caught():
    # Head-on, 1 m/s each, sampled only at t = 0 and t = 2: at t = 1 they meet, but both
    # samples are 2 m apart (positions swapped).
    t = np.array([0.0, 2.0])
    a = (t, np.array([[-1.0, 0.0], [1.0, 0.0]]), 0.2, 1.0)
    b = (t, np.array([[1.0, 0.0], [-1.0, 0.0]]), 0.2, 1.0)
    assert np.all(np.linalg.norm(a[1] - b[1], axis=1) > 0.4)
    assert len(tc.check_tracks([a, b])) == 1


def test_sparse_samples_far_apart_are_not_reported():
    # Two disks 10 m apart, each moving at most 1 m/s for 2 s: they cannot meet.
    t = np.array([0.0, 2.0])
    a = (t, np.array([[0.0, 0.0], [0.0, 2.0]]), 0.2, 1.0)
    b = (t, np.array([[10.0, 0.0], [10.0, 2.0]]), 0.2, 1.0)
    assert tc.check_tracks([a, b]) == []


def test_tracks_sampled_at_different_times_stay_conservative():
    # a waits at the origin, sampled at t = 0 and 4 only; b passes at 0.5 m sampled between.
    # Held still, a would be fine, but with max_speed 1 it could have gone anywhere within
    # 2 m in the middle: that must be reported.
    a = (np.array([0.0, 4.0]), np.zeros((2, 2)), 0.2, 1.0)
    b = (np.array([1.0, 2.0, 3.0]), np.array([[0.5, 1.0], [0.5, 0.0], [0.5, -1.0]]), 0.2, 0.0)
    assert tc.check_tracks([a, b])
    # The same with a really standing still (max_speed 0) is free.
    a0 = (a[0], a[1], 0.2, 0.0)
    assert tc.check_tracks([a0, b]) == []


def test_tracks_are_held_still_outside_their_time_span():
    # a drives from (0, 0) to (3, 0) during [0, 3] s; the others exist only in [5, 6] s.
    a = line_track((0, 0), (3, 0), 0, 3, 31)
    # Held still at (0, 2) before t = 5: clear of a throughout.
    b = (np.array([5.0, 6.0]), np.array([[0.0, 2.0], [0.0, 2.0]]), 0.2, 0.0)
    assert tc.check_tracks([a, b]) == []
    # At a's end point: a is held there after t = 3 and c before t = 5, so they touch from
    # when a comes within 0.4 m of it (t = 2.6) on.
    c = (np.array([5.0, 6.0]), np.array([[3.0, 0.0], [3.0, 0.0]]), 0.2, 0.0)
    (contact,) = tc.check_tracks([a, c])
    assert 2.4 <= contact.t0 <= 2.6 and contact.t1 == 6.0
    # At a's start point: d is held there before t = 5, so a is in contact at the start.
    d = (np.array([5.0, 6.0]), np.array([[0.0, 0.0], [0.0, 0.0]]), 0.2, 0.0)
    (contact,) = tc.check_tracks([a, d])
    assert contact.t0 == 0.0 and 0.4 <= contact.t1 <= 0.6


def test_static_disks_and_bounds():
    a = line_track((1, 1), (9, 1), 0, 8, 81)
    # The first overlaps the way by 0.1 m, the second misses it by 0.1 m.
    disks = np.array([[5.0, 1.3, 0.2], [5.0, 2.0, 0.7]])
    contacts = tc.check_tracks([a], static_disks=disks, bounds=(0, 0, 10, 10))
    assert [(c.kind, c.j) for c in contacts] == [("static", 0)]
    assert contacts[0].t0 < 4.0 < contacts[0].t1
    # Bounds: a disk of radius 0.2 at y = 1 is inside [0, 10]^2, at y = 0.1 it is not.
    low = line_track((1, 0.1), (9, 0.1), 0, 8, 81)
    contacts = tc.check_tracks([low], bounds=(0, 0, 10, 10))
    assert [c.kind for c in contacts] == ["bounds"]
    assert contacts[0].t0 == 0.0 and contacts[0].t1 == 8.0
    assert tc.check_tracks([low], bounds=(0, 0, 10, 10), bounds_for=[]) == []


def test_pairs_selection():
    t = np.linspace(0, 1, 3)
    here = np.zeros((3, 2))
    tracks = [(t, np.full((3, 2), 5.0), 0.2, 0.0), (t, here, 0.2, 0.0), (t, here, 0.2, 0.0)]
    assert [(c.i, c.j) for c in tc.check_tracks(tracks)] == [(1, 2)]
    assert tc.check_tracks(tracks, pairs="first") == []
    assert tc.check_tracks(tracks, pairs=[(0, 1)]) == []
    with pytest.raises(ValueError, match="pairs"):
        tc.check_tracks(tracks, pairs=[(0, 3)])


def test_bad_tracks_are_refused_by_field():
    t = np.array([0.0, 1.0])
    with pytest.raises(ValueError, match=r"tracks\[0\]: t must be strictly increasing"):
        tc.check_tracks([(t[::-1], np.zeros((2, 2)), 0.2, 1.0)])
    with pytest.raises(ValueError, match=r"tracks\[1\]: xy"):
        tc.check_tracks([(t, np.zeros((2, 2)), 0.2, 1.0), (t, np.zeros((3, 2)), 0.2, 1.0)])


# --- Moving obstacles recomputed from the scenario -----------------------------------------


def brute_force_reflect(center, velocity, radius, bounds, times, dt=1e-4):
    """Step the motion with a small dt, flipping a velocity component at each wall."""
    lo = np.array(bounds[:2], float) + radius
    hi = np.array(bounds[2:], float) - radius
    p, v = np.array(center, float), np.array(velocity, float)
    out, now = [], 0.0
    for t in times:
        while now < t - 1e-12:
            h = min(dt, t - now)
            p = p + v * h
            for ax in range(2):
                if p[ax] > hi[ax]:
                    p[ax], v[ax] = 2 * hi[ax] - p[ax], -v[ax]
                elif p[ax] < lo[ax]:
                    p[ax], v[ax] = 2 * lo[ax] - p[ax], -v[ax]
            now += h
        out.append(p.copy())
    return np.array(out)


def test_reflecting_obstacle_matches_brute_force_stepping():
    bounds = [0.0, 0.0, 10.0, 6.0]
    spec = {"center": [2.0, 1.0], "radius": 0.5, "velocity": [3.0, -1.7]}
    scenario = {"bounds": bounds, "moving_obstacles": [spec]}
    times = np.linspace(0, 12, 25)  # several bounces off every wall
    pos, radii, speeds = tc.obstacle_positions(scenario, times)
    want = brute_force_reflect(spec["center"], spec["velocity"], 0.5, bounds, times)
    np.testing.assert_allclose(pos[:, 0], want, atol=1e-6)
    assert radii.tolist() == [0.5] and speeds[0] == pytest.approx(math.hypot(3.0, -1.7))
    # The disk stays inside the bounds throughout.
    assert np.all(pos[:, 0] >= 0.5 - 1e-12) and np.all(pos[:, 0, 0] <= 9.5 + 1e-12)
    assert np.all(pos[:, 0, 1] <= 5.5 + 1e-12)


def test_reflection_hand_computed():
    # Along x in [0, 10], r = 1, so the centre moves in [1, 9], from 8 at 2 m/s:
    # t = 0.5 -> 9 (the wall), t = 1 -> 8, t = 4.5 -> 1 (the other wall), t = 5 -> 2.
    scenario = {
        "bounds": [0, 0, 10, 10],
        "moving_obstacles": [{"center": [8, 5], "radius": 1, "velocity": [2, 0]}],
    }
    pos, _, _ = tc.obstacle_positions(scenario, [0, 0.5, 1, 4.5, 5])
    np.testing.assert_allclose(pos[:, 0, 0], [8, 9, 8, 1, 2], atol=1e-12)
    np.testing.assert_allclose(pos[:, 0, 1], 5)


def test_waypoint_loop_hand_computed():
    # A 4 x 2 rectangle, perimeter 12, at 2 m/s: a lap takes 6 s.
    w = [[0, 0], [4, 0], [4, 2], [0, 2]]
    scenario = {
        "bounds": [-1, -1, 10, 10],
        "moving_obstacles": [{"radius": 0.3, "waypoints": w, "speed": 2.0}],
    }
    pos, radii, speeds = tc.obstacle_positions(scenario, [0, 1, 2, 2.5, 4, 5.5, 6, 7])
    want = [[0, 0], [2, 0], [4, 0], [4, 1], [2, 2], [0, 1], [0, 0], [2, 0]]
    np.testing.assert_allclose(pos[:, 0], want, atol=1e-12)
    assert radii[0] == 0.3 and speeds[0] == 2.0


def test_moving_obstacle_tracks_and_a_node_that_waits_for_one():
    # An obstacle sweeps along y = 5 from x = 1 to 9 and back (period 8 s at 2 m/s); a node
    # that crosses y = 5 at x = 5 when the obstacle is there collides, one that waits does not.
    scenario = {
        "bounds": [0, 0, 10, 10],
        "moving_obstacles": [{"center": [1, 5], "radius": 1, "velocity": [2, 0]}],
        "obstacles": [],
    }
    times = np.linspace(0, 8, 161)  # obstacle at x = 5 at t = 2 and t = 6
    (track,) = tc.moving_obstacle_tracks(scenario, times)
    assert track[2] == 1.0 and track[3] == 2.0
    hit = line_track((5, 2), (5, 8), 0, 4, 161)  # at (5, 5) at t = 2
    assert tc.check_tracks([hit, track], pairs="first")
    late = line_track((5, 2), (5, 8), 3, 5, 161)  # at (5, 5) at t = 4: obstacle at x = 9
    assert tc.check_tracks([late, track], pairs="first") == []


def test_static_disks_from_a_scenario():
    scenario = {
        "bounds": [0, 0, 10, 10],
        "obstacles": [{"type": "circle", "center": [5, 5], "radius": 1.5}],
        "static_nodes": {"radius": 0.1, "positions": [[1, 1], [2, 2]]},
        "mobile_nodes": {"radius": 0.2, "positions": [[8, 8]]},
    }
    np.testing.assert_allclose(
        tc.static_disks(scenario), [[5, 5, 1.5], [1, 1, 0.1], [2, 2, 0.1], [8, 8, 0.2]]
    )


def test_bad_motion_specs_name_the_field():
    with pytest.raises(ValueError, match=r"moving_obstacles\[0\]\.speed"):
        tc.obstacle_positions(
            {"bounds": [0, 0, 1, 1], "moving_obstacles": [{"radius": 0.1, "waypoints": [[0, 0]]}]},
            [0.0],
        )
    with pytest.raises(ValueError, match=r"moving_obstacles\[0\]\.center"):
        tc.obstacle_positions(
            {
                "bounds": [0, 0, 1, 1],
                "moving_obstacles": [{"center": [0, 0], "radius": 0.1, "velocity": [1, 0]}],
            },
            [0.0],
        )


def test_never_misses_a_contact_that_dense_sampling_finds():
    # Oracle: the true motions, sampled every millisecond. Track a runs round a circle at
    # constant speed (so it is off the chord between its samples), track b on a straight line;
    # each is given to the check only at its own sparse, unaligned sample times. Whenever the
    # true motions overlap, the check must say so (soundness); and it must not cry wolf when
    # they stay apart by more than its stated slack.
    rng = np.random.default_rng(7)
    dense = np.linspace(0.0, 10.0, 10001)
    missed, false_alarms, contacts = [], [], 0
    for case in range(300):
        c, rad, w = rng.uniform(-2, 2, 2), rng.uniform(1, 3), rng.uniform(0.2, 1.0)
        phase = rng.uniform(0, 2 * np.pi)

        def circle(t, c=c, rad=rad, w=w, phase=phase):
            a = phase + w * t
            return np.column_stack([c[0] + rad * np.cos(a), c[1] + rad * np.sin(a)])

        p0, vel = rng.uniform(-4, 4, 2), rng.uniform(-1, 1, 2)

        def line(t, p0=p0, vel=vel):
            return p0 + t[:, None] * vel

        ra, rb = rng.uniform(0.1, 0.5), rng.uniform(0.1, 0.5)
        ta = np.sort(np.concatenate([[0.0, 10.0], rng.uniform(0, 10, rng.integers(5, 30))]))
        tb = np.sort(np.concatenate([[0.0, 10.0], rng.uniform(0, 10, rng.integers(5, 30))]))
        ta, tb = np.unique(ta), np.unique(tb)
        va, vb = rad * w, float(np.hypot(*vel))
        got = tc.check_tracks([(ta, circle(ta), ra, va), (tb, line(tb), rb, vb)])
        gap = np.linalg.norm(circle(dense) - line(dense), axis=1) - ra - rb
        contacts += bool(gap.min() < 0)
        if gap.min() < 0 and not got:
            missed.append(case)
        # Slack: half the distance both could travel in the longest interval, plus the
        # interpolation error bound of the union grid.
        slack = (va + vb) * max(np.diff(ta).max(), np.diff(tb).max())
        if gap.min() > slack and got:
            false_alarms.append(case)
    assert contacts > 30  # the cases do exercise contacts
    assert missed == []
    assert false_alarms == []


def _static_one_pass(t, xy, r, v, disks):
    """The static-disk bound over every sample and every disk at once (no chunks, no
    skipping): what the chunked check must report exactly."""
    out = []
    d = np.sqrt(((xy[:, None, :] - disks[None, :, :2]) ** 2).sum(axis=2))
    gap = d - disks[None, :, 2] - r
    if len(t) > 1:
        gap = (gap[:-1] + gap[1:] - (v * np.diff(t))[:, None]) / 2.0
    for c in np.flatnonzero(np.any(gap < 0, axis=0)):
        out += tc._spans(t, gap[:, c], "static", 0, int(c))
    return out


@pytest.mark.parametrize("seed", range(6))
def test_chunked_static_check_reports_what_one_pass_over_everything_does(seed):
    rng = np.random.default_rng(seed)
    for trial in range(60):
        n, m = int(rng.integers(1, 1300)), int(rng.integers(1, 300))
        t = np.cumsum(rng.uniform(0.001, 0.1, n))
        xy = np.cumsum(rng.normal(0, 0.3, (n, 2)), axis=0)
        disks = np.column_stack([rng.uniform(-10, 10, (m, 2)), rng.uniform(0, 2, m)])
        v = rng.uniform(0, 5, max(n - 1, 0)) if trial % 2 else np.full(max(n - 1, 0), 3.0)
        r = float(rng.uniform(0, 1))
        want = _static_one_pass(t, xy, r, v, disks)
        got = tc.check_tracks([(t, xy, r, v)], static_disks=disks, pairs="none")
        assert [(c.j, c.t0, c.t1) for c in got] == [(c.j, c.t0, c.t1) for c in want]
        low = [c.lower_bound_clearance for c in got]
        assert low == pytest.approx([c.lower_bound_clearance for c in want], abs=1e-12)
