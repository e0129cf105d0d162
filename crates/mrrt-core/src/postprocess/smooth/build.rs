//! The pieces for a choice of cuts: junction points on each leg, a curve per cut corner, the
//! lines between them.

use super::Corner;
use crate::geometry::{Point, QuadBezier, Real};
use crate::path::Piece;
use crate::postprocess::corner::CornerQueries;

/// How much a cut whose curve fails the final check gives up, in turn (then it goes to 0).
const SHRINK: [Real; 8] = [1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 0.1, 0.3, 0.6];

/// Cuts that meet up to rounding share one junction; this is the rounding allowed for leg `k`.
fn meet_tol(pts: &[Point], len: Real, k: usize) -> Real {
    let (p, q) = (pts[k], pts[k + 1]);
    4.0 * Real::EPSILON * (len + p.x.abs().max(p.y.abs()) + q.x.abs().max(q.y.abs()))
}

/// No line shorter than `d_min` between cuts (its direction would be mostly rounding): the
/// cut with more room above its lower bound gives up `d_min` (which only lengthens lines, so
/// one pass settles every leg). Cuts that meet exactly are left to share their junction.
pub(super) fn widen_short_lines(
    corners: &[Corner],
    pts: &[Point],
    legs: &[(Point, Real)],
    d_min: Real,
    cuts: &mut [Real],
) {
    let m = cuts.len();
    for (k, &(_, len)) in legs.iter().enumerate() {
        // Corner k − 1 at the start of leg k, corner k at its end.
        let (ca, cb) = (k.checked_sub(1), (k < m).then_some(k));
        let a = ca.map_or(0.0, |c| cuts[c]);
        let b = cb.map_or(0.0, |c| cuts[c]);
        let gap = len - a - b;
        if (a == 0.0 && b == 0.0) || gap <= meet_tol(pts, len, k) || gap >= d_min {
            continue;
        }
        let room = |c: Option<usize>| {
            c.map_or(Real::NEG_INFINITY, |c| {
                if cuts[c] >= 2.0 * d_min {
                    cuts[c] - corners[c].lo
                } else {
                    Real::NEG_INFINITY
                }
            })
        };
        let pick = if room(ca) >= room(cb) { ca } else { cb };
        if let Some(c) = pick.filter(|&c| cuts[c] >= 2.0 * d_min) {
            cuts[c] -= d_min;
        }
    }
}

/// The junction points of leg `k` (from vertex k to k + 1): where the line starts and ends,
/// and whether there is a line at all (the two cuts may meet).
fn junctions(
    pts: &[Point],
    legs: &[(Point, Real)],
    cuts: &[Real],
    k: usize,
) -> (Point, Point, bool) {
    let n = pts.len();
    let a = if k >= 1 { cuts[k - 1] } else { 0.0 };
    let b = if k < n - 2 { cuts[k] } else { 0.0 };
    let (u, len) = legs[k];
    let (p, q) = (pts[k], pts[k + 1]);
    let start = if a > 0.0 { p + u * a } else { p };
    let end = if b > 0.0 { q - u * b } else { q };
    // Cuts that meet up to rounding share one junction (no line of rounding length).
    if len - a - b <= meet_tol(pts, len, k) {
        let j = if a <= 0.0 {
            p
        } else if b <= 0.0 {
            q
        } else {
            start.lerp(end, 0.5)
        };
        return (j, j, false);
    }
    (start, end, start != end)
}

/// The pieces for the given cuts: per leg, the corner curve at its start vertex (if cut), then
/// its line (if any).
fn build(pts: &[Point], legs: &[(Point, Real)], cuts: &[Real]) -> Vec<Piece> {
    let mut pieces = Vec::with_capacity(2 * legs.len());
    let mut prev_end = pts[0];
    for k in 0..legs.len() {
        let (start, end, line) = junctions(pts, legs, cuts, k);
        if k >= 1 && cuts[k - 1] > 0.0 {
            pieces.push(Piece::QuadBezier(QuadBezier::new(prev_end, pts[k], start)));
        }
        if line {
            pieces.push(Piece::Line { a: start, b: end });
        }
        prev_end = end;
    }
    pieces
}

/// The corner curves in `pieces`, with their corner index.
pub(super) fn corner_pieces(pts: &[Point], cuts: &[Real], pieces: &[Piece]) -> Vec<(usize, Piece)> {
    let mut out = Vec::new();
    let mut it = pieces.iter().filter(|p| matches!(p, Piece::QuadBezier(_)));
    for (c, &d) in cuts.iter().enumerate() {
        if d > 0.0 {
            if let Some(p) = it.next() {
                debug_assert!(matches!(p, Piece::QuadBezier(q) if q.p1 == pts[c + 1]));
                out.push((c, *p));
            }
        }
    }
    out
}

/// The pieces for `cuts`, every corner curve checked exactly with `checker`: a curve that
/// fails (rounding at a tangency, or a contact the cut limit missed) gets a smaller cut, by
/// the steps of `SHRINK` and then 0 (below `d_min` it is 0 at once), the short lines are
/// widened again, and only curves that changed are checked again. `cuts` ends as the cuts
/// built; the lines are not checked here.
pub(super) fn build_free<C: CornerQueries + ?Sized>(
    checker: &C,
    corners: &[Corner],
    pts: &[Point],
    legs: &[(Point, Real)],
    d_min: Real,
    cuts: &mut [Real],
) -> Vec<Piece> {
    let m = cuts.len();
    let mut pieces = build(pts, legs, cuts);
    let mut passed: Vec<Option<Piece>> = vec![None; m];
    let mut tries = vec![0usize; m];
    loop {
        let mut changed = false;
        for (c, piece) in corner_pieces(pts, cuts, &pieces) {
            if passed[c] == Some(piece) {
                continue;
            }
            if checker.piece_free(&piece) {
                passed[c] = Some(piece);
                continue;
            }
            let d = SHRINK.get(tries[c]).map_or(0.0, |f| cuts[c] * (1.0 - f));
            cuts[c] = if d >= d_min { d } else { 0.0 };
            tries[c] += 1;
            changed = true;
        }
        if !changed {
            return pieces;
        }
        widen_short_lines(corners, pts, legs, d_min, cuts);
        pieces = build(pts, legs, cuts);
    }
}
