//! Moving at the same time: each node's path is sampled at constant speed, one sample per time
//! step, and prioritised planning with time-indexed reservations decides when it waits.
//!
//! A node of lower priority may, at each step, advance to its next sample or stay where it is;
//! a state (sample k at step t) is allowed when the node is at least `r_i + r_j + gap` from
//! every higher-priority node j at step t (each of those is held at its start before it
//! moves and parked at its target forever after). A breadth-first search over steps finds the
//! earliest arrival from which the node can stay parked for good; waiting is pushed as early
//! as possible (at the start, where it is safest). With `gap = (v_i + v_j) dt / 2 + extra` the
//! bound of the independent in-time check (the clearance over a step is at least the mean of
//! the end clearances minus the distance both nodes can travel) stays positive.
//!
//! Cost: O(K · T · h) distance tests for K samples, T steps and h higher-priority nodes, and
//! K · T bits of memory; a path that needs no wait is accepted after K · h tests.

use crate::geometry::{Point, Real};
use crate::path::Piece;

/// Points along `pieces` `ds` apart by arc length (the start first, the end last; the last step
/// may be shorter). Points lie on the curves; consecutive points are at most `ds` apart.
pub fn sample_path(pieces: &[Piece], ds: Real) -> Vec<Point> {
    let Some(first) = pieces.first() else {
        return Vec::new();
    };
    // (arc length at the sub-interval start, piece, parameter at its start and end, length)
    let mut table: Vec<(Real, usize, Real, Real, Real)> = Vec::new();
    let mut total = 0.0;
    for (k, p) in pieces.iter().enumerate() {
        match p {
            Piece::QuadBezier(q) => {
                let len = q.length();
                let n = ((len / (ds / 8.0)).ceil() as usize).max(8);
                for i in 0..n {
                    let (t0, t1) = (i as Real / n as Real, (i + 1) as Real / n as Real);
                    let l = q.length_gauss(t0, t1);
                    table.push((total, k, t0, t1, l));
                    total += l;
                }
            }
            _ => {
                // Lines and arcs are parametrised by arc length.
                let l = p.length();
                table.push((total, k, 0.0, 1.0, l));
                total += l;
            }
        }
    }
    let at = |s: Real, row: &mut usize| -> Point {
        while *row + 1 < table.len() && table[*row + 1].0 <= s {
            *row += 1;
        }
        let (s0, k, t0, t1, l) = table[*row];
        let f = if l > 0.0 {
            ((s - s0) / l).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let mut t = t0 + (t1 - t0) * f;
        if let Piece::QuadBezier(q) = &pieces[k] {
            // Newton on the arc length from the sub-interval start (quadratic convergence
            // from the linear guess).
            for _ in 0..3 {
                let speed = q.derivative(t).norm();
                if speed <= 0.0 {
                    break;
                }
                t = (t - (q.length_gauss(t0, t) - (s - s0)) / speed).clamp(t0, t1);
            }
        }
        pieces[k].eval(t)
    };
    let mut out = vec![first.start()];
    let mut row = 0;
    let mut k = 1;
    loop {
        let s = k as Real * ds;
        if s >= total {
            break;
        }
        out.push(at(s, &mut row));
        k += 1;
    }
    let end = pieces.last().map_or(first.start(), Piece::end);
    if out.last().is_none_or(|p| p.dist(end) > 0.0) {
        out.push(end);
    }
    out
}

/// A higher-priority node: its position at every step from 0 (held at the last one after).
pub struct Reservation<'a> {
    /// Positions, one per step.
    pub positions: &'a [Point],
    /// Node radius, metres.
    pub radius: Real,
}

impl Reservation<'_> {
    fn at(&self, t: usize) -> Point {
        self.positions[t.min(self.positions.len() - 1)]
    }
}

/// The positions of a node following `path` (one sample per step), waiting where it must to
/// keep `radius + r_j + gap` from every reservation; `None` when no schedule exists within
/// the horizon (the steps of every reservation plus the path's own, twice over).
pub fn schedule(
    path: &[Point],
    radius: Real,
    gap: Real,
    higher: &[Reservation],
) -> Option<Vec<Point>> {
    let k_end = path.len().checked_sub(1)?;
    let ok = |k: usize, t: usize| {
        higher.iter().all(|h| {
            let need = radius + h.radius + gap;
            path[k].dist2(h.at(t)) >= need * need
        })
    };
    // The first step from which the target is safe for good.
    let settle = higher.iter().map(|h| h.positions.len()).max().unwrap_or(0);
    let park_from = (0..=settle)
        .rev()
        .find(|&t| !ok(k_end, t))
        .map_or(0, |t| t + 1);
    // No wait needed?
    if (0..=k_end).all(|k| ok(k, k)) && k_end >= park_from {
        return Some(path.to_vec());
    }
    let horizon = 2 * (settle + path.len()) + 16;
    let words = path.len().div_ceil(64);
    let mut layers: Vec<Vec<u64>> = Vec::new();
    let mut now = vec![0u64; words];
    if !ok(0, 0) {
        return None;
    }
    now[0] = 1;
    layers.push(now.clone());
    let has = |layer: &[u64], k: usize| layer[k / 64] >> (k % 64) & 1 == 1;
    let mut arrival = None;
    for t in 1..=horizon {
        let mut next = vec![0u64; words];
        let mut any = false;
        for k in 0..path.len() {
            let from = has(&now, k) || (k > 0 && has(&now, k - 1));
            if from && ok(k, t) {
                next[k / 64] |= 1 << (k % 64);
                any = true;
            }
        }
        if !any {
            return None;
        }
        layers.push(next.clone());
        now = next;
        if has(&now, k_end) && t >= park_from {
            arrival = Some(t);
            break;
        }
    }
    let t_end = arrival?;
    // Walk back, moving as late as possible so that the waiting comes first.
    let mut ks = vec![k_end; t_end + 1];
    let mut k = k_end;
    for t in (1..=t_end).rev() {
        ks[t] = k;
        if k > 0 && has(&layers[t - 1], k - 1) {
            k -= 1;
        }
        // else: it waited at k.
    }
    ks[0] = k;
    debug_assert_eq!(k, 0);
    Some(ks.into_iter().map(|k| path[k]).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(a: (Real, Real), b: (Real, Real)) -> Piece {
        Piece::Line {
            a: Point::new(a.0, a.1),
            b: Point::new(b.0, b.1),
        }
    }

    #[test]
    fn samples_are_ds_apart_on_the_curve() {
        let q = crate::geometry::QuadBezier::new(
            Point::new(0.0, 0.0),
            Point::new(2.0, 0.0),
            Point::new(2.0, 2.0),
        );
        let pieces = [
            line((-3.0, 0.0), (0.0, 0.0)),
            Piece::QuadBezier(q),
            line((2.0, 2.0), (2.0, 5.0)),
        ];
        let total: Real = pieces.iter().map(Piece::length).sum();
        let ds = 0.05;
        let s = sample_path(&pieces, ds);
        assert_eq!(s.len(), (total / ds).ceil() as usize + 1);
        for w in s.windows(2) {
            assert!(w[0].dist(w[1]) <= ds * (1.0 + 1e-9), "{}", w[0].dist(w[1]));
        }
        for w in s[..s.len() - 1].windows(2) {
            assert!(w[0].dist(w[1]) > ds * 0.99);
        }
        assert_eq!(*s.last().unwrap(), Point::new(2.0, 5.0));
    }

    // Two nodes crossing the same point at the same time: the later one waits.
    #[test]
    fn a_crossing_makes_the_lower_priority_node_wait() {
        let ds = 0.05;
        let a = sample_path(&[line((0.0, 5.0), (10.0, 5.0))], ds);
        let b = sample_path(&[line((5.0, 0.0), (5.0, 10.0))], ds);
        assert!(schedule(&b, 0.2, 0.1, &[]).unwrap().len() == b.len());
        let got = schedule(
            &b,
            0.2,
            0.1,
            &[Reservation {
                positions: &a,
                radius: 0.2,
            }],
        )
        .unwrap();
        assert!(got.len() > b.len(), "it waited");
        for (t, p) in got.iter().enumerate() {
            let q = a[t.min(a.len() - 1)];
            assert!(p.dist(q) >= 0.5 - 1e-12, "step {t}: {}", p.dist(q));
        }
        assert_eq!(got[0], b[0]);
        assert_eq!(*got.last().unwrap(), *b.last().unwrap());
    }

    #[test]
    fn a_target_taken_for_good_cannot_be_reached() {
        let a = [Point::new(5.0, 5.0)];
        let b = sample_path(&[line((0.0, 5.0), (5.0, 5.0))], 0.05);
        assert!(schedule(
            &b,
            0.2,
            0.1,
            &[Reservation {
                positions: &a,
                radius: 0.2
            }]
        )
        .is_none());
    }
}
