//! The exact solver for the corner-cut linear program on a chain.
//!
//! ```text
//! maximise  Σ w_k d_k   subject to   lo_k ≤ d_k ≤ hi_k,   d_k + d_{k+1} ≤ gap_k.
//! ```
//!
//! Dynamic programming from the last corner: `F_k(y)`, the best value of corners `k..` when
//! `d_k ≤ y`, is concave, piecewise linear and nondecreasing, and
//! `F_k(y) = g_k(min(y, x*_k))` with `g_k(x) = w_k x + F_{k+1}(gap_k − x)` concave on
//! `[lo_k, min(hi_k, gap_k − lo_{k+1})]` and `x*_k` its maximiser. `g_k`'s breakpoints are
//! `F_{k+1}`'s reflected (`x = gap_k − b`), its slopes `w_k − s` — so each step is a walk over
//! the previous breakpoint list, stopping where the slope turns non-positive. The forward pass
//! is `d_0 = x*_0`, `d_{k+1} = min(x*_{k+1}, gap_k − d_k)`. No tolerance, no iteration to
//! convergence: the answer is a vertex of the polytope, computed in a finite number of
//! additions. Each step adds at most one breakpoint, so the cost is O(m²) time in the worst
//! case (O(m) when the lists stay short, as they do when corners are far apart) and O(m)
//! memory, for m corners.

use crate::geometry::Real;

/// Whether `d = lo` satisfies every constraint (then the program is feasible).
pub(super) fn feasible(lo: &[Real], hi: &[Real], gap: &[Real]) -> bool {
    lo.iter().zip(hi).all(|(l, h)| l <= h)
        && gap.iter().enumerate().all(|(k, &g)| lo[k] + lo[k + 1] <= g)
}

/// The optimum of the chain program, written to `d`. Requires a feasible program
/// ([`feasible`]); `w`, `lo`, `hi`, `d` have one entry per corner, `gap` one per pair.
pub(super) fn solve(w: &[Real], lo: &[Real], hi: &[Real], gap: &[Real], d: &mut [Real]) {
    let m = w.len();
    debug_assert!(lo.len() == m && hi.len() == m && d.len() == m && gap.len() + 1 == m.max(1));
    if m == 0 {
        return;
    }
    let mut x_star = vec![0.0; m];
    // F_{k+1} as its domain start b0 and segments (end, slope), slopes decreasing and > 0.
    let mut segs: Vec<(Real, Real)> = Vec::with_capacity(m);
    let mut next: Vec<(Real, Real)> = Vec::with_capacity(m);
    // The last corner: g(x) = w x on [lo, hi].
    let k = m - 1;
    let mut b0 = lo[k];
    if w[k] > 0.0 && hi[k] > lo[k] {
        segs.push((hi[k], w[k]));
        x_star[k] = hi[k];
    } else {
        x_star[k] = lo[k];
    }
    for k in (0..m - 1).rev() {
        let g = gap[k];
        let (l, u) = (lo[k], hi[k].min(g - b0).max(lo[k]));
        let xs_next = x_star[k + 1];
        next.clear();
        let mut x = l;
        let mut best = u;
        // g_k's segments in increasing x: slope w_k up to gap − x*_{k+1}, then the reflected
        // segments of F_{k+1}, last first.
        let first = std::iter::once((g - xs_next, w[k]));
        let rest = (0..segs.len()).rev().map(|j| {
            let start = if j == 0 { b0 } else { segs[j - 1].0 };
            (g - start, w[k] - segs[j].1)
        });
        for (end, slope) in first.chain(rest) {
            if end <= x {
                continue;
            }
            if slope <= 0.0 {
                best = x;
                break;
            }
            let e = end.min(u);
            if e > x {
                next.push((e, slope));
                x = e;
            }
            if x >= u {
                best = u;
                break;
            }
        }
        x_star[k] = best.clamp(l, u);
        std::mem::swap(&mut segs, &mut next);
        // Keep only the part up to x*_k (beyond it F_k is flat).
        while segs.last().is_some_and(|s| s.0 > x_star[k]) {
            segs.pop();
        }
        b0 = l;
    }
    d[0] = x_star[0];
    for k in 0..m - 1 {
        d[k + 1] = x_star[k + 1].min(gap[k] - d[k]).max(lo[k + 1]);
    }
}

/// The nearest feasible lower bounds: `lo` capped by `hi`, and when neighbouring lower bounds
/// still overlap, the bounds `0 ≤ l'_k ≤ min(lo_k, hi_k)` of largest total (the smallest total
/// shortfall in metres), from the same solver.
pub(super) fn relax_lower(lo: &[Real], hi: &[Real], gap: &[Real], out: &mut [Real]) {
    for (o, (l, h)) in out.iter_mut().zip(lo.iter().zip(hi)) {
        *o = l.min(*h).max(0.0);
    }
    if feasible(out, hi, gap) {
        return;
    }
    let zero = vec![0.0; lo.len()];
    let cap = out.to_vec();
    let ones = vec![1.0; lo.len()];
    solve(&ones, &zero, &cap, gap, out);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;

    fn value(w: &[Real], d: &[Real]) -> Real {
        w.iter().zip(d).map(|(a, b)| a * b).sum()
    }

    fn satisfies(lo: &[Real], hi: &[Real], gap: &[Real], d: &[Real], tol: Real) -> bool {
        (0..d.len()).all(|k| d[k] >= lo[k] - tol && d[k] <= hi[k] + tol)
            && (0..gap.len()).all(|k| d[k] + d[k + 1] <= gap[k] + tol)
    }

    /// The oracle: every vertex of the polytope. Each variable is fixed by one tight
    /// constraint — its lower or upper bound, or a pair constraint with a neighbour — so walk
    /// all assignments of "which constraint fixes d_k", solve the resulting chain of equalities
    /// left to right, and keep the feasible ones.
    fn brute_force(w: &[Real], lo: &[Real], hi: &[Real], gap: &[Real]) -> Real {
        let m = w.len();
        let mut best = Real::NEG_INFINITY;
        // choice 0: lo, 1: hi, 2: tight with the left pair, 3: tight with the right pair.
        let total = 4usize.pow(m as u32);
        for code in 0..total {
            let ch: Vec<usize> = (0..m).map(|k| (code / 4usize.pow(k as u32)) % 4).collect();
            // Resolve: repeatedly fix what can be fixed.
            let mut d: Vec<Option<Real>> = vec![None; m];
            for _ in 0..m + 1 {
                for k in 0..m {
                    if d[k].is_some() {
                        continue;
                    }
                    d[k] = match ch[k] {
                        0 => Some(lo[k]),
                        1 => Some(hi[k]),
                        2 if k > 0 => d[k - 1].map(|x| gap[k - 1] - x),
                        3 if k + 1 < m => d[k + 1].map(|x| gap[k] - x),
                        _ => None,
                    };
                }
            }
            if let Some(v) = d.iter().copied().collect::<Option<Vec<Real>>>() {
                if satisfies(lo, hi, gap, &v, 1e-12) {
                    best = best.max(value(w, &v));
                }
            }
        }
        best
    }

    #[test]
    fn optimum_matches_vertex_enumeration() {
        let mut r = Rng::new(9);
        let mut n_tested = 0;
        while n_tested < 3000 {
            let m = 1 + (r.unit() * 4.0) as usize;
            let w: Vec<Real> = (0..m).map(|_| 0.01 + r.unit()).collect();
            let lo: Vec<Real> = (0..m)
                .map(|_| if r.unit() < 0.3 { 0.0 } else { r.unit() * 2.0 })
                .collect();
            let hi: Vec<Real> = lo
                .iter()
                .map(|l| l + if r.unit() < 0.2 { 0.0 } else { r.unit() * 4.0 })
                .collect();
            let gap: Vec<Real> = (0..m.saturating_sub(1)).map(|_| r.unit() * 6.0).collect();
            if !feasible(&lo, &hi, &gap) {
                continue;
            }
            n_tested += 1;
            let mut d = vec![0.0; m];
            solve(&w, &lo, &hi, &gap, &mut d);
            assert!(
                satisfies(&lo, &hi, &gap, &d, 1e-12),
                "infeasible {d:?} for lo {lo:?} hi {hi:?} gap {gap:?}"
            );
            let oracle = brute_force(&w, &lo, &hi, &gap);
            let got = value(&w, &d);
            assert!(
                got >= oracle - 1e-9,
                "{got} < {oracle}: w {w:?} lo {lo:?} hi {hi:?} gap {gap:?} d {d:?}"
            );
            assert!(
                got <= oracle + 1e-9,
                "{got} > {oracle}: the oracle missed a vertex"
            );
        }
    }

    #[test]
    fn optimum_beats_a_dense_grid() {
        // Three corners, a 60³ grid over the box: the solver is never beaten.
        let mut r = Rng::new(3);
        for _ in 0..60 {
            let w: Vec<Real> = (0..3).map(|_| 0.05 + r.unit()).collect();
            let lo: Vec<Real> = (0..3).map(|_| r.unit()).collect();
            let hi: Vec<Real> = lo.iter().map(|l| l + r.unit() * 3.0).collect();
            let gap: Vec<Real> = vec![
                lo[0] + lo[1] + r.unit() * 3.0,
                lo[1] + lo[2] + r.unit() * 3.0,
            ];
            let mut d = vec![0.0; 3];
            solve(&w, &lo, &hi, &gap, &mut d);
            let got = value(&w, &d);
            let n = 60;
            let at = |k: usize, i: usize| lo[k] + (hi[k] - lo[k]) * i as Real / n as Real;
            for i in 0..=n {
                for j in 0..=n {
                    for l in 0..=n {
                        let x = [at(0, i), at(1, j), at(2, l)];
                        if satisfies(&lo, &hi, &gap, &x, 0.0) {
                            assert!(got >= value(&w, &x) - 1e-9);
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn relaxed_bounds_are_feasible_and_tight_when_possible() {
        let lo = [2.0, 2.0, 0.5];
        let hi = [5.0, 1.5, 5.0];
        let gap = [3.0, 10.0];
        let mut l = [0.0; 3];
        relax_lower(&lo, &hi, &gap, &mut l);
        assert!(feasible(&l, &hi, &gap));
        // Corner 1 cannot reach 2 (hi 1.5); corners 0 and 1 share 3: total 3 of the 3.5 wanted.
        assert!((l[1] - 1.5).abs() < 1e-12 || (l[0] - 2.0).abs() < 1e-12);
        assert!((l[0] + l[1] - 3.0).abs() < 1e-12 && l[2] == 0.5, "{l:?}");
        // A feasible program keeps its bounds.
        let mut l2 = [0.0; 3];
        relax_lower(&[0.5, 0.5, 0.5], &hi, &gap, &mut l2);
        assert_eq!(l2, [0.5, 0.5, 0.5]);
    }
}
