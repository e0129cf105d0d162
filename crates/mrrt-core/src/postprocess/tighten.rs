use super::corner::{CornerQueries, Scoped};
use super::prune::prune;
use crate::geometry::{Point, Real};
use crate::path::polyline_length;

/// Rounds of corner cutting at most (checkers that cannot relax corners).
const MAX_ROUNDS: usize = 8;
/// Stop when a round shortens the path by less than this fraction of its length. Each round
/// near an obstacle doubles the vertices that approximate its arc while the gain falls about
/// fourfold; past this point the smoother, not more vertices, is what shortens the path.
const REL_TOL: Real = 1e-5;

/// Passes of corner relaxation at most.
const MAX_PASSES: usize = 40;
/// Rounds of flipping corners to the other side of their obstacle at most.
const MAX_FLIPS: usize = 4;
/// Stop relaxing when a pass shortens the path by less than this fraction of its length.
const RELAX_TOL: Real = 1e-9;
/// A corner that moves less than this (metres) does not wake its neighbours.
const MOVE_TOL: Real = 1e-6;

/// Tighten a free polyline toward the locally shortest path.
///
/// Greedy node deletion leaves every vertex on a tree node, up to a step length away from
/// where the shortest path bends. When the checker relaxes corners exactly
/// ([`CornerQueries::relaxes_corners`], as the disk world does):
///
/// 1. each corner in turn moves to where its two legs are tangent to the obstacles it goes
///    around ([`CornerQueries::relax_corner`]), and a corner whose neighbours see each other
///    is deleted; passes repeat until one gains less than 1e-9 of the length;
/// 2. consecutive corners that wrap the same obstacle (which stall those passes) are merged
///    where their outer legs meet, and relaxed again;
/// 3. each corner, and each pair of consecutive corners, tries one corner on the other side of
///    the obstacles inside its polygon ([`CornerQueries::flip_chain`]: a change of homotopy
///    class, kept when its legs are free and the path shorter), relaxing after each round;
/// 4. a corner that still turns by more than a right angle is split by the chamfer that
///    touches its obstacle ([`CornerQueries::chamfer_limit`]) and relaxed again, so the
///    smoother never rounds one very sharp corner;
/// 5. a last greedy deletion (§3.4) takes any long shortcut the moves opened.
///
/// The result circumscribes the arcs of the locally shortest path, about one vertex per
/// obstacle wrapped.
///
/// Other checkers get rounds of corner cutting instead: each corner `v` (between `a` and `b`)
/// is cut by the largest free chamfer toward `a` and the midpoint of `v`–`b`, the path is
/// pruned again, rounds stop when the length improves by less than 1e-5 of itself or after 8,
/// and consecutive corners turning the same way are merged where their tangent lines meet.
///
/// Never lengthens the path, keeps the end points, and only ever adds free segments; only the
/// flips change the side on which an obstacle is passed. Returns the path and whether it
/// changed.
///
/// Cost: a few passes of one local, exact query per corner.
pub fn tighten<C: CornerQueries + ?Sized>(checker: &C, path: &[Point]) -> (Vec<Point>, bool) {
    tighten_with(checker, path, MAX_FLIPS)
}

/// [`tighten`] with at most `flips` rounds of flips (stage 3; none when 0).
pub(super) fn tighten_with<C: CornerQueries + ?Sized>(
    checker: &C,
    path: &[Point],
    flips: usize,
) -> (Vec<Point>, bool) {
    if path.len() <= 2 {
        // No corner: nothing to tighten (an empty or one-point path included).
        return (path.to_vec(), false);
    }
    if !checker.relaxes_corners() {
        return cut_rounds(checker, path);
    }
    let len0 = polyline_length(path);
    let mut cur = path.to_vec();
    // Relaxing keeps every corner in the hull of the path: one short list of the obstacles
    // there serves every stage that stays inside (rebuilt when merges or flips leave it).
    let mut q = Scoped::new(checker, &cur);
    // After the first relaxation, a stage re-relaxes only the corners it changed (and their
    // neighbours), and a flip round retries only the chains that changed since the last one:
    // a query on unchanged points would give the same answer.
    let all = vec![true; cur.len()];
    let mut pending = relax(&q, &mut cur, all);
    let mut settled = Snapshot::new(&cur, &pending);
    // Corners that share an obstacle stall the passes (each is optimal given the other):
    // merge them where their outer legs meet, relax again.
    let merged = merge_tangents(checker, &cur);
    if merged.len() < cur.len() {
        cur = merged;
        q.refresh(&cur);
        let dirty = settled.dirty(&cur);
        pending = relax(&q, &mut cur, dirty);
        settled = Snapshot::new(&cur, &pending);
    }
    // A corner around one obstacle may be shorter on its other side: flip, relax, again.
    let mut tried: Option<Snapshot> = None;
    for _ in 0..flips {
        let mut flipped = false;
        q.refresh(&cur);
        let start = Snapshot::new(&cur, &[]);
        // Chains of one, then two corners (a cluster wrapped by two corners flips whole).
        for k in 1..=2 {
            let mut i = 1;
            while i + k < cur.len() {
                let seen = tried
                    .as_ref()
                    .is_some_and(|t| t.has_run(&cur[i - 1..=i + k]));
                if !seen {
                    if let Some(x) = q.flip_chain(cur[i - 1], &cur[i..i + k], cur[i + k]) {
                        cur.splice(i..i + k, [x]);
                        flipped = true;
                    }
                }
                i += 1;
            }
        }
        tried = Some(start);
        if !flipped {
            break;
        }
        q.refresh(&cur);
        let dirty = settled.dirty(&cur);
        pending = relax(&q, &mut cur, dirty);
        settled = Snapshot::new(&cur, &pending);
    }
    if split_wide(checker, &mut cur) {
        q.refresh(&cur);
        let dirty = settled.dirty(&cur);
        relax(&q, &mut cur, dirty);
    }
    let (cur, _) = prune(checker, &cur);
    if polyline_length(&cur) < len0 {
        (cur, true)
    } else {
        (path.to_vec(), false)
    }
}

/// Relaxation passes over the corners of `p` (see [`tighten`]), starting with the corners
/// marked in `dirty`; the corners still marked when the passes stop (rarely any: the last
/// pass gained less than 1e-9 of the length). A pass visits only the corners next to one that
/// moved (by more than a micrometre) or went in the pass before, so converged stretches of a
/// long path cost nothing.
fn relax<C: CornerQueries + ?Sized>(
    checker: &C,
    p: &mut Vec<Point>,
    mut dirty: Vec<bool>,
) -> Vec<bool> {
    for _ in 0..MAX_PASSES {
        let before = polyline_length(p);
        let mut next = vec![false; p.len()];
        let mut i = 1;
        while i + 1 < p.len() {
            if !dirty[i] {
                i += 1;
                continue;
            }
            match checker.relax_corner(p[i - 1], p[i], p[i + 1]) {
                Some(x) => {
                    if (x - p[i]).norm() > MOVE_TOL {
                        next[i - 1] = true;
                        next[i + 1] = true;
                    }
                    p[i] = x;
                    i += 1;
                }
                None if checker.segment_free(p[i - 1], p[i + 1]) => {
                    p.remove(i);
                    dirty.remove(i);
                    next.remove(i);
                    next[i - 1] = true;
                    next[i] = true;
                }
                None => i += 1,
            }
        }
        dirty = next;
        if !dirty.iter().any(|&d| d) || before - polyline_length(p) <= RELAX_TOL * before {
            break;
        }
    }
    dirty
}

/// A path as it was when relaxed, with the corners relaxation left pending: which corners of a
/// later path need relaxing again (those whose point or neighbours changed since, or that
/// were pending), and which runs of points are unchanged.
struct Snapshot {
    pts: Vec<Point>,
    pending: Vec<Point>,
}

impl Snapshot {
    fn new(p: &[Point], pending: &[bool]) -> Self {
        Self {
            pts: p.to_vec(),
            pending: p
                .iter()
                .zip(pending)
                .filter(|&(_, &d)| d)
                .map(|(&q, _)| q)
                .collect(),
        }
    }

    /// Whether `run` is a run of consecutive points of the snapshot.
    fn has_run(&self, run: &[Point]) -> bool {
        let n = run.len();
        self.pts
            .iter()
            .position(|&q| q == run[0])
            .is_some_and(|i| self.pts.get(i..i + n) == Some(run))
    }

    /// The corners of `p` to relax: pending ones, and those whose triangle is not one of the
    /// snapshot's.
    fn dirty(&self, p: &[Point]) -> Vec<bool> {
        let n = p.len();
        (0..n)
            .map(|j| {
                j > 0
                    && j + 1 < n
                    && (self.pending.contains(&p[j]) || !self.has_run(&p[j - 1..=j + 1]))
            })
            .collect()
    }
}

/// Split every corner that turns by more than a right angle by its largest free chamfer;
/// whether any was split.
fn split_wide<C: CornerQueries + ?Sized>(checker: &C, p: &mut Vec<Point>) -> bool {
    let mut out = Vec::with_capacity(p.len() + 4);
    let mut split = false;
    out.push(p[0]);
    for i in 1..p.len().saturating_sub(1) {
        let (a, v, b) = (p[i - 1], p[i], p[i + 1]);
        let (d1, d2) = (v - a, b - v);
        let turn = d1.cross(d2).atan2(d1.dot(d2)).abs();
        if turn > MAX_MERGED_TURN {
            // Toward the midpoints, so neighbouring chamfers never overlap.
            let (ma, mb) = (v.lerp(a, 0.5), v.lerp(b, 0.5));
            let s = checker.chamfer_limit(v, ma, mb);
            if s > 1e-6 {
                out.push(v.lerp(ma, s));
                out.push(v.lerp(mb, s));
                split = true;
                continue;
            }
        }
        out.push(v);
    }
    if p.len() > 1 {
        out.push(p[p.len() - 1]);
    }
    *p = out;
    split
}

/// Corner cutting for checkers without [`CornerQueries::relax_corner`].
fn cut_rounds<C: CornerQueries + ?Sized>(checker: &C, path: &[Point]) -> (Vec<Point>, bool) {
    let mut cur = path.to_vec();
    let mut len = polyline_length(&cur);
    let mut changed = false;
    for _ in 0..MAX_ROUNDS {
        if cur.len() <= 2 {
            break;
        }
        let cut = cut_corners(checker, &cur);
        let (next, _) = prune(checker, &cut);
        let next_len = polyline_length(&next);
        if next_len >= len - REL_TOL * len {
            if next_len < len {
                cur = next;
                changed = true;
            }
            break;
        }
        cur = next;
        len = next_len;
        changed = true;
    }
    if changed {
        // Merging moves vertices outward onto tangent-line intersections, which lengthens the
        // polyline a little; it is kept only while the result is no longer than the input.
        let merged = merge_tangents(checker, &cur);
        if polyline_length(&merged) <= polyline_length(path) {
            cur = merged;
        }
    }
    (cur, changed)
}

/// Largest deflection, radians, that one merged corner may take: beyond a right angle a corner
/// is better left as two, for the smoother.
const MAX_MERGED_TURN: Real = std::f64::consts::FRAC_PI_2;

/// Corner cutting leaves many short sides tangent to each obstacle it wraps (a polygon
/// circumscribing the arc). Where two consecutive corners `p_i`, `p_{i+1}` turn the same way,
/// replace them by the intersection `x` of the lines `p_{i-1} p_i` and `p_{i+1} p_{i+2}`
/// when the new sides are free and the merged turn stays under a right angle. The sides stay
/// on the tangent lines the cuts found, the vertex count falls to about one per obstacle
/// wrapped, and the smoother, which cuts every corner, recovers the length the merge adds.
fn merge_tangents<C: CornerQueries + ?Sized>(checker: &C, path: &[Point]) -> Vec<Point> {
    let mut p = path.to_vec();
    let mut i = 1;
    while i + 2 < p.len() {
        let (a, v, w, b) = (p[i - 1], p[i], p[i + 1], p[i + 2]);
        let (d1, d2, d3) = (v - a, w - v, b - w);
        let turn1 = d1.cross(d2);
        let turn2 = d2.cross(d3);
        let det = d1.cross(d3);
        let merged_turn = d1.cross(d3).atan2(d1.dot(d3)).abs();
        let mergeable = turn1 * turn2 > 0.0 && det * turn1 > 0.0 && merged_turn < MAX_MERGED_TURN;
        if mergeable {
            // x = v + t d1 = w − u d3, both t, u >= 0
            let t = (w - v).cross(d3) / det;
            let u = d1.cross(w - v) / det;
            if t >= 0.0 && u >= 0.0 {
                let x = v + d1 * t;
                if x.is_finite() && checker.segment_free(a, x) && checker.segment_free(x, b) {
                    p.splice(i..i + 2, [x]);
                    i = i.saturating_sub(1).max(1);
                    continue;
                }
            }
        }
        i += 1;
    }
    p
}

fn cut_corners<C: CornerQueries + ?Sized>(checker: &C, p: &[Point]) -> Vec<Point> {
    let n = p.len();
    let mut out = Vec::with_capacity(2 * n);
    out.push(p[0]);
    for i in 1..n - 1 {
        let a = *out.last().expect("out starts with the first point");
        let v = p[i];
        let b = if i + 2 == n {
            p[i + 1]
        } else {
            v.lerp(p[i + 1], 0.5)
        };
        let s = checker.chamfer_limit(v, a, b);
        if s <= 0.0 {
            out.push(v);
            continue;
        }
        let (x, y) = (v.lerp(a, s), v.lerp(b, s));
        if x != a {
            out.push(x);
        }
        out.push(y);
    }
    out.push(p[n - 1]);
    // The last corner's cut may end exactly on the goal.
    out.dedup();
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Aabb, Disk};
    use crate::world::{CollisionChecker, DiskWorld};

    #[test]
    fn wraps_a_disk_nearly_as_tight_as_the_exact_path() {
        // Start and goal on either side of one disk: the shortest path is two tangents and an
        // arc, of length 2 sqrt(d² − r²) + r (pi − 2 acos(r / d)) for distance d to the centre.
        let bounds = Aabb::new(Point::new(-20.0, -20.0), Point::new(20.0, 20.0));
        let r = 3.0;
        let w = DiskWorld::new(bounds, vec![Disk::new(Point::new(0.0, 0.0), r)], 0.0);
        let (s, g) = (Point::new(-10.0, 0.0), Point::new(10.0, 0.0));
        let d: Real = 10.0;
        let exact =
            2.0 * (d * d - r * r).sqrt() + r * (std::f64::consts::PI - 2.0 * (r / d).acos());
        // A loose path over the top.
        let loose = [
            s,
            Point::new(-6.0, 6.0),
            Point::new(0.0, 7.0),
            Point::new(6.0, 6.0),
            g,
        ];
        for q in loose.windows(2) {
            assert!(w.segment_free(q[0], q[1]));
        }
        let (t, changed) = tighten(&w, &loose);
        assert!(changed);
        let lt = polyline_length(&t);
        assert!(
            lt >= exact - 1e-9,
            "shorter than the exact optimum: {lt} < {exact}"
        );
        // The sides lie on the tangents of the exact path; merging leaves about one vertex per
        // wrapped obstacle (the circumscribed corner), within half a percent of the arc.
        assert!(lt <= exact * 1.005, "not tight: {lt} vs {exact}");
        assert!(t.len() <= 5, "{} vertices", t.len());
        assert!(lt <= polyline_length(&loose));
        assert_eq!((t[0], *t.last().unwrap()), (s, g));
        for q in t.windows(2) {
            assert!(w.segment_free(q[0], q[1]));
        }
    }
}
