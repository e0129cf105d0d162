//! The exact shortest path among obstacles with straight sides grown by the robot radius ρ
//! (the blocked cells of an occupancy grid, polygons with holes): lines tangent to, and arcs
//! around, the circles of radius ρ at the convex corners of the obstacles, the only places a
//! taut path can bend.
//!
//! Each convex corner carries an arc: the grown obstacle's rounded corner, facing away from
//! it, from the outward normal of one side to that of the other (a quarter circle at a convex
//! corner of the blocked cells: both cells beside it across the corner's two edges free; at a
//! polygon's vertex, the turn of its boundary there). A shortest path between two free points is a chain of tangent segments between
//! such arcs (and the two points), with arcs along them where it turns, each turning the way
//! the arc curves. The search is Dijkstra's over arrivals on the arcs (A*, with the straight
//! distance to the goal as the estimate), the departures of a corner built when the corner is
//! first reached: every tangent to another corner's arc, or to the goal, whose ends lie on the
//! two arcs and whose segment is free. Arcs and segments are checked exactly against the
//! rounded squares of every other cell.
//!
//! Disks beside the map (sensor nodes, circular obstacles: [`map_shortest_path`]) join the
//! search as corners whose arc is their whole circle, of their own radius; a tangent joins
//! two circles of any radii, and a turn on a disk is taken modulo a full circle.
//!
//! Cost: O(k n) tangents and segment queries for the k corners the search reaches of the n of
//! the map; meant for maps of up to a few thousand convex corners (the MovingAI benchmark
//! maps), with a time limit beyond.

use super::node::Queued;
use super::{SearchStats, ShortestPath};
use crate::geometry::CircleArc;
use crate::geometry::{Point, Real};
use crate::path::Piece;
use crate::planners::Status;
use crate::world::{CellWorld, CollisionChecker, MapWorld, PolygonWorld};
use std::collections::{BinaryHeap, HashMap};
use std::f64::consts::{FRAC_PI_2, TAU};
use std::time::Instant;

/// A convex corner: the centre of its circle, the circle's radius and the angles its arc
/// spans, `[lo, lo + span]` (radians, `span` in `(0, π)`). A disk among the obstacles is a
/// corner whose arc is its whole circle (`span` 2π, see [`Corner::round`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Corner {
    p: Point,
    r: Real,
    lo: Real,
    span: Real,
}

impl Corner {
    /// Whether the arc is a whole circle (a disk's), so that a turn on it may pass angle 0.
    fn round(&self) -> bool {
        self.span >= TAU
    }

    /// The turn (radians, ≥ 0) from angle `from` to angle `to` of the arc, turning with
    /// orientation `s`; `None` against it. On a whole circle a turn is taken modulo a full
    /// one (a shortest path never loops round a disk).
    fn turn(&self, from: Real, to: Real, s: i8) -> Option<Real> {
        let t = (to - from) * Real::from(s);
        if self.round() {
            let t = t.rem_euclid(TAU);
            Some(if t > TAU - 1e-12 { 0.0 } else { t })
        } else {
            (t >= -1e-12).then_some(t.max(0.0))
        }
    }
}

/// What the corner search asks of a world of grown obstacles with straight sides.
pub(crate) trait CornerWorld: CollisionChecker + Sized {
    /// How far the obstacles are grown (ρ > 0).
    fn radius(&self) -> Real;
    /// The same obstacles grown by `margin` more.
    fn grown(&self, margin: Real) -> Self;
    /// The convex corners of the obstacles (and its disks, as whole circles).
    fn convex_corners(&self) -> Vec<Corner>;
    /// The smallest radius of the corners' circles that is not 0 (ρ unless the world has
    /// disks and ρ is 0): the scale of the hair the search's own tangents are checked with.
    fn least_radius(&self) -> Real {
        self.radius()
    }
    /// Whether the arc of centre `c`, radius `rho`, from angle `lo` to `hi` (`lo <= hi`)
    /// keeps at least this world's radius from every obstacle (bounds aside).
    fn arc_clear(&self, c: Point, rho: Real, lo: Real, hi: Real) -> bool;
}

impl CornerWorld for CellWorld {
    fn radius(&self) -> Real {
        CellWorld::radius(self)
    }
    fn grown(&self, margin: Real) -> Self {
        CellWorld::grown(self, margin)
    }
    fn convex_corners(&self) -> Vec<Corner> {
        corners(self)
    }
    fn arc_clear(&self, c: Point, rho: Real, lo: Real, hi: Real) -> bool {
        CellWorld::arc_clear(self, c, rho, lo, hi)
    }
}

impl CornerWorld for PolygonWorld {
    fn radius(&self) -> Real {
        PolygonWorld::radius(self)
    }
    fn grown(&self, margin: Real) -> Self {
        PolygonWorld::grown(self, margin)
    }
    /// The vertices where the boundary turns toward the obstacle (its inside on the side it
    /// turns to), each with the arc between its sides' outward normals.
    fn convex_corners(&self) -> Vec<Corner> {
        let mut out = Vec::new();
        for poly in self.map().polygons() {
            for (k, ring) in poly.rings().enumerate() {
                let n = ring.len();
                let area2: Real = (0..n).map(|i| ring[i].cross(ring[(i + 1) % n])).sum();
                // Whether the obstacle lies to the left of the ring's direction.
                let left = (k == 0) == (area2 > 0.0);
                for i in 0..n {
                    let (u, v, w) = (ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]);
                    let (e1, e2) = (v - u, w - v);
                    let turn = e1.cross(e2).atan2(e1.dot(e2));
                    let side = if left { 1.0 } else { -1.0 };
                    if turn * side <= 0.0 {
                        continue;
                    }
                    // Outward normals: to the right of the direction when the obstacle is on
                    // the left. The arc runs counter-clockwise from one normal to the other.
                    let out_n = |e: Point| if left { -e.perp() } else { e.perp() };
                    let from = if left { out_n(e1) } else { out_n(e2) };
                    out.push(Corner {
                        p: v,
                        r: self.radius(),
                        lo: angle(from),
                        span: turn.abs(),
                    });
                }
            }
        }
        out
    }
    fn arc_clear(&self, c: Point, rho: Real, lo: Real, hi: Real) -> bool {
        PolygonWorld::arc_clear(self, c, rho, lo, hi)
    }
}

/// The grid's cells and the polygons of a world with disks beside them (or both kinds of
/// map): the corners of each, and every disk as a whole circle, checked against all.
impl CornerWorld for MapWorld {
    fn radius(&self) -> Real {
        self.cells()
            .map(CellWorld::radius)
            .or_else(|| self.polygons().map(PolygonWorld::radius))
            .unwrap_or(0.0)
    }
    fn least_radius(&self) -> Real {
        let rho = CornerWorld::radius(self);
        let least = self.disks().disks().iter().map(|d| d.radius).chain([rho]);
        let least = least.filter(|&r| r > 0.0).fold(Real::INFINITY, Real::min);
        if least.is_finite() {
            least
        } else {
            0.0
        }
    }
    fn grown(&self, margin: Real) -> Self {
        MapWorld::grown(self, margin)
    }
    fn convex_corners(&self) -> Vec<Corner> {
        let mut out = self.cells().map_or_else(Vec::new, corners);
        if let Some(p) = self.polygons() {
            out.extend(p.convex_corners());
        }
        out.extend(
            self.disks()
                .disks()
                .iter()
                .filter(|d| d.radius > 0.0)
                .map(|d| Corner {
                    p: d.center,
                    r: d.radius,
                    lo: 0.0,
                    span: TAU,
                }),
        );
        out
    }
    fn arc_clear(&self, c: Point, rho: Real, lo: Real, hi: Real) -> bool {
        self.cells().is_none_or(|w| w.arc_clear(c, rho, lo, hi))
            && self.polygons().is_none_or(|w| w.arc_clear(c, rho, lo, hi))
            && !self.disks().arc_enters(&CircleArc::new(c, rho, lo, hi))
    }
}

/// Where a tangent ends: a corner's arc (with the orientation the path turns on it: +1
/// counter-clockwise, -1 clockwise), or the goal.
#[derive(Clone, Copy, Debug, PartialEq)]
enum End {
    Arc { k: usize, s: i8, theta: Real },
    Goal,
}

/// A free tangent from a corner (leaving with orientation `s`, at angle `theta`) to `to`.
#[derive(Clone, Copy, Debug)]
struct Departure {
    s: i8,
    theta: Real,
    to: End,
    len: Real,
}

/// A search node: where the path arrives (the start, or on a corner's arc), and how it got
/// there.
#[derive(Clone, Copy, Debug)]
struct Arrival {
    at: End,
    point: Point,
    cost: Real,
    parent: Option<usize>,
}

/// The convex corners of the blocked region of `w`'s grid.
fn corners(w: &CellWorld) -> Vec<Corner> {
    let g = w.grid();
    let mut out = Vec::new();
    let blocked = |c: i64, r: i64| c >= 0 && r >= 0 && g.is_blocked(c as usize, r as usize);
    for r in 0..g.height() as i64 {
        for c in 0..g.width() as i64 {
            if !blocked(c, r) {
                continue;
            }
            for (dx, dy, q) in [(1i64, 1i64, 0u8), (0, 1, 1), (0, 0, 2), (1, 0, 3)] {
                let (sx, sy) = (2 * dx - 1, 2 * dy - 1);
                if !blocked(c + sx, r) && !blocked(c, r + sy) {
                    let b = g.cell_box(c as usize, r as usize);
                    let p = Point::new(
                        if dx == 1 { b.max.x } else { b.min.x },
                        if dy == 1 { b.max.y } else { b.min.y },
                    );
                    let lo = Real::from(q) * FRAC_PI_2;
                    out.push(Corner {
                        p,
                        r: w.radius(),
                        lo,
                        span: FRAC_PI_2,
                    });
                }
            }
        }
    }
    out
}

/// The tangent from a circle of signed radius `sa·ra` at `a` to one of signed radius
/// `sb·rb` at `b` (a point when its sign is 0; +1 keeps the centre on the path's left): its
/// two ends and the line's unit normal `n`, or `None` when the circles are too close for it.
/// The ends are `a - n·sa·ra` and `b - n·sb·rb`, so the direction from a circle's centre to
/// its end is `-n·s` exactly (no cancellation when a radius is tiny beside the coordinates).
fn tangent_normal(
    (a, sa, ra): (Point, i8, Real),
    (b, sb, rb): (Point, i8, Real),
) -> Option<(Point, Point, Point)> {
    let d = b - a;
    let len = d.norm();
    if len == 0.0 {
        return None;
    }
    let (ra, rb) = (Real::from(sa) * ra, Real::from(sb) * rb);
    let k = (rb - ra) / len;
    if k.abs() > 1.0 {
        return None;
    }
    let e = d / len;
    let n = e * k + e.perp() * (1.0 - k * k).sqrt();
    Some((a - n * ra, b - n * rb, n))
}

/// The angle of `v` in `[0, 2π)`.
fn angle(v: Point) -> Real {
    let t = v.y.atan2(v.x);
    if t < 0.0 {
        t + TAU
    } else {
        t
    }
}

/// `theta` as an angle of the corner's span `[lo, lo + span]` (within a hair), or `None`.
fn in_span(theta: Real, c: &Corner) -> Option<Real> {
    let eps = 1e-12;
    for t in [theta, theta + TAU, theta - TAU, theta + 2.0 * TAU] {
        if t >= c.lo - eps && t <= c.lo + c.span + eps {
            return Some(t.clamp(c.lo, c.lo + c.span));
        }
    }
    None
}

struct Search<W> {
    /// The obstacles grown by a hair less than ρ: tangent pieces touch their own corner's
    /// circle.
    check: W,
    corners: Vec<Corner>,
    goal: Point,
    departures: HashMap<usize, Vec<Departure>>,
    stats: SearchStats,
}

impl<W: CornerWorld> Search<W> {
    fn segment_free(&mut self, a: Point, b: Point) -> bool {
        self.stats.segment_checks += 1;
        self.check.segment_free(a, b)
    }

    /// Free tangents from point `a` (sign 0) or corner `from` (sign `sa`) to every corner's
    /// arc and to the goal.
    fn tangents_from(&mut self, a: Point, from: Option<(usize, i8)>) -> Vec<Departure> {
        let sa = from.map_or(0, |f| f.1);
        let ra = from.map_or(0.0, |f| self.corners[f.0].r);
        let mut out = Vec::new();
        let mut push = |me: &mut Self, ta: Point, to: End, tb: Point, n: Point| {
            if let Some((k, _)) = from {
                let c = me.corners[k];
                let Some(theta) = in_span(angle(n * -Real::from(sa)), &c) else {
                    return;
                };
                if me.segment_free(ta, tb) {
                    out.push(Departure {
                        s: sa,
                        theta,
                        to,
                        len: ta.dist(tb),
                    });
                }
            } else if me.segment_free(ta, tb) {
                out.push(Departure {
                    s: 0,
                    theta: 0.0,
                    to,
                    len: ta.dist(tb),
                });
            }
        };
        if let Some((ta, tb, n)) = tangent_normal((a, sa, ra), (self.goal, 0, 0.0)) {
            push(self, ta, End::Goal, tb, n);
        }
        for j in 0..self.corners.len() {
            if from.is_some_and(|f| f.0 == j) {
                continue;
            }
            let cj = self.corners[j];
            for sb in [1i8, -1] {
                let Some((ta, tb, n)) = tangent_normal((a, sa, ra), (cj.p, sb, cj.r)) else {
                    continue;
                };
                let Some(theta) = in_span(angle(n * -Real::from(sb)), &cj) else {
                    continue;
                };
                push(self, ta, End::Arc { k: j, s: sb, theta }, tb, n);
            }
        }
        out
    }

    fn departures_of(&mut self, k: usize) -> &[Departure] {
        if !self.departures.contains_key(&k) {
            let p = self.corners[k].p;
            let mut all = self.tangents_from(p, Some((k, 1)));
            all.extend(self.tangents_from(p, Some((k, -1))));
            self.departures.insert(k, all);
        }
        &self.departures[&k]
    }

    /// Whether the arc of corner `k` from angle `t0`, turning by `turn` with orientation
    /// `s`, is free of every other obstacle.
    fn arc_free(&self, k: usize, t0: Real, turn: Real, s: i8) -> bool {
        let c = self.corners[k];
        let t1 = t0 + Real::from(s) * turn;
        let (lo, hi) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
        hi - lo < 1e-15 || self.check.arc_clear(c.p, c.r, lo, hi)
    }
}

/// The exact shortest free path from `start` to `goal` among the grown cells of `world`.
pub fn grid_shortest_path(
    world: &CellWorld,
    start: Point,
    goal: Point,
    time_limit: Real,
) -> ShortestPath {
    corner_shortest_path(world, start, goal, time_limit)
}

/// The exact shortest free path from `start` to `goal` among the grown polygons of `world`.
pub fn polygon_shortest_path(
    world: &PolygonWorld,
    start: Point,
    goal: Point,
    time_limit: Real,
) -> ShortestPath {
    corner_shortest_path(world, start, goal, time_limit)
}

/// The exact shortest free path from `start` to `goal` in a world of disks beside a grid's
/// grown cells or grown polygons (or both): the disks' circles join the corners' arcs.
pub fn map_shortest_path(
    world: &MapWorld,
    start: Point,
    goal: Point,
    time_limit: Real,
) -> ShortestPath {
    corner_shortest_path(world, start, goal, time_limit)
}

fn corner_shortest_path<W: CornerWorld>(
    world: &W,
    start: Point,
    goal: Point,
    time_limit: Real,
) -> ShortestPath {
    let t0 = Instant::now();
    let mut out = ShortestPath {
        status: Status::Exact,
        pieces: Vec::new(),
        length: Real::INFINITY,
        polyline: Vec::new(),
        stats: SearchStats::default(),
        seconds: 0.0,
    };
    let rho = world.least_radius();
    // A hair less than ρ, and more than the rounding of the coordinates (a point robot's ρ is
    // a billionth of the map).
    let b = world.bounds();
    let scale = [b.min.x, b.min.y, b.max.x, b.max.y]
        .iter()
        .fold(1.0, |m: Real, v| m.max(v.abs()));
    let check = world.grown(-(rho * 1e-9).max((64.0 * Real::EPSILON * scale).min(0.5 * rho)));
    if !world.point_free(start) {
        out.status = Status::InvalidStart;
    } else if !world.point_free(goal) {
        out.status = Status::InvalidGoal;
    } else if start == goal || check.segment_free(start, goal) {
        out.pieces = vec![Piece::Line { a: start, b: goal }];
    } else {
        let mut s = Search {
            check,
            corners: world.convex_corners(),
            goal,
            departures: HashMap::new(),
            stats: SearchStats::default(),
        };
        match run(&mut s, start, t0, time_limit) {
            Ok(Some(pieces)) => out.pieces = pieces,
            Ok(None) => out.status = Status::NoPath,
            Err(()) => out.status = Status::Timeout,
        }
        out.stats = s.stats;
    }
    out.close(start, goal);
    out.seconds = t0.elapsed().as_secs_f64();
    out
}

fn run<W: CornerWorld>(
    s: &mut Search<W>,
    start: Point,
    t0: Instant,
    time_limit: Real,
) -> Result<Option<Vec<Piece>>, ()> {
    let goal = s.goal;
    let mut nodes = vec![Arrival {
        at: End::Goal,
        point: start,
        cost: 0.0,
        parent: None,
    }];
    let mut heap = BinaryHeap::new();
    // Best cost of each arrival, keyed by corner, orientation and angle.
    let mut best: HashMap<(usize, i8, u64), Real> = HashMap::new();
    let push = |nodes: &mut Vec<Arrival>,
                heap: &mut BinaryHeap<Queued<usize>>,
                best: &mut HashMap<(usize, i8, u64), Real>,
                a: Arrival| {
        if let End::Arc { k, s, theta } = a.at {
            let key = (k, s, theta.to_bits());
            if best.get(&key).is_some_and(|&c| c <= a.cost) {
                return;
            }
            best.insert(key, a.cost);
        }
        nodes.push(a);
        heap.push(Queued(a.cost + a.point.dist(goal), nodes.len() - 1));
    };
    for d in s.tangents_from(start, None) {
        let point = end_point(s, d.to, goal);
        let a = Arrival {
            at: d.to,
            point,
            cost: d.len,
            parent: Some(0),
        };
        push(&mut nodes, &mut heap, &mut best, a);
    }
    let mut done = vec![false; 0];
    while let Some(Queued(_, i)) = heap.pop() {
        if crate::cancel::requested() || t0.elapsed().as_secs_f64() > time_limit {
            return Err(());
        }
        if done.len() <= i {
            done.resize(nodes.len().max(i + 1), false);
        }
        if done[i] {
            continue;
        }
        done[i] = true;
        s.stats.expanded += 1;
        let a = nodes[i];
        let (k, sa, ta) = match a.at {
            End::Goal => return Ok(Some(pieces(s, &nodes, i, start))),
            End::Arc { k, s, theta } => (k, s, theta),
        };
        if let End::Arc {
            k: kk,
            s: ss,
            theta: tt,
        } = a.at
        {
            if best
                .get(&(kk, ss, tt.to_bits()))
                .is_some_and(|&c| c < a.cost)
            {
                continue;
            }
        }
        let deps: Vec<Departure> = s.departures_of(k).to_vec();
        for d in deps {
            if d.s != sa {
                continue;
            }
            // The arc turns the way the path does: counter-clockwise up, clockwise down.
            let Some(turn) = s.corners[k].turn(ta, d.theta, sa) else {
                continue;
            };
            if !s.arc_free(k, ta, turn, sa) {
                continue;
            }
            let cost = a.cost + s.corners[k].r * turn + d.len;
            let point = end_point(s, d.to, goal);
            let next = Arrival {
                at: d.to,
                point,
                cost,
                parent: Some(i),
            };
            push(&mut nodes, &mut heap, &mut best, next);
        }
    }
    Ok(None)
}

fn end_point<W>(s: &Search<W>, e: End, goal: Point) -> Point {
    match e {
        End::Goal => goal,
        End::Arc { k, theta, .. } => {
            let c = s.corners[k];
            c.p + Point::new(theta.cos(), theta.sin()) * c.r
        }
    }
}

/// The lines and arcs of the chain ending at node `last`, each piece starting where the one
/// before ends.
fn pieces<W>(s: &Search<W>, nodes: &[Arrival], last: usize, start: Point) -> Vec<Piece> {
    let mut chain = vec![last];
    while let Some(p) = nodes[*chain.last().unwrap()].parent {
        chain.push(p);
    }
    chain.reverse();
    let mut out = Vec::new();
    let mut at = start;
    for w in chain.windows(2) {
        let next = nodes[w[1]];
        // Leaving the previous arc: find the departure's angle from the point the line
        // starts at, which is where the arc ends.
        let leave = line_start(s, &nodes[w[0]], &next);
        if let (End::Arc { k, s: sa, theta }, Some(t1)) = (nodes[w[0]].at, leave.1) {
            let c = s.corners[k];
            // Round a whole circle the way the path turns, past angle 0 if need be.
            let t1 = if c.round() {
                theta + Real::from(sa) * c.turn(theta, t1, sa).unwrap_or(0.0)
            } else {
                t1
            };
            if (t1 - theta).abs() > 0.0 {
                out.push(Piece::Arc {
                    center: c.p,
                    radius: c.r,
                    start_angle: theta,
                    end_angle: t1,
                });
            }
            at = leave.0;
        }
        out.push(Piece::Line {
            a: at,
            b: next.point,
        });
        at = next.point;
    }
    out
}

/// Where the line from arrival `from` to arrival `to` starts, and its angle on `from`'s arc.
fn line_start<W>(s: &Search<W>, from: &Arrival, to: &Arrival) -> (Point, Option<Real>) {
    match from.at {
        End::Goal => (from.point, None),
        End::Arc { k, s: sa, .. } => {
            let c = s.corners[k];
            let (target, sb, rb) = match to.at {
                End::Goal => (to.point, 0, 0.0),
                End::Arc { k: j, s: sb, .. } => (s.corners[j].p, sb, s.corners[j].r),
            };
            let (ta, _, n) = tangent_normal((c.p, sa, c.r), (target, sb, rb))
                .expect("a tangent the search used");
            let theta = in_span(angle(n * -Real::from(sa)), &s.corners[k]).expect("on the arc");
            (ta, Some(theta))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;
    use crate::world::OccupancyGrid;
    use std::f64::consts::PI;
    use std::sync::Arc;

    fn world(g: OccupancyGrid, rho: Real) -> CellWorld {
        let bounds = g.extent().inflate(-rho);
        CellWorld::new(Arc::new(g), rho, bounds)
    }

    /// The shortest path over a dense visibility graph: start, goal, and 48 points on a circle
    /// a little wider than each corner's (so that its chords stay outside the circle), every
    /// free pair joined. Never shorter than the exact path, and longer by at most the chords'
    /// excess.
    fn brute<W: CornerWorld>(w: &W, s: Point, g: Point) -> Real {
        let n = 48;
        let mut pts = vec![s, g];
        for c in w.convex_corners() {
            // At least a millionth of a metre: a point robot's circles are below the rounding
            // of segments between their points.
            let wide = (c.r / (PI / n as Real).cos() * (1.0 + 1e-9)).max(1e-6);
            for i in 0..n {
                let t = TAU * i as Real / n as Real;
                let p = c.p + Point::new(t.cos(), t.sin()) * wide;
                if w.point_free(p) {
                    pts.push(p);
                }
            }
        }
        let m = pts.len();
        let mut dist = vec![Real::INFINITY; m];
        let mut done = vec![false; m];
        dist[0] = 0.0;
        for _ in 0..m {
            let Some(i) = (0..m)
                .filter(|&i| !done[i])
                .min_by(|&a, &b| dist[a].total_cmp(&dist[b]))
            else {
                break;
            };
            if dist[i].is_infinite() {
                break;
            }
            done[i] = true;
            for j in 0..m {
                if !done[j] && w.segment_free(pts[i], pts[j]) {
                    dist[j] = dist[j].min(dist[i] + pts[i].dist(pts[j]));
                }
            }
        }
        dist[1]
    }

    fn check_pieces<W: CornerWorld>(w: &W, p: &ShortestPath, s: Point, g: Point) {
        assert_eq!(p.pieces.first().unwrap().start(), s);
        assert!(p.pieces.last().unwrap().end().dist(g) < 1e-12);
        for win in p.pieces.windows(2) {
            assert!(win[0].end().dist(win[1].start()) < 1e-9, "{:?}", win);
        }
        let rho = w.radius();
        let loose = w.grown(-rho * 1e-6 - 1e-12);
        for piece in &p.pieces {
            for i in 0..=200 {
                let q = piece.eval(i as Real / 200.0);
                assert!(loose.point_free(q), "{q:?} of {piece:?}");
            }
        }
    }

    #[test]
    fn around_one_block_the_path_is_the_analytic_one() {
        // A 2 x 2 block in the middle of a 10 x 10 map, grown by 0.5.
        let mut g = OccupancyGrid::new(10, 10, 1.0, Point::new(0.0, 0.0));
        for (c, r) in [(4, 4), (5, 4), (4, 5), (5, 5)] {
            g.set(c, r, true);
        }
        let w = world(g, 0.5);
        let (s, e) = (Point::new(1.0, 5.0), Point::new(9.0, 5.0));
        let p = grid_shortest_path(&w, s, e, 10.0);
        assert!(p.ok());
        check_pieces(&w, &p, s, e);
        // Over the top: tangents from each end to the circles at (4, 6) and (6, 6), the top side
        // between them, and the two arcs.
        let d = Point::new(3.0, 1.0);
        let tan = (d.norm2() - 0.25).sqrt();
        let to_tangent = d.y.atan2(d.x) + (0.5 / d.norm()).asin();
        let arc = 0.5 * (FRAC_PI_2 - (FRAC_PI_2 - to_tangent));
        let want = 2.0 * tan + 2.0 * arc + 2.0;
        assert!((p.length - want).abs() < 1e-9, "{} vs {want}", p.length);
    }

    #[test]
    fn on_random_grids_it_is_never_longer_than_a_dense_visibility_graph() {
        random_grids_against_the_graph(21, |rng| rng.range(0.05, 0.4));
    }

    #[test]
    fn a_point_robot_on_random_grids_gets_the_graph_s_paths() {
        // Radius 0: the cells are grown by a billionth of a side, and the search's check of
        // its own tangents shrinks them below that.
        random_grids_against_the_graph(22, |_| 0.0);
    }

    /// A grid of 3-8 x 3-8 cells of 1 m, each blocked with probability `p`.
    fn random_grid(rng: &mut Rng, p: Real) -> OccupancyGrid {
        let (wd, ht) = (
            3 + (rng.unit() * 6.0) as usize,
            3 + (rng.unit() * 6.0) as usize,
        );
        let mut g = OccupancyGrid::new(wd, ht, 1.0, Point::new(0.0, 0.0));
        for r in 0..ht {
            for c in 0..wd {
                if rng.unit() < p {
                    g.set(c, r, true);
                }
            }
        }
        g
    }

    /// Random grids of 3-8 x 3-8 cells (a quarter blocked), the robot radius from `radius`:
    /// the exact path is found whenever the dense graph finds one, never longer, and shorter
    /// by no more than the graph's chords.
    fn random_grids_against_the_graph(seed: u64, radius: impl Fn(&mut Rng) -> Real) {
        let mut rng = Rng::new(seed);
        let mut compared = 0;
        for _ in 0..160 {
            let g = random_grid(&mut rng, 0.25);
            let w = world(g, radius(&mut rng));
            let rho = w.radius();
            let ext = w.bounds();
            let (s, e) = (rng.point_in(ext), rng.point_in(ext));
            if !w.point_free(s) || !w.point_free(e) {
                continue;
            }
            let p = grid_shortest_path(&w, s, e, 10.0);
            let b = brute(&w, s, e);
            if b.is_infinite() {
                // Unreachable for the graph: the exact search must agree or find a tighter way.
                assert!(p.status == Status::NoPath || p.ok());
                continue;
            }
            assert!(p.ok(), "no path, but the graph found {b}");
            check_pieces(&w, &p, s, e);
            assert!(
                p.length <= b + 1e-9,
                "exact {} longer than the graph {b}",
                p.length
            );
            let wide = (rho / (PI / 48.0).cos()).max(1e-6);
            let slack = (wide - rho) * 4.0 * corners(&w).len() as Real;
            assert!(
                b <= p.length + slack + 1e-9,
                "graph {b} vs exact {}",
                p.length
            );
            compared += 1;
        }
        assert!(compared > 50, "{compared}");
    }

    /// A random world of polygons: stars (sometimes with a hole), boxes, and pairs of boxes
    /// sharing a side.
    fn polygon_world(rng: &mut Rng, rho: Real) -> PolygonWorld {
        use crate::world::{Polygon, PolygonMap};
        let mut polys = Vec::new();
        for _ in 0..1 + (rng.unit() * 5.0) as usize {
            let c = Point::new(rng.range(1.0, 9.0), rng.range(1.0, 9.0));
            let size = rng.range(0.5, 2.0);
            match (rng.unit() * 3.0) as usize {
                0 => {
                    let n = 3 + (rng.unit() * 5.0) as usize;
                    let shell: Vec<Point> = (0..n)
                        .map(|k| {
                            let t = (k as Real + rng.range(0.0, 0.7)) / n as Real * TAU;
                            c + Point::new(t.cos(), t.sin()) * (size * rng.range(0.6, 1.0))
                        })
                        .collect();
                    let hole: Vec<Point> = (0..4)
                        .map(|k| {
                            c + Point::new(0.0, 0.0).lerp(
                                Point::new(
                                    (-(k as Real) * FRAC_PI_2).cos(),
                                    (-(k as Real) * FRAC_PI_2).sin(),
                                ),
                                0.2 * size,
                            )
                        })
                        .collect();
                    let holes = if rng.unit() < 0.5 {
                        vec![hole]
                    } else {
                        Vec::new()
                    };
                    polys.push(Polygon::new(shell, holes));
                }
                k => {
                    let (w, h) = (size, rng.range(0.3, 2.0));
                    let bx = |x0: Real| {
                        vec![
                            Point::new(x0, c.y),
                            Point::new(x0 + w, c.y),
                            Point::new(x0 + w, c.y + h),
                            Point::new(x0, c.y + h),
                        ]
                    };
                    polys.push(Polygon::new(bx(c.x), Vec::new()));
                    if k == 2 {
                        polys.push(Polygon::new(bx(c.x + w), Vec::new()));
                    }
                }
            }
        }
        let ext = crate::geometry::Aabb::new(Point::new(0.0, 0.0), Point::new(10.0, 10.0));
        PolygonWorld::new(
            Arc::new(PolygonMap::new(polys)),
            rho,
            ext.inflate(-rho),
            ext,
        )
    }

    #[test]
    fn among_random_polygons_it_is_never_longer_than_a_dense_visibility_graph() {
        let mut rng = Rng::new(22);
        let mut compared = 0;
        for _ in 0..150 {
            let rho = if rng.unit() < 0.3 {
                0.0
            } else {
                rng.range(0.05, 0.4)
            };
            let w = polygon_world(&mut rng, rho);
            let ext = w.bounds();
            let (s, e) = (rng.point_in(ext), rng.point_in(ext));
            if !w.point_free(s) || !w.point_free(e) {
                continue;
            }
            let p = polygon_shortest_path(&w, s, e, 10.0);
            let b = brute(&w, s, e);
            if b.is_infinite() {
                assert!(p.status == Status::NoPath || p.ok());
                continue;
            }
            assert!(
                p.ok(),
                "no path ({:?}), but the graph found {b}; rho {rho}, {s:?} -> {e:?}, {:?}",
                p.status,
                w.map().polygons()
            );
            check_pieces(&w, &p, s, e);
            assert!(
                p.length <= b + 1e-9,
                "exact {} longer than the graph {b}: rho {rho} {s:?} {e:?} {:?}",
                p.length,
                w.map().polygons()
            );
            let slack = (1.0 / (PI / 48.0).cos() - 1.0)
                * w.radius()
                * 4.0
                * w.convex_corners().len() as Real
                + 4e-6 * w.convex_corners().len() as Real;
            assert!(
                b <= p.length + slack + 1e-7,
                "graph {b} vs exact {}",
                p.length
            );
            compared += 1;
        }
        assert!(compared > 50, "{compared}");
    }

    /// 1-4 disks of radius 0.2-1.2 somewhere in `ext` (already grown, as a world's are).
    fn random_disks(rng: &mut Rng, ext: crate::geometry::Aabb) -> Vec<crate::geometry::Disk> {
        (0..1 + (rng.unit() * 4.0) as usize)
            .map(|_| crate::geometry::Disk::new(rng.point_in(ext), rng.range(0.2, 1.2)))
            .collect()
    }

    /// Random worlds of disks beside a grid or polygons (`kind` 0 or 1): the exact path is
    /// found whenever the dense graph finds one, is free by dense sampling, never longer than
    /// the graph, shorter by no more than its chords, and never shorter than the exact path
    /// among the map alone or among the disks alone (the disk search of `search.rs`, which
    /// shares nothing with the corner search).
    fn mixed_worlds_against_the_graph(seed: u64, kind: u8) {
        use crate::world::DiskWorld;
        let mut rng = Rng::new(seed);
        let (mut compared, mut rounded) = (0, 0);
        for _ in 0..200 {
            let rho = if rng.unit() < 0.25 {
                0.0
            } else {
                rng.range(0.05, 0.4)
            };
            // The map is drawn twice from one seed: once beside the disks, once alone.
            let sub = (rng.unit() * 1e12) as u64;
            let draw = || {
                let mut r = Rng::new(sub);
                if kind == 0 {
                    let g = random_grid(&mut r, 0.2);
                    (Some(world(g, rho)), None)
                } else {
                    (None, Some(polygon_world(&mut r, rho)))
                }
            };
            let (cells, polys) = draw();
            let ext = cells
                .as_ref()
                .map_or_else(|| polys.as_ref().unwrap().bounds(), |c| c.bounds());
            let disks = random_disks(&mut rng, ext);
            let only_disks = DiskWorld::new(ext, disks.clone(), 0.0);
            let w = MapWorld::new(DiskWorld::new(ext, disks, 0.0), cells).with_polygons(polys);
            let (map_cells, map_polys) = draw();
            let (s, e) = (rng.point_in(ext), rng.point_in(ext));
            if !w.point_free(s) || !w.point_free(e) {
                continue;
            }
            let p = map_shortest_path(&w, s, e, 10.0);
            let b = brute(&w, s, e);
            if b.is_infinite() {
                assert!(p.status == Status::NoPath || p.ok());
                continue;
            }
            assert!(p.ok(), "no path ({:?}), but the graph found {b}", p.status);
            check_pieces(&w, &p, s, e);
            assert!(
                p.length <= b + 1e-9,
                "exact {} longer than the graph {b}",
                p.length
            );
            let corners = w.convex_corners();
            let slack: Real = corners
                .iter()
                .map(|c| {
                    let wide = (c.r / (PI / 48.0).cos() * (1.0 + 1e-9)).max(1e-6);
                    (wide - c.r) * (4.0 + c.span) + 4e-6
                })
                .sum();
            assert!(
                b <= p.length + slack + 1e-7,
                "graph {b} vs exact {}",
                p.length
            );
            let map_alone = match (&map_cells, &map_polys) {
                (Some(c), _) => grid_shortest_path(c, s, e, 10.0),
                (None, p) => polygon_shortest_path(p.as_ref().unwrap(), s, e, 10.0),
            };
            let disks_alone = super::super::shortest_path(&only_disks, s, e);
            for relaxed in [&map_alone, &disks_alone] {
                assert!(relaxed.ok(), "{:?}", relaxed.status);
                assert!(
                    relaxed.length <= p.length + 1e-9,
                    "fewer obstacles, longer path: {} vs {}",
                    relaxed.length,
                    p.length
                );
            }
            rounded += p
                .pieces
                .iter()
                .any(|q| matches!(q, Piece::Arc { radius, .. } if (radius - rho).abs() > 1e-12))
                as usize;
            compared += 1;
        }
        assert!(
            compared > 60 && rounded > 10,
            "{compared} compared, {rounded} round a disk"
        );
    }

    #[test]
    fn disks_beside_random_grids_get_the_graph_s_paths() {
        mixed_worlds_against_the_graph(31, 0);
    }

    #[test]
    fn disks_beside_random_polygons_get_the_graph_s_paths() {
        mixed_worlds_against_the_graph(32, 1);
    }

    #[test]
    fn an_arc_round_a_disk_does_not_pass_through_a_disk_on_its_rim() {
        // Small disks sit on the big one's rim, top and bottom: the way round either side
        // wraps the small disk too, as the disk search of search.rs finds.
        use crate::geometry::Disk;
        use crate::world::DiskWorld;
        let g = OccupancyGrid::new(10, 10, 1.0, Point::new(0.0, 0.0));
        let cells = world(g, 0.1);
        let ext = cells.bounds();
        let disks = vec![
            Disk::new(Point::new(5.0, 5.0), 1.0),
            Disk::new(Point::new(5.0, 6.0), 0.15),
            Disk::new(Point::new(5.0, 4.0), 0.15),
        ];
        let only = DiskWorld::new(ext, disks.clone(), 0.0);
        let w = MapWorld::new(DiskWorld::new(ext, disks, 0.0), Some(cells));
        let (s, e) = (Point::new(1.0, 5.0), Point::new(9.0, 5.0));
        let p = map_shortest_path(&w, s, e, 10.0);
        let q = super::super::shortest_path(&only, s, e);
        assert!(p.ok() && q.ok());
        check_pieces(&w, &p, s, e);
        assert!(
            (p.length - q.length).abs() < 1e-9,
            "{} vs {}",
            p.length,
            q.length
        );
        // Round the big disk alone the way would be shorter.
        let alone = DiskWorld::new(ext, vec![Disk::new(Point::new(5.0, 5.0), 1.0)], 0.0);
        assert!(super::super::shortest_path(&alone, s, e).length < p.length - 1e-3);
    }

    #[test]
    fn on_an_empty_grid_the_disks_path_is_the_disk_search_s() {
        // No blocked cell: the corner search among the disks alone must give the length of the
        // disk search of search.rs, a separate implementation (rims, rails, bounded passes).
        use crate::world::DiskWorld;
        let mut rng = Rng::new(33);
        let mut compared = 0;
        for _ in 0..300 {
            let rho = rng.range(0.05, 0.3);
            let g = OccupancyGrid::new(12, 9, 1.0, Point::new(0.0, 0.0));
            let cells = world(g, rho);
            let ext = cells.bounds();
            let disks: Vec<_> = (0..2 + (rng.unit() * 8.0) as usize)
                .map(|_| crate::geometry::Disk::new(rng.point_in(ext), rng.range(0.3, 1.5)))
                .collect();
            let only = DiskWorld::new(ext, disks.clone(), 0.0);
            let w = MapWorld::new(DiskWorld::new(ext, disks, 0.0), Some(cells));
            let (s, e) = (rng.point_in(ext), rng.point_in(ext));
            if !w.point_free(s) || !w.point_free(e) {
                continue;
            }
            let p = map_shortest_path(&w, s, e, 10.0);
            let q = super::super::shortest_path(&only, s, e);
            assert_eq!(p.ok(), q.ok(), "{:?} vs {:?}", p.status, q.status);
            if p.ok() {
                check_pieces(&w, &p, s, e);
                assert!(
                    (p.length - q.length).abs() < 1e-9 * (1.0 + q.length),
                    "corner search {} vs disk search {}",
                    p.length,
                    q.length
                );
                compared += 1;
            }
        }
        assert!(compared > 150, "{compared}");
    }
}
