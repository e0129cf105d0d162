//! Corner smoothing with quadratic Béziers and a turning-radius guarantee (§3.5).
//!
//! Each interior vertex `S_i` of the polyline, with unit vectors `u_in` (toward `S_{i−1}`) and
//! `u_out` (toward `S_{i+1}`) and interior angle `α_i`, becomes the quadratic Bézier
//! `(S_i + d_i u_in, S_i, S_i + d_i u_out)`: tangent to both legs, so the path stays G1. Its
//! curvature peaks at `t = 1/2` at `cos(α/2) / (d sin²(α/2))`, so a turning radius `R_min` needs
//! `d_i ≥ lo_i = R_min cos(α_i/2) / sin²(α_i/2)`. The curve for cut `d` is the unit-cut curve
//! scaled by `d` about `S_i`: its length is `d c(α)` and it saves `w_i d_i`,
//! `w_i = 2 − c(α_i) > 0`, against the two legs — linear in `d`. The region between the legs and
//! the curve grows with `d`, so the largest collision-free cut `D_i` is a first contact
//! ([`CornerQueries::corner_cut_limit`]), and every cut below it is free.

mod build;
mod chain;

use super::corner::CornerQueries;
use super::SmoothMode;
use crate::geometry::{Point, QuadBezier, Real};
use crate::path::Piece;
use build::{build_free, corner_pieces, widen_short_lines};

/// Relative slack on the curvature bound (rounding in the curve's control points).
pub(crate) const CURVATURE_SLACK: Real = 1e-9;
/// The smallest cut and the shortest line between cuts, relative to the largest coordinate:
/// a piece that small would have tangents off by more than 1e-9 from rounding alone.
const MIN_PIECE: Real = 1e-6;

/// How to smooth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SmoothOptions {
    /// Smallest turning radius `R_min`, metres (0: no limit; then any curved corner is
    /// feasible and only sharp ones are not).
    pub min_turn_radius: Real,
    /// Which cuts to choose.
    pub mode: SmoothMode,
}

/// What happened at one corner.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CornerReport {
    /// Vertex index in the input polyline.
    pub index: usize,
    /// The vertex `S_i`.
    pub point: Point,
    /// Interior angle `α_i`, radians, in `(0, π]` (0 for a path that doubles back).
    pub interior_angle: Real,
    /// The cut the turning radius needs, `R_min cos(α/2) / sin²(α/2)`, metres.
    pub required_cut: Real,
    /// The largest cut collision and the two legs allow, metres (mode `None` asks no collision
    /// query: the legs only).
    pub max_cut: Real,
    /// The cut chosen, metres (0: the corner stays sharp).
    pub cut: Real,
    /// Largest curvature of the corner curve used, 1/m (infinite for a sharp corner).
    pub curvature: Real,
    /// Curvature within `1/R_min` (1e-9 relative slack) and the curve collision-free.
    pub feasible: bool,
}

/// A smoothed path.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Smoothed {
    /// Lines and quadratic Béziers, end to end (each piece starts exactly where the last one
    /// ended), G1 at every joint except at corners left sharp (cut 0).
    pub pieces: Vec<Piece>,
    /// Exact arc length, metres (sum of the pieces' exact lengths).
    pub length: Real,
    /// Largest curvature along the path, 1/m (infinite when a sharp corner is left).
    pub max_curvature: Real,
    /// Every corner feasible and every piece collision-free (a straight path is).
    pub curvature_ok: bool,
    /// One report per corner, in path order.
    pub corners: Vec<CornerReport>,
}

/// Whether a vertex is a true corner.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    /// A proper corner: interior angle in (0, π).
    Turn,
    /// The path continues straight (a collinear vertex the checker would not let us drop).
    Straight,
    /// The path doubles back on itself: no curve can round it.
    Reversal,
}

/// One interior vertex and what smoothing needs to know about it.
#[derive(Clone, Copy, Debug)]
struct Corner {
    kind: Kind,
    alpha: Real,
    /// Required cut (turning radius).
    lo: Real,
    /// Largest cut: collision and both legs.
    hi: Real,
    /// Length saved per metre of cut, `2 − c(α)`.
    w: Real,
    /// Curvature of the corner curve for a unit cut, `cos(α/2) / sin²(α/2)`.
    k_unit: Real,
}

/// Smooth the corners of a free polyline with quadratic Béziers.
///
/// Duplicate consecutive points are dropped, and so are exactly collinear vertices and vertices
/// with a leg too short to hold a cut (see Tolerances), when the segment skipping them is free. Every corner gets the largest collision-free cut `D_i` (the first
/// cut at which the region between its legs and its curve touches an obstacle), capped by its
/// legs; the mode then chooses the cuts:
///
/// - [`SmoothMode::Optimal`]: the exact minimum-length choice, maximising `Σ w_i d_i` subject
///   to `lo_i ≤ d_i ≤ hi_i` and `d_i + d_{i+1} ≤ |S_i S_{i+1}|` (neighbouring cuts may not
///   overlap: the paper's `a_i ≤ a_{i+1}`). A linear program on a chain, solved exactly by
///   dynamic programming (`smooth/chain.rs`) — the paper calls Eq. 12 NP-hard; with the cut
///   as the variable it is not. When no choice meets every `lo_i` (an obstacle or a short leg),
///   the nearest feasible problem is solved instead (lower bounds relaxed by the least total
///   amount, still maximising the length saved), and the corners that fall short are reported
///   infeasible with the curvature they reach.
/// - [`SmoothMode::Paper`]: §3.5's minimum-angle priority, read as: corners in increasing
///   interior angle (sharpest first, ties by index), each taking the largest cut the obstacles
///   and the still-free part of both legs allow, so adjacent junction points meet (Fig. 12).
///   Feasibility is checked afterwards, not sought.
/// - [`SmoothMode::None`]: the polyline's segments, infinite curvature at every corner.
///
/// Every piece is checked with `checker` at the end; a curve that fails (rounding at a
/// tangency) is replaced by a smaller cut, down to a sharp corner, never returned colliding.
/// A leg of the input that is not free is returned as it is, with `curvature_ok` false.
/// Smoothing never lengthens the path.
///
/// Tolerances: no cut, and no line between cuts, is shorter than 1e-6 × the largest
/// coordinate (a smaller piece's tangent would be mostly rounding), so joints are G1 to
/// within 1e-9 plus a few ulps of the coordinates over the piece size; a corner that cannot
/// get that much stays sharp. The disk world's cut limit is backed off by a millionth for
/// tangencies. Curvature is checked with 1e-9 relative slack. Cuts never jump over an obstacle
/// lying between the legs and a longer curve: the limit is the first contact.
///
/// Cost: O(n) for n points, plus one `corner_cut_limit` query per corner (for the disk world:
/// the disks near the corner's triangle, each solved in constant time), one exact check per
/// piece, and for `Optimal` the chain solver's O(m²) worst case (O(m) typical) for m corners.
///
/// ```
/// use mrrt_core::postprocess::{smooth, SmoothMode, SmoothOptions};
/// use mrrt_core::{Aabb, DiskWorld, Point};
/// let world = DiskWorld::new(Aabb::new(Point::new(0.0, 0.0), Point::new(20.0, 20.0)), vec![], 0.0);
/// let path = [Point::new(1.0, 1.0), Point::new(10.0, 1.0), Point::new(10.0, 10.0)];
/// let s = smooth(&world, &path, &SmoothOptions { min_turn_radius: 2.0, mode: SmoothMode::Optimal });
/// assert!(s.curvature_ok && s.max_curvature <= 0.5 * (1.0 + 1e-9));
/// assert!(s.length < 18.0);
/// ```
pub fn smooth<C: CornerQueries + ?Sized>(
    checker: &C,
    path: &[Point],
    opts: &SmoothOptions,
) -> Smoothed {
    let r_min = if opts.min_turn_radius > 0.0 {
        opts.min_turn_radius
    } else {
        0.0
    };
    let d_min = MIN_PIECE * coordinate_scale(path);
    // The polyline without duplicate, collinear or crowded vertices.
    let (pts, orig) = clean(checker, path, d_min);
    if pts.len() < 2 {
        return Smoothed {
            pieces: Vec::new(),
            length: 0.0,
            max_curvature: 0.0,
            curvature_ok: true,
            corners: Vec::new(),
        };
    }
    let legs = legs(&pts);
    // Each corner's required cut `lo_i` and largest free cut `D_i`.
    let query = opts.mode != SmoothMode::None;
    let corners: Vec<Corner> = (1..pts.len() - 1)
        .map(|j| corner_at(checker, &pts, &legs, j, r_min, d_min, query))
        .collect();
    // The mode's cuts, with no line between two of them shorter than `d_min`.
    let mut cuts = choose_cuts(opts.mode, &corners, &legs, d_min);
    widen_short_lines(&corners, &pts, &legs, d_min, &mut cuts);
    // The curves, each checked free (shrunk until it is), and the lines, checked too.
    let pieces = build_free(checker, &corners, &pts, &legs, d_min, &mut cuts);
    let lines_free = pieces
        .iter()
        .all(|p| !matches!(p, Piece::Line { .. }) || checker.piece_free(p));
    let reports = corner_reports(&corners, &pts, &orig, &cuts, &pieces, r_min);
    let max_curvature = reports.iter().fold(0.0, |k: Real, r| k.max(r.curvature));
    let curvature_ok = lines_free && reports.iter().all(|r| r.feasible);
    let length = crate::path::pieces_length(&pieces);
    Smoothed {
        pieces,
        length,
        max_curvature,
        curvature_ok,
        corners: reports,
    }
}

/// The largest finite coordinate's magnitude (at least 1): the rounding of a control point is
/// about this times ε, so the smallest piece worth building scales with it.
fn coordinate_scale(path: &[Point]) -> Real {
    path.iter()
        .filter(|p| p.is_finite())
        .fold(1.0, |s: Real, p| s.max(p.x.abs()).max(p.y.abs()))
}

/// Each leg's unit direction and length, `S_k → S_{k+1}` (the points are distinct).
fn legs(pts: &[Point]) -> Vec<(Point, Real)> {
    pts.windows(2)
        .map(|w| {
            let d = w[1] - w[0];
            let l = d.norm();
            (d / l, l)
        })
        .collect()
}

/// The cuts the mode chooses, one per corner (0: the corner stays sharp).
fn choose_cuts(
    mode: SmoothMode,
    corners: &[Corner],
    legs: &[(Point, Real)],
    d_min: Real,
) -> Vec<Real> {
    let mut cuts = vec![0.0; corners.len()];
    match mode {
        SmoothMode::None => {}
        SmoothMode::Paper => paper_cuts(corners, legs, d_min, &mut cuts),
        SmoothMode::Optimal => optimal_cuts(corners, legs, d_min, &mut cuts),
    }
    cuts
}

/// One report per corner that turns (a straight vertex is no corner), in path order: its cut,
/// the curvature its built curve reaches (the formula's `k_unit / d`, or the curve's own when
/// rounding in its points makes that larger; infinite when sharp), and whether that is within
/// `1/R_min` up to [`CURVATURE_SLACK`].
fn corner_reports(
    corners: &[Corner],
    pts: &[Point],
    orig: &[usize],
    cuts: &[Real],
    pieces: &[Piece],
    r_min: Real,
) -> Vec<CornerReport> {
    let k_lim = if r_min > 0.0 {
        1.0 / r_min
    } else {
        Real::INFINITY
    };
    let curve_of = corner_pieces(pts, cuts, pieces);
    let mut reports = Vec::with_capacity(corners.len());
    for (c, corner) in corners.iter().enumerate() {
        if corner.kind == Kind::Straight {
            continue;
        }
        let d = cuts[c];
        let curvature = match curve_of.iter().find(|(i, _)| *i == c) {
            Some((_, piece)) if d > 0.0 => (corner.k_unit / d).max(piece.max_curvature()),
            _ => Real::INFINITY,
        };
        let feasible = curvature.is_finite() && curvature <= k_lim * (1.0 + CURVATURE_SLACK);
        reports.push(CornerReport {
            index: orig[c + 1],
            point: pts[c + 1],
            interior_angle: corner.alpha,
            required_cut: corner.lo,
            max_cut: corner.hi,
            cut: d,
            curvature,
            feasible,
        });
    }
    reports
}

/// Drop duplicate consecutive points, exactly collinear vertices, and vertices with a leg
/// shorter than `d_min` (no cut fits there; tightening can leave such clusters), each only
/// when the segment that skips it is free. Returns the points and each one's index in `path`.
fn clean<C: CornerQueries + ?Sized>(
    checker: &C,
    path: &[Point],
    d_min: Real,
) -> (Vec<Point>, Vec<usize>) {
    let mut pts: Vec<Point> = Vec::with_capacity(path.len());
    let mut orig: Vec<usize> = Vec::with_capacity(path.len());
    for (i, &p) in path.iter().enumerate() {
        if pts.last() == Some(&p) {
            continue;
        }
        while pts.len() >= 2 {
            let (a, b) = (pts[pts.len() - 2], pts[pts.len() - 1]);
            let (d1, d2) = (b - a, p - b);
            let collinear = d1.cross(d2) == 0.0 && d1.dot(d2) > 0.0;
            let tiny = d1.norm2() < d_min * d_min || d2.norm2() < d_min * d_min;
            if (collinear || tiny) && checker.segment_free(a, p) {
                pts.pop();
                orig.pop();
            } else {
                break;
            }
        }
        pts.push(p);
        orig.push(i);
    }
    (pts, orig)
}

/// The corner at vertex `j` (1 ≤ j ≤ n − 2); `query`: ask the checker for the largest free cut
/// (otherwise only the legs cap it).
fn corner_at<C: CornerQueries + ?Sized>(
    checker: &C,
    pts: &[Point],
    legs: &[(Point, Real)],
    j: usize,
    r_min: Real,
    d_min: Real,
    query: bool,
) -> Corner {
    let (u_in, u_out) = (-legs[j - 1].0, legs[j].0);
    let cap = legs[j - 1].1.min(legs[j].1);
    // Half-angle functions without trigonometry: |u_in ± u_out| = 2 cos/sin(α/2).
    let cos_h = 0.5 * (u_in + u_out).norm();
    let sin_h = 0.5 * (u_in - u_out).norm();
    let alpha = 2.0 * sin_h.atan2(cos_h);
    let cross = u_in.cross(u_out);
    if cross == 0.0 {
        let (kind, alpha) = if u_in.dot(u_out) < 0.0 {
            (Kind::Straight, std::f64::consts::PI)
        } else {
            (Kind::Reversal, 0.0)
        };
        let lo = if kind == Kind::Straight {
            0.0
        } else {
            Real::INFINITY
        };
        return Corner {
            kind,
            alpha,
            lo,
            hi: 0.0,
            w: 0.0,
            k_unit: if lo == 0.0 { 0.0 } else { Real::INFINITY },
        };
    }
    let k_unit = cos_h / (sin_h * sin_h);
    let w = 2.0 - QuadBezier::new(u_in, Point::default(), u_out).length();
    let hi = if query {
        checker
            .corner_cut_limit(pts[j], u_in, u_out, cap)
            .clamp(0.0, cap)
    } else {
        cap
    };
    let hi = if hi >= d_min { hi } else { 0.0 };
    Corner {
        kind: Kind::Turn,
        alpha,
        lo: r_min * k_unit,
        hi,
        w,
        k_unit,
    }
}

/// §3.5's minimum-angle priority: sharpest corner first, each as long as it can be.
fn paper_cuts(corners: &[Corner], legs: &[(Point, Real)], d_min: Real, cuts: &mut [Real]) {
    let mut order: Vec<usize> = (0..corners.len())
        .filter(|&c| corners[c].kind == Kind::Turn)
        .collect();
    order.sort_by(|&a, &b| {
        corners[a]
            .alpha
            .total_cmp(&corners[b].alpha)
            .then(a.cmp(&b))
    });
    // Corner c sits between legs c (in) and c + 1 (out); the neighbours' cuts so far eat them.
    for c in order {
        let left = if c > 0 { cuts[c - 1] } else { 0.0 };
        let right = cuts.get(c + 1).copied().unwrap_or(0.0);
        let d = corners[c]
            .hi
            .min(legs[c].1 - left)
            .min(legs[c + 1].1 - right);
        cuts[c] = if d >= d_min { d } else { 0.0 };
    }
}

/// The exact minimum-length cuts (the chain program), relaxed to the nearest feasible one.
fn optimal_cuts(corners: &[Corner], legs: &[(Point, Real)], d_min: Real, cuts: &mut [Real]) {
    let m = corners.len();
    if m == 0 {
        return;
    }
    let w: Vec<Real> = corners.iter().map(|c| c.w).collect();
    let hi: Vec<Real> = corners.iter().map(|c| c.hi).collect();
    // A corner that can be cut at all gets at least the smallest cut worth building.
    let lo_wanted: Vec<Real> = corners
        .iter()
        .map(|c| {
            if c.kind == Kind::Turn && c.hi > 0.0 {
                c.lo.max(d_min)
            } else {
                0.0
            }
        })
        .collect();
    // The leg between corners c and c + 1 is leg c + 1.
    let gap: Vec<Real> = (0..m - 1).map(|c| legs[c + 1].1).collect();
    let mut lo = vec![0.0; m];
    chain::relax_lower(&lo_wanted, &hi, &gap, &mut lo);
    chain::solve(&w, &lo, &hi, &gap, cuts);
}

#[cfg(test)]
mod tests;
