//! The two ends of a plan: leaving the start along the robot's heading and arriving along the
//! goal's (shortest Dubins pieces joined to the smoothed path), the goal region, and the
//! path's measured clearance.
//!
//! # Headings
//!
//! The smoothed path is G1 and keeps R_min, but it leaves the start in the direction of its
//! first line, whatever way the robot faces. With a start yaw, the path is replaced up to a
//! join point `q` on it by a Dubins path (arcs of radius R_min and a line) from the start pose
//! to the pose of the path at `q`, its tangent there: the result is G1 at `q` and its curvature
//! stays within 1 / R_min. Join points are tried along the whole path (every piece's ends and
//! evenly spaced points between) with each of the six Dubins words, best total length first,
//! and the first whose pieces are free is kept. The goal yaw is met the same way from a join
//! point after the lead-in to the goal pose (with a heading tolerance, to goal headings spread
//! over it). A start yaw whose every candidate meets an obstacle is reported, not faked.

use crate::geometry::Segment;
use crate::geometry::{dubins_paths, DubinsPath, Point, Pose, QuadBezier, Real};
use crate::path::{pieces_length, Piece};
use crate::world::{CollisionChecker, MapWorld};
use std::f64::consts::PI;
use std::ops::ControlFlow;

/// Join points tried on a path: at most this many, spread by arc length.
const JOIN_POINTS: usize = 160;
/// Dubins candidates collision-checked before a lead-in or lead-out is given up.
const MAX_CHECKED: usize = 600;

/// Start and goal of a plan, each with the heading asked for, if any.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ends {
    /// Start, metres.
    pub start: Point,
    /// Goal, metres.
    pub goal: Point,
    /// Heading at the start, radians.
    pub start_yaw: Option<Real>,
    /// Heading at the goal, radians.
    pub goal_yaw: Option<Real>,
}

impl Ends {
    /// Two points, no headings.
    pub fn points(start: Point, goal: Point) -> Self {
        Ends {
            start,
            goal,
            start_yaw: None,
            goal_yaw: None,
        }
    }

    /// Whether either end asks for a heading.
    pub fn has_heading(&self) -> bool {
        self.start_yaw.is_some() || self.goal_yaw.is_some()
    }
}

/// The unit tangent of `piece` at parameter `t` (`None` where it is degenerate).
pub(crate) fn tangent_at(piece: &Piece, t: Real) -> Option<Point> {
    match piece {
        Piece::Line { a, b } => (*b - *a).normalized(),
        Piece::QuadBezier(q) => q.derivative(t).normalized().or_else(|| {
            if t < 0.5 {
                piece.start_tangent()
            } else {
                piece.end_tangent()
            }
        }),
        Piece::Arc {
            start_angle,
            end_angle,
            ..
        } => {
            let theta = start_angle + t * (end_angle - start_angle);
            let radial = Point::new(theta.cos(), theta.sin());
            let ccw = end_angle >= start_angle;
            Some(if ccw { radial.perp() } else { -radial.perp() })
        }
    }
}

/// `piece` cut at parameter `t`: the part before and the part after.
pub(crate) fn split(piece: &Piece, t: Real) -> (Piece, Piece) {
    match *piece {
        Piece::Line { a, b } => {
            let m = a.lerp(b, t);
            (Piece::Line { a, b: m }, Piece::Line { a: m, b })
        }
        Piece::QuadBezier(q) => {
            let a = q.p0.lerp(q.p1, t);
            let b = q.p1.lerp(q.p2, t);
            let m = a.lerp(b, t);
            (
                Piece::QuadBezier(QuadBezier::new(q.p0, a, m)),
                Piece::QuadBezier(QuadBezier::new(m, b, q.p2)),
            )
        }
        Piece::Arc {
            center,
            radius,
            start_angle,
            end_angle,
        } => {
            let mid = start_angle + t * (end_angle - start_angle);
            (
                Piece::Arc {
                    center,
                    radius,
                    start_angle,
                    end_angle: mid,
                },
                Piece::Arc {
                    center,
                    radius,
                    start_angle: mid,
                    end_angle,
                },
            )
        }
    }
}

/// A point of a chain of pieces: piece `index` at parameter `t`, `s` metres from the start.
#[derive(Clone, Copy, Debug)]
struct Join {
    index: usize,
    t: Real,
    s: Real,
    pose: Pose,
}

/// The join points tried on `pieces`: every piece's start and end, and points between, about
/// evenly spread by arc length.
fn join_points(pieces: &[Piece]) -> Vec<Join> {
    let total = pieces_length(pieces);
    let spacing = (total / JOIN_POINTS as Real).max(1e-9);
    let mut out = Vec::new();
    let mut s0 = 0.0;
    for (index, piece) in pieces.iter().enumerate() {
        let len = piece.length();
        let n = ((len / spacing).ceil() as usize).clamp(1, JOIN_POINTS);
        for k in 0..=n {
            let t = k as Real / n as Real;
            let Some(dir) = tangent_at(piece, t) else {
                continue;
            };
            // Arc length to the parameter: exact on lines and arcs, the Bézier's own below.
            let s = s0
                + match piece {
                    Piece::QuadBezier(q) => q.length_gauss(0.0, t),
                    _ => t * len,
                };
            out.push(Join {
                index,
                t,
                s,
                pose: Pose {
                    p: piece.eval(t),
                    yaw: dir.y.atan2(dir.x),
                },
            });
        }
        s0 += len;
    }
    out
}

/// The pieces of `pieces` after the join point.
fn after(pieces: &[Piece], j: &Join) -> Vec<Piece> {
    let mut out = Vec::with_capacity(pieces.len() - j.index);
    if j.t < 1.0 {
        out.push(if j.t > 0.0 {
            split(&pieces[j.index], j.t).1
        } else {
            pieces[j.index]
        });
    }
    out.extend_from_slice(&pieces[j.index + 1..]);
    out
}

/// The pieces of `pieces` before the join point.
fn before(pieces: &[Piece], j: &Join) -> Vec<Piece> {
    let mut out = pieces[..j.index].to_vec();
    if j.t > 0.0 {
        out.push(if j.t < 1.0 {
            split(&pieces[j.index], j.t).0
        } else {
            pieces[j.index]
        });
    }
    out
}

/// Whether every piece of a Dubins path is free.
fn dubins_free<C: CollisionChecker + ?Sized>(checker: &C, d: &DubinsPath) -> bool {
    d.pieces().iter().all(|p| checker.piece_free(p))
}

/// The shortest free of `candidates` (a total length, the Dubins path and what it joins),
/// checking at most [`MAX_CHECKED`] of them.
fn first_free<C: CollisionChecker + ?Sized, T>(
    checker: &C,
    mut candidates: Vec<(Real, DubinsPath, T)>,
) -> Option<(DubinsPath, T)> {
    candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
    candidates
        .into_iter()
        .take(MAX_CHECKED)
        .find(|(_, d, _)| dubins_free(checker, d))
        .map(|(_, d, t)| (d, t))
}

/// The goal headings a lead-out may arrive along: the yaw, and with a tolerance, headings
/// spread over it.
fn goal_headings(yaw: Real, tolerance: Real) -> Vec<Real> {
    if tolerance <= 0.0 {
        return vec![yaw];
    }
    let tol = tolerance.min(PI);
    [0.0, -0.5, 0.5, -1.0, 1.0]
        .iter()
        .map(|k| yaw + k * tol)
        .collect()
}

/// Why a heading could not be met.
#[derive(Clone, Debug, PartialEq)]
pub enum HeadingFailure {
    /// Every lead-in from the start pose meets an obstacle.
    Start,
    /// Every lead-out to the goal pose meets an obstacle.
    Goal,
}

impl HeadingFailure {
    /// One line, for the result's `reason`.
    pub fn reason(&self, r_min: Real) -> String {
        match self {
            HeadingFailure::Start => format!(
                "start yaw: every turn of radius {r_min} m (R_min) that leaves the start along its heading meets an obstacle before it reaches the path"
            ),
            HeadingFailure::Goal => format!(
                "goal yaw: every turn of radius {r_min} m (R_min) that arrives at the goal along its heading meets an obstacle"
            ),
        }
    }
}

/// `pieces` (a free, G1 path from `ends.start` to `ends.goal`) with a Dubins lead-in that
/// leaves along the start yaw and a lead-out that arrives along the goal yaw (within
/// `goal_tolerance`), each the shortest free one found, every piece checked in `checker`.
///
/// With both yaws the lead-out is also fitted first, on the path driven backwards (a curve
/// driven the other way, every heading turned by π, is as drivable), to the goal yaw itself
/// (which any tolerance admits); the Dubins curve from the start pose to the goal pose is a
/// third candidate, and the shortest free one is kept.
pub fn fit_headings<C: CollisionChecker + ?Sized>(
    checker: &C,
    pieces: &[Piece],
    ends: &Ends,
    goal_tolerance: Real,
    r_min: Real,
) -> Result<Vec<Piece>, HeadingFailure> {
    let forward = fit_in_order(checker, pieces, ends, goal_tolerance, r_min);
    let (Some(a), Some(b)) = (ends.start_yaw, ends.goal_yaw) else {
        return forward;
    };
    let flipped = Ends {
        start: ends.goal,
        goal: ends.start,
        start_yaw: Some(b + PI),
        goal_yaw: Some(a + PI),
    };
    let back = fit_in_order(checker, &reversed(pieces), &flipped, 0.0, r_min).map(|p| reversed(&p));
    // The Dubins curve from the start pose straight to the goal pose, when it is free.
    let from = Pose {
        p: ends.start,
        yaw: a,
    };
    let mut direct = Vec::new();
    for yaw in goal_headings(b, goal_tolerance) {
        let to = Pose { p: ends.goal, yaw };
        for d in dubins_paths(from, to, r_min) {
            direct.push((d.length(), d, ()));
        }
    }
    let direct = first_free(checker, direct).map(|(d, ())| d.pieces());
    let shortest = [forward.as_ref().ok(), back.as_ref().ok(), direct.as_ref()]
        .into_iter()
        .flatten()
        .min_by(|x, y| pieces_length(x).total_cmp(&pieces_length(y)))
        .cloned();
    match shortest {
        Some(p) => Ok(p),
        None => forward,
    }
}

/// The chain driven from its end to its start.
fn reversed(pieces: &[Piece]) -> Vec<Piece> {
    pieces
        .iter()
        .rev()
        .map(|p| match *p {
            Piece::Line { a, b } => Piece::Line { a: b, b: a },
            Piece::QuadBezier(q) => Piece::QuadBezier(QuadBezier::new(q.p2, q.p1, q.p0)),
            Piece::Arc {
                center,
                radius,
                start_angle,
                end_angle,
            } => Piece::Arc {
                center,
                radius,
                start_angle: end_angle,
                end_angle: start_angle,
            },
        })
        .collect()
}

/// [`fit_headings`] in one order: the lead-in first, then the lead-out on what follows it.
fn fit_in_order<C: CollisionChecker + ?Sized>(
    checker: &C,
    pieces: &[Piece],
    ends: &Ends,
    goal_tolerance: Real,
    r_min: Real,
) -> Result<Vec<Piece>, HeadingFailure> {
    let mut path = pieces.to_vec();
    // How many leading pieces are the lead-in's.
    let mut keep = 0;
    if let Some(yaw) = ends.start_yaw {
        let from = Pose { p: ends.start, yaw };
        let total = pieces_length(&path);
        let mut candidates = Vec::new();
        for j in join_points(&path) {
            for d in dubins_paths(from, j.pose, r_min) {
                candidates.push((d.length() + total - j.s, d, j));
            }
        }
        let (d, j) = first_free(checker, candidates).ok_or(HeadingFailure::Start)?;
        let mut out = d.pieces();
        keep = out.len();
        out.extend(after(&path, &j));
        path = out;
    }
    if let Some(yaw) = ends.goal_yaw {
        let mut candidates = Vec::new();
        // The lead-in's own pieces stay: join points only on the path after it.
        let (head, tail) = path.split_at(keep);
        let head_len = pieces_length(head);
        for goal_yaw in goal_headings(yaw, goal_tolerance) {
            let to = Pose {
                p: ends.goal,
                yaw: goal_yaw,
            };
            for j in join_points(tail) {
                for d in dubins_paths(j.pose, to, r_min) {
                    candidates.push((head_len + j.s + d.length(), d, j));
                }
            }
            if tail.is_empty() {
                let from = Pose {
                    p: head.last().map_or(ends.start, |p| p.end()),
                    yaw: head
                        .last()
                        .and_then(Piece::end_tangent)
                        .map_or(ends.start_yaw.unwrap_or(0.0), |t| t.y.atan2(t.x)),
                };
                for d in dubins_paths(from, to, r_min) {
                    let j = Join {
                        index: 0,
                        t: 0.0,
                        s: 0.0,
                        pose: from,
                    };
                    candidates.push((head_len + d.length(), d, j));
                }
            }
        }
        let tail = tail.to_vec();
        let (d, j) = first_free(checker, candidates).ok_or(HeadingFailure::Goal)?;
        let mut out = head.to_vec();
        if !tail.is_empty() {
            out.extend(before(&tail, &j));
        }
        out.extend(d.pieces());
        path = out;
    }
    Ok(path)
}

/// A plan whose start is its goal: nothing to drive (`None`) unless both ends have a yaw and
/// they differ, and then the shortest free Dubins loop from the start pose to the goal pose.
pub fn turn_in_place<C: CollisionChecker + ?Sized>(
    checker: &C,
    ends: &Ends,
    r_min: Real,
) -> Result<Option<Vec<Piece>>, HeadingFailure> {
    let (Some(a), Some(b)) = (ends.start_yaw, ends.goal_yaw) else {
        return Ok(None);
    };
    if angle_gap(a, b) <= 1e-12 {
        return Ok(None);
    }
    let from = Pose {
        p: ends.start,
        yaw: a,
    };
    let to = Pose {
        p: ends.goal,
        yaw: b,
    };
    dubins_paths(from, to, r_min)
        .into_iter()
        .find(|d| dubins_free(checker, d))
        .map(|d| Some(d.pieces()))
        .ok_or(HeadingFailure::Goal)
}

/// The path cut at its first point within `radius` of `goal` (with, when `yaw` is given, its
/// heading there within `tolerance` of it); unchanged when it has none before its end.
pub fn cut_at_goal(
    pieces: &[Piece],
    goal: Point,
    radius: Real,
    yaw: Option<Real>,
    tolerance: Real,
) -> Vec<Piece> {
    if radius <= 0.0 {
        return pieces.to_vec();
    }
    let inside = |piece: &Piece, t: Real| {
        piece.eval(t).dist(goal) <= radius
            && yaw.is_none_or(|y| {
                tangent_at(piece, t).is_some_and(|d| angle_gap(d.y.atan2(d.x), y) <= tolerance)
            })
    };
    for (i, piece) in pieces.iter().enumerate() {
        const STEPS: usize = 64;
        let mut prev = 0.0;
        if inside(piece, 0.0) {
            return pieces[..i]
                .iter()
                .copied()
                .chain(cut_empty(pieces, i))
                .collect();
        }
        for k in 1..=STEPS {
            let t = k as Real / STEPS as Real;
            if inside(piece, t) {
                // The first crossing between the last sample outside and this one.
                let (mut lo, mut hi) = (prev, t);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if inside(piece, mid) {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                let mut out = pieces[..i].to_vec();
                out.push(split(piece, hi).0);
                return out;
            }
            prev = t;
        }
    }
    pieces.to_vec()
}

/// The path ending at the start of piece `i`: a path of no pieces keeps one of length zero.
fn cut_empty(pieces: &[Piece], i: usize) -> Option<Piece> {
    (i == 0).then(|| {
        let a = pieces[0].start();
        Piece::Line { a, b: a }
    })
}

/// The unsigned difference of two angles, in [0, π].
pub fn angle_gap(a: Real, b: Real) -> Real {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

/// Heading of the path at its start and end, radians (`None` for a degenerate path).
pub fn end_headings(pieces: &[Piece]) -> (Option<Real>, Option<Real>) {
    let first = pieces.iter().find_map(Piece::start_tangent);
    let last = pieces.iter().rev().find_map(Piece::end_tangent);
    (first.map(|t| t.y.atan2(t.x)), last.map(|t| t.y.atan2(t.x)))
}

/// The path's smallest distance to the obstacles of `world`: exact to the disks (each piece's
/// distance to the centres of the disks near it, found through the disk grid), exact to a
/// grid's cells ([`crate::world::CellWorld::piece_distance`]), and to polygons to within
/// `tolerance` below ([`min_clearance`]).
pub fn path_clearance(world: &MapWorld, pieces: &[Piece], tolerance: Real) -> Real {
    let disks = world.disks();
    // An upper bound first (the ends of the pieces), which bounds the disks to look at.
    let mut best = pieces
        .iter()
        .flat_map(|p| [p.start(), p.end()])
        .map(|p| disks.obstacle_clearance(p))
        .fold(Real::INFINITY, Real::min);
    if best.is_finite() {
        for piece in pieces {
            let (bx, dist): (_, Box<dyn Fn(Point) -> Real>) = match piece {
                Piece::Line { a, b } => {
                    let s = Segment::new(*a, *b);
                    (s.aabb(), Box::new(move |c| s.dist_to_point(c)))
                }
                Piece::QuadBezier(q) => (q.aabb(), Box::new(move |c| q.dist_to_point(c))),
                Piece::Arc { .. } => {
                    let arc = piece.as_arc().expect("an arc piece");
                    (arc.aabb(), Box::new(move |c| arc.dist_to_point(c)))
                }
            };
            let all = disks.disks();
            let _ = disks.visit_near_box(&bx.inflate(best.max(0.0)), |id| {
                let d = &all[id as usize];
                best = best.min(dist(d.center) - d.radius);
                ControlFlow::Continue(())
            });
        }
    }
    if let Some(cells) = world.cells() {
        // Each piece exactly against the cells near it, searched only as far as the
        // clearance already reached.
        let r = cells.radius();
        for piece in pieces {
            best = best.min(cells.piece_distance(piece, best + r) - r);
        }
    }
    if let Some(polygons) = world.polygons() {
        best = best.min(min_clearance(polygons, pieces, tolerance));
    }
    best
}

/// The smallest distance of a free path to the obstacles
/// ([`CollisionChecker::obstacle_clearance`]); the value returned is a distance reached on
/// the path, at most `tolerance` metres above the smallest. Branch and bound on each piece:
/// the clearance is 1-Lipschitz along the arc length, and never negative on a free path, so a
/// value within `tolerance` of 0 ends the search.
pub fn min_clearance<C: CollisionChecker + ?Sized>(
    checker: &C,
    pieces: &[Piece],
    tolerance: Real,
) -> Real {
    let mut best = Real::INFINITY;
    for piece in pieces {
        let d0 = checker.obstacle_clearance(piece.start());
        let d1 = checker.obstacle_clearance(piece.end());
        best = best.min(d0).min(d1);
    }
    for piece in pieces {
        let len = piece.length();
        if len <= 0.0 {
            continue;
        }
        let mut stack = vec![(0.0, 1.0)];
        while let Some((t0, t1)) = stack.pop() {
            let tm = 0.5 * (t0 + t1);
            let d = checker.obstacle_clearance(piece.eval(tm));
            best = best.min(d);
            // The farthest point of the span from its middle, along the curve.
            let half = 0.5 * (t1 - t0) * speed_bound(piece, t0, t1, len);
            // A free path's clearance is not negative: once `best` is within the tolerance of
            // 0 nothing more can be found (a taut path along a wall would otherwise be split
            // into spans of the tolerance all along it).
            if d - half < best - tolerance && best > tolerance && half > 0.5 * tolerance {
                stack.push((t0, tm));
                stack.push((tm, t1));
            }
        }
    }
    best
}

/// An upper bound of the speed |dP/dt| of `piece` on `[t0, t1]` (`len` its length).
fn speed_bound(piece: &Piece, t0: Real, t1: Real, len: Real) -> Real {
    match piece {
        // The speed of a quadratic Bézier is the norm of a linear function: its largest value
        // on an interval is at an end.
        Piece::QuadBezier(q) => q.derivative(t0).norm().max(q.derivative(t1).norm()),
        _ => len,
    }
}
