//! Repair of corners that cannot meet the turning radius: change the polyline a little where
//! a corner is too sharp for its legs or too close to an obstacle, and smooth again.

mod candidates;

use super::corner::CornerQueries;
use super::smooth::{smooth, CornerReport, SmoothOptions, Smoothed};
use super::SmoothMode;
use crate::geometry::{Point, Real};
use candidates::{candidates, splice, Action, Replace};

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

#[cfg(test)]
mod tests;
