//! A lower bound on the distance to the goal that knows about walls: the free space cut into
//! *rooms* joined by narrow *gates*, for the search's heuristic.
//!
//! The disk centres and four points a metre outside the corners of the bounds are triangulated
//! (Delaunay, by `spade`). An edge between two disks that overlap by more than 2δ lies inside
//! their union at a depth of at least δ everywhere, and an edge between two of the outer points
//! lies outside the bounds: no path crosses either (a path enters a disk, or leaves the
//! bounds, by at most the search's tolerance, far below δ = 10⁻⁶ m). Every other edge is
//! crossed only on its *span*, the part less than δ deep in its end disks. Triangles joined
//! across wide edges (span over [`GATE_WIDTH`]) form a room, and two rooms split by an edge
//! that is wide for the smaller of them ([`MERGE`]) are one; the narrow edges left between two
//! rooms are its gates. Only the clusters of overlapping disks larger than [`MIN_EXTENT`] are
//! triangulated (leaving obstacles out only weakens the bound). A path from a point of room R to the goal, in another room, leaves R
//! through one of R's gates G at some point y, so its length is at least
//!
//! `min over gates G of R of  max( min_{y∈G} |x − y| + |y − g|,  dist(x, G) + H_G )`,
//!
//! where `H_G` is a lower bound on the distance from G to the goal: a Dijkstra from the goal's
//! room over the gates, two gates of one room `dist(G, G')` apart. In the goal's room the bound
//! is `|x − g|`; a room without a way to the goal gets ∞.
//!
//! The bound is consistent (it is what makes it usable by A*): within a room it is 1-Lipschitz
//! (a min of maxima of 1-Lipschitz functions), and on a gate G both rooms give
//! `max(|y − g|, H_G)`, because the Dijkstra makes every other gate's term there at least as
//! large. A free path only crosses gates and wide edges, so the bound changes along it by no
//! more than its length, and it is 0 at the goal: never above the true distance.
//!
//! Never below `|x − g|` either (the first term), so it only ever narrows the search.

use super::node::Queued;
use crate::geometry::{clip_segment, Aabb, Point, Real, Segment};
use crate::world::polygons::dist2_segment_segment;
use crate::world::{CollisionChecker, DiskWorld};
use spade::handles::{FixedFaceHandle, FixedVertexHandle, InnerTag};
use spade::{DelaunayTriangulation, HasPosition, Point2, PositionInTriangulation, Triangulation};
use std::cell::Cell;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Depth inside a disk no path reaches (far above the search's tolerance), metres.
const DELTA: Real = 1e-6;

/// The widest span an edge may have to be a gate, as a fraction of the bounds' diagonal.
const GATE_WIDTH: Real = 0.06;

/// Two rooms split by a gate at least this many times as wide as the square root of the
/// smaller one's area are one room.
const MERGE: Real = 1.0;

/// The smallest extent (bounding-box diagonal) of a cluster of overlapping disks that enters
/// the rooms, as a fraction of the bounds' diagonal.
const MIN_EXTENT: Real = 0.05;

/// A triangulated point: a disk centre (its radius; the largest disk of those sharing the
/// centre) or one of the outer points (radius `-∞`).
#[derive(Clone, Copy, Debug)]
struct Site {
    at: Point2<Real>,
    radius: Real,
    disk: u32,
}

impl HasPosition for Site {
    type Scalar = Real;
    fn position(&self) -> Point2<Real> {
        self.at
    }
}

/// A gate: the span of a narrow edge between two rooms.
#[derive(Clone, Copy, Debug)]
struct Gate {
    span: Segment,
    rooms: [u32; 2],
    /// Lower bound on the distance from the span to the goal (∞: no way to it).
    to_goal: Real,
}

/// The rooms and gates of a world for one goal (see the module doc).
pub(crate) struct Rooms {
    tri: DelaunayTriangulation<Site>,
    /// The room of each face (by face index; the outer face's entry is unused).
    room_of_face: Vec<u32>,
    /// Per room, its gates that lead somewhere (finite `to_goal`).
    gates_of_room: Vec<Vec<u32>>,
    gates: Vec<Gate>,
    goal_room: u32,
    goal: Point,
    /// Per disk, the index of the vertex its points are located from (`u32::MAX`: not yet
    /// known), see [`Rooms::start_vertex`].
    start: Vec<Cell<u32>>,
}

const NONE_ROOM: u32 = u32::MAX;

/// The disks of the clusters of overlapping disks whose bounding box has a diagonal of at
/// least `extent`. Leaving the others out of the rooms only weakens the bound.
fn large_clusters(world: &DiskWorld, extent: Real) -> Vec<bool> {
    let disks = world.disks();
    let mut keep = vec![false; disks.len()];
    for members in world.overlap_clusters() {
        let bx = members.iter().fold(None, |bx: Option<Aabb>, &i| {
            let d = disks[i as usize];
            let r = Point::new(d.radius, d.radius);
            let (lo, hi) = (d.center - r, d.center + r);
            Some(bx.map_or(Aabb::new(lo, hi), |b| b.include(lo).include(hi)))
        });
        if bx.is_some_and(|b| b.diagonal() >= extent) {
            members.iter().for_each(|&i| keep[i as usize] = true);
        }
    }
    keep
}

/// How a point of an edge's line at parameter `t` (metres from `a`) lies in the end disks.
fn depth(ra: Real, rb: Real, len: Real, t: Real) -> Real {
    (ra - t).max(rb - (len - t))
}

impl Rooms {
    /// The rooms of `world` for a search towards `goal`, or `None` when the centres cannot be
    /// triangulated (then the search keeps the straight-line bound). O(n log n).
    pub(crate) fn new(world: &DiskWorld, goal: Point) -> Option<Rooms> {
        let b = world.bounds();
        let keep = large_clusters(world, MIN_EXTENT * b.min.dist(b.max));
        let mut sites: Vec<Site> = world
            .disks()
            .iter()
            .enumerate()
            .filter(|&(i, _)| keep[i])
            .map(|(i, d)| Site {
                at: Point2::new(d.center.x, d.center.y),
                radius: d.radius,
                disk: i as u32,
            })
            .collect();
        // One site per centre: the largest disk (a smaller one inside it has no free rim).
        sites.sort_by(|p, q| {
            (p.at.x, p.at.y)
                .partial_cmp(&(q.at.x, q.at.y))
                .unwrap_or(Ordering::Equal)
                .then(q.radius.total_cmp(&p.radius))
        });
        sites.dedup_by(|later, kept| later.at == kept.at);
        for (x, y) in [
            (b.min.x - 1.0, b.min.y - 1.0),
            (b.max.x + 1.0, b.min.y - 1.0),
            (b.max.x + 1.0, b.max.y + 1.0),
            (b.min.x - 1.0, b.max.y + 1.0),
        ] {
            sites.push(Site {
                at: Point2::new(x, y),
                radius: Real::NEG_INFINITY,
                disk: u32::MAX,
            });
        }
        let tri = DelaunayTriangulation::<Site>::bulk_load(sites).ok()?;
        let faces = tri.num_all_faces();
        let mut parent: Vec<u32> = (0..faces as u32).collect();
        fn find(parent: &mut [u32], mut i: u32) -> u32 {
            while parent[i as usize] != i {
                parent[i as usize] = parent[parent[i as usize] as usize];
                i = parent[i as usize];
            }
            i
        }
        let wide = GATE_WIDTH * b.min.dist(b.max);
        let inside = b.inflate(DELTA);
        // Narrow edges: (span, face, face).
        let mut narrow: Vec<(Segment, u32, u32)> = Vec::new();
        for e in tri.undirected_edges() {
            let [va, vb] = e.vertices();
            let (sa, sb) = (*va.data(), *vb.data());
            let (pa, pb) = (Point::new(sa.at.x, sa.at.y), Point::new(sb.at.x, sb.at.y));
            let len = pa.dist(pb);
            let (ra, rb) = (sa.radius, sb.radius);
            // The shallowest point of the edge in its end disks.
            let t = if ra.is_finite() && rb.is_finite() {
                ((ra - rb + len) / 2.0).clamp(0.0, len)
            } else if ra.is_finite() {
                len
            } else {
                0.0
            };
            if depth(ra, rb, len, t) >= DELTA {
                continue; // inside the disks
            }
            let dir = e.as_directed();
            let (f0, f1) = (
                dir.face().fix().index() as u32,
                dir.rev().face().fix().index() as u32,
            );
            let u = (pb - pa) * (1.0 / len);
            let t0 = if ra.is_finite() {
                (ra - DELTA).clamp(0.0, len)
            } else {
                0.0
            };
            let t1 = if rb.is_finite() {
                (len - (rb - DELTA)).clamp(0.0, len)
            } else {
                len
            };
            // Only the part inside the bounds can be crossed.
            let Some((a, c)) = clip_segment(pa + u * t0, pa + u * t1.max(t0), &inside) else {
                continue;
            };
            let span = Segment::new(a, c);
            if span.a.dist(span.b) <= wide {
                narrow.push((span, f0, f1));
            } else {
                let (r0, r1) = (find(&mut parent, f0), find(&mut parent, f1));
                parent[r0 as usize] = r1;
            }
        }
        // Rooms split by a gate that is wide for the smaller of them are merged, the widest
        // (relative to that room) first: a gate only helps when it is a bottleneck.
        let mut area = vec![0.0; faces];
        for f in tri.inner_faces() {
            let [a, b, c] = f.positions().map(|q| Point::new(q.x, q.y));
            let i = find(&mut parent, f.fix().index() as u32) as usize;
            area[i] += (b - a).cross(c - a).abs() / 2.0;
        }
        let ratio = |parent: &mut [u32], area: &[Real], i: usize| {
            let (span, f0, f1) = narrow[i];
            let (r0, r1) = (find(parent, f0), find(parent, f1));
            if r0 == r1 {
                return None;
            }
            let smaller = area[r0 as usize].min(area[r1 as usize]);
            Some(span.a.dist(span.b) / smaller.max(1e-300).sqrt())
        };
        let mut heap: BinaryHeap<Queued<u32>> = (0..narrow.len())
            .filter_map(|i| ratio(&mut parent, &area, i).map(|q| Queued(-q, i as u32)))
            .collect();
        while let Some(Queued(q, i)) = heap.pop() {
            let Some(now) = ratio(&mut parent, &area, i as usize) else {
                continue;
            };
            if now < -q {
                heap.push(Queued(-now, i));
                continue;
            }
            if now < MERGE {
                break;
            }
            let (_, f0, f1) = narrow[i as usize];
            let (r0, r1) = (find(&mut parent, f0), find(&mut parent, f1));
            parent[r0 as usize] = r1;
            area[r1 as usize] += area[r0 as usize];
        }
        let mut room_of_face = vec![0u32; faces];
        let mut room_id = vec![u32::MAX; faces];
        let mut rooms = 0u32;
        for f in 0..faces as u32 {
            let r = find(&mut parent, f) as usize;
            if room_id[r] == u32::MAX {
                room_id[r] = rooms;
                rooms += 1;
            }
            room_of_face[f as usize] = room_id[r];
        }
        let mut gates: Vec<Gate> = narrow
            .into_iter()
            .filter_map(|(span, f0, f1)| {
                let rooms = [room_of_face[f0 as usize], room_of_face[f1 as usize]];
                (rooms[0] != rooms[1]).then_some(Gate {
                    span,
                    rooms,
                    to_goal: Real::INFINITY,
                })
            })
            .collect();
        let mut all_of_room: Vec<Vec<u32>> = vec![Vec::new(); rooms as usize];
        for (i, g) in gates.iter().enumerate() {
            for r in g.rooms {
                all_of_room[r as usize].push(i as u32);
            }
        }
        let mut rooms_out = Rooms {
            tri,
            room_of_face,
            gates_of_room: Vec::new(),
            gates: Vec::new(),
            goal_room: 0,
            goal,
            start: vec![Cell::new(u32::MAX); world.disks().len()],
        };
        for v in rooms_out.tri.fixed_vertices() {
            let s = *rooms_out.tri.vertex(v).data();
            if s.disk != u32::MAX {
                rooms_out.start[s.disk as usize].set(v.index() as u32);
            }
        }
        rooms_out.goal_room = rooms_out.locate(goal, None)?;
        // Dijkstra from the goal over the gates.
        let mut heap = BinaryHeap::new();
        for &i in &all_of_room[rooms_out.goal_room as usize] {
            let d = gates[i as usize].span.dist_to_point(goal);
            gates[i as usize].to_goal = d;
            heap.push(Queued(d, i));
        }
        while let Some(Queued(d, i)) = heap.pop() {
            if d > gates[i as usize].to_goal {
                continue;
            }
            let g = gates[i as usize];
            for r in g.rooms {
                for &j in &all_of_room[r as usize] {
                    let o = gates[j as usize].span;
                    let nd = d + dist2_segment_segment(g.span.a, g.span.b, o.a, o.b).sqrt();
                    if nd < gates[j as usize].to_goal {
                        gates[j as usize].to_goal = nd;
                        heap.push(Queued(nd, j));
                    }
                }
            }
        }
        rooms_out.gates_of_room = all_of_room
            .into_iter()
            .map(|v| {
                v.into_iter()
                    .filter(|&i| gates[i as usize].to_goal.is_finite())
                    .collect()
            })
            .collect();
        rooms_out.gates = gates;
        Some(rooms_out)
    }

    /// Whether the rooms see a detour from `start`: their bound there exceeds the straight
    /// line. Where they see none, ordering the search by them would only cost time.
    pub(crate) fn sees_detour(&self, world: &DiskWorld, start: Point) -> bool {
        self.bound(world, None, start) > start.dist(self.goal)
    }

    /// The room of `x`, located from the vertex `hint`.
    fn locate(&self, x: Point, hint: Option<FixedVertexHandle>) -> Option<u32> {
        let p = Point2::new(x.x, x.y);
        let at = match hint {
            Some(h) => self.tri.locate_with_hint(p, h),
            None => self.tri.locate(p),
        };
        let face = |f: FixedFaceHandle<InnerTag>| self.room_of_face[f.index()];
        match at {
            PositionInTriangulation::OnFace(f) => Some(face(f)),
            PositionInTriangulation::OnEdge(e) => {
                let e = self.tri.directed_edge(e);
                let f = e.face().as_inner().or_else(|| e.rev().face().as_inner())?;
                Some(face(f.fix()))
            }
            PositionInTriangulation::OnVertex(v) => {
                let f = self
                    .tri
                    .vertex(v)
                    .out_edges()
                    .find_map(|e| e.face().as_inner())?;
                Some(face(f.fix()))
            }
            _ => None,
        }
    }

    /// The vertex to walk from towards the points of `disk`: its centre's when triangulated,
    /// else a corner of the triangle holding its centre (found once).
    fn start_vertex(&self, world: &DiskWorld, disk: u32) -> Option<FixedVertexHandle> {
        let cached = self.start[disk as usize].get();
        if cached != u32::MAX {
            return Some(FixedVertexHandle::from_index(cached as usize));
        }
        let c = world.disks()[disk as usize].center;
        let v = match self.tri.locate(Point2::new(c.x, c.y)) {
            PositionInTriangulation::OnVertex(v) => v,
            PositionInTriangulation::OnEdge(e) => self.tri.directed_edge(e).from().fix(),
            PositionInTriangulation::OnFace(f) => self.tri.face(f).vertices()[0].fix(),
            _ => return None,
        };
        self.start[disk as usize].set(v.index() as u32);
        Some(v)
    }

    /// The room of `x`, walking the triangles from vertex `v` straight towards `x`: a few
    /// steps from a disk's centre to a point of its circle. `None` when the walk meets a
    /// degenerate case or goes on too long (then `x` is located from scratch).
    fn walk(&self, v: FixedVertexHandle, x: Point) -> Option<u32> {
        let p = |q: Point2<Real>| Point::new(q.x, q.y);
        let c = p(self.tri.vertex(v).position());
        let d = x - c;
        // The triangle at the vertex whose corner holds the direction to x; its side opposite
        // the centre has the direction's right on its start, its left on its end.
        let first = self.tri.vertex(v).out_edges().find(|e| {
            let (w, u) = (p(e.to().position()) - c, p(e.next().to().position()) - c);
            e.face().as_inner().is_some() && w.cross(d) >= 0.0 && d.cross(u) >= 0.0
        })?;
        let mut side = first.next();
        for _ in 0..64 {
            let [a, b] = side.positions().map(p);
            if (b - a).cross(x - a) >= 0.0 {
                return side
                    .face()
                    .as_inner()
                    .map(|f| self.room_of_face[f.fix().index()]);
            }
            let twin = side.rev();
            twin.face().as_inner()?;
            let o = p(twin.next().to().position());
            side = if d.cross(o - c) > 0.0 {
                twin.next()
            } else {
                twin.prev()
            };
        }
        None
    }

    /// The lower bound on the distance from `x` to the goal: `x` a point of the circle of
    /// `disk`, or any free point for `None`.
    pub(crate) fn bound(&self, world: &DiskWorld, disk: Option<u32>, x: Point) -> Real {
        let straight = x.dist(self.goal);
        let mut room = NONE_ROOM;
        let from = disk.and_then(|d| self.start_vertex(world, d));
        if let Some(v) = from {
            room = self.walk(v, x).unwrap_or(NONE_ROOM);
        }
        if room == NONE_ROOM {
            match self.locate(x, from) {
                Some(r) => room = r,
                None => return straight,
            }
        }
        if room == self.goal_room {
            return straight;
        }
        let mut best = Real::INFINITY;
        for &i in &self.gates_of_room[room as usize] {
            let g = &self.gates[i as usize];
            let lb = through(&g.span, x, self.goal).max(g.span.dist_to_point(x) + g.to_goal);
            best = best.min(lb);
        }
        best.max(straight)
    }
}

/// `min over y in s of |x − y| + |y − g|`.
fn through(s: &Segment, x: Point, g: Point) -> Real {
    let d = s.b - s.a;
    let n = Point::new(-d.y, d.x);
    let side = |p: Point| (p - s.a).dot(n);
    // Reflect g across the line when both lie on one side: the shortest bent path then
    // becomes the straight segment to the reflection.
    let nn = n.dot(n);
    if nn == 0.0 {
        return x.dist(s.a) + s.a.dist(g);
    }
    let (sx, sg) = (side(x), side(g));
    let gg = if sx * sg > 0.0 {
        g - n * (2.0 * sg / nn)
    } else {
        g
    };
    // Where x–gg crosses the line, as a fraction along s.
    let (hx, hg) = (side(x), side(gg));
    if hx != hg {
        let c = x + (gg - x) * (hx / (hx - hg));
        let t = (c - s.a).dot(d) / d.dot(d);
        if (0.0..=1.0).contains(&t) {
            return x.dist(gg);
        }
    } else if hx == 0.0 {
        // Both on the line: the path runs along it.
        let t = |p: Point| (p - s.a).dot(d) / d.dot(d);
        let (tx, tg) = (t(x), t(gg));
        if tx.min(tg) <= 1.0 && tx.max(tg) >= 0.0 {
            return x.dist(g);
        }
    }
    (x.dist(s.a) + s.a.dist(g)).min(x.dist(s.b) + s.b.dist(g))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Disk;
    use crate::reference::shortest_path_plain;
    use crate::reference::union_tests::{check_lower_bound, random_world};
    use crate::sampling::Rng;
    use proptest::prelude::*;

    /// `min over the segment of |x − y| + |y − g|` by golden-section search (the sum is convex
    /// along the segment).
    fn through_by_search(s: &Segment, x: Point, g: Point) -> Real {
        let f = |t: Real| {
            let y = s.a + (s.b - s.a) * t;
            x.dist(y) + y.dist(g)
        };
        let (mut lo, mut hi) = (0.0, 1.0);
        let phi = (5f64.sqrt() - 1.0) / 2.0;
        for _ in 0..200 {
            let (m1, m2) = (hi - phi * (hi - lo), lo + phi * (hi - lo));
            if f(m1) <= f(m2) {
                hi = m2;
            } else {
                lo = m1;
            }
        }
        f((lo + hi) / 2.0).min(f(0.0)).min(f(1.0))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(3000))]
        #[test]
        fn the_bent_path_through_a_segment_is_the_searched_minimum(
            c in prop::array::uniform8(-10.0f64..10.0),
            on_line in 0u8..4,
        ) {
            let s = Segment::new(Point::new(c[0], c[1]), Point::new(c[2], c[3]));
            let mut x = Point::new(c[4], c[5]);
            let g = Point::new(c[6], c[7]);
            if on_line == 0 {
                // x on the segment's line, where the reflection degenerates.
                x = s.a + (s.b - s.a) * (c[4] / 5.0);
            }
            let (ours, searched) = (through(&s, x, g), through_by_search(&s, x, g));
            prop_assert!((ours - searched).abs() <= 1e-9 * searched.max(1.0), "{ours} vs {searched}");
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(1500))]
        /// Never above the true distance, from free points and from the free rims, and
        /// consistent: across any free segment it changes by no more than the segment's length.
        #[test]
        fn the_rooms_bound_is_admissible_and_consistent(kind in 0u8..6, seed in any::<u64>()) {
            let (w, _, g) = random_world(kind, seed);
            if !w.point_free(g) {
                return Ok(());
            }
            let Some(rooms) = Rooms::new(&w, g) else {
                return Err(TestCaseError::fail("no triangulation"));
            };
            let mut rng = Rng::new(seed ^ 0x5eed);
            check_lower_bound(&w, g, &mut rng, 3.0, 6, |disk, x| rooms.bound(&w, disk, x))?;
        }
    }

    #[test]
    fn behind_a_wall_the_bound_goes_round_its_gap() {
        // A wall of overlapping disks across x = 20 with a gap between y = 24 and y = 28.
        let disks: Vec<Disk> = (0..=30)
            .map(|k| Disk::new(Point::new(20.0, k as Real), 1.0))
            .filter(|d| d.center.y <= 24.0 || d.center.y >= 28.0)
            .collect();
        let w = DiskWorld::new(
            Aabb::new(Point::new(0.0, 0.0), Point::new(40.0, 30.0)),
            disks,
            0.0,
        );
        let (x, g) = (Point::new(10.0, 5.0), Point::new(30.0, 5.0));
        let rooms = Rooms::new(&w, g).expect("a triangulation");
        // The gate's lower end: the top of the disk at y = 24, δ inside it.
        let end = Point::new(20.0, 25.0 - DELTA);
        let expected = x.dist(end) + end.dist(g);
        let h = rooms.bound(&w, None, x);
        assert!((h - expected).abs() < 1e-9, "{h} vs {expected}");
        let exact = shortest_path_plain(&w, x, g).length;
        assert!(h <= exact && h > x.dist(g) + 20.0, "{h}, exact {exact}");
        // On the goal's side it is the straight line.
        let y = Point::new(25.0, 10.0);
        assert_eq!(rooms.bound(&w, None, y), y.dist(g));
    }
}
