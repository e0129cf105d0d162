//! Polygon obstacles with holes (each obstacle is its shell minus its holes), grown by the
//! robot radius exactly: a point, segment or curve is blocked when it comes nearer than the
//! radius to an obstacle, judged by the exact distance to the obstacles' edges and an inside
//! test, never by sampling.
//!
//! The index is an R-tree of the edges (`rstar`): a query descends only into the nodes whose
//! box comes within the radius of its shape, so its cost grows with the edges near the shape,
//! not with the map's. The inside test casts a ray to the right and counts, per polygon, the
//! edges it crosses (those the R-tree holds along the ray).

pub(crate) mod distance;
pub mod load;

use super::checker::{CollisionChecker, CoverageQueries, Interval};
use super::raster::{Raster, RasterCache};
use crate::geometry::{convex_hull, Aabb, Point, QuadBezier, Real};
pub(crate) use distance::{dist2_curve_segment, dist2_point_segment, dist2_segment_segment};
use rstar::{PointDistance, RTree, RTreeObject, SelectionFunction, AABB};
use std::sync::{Arc, OnceLock};

/// A polygon with holes: its shell and its holes, each ring open (the first point is not
/// repeated at the end), of at least 3 distinct points, simple, the holes inside the shell.
/// The obstacle is the closed region inside the shell and outside every hole.
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    /// The outer ring.
    pub shell: Vec<Point>,
    /// The inner rings.
    pub holes: Vec<Vec<Point>>,
}

impl Polygon {
    /// A polygon from its shell and holes (not checked: the loaders check).
    pub fn new(shell: Vec<Point>, holes: Vec<Vec<Point>>) -> Self {
        Polygon { shell, holes }
    }
    /// Every ring, the shell first.
    pub fn rings(&self) -> impl Iterator<Item = &Vec<Point>> {
        std::iter::once(&self.shell).chain(self.holes.iter())
    }
    /// The polygon as a `geo` polygon (rings closed).
    pub fn to_geo(&self) -> geo::Polygon<Real> {
        let ring = |r: &Vec<Point>| {
            geo::LineString::from(r.iter().map(|p| (p.x, p.y)).collect::<Vec<_>>())
        };
        geo::Polygon::new(ring(&self.shell), self.holes.iter().map(ring).collect())
    }
}

/// One edge of a ring, tagged with its polygon.
#[derive(Clone, Copy, Debug)]
struct Edge {
    a: Point,
    b: Point,
    poly: u32,
}

impl RTreeObject for Edge {
    type Envelope = AABB<[Real; 2]>;
    fn envelope(&self) -> Self::Envelope {
        AABB::from_corners([self.a.x, self.a.y], [self.b.x, self.b.y])
    }
}

impl PointDistance for Edge {
    fn distance_2(&self, p: &[Real; 2]) -> Real {
        dist2_point_segment(Point::new(p[0], p[1]), self.a, self.b)
    }
}

/// Selects the nodes and edges whose box `near` accepts.
struct Near<F>(F);

impl<F: Fn(&Aabb) -> bool> SelectionFunction<Edge> for Near<F> {
    fn should_unpack_parent(&self, e: &AABB<[Real; 2]>) -> bool {
        (self.0)(&aabb(e))
    }
    fn should_unpack_leaf(&self, edge: &Edge) -> bool {
        (self.0)(&aabb(&edge.envelope()))
    }
}

fn aabb(e: &AABB<[Real; 2]>) -> Aabb {
    let (lo, hi) = (e.lower(), e.upper());
    Aabb::new(Point::new(lo[0], lo[1]), Point::new(hi[0], hi[1]))
}

/// Whether the segment `a`–`b` comes within `r` of the box (a sound prefilter: the box grown
/// by `r` and clipped against the segment).
fn segment_near_box(a: Point, b: Point, bx: &Aabb, r: Real) -> bool {
    crate::geometry::clip_segment(a, b, &bx.inflate(r)).is_some()
}

/// The polygons and their index, shared by every grown copy of a world.
pub struct PolygonMap {
    polygons: Vec<Polygon>,
    edges: RTree<Edge>,
    extent: Aabb,
    /// Hull of each polygon's shell.
    hulls: Vec<Vec<Point>>,
    /// The connected groups of polygons (touching or overlapping), built on first use.
    components: OnceLock<Components>,
    /// Whether each cell of a uniform grid over the extent lies wholly outside the
    /// obstacles, wholly inside one, or meets an edge (then the ray decides).
    cells: CellIndex,
}

/// A uniform grid over the polygons' box: per cell, whether it meets no edge and lies
/// outside every obstacle (`OUT`), meets no edge and lies inside one (`IN`), or meets an edge
/// (`MIXED`). The inside test of a point in an `OUT` or `IN` cell is one lookup.
struct CellIndex {
    n: usize,
    origin: Point,
    size: Point,
    state: Vec<u8>,
}

const OUT: u8 = 0;
const IN: u8 = 1;
const MIXED: u8 = 2;

impl CellIndex {
    fn cell(&self, p: Point) -> Option<usize> {
        let cx = ((p.x - self.origin.x) / self.size.x).floor();
        let cy = ((p.y - self.origin.y) / self.size.y).floor();
        let n = self.n as Real;
        (cx >= 0.0 && cy >= 0.0 && cx < n && cy < n).then(|| cy as usize * self.n + cx as usize)
    }
}

/// Polygons that touch or overlap, grouped: the component of each polygon, and the convex
/// hull of each component's shells.
struct Components {
    of: Vec<u32>,
    hulls: Vec<Vec<Point>>,
}

impl std::fmt::Debug for PolygonMap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "PolygonMap({} polygons, {} edges)",
            self.polygons.len(),
            self.edges.size()
        )
    }
}

impl PolygonMap {
    /// Index `polygons` (at least one; checked by the loaders). Cost: O(edges · log edges).
    pub fn new(polygons: Vec<Polygon>) -> Self {
        let mut edges = Vec::new();
        let mut pts = Vec::new();
        for (i, poly) in polygons.iter().enumerate() {
            for ring in poly.rings() {
                for k in 0..ring.len() {
                    let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
                    edges.push(Edge {
                        a,
                        b,
                        poly: i as u32,
                    });
                }
            }
            pts.extend(poly.shell.iter().copied());
        }
        let extent = Aabb::from_points(&pts)
            .unwrap_or_else(|| Aabb::new(Point::default(), Point::default()));
        let hulls = polygons.iter().map(|p| convex_hull(&p.shell)).collect();
        let n = ((edges.len() as Real).sqrt() * 4.0).clamp(8.0, 256.0) as usize;
        let mut map = PolygonMap {
            polygons,
            edges: RTree::bulk_load(edges),
            extent,
            hulls,
            components: OnceLock::new(),
            cells: CellIndex {
                n: 0,
                origin: extent.min,
                size: Point::new(1.0, 1.0),
                state: Vec::new(),
            },
        };
        map.cells = map.cell_index(n);
        map
    }

    /// Classify the cells of an `n × n` grid over the extent. Cost: one R-tree query per
    /// cell, and a ray for each cell that meets no edge.
    fn cell_index(&self, n: usize) -> CellIndex {
        let e = self.extent;
        let size = Point::new(
            (e.width() / n as Real).max(Real::MIN_POSITIVE),
            (e.height() / n as Real).max(Real::MIN_POSITIVE),
        );
        let mut state = vec![MIXED; n * n];
        for cy in 0..n {
            for cx in 0..n {
                let lo = Point::new(e.min.x + cx as Real * size.x, e.min.y + cy as Real * size.y);
                // Grown by a hair, so that a cell whose side an edge runs along is mixed.
                let bx = Aabb::new(lo, lo + size).inflate(1e-9 * (size.x + size.y));
                let env = AABB::from_corners([bx.min.x, bx.min.y], [bx.max.x, bx.max.y]);
                let meets = self
                    .edges
                    .locate_in_envelope_intersecting(env)
                    .any(|ed| crate::geometry::clip_segment(ed.a, ed.b, &bx).is_some());
                if !meets {
                    let inside = !self.ray_containing(lo + size * 0.5).is_empty();
                    state[cy * n + cx] = if inside { IN } else { OUT };
                }
            }
        }
        CellIndex {
            n,
            origin: e.min,
            size,
            state,
        }
    }
    /// The polygons.
    pub fn polygons(&self) -> &[Polygon] {
        &self.polygons
    }
    /// The box around every polygon.
    pub fn extent(&self) -> Aabb {
        self.extent
    }
    /// Number of edges.
    pub fn edge_count(&self) -> usize {
        self.edges.size()
    }

    fn near(&self, f: impl Fn(&Aabb) -> bool) -> impl Iterator<Item = &Edge> {
        self.edges.locate_with_selection_function(Near(f))
    }

    /// The polygons containing `p` (closed: a point on an edge may or may not count), by the
    /// parity of the crossings of the horizontal ray from `p` to the nearer side of the
    /// polygons' box, per polygon.
    fn ray_containing(&self, p: Point) -> Vec<u32> {
        if !self.extent.contains(p) {
            return Vec::new();
        }
        let right = self.extent.max.x - p.x <= p.x - self.extent.min.x;
        let end = if right {
            self.extent.max.x
        } else {
            self.extent.min.x
        };
        let ray = AABB::from_corners([p.x, p.y], [end, p.y]);
        let mut ids: Vec<u32> = self
            .edges
            .locate_in_envelope_intersecting(ray)
            .filter(|e| {
                (e.a.y > p.y) != (e.b.y > p.y) && {
                    let x = e.a.x + (p.y - e.a.y) / (e.b.y - e.a.y) * (e.b.x - e.a.x);
                    if right {
                        p.x < x
                    } else {
                        x < p.x
                    }
                }
            })
            .map(|e| e.poly)
            .collect();
        ids.sort_unstable();
        let mut out = Vec::new();
        for run in ids.chunk_by(|a, b| a == b) {
            if run.len() % 2 == 1 {
                out.push(run[0]);
            }
        }
        out
    }

    /// Whether `p` is in an obstacle: one lookup in a cell that meets no edge, else the ray.
    pub fn inside(&self, p: Point) -> bool {
        match self.cells.cell(p).map(|i| self.cells.state[i]) {
            None | Some(OUT) => false,
            Some(IN) => true,
            Some(_) => !self.ray_containing(p).is_empty(),
        }
    }

    /// Distance from `p` to the nearest edge (`INFINITY` with none).
    pub fn edge_distance(&self, p: Point) -> Real {
        self.edges
            .nearest_neighbor_iter_with_distance_2([p.x, p.y])
            .next()
            .map_or(Real::INFINITY, |(_, d2)| d2.sqrt())
    }

    fn components(&self) -> &Components {
        self.components.get_or_init(|| {
            use geo::Intersects;
            let n = self.polygons.len();
            let mut parent: Vec<usize> = (0..n).collect();
            fn find(parent: &mut [usize], mut i: usize) -> usize {
                while parent[i] != i {
                    parent[i] = parent[parent[i]];
                    i = parent[i];
                }
                i
            }
            let geos: Vec<_> = self.polygons.iter().map(Polygon::to_geo).collect();
            let boxes: Vec<Aabb> = self
                .polygons
                .iter()
                .map(|p| Aabb::from_points(&p.shell).expect("a polygon has points"))
                .collect();
            // Polygons that meet have boxes that meet.
            for i in 0..n {
                for j in i + 1..n {
                    if boxes[i].intersects(&boxes[j]) && geos[i].intersects(&geos[j]) {
                        let (a, b) = (find(&mut parent, i), find(&mut parent, j));
                        parent[a] = b;
                    }
                }
            }
            let mut id = vec![u32::MAX; n];
            let mut of = Vec::with_capacity(n);
            let mut pts: Vec<Vec<Point>> = Vec::new();
            for (i, hull) in self.hulls.iter().enumerate() {
                let root = find(&mut parent, i);
                if id[root] == u32::MAX {
                    id[root] = pts.len() as u32;
                    pts.push(Vec::new());
                }
                of.push(id[root]);
                pts[id[root] as usize].extend(hull.iter().copied());
            }
            Components {
                of,
                hulls: pts.iter().map(|p| convex_hull(p)).collect(),
            }
        })
    }

    /// The area of the obstacles' union inside `within`, square metres (`geo`'s boolean
    /// operations). Cost: that of the union, O(edges · log edges) for well-spread polygons.
    pub fn area_within(&self, within: &Aabb) -> Real {
        use geo::{Area, BooleanOps, Orient};
        let geos: Vec<_> = self
            .polygons
            .iter()
            .map(|p| p.to_geo().orient(geo::orient::Direction::Default))
            .collect();
        let union = geo::unary_union(geos.iter());
        let rect = geo::Rect::new(
            geo::coord! { x: within.min.x, y: within.min.y },
            geo::coord! { x: within.max.x, y: within.max.y },
        )
        .to_polygon();
        union.intersection(&rect).unsigned_area()
    }
}

/// The least growth of a polygon: a billionth of the polygons' extent (at least of a metre),
/// so that a point robot may not touch an obstacle (the seam between two touching polygons
/// is inside the wall).
fn touch(map: &PolygonMap) -> Real {
    1e-9 * map.extent.diagonal().max(1.0)
}

/// Polygon obstacles grown by a radius (the robot's, plus any margin): the collision and
/// coverage queries, exact. A radius of 0 is taken as `touch`.
pub struct PolygonWorld {
    map: Arc<PolygonMap>,
    radius: Real,
    bounds: Aabb,
    workspace: Aabb,
    area: Arc<OnceLock<Real>>,
    /// The guide's rasters built so far, shared by the grown copies.
    guides: Arc<RasterCache>,
}

impl PolygonWorld {
    /// The polygons of `map` grown by `radius` (>= 0), the robot confined to `bounds`; the
    /// obstacle area counts what lies within `workspace`.
    pub fn new(map: Arc<PolygonMap>, radius: Real, bounds: Aabb, workspace: Aabb) -> Self {
        PolygonWorld {
            radius: radius.max(touch(&map)),
            map,
            bounds,
            workspace,
            area: Default::default(),
            guides: Default::default(),
        }
    }
    /// The same polygons grown by `radius` in `bounds`: a copy sharing the area and guide
    /// rasters when radius, bounds and workspace are this world's, else sharing the polygons
    /// and their index (what [`PolygonWorld::new`] on the same map would give).
    pub(crate) fn regrown(&self, radius: Real, bounds: Aabb, workspace: Aabb) -> PolygonWorld {
        if radius.max(touch(&self.map)) == self.radius
            && bounds == self.bounds
            && workspace == self.workspace
        {
            self.grown(0.0)
        } else {
            PolygonWorld::new(self.map.clone(), radius, bounds, workspace)
        }
    }
    /// The polygons and their index.
    pub fn map(&self) -> &Arc<PolygonMap> {
        &self.map
    }
    /// How far each polygon is grown, metres.
    pub fn radius(&self) -> Real {
        self.radius
    }
    /// The same polygons grown by `margin` more (a negative margin may shrink them below
    /// `touch`, but not to 0).
    pub fn grown(&self, margin: Real) -> PolygonWorld {
        let r = self.radius + margin;
        PolygonWorld {
            map: self.map.clone(),
            radius: if r > 0.0 { r } else { touch(&self.map) },
            bounds: self.bounds,
            workspace: self.workspace,
            area: self.area.clone(),
            guides: self.guides.clone(),
        }
    }

    /// The guide's raster (see [`CoverageQueries::guide_raster`]): `2 × cells` squares along
    /// the longer side of the bounds; a centre inside a polygon or within the growth of an
    /// edge is blocked, within half a square more tight.
    fn build_raster(&self, cells: usize) -> Raster {
        let mut r = Raster::over(self.bounds, 2 * cells);
        for j in 0..r.ny {
            for i in 0..r.nx {
                if self.map.inside(r.centre(i, j)) {
                    r.block(i, j);
                }
            }
        }
        for poly in self.map.polygons() {
            for ring in poly.rings() {
                for (k, &a) in ring.iter().enumerate() {
                    r.block_segment(a, ring[(k + 1) % ring.len()], self.radius);
                }
            }
        }
        // The search's padded states, built with the raster rather than in a plan.
        r.padded();
        r
    }
    /// Group the touching polygons now (M-RRT's corridor asks for them on its first plan).
    pub fn prepare_components(&self) {
        self.map.components();
        self.obstacle_area();
    }

    /// Whether `p` is nearer than the radius to an obstacle (bounds aside).
    pub fn point_hits(&self, p: Point) -> bool {
        let (r, rr) = (self.radius, self.radius * self.radius);
        let q = Aabb::new(p, p).inflate(r);
        self.map
            .near(move |b| b.intersects(&q))
            .any(|e| dist2_point_segment(p, e.a, e.b) < rr)
            || self.map.inside(p)
    }

    /// Whether the segment comes nearer than the radius to an obstacle (bounds aside). From a
    /// free start the segment must come near an edge first.
    pub fn segment_hits(&self, a: Point, b: Point) -> bool {
        let (r, rr) = (self.radius, self.radius * self.radius);
        self.point_hits(a)
            || self
                .map
                .near(move |bx| segment_near_box(a, b, bx, r))
                .any(|e| dist2_segment_segment(a, b, e.a, e.b) < rr)
    }

    /// Whether the curve comes nearer than the radius to an obstacle (bounds aside). The curve
    /// lies in the triangle of its control points, whose box is the prefilter.
    pub fn curve_hits(&self, q: &QuadBezier) -> bool {
        let (r, rr) = (self.radius, self.radius * self.radius);
        let hull = q.aabb().inflate(r);
        self.point_hits(q.p0)
            || self
                .map
                .near(move |bx| bx.intersects(&hull))
                .any(|e| dist2_curve_segment(q, e.a, e.b) < rr)
    }

    /// Whether no polygon has a vertex in the closed triangle `t`: a grown obstacle that
    /// meets a region whose boundary is free lies wholly inside it, its vertices too.
    pub fn no_vertex_in(&self, t: &[Point; 3]) -> bool {
        let bx = Aabb::from_points(t).expect("three points");
        !self
            .map
            .near(move |b| b.intersects(&bx))
            .any(|e| super::in_triangle(e.a, t))
    }

    /// Whether the corner region of a smoothing cut (legs `q.p1`–`q.p0`, `q.p1`–`q.p2` and the
    /// curve) is free of grown polygons (bounds aside): the boundary exactly, the inside by
    /// the vertices in the triangle of the control points.
    pub fn corner_region_free(&self, q: &QuadBezier) -> bool {
        !(self.segment_hits(q.p1, q.p0) || self.segment_hits(q.p1, q.p2) || self.curve_hits(q))
            && self.no_vertex_in(&[q.p0, q.p1, q.p2])
    }

    /// Whether the circular arc of centre `c`, radius `rho`, from angle `lo` to `hi` (radians,
    /// `lo <= hi`) keeps at least this world's radius from every edge (bounds aside; an arc
    /// that starts outside the obstacles stays outside then). Exact
    /// (`dist2_arc_segment`).
    pub fn arc_clear(&self, c: Point, rho: Real, lo: Real, hi: Real) -> bool {
        let (r, rr) = (self.radius, self.radius * self.radius);
        let near = Aabb::new(c, c).inflate(rho + r);
        !self
            .map
            .near(move |b| b.intersects(&near))
            .any(|e| distance::dist2_arc_segment(c, rho, lo, hi, e.a, e.b) < rr)
    }

    /// Signed distance from `p` to the obstacles (negative inside one), the radius not
    /// subtracted.
    pub fn signed_distance(&self, p: Point) -> Real {
        let d = self.map.edge_distance(p);
        if self.map.inside(p) {
            -d
        } else {
            d
        }
    }

    /// The polygons whose grown shape meets the segment `a`–`b`.
    fn polygons_on_segment(&self, a: Point, b: Point) -> Vec<u32> {
        let (r, rr) = (self.radius, self.radius * self.radius);
        let mut ids: Vec<u32> = self
            .map
            .near(move |bx| segment_near_box(a, b, bx, r))
            .filter(|e| dist2_segment_segment(a, b, e.a, e.b) < rr)
            .map(|e| e.poly)
            .collect();
        ids.extend(self.map.ray_containing(a));
        ids.sort_unstable();
        ids.dedup();
        ids
    }
}

impl CollisionChecker for PolygonWorld {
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
    fn clearance(&self, p: Point) -> Real {
        let wall = self.bounds.depth(p);
        if wall < 0.0 {
            return wall;
        }
        wall.min(self.obstacle_clearance(p))
    }
    fn obstacle_clearance(&self, p: Point) -> Real {
        self.signed_distance(p) - self.radius
    }
    /// Exact: the arc inside the bounds (its box), its start free, and no point of it nearer
    /// than the radius to an edge ([`Self::arc_clear`]).
    fn arc_free(&self, arc: &crate::geometry::CircleArc) -> bool {
        let bx = arc.aabb();
        let (lo, hi) = if arc.start_angle <= arc.end_angle {
            (arc.start_angle, arc.end_angle)
        } else {
            (arc.end_angle, arc.start_angle)
        };
        self.bounds.contains(bx.min)
            && self.bounds.contains(bx.max)
            && !self.point_hits(arc.start())
            && self.arc_clear(arc.center, arc.radius, lo, hi)
    }
}

impl CoverageQueries for PolygonWorld {
    fn guide_first(&self) -> bool {
        true
    }
    fn guide_raster(&self, cells: usize) -> Option<Arc<Raster>> {
        let build = || self.build_raster(cells);
        Some(self.guides.get_or_build(cells, self.radius, build))
    }

    fn obstacle_area(&self) -> Real {
        *self
            .area
            .get_or_init(|| self.map.area_within(&self.workspace))
    }

    fn crossing_extents(&self, a: Point, b: Point, merge_touching: bool) -> Vec<Interval> {
        let Some(dir) = (b - a).normalized() else {
            return Vec::new();
        };
        let normal = dir.perp();
        let extent = |pts: &[Point]| Interval::across(pts, a, normal, self.radius);
        let hits = self.polygons_on_segment(a, b);
        if !merge_touching {
            return hits
                .iter()
                .map(|&i| extent(&self.map.hulls[i as usize]))
                .collect();
        }
        let comps = self.map.components();
        let mut ids: Vec<u32> = hits.iter().map(|&i| comps.of[i as usize]).collect();
        ids.sort_unstable();
        ids.dedup();
        ids.iter()
            .map(|&c| extent(&comps.hulls[c as usize]))
            .collect()
    }
}

#[cfg(test)]
mod tests;
