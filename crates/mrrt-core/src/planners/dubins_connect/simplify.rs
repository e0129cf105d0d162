//! Shortcuts of a chain of Dubins paths, the way OMPL's `PathSimplifier::simplifyMax` works in
//! a Dubins space: reduce the vertices (here greedily, from the start, farthest first), then
//! shortcut between random points along the path, and repeat while that shortens it.

use super::path_free;
use crate::geometry::{dubins_shortest, DubinsPath, Pose, Real};
use crate::sampling::Rng;
use crate::world::CollisionChecker;

/// Most collision checks one call of [`shortcut`] makes.
const MAX_CHECKS: usize = 4_000;
/// Most rounds (vertex reduction then random shortcuts).
const MAX_ROUNDS: usize = 8;
/// A shortcut must be shorter than the stretch it replaces by this much (metres, plus the same
/// fraction of the stretch) to be taken.
const GAIN: Real = 1e-9;

/// Shorten `chain` — Dubins paths of one turning radius, each starting at the pose where the
/// previous one ends, all free — by replacing stretches of it with the shortest Dubins path
/// between their ends where that is free and shorter. Returns the new chain (from the same
/// start to the same end, within round-off) and whether it changed.
///
/// Each round first tries, from each vertex in turn, the farthest later vertex it reaches by a
/// shorter free path (dropping the vertices between), then shortcuts between random points of
/// the path (their poses on it, so a vertex need not be one end). Rounds repeat while they
/// shorten the path, at most 8, with at most 4,000 collision checks in all; the random points
/// come from `rng`, so the result is deterministic for its state. Cost: O(n²) Dubins solves
/// for n vertices per round, plus the bounded checks.
pub fn shortcut<C: CollisionChecker + ?Sized>(
    checker: &C,
    chain: &[DubinsPath],
    rng: &mut Rng,
) -> (Vec<DubinsPath>, bool) {
    let Some(last) = chain.last() else {
        return (Vec::new(), false);
    };
    let mut s = Shortcuts {
        checker,
        radius: chain[0].radius,
        end: last.end(),
        edges: chain.to_vec(),
        checks: 0,
    };
    let original = total(chain);
    for _ in 0..MAX_ROUNDS {
        let before = total(&s.edges);
        // reduceVertices: drop the vertices a shortcut skips
        s.reduce_vertices();
        // shortcutPath: join random points of the path
        let attempts = (10 * s.edges.len()).clamp(50, 500);
        for _ in 0..attempts {
            if s.checks >= MAX_CHECKS {
                break;
            }
            let len = total(&s.edges);
            let (u, v) = (rng.range(0.0, len), rng.range(0.0, len));
            s.between_points(u.min(v), u.max(v));
        }
        if s.checks >= MAX_CHECKS || total(&s.edges) >= before - gain(before) {
            break;
        }
    }
    let changed = total(&s.edges) < original;
    (s.edges, changed)
}

fn total(edges: &[DubinsPath]) -> Real {
    edges.iter().map(DubinsPath::length).sum()
}

fn gain(length: Real) -> Real {
    GAIN * (1.0 + length)
}

struct Shortcuts<'a, C: ?Sized> {
    checker: &'a C,
    radius: Real,
    /// Where the chain ends.
    end: Pose,
    edges: Vec<DubinsPath>,
    checks: usize,
}

impl<C: CollisionChecker + ?Sized> Shortcuts<'_, C> {
    /// Vertex `j`: the start of edge `j`, or the end after the last edge.
    fn vertex(&self, j: usize) -> Pose {
        self.edges.get(j).map_or(self.end, |e| e.start)
    }

    /// The shortest Dubins path from `a` to `b` if it is free and shorter than `old` metres.
    fn better(&mut self, a: Pose, b: Pose, old: Real) -> Option<DubinsPath> {
        let path = dubins_shortest(a, b, self.radius)?;
        if path.length() >= old - gain(old) || self.checks >= MAX_CHECKS {
            return None;
        }
        self.checks += 1;
        path_free(self.checker, &path).then_some(path)
    }

    /// From each vertex in turn, replace the edges up to the farthest vertex it reaches by a
    /// shorter free path.
    fn reduce_vertices(&mut self) {
        let mut i = 0;
        while i + 1 < self.edges.len() {
            for j in (i + 2..=self.edges.len()).rev() {
                let old = total(&self.edges[i..j]);
                if let Some(p) = self.better(self.vertex(i), self.vertex(j), old) {
                    self.edges.splice(i..j, [p]);
                    break;
                }
            }
            i += 1;
        }
    }

    /// Edge index and offset along it of the point `s` metres along the chain.
    fn locate(&self, s: Real) -> (usize, Real) {
        let mut left = s;
        for (i, e) in self.edges.iter().enumerate() {
            if left < e.length() {
                return (i, left);
            }
            left -= e.length();
        }
        let n = self.edges.len() - 1;
        (n, self.edges[n].length())
    }

    /// Replace the stretch between the points `s1 < s2` metres along the chain by the
    /// shortest Dubins path between their poses, if it is free and shorter.
    fn between_points(&mut self, s1: Real, s2: Real) {
        let (e1, o1) = self.locate(s1);
        let (e2, o2) = self.locate(s2);
        let (a, b) = (self.edges[e1].pose_at(o1), self.edges[e2].pose_at(o2));
        let Some(p) = self.better(a, b, s2 - s1) else {
            return;
        };
        let head = self.edges[e1].truncated(o1);
        let tail = self.edges[e2].suffix(o2);
        let middle = [head, p, tail].into_iter().filter(|e| e.length() > 0.0);
        self.edges.splice(e1..=e2, middle.collect::<Vec<_>>());
    }
}
