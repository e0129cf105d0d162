//! The exact shortest path among the blocked cells of an occupancy grid grown by the robot
//! radius ρ: lines tangent to, and arcs around, the circles of radius ρ at the convex corners of
//! the blocked region, the only places a taut path can bend.
//!
//! Each convex corner of a blocked cell (both cells beside it across the corner's two edges
//! free) carries a quarter circle: the arc of the grown cell's rounded corner, facing away from
//! the cell. A shortest path between two free points is a chain of tangent segments between
//! such arcs (and the two points), with arcs along them where it turns, each turning the way
//! the arc curves. The search is Dijkstra's over arrivals on the arcs (A*, with the straight
//! distance to the goal as the estimate), the departures of a corner built when the corner is
//! first reached: every tangent to another corner's arc, or to the goal, whose ends lie on the
//! two arcs and whose segment is free. Arcs and segments are checked exactly against the
//! rounded squares of every other cell.
//!
//! Cost: O(k n) tangents and segment queries for the k corners the search reaches of the n of
//! the map; meant for maps of up to a few thousand convex corners (the MovingAI benchmark
//! maps), with a time limit beyond.

use super::{SearchStats, ShortestPath};
use crate::geometry::{Point, Real};
use crate::path::Piece;
use crate::planners::Status;
use crate::world::{CellWorld, CollisionChecker};
use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};
use std::f64::consts::{FRAC_PI_2, TAU};
use std::time::Instant;

/// A convex corner: the centre of its circle and the quadrant its arc spans
/// (`[q π/2, (q+1) π/2]`).
#[derive(Clone, Copy, Debug)]
struct Corner {
    p: Point,
    q: u8,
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

#[derive(PartialEq)]
struct Queued(Real, usize);
impl Eq for Queued {}
impl PartialOrd for Queued {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Queued {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
    }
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
                    out.push(Corner { p, q });
                }
            }
        }
    }
    out
}

/// The tangent from a circle of signed radius `sa·rho` at `a` to one of signed radius
/// `sb·rho` at `b` (a point when its sign is 0; +1 keeps the centre on the path's left): its
/// two ends, or `None` when the circles are too close for it.
fn tangent(a: Point, sa: i8, b: Point, sb: i8, rho: Real) -> Option<(Point, Point)> {
    let d = b - a;
    let len = d.norm();
    if len == 0.0 {
        return None;
    }
    let k = Real::from(sb - sa) * rho / len;
    if k.abs() > 1.0 {
        return None;
    }
    let e = d / len;
    let n = e * k + e.perp() * (1.0 - k * k).sqrt();
    Some((
        a - n * (Real::from(sa) * rho),
        b - n * (Real::from(sb) * rho),
    ))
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

/// `theta` as an angle of quadrant `q`'s span `[q π/2, (q+1) π/2]` (within a hair), or `None`.
fn in_quadrant(theta: Real, q: u8) -> Option<Real> {
    let lo = Real::from(q) * FRAC_PI_2;
    let eps = 1e-12;
    for t in [theta, theta + TAU, theta - TAU] {
        if t >= lo - eps && t <= lo + FRAC_PI_2 + eps {
            return Some(t.clamp(lo, lo + FRAC_PI_2));
        }
    }
    None
}

struct Search {
    /// The cells grown by a hair less than ρ: tangent pieces touch their own corner's circle.
    check: CellWorld,
    rho: Real,
    corners: Vec<Corner>,
    goal: Point,
    departures: HashMap<usize, Vec<Departure>>,
    stats: SearchStats,
}

impl Search {
    fn segment_free(&mut self, a: Point, b: Point) -> bool {
        self.stats.segment_checks += 1;
        self.check.segment_free(a, b)
    }

    /// Free tangents from point `a` (sign 0) or corner `from` (sign `sa`) to every corner's
    /// arc and to the goal.
    fn tangents_from(&mut self, a: Point, from: Option<(usize, i8)>) -> Vec<Departure> {
        let sa = from.map_or(0, |f| f.1);
        let mut out = Vec::new();
        let mut push = |me: &mut Self, ta: Point, to: End, tb: Point| {
            if let Some((k, _)) = from {
                let c = me.corners[k];
                let Some(theta) = in_quadrant(angle(ta - c.p), c.q) else {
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
        if let Some((ta, tb)) = tangent(a, sa, self.goal, 0, self.rho) {
            push(self, ta, End::Goal, tb);
        }
        for j in 0..self.corners.len() {
            if from.is_some_and(|f| f.0 == j) {
                continue;
            }
            let cj = self.corners[j];
            for sb in [1i8, -1] {
                let Some((ta, tb)) = tangent(a, sa, cj.p, sb, self.rho) else {
                    continue;
                };
                let Some(theta) = in_quadrant(angle(tb - cj.p), cj.q) else {
                    continue;
                };
                push(self, ta, End::Arc { k: j, s: sb, theta }, tb);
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

    /// Whether the arc of corner `k` from `t0` to `t1` (turning with `s`) is free of every
    /// other cell.
    fn arc_free(&self, k: usize, t0: Real, t1: Real) -> bool {
        let c = self.corners[k];
        let (lo, hi) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
        hi - lo < 1e-15 || self.check.arc_clear(c.p, self.rho, lo, hi)
    }
}

/// The exact shortest free path from `start` to `goal` among the grown cells of `world`.
pub fn grid_shortest_path(
    world: &CellWorld,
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
    let rho = world.radius();
    let check = world.grown(-rho * 1e-9);
    if !world.point_free(start) {
        out.status = Status::InvalidStart;
    } else if !world.point_free(goal) {
        out.status = Status::InvalidGoal;
    } else if start == goal || check.segment_free(start, goal) {
        out.pieces = vec![Piece::Line { a: start, b: goal }];
    } else {
        let mut s = Search {
            check,
            rho,
            corners: corners(world),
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

fn run(
    s: &mut Search,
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
                heap: &mut BinaryHeap<Queued>,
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
            let turn = (d.theta - ta) * Real::from(sa);
            if turn < -1e-12 || !s.arc_free(k, ta, d.theta) {
                continue;
            }
            let cost = a.cost + s.rho * turn.max(0.0) + d.len;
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

fn end_point(s: &Search, e: End, goal: Point) -> Point {
    match e {
        End::Goal => goal,
        End::Arc { k, theta, .. } => {
            let c = s.corners[k].p;
            c + Point::new(theta.cos(), theta.sin()) * s.rho
        }
    }
}

/// The lines and arcs of the chain ending at node `last`, each piece starting where the one
/// before ends.
fn pieces(s: &Search, nodes: &[Arrival], last: usize, start: Point) -> Vec<Piece> {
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
        if let (End::Arc { k, theta, .. }, Some(t1)) = (nodes[w[0]].at, leave.1) {
            if (t1 - theta).abs() > 0.0 {
                out.push(Piece::Arc {
                    center: s.corners[k].p,
                    radius: s.rho,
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
fn line_start(s: &Search, from: &Arrival, to: &Arrival) -> (Point, Option<Real>) {
    match from.at {
        End::Goal => (from.point, None),
        End::Arc { k, s: sa, .. } => {
            let c = s.corners[k].p;
            let sb = match to.at {
                End::Goal => 0,
                End::Arc { s, .. } => s,
            };
            let target = match to.at {
                End::Goal => to.point,
                End::Arc { k: j, .. } => s.corners[j].p,
            };
            let (ta, _) = tangent(c, sa, target, sb, s.rho).expect("a tangent the search used");
            let theta = in_quadrant(angle(ta - c), s.corners[k].q).expect("on the arc");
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
    fn brute(w: &CellWorld, s: Point, g: Point) -> Real {
        let n = 48;
        let rho = w.radius();
        let wide = rho / (PI / n as Real).cos() * (1.0 + 1e-9);
        let mut pts = vec![s, g];
        for c in corners(w) {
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

    fn check_pieces(w: &CellWorld, p: &ShortestPath, s: Point, g: Point) {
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
        let mut rng = Rng::new(21);
        let mut compared = 0;
        for _ in 0..160 {
            let (wd, ht) = (
                3 + (rng.unit() * 6.0) as usize,
                3 + (rng.unit() * 6.0) as usize,
            );
            let mut g = OccupancyGrid::new(wd, ht, 1.0, Point::new(0.0, 0.0));
            for r in 0..ht {
                for c in 0..wd {
                    if rng.unit() < 0.25 {
                        g.set(c, r, true);
                    }
                }
            }
            let rho = rng.range(0.05, 0.4);
            let w = world(g, rho);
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
            let slack = (1.0 / (PI / 48.0).cos() - 1.0) * rho * 4.0 * corners(&w).len() as Real;
            assert!(
                b <= p.length + slack + 1e-9,
                "graph {b} vs exact {}",
                p.length
            );
            compared += 1;
        }
        assert!(compared > 50, "{compared}");
    }
}
