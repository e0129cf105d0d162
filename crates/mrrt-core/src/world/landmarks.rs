//! Landmarks for the guide's A*: the distances over a raster's free cells from a few cells
//! far apart, so that a search's heuristic can be the lower bound they give (the "ALT"
//! heuristic of Goldberg and Harrelson) rather than the octile distance alone.
//!
//! The distances are those of the raster's 8-connected free cells with the guide's diagonal
//! rule (a diagonal step between two free side neighbours, or past a blocked one from or to a
//! tight cell) and no other test: the guide
//! takes a subset of those steps (a step by a tight cell may be refused), so a distance here is
//! never longer than the guide's, and for landmark `l`, `|d(l, goal) - d(l, n)|` is a
//! consistent lower bound on the guide's distance from `n` to the goal (the triangle
//! inequality). A tighter heuristic leaves the costs of the chains found the same and expands
//! fewer cells: behind a wall the octile distance counts every cell on the near side as
//! promising, a landmark behind the wall does not.

use super::raster::Raster;

/// How many landmarks a raster keeps.
pub const LANDMARKS: usize = 4;

/// The distances from [`LANDMARKS`] cells to every cell of a raster, in the padded layout of
/// [`Raster::padded`].
#[derive(Clone, Debug)]
pub struct Landmarks {
    /// Per padded cell, its distance (in cells) from each landmark, `LANDMARKS` in a row;
    /// infinite for a cell the landmark cannot reach, and for blocked cells.
    dist: Vec<[f32; LANDMARKS]>,
    /// The landmarks' padded indices.
    pub cells: Vec<usize>,
}

impl Landmarks {
    /// Landmarks of `raster` placed far apart in its largest connected free region: the first
    /// is the region's cell nearest the raster's lower-left corner, each next one the cell of
    /// the region farthest from all chosen so far.
    pub fn build(raster: &Raster) -> Self {
        let state = raster.padded();
        let w = raster.nx + 2;
        let n = state.len();
        let mut dist = vec![[f32::INFINITY; LANDMARKS]; n];
        let mut cells = Vec::new();
        let masks = step_masks(state, w);
        let mut from = first_landmark(state, &masks, w);
        let mut d = vec![UNREACHED; n];
        let mut nearest = vec![UNREACHED; n];
        let mut buckets = vec![Vec::new(); RING];
        for l in 0..LANDMARKS {
            let Some(k) = from else { break };
            cells.push(k);
            dial(&masks, w, k, &mut d, &mut buckets);
            for ((row, &dk), near) in dist.iter_mut().zip(&d).zip(&mut nearest) {
                // Rounded down, so that float rounding never lifts a bound above the truth.
                if dk != UNREACHED {
                    row[l] = (dk as f32 / SIDE as f32) * (1.0 - 1e-6);
                }
                *near = (*near).min(dk);
            }
            from = farthest(&nearest).filter(|&k| nearest[k] > 0);
        }
        Landmarks { dist, cells }
    }

    /// The landmarks' distances to padded cell `k`.
    #[inline]
    pub fn of(&self, k: usize) -> &[f32; LANDMARKS] {
        &self.dist[k]
    }

    /// The lower bound on the distance between padded cells whose landmark distances are `a`
    /// and `b`: infinite when a landmark reaches one and not the other (no chain joins them).
    #[inline]
    pub fn bound(a: &[f32; LANDMARKS], b: &[f32; LANDMARKS]) -> f32 {
        let mut h = 0.0f32;
        for l in 0..LANDMARKS {
            // Both unreachable gives NaN, which max ignores.
            h = h.max((a[l] - b[l]).abs());
        }
        h
    }
}

/// A side step's length in the integer units of the landmarks' search, and a diagonal step's
/// (41 / 29 = 1.41379 is below the square root of 2, so every distance found is a lower bound on
/// the true one, within 0.03 %).
const SIDE: u32 = 29;
const DIAGONAL: u32 = 41;
/// The buckets of the search's ring: more than the longest step.
const RING: usize = 64;
/// The distance of a cell not reached.
const UNREACHED: u32 = u32::MAX;

/// The cell with the largest distance reached in `d` (ties to the lowest index); `None` when
/// no cell is reached.
fn farthest(d: &[u32]) -> Option<usize> {
    let mut best: Option<(u32, usize)> = None;
    for (k, &x) in d.iter().enumerate() {
        if x != UNREACHED && best.is_none_or(|(b, _)| x > b) {
            best = Some((x, k));
        }
    }
    best.map(|(_, k)| k)
}

/// The cell of the largest 8-connected free region (by the guide's diagonal rule) that comes
/// first in the padded layout (lowest row, then lowest column). The regions are those of the
/// side steps of `masks` alone, which a diagonal between tight cells past blocked side cells
/// may split: it only places the first landmark.
fn first_landmark(state: &[u8], masks: &[u8], w: usize) -> Option<usize> {
    let offsets = offsets(w);
    let mut label = vec![false; state.len()];
    let mut stack = Vec::new();
    let mut best: Option<(usize, usize)> = None;
    for s in 0..state.len() {
        if state[s] == Raster::BLOCKED || label[s] {
            continue;
        }
        label[s] = true;
        stack.push(s);
        let mut size = 0;
        while let Some(k) = stack.pop() {
            size += 1;
            for (i, &o) in offsets.iter().enumerate().take(4) {
                let kn = k.wrapping_add_signed(o);
                if masks[k] & (1 << i) != 0 && !label[kn] {
                    label[kn] = true;
                    stack.push(kn);
                }
            }
        }
        if best.is_none_or(|(b, _)| size > b) {
            best = Some((size, s));
        }
    }
    best.map(|(_, s)| s)
}

/// Per padded cell, a bit for each of its eight steps that the guide's rule allows (bit `i`
/// for [`offsets`]`[i]`): to a free cell, a diagonal between two free side neighbours or, from
/// or to a tight cell, past a blocked one.
/// Blocked cells allow none.
fn step_masks(state: &[u8], w: usize) -> Vec<u8> {
    let free = |k: usize| state[k] != Raster::BLOCKED;
    let tight = |k: usize| state[k] & Raster::TIGHT != 0;
    // A free cell is never on the blocked border, so its neighbours' indices are in range.
    let mask = |k: usize| {
        if !free(k) {
            return 0;
        }
        let (e, wv, nn, s) = (free(k + 1), free(k - 1), free(k + w), free(k - w));
        let diag = |kn: usize, a: bool, b: bool| (a && b || tight(k) || tight(kn)) && free(kn);
        e as u8
            | (wv as u8) << 1
            | (nn as u8) << 2
            | (s as u8) << 3
            | (diag(k + w + 1, nn, e) as u8) << 4
            | (diag(k - w + 1, s, e) as u8) << 5
            | (diag(k + w - 1, nn, wv) as u8) << 6
            | (diag(k - w - 1, s, wv) as u8) << 7
    };
    (0..state.len()).map(mask).collect()
}

/// The index offsets of the eight steps in a padded raster of rows `w`: east, west, north,
/// south, then the diagonals north-east, south-east, north-west, south-west.
fn offsets(w: usize) -> [isize; 8] {
    let w = w as isize;
    [1, -1, w, -w, w + 1, -w + 1, w - 1, -w - 1]
}

/// Distances from padded cell `from` into `d` ([`UNREACHED`] where not reached) over the steps
/// `masks` allows: Dijkstra's search with a ring of buckets (Dial's), the step lengths being
/// small integers.
fn dial(masks: &[u8], w: usize, from: usize, d: &mut [u32], buckets: &mut [Vec<usize>]) {
    let offsets = offsets(w);
    d.fill(UNREACHED);
    d[from] = 0;
    buckets[0].push(from);
    let mut queued = 1usize;
    let mut at = 0u32;
    while queued > 0 {
        let b = at as usize % RING;
        while let Some(k) = buckets[b].pop() {
            queued -= 1;
            if d[k] != at {
                continue;
            }
            let mut m = masks[k];
            while m != 0 {
                let i = m.trailing_zeros() as usize;
                m &= m - 1;
                let kn = k.wrapping_add_signed(offsets[i]);
                let dn = at + if i < 4 { SIDE } else { DIAGONAL };
                if dn < d[kn] {
                    d[kn] = dn;
                    buckets[dn as usize % RING].push(kn);
                    queued += 1;
                }
            }
        }
        at += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Aabb, Point, Real};

    /// Distances from cell `from` over the free cells of `r` by the guide's rule, by a plain
    /// Dijkstra over (column, row) pairs with the exact step lengths.
    fn brute(r: &Raster, from: (usize, usize)) -> Vec<f64> {
        let idx = |i: usize, j: usize| j * r.nx + i;
        let free = |i: i64, j: i64| i >= 0 && j >= 0 && !r.is_blocked(i as usize, j as usize);
        let mut d = vec![f64::INFINITY; r.nx * r.ny];
        let mut done = vec![false; r.nx * r.ny];
        d[idx(from.0, from.1)] = 0.0;
        loop {
            let Some(k) = (0..d.len())
                .filter(|&k| !done[k] && d[k].is_finite())
                .min_by(|&a, &b| d[a].total_cmp(&d[b]))
            else {
                return d;
            };
            done[k] = true;
            let (i, j) = ((k % r.nx) as i64, (k / r.nx) as i64);
            for (di, dj) in [
                (1, 0),
                (-1, 0),
                (0, 1),
                (0, -1),
                (1, 1),
                (1, -1),
                (-1, 1),
                (-1, -1),
            ] {
                let (a, b) = (i + di, j + dj);
                let diagonal = di != 0 && dj != 0;
                let tight =
                    r.is_tight(i as usize, j as usize) || r.is_tight(a as usize, b as usize);
                if !free(a, b) || (diagonal && !(free(i + di, j) && free(i, j + dj) || tight)) {
                    continue;
                }
                let step = if diagonal {
                    std::f64::consts::SQRT_2
                } else {
                    1.0
                };
                let kn = idx(a as usize, b as usize);
                d[kn] = d[kn].min(d[k] + step);
            }
        }
    }

    #[test]
    fn landmark_distances_are_lower_bounds_within_a_tenth_of_a_percent() {
        let mut rng = crate::sampling::Rng::new(3);
        let mut landmarks = 0;
        for n in 0..300 {
            let (nx, ny) = (1 + n % 23, 1 + n * 7 % 19);
            let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(nx as Real, ny as Real));
            let mut r = Raster::new(bounds, bounds.min, 1.0, 0.0);
            let fill = rng.range(0.0, 0.5);
            for j in 0..ny {
                for i in 0..nx {
                    if rng.unit() < fill {
                        r.block(i, j);
                    }
                }
            }
            let lm = r.landmarks();
            let w = nx + 2;
            let cell = |k: usize| (k % w - 1, k / w - 1);
            for (l, &k) in lm.cells.iter().enumerate() {
                landmarks += 1;
                assert!(!r.is_blocked(cell(k).0, cell(k).1));
                let truth = brute(&r, cell(k));
                for j in 0..ny {
                    for i in 0..nx {
                        let (t, got) = (truth[j * nx + i], lm.of((j + 1) * w + i + 1)[l] as f64);
                        if t.is_finite() {
                            assert!(got <= t && got >= t * 0.999, "raster {n}: {got} {t}");
                        } else {
                            assert_eq!(got, f64::INFINITY, "raster {n}");
                        }
                    }
                }
            }
            // A bound between two cells never exceeds their distance.
            for _ in 0..10 {
                let pick = |rng: &mut crate::sampling::Rng| {
                    let i = rng.range(0.0, nx as Real) as usize % nx;
                    (i, rng.range(0.0, ny as Real) as usize % ny)
                };
                let (a, b) = (pick(&mut rng), pick(&mut rng));
                if r.is_blocked(a.0, a.1) || r.is_blocked(b.0, b.1) {
                    continue;
                }
                let t = brute(&r, a)[b.1 * nx + b.0];
                let at = |c: (usize, usize)| lm.of((c.1 + 1) * w + c.0 + 1);
                let h = Landmarks::bound(at(a), at(b)) as f64;
                assert!(
                    h <= t || (h.is_infinite() && t.is_infinite()),
                    "raster {n}: {h} {t}"
                );
            }
        }
        assert!(landmarks > 600, "{landmarks}");
    }
}
