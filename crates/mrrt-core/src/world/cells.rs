//! Occupancy grids: a bitset of blocked cells, and the world of those cells grown by the robot
//! radius (each blocked square becomes a rounded square), answered exactly.
//!
//! The bitset is the index: a query visits the rows its shape crosses and, in each row, the
//! 64-cell words of the columns it spans, so its cost grows with the shape's size in cells,
//! never with the map's. Each candidate cell is then tested exactly (closest distance between
//! the segment, curve or point and the square), so the answers are those of the rounded
//! squares themselves, not of a distance transform.

use super::checker::{CollisionChecker, CoverageQueries, Interval};
use super::polygons::distance::{dist2_arc_segment, dist2_curve_segment_inner};
use super::raster::{Raster, RasterCache};
use crate::geometry::{convex_hull, Aabb, CircleArc, Point, QuadBezier, Real, Segment};
use crate::path::Piece;
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::ops::ControlFlow;
use std::sync::OnceLock;

/// A grid of square cells, each free or blocked, `resolution` metres on a side, its lower-left
/// corner at `origin`. Cell `(c, r)` is column `c` from the left and row `r` from the **bottom**
/// (loaders flip files written top row first): the square
/// `[ox + c·res, ox + (c+1)·res] × [oy + r·res, oy + (r+1)·res]`. One bit per cell.
#[derive(Clone, PartialEq)]
pub struct OccupancyGrid {
    width: usize,
    height: usize,
    resolution: Real,
    origin: Point,
    words_per_row: usize,
    bits: Vec<u64>,
    blocked: usize,
}

impl std::fmt::Debug for OccupancyGrid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "OccupancyGrid({} x {} cells of {} m at ({}, {}), {} blocked)",
            self.width, self.height, self.resolution, self.origin.x, self.origin.y, self.blocked
        )
    }
}

impl OccupancyGrid {
    /// A grid of `width × height` free cells. Panics on a zero size or a resolution that is not
    /// a positive finite number (the loaders check these first and report them).
    pub fn new(width: usize, height: usize, resolution: Real, origin: Point) -> Self {
        assert!(width > 0 && height > 0, "an occupancy grid needs cells");
        assert!(resolution.is_finite() && resolution > 0.0);
        let words_per_row = width.div_ceil(64);
        OccupancyGrid {
            width,
            height,
            resolution,
            origin,
            words_per_row,
            bits: vec![0; words_per_row * height],
            blocked: 0,
        }
    }

    /// A grid from rows of text written top row first, as a map is drawn: `blocked(ch)` says
    /// which characters are blocked. Every row must have the same width.
    pub fn from_rows_top_down(
        rows: &[&str],
        resolution: Real,
        origin: Point,
        blocked: impl Fn(char) -> bool,
    ) -> Self {
        let width = rows.first().map_or(0, |r| r.chars().count());
        let mut g = OccupancyGrid::new(width, rows.len(), resolution, origin);
        let h = rows.len();
        for (i, row) in rows.iter().enumerate() {
            for (c, ch) in row.chars().enumerate() {
                if blocked(ch) {
                    g.set(c, h - 1 - i, true);
                }
            }
        }
        g
    }

    /// Columns.
    pub fn width(&self) -> usize {
        self.width
    }
    /// Rows.
    pub fn height(&self) -> usize {
        self.height
    }
    /// Side of a cell, metres.
    pub fn resolution(&self) -> Real {
        self.resolution
    }
    /// Lower-left corner of cell (0, 0), metres.
    pub fn origin(&self) -> Point {
        self.origin
    }
    /// Number of blocked cells.
    pub fn blocked_count(&self) -> usize {
        self.blocked
    }
    /// The area the grid covers, `[origin, origin + (width, height)·res]`.
    pub fn extent(&self) -> Aabb {
        let r = self.resolution;
        Aabb::new(
            self.origin,
            Point::new(
                self.origin.x + self.width as Real * r,
                self.origin.y + self.height as Real * r,
            ),
        )
    }
    /// Bytes the cells take (the bitset).
    pub fn bytes(&self) -> usize {
        self.bits.len() * 8
    }

    /// The cells as bytes, 1 blocked and 0 free, row by row from the **top** row (as an image
    /// is stored), `width` bytes a row.
    pub fn to_bytes_top_down(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.width * self.height);
        for r in (0..self.height).rev() {
            out.extend((0..self.width).map(|c| self.is_blocked(c, r) as u8));
        }
        out
    }

    /// The blocked cells on the rim of the blocked region: those with a free cell (or the
    /// grid's edge) among their eight neighbours. A shape that starts outside the blocked
    /// region and comes within any distance of it comes within that distance of a rim cell
    /// first, so queries that know their start is free need look at the rim only.
    pub fn rim(&self) -> OccupancyGrid {
        let mut rim = OccupancyGrid::new(self.width, self.height, self.resolution, self.origin);
        let n = self.words_per_row;
        // Word-parallel: per row, the cells whose row-neighbours both are blocked (a bit past
        // either end of the row is free), then the interior is where that holds in the rows
        // below, at and above; the rim is the rest of the blocked cells.
        let across = |r: usize| -> Vec<u64> {
            let row = &self.bits[r * n..(r + 1) * n];
            (0..n)
                .map(|w| {
                    let left = row[w] << 1 | if w > 0 { row[w - 1] >> 63 } else { 0 };
                    let right = row[w] >> 1 | if w + 1 < n { row[w + 1] << 63 } else { 0 };
                    row[w] & left & right
                })
                .collect()
        };
        let none = vec![0u64; n];
        let (mut below, mut here) = (none.clone(), across(0));
        for r in 0..self.height {
            let above = if r + 1 < self.height {
                across(r + 1)
            } else {
                none.clone()
            };
            for w in 0..n {
                let k = r * n + w;
                let interior = below[w] & here[w] & above[w];
                rim.bits[k] = self.bits[k] & !interior;
                rim.blocked += rim.bits[k].count_ones() as usize;
            }
            below = std::mem::replace(&mut here, above);
        }
        rim
    }

    /// Mark cell `(c, r)` (row from the bottom) blocked or free.
    pub fn set(&mut self, c: usize, r: usize, blocked: bool) {
        let i = r * self.words_per_row + c / 64;
        let m = 1u64 << (c % 64);
        let was = self.bits[i] & m != 0;
        if was != blocked {
            self.bits[i] ^= m;
            if blocked {
                self.blocked += 1;
            } else {
                self.blocked -= 1;
            }
        }
    }

    /// Whether cell `(c, r)` (row from the bottom) is blocked; `false` outside the grid.
    pub fn is_blocked(&self, c: usize, r: usize) -> bool {
        c < self.width && r < self.height && {
            self.bits[r * self.words_per_row + c / 64] & (1u64 << (c % 64)) != 0
        }
    }

    /// The square of cell `(c, r)`.
    pub fn cell_box(&self, c: usize, r: usize) -> Aabb {
        let s = self.resolution;
        let x = self.origin.x + c as Real * s;
        let y = self.origin.y + r as Real * s;
        Aabb::new(Point::new(x, y), Point::new(x + s, y + s))
    }

    /// Column of `x` (may be outside `0..width`).
    fn col_of(&self, x: Real) -> i64 {
        ((x - self.origin.x) / self.resolution).floor() as i64
    }
    /// Row of `y` (may be outside `0..height`).
    fn row_of(&self, y: Real) -> i64 {
        ((y - self.origin.y) / self.resolution).floor() as i64
    }
    fn clamp_col(&self, c: i64) -> usize {
        c.clamp(0, self.width as i64 - 1) as usize
    }
    fn clamp_row(&self, r: i64) -> usize {
        r.clamp(0, self.height as i64 - 1) as usize
    }

    /// Visit the blocked cells of row `r` with columns in `c0..=c1`.
    fn visit_row(
        &self,
        r: usize,
        c0: usize,
        c1: usize,
        f: &mut impl FnMut(usize, usize) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        let row = &self.bits[r * self.words_per_row..(r + 1) * self.words_per_row];
        for (w, &bits) in row.iter().enumerate().take(c1 / 64 + 1).skip(c0 / 64) {
            let mut word = bits;
            if w == c0 / 64 {
                word &= !0u64 << (c0 % 64);
            }
            if w == c1 / 64 && c1 % 64 != 63 {
                word &= (1u64 << (c1 % 64 + 1)) - 1;
            }
            while word != 0 {
                let c = w * 64 + word.trailing_zeros() as usize;
                f(c, r)?;
                word &= word - 1;
            }
        }
        ControlFlow::Continue(())
    }

    /// Visit the blocked cells meeting the box `b` (clipped to the grid).
    fn visit_box(
        &self,
        b: &Aabb,
        mut f: impl FnMut(usize, usize) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        let (c0, c1) = (self.col_of(b.min.x), self.col_of(b.max.x));
        let (r0, r1) = (self.row_of(b.min.y), self.row_of(b.max.y));
        if c1 < 0 || r1 < 0 || c0 >= self.width as i64 || r0 >= self.height as i64 {
            return ControlFlow::Continue(());
        }
        let (c0, c1) = (self.clamp_col(c0), self.clamp_col(c1));
        for r in self.clamp_row(r0)..=self.clamp_row(r1) {
            self.visit_row(r, c0, c1, &mut f)?;
        }
        ControlFlow::Continue(())
    }

    /// Visit the blocked cells whose square comes within `reach` of the segment `a`–`b` (and
    /// perhaps a few more).
    fn visit_near_segment(
        &self,
        a: Point,
        b: Point,
        reach: Real,
        f: impl FnMut(usize, usize) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        self.visit_near_convex(&[a, b], reach, f)
    }

    /// Visit the blocked cells whose square comes within `reach` of the convex polygon `pts`
    /// (a segment, a triangle, ...; and perhaps a few more): per row of cells, the columns the
    /// polygon, clipped to the row's slab grown by `reach`, spans, grown by `reach`. The part
    /// of a convex polygon in a slab spans what the parts of its edges in the slab span.
    fn visit_near_convex(
        &self,
        pts: &[Point],
        reach: Real,
        mut f: impl FnMut(usize, usize) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        let s = self.resolution;
        let (lo_y, hi_y) = pts
            .iter()
            .fold((Real::INFINITY, Real::NEG_INFINITY), |(l, h), p| {
                (l.min(p.y), h.max(p.y))
            });
        let (r0, r1) = (self.row_of(lo_y - reach), self.row_of(hi_y + reach));
        if r1 < 0 || r0 >= self.height as i64 {
            return ControlFlow::Continue(());
        }
        let n = pts.len();
        for r in self.clamp_row(r0)..=self.clamp_row(r1) {
            let y_lo = self.origin.y + r as Real * s - reach;
            let y_hi = y_lo + s + 2.0 * reach;
            let (mut x_min, mut x_max) = (Real::INFINITY, Real::NEG_INFINITY);
            for i in 0..n {
                let (a, b) = (pts[i], pts[(i + 1) % n]);
                let d = b - a;
                // The part of the edge inside the slab y_lo <= y <= y_hi.
                let (t0, t1) = if d.y == 0.0 {
                    if a.y < y_lo || a.y > y_hi {
                        continue;
                    }
                    (0.0, 1.0)
                } else {
                    let (u, v) = ((y_lo - a.y) / d.y, (y_hi - a.y) / d.y);
                    (u.min(v).max(0.0), u.max(v).min(1.0))
                };
                if t0 > t1 {
                    continue;
                }
                let (xa, xb) = (a.x + d.x * t0, a.x + d.x * t1);
                x_min = x_min.min(xa.min(xb));
                x_max = x_max.max(xa.max(xb));
            }
            if x_min > x_max {
                continue;
            }
            let (c0, c1) = (self.col_of(x_min - reach), self.col_of(x_max + reach));
            if c1 < 0 || c0 >= self.width as i64 {
                continue;
            }
            self.visit_row(r, self.clamp_col(c0), self.clamp_col(c1), &mut f)?;
        }
        ControlFlow::Continue(())
    }
}

// -- exact tests against one square -------------------------------------------------------

/// Squared distance from `p` to the box `b` (0 inside).
pub(crate) fn dist2_point_box(p: Point, b: &Aabb) -> Real {
    let dx = (b.min.x - p.x).max(0.0).max(p.x - b.max.x);
    let dy = (b.min.y - p.y).max(0.0).max(p.y - b.max.y);
    dx * dx + dy * dy
}

/// Squared distance from the segment `a`–`b` to the box `bx` (0 when they meet). Two disjoint
/// convex polygons are nearest at a vertex of one of them, so the ends against the box and the
/// box's corners against the segment cover every case.
pub(crate) fn dist2_segment_box(a: Point, b: Point, bx: &Aabb) -> Real {
    let (lo, hi) = clip_params(a, b, bx, false);
    if lo <= hi {
        return 0.0;
    }
    let s = Segment::new(a, b);
    bx.corners().iter().map(|&c| s.dist2_to_point(c)).fold(
        dist2_point_box(a, bx).min(dist2_point_box(b, bx)),
        Real::min,
    )
}

/// Squared distance from the convex hull of a curve (a Bézier's control triangle, or an arc's
/// box given by its corners) to a box: a lower bound of the curve's, cheap beside it.
fn dist2_hull_box(hull: &[Point], bx: &Aabb) -> Real {
    if let [a, b, c] = *hull {
        if in_triangle((bx.min + bx.max) * 0.5, &[a, b, c]) {
            return 0.0;
        }
        return dist2_segment_box(a, b, bx)
            .min(dist2_segment_box(b, c, bx))
            .min(dist2_segment_box(c, a, bx));
    }
    let h = Aabb::from_points(hull).expect("a curve's hull has points");
    let dx = (bx.min.x - h.max.x).max(h.min.x - bx.max.x).max(0.0);
    let dy = (bx.min.y - h.max.y).max(h.min.y - bx.max.y).max(0.0);
    dx * dx + dy * dy
}

/// Squared distance from the piece to the box (0 when they meet). A curve that meets the
/// closed box starts inside it or crosses its boundary, and one that does not is nearest to
/// it at a point of the boundary, so the box's sides answer; and only the sides whose outer
/// closed half-plane holds a point of the curve's convex hull `hull` (the nearest point of
/// the box to a point outside lies on a side that the point is not strictly inside of).
fn dist2_piece_box(piece: &Piece, hull: &[Point], bx: &Aabb) -> Real {
    if let Piece::Line { a, b } = piece {
        return dist2_segment_box(*a, *b, bx);
    }
    if dist2_point_box(piece.start(), bx) == 0.0 {
        return 0.0;
    }
    // Sides in order bottom, right, top, left, side i from corner i to corner i + 1.
    let c = bx.corners();
    let outside = [
        hull.iter().any(|p| p.y <= bx.min.y),
        hull.iter().any(|p| p.x >= bx.max.x),
        hull.iter().any(|p| p.y >= bx.max.y),
        hull.iter().any(|p| p.x <= bx.min.x),
    ];
    let mut best = Real::INFINITY;
    match piece {
        Piece::QuadBezier(q) => {
            for i in 0..4 {
                if outside[i] || outside[(i + 3) % 4] {
                    best = best.min(q.closest_param(c[i]).1);
                }
            }
            for i in 0..4 {
                if outside[i] {
                    best = best.min(dist2_curve_segment_inner(q, c[i], c[(i + 1) % 4]));
                }
            }
        }
        Piece::Arc {
            center,
            radius,
            start_angle,
            end_angle,
        } => {
            let (lo, hi) = (start_angle.min(*end_angle), start_angle.max(*end_angle));
            for i in 0..4 {
                if outside[i] {
                    let d2 = dist2_arc_segment(*center, *radius, lo, hi, c[i], c[(i + 1) % 4]);
                    best = best.min(d2);
                }
            }
        }
        Piece::Line { .. } => unreachable!("lines answered above"),
    }
    best
}

/// The parameter interval `(lo, hi)` of the segment `a + t·(b - a)`, `t` in `[0, 1]`, inside
/// the box; `open` asks for the open box (strictly inside). Empty when `lo >= hi` (open) or
/// `lo > hi` (closed).
fn clip_params(a: Point, b: Point, bx: &Aabb, open: bool) -> (Real, Real) {
    let d = b - a;
    let (mut lo, mut hi) = (0.0, 1.0);
    for (p, dp, min, max) in [
        (a.x, d.x, bx.min.x, bx.max.x),
        (a.y, d.y, bx.min.y, bx.max.y),
    ] {
        if dp == 0.0 {
            let inside = if open {
                p > min && p < max
            } else {
                p >= min && p <= max
            };
            if !inside {
                return (1.0, 0.0);
            }
        } else {
            let (u, v) = ((min - p) / dp, (max - p) / dp);
            lo = Real::max(lo, u.min(v));
            hi = Real::min(hi, u.max(v));
        }
    }
    (lo, hi)
}

/// Whether the segment `a`–`b` meets the open set of points nearer than `r` to the box `bx`
/// (for `r = 0`: the open box itself).
pub(crate) fn segment_meets_rounded_box(a: Point, b: Point, bx: &Aabb, r: Real) -> bool {
    if r <= 0.0 {
        let (lo, hi) = clip_params(a, b, bx, true);
        return lo < hi || (a == b && lo <= hi);
    }
    // Every point of the segment is within half its length of its middle: a box that far
    // beyond `r` from the middle is out of reach (most candidates near a short segment).
    let half = 0.5 * a.dist(b);
    if dist2_point_box(a.lerp(b, 0.5), bx) >= (r + half) * (r + half) * (1.0 + 1e-9) {
        return false;
    }
    let rr = r * r;
    if dist2_point_box(a, bx) < rr || dist2_point_box(b, bx) < rr {
        return true;
    }
    let (lo, hi) = clip_params(a, b, bx, false);
    lo <= hi
        || bx
            .corners()
            .iter()
            .any(|&c| Segment::new(a, b).dist2_to_point(c) < rr)
}

/// The real roots of `a t² + b t + c = 0` strictly inside (0, 1).
/// At most ten parameters in [0, 1], on the stack.
struct Params {
    t: [Real; 10],
    n: usize,
}

impl Params {
    fn push(&mut self, t: Real) {
        self.t[self.n] = t;
        self.n += 1;
    }
}

fn roots_in_unit(a: Real, b: Real, c: Real, out: &mut Params) {
    let mut push = |t: Real| {
        if t > 0.0 && t < 1.0 {
            out.push(t);
        }
    };
    if a.abs() < 1e-300 {
        if b != 0.0 {
            push(-c / b);
        }
        return;
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return;
    }
    let sq = disc.sqrt();
    // The numerically stable pair.
    let q = -0.5 * (b + b.signum() * sq);
    if q != 0.0 {
        push(q / a);
        push(c / q);
    } else {
        push(-b / (2.0 * a));
    }
}

/// Whether the curve passes strictly inside the open box `(x0, x1) × (y0, y1)`. Membership
/// changes only where a coordinate crosses a side's line, so the midpoints of the pieces
/// between those parameters decide.
fn curve_meets_open_box(q: &QuadBezier, bx: &Aabb) -> bool {
    if bx.min.x >= bx.max.x || bx.min.y >= bx.max.y {
        return false;
    }
    let mut ts = Params { t: [0.0; 10], n: 0 };
    ts.push(0.0);
    ts.push(1.0);
    for (p0, p1, p2, sides) in [
        (q.p0.x, q.p1.x, q.p2.x, [bx.min.x, bx.max.x]),
        (q.p0.y, q.p1.y, q.p2.y, [bx.min.y, bx.max.y]),
    ] {
        let (a, b) = (p0 - 2.0 * p1 + p2, 2.0 * (p1 - p0));
        for v in sides {
            roots_in_unit(a, b, p0 - v, &mut ts);
        }
    }
    let ts = &mut ts.t[..ts.n];
    ts.sort_unstable_by(Real::total_cmp);
    let inside = |p: Point| p.x > bx.min.x && p.x < bx.max.x && p.y > bx.min.y && p.y < bx.max.y;
    ts.windows(2)
        .any(|w| w[1] > w[0] && inside(q.eval(0.5 * (w[0] + w[1]))))
        || inside(q.p0)
        || inside(q.p2)
}

/// Pushes the parameters `t` in [0, 1] of `arc` (angle `start + t * sweep`) at which the
/// circle's x (`along_x`) or y coordinate equals `v`.
fn arc_params_at(arc: &CircleArc, along_x: bool, v: Real, ts: &mut Vec<Real>) {
    let (c, r) = (arc.center, arc.radius);
    let sweep = arc.sweep();
    if r <= 0.0 || sweep == 0.0 {
        return;
    }
    let u = (v - if along_x { c.x } else { c.y }) / r;
    if !(-1.0..=1.0).contains(&u) {
        return;
    }
    let roots = if along_x {
        let a = u.acos();
        [a, -a]
    } else {
        let a = u.asin();
        [a, PI - a]
    };
    let (lo, hi) = if sweep > 0.0 {
        (arc.start_angle, arc.end_angle)
    } else {
        (arc.end_angle, arc.start_angle)
    };
    for theta in roots {
        let mut k = ((lo - theta) / TAU).ceil();
        while theta + k * TAU <= hi {
            ts.push(((theta + k * TAU - arc.start_angle) / sweep).clamp(0.0, 1.0));
            k += 1.0;
        }
    }
}

/// Whether the arc has a point inside the open box: between consecutive parameters where the
/// arc crosses a line of the box's sides it is wholly inside or wholly outside, so the
/// midpoint of each such piece decides, and the ends.
fn arc_meets_open_box(arc: &CircleArc, bx: &Aabb) -> bool {
    if bx.min.x >= bx.max.x || bx.min.y >= bx.max.y {
        return false;
    }
    let inside = |p: Point| p.x > bx.min.x && p.x < bx.max.x && p.y > bx.min.y && p.y < bx.max.y;
    if inside(arc.start()) || inside(arc.end()) {
        return true;
    }
    let mut ts = vec![0.0, 1.0];
    for (along_x, v) in [
        (true, bx.min.x),
        (true, bx.max.x),
        (false, bx.min.y),
        (false, bx.max.y),
    ] {
        arc_params_at(arc, along_x, v, &mut ts);
    }
    ts.sort_unstable_by(Real::total_cmp);
    ts.windows(2)
        .any(|w| w[1] > w[0] && inside(arc.eval(0.5 * (w[0] + w[1]))))
}

/// The box grown by `r` across x and the box grown by `r` across y: with the open disks of
/// radius `r` at its corners, they make up the box grown by `r`.
fn cross_boxes(bx: &Aabb, r: Real) -> [Aabb; 2] {
    [
        Aabb::new(
            Point::new(bx.min.x - r, bx.min.y),
            Point::new(bx.max.x + r, bx.max.y),
        ),
        Aabb::new(
            Point::new(bx.min.x, bx.min.y - r),
            Point::new(bx.max.x, bx.max.y + r),
        ),
    ]
}

/// Whether the circular arc meets the open set of points nearer than `r` to the box (the
/// box grown by `r` across x, across y, and the open disks of radius `r` at its corners).
pub(crate) fn arc_meets_rounded_box(arc: &CircleArc, bx: &Aabb, r: Real) -> bool {
    let near = arc.aabb();
    if near.max.x <= bx.min.x - r
        || near.min.x >= bx.max.x + r
        || near.max.y <= bx.min.y - r
        || near.min.y >= bx.max.y + r
    {
        return false;
    }
    if r <= 0.0 {
        return arc_meets_open_box(arc, bx);
    }
    let [wide, tall] = cross_boxes(bx, r);
    arc_meets_open_box(arc, &wide)
        || arc_meets_open_box(arc, &tall)
        || bx.corners().iter().any(|&c| arc.dist_to_point(c) < r)
}

/// Whether the quadratic Bézier meets the open set of points nearer than `r` to the box: the
/// union of the box grown by `r` across x, the box grown by `r` across y (both open) and the
/// open disks of radius `r` at its corners, those of `corners` (in [`Aabb::corners`] order).
pub(crate) fn curve_meets_rounded_box(
    q: &QuadBezier,
    bx: &Aabb,
    r: Real,
    corners: [bool; 4],
) -> bool {
    // The curve lies in the triangle of its control points: a box at least `r` from the
    // triangle is missed (an exact lower bound, cheap beside the curve's own tests).
    if !triangle_near_box([q.p0, q.p1, q.p2], bx, r) {
        return false;
    }
    if r <= 0.0 {
        return curve_meets_open_box(q, bx);
    }
    let [wide, tall] = cross_boxes(bx, r);
    let near = q.aabb();
    curve_meets_open_box(q, &wide)
        || curve_meets_open_box(q, &tall)
        || bx.corners().iter().zip(corners).any(|(&c, needed)| {
            needed && dist2_point_box(c, &near) < r * r && q.closest_param(c).1 < r * r
        })
}

/// Whether the closed triangle comes nearer than `r` to the box (for `r = 0`: meets it):
/// overlapping when an edge of the triangle meets the box or the box lies inside the
/// triangle; otherwise the distance is that of a vertex of one to an edge of the other.
fn triangle_near_box(t: [Point; 3], bx: &Aabb, r: Real) -> bool {
    let rr = r * r;
    for i in 0..3 {
        let (a, b) = (t[i], t[(i + 1) % 3]);
        let (lo, hi) = clip_params(a, b, bx, false);
        if lo <= hi {
            return true;
        }
        if r > 0.0
            && (dist2_point_box(a, bx) < rr
                || bx
                    .corners()
                    .iter()
                    .any(|&c| Segment::new(a, b).dist2_to_point(c) < rr))
        {
            return true;
        }
    }
    // No edge meets the box: the box is inside the triangle or apart from it.
    in_triangle((bx.min + bx.max) * 0.5, &t)
}

/// Whether `p` is in the closed triangle `t` (either orientation).
pub(crate) fn in_triangle(p: Point, t: &[Point; 3]) -> bool {
    let side = |a: Point, b: Point| (b - a).cross(p - a);
    let (s0, s1, s2) = (side(t[0], t[1]), side(t[1], t[2]), side(t[2], t[0]));
    (s0 >= 0.0 && s1 >= 0.0 && s2 >= 0.0) || (s0 <= 0.0 && s1 <= 0.0 && s2 <= 0.0)
}

// -- the world of grown cells -------------------------------------------------------------

/// The least growth of a cell: a billionth of a cell's side, so that a point robot may not
/// touch a blocked cell (the seam between two blocked cells is inside the wall, and a diagonal
/// gap between two cells is no gap).
fn touch(g: &OccupancyGrid) -> Real {
    1e-9 * g.resolution
}

/// Blocked cells grown by a radius (the robot's, plus any margin): the collision and coverage
/// queries of an occupancy grid, exact. A radius of 0 is taken as `touch`: a point robot
/// may come as near a cell as it likes but not touch it.
pub struct CellWorld {
    grid: std::sync::Arc<OccupancyGrid>,
    /// The rim of the blocked region ([`OccupancyGrid::rim`]), shared by the grown copies.
    rim: std::sync::Arc<OccupancyGrid>,
    radius: Real,
    bounds: Aabb,
    /// Shared by the grown copies: growth does not change which cells are blocked.
    components: std::sync::Arc<OnceLock<Components>>,
    /// The guide's rasters built so far, shared by the grown copies.
    guides: std::sync::Arc<RasterCache>,
}

/// The 8-connected components of the blocked cells, each with the convex hull of its cells'
/// corners (what its extent across any line needs).
struct Components {
    /// Component of each cell, `u32::MAX` for a free cell.
    label: Vec<u32>,
    hulls: Vec<Vec<Point>>,
}

impl CellWorld {
    /// The cells of `grid` grown by `radius` (>= 0), the robot confined to `bounds`.
    pub fn new(grid: std::sync::Arc<OccupancyGrid>, radius: Real, bounds: Aabb) -> Self {
        CellWorld {
            rim: std::sync::Arc::new(grid.rim()),
            radius: radius.max(touch(&grid)),
            grid,
            bounds,
            components: Default::default(),
            guides: Default::default(),
        }
    }
    /// The same cells grown by `radius` in `bounds`: a copy sharing every index and guide
    /// raster when both are this world's, else sharing the grid (what [`CellWorld::new`] on
    /// the same grid would give).
    pub(crate) fn regrown(&self, radius: Real, bounds: Aabb) -> CellWorld {
        if radius.max(touch(&self.grid)) == self.radius && bounds == self.bounds {
            self.grown(0.0)
        } else {
            CellWorld::new(self.grid.clone(), radius, bounds)
        }
    }
    /// The grid.
    pub fn grid(&self) -> &std::sync::Arc<OccupancyGrid> {
        &self.grid
    }
    /// How far each blocked cell is grown, metres.
    pub fn radius(&self) -> Real {
        self.radius
    }
    /// The same cells grown by `margin` more (a negative margin may shrink them below
    /// `touch`, as the exact search's check of its own tangents needs, but not to 0).
    pub fn grown(&self, margin: Real) -> CellWorld {
        let r = self.radius + margin;
        CellWorld {
            grid: self.grid.clone(),
            rim: self.rim.clone(),
            radius: if r > 0.0 { r } else { touch(&self.grid) },
            bounds: self.bounds,
            components: self.components.clone(),
            guides: self.guides.clone(),
        }
    }

    /// The guide's raster (see [`CoverageQueries::guide_raster`]): the grid's own cells, or
    /// squares of several when the grid has more than `4 × cells` along a side. A centre is
    /// blocked when it lies within the growth of a blocked cell, tight within half a square
    /// more, and clear (see [`Raster`]) unless its square meets a blocked cell or comes within
    /// the growth less half a square of one.
    fn build_raster(&self, cells: usize) -> Raster {
        let g = &*self.grid;
        let cap = (4 * cells).max(1);
        let f = g.width.max(g.height).div_ceil(cap).max(1);
        let side = f as Real * g.resolution;
        let mut r = Raster::new(self.bounds, g.origin, side, 0.5 * side);
        // The grid column of each raster column's centres, and row of each raster row's.
        let cols: Vec<i64> = (0..r.nx).map(|i| g.col_of(r.centre(i, 0).x)).collect();
        for j in 0..r.ny {
            let row = g.row_of(r.centre(0, j).y);
            if row < 0 {
                continue;
            }
            for (i, &c) in cols.iter().enumerate() {
                if c >= 0 && g.is_blocked(c as usize, row as usize) {
                    r.block(i, j);
                }
            }
        }
        // Blocked cells in the interior of the blocked region lie behind rim cells: the rim
        // alone marks the cells near the region, and takes back the claims of clear cells.
        r.claim_clear();
        for row in 0..self.rim.height {
            let _ = self.rim.visit_row(row, 0, self.rim.width - 1, &mut |c, _| {
                r.block_clear_box(g.cell_box(c, row), self.radius);
                ControlFlow::Continue(())
            });
        }
        // The search's padded states, built with the raster rather than in a plan.
        r.padded();
        r
    }

    /// Calls `f` with every corner of the blocked region that may lie within `reach` of the
    /// convex polygon `pts` (and perhaps a few more), once each: a point of the lattice of cell
    /// corners with one or three of its four cells blocked, or two across a diagonal. A grown
    /// cell is the convex hull of the circles of radius [`CellWorld::radius`] about its
    /// corners, and a straight run of the region's edge is the hull of the circles at its
    /// ends, so a line tangent to the grown cells from outside is tangent to one of these
    /// corners' circles.
    pub(crate) fn visit_corners_near_convex(
        &self,
        pts: &[Point],
        reach: Real,
        mut f: impl FnMut(Point) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        let g = &*self.grid;
        let blocked = |c: i64, r: i64| c >= 0 && r >= 0 && g.is_blocked(c as usize, r as usize);
        // A corner's circle within `reach` of the polygon puts each of its cells within
        // `reach` too, and a corner with a free cell has its blocked cells on the rim.
        self.rim.visit_near_convex(pts, reach, |c, r| {
            let (c, r) = (c as i64, r as i64);
            for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                // The lattice point (x, y), the lower left corner of cell (x, y), and its
                // four cells, this one at index 3 - dx - 2 dy.
                let (x, y) = (c + dx, r + dy);
                let around = [
                    blocked(x - 1, y - 1),
                    blocked(x, y - 1),
                    blocked(x - 1, y),
                    blocked(x, y),
                ];
                let n = around.iter().filter(|&&b| b).count();
                let corner = n == 1 || n == 3 || (n == 2 && around[0] == around[3]);
                // Reported by the first of its blocked cells only.
                let first = around.iter().position(|&b| b);
                if corner && first == Some((3 - dx - 2 * dy) as usize) {
                    let s = g.resolution;
                    f(Point::new(
                        g.origin.x + x as Real * s,
                        g.origin.y + y as Real * s,
                    ))?;
                }
            }
            ControlFlow::Continue(())
        })
    }

    /// Label the blocked components now (M-RRT's corridor asks for them on its first plan).
    pub fn prepare_components(&self) {
        self.components();
    }

    /// Whether the segment meets a grown cell (bounds aside). From a free start only the rim
    /// of the blocked region can be met first.
    pub fn segment_hits(&self, a: Point, b: Point) -> bool {
        let r = self.radius;
        self.point_hits(a)
            || self
                .rim
                .visit_near_segment(a, b, r, |c, row| {
                    if segment_meets_rounded_box(a, b, &self.grid.cell_box(c, row), r) {
                        ControlFlow::Break(())
                    } else {
                        ControlFlow::Continue(())
                    }
                })
                .is_break()
    }

    /// Whether the corner region of a smoothing cut is free of grown cells (bounds aside): the
    /// closed region bounded by the legs `apex`–`q.p0`, `apex`–`q.p2` and the curve `q` (whose
    /// middle control point is `apex`). Exact on the boundary (legs and curve), and for the
    /// inside conservative by the triangle `q.p0, apex, q.p2` that holds the region: a grown
    /// cell that meets the region but not its boundary lies wholly inside, its centre too; and
    /// a blocked component inside has rim cells inside.
    pub fn corner_region_free(&self, q: &QuadBezier) -> bool {
        let apex = q.p1;
        if self.segment_hits(apex, q.p0) || self.segment_hits(apex, q.p2) || self.curve_hits(q) {
            return false;
        }
        self.no_cell_centre_in(&[q.p0, q.p1, q.p2])
    }

    /// Whether no rim cell of the blocked region has its centre in the closed triangle `t`.
    pub fn no_cell_centre_in(&self, t: &[Point; 3]) -> bool {
        let h = 0.5 * self.grid.resolution;
        self.rim
            .visit_near_convex(t, 0.0, |c, row| {
                let b = self.grid.cell_box(c, row);
                if in_triangle(Point::new(b.min.x + h, b.min.y + h), t) {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            })
            .is_continue()
    }

    /// Whether the circular arc of centre `c`, radius `rho`, from angle `lo` to `hi` (radians,
    /// `lo <= hi`) keeps at least this world's radius from every blocked cell (bounds aside):
    /// [`Self::arc_hits`] of that arc.
    pub fn arc_clear(&self, c: Point, rho: Real, lo: Real, hi: Real) -> bool {
        !self.arc_hits(&CircleArc::new(c, rho, lo, hi))
    }

    /// Whether `p` is inside a grown cell (bounds aside).
    pub fn point_hits(&self, p: Point) -> bool {
        let r = self.radius;
        let rr = r * r;
        let b = Aabb::new(p, p).inflate(r);
        self.grid
            .visit_box(&b, |c, row| {
                let bx = self.grid.cell_box(c, row);
                let hit = if r > 0.0 {
                    dist2_point_box(p, &bx) < rr
                } else {
                    p.x > bx.min.x && p.x < bx.max.x && p.y > bx.min.y && p.y < bx.max.y
                };
                if hit {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            })
            .is_break()
    }

    /// Whether the curve meets a grown cell (bounds aside).
    ///
    /// The curve lies in the triangle of its control points; from a free start only the rim
    /// can be met first. A cell's corner disk is tested only where both of the cell's side
    /// neighbours at that corner are free: take a point of the curve nearer than the radius
    /// to the cells, and its nearest point of the blocked region; that lies on the region's
    /// boundary, in a rim cell, and where it is a corner with a blocked side neighbour, the
    /// curve's point lies in that neighbour's open cross box, or on the line through the
    /// corner between the two (so does every point of the curve near it, unless the curve is
    /// a straight piece along that line: then every corner is tested).
    pub fn curve_hits(&self, q: &QuadBezier) -> bool {
        let r = self.radius;
        let along_axis =
            (q.p0.x == q.p1.x && q.p1.x == q.p2.x) || (q.p0.y == q.p1.y && q.p1.y == q.p2.y);
        self.point_hits(q.p0)
            || self
                .rim
                .visit_near_convex(&[q.p0, q.p1, q.p2], r, |c, row| {
                    let corners = if along_axis {
                        [true; 4]
                    } else {
                        self.convex_corners(c, row)
                    };
                    if curve_meets_rounded_box(q, &self.grid.cell_box(c, row), r, corners) {
                        ControlFlow::Break(())
                    } else {
                        ControlFlow::Continue(())
                    }
                })
                .is_break()
    }

    /// The corners of cell `(c, row)`, in [`Aabb::corners`] order, at which both of its side
    /// neighbours that share the corner are free or off the grid.
    fn convex_corners(&self, c: usize, row: usize) -> [bool; 4] {
        let g = &*self.grid;
        let blocked = |x: Option<usize>, y: Option<usize>| match (x, y) {
            (Some(x), Some(y)) if x < g.width && y < g.height => g.is_blocked(x, y),
            _ => false,
        };
        let (left, right) = (
            blocked(c.checked_sub(1), Some(row)),
            blocked(Some(c + 1), Some(row)),
        );
        let (down, up) = (
            blocked(Some(c), row.checked_sub(1)),
            blocked(Some(c), Some(row + 1)),
        );
        [
            !(left || down),
            !(right || down),
            !(right || up),
            !(left || up),
        ]
    }

    /// Whether the circular arc comes nearer than the robot radius to a blocked cell (meets
    /// one, at radius 0), exactly: the arc cut into pieces of at most a quarter turn, each in
    /// the triangle of its ends and its end tangents' meeting point, the rim cells near that
    /// triangle tested by `arc_meets_rounded_box`.
    pub fn arc_hits(&self, arc: &CircleArc) -> bool {
        let r = self.radius;
        if self.point_hits(arc.start()) {
            return true;
        }
        let sweep = arc.sweep();
        let n = (sweep.abs() / FRAC_PI_2).ceil().max(1.0) as usize;
        (0..n).any(|k| {
            let a0 = arc.start_angle + sweep * k as Real / n as Real;
            let a1 = arc.start_angle + sweep * (k + 1) as Real / n as Real;
            let piece = CircleArc::new(arc.center, arc.radius, a0, a1);
            let half = 0.5 * (a1 - a0).abs();
            let mid = 0.5 * (a0 + a1);
            let apex = arc.center + Point::new(mid.cos(), mid.sin()) * (arc.radius / half.cos());
            self.rim
                .visit_near_convex(&[piece.start(), apex, piece.end()], r, |c, row| {
                    if arc_meets_rounded_box(&piece, &self.grid.cell_box(c, row), r) {
                        ControlFlow::Break(())
                    } else {
                        ControlFlow::Continue(())
                    }
                })
                .is_break()
        })
    }

    /// Distance from `p` to the nearest blocked cell (unbounded: `INFINITY` with none), no
    /// farther than `limit` sought: squares of cells around `p`, doubled until the nearest
    /// found is nearer than every cell outside the square or `limit` is passed.
    pub fn cell_distance(&self, p: Point, limit: Real) -> Real {
        let g = &*self.rim;
        if g.blocked == 0 {
            return Real::INFINITY;
        }
        let (pc, pr) = (g.col_of(p.x), g.row_of(p.y));
        if pc >= 0 && pr >= 0 && self.grid.is_blocked(pc as usize, pr as usize) {
            return 0.0;
        }
        // From outside the blocked region the nearest blocked cell is on its rim.
        let span = g.width.max(g.height) as i64;
        let mut best2 = Real::INFINITY;
        let mut k: i64 = 1;
        loop {
            let (c0, c1, r0, r1) = (pc - k, pc + k, pr - k, pr + k);
            if !(c1 < 0 || r1 < 0 || c0 >= g.width as i64 || r0 >= g.height as i64) {
                let (c0, c1) = (g.clamp_col(c0), g.clamp_col(c1));
                for r in g.clamp_row(r0)..=g.clamp_row(r1) {
                    let _ = g.visit_row(r, c0, c1, &mut |c, row| {
                        best2 = best2.min(dist2_point_box(p, &g.cell_box(c, row)));
                        ControlFlow::Continue(())
                    });
                }
            }
            // Every cell outside the square is at least k cells from p's cell.
            let covered = k as Real * g.resolution;
            let outside = pc.abs().max(pr.abs()) + span;
            if best2.sqrt() <= covered || covered > limit || k > outside {
                return best2.sqrt();
            }
            k *= 2;
        }
    }

    /// Distance from the piece to the nearest blocked cell (0 when it meets one; `INFINITY`
    /// with none), exact where it is at most `limit`: a value above `limit` only says that no
    /// cell is nearer than `limit`. The rim cells near a convex hull of the piece, on a band
    /// doubled from one cell's width until the nearest found is inside the band or the band
    /// passes `limit`; each cell's distance exact (segment, Bézier or arc against its square).
    pub fn piece_distance(&self, piece: &Piece, limit: Real) -> Real {
        let g = &*self.rim;
        if g.blocked == 0 {
            return Real::INFINITY;
        }
        // Inside the blocked region a piece may meet no rim cell; from outside, the nearest
        // blocked cell is on the rim.
        for p in [piece.start(), piece.end()] {
            let (c, r) = (g.col_of(p.x), g.row_of(p.y));
            if c >= 0 && r >= 0 && self.grid.is_blocked(c as usize, r as usize) {
                return 0.0;
            }
        }
        let hull: Vec<Point> = match piece {
            Piece::Line { a, b } => vec![*a, *b],
            Piece::QuadBezier(q) => vec![q.p0, q.p1, q.p2],
            Piece::Arc { .. } => piece
                .as_arc()
                .expect("an arc piece")
                .aabb()
                .corners()
                .to_vec(),
        };
        // Every cell lies within `far` of the piece's start, so a band that wide holds them all.
        let a = piece.start();
        let far = a.dist(g.origin) + (g.width + g.height) as Real * g.resolution + piece.length();
        let curved = !matches!(piece, Piece::Line { .. });
        // A curve's cells are tried nearest its hull first (a lower bound of the curve's
        // distance, cheap beside the exact one), until the bound passes the nearest found.
        let mut near: Vec<(Real, Aabb)> = Vec::new();
        // A Bézier lies within |p0 - 2 p1 + p2| / 4n² of the chords joining n + 1 points
        // evenly spaced in its parameter (the parabola's sag over a span of 1/n): a second,
        // tighter lower bound.
        let chords = match piece {
            Piece::QuadBezier(q) => {
                const N: usize = 4;
                let pts: Vec<Point> = (0..=N).map(|i| q.eval(i as Real / N as Real)).collect();
                let sag = (q.p0 - q.p1 * 2.0 + q.p2).norm() / (4 * N * N) as Real;
                Some((pts, sag * (1.0 + 1e-9)))
            }
            _ => None,
        };
        let mut reach = g.resolution;
        loop {
            let mut best2 = Real::INFINITY;
            if curved {
                near.clear();
                let _ = g.visit_near_convex(&hull, reach, |c, row| {
                    let bx = g.cell_box(c, row);
                    near.push((dist2_hull_box(&hull, &bx), bx));
                    ControlFlow::Continue(())
                });
                near.sort_unstable_by(|x, y| x.0.total_cmp(&y.0));
                for (bound, bx) in &near {
                    if *bound > best2 * (1.0 + 1e-9) || best2 == 0.0 {
                        break;
                    }
                    if chords.as_ref().is_some_and(|(pts, err)| {
                        let d = (1..pts.len())
                            .map(|i| dist2_segment_box(pts[i - 1], pts[i], bx))
                            .fold(Real::INFINITY, Real::min)
                            .sqrt()
                            - err;
                        d > 0.0 && d * d > best2 * (1.0 + 1e-9)
                    }) {
                        continue;
                    }
                    best2 = best2.min(dist2_piece_box(piece, &hull, bx));
                }
            } else {
                let _ = g.visit_near_convex(&hull, reach, |c, row| {
                    best2 = best2.min(dist2_piece_box(piece, &hull, &g.cell_box(c, row)));
                    if best2 == 0.0 {
                        ControlFlow::Break(())
                    } else {
                        ControlFlow::Continue(())
                    }
                });
            }
            let d = best2.sqrt();
            if d <= reach || reach >= limit || reach > far {
                return d;
            }
            reach *= 2.0;
        }
    }

    fn components(&self) -> &Components {
        self.components
            .get_or_init(|| Components::of(&self.grid, &self.rim))
    }

    /// The blocked cells whose grown square meets the segment `a`–`b`.
    fn cells_on_segment(&self, a: Point, b: Point) -> Vec<(usize, usize)> {
        let r = self.radius;
        let mut out = Vec::new();
        let _ = self.rim.visit_near_segment(a, b, r, |c, row| {
            if segment_meets_rounded_box(a, b, &self.grid.cell_box(c, row), r) {
                out.push((c, row));
            }
            ControlFlow::Continue(())
        });
        out
    }
}

impl Components {
    /// Label the components of `g`; only `rim` cells can be corners of a component's hull.
    fn of(g: &OccupancyGrid, rim: &OccupancyGrid) -> Components {
        let w = g.width;
        let mut label = vec![u32::MAX; w * g.height];
        let mut hulls = Vec::new();
        let mut stack = Vec::new();
        // Per row, the component's leftmost and rightmost rim cells: the corners of the cells
        // between them lie on the same two lines between theirs, so the hull is theirs.
        let mut ends = vec![(usize::MAX, 0usize); g.height];
        let mut rows = Vec::new();
        for r in 0..g.height {
            let _ = g.visit_row(r, 0, g.width - 1, &mut |c, row| {
                if label[row * g.width + c] != u32::MAX {
                    return ControlFlow::Continue(());
                }
                let id = hulls.len() as u32;
                // Scanline fill: each cell popped fills the run of blocked cells it lies in,
                // and seeds the runs of the rows above and below that touch it, diagonally
                // included (8-connected).
                stack.push((c, row));
                while let Some((x, y)) = stack.pop() {
                    if label[y * w + x] != u32::MAX {
                        continue;
                    }
                    let (mut lo, mut hi) = (x, x);
                    while lo > 0 && g.is_blocked(lo - 1, y) {
                        lo -= 1;
                    }
                    while g.is_blocked(hi + 1, y) {
                        hi += 1;
                    }
                    label[y * w + lo..=y * w + hi].fill(id);
                    if let Some(a) = (lo..=hi).find(|&x| rim.is_blocked(x, y)) {
                        let b = (a..=hi).rev().find(|&x| rim.is_blocked(x, y)).unwrap_or(a);
                        let e = &mut ends[y];
                        if e.0 == usize::MAX {
                            rows.push(y);
                        }
                        *e = (e.0.min(a), e.1.max(b));
                    }
                    for ny in [y.wrapping_sub(1), y + 1] {
                        if ny >= g.height {
                            continue;
                        }
                        let mut open = false;
                        for nx in lo.saturating_sub(1)..=(hi + 1).min(w - 1) {
                            let seed = g.is_blocked(nx, ny) && label[ny * w + nx] == u32::MAX;
                            if seed && !open {
                                stack.push((nx, ny));
                            }
                            open = seed;
                        }
                    }
                }
                let mut corners = Vec::with_capacity(8 * rows.len());
                for y in rows.drain(..) {
                    let (lo, hi) = std::mem::replace(&mut ends[y], (usize::MAX, 0));
                    corners.extend(g.cell_box(lo, y).corners());
                    if hi != lo {
                        corners.extend(g.cell_box(hi, y).corners());
                    }
                }
                hulls.push(convex_hull(&corners));
                ControlFlow::Continue(())
            });
        }
        Components { label, hulls }
    }
}

impl CollisionChecker for CellWorld {
    fn bounds(&self) -> Aabb {
        self.bounds
    }
    fn point_free(&self, p: Point) -> bool {
        self.bounds.contains(p) && !self.point_hits(p)
    }
    fn segment_free(&self, a: Point, b: Point) -> bool {
        self.bounds.contains(a) && self.bounds.contains(b) && !self.segment_hits(a, b)
    }
    fn bezier_free(&self, q: &QuadBezier) -> bool {
        let bx = q.aabb();
        self.bounds.contains(bx.min) && self.bounds.contains(bx.max) && !self.curve_hits(q)
    }
    fn arc_free(&self, arc: &CircleArc) -> bool {
        let bx = arc.aabb();
        self.bounds.contains(bx.min) && self.bounds.contains(bx.max) && !self.arc_hits(arc)
    }
    fn clearance(&self, p: Point) -> Real {
        let wall = self.bounds.depth(p);
        if wall < 0.0 {
            return wall;
        }
        wall.min(self.cell_distance(p, wall + self.radius) - self.radius)
    }

    fn obstacle_clearance(&self, p: Point) -> Real {
        self.cell_distance(p, Real::INFINITY) - self.radius
    }
}

impl CoverageQueries for CellWorld {
    fn guide_first(&self) -> bool {
        true
    }
    fn guide_raster(&self, cells: usize) -> Option<std::sync::Arc<Raster>> {
        let build = || self.build_raster(cells);
        Some(self.guides.get_or_build(cells, self.radius, build))
    }

    fn obstacle_area(&self) -> Real {
        self.grid.blocked as Real * self.grid.resolution * self.grid.resolution
    }

    fn crossing_extents(&self, a: Point, b: Point, merge_touching: bool) -> Vec<Interval> {
        let Some(dir) = (b - a).normalized() else {
            return Vec::new();
        };
        let normal = dir.perp();
        let extent = |pts: &[Point]| Interval::across(pts, a, normal, self.radius);
        let hits = self.cells_on_segment(a, b);
        if !merge_touching {
            return hits
                .iter()
                .map(|&(c, row)| extent(&self.grid.cell_box(c, row).corners()))
                .collect();
        }
        let comps = self.components();
        let mut seen = std::collections::BTreeSet::new();
        let mut out = Vec::new();
        for (c, row) in hits {
            let id = comps.label[row * self.grid.width + c];
            if seen.insert(id) {
                out.push(extent(&comps.hulls[id as usize]));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests;
