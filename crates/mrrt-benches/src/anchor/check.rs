//! How deep a polyline goes into the blocked cells of a grid, by dense sampling.

use mrrt_core::world::OccupancyGrid;
use mrrt_core::{Point, Real};

/// Samples per cell side along each segment, besides the points named below.
const SAMPLES_PER_CELL: Real = 64.0;

/// The deepest any point of `path` lies inside a blocked cell or outside the grid, metres
/// (0 when it never does).
///
/// Each segment is sampled every 1/64 of a cell, at every crossing of a grid line, and, in
/// each piece between two crossings (a piece lies in one cell), at the deepest point of that
/// cell's square along the piece. The last makes the answer exact: the depth in a square is
/// the least of four distances that vary linearly along the piece, so its largest value is at
/// an end of the piece or where two of them are equal. Cost: O(length / cell) a segment.
pub fn penetration(g: &OccupancyGrid, path: &[Point]) -> Real {
    path.windows(2)
        .map(|s| segment_penetration(g, s[0], s[1]))
        .fold(0.0, Real::max)
}

fn segment_penetration(g: &OccupancyGrid, a: Point, b: Point) -> Real {
    let res = g.resolution();
    let o = g.origin();
    let d = b - a;
    let mut ts = vec![0.0, 1.0];
    let n = (a.dist(b) / res * SAMPLES_PER_CELL).ceil() as usize;
    ts.extend((1..n).map(|k| k as Real / n as Real));
    // Crossings of the vertical and horizontal grid lines.
    for (p, q, o) in [(a.x, b.x, o.x), (a.y, b.y, o.y)] {
        if p != q {
            let (lo, hi) = (p.min(q), p.max(q));
            let first = ((lo - o) / res).ceil() as i64;
            let last = ((hi - o) / res).floor() as i64;
            for i in first..=last {
                ts.push((o + i as Real * res - p) / (q - p));
            }
        }
    }
    ts.retain(|t| (0.0..=1.0).contains(t));
    ts.sort_by(Real::total_cmp);
    ts.dedup();
    let at = |t: Real| a + d * t;
    let mut worst = ts.iter().map(|&t| depth(g, at(t))).fold(0.0, Real::max);
    for w in ts.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        let Some(cell) = cell_of(g, at(0.5 * (t0 + t1))) else {
            continue;
        };
        let bx = g.cell_box(cell.0, cell.1);
        if !g.is_blocked(cell.0, cell.1) {
            continue;
        }
        // Distances to the four sides along the piece: c + m·t.
        let lines = [
            (a.x - bx.min.x, d.x),
            (bx.max.x - a.x, -d.x),
            (a.y - bx.min.y, d.y),
            (bx.max.y - a.y, -d.y),
        ];
        let inside = |t: Real| {
            lines
                .iter()
                .map(|&(c, m)| c + m * t)
                .fold(Real::MAX, Real::min)
        };
        let mut best = inside(t0).max(inside(t1));
        for i in 0..4 {
            for j in i + 1..4 {
                let (ci, mi) = lines[i];
                let (cj, mj) = lines[j];
                if mi != mj {
                    let t = (cj - ci) / (mi - mj);
                    if t0 < t && t < t1 {
                        best = best.max(inside(t));
                    }
                }
            }
        }
        worst = worst.max(best);
    }
    worst
}

/// The cell holding `p` (`None` outside the grid).
fn cell_of(g: &OccupancyGrid, p: Point) -> Option<(usize, usize)> {
    let o = g.origin();
    let c = ((p.x - o.x) / g.resolution()).floor();
    let r = ((p.y - o.y) / g.resolution()).floor();
    (c >= 0.0 && r >= 0.0 && (c as usize) < g.width() && (r as usize) < g.height())
        .then_some((c as usize, r as usize))
}

/// How far `p` is inside a blocked cell, or outside the grid; 0 elsewhere.
fn depth(g: &OccupancyGrid, p: Point) -> Real {
    let out = -g.extent().depth(p);
    if out > 0.0 {
        return out;
    }
    match cell_of(g, p) {
        Some((c, r)) if g.is_blocked(c, r) => g.cell_box(c, r).depth(p).max(0.0),
        _ => 0.0,
    }
}
