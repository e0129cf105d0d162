//! Repair of corners that cannot meet the turning radius: change the polyline a little where
//! a corner is too sharp for its legs or too close to an obstacle, and smooth again.

use super::corner::CornerQueries;
use super::smooth::{smooth, CornerReport, SmoothOptions, Smoothed};
use super::SmoothMode;
use crate::geometry::{Point, Real};

/// Candidates a repair may try (each smoothed on its window), at most.
const MAX_ATTEMPTS: u32 = 40;
/// Whole-path smoothings a repair may spend on candidates that helped their window.
const MAX_FULL: u32 = 10;
/// Vertices either side of a corner in the window its candidates are judged on.
const WINDOW: usize = 2;
/// More infeasible corners than this and repair does not start: the polyline needs another
/// shape (tightened round an obstacle no wider than the turning circle, say), not local edits.
const MAX_BAD: usize = 12;

/// What [`smooth_with_repair`] did.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct RepairReport {
    /// Some corner was infeasible after plain smoothing (and a smoothing mode was on).
    pub needed: bool,
    /// The smoothing returned is curvature-feasible (`curvature_ok`).
    pub succeeded: bool,
    /// Candidate modifications tried (each smoothed once, on its window of the path).
    pub attempts: u32,
    /// The modifications kept, in order, e.g. `"split corner 3 at 1.2e0 m"`,
    /// `"move corner 5 out 5.0e-1 m"`; or why repair did not start (`"gave up: …"`).
    pub actions: Vec<String>,
}

/// How far a smoothing is from feasible: infeasible corners, of which sharp, the summed
/// relative curvature excess, then length.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Score {
    bad: usize,
    sharp: usize,
    excess: Real,
    length: Real,
}

impl Score {
    fn of(s: &Smoothed, r_min: Real) -> Score {
        let mut sc = Score {
            bad: 0,
            sharp: 0,
            excess: 0.0,
            length: s.length,
        };
        for c in s.corners.iter().filter(|c| !c.feasible) {
            sc.bad += 1;
            if c.curvature.is_finite() {
                sc.excess += (c.curvature * r_min - 1.0).max(0.0);
            } else {
                sc.sharp += 1;
            }
        }
        if !s.curvature_ok && sc.bad == 0 {
            sc.bad = usize::MAX; // a piece not free: never preferred
        }
        sc
    }
    /// Strictly closer to feasible.
    fn improves_on(&self, o: &Score) -> bool {
        (self.bad, self.sharp) < (o.bad, o.sharp)
            || ((self.bad, self.sharp) == (o.bad, o.sharp) && self.excess < o.excess * (1.0 - 1e-9))
    }
    /// Better for a choice among candidates: feasibility first, then length.
    fn beats(&self, o: &Score) -> bool {
        self.improves_on(o) || (!o.improves_on(self) && self.length < o.length)
    }
}

/// Smooth; when some corner is infeasible, repair the polyline and smooth again.
/// Returns the polyline actually smoothed, the smoothing, and what the repair did.
///
/// The repair works on one infeasible corner at a time, in path order, and tries, in this
/// order:
///
/// 0. **Merge**, for a corner with no free cut at all (the runs of vertices microns apart
///    that tightening leaves around an obstacle): the run of such corners, or the corner and
///    its neighbour across the shorter leg, becomes the point where the outer legs, extended,
///    meet, when both new legs are free.
/// 1. **Split** the corner: replace `S_i` by two points on its legs at distance `a`, joined by
///    a free chamfer. Each half turns by half the deflection `θ = π − α`, and the cut a turn
///    needs grows like `sin(θ/2)/cos²(θ/2)`, so the halves need much less than the whole
///    (`R sin(θ/4)/cos²(θ/4)` each). A few values of `a` are tried (a little more than the
///    smallest that leaves room for both halves, larger ones, fractions of the shorter leg).
///    Splitting the halves again on later rounds approximates an arc. A split only ever
///    shortens the polyline.
/// 2. **Move** the vertex outward along the corner's bisector (away from the obstacle inside
///    the turn), when both new legs are free: by multiples of the corner's shortfall
///    (required cut − largest free cut; tiny for a path wrapped tightly round a disk of radius
///    about `R`), then by `R/4 … R`. This lengthens the path.
///
/// Candidates are judged on a window of the polyline (two vertices either side of the points
/// they replace, smoothed as a path of its own); the best one that is strictly closer to feasible there
/// (fewer infeasible corners, fewer sharp ones, or less curvature excess; then shorter) is
/// smoothed in full and kept if the whole path improves too, and the next round starts from
/// it. Rounds stop when every corner is feasible, when no candidate helps, after 40 window
/// smoothings or after 10 full ones. Start and end never move, and every new segment is
/// checked free (so is every smoothed piece, by [`smooth`]).
///
/// The repaired path may be longer than the unrepaired smoothing: feasibility beats length.
/// When repair cannot reach feasibility it still returns its best polyline (fewest infeasible
/// corners), with `succeeded` false. Nothing is tried in mode `None`, or when smoothing is
/// already feasible (then the input is returned as is).
///
/// Repair takes on at most 12 infeasible corners; with more it does not start (and says so in
/// `actions`).
///
/// Cost: only when a corner is infeasible; at most 40 smoothings of windows of about 5
/// points and 10 of the whole path.
pub fn smooth_with_repair<C: CornerQueries + ?Sized>(
    checker: &C,
    path: &[Point],
    opts: &SmoothOptions,
) -> (Vec<Point>, Smoothed, RepairReport) {
    let first = smooth(checker, path, opts);
    if first.curvature_ok || opts.mode == SmoothMode::None || path.len() < 3 {
        let report = RepairReport {
            needed: false,
            succeeded: first.curvature_ok,
            attempts: 0,
            actions: Vec::new(),
        };
        return (path.to_vec(), first, report);
    }
    let r_min = opts.min_turn_radius.max(0.0);
    let mut report = RepairReport {
        needed: true,
        ..RepairReport::default()
    };
    let n_bad = first.corners.iter().filter(|c| !c.feasible).count();
    if n_bad > MAX_BAD {
        report.actions.push(format!(
            "gave up: {n_bad} infeasible corners, more than the {MAX_BAD} repair takes on"
        ));
        return (path.to_vec(), first, report);
    }
    let mut cur: Vec<Point> = path.to_vec();
    cur.dedup();
    let mut cur_s = smooth(checker, &cur, opts);
    let mut cur_score = Score::of(&cur_s, r_min);
    let mut full_runs = 0;
    'rounds: while !cur_s.curvature_ok && report.attempts < MAX_ATTEMPTS && full_runs < MAX_FULL {
        let bad: Vec<CornerReport> = cur_s
            .corners
            .iter()
            .filter(|c| !c.feasible)
            .cloned()
            .collect();
        for corner in &bad {
            for phase in [Action::Merge, Action::Split, Action::Move] {
                let mut best: Option<(Replace, Score, String)> = None;
                let mut base: Option<(usize, usize, Score)> = None;
                for (mid, what) in candidates(checker, &cur, &cur_s.corners, corner, phase, r_min) {
                    if report.attempts >= MAX_ATTEMPTS {
                        break;
                    }
                    report.attempts += 1;
                    // Judge it on its window: the replaced points and two more either side.
                    let (lo, hi) = (
                        mid.first.saturating_sub(WINDOW),
                        (mid.last + WINDOW).min(cur.len() - 1),
                    );
                    let base_sc = match base {
                        Some((l, h, sc)) if (l, h) == (lo, hi) => sc,
                        _ => {
                            let sc = Score::of(&smooth(checker, &cur[lo..=hi], opts), r_min);
                            base = Some((lo, hi, sc));
                            sc
                        }
                    };
                    let shifted = Replace {
                        first: mid.first - lo,
                        last: mid.last - lo,
                        points: mid.points.clone(),
                    };
                    let sc = Score::of(
                        &smooth(checker, &splice(&cur[lo..=hi], &shifted), opts),
                        r_min,
                    );
                    if sc.improves_on(&base_sc) && best.as_ref().is_none_or(|b| sc.beats(&b.1)) {
                        best = Some((mid, sc, what));
                    }
                }
                let Some((mid, _, what)) = best else { continue };
                if full_runs >= MAX_FULL {
                    break 'rounds;
                }
                full_runs += 1;
                let cand = splice(&cur, &mid);
                let s = smooth(checker, &cand, opts);
                let sc = Score::of(&s, r_min);
                if sc.improves_on(&cur_score) {
                    cur = cand;
                    cur_s = s;
                    cur_score = sc;
                    report.actions.push(what);
                    continue 'rounds;
                }
            }
        }
        break;
    }
    report.succeeded = cur_s.curvature_ok;
    if cur_score.improves_on(&Score::of(&first, r_min)) {
        (cur, cur_s, report)
    } else {
        report.actions.clear();
        (path.to_vec(), first, report)
    }
}

/// A modification: the points `first..=last` replaced by `points`.
#[derive(Clone, Debug)]
struct Replace {
    first: usize,
    last: usize,
    points: Vec<Point>,
}

/// `p` with the modification applied.
fn splice(p: &[Point], r: &Replace) -> Vec<Point> {
    let mut out = Vec::with_capacity(p.len() + r.points.len());
    out.extend_from_slice(&p[..r.first]);
    out.extend_from_slice(&r.points);
    out.extend_from_slice(&p[r.last + 1..]);
    out
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Action {
    Merge,
    Split,
    Move,
}

/// The replacements to try for the corner at `cur[corner.index]`, in a fixed order, each with
/// what it does.
fn candidates<C: CornerQueries + ?Sized>(
    checker: &C,
    cur: &[Point],
    all: &[CornerReport],
    corner: &CornerReport,
    action: Action,
    r_min: Real,
) -> Vec<(Replace, String)> {
    let mut out = Vec::new();
    let i = corner.index;
    if i == 0 || i + 1 >= cur.len() {
        return out;
    }
    let (prev, s, next) = (cur[i - 1], cur[i], cur[i + 1]);
    let (l_in, l_out) = (prev.dist(s), next.dist(s));
    let (Some(u_in), Some(u_out)) = ((prev - s).normalized(), (next - s).normalized()) else {
        return out;
    };
    let short = l_in.min(l_out);
    let sin_h = 0.5 * (u_in - u_out).norm();
    let alpha = 2.0 * sin_h.atan2(0.5 * (u_in + u_out).norm());
    let mut tried: Vec<Real> = Vec::new();
    let mut fresh = |x: Real, limit: Real| {
        let ok = x > 0.0 && x < limit && !tried.iter().any(|t| (t - x).abs() <= 1e-9 * limit);
        if ok {
            tried.push(x);
        }
        ok
    };
    let one = |points: Vec<Point>| Replace {
        first: i,
        last: i,
        points,
    };
    match action {
        Action::Merge => {
            // A corner with no free cut at all: with the run of such corners it belongs to
            // (vertices microns apart that a tightened arc leaves), or else with its neighbour
            // across the shorter leg, it becomes the point where the outer legs, extended, meet.
            if corner.max_cut > 0.0 {
                return out;
            }
            let stuck = |j: usize| all.iter().any(|c| c.index == j && c.max_cut <= 0.0);
            let (mut f, mut l) = (i, i);
            while f > 1 && stuck(f - 1) {
                f -= 1;
            }
            while l + 2 < cur.len() && stuck(l + 1) {
                l += 1;
            }
            if f == l {
                if l_in <= l_out && i >= 2 {
                    f = i - 1;
                } else if l_out < l_in && i + 2 < cur.len() {
                    l = i + 1;
                } else {
                    return out;
                }
            }
            let (a, b) = (cur[f - 1], cur[l + 1]);
            let (d1, d2) = (cur[f] - a, cur[l] - b);
            let den = d1.cross(d2);
            if den == 0.0 {
                return out;
            }
            // a + t d1 = b + u d2, both beyond the run's ends.
            let t = (b - a).cross(d2) / den;
            let u = (b - a).cross(d1) / den;
            let x = a + d1 * t;
            if t >= 1.0
                && u >= 1.0
                && x.dist(cur[f]) <= a.dist(b)
                && checker.segment_free(a, x)
                && checker.segment_free(x, b)
            {
                out.push((
                    Replace {
                        first: f,
                        last: l,
                        points: vec![x],
                    },
                    format!("merge corners {f} to {l}"),
                ));
            }
        }
        Action::Split => {
            if sin_h <= 0.0 {
                return out;
            }
            let q = 0.25 * (std::f64::consts::PI - alpha);
            let lo_half = r_min * q.sin() / (q.cos() * q.cos());
            let need = lo_half / sin_h;
            for a in [1.05 * need, 1.6 * need, 0.5 * short, 0.75 * short] {
                if !fresh(a, 0.999 * short) {
                    continue;
                }
                let (p, q) = (s + u_in * a, s + u_out * a);
                if checker.segment_free(p, q) {
                    out.push((one(vec![p, q]), format!("split corner {i} at {a:.3e} m")));
                }
            }
        }
        Action::Move => {
            let Some(n) = (-(u_in + u_out)).normalized() else {
                return out;
            };
            let short_by = (corner.required_cut - corner.max_cut).max(0.0);
            let scale = if r_min > 0.0 { r_min } else { 0.1 * short };
            let steps = [short_by, 4.0 * short_by, 0.25 * scale, scale];
            for b in steps {
                if !fresh(b, l_in.max(l_out)) {
                    continue;
                }
                let t = s + n * b;
                if checker.segment_free(prev, t) && checker.segment_free(t, next) {
                    out.push((one(vec![t]), format!("move corner {i} out {b:.3e} m")));
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Aabb, Disk};
    use crate::path::Piece;
    use crate::world::{CollisionChecker, DiskWorld};

    fn brute_free(disks: &[Disk], p: &Piece) -> bool {
        (0..=4000).all(|i| {
            let x = p.eval(i as Real / 4000.0);
            disks.iter().all(|d| x.dist(d.center) >= d.radius - 1e-9)
        })
    }

    // A sharp turn (about 17°) on 10 m legs with R_min = 1 m needs a 47 m cut; a disk just
    // outside the vertex stops the vertex from moving out, so the repair must split.
    #[test]
    fn sharp_corner_next_to_an_obstacle_is_repaired() {
        let bounds = Aabb::new(Point::new(-20.0, -20.0), Point::new(30.0, 30.0));
        let disks = vec![Disk::new(Point::new(11.5, 0.5), 1.0)];
        let w = DiskWorld::new(bounds, disks.clone(), 0.0);
        let path = [
            Point::new(0.0, 0.0),
            Point::new(10.0, 0.0),
            Point::new(0.0, 3.0),
        ];
        for p in path.windows(2) {
            assert!(w.segment_free(p[0], p[1]));
        }
        // (Paper mode cannot use a split: its sharpest half takes the whole chamfer.)
        {
            let mode = SmoothMode::Optimal;
            let opts = SmoothOptions {
                min_turn_radius: 1.0,
                mode,
            };
            let plain = smooth(&w, &path, &opts);
            assert!(!plain.curvature_ok && !plain.corners[0].feasible);
            let (poly, s, rep) = smooth_with_repair(&w, &path, &opts);
            assert!(rep.needed && rep.succeeded, "{mode:?}: {rep:?}");
            assert!(
                rep.actions.iter().any(|a| a.starts_with("split")),
                "{rep:?}"
            );
            assert!(s.curvature_ok && s.max_curvature <= 1.0 + 1e-9);
            assert_eq!((poly[0], *poly.last().unwrap()), (path[0], path[2]));
            assert_eq!(
                (s.pieces[0].start(), s.pieces.last().unwrap().end()),
                (path[0], path[2])
            );
            for p in &s.pieces {
                assert!(brute_free(&disks, p), "{p:?}");
            }
            for q in poly.windows(2) {
                assert!(w.segment_free(q[0], q[1]));
            }
        }
    }

    // A tight path over a small disk (radius 0.5 < R_min = 2): both legs tangent to it, so
    // the cut stops at the tangent points, far short of what the turn needs. No chamfer is free
    // (it would cross the disk); moving the vertex up gives the curve room.
    #[test]
    fn corner_wrapped_tightly_around_a_small_obstacle_is_moved_out() {
        let bounds = Aabb::new(Point::new(-20.0, -20.0), Point::new(20.0, 20.0));
        let rho: Real = 0.5;
        let disks = vec![Disk::new(Point::new(0.0, 0.0), rho)];
        let w = DiskWorld::new(bounds, disks.clone(), 0.0);
        let h = 10.0 * rho / (100.0 - rho * rho).sqrt() * (1.0 + 1e-12);
        let path = [
            Point::new(-10.0, 0.0),
            Point::new(0.0, h),
            Point::new(10.0, 0.0),
        ];
        for p in path.windows(2) {
            assert!(w.segment_free(p[0], p[1]), "{p:?}");
        }
        let opts = SmoothOptions {
            min_turn_radius: 2.0,
            mode: SmoothMode::Optimal,
        };
        let plain = smooth(&w, &path, &opts);
        assert!(
            !plain.curvature_ok && plain.corners[0].max_cut < 0.5 * plain.corners[0].required_cut,
            "{:?}",
            plain.corners
        );
        let (poly, s, rep) = smooth_with_repair(&w, &path, &opts);
        assert!(rep.succeeded, "{rep:?}");
        assert!(rep.actions.iter().any(|a| a.starts_with("move")), "{rep:?}");
        assert!(s.curvature_ok && s.max_curvature <= 0.5 * (1.0 + 1e-9));
        assert_eq!((poly[0], *poly.last().unwrap()), (path[0], path[2]));
        for p in &s.pieces {
            assert!(brute_free(&disks, p), "{p:?}");
        }
    }

    #[test]
    fn feasible_paths_are_left_alone() {
        let w = DiskWorld::new(
            Aabb::new(Point::new(0.0, 0.0), Point::new(20.0, 20.0)),
            vec![],
            0.0,
        );
        let path = [
            Point::new(1.0, 1.0),
            Point::new(10.0, 1.0),
            Point::new(10.0, 10.0),
        ];
        let opts = SmoothOptions {
            min_turn_radius: 1.0,
            mode: SmoothMode::Optimal,
        };
        let (poly, s, rep) = smooth_with_repair(&w, &path, &opts);
        assert_eq!(poly, path.to_vec());
        assert_eq!(s, smooth(&w, &path, &opts));
        assert_eq!(
            rep,
            RepairReport {
                needed: false,
                succeeded: true,
                attempts: 0,
                actions: vec![]
            }
        );
    }
}
