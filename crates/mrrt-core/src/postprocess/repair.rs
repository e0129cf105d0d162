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
    let mut repair = Repair::start(checker, path, opts, report);
    repair.run();
    let Repair {
        r_min,
        path: cur,
        smoothed,
        score,
        mut report,
        ..
    } = repair;
    report.succeeded = smoothed.curvature_ok;
    // The repaired polyline only when it is closer to feasible than the input.
    if score.improves_on(&Score::of(&first, r_min)) {
        (cur, smoothed, report)
    } else {
        report.actions.clear();
        (path.to_vec(), first, report)
    }
}

/// A repair in progress: the polyline so far, its smoothing and score, and the budget spent.
struct Repair<'a, C: ?Sized> {
    checker: &'a C,
    opts: &'a SmoothOptions,
    r_min: Real,
    path: Vec<Point>,
    smoothed: Smoothed,
    score: Score,
    /// Whole-path smoothings spent on candidates.
    full_runs: u32,
    report: RepairReport,
}

impl<'a, C: CornerQueries + ?Sized> Repair<'a, C> {
    /// Start from `path` without duplicate consecutive points.
    fn start(
        checker: &'a C,
        path: &[Point],
        opts: &'a SmoothOptions,
        report: RepairReport,
    ) -> Self {
        let r_min = opts.min_turn_radius.max(0.0);
        let mut path = path.to_vec();
        path.dedup();
        let smoothed = smooth(checker, &path, opts);
        let score = Score::of(&smoothed, r_min);
        Repair {
            checker,
            opts,
            r_min,
            path,
            smoothed,
            score,
            full_runs: 0,
            report,
        }
    }

    /// Rounds until every corner is feasible, no candidate helps, or the budget (window and
    /// whole-path smoothings) is spent.
    fn run(&mut self) {
        while !self.smoothed.curvature_ok
            && self.report.attempts < MAX_ATTEMPTS
            && self.full_runs < MAX_FULL
        {
            if !self.round() {
                break;
            }
        }
    }

    /// One round: the infeasible corners in path order, for each the phases merge, split,
    /// move; the first phase whose best window candidate also improves the whole path is kept.
    /// False when none is (or the budget of whole-path smoothings runs out): repair stops.
    fn round(&mut self) -> bool {
        let bad: Vec<CornerReport> = self
            .smoothed
            .corners
            .iter()
            .filter(|c| !c.feasible)
            .cloned()
            .collect();
        for corner in &bad {
            for phase in [Action::Merge, Action::Split, Action::Move] {
                let Some((mid, what)) = self.best_on_window(corner, phase) else {
                    continue;
                };
                if self.full_runs >= MAX_FULL {
                    return false;
                }
                if self.keep_if_better(&mid, what) {
                    return true;
                }
            }
        }
        false
    }

    /// The phase's candidate for `corner` that is strictly closer to feasible than the
    /// polyline on its window and best among those ([`Score::beats`]), with what it does.
    /// Each candidate judged spends one attempt.
    fn best_on_window(
        &mut self,
        corner: &CornerReport,
        phase: Action,
    ) -> Option<(Replace, String)> {
        let cands = candidates(
            self.checker,
            &self.path,
            &self.smoothed.corners,
            corner,
            phase,
            self.r_min,
        );
        let mut best: Option<(Replace, Score, String)> = None;
        // The unmodified window's score, for the window it was computed on.
        let mut base: Option<(usize, usize, Score)> = None;
        for (mid, what) in cands {
            if self.report.attempts >= MAX_ATTEMPTS {
                break;
            }
            self.report.attempts += 1;
            // The replaced points and WINDOW more either side.
            let (lo, hi) = (
                mid.first.saturating_sub(WINDOW),
                (mid.last + WINDOW).min(self.path.len() - 1),
            );
            let window = &self.path[lo..=hi];
            let base_sc = match base {
                Some((l, h, sc)) if (l, h) == (lo, hi) => sc,
                _ => {
                    let sc = self.score(window);
                    base = Some((lo, hi, sc));
                    sc
                }
            };
            let shifted = Replace {
                first: mid.first - lo,
                last: mid.last - lo,
                points: mid.points.clone(),
            };
            let sc = self.score(&splice(window, &shifted));
            if sc.improves_on(&base_sc) && best.as_ref().is_none_or(|b| sc.beats(&b.1)) {
                best = Some((mid, sc, what));
            }
        }
        best.map(|(mid, _, what)| (mid, what))
    }

    /// Smooth the whole polyline with `mid` applied (one whole-path smoothing) and keep it,
    /// recording `what`, when it is closer to feasible than the current one.
    fn keep_if_better(&mut self, mid: &Replace, what: String) -> bool {
        self.full_runs += 1;
        let cand = splice(&self.path, mid);
        let s = smooth(self.checker, &cand, self.opts);
        let sc = Score::of(&s, self.r_min);
        if !sc.improves_on(&self.score) {
            return false;
        }
        self.path = cand;
        self.smoothed = s;
        self.score = sc;
        self.report.actions.push(what);
        true
    }

    /// How far the smoothing of `path` is from feasible.
    fn score(&self, path: &[Point]) -> Score {
        Score::of(&smooth(self.checker, path, self.opts), self.r_min)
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

/// The replacements to try for the corner at `cur[corner.index]` in phase `action`, in a
/// fixed order, each with what it does. `all`: every corner's report (a merge looks at the
/// neighbours').
fn candidates<C: CornerQueries + ?Sized>(
    checker: &C,
    cur: &[Point],
    all: &[CornerReport],
    corner: &CornerReport,
    action: Action,
    r_min: Real,
) -> Vec<(Replace, String)> {
    let Some(v) = Vertex::at(cur, corner.index) else {
        return Vec::new();
    };
    match action {
        Action::Merge => merge(checker, cur, all, corner, &v).into_iter().collect(),
        Action::Split => splits(checker, &v, r_min),
        Action::Move => moves(checker, corner, &v, r_min),
    }
}

/// An interior vertex `S_i` of the polyline with its legs.
#[derive(Clone, Copy, Debug)]
struct Vertex {
    i: usize,
    prev: Point,
    s: Point,
    next: Point,
    /// Lengths of the legs to `prev` and to `next`.
    l_in: Real,
    l_out: Real,
    /// Unit vectors toward `prev` and toward `next`.
    u_in: Point,
    u_out: Point,
}

impl Vertex {
    /// The vertex `cur[i]`; `None` at either end, or when a leg has length 0.
    fn at(cur: &[Point], i: usize) -> Option<Vertex> {
        if i == 0 || i + 1 >= cur.len() {
            return None;
        }
        let (prev, s, next) = (cur[i - 1], cur[i], cur[i + 1]);
        let (l_in, l_out) = (prev.dist(s), next.dist(s));
        let (Some(u_in), Some(u_out)) = ((prev - s).normalized(), (next - s).normalized()) else {
            return None;
        };
        Some(Vertex {
            i,
            prev,
            s,
            next,
            l_in,
            l_out,
            u_in,
            u_out,
        })
    }

    /// The length of the shorter leg.
    fn short(&self) -> Real {
        self.l_in.min(self.l_out)
    }

    /// This vertex alone replaced by `points`.
    fn replaced_by(&self, points: Vec<Point>) -> Replace {
        Replace {
            first: self.i,
            last: self.i,
            points,
        }
    }
}

/// Whether `x` lies in `(0, limit)` and is more than `1e-9 limit` from every value in
/// `tried`; if so it joins them.
fn fresh(tried: &mut Vec<Real>, x: Real, limit: Real) -> bool {
    let ok = x > 0.0 && x < limit && !tried.iter().any(|t| (t - x).abs() <= 1e-9 * limit);
    if ok {
        tried.push(x);
    }
    ok
}

/// Merge, for a corner with no free cut at all: the run of corners it belongs to
/// ([`merge_run`]) becomes the point where the outer legs, extended, meet, when that point is
/// beyond both of the run's ends, no farther from the run's first vertex than the outer legs'
/// ends are from each other, and both new legs are free.
fn merge<C: CornerQueries + ?Sized>(
    checker: &C,
    cur: &[Point],
    all: &[CornerReport],
    corner: &CornerReport,
    v: &Vertex,
) -> Option<(Replace, String)> {
    if corner.max_cut > 0.0 {
        return None;
    }
    let (f, l) = merge_run(cur, all, v)?;
    let (a, b) = (cur[f - 1], cur[l + 1]);
    let (d1, d2) = (cur[f] - a, cur[l] - b);
    let den = d1.cross(d2);
    if den == 0.0 {
        return None;
    }
    // a + t d1 = b + u d2, both beyond the run's ends.
    let t = (b - a).cross(d2) / den;
    let u = (b - a).cross(d1) / den;
    let x = a + d1 * t;
    let kept = t >= 1.0
        && u >= 1.0
        && x.dist(cur[f]) <= a.dist(b)
        && checker.segment_free(a, x)
        && checker.segment_free(x, b);
    kept.then(|| {
        let points = vec![x];
        let what = format!("merge corners {f} to {l}");
        (
            Replace {
                first: f,
                last: l,
                points,
            },
            what,
        )
    })
}

/// The vertices `f..=l` a merge at `v` replaces: the run of corners with no free cut around
/// it (vertices microns apart that a tightened arc leaves), or, when it is alone, it and its
/// neighbour across the shorter leg. `None` when that neighbour is an end of the path.
fn merge_run(cur: &[Point], all: &[CornerReport], v: &Vertex) -> Option<(usize, usize)> {
    let i = v.i;
    let stuck = |j: usize| all.iter().any(|c| c.index == j && c.max_cut <= 0.0);
    let (mut f, mut l) = (i, i);
    while f > 1 && stuck(f - 1) {
        f -= 1;
    }
    while l + 2 < cur.len() && stuck(l + 1) {
        l += 1;
    }
    if f == l {
        if v.l_in <= v.l_out && i >= 2 {
            f = i - 1;
        } else if v.l_out < v.l_in && i + 2 < cur.len() {
            l = i + 1;
        } else {
            return None;
        }
    }
    Some((f, l))
}

/// Split: `S_i` replaced by the points at distance `a` on both legs, when the chamfer joining
/// them is free. Each half turns by half the deflection `θ = π − α` and needs a cut of
/// `R sin(θ/4)/cos²(θ/4)`; the values of `a` tried are 1.05 and 1.6 times the smallest that
/// leaves the chamfer room for both halves' cuts, then half and three quarters of the shorter
/// leg (each below 0.999 of it).
fn splits<C: CornerQueries + ?Sized>(
    checker: &C,
    v: &Vertex,
    r_min: Real,
) -> Vec<(Replace, String)> {
    let mut out = Vec::new();
    let sin_h = 0.5 * (v.u_in - v.u_out).norm();
    if sin_h <= 0.0 {
        return out;
    }
    let alpha = 2.0 * sin_h.atan2(0.5 * (v.u_in + v.u_out).norm());
    let short = v.short();
    let q = 0.25 * (std::f64::consts::PI - alpha);
    let lo_half = r_min * q.sin() / (q.cos() * q.cos());
    let need = lo_half / sin_h;
    let mut tried = Vec::new();
    for a in [1.05 * need, 1.6 * need, 0.5 * short, 0.75 * short] {
        if !fresh(&mut tried, a, 0.999 * short) {
            continue;
        }
        let (p, q) = (v.s + v.u_in * a, v.s + v.u_out * a);
        if checker.segment_free(p, q) {
            let what = format!("split corner {} at {a:.3e} m", v.i);
            out.push((v.replaced_by(vec![p, q]), what));
        }
    }
    out
}

/// Move: `S_i` pushed out along the corner's bisector (away from the inside of the turn),
/// when both new legs are free, by the corner's shortfall (required cut − largest free cut)
/// and 4 times it, then by a quarter of and the whole `R_min` (a tenth of the shorter leg
/// without a turning radius); each less than the longer leg.
fn moves<C: CornerQueries + ?Sized>(
    checker: &C,
    corner: &CornerReport,
    v: &Vertex,
    r_min: Real,
) -> Vec<(Replace, String)> {
    let mut out = Vec::new();
    let Some(n) = (-(v.u_in + v.u_out)).normalized() else {
        return out;
    };
    let short_by = (corner.required_cut - corner.max_cut).max(0.0);
    let scale = if r_min > 0.0 { r_min } else { 0.1 * v.short() };
    let steps = [short_by, 4.0 * short_by, 0.25 * scale, scale];
    let mut tried = Vec::new();
    for b in steps {
        if !fresh(&mut tried, b, v.l_in.max(v.l_out)) {
            continue;
        }
        let t = v.s + n * b;
        if checker.segment_free(v.prev, t) && checker.segment_free(t, v.next) {
            let what = format!("move corner {} out {b:.3e} m", v.i);
            out.push((v.replaced_by(vec![t]), what));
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
