//! The modifications a repair tries at one corner: merge a run of corners, split the corner
//! in two, or move it out.

use crate::geometry::{Point, Real};
use crate::postprocess::corner::CornerQueries;
use crate::postprocess::smooth::CornerReport;

/// A modification: the points `first..=last` replaced by `points`.
#[derive(Clone, Debug)]
pub(super) struct Replace {
    pub(super) first: usize,
    pub(super) last: usize,
    pub(super) points: Vec<Point>,
}

/// `p` with the modification applied.
pub(super) fn splice(p: &[Point], r: &Replace) -> Vec<Point> {
    let mut out = Vec::with_capacity(p.len() + r.points.len());
    out.extend_from_slice(&p[..r.first]);
    out.extend_from_slice(&r.points);
    out.extend_from_slice(&p[r.last + 1..]);
    out
}

/// A kind of modification, tried in this order at each corner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Action {
    /// A run of corners with no free cut becomes one vertex ([`merge`]).
    Merge,
    /// The corner becomes two gentler ones ([`splits`]).
    Split,
    /// The vertex moves out along its bisector ([`moves`]).
    Move,
}

/// The replacements to try for the corner at `cur[corner.index]` in phase `action`, in a
/// fixed order, each with what it does. `all`: every corner's report (a merge looks at the
/// neighbours').
pub(super) fn candidates<C: CornerQueries + ?Sized>(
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
