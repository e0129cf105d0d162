//! Target selection: where the mobile nodes should park to restore the most coverage.
//!
//! Greedy maximum coverage: with the coverage of the working static nodes rastered, pick the
//! candidate whose sensing disc covers the most uncovered cells, mark them covered, and
//! repeat, once per mobile node (stopping early when no candidate adds anything). Coverage is
//! monotone and submodular in the set of chosen positions, so the greedy choice covers at
//! least (1 − 1/e) ≈ 63% of what the best choice of as many positions among the same
//! candidates would (Nemhauser, Wolsey and Fisher 1978), as measured on the raster.
//!
//! Candidates: a square grid of spacing `candidate_spacing`, plus the centroid of each
//! connected hole (uncovered cells, 4-connected). A candidate is kept when a mobile node can
//! park there (outside every obstacle and node grown by the node's radius and margin) and
//! reach it: it must connect to the grid of centres flood-filled from some mobile node's
//! start along free segments. Chosen targets keep apart so that parked nodes do not touch.

use super::raster::Raster;
use crate::geometry::{Disk, Point, Real};
use crate::world::{CollisionChecker, MapWorld};
use serde::Serialize;

/// A chosen target.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Target {
    /// Where the node parks, metres.
    pub position: Point,
    /// Area it adds to the coverage on the raster when chosen, square metres.
    pub gain: Real,
}

/// What target selection needs to know.
pub struct TargetProblem<'a> {
    /// Coverage by the working static nodes.
    pub covered: &'a Raster,
    /// Sensing radius of a mobile node, metres.
    pub sensing_radius: Real,
    /// Where a parked node may stand (every obstacle, node and mobile start grown).
    pub park: &'a MapWorld,
    /// Where a moving node may pass (obstacles and static nodes grown; mobile nodes left out).
    pub pass: &'a MapWorld,
    /// The mobile nodes' start positions.
    pub starts: &'a [Point],
    /// Smallest distance between two targets, metres.
    pub separation: Real,
    /// Grid spacing of the candidates, metres.
    pub spacing: Real,
    /// How many targets at most.
    pub count: usize,
}

/// The greedy targets (at most `count`), and how many candidates were considered.
pub fn choose_targets(p: &TargetProblem) -> (Vec<Target>, usize) {
    let reach = Reach::flood(p.pass, p.starts, (p.spacing * 0.25).clamp(0.1, 0.25));
    let rect = p.covered.rect;
    let mut cands: Vec<Point> = Vec::new();
    let nx = (rect.width() / p.spacing).floor() as usize;
    let ny = (rect.height() / p.spacing).floor() as usize;
    for iy in 0..=ny {
        for ix in 0..=nx {
            cands.push(Point::new(
                rect.min.x + ix as Real * p.spacing,
                rect.min.y + iy as Real * p.spacing,
            ));
        }
    }
    cands.extend(hole_centroids(p.covered));
    cands.retain(|&c| p.park.point_free(c) && reach.reaches(p.pass, c));
    let n_cands = cands.len();
    let mut covered = p.covered.clone();
    let cell_area = rect.area() / (covered.nx * covered.ny) as Real;
    let mut chosen: Vec<Target> = Vec::new();
    while chosen.len() < p.count {
        let mut best: Option<(usize, usize)> = None;
        for (k, &c) in cands.iter().enumerate() {
            if chosen.iter().any(|t| t.position.dist(c) < p.separation) {
                continue;
            }
            let gain = covered.unset_in(&Disk::new(c, p.sensing_radius));
            if gain > 0 && best.is_none_or(|(_, g)| gain > g) {
                best = Some((k, gain));
            }
        }
        let Some((k, gain)) = best else { break };
        let c = cands[k];
        covered.paint(&Disk::new(c, p.sensing_radius));
        chosen.push(Target {
            position: c,
            gain: gain as Real * cell_area,
        });
    }
    (chosen, n_cands)
}

/// The centroid of each 4-connected region of unset cells.
fn hole_centroids(r: &Raster) -> Vec<Point> {
    let mut seen = vec![false; r.nx * r.ny];
    let mut out = Vec::new();
    let mut stack = Vec::new();
    for iy in 0..r.ny {
        for ix in 0..r.nx {
            if seen[iy * r.nx + ix] || r.get(ix, iy) {
                continue;
            }
            let (mut sx, mut sy, mut n) = (0.0, 0.0, 0usize);
            seen[iy * r.nx + ix] = true;
            stack.push((ix, iy));
            while let Some((x, y)) = stack.pop() {
                let c = r.center(x, y);
                sx += c.x;
                sy += c.y;
                n += 1;
                let mut visit = |x: usize, y: usize| {
                    if !seen[y * r.nx + x] && !r.get(x, y) {
                        seen[y * r.nx + x] = true;
                        stack.push((x, y));
                    }
                };
                if x > 0 {
                    visit(x - 1, y);
                }
                if x + 1 < r.nx {
                    visit(x + 1, y);
                }
                if y > 0 {
                    visit(x, y - 1);
                }
                if y + 1 < r.ny {
                    visit(x, y + 1);
                }
            }
            out.push(Point::new(sx / n as Real, sy / n as Real));
        }
    }
    out
}

/// Cell centres reachable from the starts: a flood fill over the grid of cell centres in which
/// two neighbouring centres connect when the segment between them is free (checked exactly),
/// so every centre reached has a free polyline to some start.
struct Reach {
    origin: Point,
    cell: Real,
    nx: usize,
    ny: usize,
    reached: Vec<bool>,
}

impl Reach {
    fn flood(world: &MapWorld, starts: &[Point], cell: Real) -> Reach {
        let b = world.bounds();
        let nx = ((b.width() / cell).floor() as usize).max(1);
        let ny = ((b.height() / cell).floor() as usize).max(1);
        let mut r = Reach {
            origin: b.min,
            cell,
            nx,
            ny,
            reached: vec![false; nx * ny],
        };
        let free: Vec<bool> = (0..nx * ny)
            .map(|k| world.point_free(r.center(k % nx, k / nx)))
            .collect();
        let mut stack: Vec<(usize, usize)> = Vec::new();
        for &s in starts {
            for (ix, iy) in r.around(s) {
                let k = iy * nx + ix;
                if free[k] && !r.reached[k] && world.segment_free(s, r.center(ix, iy)) {
                    r.reached[k] = true;
                    stack.push((ix, iy));
                }
            }
        }
        while let Some((x, y)) = stack.pop() {
            let here = r.center(x, y);
            let mut next = Vec::with_capacity(4);
            if x > 0 {
                next.push((x - 1, y));
            }
            if x + 1 < nx {
                next.push((x + 1, y));
            }
            if y > 0 {
                next.push((x, y - 1));
            }
            if y + 1 < ny {
                next.push((x, y + 1));
            }
            for (a, b) in next {
                let k = b * nx + a;
                if free[k] && !r.reached[k] && world.segment_free(here, r.center(a, b)) {
                    r.reached[k] = true;
                    stack.push((a, b));
                }
            }
        }
        r
    }
    fn center(&self, ix: usize, iy: usize) -> Point {
        self.origin
            + Point::new(
                (ix as Real + 0.5) * self.cell,
                (iy as Real + 0.5) * self.cell,
            )
    }
    /// The cells of the 3 × 3 block around the cell holding `p`.
    fn around(&self, p: Point) -> Vec<(usize, usize)> {
        let fx = ((p.x - self.origin.x) / self.cell).floor() as i64;
        let fy = ((p.y - self.origin.y) / self.cell).floor() as i64;
        let mut v = Vec::with_capacity(9);
        for dy in -1..=1 {
            for dx in -1..=1 {
                let (x, y) = (fx + dx, fy + dy);
                if x >= 0 && y >= 0 && (x as usize) < self.nx && (y as usize) < self.ny {
                    v.push((x as usize, y as usize));
                }
            }
        }
        v
    }
    /// Whether `p` sees a reached cell centre next to it.
    fn reaches(&self, world: &MapWorld, p: Point) -> bool {
        self.around(p)
            .into_iter()
            .any(|(x, y)| self.reached[y * self.nx + x] && world.segment_free(p, self.center(x, y)))
    }
}
