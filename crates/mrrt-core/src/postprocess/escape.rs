use super::corner::CornerQueries;
use super::tighten::tighten;
use crate::geometry::{Point, Real};
use crate::path::polyline_length;

/// Longest run of consecutive corners replaced at once.
const MAX_CHAIN: usize = 3;
/// Sweeps over the corners at most.
const MAX_SWEEPS: usize = 3;
/// A candidate is tightened only when, before tightening, it is no longer than the path by
/// more than this fraction: its corners still sit where the old class put them, and
/// relaxing them recovers about this much.
const SLACK: Real = 0.02;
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
/// wall, a node the path went round the long way because a neighbouring corner was placed for
/// the old class). For each run of one to three consecutive corners `v_i..v_j`, between `a`
/// and `b`:
///
/// 1. the run is removed and `a`–`b` bridged around the first obstacle group it meets, on
///    each side in turn ([`CornerQueries::detour`]: one corner tangent to the group);
/// 2. the bridge's legs are repaired the same way, around each group they still meet, the
///    shorter side first, until every leg is free (at most 12 detours, nested 6 deep);
/// 3. a bridge no longer than the path by more than 2 % is tightened with the two corners on
///    either side of it, and kept when the result is shorter than the path.
///
/// Sweeps over all runs repeat while one improves the path (3 at most); a last tightening of
/// the whole path settles the corners next to the changes. Never lengthens the path, keeps
/// its end points, and only ever adds free segments (each bridge leg is checked). A checker
/// that offers no detours leaves the path as it is. Returns the path and whether it changed.
///
/// Cost: per run, two detours and their repairs (a segment query and one cluster's size
/// each) and, for the few bridges that pass the 2 % test, one local tightening.
pub fn escape<C: CornerQueries + ?Sized>(checker: &C, path: &[Point]) -> (Vec<Point>, bool) {
    let mut best = path.to_vec();
    let mut len = polyline_length(&best);
    let mut changed = false;
    for _ in 0..MAX_SWEEPS {
        let mut improved = false;
        let mut i = 1;
        while i + 1 < best.len() {
            match improve_at(checker, &best, i, len) {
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
    if !changed {
        return (path.to_vec(), false);
    }
    let (settled, _) = tighten(checker, &best);
    if polyline_length(&settled) < len {
        best = settled;
    }
    (best, true)
}

/// The shortest of the paths that replace a run of corners starting at `best[i]` by a bridge
/// of detours and tighten it, when one is shorter than `len`.
fn improve_at<C: CornerQueries + ?Sized>(
    checker: &C,
    best: &[Point],
    i: usize,
    len: Real,
) -> Option<Vec<Point>> {
    let n = best.len();
    let mut found: Option<(Real, Vec<Point>)> = None;
    for k in 1..=MAX_CHAIN {
        if i + k >= n {
            break;
        }
        let (a, b) = (best[i - 1], best[i + k]);
        for left in [true, false] {
            let Some(bridge) = bridge(checker, a, b, left) else {
                continue;
            };
            let mut cand = Vec::with_capacity(n + bridge.len());
            cand.extend_from_slice(&best[..i]);
            cand.extend_from_slice(&bridge);
            cand.extend_from_slice(&best[i + k..]);
            let raw = polyline_length(&cand);
            let bar = found.as_ref().map_or(len, |(l, _)| *l);
            if raw >= bar * (1.0 + SLACK) {
                continue;
            }
            // Tighten the new stretch with a few fixed corners around it.
            let lo = (i - 1).saturating_sub(WINDOW);
            let hi = (i + bridge.len() + WINDOW).min(cand.len() - 1);
            let (local, _) = tighten(checker, &cand[lo..=hi]);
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

/// The corners of a free path from `a` to `b` that first passes the group of obstacles
/// blocking `a`–`b` on the side `left` asks for, then repairs its legs (none when `a`–`b` is
/// free); `None` when no repair within the limits frees every leg.
fn bridge<C: CornerQueries + ?Sized>(
    checker: &C,
    a: Point,
    b: Point,
    left: bool,
) -> Option<Vec<Point>> {
    if checker.segment_free(a, b) {
        return left.then(Vec::new);
    }
    let t = checker.detour(a, b, left)?;
    let mut out = Vec::new();
    let mut budget = MAX_DETOURS;
    (repair(checker, a, t, MAX_DEPTH, &mut budget, &mut out) && {
        out.push(t);
        repair(checker, t, b, MAX_DEPTH, &mut budget, &mut out)
    })
    .then_some(out)
}

/// Append to `out` the corners of a free path from `a` to `b` (neither end included): none
/// when `a`–`b` is free, else a detour around the first group blocking it, the shorter side
/// first, its legs repaired in turn.
fn repair<C: CornerQueries + ?Sized>(
    checker: &C,
    a: Point,
    b: Point,
    depth: usize,
    budget: &mut usize,
    out: &mut Vec<Point>,
) -> bool {
    if checker.segment_free(a, b) {
        return true;
    }
    if depth == 0 || *budget == 0 {
        return false;
    }
    *budget -= 1;
    let mut sides: Vec<(Real, Point)> = [true, false]
        .into_iter()
        .filter_map(|left| checker.detour(a, b, left))
        .map(|t| (a.dist(t) + t.dist(b), t))
        .collect();
    sides.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mark = out.len();
    for (_, t) in sides {
        if repair(checker, a, t, depth - 1, budget, out) && {
            out.push(t);
            repair(checker, t, b, depth - 1, budget, out)
        } {
            return true;
        }
        out.truncate(mark);
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Aabb, Disk};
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
        assert!(changed);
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
