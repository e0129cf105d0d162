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
        // far more cells than disks.
        let mut radii: Vec<Real> = disks.iter().map(|d| d.radius).collect();
        let median = if radii.is_empty() {
            w.max(h)
        } else {
            let mid = radii.len() / 2;
            *radii.select_nth_unstable_by(mid, |a, b| a.total_cmp(b)).1
        };
        let max_cells = (4 * n).max(64) as Real;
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

    fn clamp_ix(&self, x: Real) -> usize {
        let f = ((x - self.origin.x) / self.cell).floor();
        if f.is_nan() || f < 0.0 {
            0
        } else {
            (f as usize).min(self.nx - 1)
        }
    }
    fn clamp_iy(&self, y: Real) -> usize {
        let f = ((y - self.origin.y) / self.cell).floor();
        if f.is_nan() || f < 0.0 {
            0
        } else {
            (f as usize).min(self.ny - 1)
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
