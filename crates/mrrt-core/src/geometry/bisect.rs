//! Bisection for the largest value at which a monotone predicate still holds.

use super::Real;

/// The largest value in `[0, hi]` that bisection certifies for `holds`, a predicate true at 0
/// and monotone (true below some threshold, false above): `steps` halvings of `[0, hi]`, each
/// keeping the half that straddles the threshold, return the lower end, at which `holds` was
/// seen true (or 0). The answer is within `hi · 2^-steps` below the threshold. Cost: `steps`
/// calls of `holds`; `hi` itself is never asked.
pub fn bisect(hi: Real, steps: u32, mut holds: impl FnMut(Real) -> bool) -> Real {
    let (mut lo, mut hi) = (0.0, hi);
    for _ in 0..steps {
        let mid = 0.5 * (lo + hi);
        if holds(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;

    // Brute force: the last of 100,001 evenly spaced values at which the predicate holds.
    #[test]
    fn bisection_finds_the_last_value_that_holds() {
        let mut rng = Rng::new(6);
        for _ in 0..200 {
            let hi = rng.range(0.1, 50.0);
            let threshold = rng.range(-0.1, 1.1) * hi;
            let holds = |s: Real| s <= threshold;
            let n = 100_000;
            let last = (0..=n)
                .map(|k| hi * k as Real / n as Real)
                .take_while(|&s| holds(s))
                .last()
                .unwrap_or(0.0);
            let got = bisect(hi, 30, holds);
            assert!(got == 0.0 || holds(got));
            assert!(
                (got - last).abs() <= hi / n as Real + hi * 2f64.powi(-30),
                "{got} {last}"
            );
        }
    }
}
