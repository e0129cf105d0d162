use super::corner::CornerQueries;
use super::tighten::tighten_with;
use crate::geometry::{Point, Real};
use crate::path::polyline_length;
use std::collections::HashSet;

/// Corners that lengthen the path over the straight line between their neighbours by less than
/// this fraction of its length are not bridged.
const MIN_GAIN: Real = 1e-4;
/// Sweeps over the corners at most.
const MAX_SWEEPS: usize = 3;
/// Detours at most in the repair of one bridge, and how deeply they nest.
const MAX_DETOURS: usize = 12;
const MAX_DEPTH: usize = 6;
/// Corners kept fixed on either side of a candidate's new stretch while it is tightened.
const WINDOW: usize = 2;

/// Move a tightened path into a shorter homotopy class, by passing groups of obstacles on
/// their other side.
///
/// Tightening only slides corners toward tangency, so it keeps the side on which the search
/// happened to pass each obstacle; its flips change the side of the obstacles inside one
/// corner's triangle, but not of an obstacle group that reaches beyond it (the far gap of a
/// wall, a node passed the long way because the neighbouring corner sits where the old class
/// put it). For each corner `v`, and each pair of consecutive corners that turn the same way
/// (one group wrapped by two corners), between `a` and `b`:
///
/// 1. the corners are removed and `a`–`b` bridged around the first obstacle group it meets, on each
///    side in turn ([`CornerQueries::detours`]: one corner tangent to the group);
/// 2. the bridge's legs are repaired the same way, around each group they still meet, the
///    shorter side first, until every leg is free (at most 12 detours, nested 6 deep);
/// 3. a bridge that makes the path shorter as it stands (its corners still where the old
///    class put them) is checked leg by leg, tightened (without flips: the bridge chose the
///    sides) with the two corners on either side of it, and kept.
///
/// Sweeps over the corners repeat while one improves the path (3 at most), each corner
/// between the same neighbours tried once. Never lengthens the path, keeps its end points,
/// and only ever adds free segments. A checker that offers no detours leaves the path as it
/// is. Returns the path and whether it changed.
///
/// Cost: per corner, the detours of its bridges and their repairs (a segment query and one
/// obstacle group's size each) and, for the few bridges that shorten the path, one local
/// tightening.
pub fn escape<C: CornerQueries + ?Sized>(checker: &C, path: &[Point]) -> (Vec<Point>, bool) {
    let mut best = path.to_vec();
    let mut len = polyline_length(&best);
    let mut changed = false;
    // A corner tried once between the same neighbours gives the same answer: whether its
    // bridges beat the path does not depend on the rest of the path.
    let mut tried = HashSet::new();
    for _ in 0..MAX_SWEEPS {
        let mut improved = false;
        let mut i = 1;
        while i + 1 < best.len() {
            match improve_at(checker, &best, i, len, &mut tried) {
                Some(better) => {
                    best = better;
                    len = polyline_length(&best);
                    improved = true;
                }
                None => i += 1,
            }
        }
        if !improved {
            break;
        }
        changed = true;
    }
    if changed {
        collapse_close(checker, &mut best);
    }
    (best, changed)
}

/// Corners closer together than this (metres) are one bend to a robot: two tangents round a
/// small disk a few millimetres apart leave the smoother a sliver of a line between two
/// curves, which a tracker cannot follow.
const CLOSE: Real = 0.05;

/// Replace each pair of corners closer than [`CLOSE`] by one corner, when its legs are free:
/// either of the two or where the outer legs meet, whichever leaves the shorter path.
fn collapse_close<C: CornerQueries + ?Sized>(checker: &C, p: &mut Vec<Point>) {
    let mut i = 1;
    while i + 2 < p.len() {
        if p[i].dist(p[i + 1]) >= CLOSE {
            i += 1;
            continue;
        }
        let (a, b) = (p[i - 1], p[i + 2]);
        // Where the outer legs meet, when they do ahead of both.
        let (d1, d3) = (p[i] - a, b - p[i + 1]);
        let det = d1.cross(d3);
        let meet = (det.abs() > 1e-15)
            .then(|| {
                let t = (p[i + 1] - p[i]).cross(d3) / det;
                let u = d1.cross(p[i + 1] - p[i]) / det;
                (t >= 0.0 && u >= 0.0).then(|| p[i] + d1 * t)
            })
            .flatten();
        let keep = [Some(p[i]), Some(p[i + 1]), meet]
            .into_iter()
            .flatten()
            .filter(|&v| checker.segment_free(a, v) && checker.segment_free(v, b))
            .min_by(|&u, &v| (a.dist(u) + u.dist(b)).total_cmp(&(a.dist(v) + v.dist(b))));
        match keep {
            Some(v) => {
                p.splice(i..i + 2, [v]);
            }
            None => i += 1,
        }
    }
}

/// Whether the two corners of `p[0..4]` turn the same way.
fn same_turn(p: &[Point]) -> bool {
    let turn = |a: Point, v: Point, b: Point| (v - a).cross(b - v);
    turn(p[0], p[1], p[2]) * turn(p[1], p[2], p[3]) > 0.0
}

/// Points of a path, bit for bit, as a key.
fn key(run: &[Point]) -> Vec<u64> {
    run.iter()
        .flat_map(|p| [p.x.to_bits(), p.y.to_bits()])
        .collect()
}

/// The shortest of the paths that replace corner `best[i]` (or it and the next, when both turn
/// the same way) by a bridge of detours and tighten it, when one is shorter than `len`.
fn improve_at<C: CornerQueries + ?Sized>(
    checker: &C,
    best: &[Point],
    i: usize,
    len: Real,
    tried: &mut HashSet<Vec<u64>>,
) -> Option<Vec<Point>> {
    let n = best.len();
    let mut found: Option<(Real, Vec<Point>)> = None;
    for k in 1..=2 {
        // A pair only when both corners turn the same way: one group wrapped by two corners
        // (a wide corner split for the smoother), which a bridge must pass whole.
        if i + k >= n || (k == 2 && !same_turn(&best[i - 1..=i + 2])) {
            break;
        }
        if !tried.insert(key(&best[i - 1..=i + k])) {
            continue;
        }
        let (a, b) = (best[i - 1], best[i + k]);
        // A bridge must be shorter than the corners it replaces (and than the best so far),
        // and is no shorter than `a`–`b`: corners that bend the path by less than a hair
        // cannot gain enough to be worth a bridge.
        let run = polyline_length(&best[i - 1..=i + k]);
        if run - a.dist(b) <= MIN_GAIN * len {
            continue;
        }
        let bar = found.as_ref().map_or(len, |(l, _)| *l);
        for bridge in bridges(checker, a, b, run - (len - bar)) {
            let mut cand = Vec::with_capacity(n + bridge.len());
            cand.extend_from_slice(&best[..i]);
            cand.extend_from_slice(&bridge);
            cand.extend_from_slice(&best[i + k..]);
            let bar = found.as_ref().map_or(len, |(l, _)| *l);
            if polyline_length(&cand) >= bar {
                continue;
            }
            // Every leg of the bridge, by the checker's own segment query.
            let legs = &cand[i - 1..=i + bridge.len()];
            if !legs.windows(2).all(|s| checker.segment_free(s[0], s[1])) {
                continue;
            }
            // Tighten the new stretch with a few fixed corners around it.
            let lo = (i - 1).saturating_sub(WINDOW);
            let hi = (i + bridge.len() + WINDOW).min(cand.len() - 1);
            let (local, _) = tighten_with(checker, &cand[lo..=hi], 0);
            let mut t = Vec::with_capacity(cand.len());
            t.extend_from_slice(&cand[..lo]);
            t.extend_from_slice(&local);
            t.extend_from_slice(&cand[hi + 1..]);
            let lt = polyline_length(&t);
            if lt < bar * (1.0 - 1e-9) {
                found = Some((lt, t));
            }
        }
    }
    found.map(|(_, p)| p)
}

/// The corners of free paths from `a` to `b`, each shorter than `limit`, that first pass the
/// group of obstacles blocking `a`–`b` on its left, then on its right, their legs repaired:
/// the empty bridge when `a`–`b` is free; a side is left out when no repair within the limits
/// frees every leg. A detour never shortens a leg (the triangle inequality), so a side is
/// given up as soon as its length so far reaches `limit`.
fn bridges<C: CornerQueries + ?Sized>(
    checker: &C,
    a: Point,
    b: Point,
    limit: Real,
) -> Vec<Vec<Point>> {
    let Some(sides) = checker.detours(a, b) else {
        return vec![Vec::new()];
    };
    let mut out = Vec::new();
    for t in sides.into_iter().flatten() {
        let mut slack = limit - a.dist(t) - t.dist(b);
        if slack <= 0.0 {
            continue;
        }
        let mut corners = Vec::new();
        let mut budget = MAX_DETOURS;
        let mut repair = |p, q, corners: &mut Vec<Point>| {
            repair(checker, p, q, MAX_DEPTH, &mut budget, &mut slack, corners)
        };
        if repair(a, t, &mut corners) && {
            corners.push(t);
            repair(t, b, &mut corners)
        } {
            out.push(corners);
        }
    }
    out
}

/// Append to `out` the corners of a path from `a` to `b` (neither end included) whose legs
/// meet no obstacle group and that is longer than `a`–`b` by less than `slack` (which it
/// spends): none when `a`–`b` is free, else a detour around the first group blocking it, the
/// shorter side first, its legs repaired in turn.
fn repair<C: CornerQueries + ?Sized>(
    checker: &C,
    a: Point,
    b: Point,
    depth: usize,
    budget: &mut usize,
    slack: &mut Real,
    out: &mut Vec<Point>,
) -> bool {
    let Some(sides) = checker.detours(a, b) else {
        return true;
    };
    if depth == 0 || *budget == 0 {
        return false;
    }
    *budget -= 1;
    let direct = a.dist(b);
    let mut sides: Vec<(Real, Point)> = sides
        .into_iter()
        .flatten()
        .map(|t| (a.dist(t) + t.dist(b) - direct, t))
        .filter(|&(extra, _)| extra < *slack)
        .collect();
    sides.sort_by(|x, y| x.0.total_cmp(&y.0));
    let (mark, left) = (out.len(), *slack);
    for (extra, t) in sides {
        *slack = left - extra;
        if repair(checker, a, t, depth - 1, budget, slack, out) && {
            out.push(t);
            repair(checker, t, b, depth - 1, budget, slack, out)
        } {
            return true;
        }
        out.truncate(mark);
    }
    *slack = left;
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Aabb, Disk};
    use crate::postprocess::tighten;
    use crate::world::{CollisionChecker, DiskWorld};

    #[test]
    fn a_path_through_the_far_gap_of_a_wall_moves_to_the_near_one() {
        // A wall of overlapping disks at x = 50 with gaps at y = 40 and y = 80, start and goal
        // below the near gap. The loose path goes through the far gap.
        let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(100.0, 100.0));
        let disks: Vec<Disk> = (0..=50)
            .map(|i| 2.0 * i as Real)
            .filter(|&y| !(36.0..=44.0).contains(&y) && !(76.0..=84.0).contains(&y))
            .map(|y| Disk::new(Point::new(50.0, y), 1.5))
            .collect();
        let w = DiskWorld::new(bounds, disks, 0.0);
        let (s, g) = (Point::new(10.0, 20.0), Point::new(90.0, 40.0));
        let far = [s, Point::new(50.0, 80.0), g];
        assert!(far.windows(2).all(|q| w.segment_free(q[0], q[1])));
        let (tight, _) = tighten(&w, &far);
        let (out, changed) = escape(&w, &tight);
        assert!(changed, "{tight:?}");
        assert!(out.windows(2).all(|q| w.segment_free(q[0], q[1])));
        assert_eq!((out[0], *out.last().unwrap()), (s, g));
        // Through the near gap, round the top of the disk below it (centre (50, 34)).
        let lip = Point::new(50.0, 35.5);
        let near = s.dist(lip) + lip.dist(g);
        let l = polyline_length(&out);
        assert!(
            l < near * 1.005 && l > near * 0.99,
            "{l} vs {near}: {out:?}"
        );
    }
}
