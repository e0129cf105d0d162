"""The core's closed-form Dubins paths against an independent solver.

The reference here finds every path of each word by root-finding in numpy, knowing only how
a car moves: for a CSC word, scan the first turn angle ``t`` and ask whether the line along
the heading reached there meets the point the last arc must start from (backed up from the
goal); for a CCC word, whether the middle circle reached after turning ``t`` touches the
goal's circle. Sign changes on a fine grid of ``t`` are refined by bisection and each path
is kept only if driving it forward lands on the goal. (The ``dubins`` package on PyPI does
not build on CPython 3.11: its shipped C was generated for older CPython internals.)
"""

from __future__ import annotations

import numpy as np
import pytest

from mrrt import _core

TAU = 2 * np.pi
GRID = 768
# word: signed turn of each piece (+1 left, -1 right, 0 straight)
WORDS = {
    "LSL": (1, 0, 1),
    "RSR": (-1, 0, -1),
    "LSR": (1, 0, -1),
    "RSL": (-1, 0, 1),
    "RLR": (-1, 1, -1),
    "LRL": (1, -1, 1),
}


def _drive(x, y, h, k, s, r):
    """The pose after ``s`` metres (backwards when negative) turning ``k`` at radius ``r``."""
    if k == 0:
        return x + s * np.cos(h), y + s * np.sin(h), h
    cx, cy = x - k * r * np.sin(h), y + k * r * np.cos(h)
    h2 = h + k * s / r
    return cx + k * r * np.sin(h2), cy - k * r * np.cos(h2), h2


def _residual(t, a, b, r, word):
    """For first turns ``t``: the function whose roots are the word's paths, and the lengths
    of the three pieces there."""
    k1, k2, k3 = WORDS[word]
    x1, y1, h1 = _drive(*a, k1, r * t, r)
    if k2 == 0:
        q = np.mod(k3 * (b[2] - h1), TAU)
        xb, yb, _ = _drive(*b, k3, -r * q, r)
        dx, dy = xb - x1, yb - y1
        cross = np.cos(h1) * dy - np.sin(h1) * dx
        along = np.cos(h1) * dx + np.sin(h1) * dy
        return cross, (r * t, along, r * q)
    # The middle circle after the first turn, and the goal's circle.
    mx, my = x1 - k2 * r * np.sin(h1), y1 + k2 * r * np.cos(h1)
    gx, gy = b[0] - k3 * r * np.sin(b[2]), b[1] + k3 * r * np.cos(b[2])
    f = ((mx - gx) ** 2 + (my - gy) ** 2) / (r * r) - 4.0
    # Round the middle circle to where it touches the goal's, then turn onto the goal heading.
    tx, ty = (mx + gx) / 2, (my + gy) / 2
    start, end = np.arctan2(y1 - my, x1 - mx), np.arctan2(ty - my, tx - mx)
    p = np.mod(k2 * (end - start), TAU)
    q = np.mod(k3 * (b[2] - h1 - k2 * p), TAU)
    return f, (r * t, r * p, r * q)


def reference_paths(a, b, r):
    """Each pose pair's shortest path of each word, by root-finding: a list of
    ``{word: length}``. ``a``, ``b``: (n, 3) arrays of poses; ``r``: (n,) radii."""
    n = len(r)
    out: list[dict[str, float]] = [{} for _ in range(n)]
    t = np.linspace(0.0, TAU, GRID + 1)[None, :]
    cols = [v[:, None] for v in (*a.T, *b.T, r)]
    pa, pb, pr = tuple(cols[0:3]), tuple(cols[3:6]), cols[6]
    for word in WORDS:
        f, _ = _residual(t, pa, pb, pr, word)
        pair, i = np.nonzero(f[:, :-1] * f[:, 1:] <= 0)
        lo, hi = t[0, i], t[0, i + 1]
        a1 = tuple(c[pair, 0] for c in cols[0:3])
        b1 = tuple(c[pair, 0] for c in cols[3:6])
        r1 = cols[6][pair, 0]
        f_lo, _ = _residual(lo, a1, b1, r1, word)
        for _ in range(60):
            mid = (lo + hi) / 2
            f_mid, _ = _residual(mid, a1, b1, r1, word)
            left = np.sign(f_mid) * np.sign(f_lo) <= 0
            hi = np.where(left, mid, hi)
            lo = np.where(left, lo, mid)
            f_lo = np.where(left, f_lo, f_mid)
        root = (lo + hi) / 2
        _, lengths = _residual(root, a1, b1, r1, word)
        # Keep a root if its line runs forward and driving the path lands on the goal.
        pose = a1
        for k, s in zip(WORDS[word], lengths):
            pose = _drive(*pose, k, s, r1)
        miss = np.hypot(pose[0] - b1[0], pose[1] - b1[1])
        turn = np.abs(np.angle(np.exp(1j * (pose[2] - b1[2]))))
        ok = (lengths[1] >= -1e-9) & (miss < 1e-6) & (turn < 1e-6)
        total = lengths[0] + lengths[1] + lengths[2]
        for j in np.nonzero(ok)[0]:
            k = int(pair[j])
            out[k][word] = min(out[k].get(word, np.inf), float(total[j]))
    return out


def _random_problems(seed: int, n: int):
    rng = np.random.default_rng(seed)
    a = np.column_stack([rng.uniform(-10, 10, (n, 2)), rng.uniform(-np.pi, np.pi, n)])
    b = np.column_stack([rng.uniform(-10, 10, (n, 2)), rng.uniform(-np.pi, np.pi, n)])
    return a, b, rng.uniform(0.2, 5.0, n)


def test_the_shortest_path_and_every_word_match_the_reference_solver():
    a, b, r = _random_problems(7, 2000)
    ref = reference_paths(a, b, r)
    for i in range(len(r)):
        ours = {w: length for w, length, _ in _core.dubins_paths(a[i], b[i], r[i])}
        assert set(ours) == set(ref[i]), (i, ours, ref[i])
        for w, length in ours.items():
            assert abs(length - ref[i][w]) < 1e-6 * (1 + length), (i, w, length, ref[i][w])
        word, length, pieces = _core.dubins_shortest(a[i], b[i], r[i])
        assert abs(length - min(ref[i].values())) < 1e-6 * (1 + length), (i, word)
        assert abs(sum(pieces) - length) < 1e-9 * (1 + length)
        assert length >= np.hypot(*(b[i, :2] - a[i, :2])) - 1e-9


def test_the_reference_solver_finds_a_known_path():
    # A U-turn at radius 2: half a circle to the left, 2 pi metres.
    (found,) = reference_paths(
        np.array([[0.0, 0.0, 0.0]]), np.array([[0.0, 4.0, np.pi]]), np.array([2.0])
    )
    assert abs(found["LSL"] - TAU) < 1e-9
    assert _core.dubins_shortest((0, 0, 0), (0, 4, np.pi), 2.0)[0] == "LSL"


def test_bad_poses_and_radii_are_parameter_errors():
    with pytest.raises(_core.ParameterError, match="radius"):
        _core.dubins_shortest((0, 0, 0), (1, 0, 0), 0.0)
    with pytest.raises(_core.ParameterError, match="goal"):
        _core.dubins_shortest((0, 0, 0), (1, float("nan"), 0), 1.0)
    with pytest.raises(_core.ParameterError, match="start"):
        _core.dubins_paths((0, 0), (1, 0, 0), 1.0)
