use super::checker::{CollisionChecker, CoverageQueries, Interval};
use super::grid::Grid;
use super::raster::Raster;
use crate::geometry::{Aabb, CircleArc, Disk, Point, QuadBezier, Real};
use std::ops::ControlFlow;

/// Free space among closed disks inside a rectangle, with a grid index.
///
/// The disks are the *inflated* obstacles (each grown by the robot radius) and `bounds` is the
/// region the point robot may occupy. Point and segment queries cost O(cells crossed × disks per
/// cell); nothing scans the whole obstacle list.
pub struct DiskWorld {
    bounds: Aabb,
    disks: Vec<Disk>,
    grid: Grid,
    area: Real,
    /// The clusters of overlapping disks, found on first need (M-RRT's Eqs. 3–5 and 8 on a
    /// merging world) or by [`DiskWorld::prepare_clusters`].
    clusters: std::sync::OnceLock<Clusters>,
    /// The guide's raster, built on first need (a world serves many plans).
    guide: std::sync::OnceLock<(usize, std::sync::Arc<Raster>)>,
}

/// The connected components of the overlap graph (two disks overlap when their open
/// interiors meet): the cluster of each disk, and each cluster's disks in one array.
#[derive(Clone, Debug)]
struct Clusters {
    of: Vec<u32>,
    /// Cluster `c` holds `members[start[c]..start[c + 1]]`.
    start: Vec<u32>,
    members: Vec<u32>,
    /// The members that can touch a line supporting the cluster's union, cluster by cluster
    /// like `members` (see [`outline`]): every tangent from outside touches one of them.
    outline_start: Vec<u32>,
    outline: Vec<u32>,
}

impl Clusters {
    fn count(&self) -> usize {
        self.start.len() - 1
    }
    fn members(&self, c: u32) -> &[u32] {
        &self.members[self.start[c as usize] as usize..self.start[c as usize + 1] as usize]
    }
    fn outline(&self, c: u32) -> &[u32] {
        let (a, b) = (
            self.outline_start[c as usize],
            self.outline_start[c as usize + 1],
        );
        &self.outline[a as usize..b as usize]
    }
}

/// The disks of `ids` that can touch a line supporting their union: those whose centre is a
/// vertex of the convex hull of the centres, and any other whose radius exceeds the smallest
/// radius among those vertices by more than its centre's depth inside the hull. For any
/// direction `u`, the hull reaches `depth` beyond such a centre, so a disk left out never
/// reaches further along `u` than a vertex disk does. Cost: O(n log n + n h) for `h` hull
/// vertices.
fn outline(disks: &[Disk], ids: &[u32]) -> Vec<u32> {
    if ids.len() <= 3 {
        return ids.to_vec();
    }
    let c = |i: u32| disks[i as usize].center;
    // Andrew's monotone chain over the centres.
    let mut pts: Vec<u32> = ids.to_vec();
    pts.sort_by(|&a, &b| c(a).x.total_cmp(&c(b).x).then(c(a).y.total_cmp(&c(b).y)));
    let mut hull: Vec<u32> = Vec::with_capacity(2 * pts.len());
    for pass in 0..2 {
        let base = hull.len();
        let order: Vec<u32> = match pass {
            0 => pts.clone(),
            _ => pts.iter().rev().copied().collect(),
        };
        for &q in &order {
            while hull.len() >= base + 2 {
                let (o, a) = (c(hull[hull.len() - 2]), c(hull[hull.len() - 1]));
                if (a - o).cross(c(q) - o) <= 0.0 {
                    hull.pop();
                } else {
                    break;
                }
            }
            hull.push(q);
        }
        hull.pop();
    }
    let r_min = hull
        .iter()
        .map(|&i| disks[i as usize].radius)
        .fold(Real::INFINITY, Real::min);
    let mut out = hull.clone();
    for &j in ids {
        if hull.contains(&j) {
            continue;
        }
        let p = c(j);
        // The centre's depth inside the (counter-clockwise) hull: the nearest edge line; 0
        // when the centres are collinear (the hull is the segment between its two ends).
        if hull.len() < 3 {
            if disks[j as usize].radius > r_min {
                out.push(j);
            }
            continue;
        }
        let depth = (0..hull.len())
            .map(|k| {
                let (a, b) = (c(hull[k]), c(hull[(k + 1) % hull.len()]));
                (b - a).cross(p - a) / a.dist(b).max(Real::MIN_POSITIVE)
            })
            .fold(Real::INFINITY, Real::min);
        if disks[j as usize].radius > r_min + depth.max(0.0) {
            out.push(j);
        }
    }
    out.sort_unstable();
    out
}

impl DiskWorld {
    /// A world of `disks` (already inflated) in which the point robot must stay in `bounds`.
    /// `obstacle_area` is the area Eq. 1 counts (the raw, un-inflated obstacles).
    pub fn new(bounds: Aabb, disks: Vec<Disk>, obstacle_area: Real) -> Self {
        let grid = Grid::build(bounds, &disks);
        Self {
            bounds,
            disks,
            grid,
            area: obstacle_area,
            clusters: std::sync::OnceLock::new(),
            guide: std::sync::OnceLock::new(),
        }
    }

    /// Find the clusters of overlapping disks now rather than in the first plan that needs
    /// them (a planner's set-up; a world is usually planned in many times).
    pub fn prepare_clusters(&self) {
        self.clusters();
    }

    /// The clusters of overlapping disks, each as its disks' ids.
    pub(crate) fn overlap_clusters(&self) -> impl Iterator<Item = &[u32]> {
        let c = self.clusters();
        (0..c.count() as u32).map(move |i| c.members(i))
    }

    fn clusters(&self) -> &Clusters {
        self.clusters.get_or_init(|| {
            // Union-find over overlapping pairs (each pair from the grid, once).
            let n = self.disks.len();
            let mut parent: Vec<u32> = (0..n as u32).collect();
            fn root(parent: &mut [u32], mut i: u32) -> u32 {
                while parent[i as usize] != i {
                    let up = parent[parent[i as usize] as usize];
                    parent[i as usize] = up;
                    i = up;
                }
                i
            }
            let mut nb = Vec::new();
            for i in 0..n as u32 {
                nb.clear();
                self.neighbours(i, &mut nb);
                for &j in &nb {
                    if j > i {
                        let (a, b) = (root(&mut parent, i), root(&mut parent, j));
                        if a != b {
                            parent[a.max(b) as usize] = a.min(b);
                        }
                    }
                }
            }
            // Number the clusters by their lowest disk, then list members cluster by cluster.
            let mut of = vec![u32::MAX; n];
            let mut count = 0u32;
            for i in 0..n as u32 {
                let r = root(&mut parent, i);
                if of[r as usize] == u32::MAX {
                    of[r as usize] = count;
                    count += 1;
                }
                of[i as usize] = of[r as usize];
            }
            let mut start = vec![0u32; count as usize + 1];
            for &c in &of {
                start[c as usize + 1] += 1;
            }
            for c in 0..count as usize {
                start[c + 1] += start[c];
            }
            let mut fill = start.clone();
            let mut members = vec![0u32; n];
            for (i, &c) in of.iter().enumerate() {
                members[fill[c as usize] as usize] = i as u32;
                fill[c as usize] += 1;
            }
            let mut outline_start = vec![0u32];
            let mut outlines = Vec::new();
            for c in 0..count as usize {
                let ids = &members[start[c] as usize..start[c + 1] as usize];
                outlines.extend(outline(&self.disks, ids));
                outline_start.push(outlines.len() as u32);
            }
            Clusters {
                of,
                start,
                members,
                outline_start,
                outline: outlines,
            }
        })
    }

    /// The inflated disks, in the order given.
    pub fn disks(&self) -> &[Disk] {
        &self.disks
    }

    /// The grid's cell side, metres.
    pub fn cell_size(&self) -> Real {
        self.grid.cell_size()
    }

    /// The grid index of the disks.
    pub(crate) fn grid(&self) -> &Grid {
        &self.grid
    }

    /// Calls `f` with the id (index into [`disks`](Self::disks)) of every disk that may meet
    /// the segment `a`–`b`, a superset in which ids may repeat, until `f` breaks.
    /// O(cells crossed × disks per cell).
    pub(crate) fn visit_near_segment(
        &self,
        a: Point,
        b: Point,
        f: impl FnMut(u32) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        self.grid.visit_segment(a, b, f)
    }

    /// Calls `f` with the id of every disk that may meet the box `b`, a superset in which ids
    /// may repeat, until `f` breaks. O(cells overlapped × disks per cell).
    pub(crate) fn visit_near_box(
        &self,
        b: &Aabb,
        f: impl FnMut(u32) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        self.grid.visit_box(b, f)
    }

    /// Whether the arc enters a disk (the bounds aside). O(cells overlapped × disks per cell).
    pub(crate) fn arc_enters(&self, arc: &CircleArc) -> bool {
        self.grid
            .visit_box(&arc.aabb(), |id| {
                let d = &self.disks[id as usize];
                if arc.dist_to_point(d.center) < d.radius {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            })
            .is_break()
    }

    fn any_in_segment(&self, a: Point, b: Point) -> bool {
        let hit = SegmentHit::new(a, b);
        self.grid
            .visit_segment(a, b, |id| {
                if hit.meets(&self.disks[id as usize]) {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            })
            .is_break()
    }

    /// Ids of the disks that meet the segment (each once).
    fn ids_on_segment(&self, a: Point, b: Point) -> Vec<u32> {
        let hit = SegmentHit::new(a, b);
        let mut out = Vec::with_capacity(32);
        let _ = self.grid.visit_segment(a, b, |id| {
            if hit.meets(&self.disks[id as usize]) {
                out.push(id);
            }
            ControlFlow::Continue(())
        });
        out.sort_unstable();
        out.dedup();
        out
    }

    /// The cluster of mutually overlapping disks that the segment `a`–`b` meets first from
    /// `a`, as the ids of its outline (the members that can touch a line supporting the
    /// cluster: every tangent to the cluster from outside touches one of them); `None` when
    /// the segment meets no disk. Cost: one segment query (the clusters and their outlines
    /// are found on first need).
    pub(crate) fn first_cluster_on_segment(&self, a: Point, b: Point) -> Option<&[u32]> {
        let hit = SegmentHit::new(a, b);
        let ab = b - a;
        let len2 = ab.norm2();
        let mut first: Option<(Real, u32)> = None;
        let _ = self.grid.visit_segment(a, b, |id| {
            let d = &self.disks[id as usize];
            if hit.meets(d) {
                // Where the segment enters the disk (its parameter, 0 when `a` is inside).
                let w = a - d.center;
                let t = if len2 > 0.0 {
                    let (qb, qc) = (w.dot(ab), w.norm2() - d.radius * d.radius);
                    let disc = (qb * qb - len2 * qc).max(0.0);
                    ((-qb - disc.sqrt()) / len2).max(0.0)
                } else {
                    0.0
                };
                if first.is_none_or(|(tf, _)| t < tf) {
                    first = Some((t, id));
                }
            }
            ControlFlow::Continue(())
        });
        let (_, id) = first?;
        let clusters = self.clusters();
        Some(clusters.outline(clusters.of[id as usize]))
    }

    /// The disks that overlap disk `id` (sharing interior points).
    fn neighbours(&self, id: u32, out: &mut Vec<u32>) {
        let d = self.disks[id as usize];
        let _ = self.grid.visit_box(&d.aabb(), |j| {
            if j != id {
                let e = &self.disks[j as usize];
                let r = d.radius + e.radius;
                if d.center.dist2(e.center) < r * r {
                    out.push(j);
                }
            }
            ControlFlow::Continue(())
        });
    }
}

/// A set of ids (of disks or of clusters): a short list while small (a line meets a few), then
/// a bit per id (a wall of hundreds, or the many clusters along a long border).
struct SeenIds {
    few: Vec<u32>,
    bits: Vec<u64>,
    disks: usize,
}

impl SeenIds {
    const FEW: usize = 32;

    fn new(disks: usize) -> Self {
        Self {
            few: Vec::with_capacity(Self::FEW),
            bits: Vec::new(),
            disks,
        }
    }

    fn contains(&self, id: u32) -> bool {
        if self.bits.is_empty() {
            self.few.contains(&id)
        } else {
            self.bits[id as usize / 64] >> (id % 64) & 1 == 1
        }
    }

    /// Add `id`; whether it was new.
    fn insert(&mut self, id: u32) -> bool {
        if self.contains(id) {
            return false;
        }
        if self.bits.is_empty() && self.few.len() == Self::FEW {
            self.bits = vec![0; self.disks.div_ceil(64)];
            for &k in &self.few {
                self.bits[k as usize / 64] |= 1 << (k % 64);
            }
        }
        if self.bits.is_empty() {
            self.few.push(id);
        } else {
            self.bits[id as usize / 64] |= 1 << (id % 64);
        }
        true
    }
}

/// The curve–open-disk test of [`DiskWorld::bezier_free`] (`bx`: the curve's box, which
/// rejects most disks before the exact closest point is solved).
#[inline]
pub(crate) fn curve_meets(q: &QuadBezier, bx: &Aabb, d: &Disk) -> bool {
    let c = d.center;
    let dx = (bx.min.x - c.x).max(0.0).max(c.x - bx.max.x);
    let dy = (bx.min.y - c.y).max(0.0).max(c.y - bx.max.y);
    let rr = d.radius * d.radius;
    dx * dx + dy * dy < rr && q.closest_param(c).1 < rr
}

/// The segment–open-disk test of [`DiskWorld::segment_free`], with what every disk shares
/// computed once: the direction, its length and inverse squared length. A disk farther than
/// its radius from the segment's line is rejected by one cross product.
pub(crate) struct SegmentHit {
    a: Point,
    d: Point,
    len: Real,
    inv_len2: Real,
}

impl SegmentHit {
    pub(crate) fn new(a: Point, b: Point) -> Self {
        let d = b - a;
        let len2 = d.norm2();
        Self {
            a,
            d,
            len: len2.sqrt(),
            inv_len2: if len2 > 0.0 { 1.0 / len2 } else { 0.0 },
        }
    }

    /// Whether the segment comes nearer to the disk's centre than its radius.
    #[inline]
    pub(crate) fn meets(&self, disk: &Disk) -> bool {
        let w = disk.center - self.a;
        let r = disk.radius;
        // Distance to the line, times the length: beyond r there is no contact.
        if self.d.cross(w).abs() >= r * self.len && self.len > 0.0 {
            return false;
        }
        let t = (w.dot(self.d) * self.inv_len2).clamp(0.0, 1.0);
        (self.d * t - w).norm2() < r * r
    }
}

impl CollisionChecker for DiskWorld {
    fn bounds(&self) -> Aabb {
        self.bounds
    }

    fn point_free(&self, p: Point) -> bool {
        if !self.bounds.contains(p) {
            return false;
        }
        let b = Aabb::new(p, p);
        self.grid
            .visit_box(&b, |id| {
                let d = &self.disks[id as usize];
                if p.dist2(d.center) < d.radius * d.radius {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            })
            .is_continue()
    }

    fn segment_free(&self, a: Point, b: Point) -> bool {
        // The bounds are convex: both ends inside means the whole segment is.
        self.bounds.contains(a) && self.bounds.contains(b) && !self.any_in_segment(a, b)
    }

    fn bezier_free(&self, q: &QuadBezier) -> bool {
        let bx = q.aabb();
        if !(self.bounds.contains(bx.min) && self.bounds.contains(bx.max)) {
            return false;
        }
        // The curve lies in the triangle of its control points: its cells only.
        self.grid
            .visit_polygon(&[q.p0, q.p1, q.p2], |id| {
                if curve_meets(q, &bx, &self.disks[id as usize]) {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            })
            .is_continue()
    }

    /// Exact: the arc's exact box must lie in the bounds, and no disk listed in the cells of
    /// that box may come nearer to the arc than its radius ([`CircleArc::dist_to_point`]).
    fn arc_free(&self, arc: &CircleArc) -> bool {
        let bx = arc.aabb();
        self.bounds.contains(bx.min) && self.bounds.contains(bx.max) && !self.arc_enters(arc)
    }

    fn clearance(&self, p: Point) -> Real {
        let wall = self.bounds.depth(p);
        if wall < 0.0 {
            return wall;
        }
        self.nearest_disk(p, wall)
    }

    fn obstacle_clearance(&self, p: Point) -> Real {
        self.nearest_disk(p, Real::INFINITY)
    }
}

impl DiskWorld {
    /// Block the cells of `r` whose centres lie near a disk.
    pub(crate) fn block_raster(&self, r: &mut Raster) {
        for d in &self.disks {
            r.block_disk(d.center, d.radius);
        }
    }

    /// Give a free point to the cells of `r` that lie across a gap narrower than a cell
    /// ([`Raster::set_point`]). For each disk and each cell whose centre is within a cell of
    /// the disk's boundary (inside it and in no other disk, or outside every disk): when the
    /// ray from the disk's centre through the cell's centre meets another disk within a cell
    /// of the boundary, the middle of the free stretch of the ray between the two (when it is
    /// in the bounds and in no disk) stands for the cell it lies in, if that cell is blocked or
    /// tight and has no point yet. A free centre in such a gap may lie too near one rim for the
    /// steps on either side of it, and a gap along a cell border has its middle in the
    /// neighbouring cell. Disk by disk: only the neighbours within a cell of a disk can make a
    /// gap at it or hold a point near it.
    fn open_narrow_gaps(&self, r: &mut Raster) {
        let cell = r.cell;
        let mut near: Vec<u32> = Vec::new();
        for (h, d) in self.disks.iter().enumerate() {
            let reach = d.radius + cell;
            near.clear();
            let bx = Aabb::new(d.center, d.center).inflate(reach);
            let _ = self.grid.visit_box(&bx, |id| {
                let o = &self.disks[id as usize];
                if id as usize != h && d.center.dist(o.center) < reach + o.radius {
                    near.push(id);
                }
                ControlFlow::Continue(())
            });
            if near.is_empty() {
                continue;
            }
            near.sort_unstable();
            near.dedup();
            let inner = (d.radius - cell).max(0.0);
            let cols = r.cells_across(d.center.x - reach, d.center.x + reach, true);
            let rows = r.cells_across(d.center.y - reach, d.center.y + reach, false);
            for j in rows {
                for i in cols.clone() {
                    let c = r.centre(i, j);
                    let depth = c.dist(d.center);
                    if depth >= reach || depth < inner || r.has_point(i, j) {
                        continue;
                    }
                    // Inside d, the cell is blocked by d alone; outside, it is free (every
                    // disk that could hold its centre is near d).
                    let inside = depth < d.radius;
                    if !self.bounds.contains(c) || r.is_blocked(i, j) != inside {
                        continue;
                    }
                    let holds = |id: &u32, q: Point| {
                        let o = &self.disks[*id as usize];
                        q.dist(o.center) <= o.radius
                    };
                    if near.iter().any(|id| holds(id, c)) {
                        continue;
                    }
                    let Some(dir) = (c - d.center).normalized() else {
                        continue;
                    };
                    // Where the ray from d's centre along dir first enters another disk.
                    let mut far = reach;
                    for &id in &near {
                        let o = &self.disks[id as usize];
                        let v = o.center - d.center;
                        let along = v.dot(dir);
                        let across2 = v.dot(v) - along * along;
                        let r2 = o.radius * o.radius;
                        if across2 < r2 {
                            let t = along - (r2 - across2).sqrt();
                            if t > d.radius {
                                far = far.min(t);
                            }
                        }
                    }
                    if far >= reach || far <= depth {
                        continue;
                    }
                    let p = d.center + dir * (0.5 * (d.radius + far));
                    if near.iter().any(|id| holds(id, p)) || !self.bounds.contains(p) {
                        continue;
                    }
                    // A gap along a cell border has its middle in the neighbouring cell: the
                    // point stands for the cell it lies in.
                    if let Some((pi, pj)) = r.cell_of(p) {
                        if !r.has_point(pi, pj) && (r.is_blocked(pi, pj) || r.is_tight(pi, pj)) {
                            r.set_point(pi, pj, p);
                        }
                    }
                }
            }
        }
    }

    /// The smaller of `best` and the distance from `p` to the nearest disk boundary.
    fn nearest_disk(&self, p: Point, mut best: Real) -> Real {
        self.grid.visit_rings(p, |ids, reach| {
            for &id in ids {
                let d = &self.disks[id as usize];
                best = best.min(p.dist(d.center) - d.radius);
            }
            if ids.is_empty() && best <= reach {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        });
        // Beyond the grid's last ring the nearest disk can only be measured directly.
        if best.is_infinite() {
            for d in &self.disks {
                best = best.min(p.dist(d.center) - d.radius);
            }
        }
        best
    }
}

impl CoverageQueries for DiskWorld {
    fn guide_raster(&self, cells: usize) -> Option<std::sync::Arc<Raster>> {
        let build = || {
            let mut r = Raster::over(self.bounds, cells);
            self.block_raster(&mut r);
            self.open_narrow_gaps(&mut r);
            // The search's padded states, built with the raster rather than in a plan.
            r.padded();
            std::sync::Arc::new(r)
        };
        let (n, kept) = self.guide.get_or_init(|| (cells, build()));
        Some(if *n == cells { kept.clone() } else { build() })
    }

    fn crossing_extents(&self, a: Point, b: Point, merge_touching: bool) -> Vec<Interval> {
        let Some(dir) = (b - a).normalized() else {
            return Vec::new();
        };
        let normal = dir.perp();
        let extent = |d: &Disk| {
            let v = (d.center - a).dot(normal);
            Interval {
                lo: v - d.radius,
                hi: v + d.radius,
            }
        };
        let hits = self.ids_on_segment(a, b);
        if !merge_touching {
            return hits
                .iter()
                .map(|&id| extent(&self.disks[id as usize]))
                .collect();
        }
        // Each hit's cluster of mutually overlapping disks, once per cluster, in hit order.
        let clusters = self.clusters();
        let mut seen = SeenIds::new(clusters.count());
        let mut out: Vec<Interval> = Vec::with_capacity(hits.len());
        for &h in &hits {
            let c = clusters.of[h as usize];
            if !seen.insert(c) {
                continue;
            }
            let mut iv = extent(&self.disks[h as usize]);
            for &j in clusters.members(c) {
                let ej = extent(&self.disks[j as usize]);
                iv.lo = iv.lo.min(ej.lo);
                iv.hi = iv.hi.max(ej.hi);
            }
            out.push(iv);
        }
        out
    }

    fn obstacle_area(&self) -> Real {
        self.area
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Segment;
    use crate::sampling::Rng;

    fn random_world(seed: u64, n: usize) -> DiskWorld {
        let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(100.0, 100.0));
        DiskWorld::new(bounds, Rng::new(seed).disks(n, bounds, (0.2, 4.2)), 0.0)
    }

    #[test]
    fn a_cluster_outline_reaches_as_far_as_the_whole_cluster_in_every_direction() {
        // Dense random worlds (large clusters of unequal disks) and walls of equal disks: the
        // support of the outline equals the support of all members along 720 directions.
        let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(100.0, 100.0));
        let wall: Vec<Disk> = (0..40)
            .map(|i| Disk::new(Point::new(50.0, 2.0 * i as Real), 1.5))
            .collect();
        let worlds = [
            random_world(11, 600),
            random_world(12, 1200),
            DiskWorld::new(bounds, wall, 0.0),
        ];
        let mut shrunk = 0;
        for w in &worlds {
            let cl = w.clusters();
            for c in 0..cl.count() as u32 {
                let (all, out) = (cl.members(c), cl.outline(c));
                shrunk += all.len() - out.len();
                for k in 0..720 {
                    let a = k as Real * std::f64::consts::TAU / 720.0;
                    let u = Point::new(a.cos(), a.sin());
                    let reach = |ids: &[u32]| {
                        ids.iter()
                            .map(|&i| {
                                w.disks[i as usize].center.dot(u) + w.disks[i as usize].radius
                            })
                            .fold(Real::NEG_INFINITY, Real::max)
                    };
                    assert!((reach(all) - reach(out)).abs() < 1e-9, "cluster {c}");
                }
            }
        }
        assert!(shrunk > 100, "outlines leave out only {shrunk} disks");
    }

    // The index against a linear scan over every disk (the kiddo habit: 1,000+ random queries).
    #[test]
    fn index_matches_brute_force() {
        for (seed, n) in [(1u64, 0usize), (2, 1), (3, 40), (4, 400), (5, 3000)] {
            let w = random_world(seed, n);
            let mut r = Rng::new(seed + 100);
            for _ in 0..1500 {
                let a = Point::new(r.unit() * 100.0, r.unit() * 100.0);
                let len = if r.unit() < 0.5 { 3.0 } else { 80.0 };
                let ang = r.unit() * std::f64::consts::TAU;
                let b = a + Point::new(ang.cos(), ang.sin()) * (len * r.unit());
                let b = Point::new(b.x.clamp(0.0, 100.0), b.y.clamp(0.0, 100.0));
                let s = Segment::new(a, b);
                let brute_seg = w
                    .disks
                    .iter()
                    .all(|d| s.dist_to_point(d.center) >= d.radius);
                assert_eq!(
                    w.segment_free(a, b),
                    brute_seg,
                    "seed {seed} segment {a:?} {b:?}"
                );
                let brute_pt = w.disks.iter().all(|d| a.dist(d.center) >= d.radius);
                assert_eq!(w.point_free(a), brute_pt);
                let c = a.lerp(b, 0.5) + Point::new(r.unit() - 0.5, r.unit() - 0.5) * 6.0;
                let q = QuadBezier::new(a, c, b);
                if w.bounds().contains(q.aabb().min) && w.bounds().contains(q.aabb().max) {
                    let brute_q = w
                        .disks
                        .iter()
                        .all(|d| q.dist_to_point(d.center) >= d.radius);
                    assert_eq!(w.bezier_free(&q), brute_q);
                }
                let brute_cl = w
                    .disks
                    .iter()
                    .map(|d| a.dist(d.center) - d.radius)
                    .fold(a.x.min(100.0 - a.x).min(a.y).min(100.0 - a.y), Real::min);
                assert!(
                    (w.clearance(a) - brute_cl).abs() < 1e-9,
                    "clearance at {a:?}"
                );
            }
        }
    }

    #[test]
    fn merged_extents_cover_a_wall() {
        // Three overlapping disks straddling the x axis form one wall from y = -1 to y = 9.
        let disks = vec![
            Disk::new(Point::new(5.0, 0.0), 1.0),
            Disk::new(Point::new(5.0, 1.8), 1.0),
            Disk::new(Point::new(5.0, 8.0), 1.0),
            Disk::new(Point::new(5.0, 3.6), 1.0),
            Disk::new(Point::new(5.0, 5.4), 1.0),
            Disk::new(Point::new(5.0, 7.2), 1.0),
        ];
        let w = DiskWorld::new(
            Aabb::new(Point::new(0.0, -10.0), Point::new(10.0, 10.0)),
            disks,
            0.0,
        );
        let single = w.crossing_extents(Point::new(0.0, 0.0), Point::new(10.0, 0.0), false);
        assert_eq!(single.len(), 1);
        assert!((single[0].lo + 1.0).abs() < 1e-12 && (single[0].hi - 1.0).abs() < 1e-12);
        let merged = w.crossing_extents(Point::new(0.0, 0.0), Point::new(10.0, 0.0), true);
        assert_eq!(merged.len(), 1);
        assert!((merged[0].lo + 1.0).abs() < 1e-12 && (merged[0].hi - 9.0).abs() < 1e-12);
    }

    #[test]
    fn merged_crossings_are_the_overlap_components_found_by_brute_force() {
        // Clusters by a flood over every pair (no grid), then each cluster met by the segment
        // once, in the order the segment's own disks list them, against the world's answer.
        let mut rng = crate::sampling::Rng::new(5);
        for case in 0..200 {
            let n = 5 + case % 60;
            let disks = rng.disks(
                n,
                Aabb::new(Point::new(0.0, 0.0), Point::new(40.0, 40.0)),
                (0.3, 4.0),
            );
            let w = DiskWorld::new(
                Aabb::new(Point::new(0.0, 0.0), Point::new(40.0, 40.0)),
                disks.clone(),
                0.0,
            );
            if case % 2 == 0 {
                w.prepare_clusters();
            }
            let (a, b) = (
                Point::new(rng.range(0.0, 40.0), rng.range(0.0, 40.0)),
                Point::new(rng.range(0.0, 40.0), rng.range(0.0, 40.0)),
            );
            let Some(dir) = (b - a).normalized() else {
                continue;
            };
            let normal = dir.perp();
            let mut comp = vec![usize::MAX; n];
            for s0 in 0..n {
                if comp[s0] != usize::MAX {
                    continue;
                }
                comp[s0] = s0;
                let mut stack = vec![s0];
                while let Some(i) = stack.pop() {
                    for j in 0..n {
                        let r = disks[i].radius + disks[j].radius;
                        if comp[j] == usize::MAX && disks[i].center.dist2(disks[j].center) < r * r {
                            comp[j] = s0;
                            stack.push(j);
                        }
                    }
                }
            }
            let mut expected: Vec<(usize, Interval)> = Vec::new();
            for &h in &w.ids_on_segment(a, b) {
                let c = comp[h as usize];
                if expected.iter().any(|(k, _)| *k == c) {
                    continue;
                }
                let (mut lo, mut hi) = (Real::INFINITY, Real::NEG_INFINITY);
                for (j, d) in disks.iter().enumerate() {
                    if comp[j] == c {
                        let v = (d.center - a).dot(normal);
                        lo = lo.min(v - d.radius);
                        hi = hi.max(v + d.radius);
                    }
                }
                expected.push((c, Interval { lo, hi }));
            }
            let got = w.crossing_extents(a, b, true);
            assert_eq!(got.len(), expected.len(), "case {case}");
            for (g, (_, e)) in got.iter().zip(&expected) {
                assert_eq!((g.lo, g.hi), (e.lo, e.hi), "case {case}");
            }
        }
    }
}
