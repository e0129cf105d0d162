//! Repair of corners that cannot meet the turning radius: change the polyline a little where
//! a corner is too sharp for its legs or too close to an obstacle, and smooth again.

use super::smooth::{smooth, SmoothOptions, Smoothed};
use super::SmoothMode;
use crate::geometry::{Point, Real};
use crate::world::CollisionChecker;

/// Re-smoothings a repair may spend, at most.
const MAX_ATTEMPTS: u32 = 48;

/// What [`smooth_with_repair`] did.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct RepairReport {
    /// Some corner was infeasible after plain smoothing (and a smoothing mode was on).
    pub needed: bool,
    /// The smoothing returned is curvature-feasible (`curvature_ok`).
    pub succeeded: bool,
    /// Modified polylines tried (each one smoothed once).
    pub attempts: u32,
    /// The modifications kept, in order, e.g. `"split corner 3"`, `"move corner 5 out 0.5 m"`.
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
/// 1. **Split** the corner: replace `S_i` by two points on its legs at distance `a`, joined by
///    a free chamfer. Each half turns by half the deflection `θ = π − α`, and the cut a turn
///    needs grows like `sin(θ/2)/cos²(θ/2)`, so the halves need much less than the whole
///    (`R sin(θ/4)/cos²(θ/4)` each). A few values of `a` are tried (a little more than the
///    smallest that leaves room for both halves, larger ones, fractions of the shorter leg). Splitting halves again
///    on later rounds approximates an arc. A split only ever shortens the polyline.
/// 2. **Move** the vertex outward along the corner's bisector (away from the obstacle inside
///    the turn), by `R/4 … 2R`, when both new legs are free. This lengthens the path.
///
/// Each candidate is smoothed; the best one that is strictly closer to feasible (fewer
/// infeasible corners, fewer sharp ones, or less curvature excess; then shorter) is kept, and
/// the next round starts from it. Rounds stop when every corner is feasible, when no candidate
/// helps, or after 48 smoothings. Start and end never move, and every new segment is checked
/// free (so is every smoothed piece, by [`smooth`]).
///
/// The repaired path may be longer than the unrepaired smoothing: feasibility beats length.
/// When repair cannot reach feasibility it still returns its best polyline (fewest infeasible
/// corners), with `succeeded` false. Nothing is tried in mode `None`, or when smoothing is
/// already feasible (then the input is returned as is).
///
/// Cost: at most 48 extra smoothings, and only when a corner is infeasible.
pub fn smooth_with_repair<C: CollisionChecker + ?Sized>(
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
    let mut cur: Vec<Point> = path.to_vec();
    cur.dedup();
    let mut cur_s = smooth(checker, &cur, opts);
    let mut cur_score = Score::of(&cur_s, r_min);
    'rounds: while !cur_s.curvature_ok && report.attempts < MAX_ATTEMPTS {
        let bad: Vec<usize> = cur_s
            .corners
            .iter()
            .filter(|c| !c.feasible)
            .map(|c| c.index)
            .collect();
        for i in bad {
            for phase in [Action::Split, Action::Move] {
                let mut best: Option<(Vec<Point>, Smoothed, Score, String)> = None;
                for (cand, what) in candidates(checker, &cur, i, phase, r_min) {
                    if report.attempts >= MAX_ATTEMPTS {
                        break;
                    }
                    report.attempts += 1;
                    let s = smooth(checker, &cand, opts);
                    let sc = Score::of(&s, r_min);
                    let better_than_best = best.as_ref().is_none_or(|b| sc.beats(&b.2));
                    if sc.improves_on(&cur_score) && better_than_best {
                        best = Some((cand, s, sc, what));
                    }
                }
                if let Some((c, s, sc, what)) = best {
                    cur = c;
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

#[derive(Clone, Copy, Debug, PartialEq)]
enum Action {
    Split,
    Move,
}

/// The modified polylines to try for the corner at `cur[i]`, in a fixed order.
fn candidates<C: CollisionChecker + ?Sized>(
    checker: &C,
    cur: &[Point],
    i: usize,
    action: Action,
    r_min: Real,
) -> Vec<(Vec<Point>, String)> {
    let mut out = Vec::new();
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
    let with = |mid: &[Point]| -> Vec<Point> {
        let mut p = Vec::with_capacity(cur.len() + 1);
        p.extend_from_slice(&cur[..i]);
        p.extend_from_slice(mid);
        p.extend_from_slice(&cur[i + 1..]);
        p
    };
    match action {
        Action::Split => {
            if sin_h <= 0.0 {
                return out;
            }
            let q = 0.25 * (std::f64::consts::PI - alpha);
            let lo_half = r_min * q.sin() / (q.cos() * q.cos());
            let need = lo_half / sin_h;
            let mut tried: Vec<Real> = Vec::new();
            for a in [
                1.05 * need,
                1.25 * need,
                1.6 * need,
                2.0 * need,
                0.25 * short,
                0.5 * short,
                0.75 * short,
            ] {
                if !(a > 0.0 && a < 0.999 * short)
                    || tried.iter().any(|t| (t - a).abs() <= 1e-9 * short)
                {
                    continue;
                }
                tried.push(a);
                let (p, q) = (s + u_in * a, s + u_out * a);
                if checker.segment_free(p, q) {
                    out.push((with(&[p, q]), format!("split corner {i} at {a:.3} m")));
                }
            }
        }
        Action::Move => {
            let Some(n) = (-(u_in + u_out)).normalized() else {
                return out;
            };
            let scale = if r_min > 0.0 { r_min } else { 0.1 * short };
            for f in [0.25, 0.5, 1.0, 2.0] {
                let b = f * scale;
                let t = s + n * b;
                if checker.segment_free(prev, t) && checker.segment_free(t, next) {
                    out.push((with(&[t]), format!("move corner {i} out {b:.3} m")));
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
    use crate::world::DiskWorld;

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
