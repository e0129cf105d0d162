//! The raster target selection counts gains on: square cells, one bit each (set when the
//! cell's centre is covered), with word-at-a-time counting of the unset cells in a disc.
//! Its error against the exact area is at most the cells the union's boundary crosses.

use crate::geometry::{Aabb, Disk, Point, Real};

/// A raster of the workspace: square cells of side `cell`, one bit each (row-major, rows of
/// whole 64-bit words), set when the cell's centre is covered.
#[derive(Clone, Debug)]
pub struct Raster {
    /// The rectangle rastered.
    pub rect: Aabb,
    /// Cell side, metres.
    pub cell: Real,
    /// Cells across.
    pub nx: usize,
    /// Cells up.
    pub ny: usize,
    words_per_row: usize,
    bits: Vec<u64>,
}

impl Raster {
    /// An empty raster of `rect` with cells of about `cell` metres (rounded so whole cells
    /// tile the rectangle).
    pub fn new(rect: Aabb, cell: Real) -> Raster {
        let nx = ((rect.width() / cell).ceil() as usize).max(1);
        let ny = ((rect.height() / cell).ceil() as usize).max(1);
        let words_per_row = nx.div_ceil(64);
        Raster {
            rect,
            cell: rect.width() / nx as Real,
            nx,
            ny,
            words_per_row,
            bits: vec![0; words_per_row * ny],
        }
    }
    fn cell_h(&self) -> Real {
        self.rect.height() / self.ny as Real
    }
    /// The centre of cell `(ix, iy)`.
    pub fn center(&self, ix: usize, iy: usize) -> Point {
        Point::new(
            self.rect.min.x + (ix as Real + 0.5) * self.cell,
            self.rect.min.y + (iy as Real + 0.5) * self.cell_h(),
        )
    }
    /// Whether cell `(ix, iy)` is set.
    pub fn get(&self, ix: usize, iy: usize) -> bool {
        self.bits[iy * self.words_per_row + ix / 64] >> (ix % 64) & 1 == 1
    }
    /// Set cell `(ix, iy)`.
    pub fn set(&mut self, ix: usize, iy: usize) {
        self.bits[iy * self.words_per_row + ix / 64] |= 1 << (ix % 64);
    }
    /// For each row the disc meets, the columns `[i0, i1)` whose centres lie inside it.
    fn rows(&self, d: &Disk) -> impl Iterator<Item = (usize, usize, usize)> + '_ {
        let h = self.cell_h();
        let y_lo = ((d.center.y - d.radius - self.rect.min.y) / h - 0.5)
            .ceil()
            .max(0.0) as usize;
        let y_hi = ((d.center.y + d.radius - self.rect.min.y) / h - 0.5).floor();
        let y_hi = if y_hi < 0.0 {
            0
        } else {
            (y_hi as usize + 1).min(self.ny)
        };
        let d = *d;
        (y_lo..y_hi).filter_map(move |iy| {
            let y = self.rect.min.y + (iy as Real + 0.5) * h;
            let w2 = d.radius * d.radius - (y - d.center.y) * (y - d.center.y);
            if w2 < 0.0 {
                return None;
            }
            let w = w2.sqrt();
            let lo = ((d.center.x - w - self.rect.min.x) / self.cell - 0.5)
                .ceil()
                .max(0.0);
            let hi = ((d.center.x + w - self.rect.min.x) / self.cell - 0.5).floor();
            if hi < lo || hi < 0.0 {
                return None;
            }
            Some((iy, lo as usize, (hi as usize + 1).min(self.nx)))
        })
    }
    /// Set every cell whose centre lies in `d`.
    pub fn paint(&mut self, d: &Disk) {
        let rows: Vec<_> = self.rows(d).collect();
        for (iy, i0, i1) in rows {
            for ix in i0..i1 {
                self.set(ix, iy);
            }
        }
    }
    /// Set every cell whose centre lies in the box `b` (a blocked cell of a map: its area is
    /// no coverage to gain).
    pub fn paint_box(&mut self, b: &Aabb) {
        let h = self.cell_h();
        let span = |lo: Real, hi: Real, o: Real, c: Real, n: usize| {
            let a = ((lo - o) / c - 0.5).ceil().max(0.0) as usize;
            let z = (((hi - o) / c - 0.5).floor() + 1.0).clamp(0.0, n as Real) as usize;
            a.min(z)..z
        };
        let xs = span(b.min.x, b.max.x, self.rect.min.x, self.cell, self.nx);
        for iy in span(b.min.y, b.max.y, self.rect.min.y, h, self.ny) {
            for ix in xs.clone() {
                self.set(ix, iy);
            }
        }
    }
    /// Set every cell whose centre passes `inside` (polygon obstacles: no coverage to gain).
    pub fn paint_where(&mut self, inside: impl Fn(Point) -> bool) {
        for iy in 0..self.ny {
            for ix in 0..self.nx {
                if inside(self.center(ix, iy)) {
                    self.set(ix, iy);
                }
            }
        }
    }
    /// How many cells with their centre in `d` are not set.
    pub fn unset_in(&self, d: &Disk) -> usize {
        let mut n = 0;
        for (iy, i0, i1) in self.rows(d) {
            let row = &self.bits[iy * self.words_per_row..(iy + 1) * self.words_per_row];
            n += count_zeros(row, i0, i1);
        }
        n
    }
    /// Cells set.
    pub fn count(&self) -> usize {
        self.bits.iter().map(|w| w.count_ones() as usize).sum()
    }
    /// Fraction of cells set.
    pub fn fraction(&self) -> Real {
        self.count() as Real / (self.nx * self.ny) as Real
    }
}

/// Zero bits in columns `[i0, i1)` of a row.
fn count_zeros(row: &[u64], i0: usize, i1: usize) -> usize {
    let mut n = 0;
    let mut i = i0;
    while i < i1 {
        let w = i / 64;
        let lo = i % 64;
        let hi = (i1 - w * 64).min(64);
        let mask = if hi - lo == 64 {
            u64::MAX
        } else {
            ((1u64 << (hi - lo)) - 1) << lo
        };
        n += (!row[w] & mask).count_ones() as usize;
        i = w * 64 + hi;
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn raster_counts_unset_cells_in_a_disc() {
        let r = Aabb::new(Point::new(0.0, 0.0), Point::new(100.0, 50.0));
        let mut ras = Raster::new(r, 0.5);
        let d = Disk::new(Point::new(30.0, 20.0), 8.0);
        let n = ras.unset_in(&d);
        assert!((n as Real * 0.25 - PI * 64.0).abs() < 4.0, "{n}");
        ras.paint(&d);
        assert_eq!(ras.unset_in(&d), 0);
        assert_eq!(ras.count(), n);
        assert_eq!(ras.unset_in(&Disk::new(Point::new(70.0, 20.0), 8.0)), n);
    }
}
