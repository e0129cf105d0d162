//! A coarse raster of the free space: square cells over the bounds. A cell is *blocked* when
//! its centre lies in a grown obstacle or outside the bounds, *tight* when it lies within a pad
//! of one, and open otherwise. M-RRT's guide searches it (see `planners/guide.rs`): a side
//! step between open cells needs no check (the pad of half a cell holds it), a step to or from
//! a tight cell is checked exactly, and every path is checked again at the end (which also
//! catches the rare obstacle in the middle of a diagonal step between open cells).
//!
//! A blocked cell may be given a free point that stands for it instead of its centre (a disk
//! world does so across gaps narrower than a cell): it is then tight, and the guide checks
//! every step to or from it between the points.
//!
//! A world made of boxes (a grid's cells) may also mark cells *clear*: a cell whose square
//! meets no obstacle and keeps farther than the growth less half a cell from every one. A step
//! between two clear cells, or a diagonal step across four, is then free without a check: it
//! runs through the squares of its cells at least half a cell inside their union, so every
//! obstacle is farther from it than half a cell plus the distance to the union.

use super::cells::dist2_point_box;
use super::landmarks::Landmarks;
use crate::geometry::{Aabb, Point, Real, Segment};
use std::sync::{Arc, Mutex};

/// Square cells of side `cell` from `origin`, `nx × ny` of them, blocked or not.
#[derive(Clone, Debug)]
pub struct Raster {
    /// The lower-left corner of cell (0, 0).
    pub origin: Point,
    /// The side of a cell, metres.
    pub cell: Real,
    /// Columns.
    pub nx: usize,
    /// Rows.
    pub ny: usize,
    /// How near an obstacle's grown boundary a centre is tight, metres.
    pub pad: Real,
    /// Per cell: 0 open, 1 tight, 2 blocked.
    state: Vec<u8>,
    /// Per cell, whether it is clear (see the module doc); empty when the raster claims none.
    clear: Vec<bool>,
    /// Per cell, a free point that stands for the cell instead of its centre; empty when no
    /// cell has one (see [`Raster::set_point`]).
    points: Vec<Option<Point>>,
    /// The states with a blocked border one cell wide, built on first need ([`Raster::padded`]).
    padded: std::sync::OnceLock<Vec<u8>>,
    /// The guide's landmarks, built on request ([`Raster::landmarks`]).
    landmarks: std::sync::OnceLock<Landmarks>,
}

impl PartialEq for Raster {
    fn eq(&self, o: &Self) -> bool {
        (self.origin, self.cell, self.nx, self.ny, self.pad)
            == (o.origin, o.cell, o.nx, o.ny, o.pad)
            && self.state == o.state
            && self.clear == o.clear
            && self.points == o.points
    }
}

impl Raster {
    /// Cells of side `cell` covering `bounds`, centres aligned to `origin` (a cell's corner),
    /// each blocked when its centre is outside the bounds and tight within `pad` of their edge.
    pub fn new(bounds: Aabb, origin: Point, cell: Real, pad: Real) -> Self {
        let first = |lo: Real, o: Real| o + ((lo - o) / cell).floor() * cell;
        let origin = Point::new(first(bounds.min.x, origin.x), first(bounds.min.y, origin.y));
        let count = |hi: Real, o: Real| (((hi - o) / cell).ceil() as usize).max(1);
        let (nx, ny) = (count(bounds.max.x, origin.x), count(bounds.max.y, origin.y));
        let mut r = Raster {
            origin,
            cell,
            nx,
            ny,
            pad,
            state: vec![OPEN; nx * ny],
            clear: Vec::new(),
            points: Vec::new(),
            padded: std::sync::OnceLock::new(),
            landmarks: std::sync::OnceLock::new(),
        };
        for j in 0..ny {
            for i in 0..nx {
                let depth = bounds.depth(r.centre(i, j));
                r.mark(i, j, depth, 0.0);
            }
        }
        r
    }

    /// A raster of about `cells` cells along the longer side of `bounds`, padded by half a
    /// cell (an obstacle between two free centres a cell apart then touches neither step).
    pub fn over(bounds: Aabb, cells: usize) -> Self {
        let side = bounds.width().max(bounds.height()) / cells.max(1) as Real;
        Raster::new(bounds, bounds.min, side, 0.5 * side)
    }

    /// The centre of cell `(i, j)`.
    pub fn centre(&self, i: usize, j: usize) -> Point {
        Point::new(
            self.origin.x + (i as Real + 0.5) * self.cell,
            self.origin.y + (j as Real + 0.5) * self.cell,
        )
    }

    /// The point that stands for cell `(i, j)` in a chain: the free point set for it
    /// ([`Raster::set_point`]), else its centre.
    pub fn point(&self, i: usize, j: usize) -> Point {
        match self.points.get(j * self.nx + i) {
            Some(Some(p)) => *p,
            _ => self.centre(i, j),
        }
    }

    /// Whether cell `(i, j)` has a point of its own ([`Raster::set_point`]).
    pub fn has_point(&self, i: usize, j: usize) -> bool {
        i < self.nx && j < self.ny && matches!(self.points.get(j * self.nx + i), Some(Some(_)))
    }

    /// Let the free point `p`, inside cell `(i, j)`, stand for it instead of its centre: the
    /// cell becomes tight, so that every step to or from it is checked exactly between the
    /// points. A gap narrower than a cell between two obstacles may hold no centre (or only
    /// one too near a rim), but may hold such a point.
    pub fn set_point(&mut self, i: usize, j: usize, p: Point) {
        if i < self.nx && j < self.ny {
            if self.points.is_empty() {
                self.points = vec![None; self.nx * self.ny];
            }
            self.padded.take();
            self.landmarks.take();
            self.points[j * self.nx + i] = Some(p);
            self.state[j * self.nx + i] = TIGHT;
        }
    }

    /// The columns (`along_x`) or rows whose centres lie in `[lo, hi]`.
    pub(crate) fn cells_across(&self, lo: Real, hi: Real, along_x: bool) -> std::ops::Range<usize> {
        match along_x {
            true => self.span(lo, hi, self.origin.x, self.nx),
            false => self.span(lo, hi, self.origin.y, self.ny),
        }
    }

    /// The cell that holds `p`, if it lies over the raster.
    pub fn cell_of(&self, p: Point) -> Option<(usize, usize)> {
        let i = ((p.x - self.origin.x) / self.cell).floor();
        let j = ((p.y - self.origin.y) / self.cell).floor();
        (i >= 0.0 && j >= 0.0 && (i as usize) < self.nx && (j as usize) < self.ny)
            .then_some((i as usize, j as usize))
    }

    /// Whether cell `(i, j)` is blocked (cells off the raster are).
    pub fn is_blocked(&self, i: usize, j: usize) -> bool {
        i >= self.nx || j >= self.ny || self.state[j * self.nx + i] == BLOCKED
    }

    /// The cells' states in rows of `nx + 2` with a blocked border one cell wide (cell
    /// `(i, j)` at `(j + 1)(nx + 2) + i + 1`), so that a search needs no bounds test: 0 open,
    /// [`Raster::TIGHT`] tight, [`Raster::BLOCKED`] blocked, a free cell's state with
    /// [`Raster::CLEAR`] added when it is clear. Built once, on first need after the cells are
    /// marked (marking again discards it).
    pub fn padded(&self) -> &[u8] {
        self.padded.get_or_init(|| {
            let w = self.nx + 2;
            let mut out = vec![BLOCKED; w * (self.ny + 2)];
            for j in 0..self.ny {
                let row = j * self.nx..(j + 1) * self.nx;
                let to = &mut out[(j + 1) * w + 1..(j + 1) * w + 1 + self.nx];
                to.copy_from_slice(&self.state[row.clone()]);
                if !self.clear.is_empty() {
                    for (s, &c) in to.iter_mut().zip(&self.clear[row]) {
                        if c && *s != BLOCKED {
                            *s |= CLEAR;
                        }
                    }
                }
            }
            out
        })
    }

    /// The landmarks of the free cells (see [`Landmarks`]), built on the first call.
    pub fn landmarks(&self) -> &Landmarks {
        self.landmarks.get_or_init(|| Landmarks::build(self))
    }

    /// Whether cell `(i, j)` is clear (see the module doc): free, with every step among clear
    /// cells free.
    pub fn is_clear(&self, i: usize, j: usize) -> bool {
        i < self.nx
            && j < self.ny
            && self.state[j * self.nx + i] != BLOCKED
            && self.clear.get(j * self.nx + i) == Some(&true)
    }

    /// The state of a tight cell in [`Raster::padded`].
    pub const TIGHT: u8 = TIGHT;
    /// The state of a blocked cell in [`Raster::padded`].
    pub const BLOCKED: u8 = BLOCKED;
    /// Added to a free cell's state in [`Raster::padded`] when the cell is clear.
    pub const CLEAR: u8 = CLEAR;

    /// Whether cell `(i, j)` is tight: free, but within the pad of an obstacle.
    pub fn is_tight(&self, i: usize, j: usize) -> bool {
        i < self.nx && j < self.ny && self.state[j * self.nx + i] == TIGHT
    }

    /// Mark cell `(i, j)` blocked.
    pub fn block(&mut self, i: usize, j: usize) {
        if i < self.nx && j < self.ny {
            self.padded.take();
            self.landmarks.take();
            self.state[j * self.nx + i] = BLOCKED;
        }
    }

    /// Mark cell `(i, j)` by its centre's distance `d` beyond an obstacle grown by `grow`
    /// (negative inside): blocked inside, tight within the pad; a cell never gets freer.
    fn mark(&mut self, i: usize, j: usize, d: Real, grow: Real) {
        let s = if d < grow {
            BLOCKED
        } else if d < grow + self.pad {
            TIGHT
        } else {
            OPEN
        };
        let at = &mut self.state[j * self.nx + i];
        *at = (*at).max(s);
    }

    /// The index range of the cells whose centres may lie in `[lo, hi]` along one axis.
    fn span(&self, lo: Real, hi: Real, o: Real, n: usize) -> std::ops::Range<usize> {
        let a = ((lo - o) / self.cell - 0.5).ceil().max(0.0) as usize;
        let b = (((hi - o) / self.cell - 0.5).floor() + 1.0).clamp(0.0, n as Real) as usize;
        a.min(b)..b
    }

    /// Mark the cells whose centres lie within `radius` + pad of a shape inside the box `bx`,
    /// `dist` the distance from a centre to it: blocked within `radius`, tight within the pad
    /// beyond it.
    fn mark_near(&mut self, bx: Aabb, radius: Real, dist: impl Fn(Point) -> Real) {
        // A shape other than a box of the world that claims clear cells voids the claims.
        self.clear = Vec::new();
        self.mark_near_claims(bx, radius, 0.0, dist, |_| false);
    }

    /// [`Raster::mark_near`] keeping the claims of clear cells, over the centres within
    /// `reach` of `bx` too; a clear cell whose centre `unclaim` names loses its claim.
    fn mark_near_claims(
        &mut self,
        bx: Aabb,
        radius: Real,
        reach: Real,
        dist: impl Fn(Point) -> Real,
        unclaim: impl Fn(Point) -> bool,
    ) {
        self.padded.take();
        let reach = (radius + self.pad).max(reach);
        let xs = self.span(bx.min.x - reach, bx.max.x + reach, self.origin.x, self.nx);
        let ys = self.span(bx.min.y - reach, bx.max.y + reach, self.origin.y, self.ny);
        let claims = !self.clear.is_empty();
        for j in ys {
            for i in xs.clone() {
                let k = j * self.nx + i;
                // Nothing marks a blocked cell freer: spare its distance.
                if self.state[k] == BLOCKED {
                    continue;
                }
                let c = self.centre(i, j);
                self.mark(i, j, dist(c), radius);
                if claims && self.clear[k] && unclaim(c) {
                    self.clear[k] = false;
                }
            }
        }
    }

    /// Mark the cells near the disk of `radius` about `centre` (a grown disk).
    pub fn block_disk(&mut self, centre: Point, radius: Real) {
        let bx = Aabb::new(centre, centre);
        self.mark_near(bx, radius, |p| p.dist(centre));
    }

    /// Mark the cells near the box `b` grown by `radius` (a grown cell: a rounded square).
    pub fn block_box(&mut self, b: Aabb, radius: Real) {
        self.mark_near(b, radius, |p| dist2_point_box(p, &b).sqrt());
    }

    /// A copy without the claims of clear cells (for comparing a search with and without them).
    #[cfg(test)]
    pub(crate) fn without_claims(&self) -> Raster {
        let mut r = self.clone();
        r.clear = Vec::new();
        r.padded.take();
        r
    }

    /// Claim every cell clear, for a world made only of boxes that it marks next, each with
    /// [`Raster::block_clear_box`] (which takes back the claim for the cells near it).
    pub fn claim_clear(&mut self) {
        self.padded.take();
        self.landmarks.take();
        self.clear = vec![true; self.nx * self.ny];
    }

    /// Mark the cells near the box `b` grown by `radius` as [`Raster::block_box`] does, and
    /// take back the claim (see [`Raster::claim_clear`]) of each cell whose square overlaps `b`
    /// or lies within `radius` less half a cell of it.
    pub fn block_clear_box(&mut self, b: Aabb, radius: Real) {
        let s = self.cell;
        // Rounding: a square counts as near when within a billionth of the scale more.
        let tol = 1e-9 * (s + radius.abs());
        let lim = radius - 0.5 * s + tol;
        // The gaps between a cell's square and the box along each axis, from its centre.
        let near = move |c: Point| {
            let gap_x = (b.min.x - c.x).max(c.x - b.max.x) - 0.5 * s;
            let gap_y = (b.min.y - c.y).max(c.y - b.max.y) - 0.5 * s;
            let (dx, dy) = (gap_x.max(0.0), gap_y.max(0.0));
            (gap_x < -tol && gap_y < -tol) || (lim >= 0.0 && dx * dx + dy * dy <= lim * lim)
        };
        // The centres of the squares near the box lie within a square more than `lim` of it.
        let dist = |p: Point| dist2_point_box(p, &b).sqrt();
        self.mark_near_claims(b, radius, lim.max(0.0) + s, dist, near);
    }

    /// Mark the cells near the segment `a`–`b` grown by `radius` (an edge of a grown polygon:
    /// a capsule).
    pub fn block_segment(&mut self, a: Point, b: Point, radius: Real) {
        let s = Segment::new(a, b);
        self.mark_near(s.aabb(), radius, |p| s.dist_to_point(p));
    }
}

/// The rasters a world and its grown copies have built, by cell count and growth (a plan
/// grows the world by its margins afresh each time, and the guide asks again each plan).
#[derive(Debug, Default)]
pub struct RasterCache(Mutex<Vec<(usize, Real, Arc<Raster>)>>);

/// Rasters a cache keeps (a few margins per world).
const KEPT: usize = 8;

impl RasterCache {
    /// The raster of `cells` for growth `growth`, built by `build` the first time.
    pub fn get_or_build(
        &self,
        cells: usize,
        growth: Real,
        build: impl FnOnce() -> Raster,
    ) -> Arc<Raster> {
        let lock = || self.0.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, _, r)) = lock().iter().find(|(n, g, _)| (*n, *g) == (cells, growth)) {
            return r.clone();
        }
        let r = Arc::new(build());
        let mut kept = lock();
        if kept.len() >= KEPT {
            kept.remove(0);
        }
        kept.push((cells, growth, r.clone()));
        r
    }
}

const OPEN: u8 = 0;
const TIGHT: u8 = 1;
const BLOCKED: u8 = 2;
const CLEAR: u8 = 4;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn marks_exactly_the_centres_within_reach() {
        let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(10.0, 10.0));
        let mut r = Raster::new(bounds, bounds.min, 1.0, 0.25);
        let (c, rad) = (Point::new(4.3, 6.1), 1.7);
        r.block_disk(c, rad);
        let b = Aabb::new(Point::new(7.0, 1.0), Point::new(8.0, 2.0));
        r.block_box(b, 0.6);
        let (s0, s1) = (Point::new(1.0, 8.0), Point::new(6.0, 9.5));
        r.block_segment(s0, s1, 0.3);
        for j in 0..r.ny {
            for i in 0..r.nx {
                let p = r.centre(i, j);
                let dx = (b.min.x - p.x).max(p.x - b.max.x).max(0.0);
                let dy = (b.min.y - p.y).max(p.y - b.max.y).max(0.0);
                // Distances beyond the disk, the grown box and the bounds' edge.
                // The segment's distance by dense sampling (to 1e-4 m).
                let seg = (0..=50_000)
                    .map(|k| p.dist(s0 + (s1 - s0) * (k as Real / 50_000.0)))
                    .fold(Real::INFINITY, Real::min);
                let ds = [
                    p.dist(c) - rad,
                    (dx * dx + dy * dy).sqrt() - 0.6,
                    bounds.depth(p),
                    seg - 0.3,
                ];
                let inside = ds.iter().any(|&d| d < 0.0);
                let near = ds.iter().any(|&d| d < 0.25);
                assert_eq!(r.is_blocked(i, j), inside, "{p:?}");
                assert_eq!(r.is_tight(i, j), near && !inside, "{p:?}");
            }
        }
        assert_eq!((r.nx, r.ny), (10, 10));
        assert_eq!(r.cell_of(Point::new(9.99, 0.0)), Some((9, 0)));
        assert_eq!(r.cell_of(Point::new(10.5, 0.0)), None);
    }

    #[test]
    fn claims_show_in_the_padded_states_and_another_shape_voids_them() {
        let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(10.0, 10.0));
        let mut r = Raster::new(bounds, bounds.min, 1.0, 0.5);
        r.claim_clear();
        let b = Aabb::new(Point::new(4.0, 4.0), Point::new(5.0, 5.0));
        r.block_clear_box(b, 0.3);
        let w = r.nx + 2;
        let at = |r: &Raster, i: usize, j: usize| r.padded()[(j + 1) * w + i + 1];
        // The box's own cell is blocked; its neighbours are tight and clear, being half a
        // cell from the box's growth along their steps; a far cell open and clear.
        assert_eq!(at(&r, 4, 4), Raster::BLOCKED);
        assert_eq!(at(&r, 5, 4), Raster::TIGHT | Raster::CLEAR);
        assert_eq!(at(&r, 5, 5), Raster::TIGHT | Raster::CLEAR);
        assert_eq!(at(&r, 8, 8), Raster::CLEAR);
        assert!(r.is_clear(5, 4) && !r.is_clear(4, 4));
        // Grown by more than half a cell, the box takes back the claim of the cell touching
        // it at a corner (its side neighbours are blocked), not of those a cell away.
        let mut grown = Raster::new(bounds, bounds.min, 1.0, 0.5);
        grown.claim_clear();
        grown.block_clear_box(b, 0.6);
        assert_eq!(at(&grown, 5, 4), Raster::BLOCKED);
        assert_eq!(at(&grown, 5, 5), Raster::TIGHT);
        assert!(grown.is_clear(6, 4) && grown.is_clear(6, 6));
        // A disk marked afterwards voids every claim, and the padded states are built anew.
        r.block_disk(Point::new(8.5, 8.5), 0.5);
        assert!((0..r.nx).all(|i| (0..r.ny).all(|j| !r.is_clear(i, j))));
        assert_eq!(at(&r, 5, 4), Raster::TIGHT);
        assert_eq!(at(&r, 8, 8), Raster::BLOCKED);
    }
}
