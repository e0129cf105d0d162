//! Assignment: the Hungarian algorithm (Kuhn–Munkres with potentials, O(n² m) for an n × m
//! matrix with n ≤ m) on a rectangular cost matrix whose infeasible pairs (no path) are `None`.
//!
//! The answer matches as many rows as feasible pairs allow and, among those matchings, has the
//! least total cost: every infeasible pair is priced above the sum of all feasible costs, so
//! one infeasible pair more always costs more than any feasible total, and rows left on an
//! infeasible pair are reported unassigned.

use crate::geometry::Real;

/// For each row, the column it is assigned to (`None`: unassigned). Each column is used at
/// most once; `min(rows, columns)` rows are assigned when feasible pairs allow.
///
/// ```
/// use mrrt_core::wsn::assign;
/// let cost = vec![vec![Some(4.0), Some(1.0)], vec![Some(2.0), None]];
/// assert_eq!(assign(&cost), vec![Some(1), Some(0)]);
/// ```
pub fn assign(cost: &[Vec<Option<Real>>]) -> Vec<Option<usize>> {
    let n = cost.len();
    let m = cost.iter().map(Vec::len).max().unwrap_or(0);
    if n == 0 || m == 0 {
        return vec![None; n];
    }
    let finite_sum: Real = cost
        .iter()
        .flatten()
        .flatten()
        .filter(|c| c.is_finite())
        .map(|c| c.abs())
        .sum();
    let big = 1.0 + 2.0 * finite_sum;
    let at = |i: usize, j: usize| -> Real {
        match cost[i].get(j).copied().flatten() {
            Some(c) if c.is_finite() => c,
            _ => big,
        }
    };
    let feasible =
        |i: usize, j: usize| matches!(cost[i].get(j).copied().flatten(), Some(c) if c.is_finite());
    if n <= m {
        let cols = hungarian(n, m, at);
        cols.into_iter()
            .enumerate()
            .map(|(i, j)| j.filter(|&j| feasible(i, j)))
            .collect()
    } else {
        // More rows than columns: solve the transpose and read it back.
        let rows_of_col = hungarian(m, n, |j, i| at(i, j));
        let mut out = vec![None; n];
        for (j, i) in rows_of_col.into_iter().enumerate() {
            if let Some(i) = i {
                if feasible(i, j) {
                    out[i] = Some(j);
                }
            }
        }
        out
    }
}

/// Minimum-cost assignment of every one of `n` rows to distinct columns among `m >= n`;
/// returns each row's column. Shortest augmenting paths with row and column potentials
/// (u, v), one row added per phase: O(n² m).
fn hungarian(n: usize, m: usize, c: impl Fn(usize, usize) -> Real) -> Vec<Option<usize>> {
    // 1-based columns; column 0 is the virtual start of each augmenting path.
    let mut u = vec![0.0; n + 1];
    let mut v = vec![0.0; m + 1];
    let mut row_of = vec![0usize; m + 1]; // row (1-based) matched to each column, 0 = none
    let mut way = vec![0usize; m + 1];
    for i in 1..=n {
        row_of[0] = i;
        let mut j0 = 0;
        let mut minv = vec![Real::INFINITY; m + 1];
        let mut used = vec![false; m + 1];
        loop {
            used[j0] = true;
            let i0 = row_of[j0];
            let mut delta = Real::INFINITY;
            let mut j1 = 0;
            for j in 1..=m {
                if !used[j] {
                    let reduced = c(i0 - 1, j - 1) - u[i0] - v[j];
                    if reduced < minv[j] {
                        minv[j] = reduced;
                        way[j] = j0;
                    }
                    if minv[j] < delta {
                        delta = minv[j];
                        j1 = j;
                    }
                }
            }
            for j in 0..=m {
                if used[j] {
                    u[row_of[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
            if row_of[j0] == 0 {
                break;
            }
        }
        // Flip the augmenting path.
        loop {
            let j1 = way[j0];
            row_of[j0] = row_of[j1];
            j0 = j1;
            if j0 == 0 {
                break;
            }
        }
    }
    let mut col_of = vec![None; n];
    for j in 1..=m {
        if row_of[j] > 0 {
            col_of[row_of[j] - 1] = Some(j - 1);
        }
    }
    col_of
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The best (most pairs, then least cost) over every injective map, by enumeration.
    fn brute(cost: &[Vec<Option<Real>>]) -> (usize, Real) {
        let n = cost.len();
        let m = cost[0].len();
        let mut best = (0usize, 0.0);
        let mut used = vec![false; m];
        fn go(
            i: usize,
            cost: &[Vec<Option<Real>>],
            used: &mut Vec<bool>,
            acc: (usize, Real),
            best: &mut (usize, Real),
        ) {
            if i == cost.len() {
                if acc.0 > best.0 || (acc.0 == best.0 && acc.1 < best.1) {
                    *best = acc;
                }
                return;
            }
            // Row i unmatched (only useful when it cannot be matched well; enumeration covers it).
            go(i + 1, cost, used, acc, best);
            for j in 0..used.len() {
                if !used[j] {
                    if let Some(c) = cost[i][j] {
                        used[j] = true;
                        go(i + 1, cost, used, (acc.0 + 1, acc.1 + c), best);
                        used[j] = false;
                    }
                }
            }
        }
        let _ = n;
        go(0, cost, &mut used, (0, 0.0), &mut best);
        best
    }

    fn score(cost: &[Vec<Option<Real>>], a: &[Option<usize>]) -> (usize, Real) {
        let mut seen = std::collections::HashSet::new();
        let mut s = (0, 0.0);
        for (i, j) in a.iter().enumerate() {
            if let Some(j) = j {
                assert!(seen.insert(*j), "column {j} used twice in {a:?}");
                s.0 += 1;
                s.1 += cost[i][*j].expect("an assigned pair is feasible");
            }
        }
        s
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]
        #[test]
        fn hungarian_equals_brute_force(
            n in 1usize..6, m in 1usize..6,
            vals in proptest::collection::vec((0.0..100.0f64, 0.0..1.0f64), 36),
            holes in 0.0..0.5f64,
        ) {
            let cost: Vec<Vec<Option<Real>>> = (0..n)
                .map(|i| (0..m).map(|j| {
                    let (c, p) = vals[i * 6 + j];
                    (p >= holes).then_some(c)
                }).collect())
                .collect();
            let a = assign(&cost);
            prop_assert_eq!(a.len(), n);
            let got = score(&cost, &a);
            let want = brute(&cost);
            prop_assert_eq!(got.0, want.0, "pairs: {:?} for {:?}", a, cost);
            prop_assert!((got.1 - want.1).abs() < 1e-9, "cost {} vs {} for {:?}", got.1, want.1, cost);
        }
    }

    #[test]
    fn integer_ties_and_empty_matrices() {
        assert_eq!(assign(&[]), Vec::<Option<usize>>::new());
        assert_eq!(assign(&[vec![None, None]]), vec![None]);
        let c = vec![vec![Some(1.0); 3]; 3];
        let a = assign(&c);
        assert_eq!(score(&c, &a), (3, 3.0));
    }
}
