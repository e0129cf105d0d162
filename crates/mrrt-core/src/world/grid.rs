//! A uniform grid over the workspace: every disk is listed in each cell its bounding box
//! overlaps, stored compactly (one offsets array, one id array).
//!
//! Queries visit only the cells a shape passes through, so their cost depends on the shape's
//! size and the local obstacle density, not on the total obstacle count. Building is
//! O(n + cells); memory is O(n + cells) with the cell count capped at a few times n.

use crate::geometry::{Aabb, Disk, Point, Real};
use std::ops::ControlFlow;

pub(crate) struct Grid {
    origin: Point,
    cell: Real,
    nx: usize,
    ny: usize,
    offsets: Vec<u32>,
    ids: Vec<u32>,
}

impl Grid {
    pub(crate) fn build(area: Aabb, disks: &[Disk]) -> Grid {
        let w = area.width().max(1e-9);
        let h = area.height().max(1e-9);
        let n = disks.len();
        // Cell side: about one typical disk diameter, but never so small that the grid has
        // more cells than disks: the corner queries visit wide triangles, where empty cells
        // cost more than a few extra candidates per cell (one cell per disk measured best on
        // the paper maps, whose many small sensor nodes make the median radius small).
        let mut radii: Vec<Real> = disks.iter().map(|d| d.radius).collect();
        let median = if radii.is_empty() {
            w.max(h)
        } else {
            let mid = radii.len() / 2;
            *radii.select_nth_unstable_by(mid, |a, b| a.total_cmp(b)).1
        };
        let max_cells = n.max(64) as Real;
        let min_side = (w * h / max_cells).sqrt();
        let cell = (2.0 * median).max(min_side).max(1e-6);
        let nx = ((w / cell).ceil() as usize).clamp(1, 1 << 15);
        let ny = ((h / cell).ceil() as usize).clamp(1, 1 << 15);
        let cell = (w / nx as Real).max(h / ny as Real);
        let mut g = Grid {
            origin: area.min,
            cell,
            nx,
            ny,
            offsets: vec![0; nx * ny + 1],
            ids: Vec::new(),
        };
        // Two passes: count, then fill (CSR layout).
        for d in disks {
            let (x0, y0, x1, y1) = g.cell_range(&d.aabb());
            for iy in y0..=y1 {
                for ix in x0..=x1 {
                    g.offsets[iy * nx + ix + 1] += 1;
                }
            }
        }
        for i in 0..nx * ny {
            g.offsets[i + 1] += g.offsets[i];
        }
        let mut fill = g.offsets.clone();
        g.ids = vec![0; g.offsets[nx * ny] as usize];
        for (id, d) in disks.iter().enumerate() {
            let (x0, y0, x1, y1) = g.cell_range(&d.aabb());
            for iy in y0..=y1 {
                for ix in x0..=x1 {
                    let c = iy * nx + ix;
                    g.ids[fill[c] as usize] = id as u32;
                    fill[c] += 1;
                }
            }
        }
        g
    }

    pub(crate) fn cell_size(&self) -> Real {
        self.cell
    }

    // Truncation is the floor for the non-negative offsets that reach it (negative ones and
    // NaN clamp to 0), and unlike `floor` it is one instruction on every x86-64.
    fn clamp_ix(&self, x: Real) -> usize {
        let f = (x - self.origin.x) / self.cell;
        if f >= 0.0 {
            (f as i64 as usize).min(self.nx - 1)
        } else {
            0
        }
    }
    fn clamp_iy(&self, y: Real) -> usize {
        let f = (y - self.origin.y) / self.cell;
        if f >= 0.0 {
            (f as i64 as usize).min(self.ny - 1)
        } else {
            0
        }
    }

    /// Inclusive cell index range covering a box (clamped to the grid).
    pub(crate) fn cell_range(&self, b: &Aabb) -> (usize, usize, usize, usize) {
        (
            self.clamp_ix(b.min.x),
            self.clamp_iy(b.min.y),
            self.clamp_ix(b.max.x),
            self.clamp_iy(b.max.y),
        )
    }

    fn cell_ids(&self, ix: usize, iy: usize) -> &[u32] {
        let c = iy * self.nx + ix;
        &self.ids[self.offsets[c] as usize..self.offsets[c + 1] as usize]
    }

    /// Calls `f` with every id listed in the cells overlapping `b` (an id may come more than
    /// once, from several cells) until `f` breaks.
    pub(crate) fn visit_box(
        &self,
        b: &Aabb,
        mut f: impl FnMut(u32) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        let (x0, y0, x1, y1) = self.cell_range(b);
        for iy in y0..=y1 {
            for ix in x0..=x1 {
                for &id in self.cell_ids(ix, iy) {
                    f(id)?;
                }
            }
        }
        ControlFlow::Continue(())
    }

    /// Calls `f` with every id listed in the cells the closed polygon `poly` (any simple
    /// polygon, vertices in order) overlaps, row by row (an id may come more than once), until
    /// `f` breaks. A thin triangle across the map overlaps a small part of its bounding box;
    /// any disk that meets the polygon is listed in the cell of a common point.
    pub(crate) fn visit_polygon(
        &self,
        poly: &[Point],
        mut f: impl FnMut(u32) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        let Some(bx) = Aabb::from_points(poly) else {
            return ControlFlow::Continue(());
        };
        let (_, y0, _, y1) = self.cell_range(&bx);
        // The polygon's x-extent on the horizontal line at `y`: its edges' crossings (an
        // edge's slope dx/dy computed once).
        let mut edges = [(Point::default(), 0.0, 0.0, 0.0); 8];
        let mut heap;
        let edges: &mut [(Point, Real, Real, Real)] = if poly.len() <= edges.len() {
            &mut edges[..poly.len()]
        } else {
            heap = vec![(Point::default(), 0.0, 0.0, 0.0); poly.len()];
            &mut heap
        };
        for (k, e) in edges.iter_mut().enumerate() {
            let (u, w) = (poly[k], poly[(k + 1) % poly.len()]);
            let slope = if w.y != u.y {
                (w.x - u.x) / (w.y - u.y)
            } else {
                0.0
            };
            *e = (u, slope, u.y.min(w.y), u.y.max(w.y));
        }
        let crossings = |y: Real| -> (Real, Real) {
            let (mut lo, mut hi) = (Real::INFINITY, Real::NEG_INFINITY);
            for &(u, slope, ymin, ymax) in edges.iter() {
                if ymin <= y && y <= ymax && ymin < ymax {
                    let x = u.x + (y - u.y) * slope;
                    lo = lo.min(x);
                    hi = hi.max(x);
                }
            }
            (lo, hi)
        };
        // Rounding at a crossing: widen by a hair (an extra cell only costs time).
        let pad = 1e-9 * self.cell;
        let mut below = (Real::INFINITY, Real::NEG_INFINITY);
        for iy in y0..=y1 {
            // The strip of this row; the first and last rows reach to the polygon, so that
            // clamping at the grid's edges loses nothing. Its x-extent: the crossings of its
            // two lines (the lower one is the row below's upper one) and the vertices inside.
            let hi_y = if iy == y1 {
                bx.max.y
            } else {
                self.origin.y + (iy + 1) as Real * self.cell
            };
            let lo_y = if iy == y0 {
                bx.min.y
            } else {
                self.origin.y + iy as Real * self.cell
            };
            let above = crossings(hi_y);
            let (mut xmin, mut xmax) = (below.0.min(above.0), below.1.max(above.1));
            for &p in poly {
                if p.y >= lo_y && p.y <= hi_y {
                    xmin = xmin.min(p.x);
                    xmax = xmax.max(p.x);
                }
            }
            below = above;
            if xmin > xmax {
                continue;
            }
            let (x0, x1) = (self.clamp_ix(xmin - pad), self.clamp_ix(xmax + pad));
            for ix in x0..=x1 {
                for &id in self.cell_ids(ix, iy) {
                    f(id)?;
                }
            }
        }
        ControlFlow::Continue(())
    }

    /// Calls `f` with every id listed in the cells the segment `a`–`b` passes through
    /// (Amanatides–Woo traversal). Any disk that meets the segment is listed in one of them:
    /// a common point lies in a visited cell, and the disk is listed in every cell it overlaps.
    pub(crate) fn visit_segment(
        &self,
        a: Point,
        b: Point,
        mut f: impl FnMut(u32) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        let (mut ix, mut iy) = (self.clamp_ix(a.x), self.clamp_iy(a.y));
        let (ex, ey) = (self.clamp_ix(b.x), self.clamp_iy(b.y));
        if ix.abs_diff(ex) <= 1 && iy.abs_diff(ey) <= 1 {
            // A short segment (the search's steps): the at most four cells of its box, without
            // the traversal's set-up.
            for cy in iy.min(ey)..=iy.max(ey) {
                for cx in ix.min(ex)..=ix.max(ex) {
                    for &id in self.cell_ids(cx, cy) {
                        f(id)?;
                    }
                }
            }
            return ControlFlow::Continue(());
        }
        let d = b - a;
        let step_x: isize = if d.x > 0.0 { 1 } else { -1 };
        let step_y: isize = if d.y > 0.0 { 1 } else { -1 };
        let next_boundary = |i: usize, step: isize, o: Real| -> Real {
            let k = if step > 0 { i as Real + 1.0 } else { i as Real };
            o + k * self.cell
        };
        let mut t_max_x = if d.x != 0.0 {
            (next_boundary(ix, step_x, self.origin.x) - a.x) / d.x
        } else {
            Real::INFINITY
        };
        let mut t_max_y = if d.y != 0.0 {
            (next_boundary(iy, step_y, self.origin.y) - a.y) / d.y
        } else {
            Real::INFINITY
        };
        let t_dx = if d.x != 0.0 {
            self.cell / d.x.abs()
        } else {
            Real::INFINITY
        };
        let t_dy = if d.y != 0.0 {
            self.cell / d.y.abs()
        } else {
            Real::INFINITY
        };
        // The walk ends at the end cell; the bound guards against rounding at cell edges.
        let max_steps = self.nx + self.ny + 2;
        for _ in 0..=max_steps {
            for &id in self.cell_ids(ix, iy) {
                f(id)?;
            }
            if ix == ex && iy == ey {
                return ControlFlow::Continue(());
            }
            if t_max_x < t_max_y {
                if (step_x > 0 && ix + 1 >= self.nx) || (step_x < 0 && ix == 0) {
                    break;
                }
                ix = (ix as isize + step_x) as usize;
                t_max_x += t_dx;
            } else {
                if (step_y > 0 && iy + 1 >= self.ny) || (step_y < 0 && iy == 0) {
                    break;
                }
                iy = (iy as isize + step_y) as usize;
                t_max_y += t_dy;
            }
        }
        // Rounding left the walk beside the end cell: finish with the segment's box, which is
        // always correct (only slower).
        let bx = Aabb::new(a, a).include(b);
        self.visit_box(&bx, f)
    }

    /// Calls `f(ids, ring_inner_distance)` ring by ring around `p` (Chebyshev rings of cells),
    /// until `f` breaks or the grid is exhausted. Every cell of ring `k` is at least
    /// `(k - 1) * cell` away from `p`.
    pub(crate) fn visit_rings(&self, p: Point, mut f: impl FnMut(&[u32], Real) -> ControlFlow<()>) {
        let cx = self.clamp_ix(p.x) as isize;
        let cy = self.clamp_iy(p.y) as isize;
        let max_ring = self.nx.max(self.ny) as isize;
        for k in 0..=max_ring {
            let inner = ((k - 1).max(0)) as Real * self.cell;
            for iy in (cy - k)..=(cy + k) {
                if iy < 0 || iy >= self.ny as isize {
                    continue;
                }
                let on_edge_row = iy == cy - k || iy == cy + k;
                let xs: Vec<isize> = if on_edge_row {
                    ((cx - k)..=(cx + k)).collect()
                } else {
                    vec![cx - k, cx + k]
                };
                for ix in xs {
                    if ix < 0 || ix >= self.nx as isize {
                        continue;
                    }
                    if f(self.cell_ids(ix as usize, iy as usize), inner).is_break() {
                        return;
                    }
                }
            }
            if f(&[], (k as Real) * self.cell).is_break() {
                return;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;

    /// Crossing number (the test's own, independent of the grid).
    fn in_polygon(p: Point, poly: &[Point]) -> bool {
        let mut inside = false;
        for k in 0..poly.len() {
            let (u, w) = (poly[k], poly[(k + 1) % poly.len()]);
            if (u.y > p.y) != (w.y > p.y) && p.x < u.x + (p.y - u.y) / (w.y - u.y) * (w.x - u.x) {
                inside = !inside;
            }
        }
        inside
    }

    #[test]
    fn polygon_visits_every_disk_that_meets_it() {
        // Judged by sampling: a lattice of points inside the polygon (triangles, and simple
        // quadrilaterals, convex or not) and points along its edges; a disk containing any of
        // them must be visited.
        let area = Aabb::new(Point::new(0.0, 0.0), Point::new(60.0, 40.0));
        let mut rng = Rng::new(11);
        let mut checked = 0;
        for round in 0..300 {
            let n = 1 + (rng.range(0.0, 80.0) as usize);
            let disks = rng.disks(
                n,
                Aabb::new(Point::new(-5.0, -5.0), Point::new(65.0, 45.0)),
                (0.1, 4.0),
            );
            let grid = Grid::build(area, &disks);
            let k = 3 + round % 2;
            // Vertices may lie outside the grid (clamping must lose nothing); ordered by angle
            // around a centre, so the polygon is simple (star-shaped).
            let c = Point::new(rng.range(0.0, 60.0), rng.range(0.0, 40.0));
            let poly = rng.star_polygon(k, c, (0.5, 40.0));
            let mut seen = vec![false; n];
            let _ = grid.visit_polygon(&poly, |id| {
                seen[id as usize] = true;
                ControlFlow::Continue(())
            });
            let bx = Aabb::from_points(&poly).expect("points");
            let mut samples = Vec::new();
            for i in 0..=150 {
                for j in 0..=150 {
                    let p = Point::new(
                        bx.min.x + bx.width() * i as Real / 150.0,
                        bx.min.y + bx.height() * j as Real / 150.0,
                    );
                    if in_polygon(p, &poly) {
                        samples.push(p);
                    }
                }
            }
            for i in 0..k {
                let (u, w) = (poly[i], poly[(i + 1) % k]);
                samples.extend((0..=300).map(|j| u.lerp(w, j as Real / 300.0)));
            }
            for (id, d) in disks.iter().enumerate() {
                // Only the parts of the polygon inside the grid are promised (a world's disks
                // all lie inside it).
                let meets = samples
                    .iter()
                    .any(|&p| area.contains(p) && (p - d.center).norm2() < d.radius * d.radius);
                if meets {
                    checked += 1;
                    assert!(
                        seen[id],
                        "round {round}: disk {id} meets {poly:?} but was not visited"
                    );
                }
            }
        }
        assert!(checked > 1000, "only {checked} disks met a polygon");
    }
}
