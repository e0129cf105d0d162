//! Replanning from the node's current state: a lead-in along the current heading, then a plan
//! from the chosen planner (through [`crate::pipeline::plan`], so all post-processing applies), the
//! whole polyline smoothed again so that the junction meets R_min, checked in time against the
//! moving obstacles, and the conflicting obstacle's predicted positions added as inflated disks
//! until the plan is conflict-free (or the rounds run out).

use super::lead::Lead;
use super::motion::MovingObstacle;
use super::path_table::PathTable;
use super::timed::{first_conflict, Conflict, Margin, TimedPath};
use super::tracker::Pose;
use crate::geometry::{Point, Real};
use crate::path::Piece;
use crate::pipeline::ends::fit_headings;
use crate::pipeline::{self, Ends, PlannerConfig};
use crate::planners::Status;
use crate::postprocess::{smooth, PostConfig, SmoothMode, SmoothOptions};
use crate::world::{CollisionChecker, ObstacleSpec, Scenario, World};

/// A plan in force: the polyline it smooths, its pieces and their sampling.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The polyline smoothed (the node's position first).
    pub polyline: Vec<Point>,
    /// Arc length of each polyline vertex along the table (projections), metres.
    pub vertex_s: Vec<Real>,
    /// The sampled pieces.
    pub table: PathTable,
}

impl Plan {
    /// Pieces of the plan.
    pub fn pieces(&self) -> &[Piece] {
        &self.table.pieces
    }
}

/// Most disks one conflict adds to a replan's planning world.
const MAX_PREDICTED: usize = 200;

/// Everything a replan needs that does not change during a run.
pub struct Replanner<'a> {
    /// The static planning scenario: the robot radius grown by the tracking margin, no moving
    /// obstacles.
    pub base: Scenario,
    /// The static world with the true robot radius (for the node's clearance).
    pub real: World,
    /// The tracking margin in `base`, metres.
    pub track_margin: Real,
    /// Moving obstacles.
    pub obstacles: &'a [MovingObstacle],
    /// Resolved planner configuration.
    pub cfg: PlannerConfig,
    /// Resolved post-processing (its `min_turn_radius` is R_plan).
    pub post: PostConfig,
    /// Turning radius the plans are smoothed with, metres (>= R_min).
    pub r_plan: Real,
    /// The node's true R_min, metres.
    pub r_min: Real,
    /// The node's radius, metres.
    pub robot_radius: Real,
    /// Forward speed, m/s.
    pub speed: Real,
    /// Prediction horizon, seconds.
    pub horizon: Real,
    /// Margin around predicted obstacles.
    pub margin: Margin,
    /// Rounds of plan / check / add disks.
    pub rounds: usize,
    /// Planner calls allowed per replan.
    pub max_calls: u32,
    /// Predicted disks span `t_c ± window` ...
    pub window: Real,
    /// ... every `step` seconds.
    pub step: Real,
    /// Sampling of plans, metres.
    pub spacing: Real,
    /// Try a local detour first.
    pub detour: bool,
    /// The run's wall-clock limit: no planner call goes past it, and no round starts after.
    pub deadline: std::time::Instant,
}

/// What a replan did.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The new plan, if a conflict-free one was found.
    pub plan: Option<Plan>,
    /// `detour`, `full` or `none`.
    pub kind: &'static str,
    /// Planner calls made.
    pub planner_calls: u32,
    /// Rounds of conflict-driven disks.
    pub rounds: u32,
    /// Seconds spent inside the planner (search and its post-processing), of the total.
    pub planner_s: Real,
}

fn wrap(a: Real) -> Real {
    (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}

impl Replanner<'_> {
    /// The time check of a plan departing now.
    pub fn check(&self, table: &PathTable, s0: Real, now: Real) -> Option<Conflict> {
        let path = TimedPath {
            table,
            s0,
            depart: now,
            speed: self.speed,
        };
        first_conflict(
            &path,
            self.robot_radius,
            self.obstacles,
            now,
            self.horizon,
            self.margin,
        )
    }

    /// Predicted disks of obstacle `j` around the conflict time `tc`, as static obstacles.
    fn predicted(&self, j: usize, tc: Real, now: Real) -> Vec<(Point, Real)> {
        let o = &self.obstacles[j];
        if o.max_speed == 0.0 {
            return vec![(o.position(now), o.radius + self.margin.base + 1e-3)];
        }
        // At most MAX_PREDICTED disks: a longer step with disks grown to match covers the
        // same motion, so a fine step over a long window cannot flood the planning world.
        let step = self.step.max(2.0 * self.window / MAX_PREDICTED as Real);
        let mut out = Vec::new();
        let mut t = (tc - self.window).max(now);
        let t_end = tc + self.window;
        while t <= t_end + 1e-9 {
            let r = o.radius + self.margin.at(t - now) + o.max_speed * step / 2.0 + 1e-3;
            out.push((o.position(t), r));
            t += step;
        }
        out
    }

    /// The planning world: the static scenario plus the predicted disks (those covering the
    /// node or the goal left out: the time check still sees them). `keep_free[0]` is the node.
    fn world(&self, disks: &[(Point, Real)], keep_free: &[Point]) -> World {
        let mut s = self.base.clone();
        // The tracking error may have taken the node a little into the margin: plan with the
        // margin it still has (a little less), so that it can leave.
        let have = self.real.checker().clearance(keep_free[0]);
        if have < self.track_margin + 1e-3 {
            if let Some(robot) = &mut s.robot {
                robot.radius = self.robot_radius + (0.9 * have).clamp(0.0, self.track_margin);
            }
        }
        let rr = s.robot_radius();
        for &(c, r) in disks {
            if keep_free.iter().all(|p| p.dist(c) >= r + rr) {
                s.obstacles.push(ObstacleSpec::Circle {
                    center: c,
                    radius: r,
                });
            }
        }
        World::build(s).expect("the base scenario is valid and disks are finite")
    }

    /// One plan from `pose` to `target` (then along `tail`) in `world`: lead-in candidates
    /// along the heading, a plan from the lead-in's end, the whole polyline smoothed and the
    /// junction verified (leaves along the heading, every corner within R_min, pieces free).
    fn plan_once(
        &self,
        world: &World,
        pose: &Pose,
        target: Point,
        tail: &[Point],
        seed: u64,
        calls: &mut (u32, Real),
    ) -> Option<Plan> {
        let h = Point::new(pose.theta.cos(), pose.theta.sin());
        let r = self.r_plan;
        let to_target = target - pose.p;
        let side = if h.cross(to_target) >= 0.0 { 1.0 } else { -1.0 };
        let ahead = h.dot(to_target) >= 0.3 * to_target.norm();
        let mut leads: Vec<Lead> = vec![Lead::straight(pose, 2.0 * r)];
        if !ahead {
            leads.push(Lead::turn(pose, 3.0 * r, side));
        }
        leads.push(Lead::arc(pose, r, side, std::f64::consts::FRAC_PI_4));
        leads.push(Lead::arc(pose, r, side, std::f64::consts::FRAC_PI_2));
        leads.push(Lead::straight(pose, 6.0 * r));
        leads.push(Lead::arc(pose, r, -side, std::f64::consts::FRAC_PI_4));
        leads.push(Lead::arc(pose, r, -side, std::f64::consts::FRAC_PI_2));
        leads.push(Lead::arc(pose, r, side, std::f64::consts::PI));
        leads.push(Lead::arc(pose, r, -side, std::f64::consts::PI));
        let checker = world.checker();
        let opts = SmoothOptions {
            min_turn_radius: r,
            mode: if self.post.smoothing == SmoothMode::None {
                SmoothMode::Optimal
            } else {
                self.post.smoothing
            },
        };
        for lead in leads {
            if !lead.prefix.iter().all(|p| checker.piece_free(p))
                || lead
                    .poly
                    .windows(2)
                    .any(|w| !checker.segment_free(w[0], w[1]))
            {
                continue;
            }
            let left = self
                .deadline
                .saturating_duration_since(std::time::Instant::now())
                .as_secs_f64();
            if calls.0 >= self.max_calls || left <= 0.0 {
                return None;
            }
            let from = *lead.poly.last().expect("a lead-in has points");
            calls.0 += 1;
            let res = pipeline::plan(
                world,
                from,
                target,
                &self.cfg.with_time_left(left),
                &self.post,
                seed.wrapping_add(calls.0 as u64),
            );
            calls.1 += res.timing.total;
            if res.status != Status::Exact || res.path.polyline.len() < 2 {
                continue;
            }
            let mut poly = lead.poly.clone();
            poly.extend_from_slice(&res.path.polyline[1..]);
            poly.extend_from_slice(tail);
            let sm = smooth(checker, &poly, &opts);
            // Verify the junction, do not assume it: the smoothed part leaves where the lead-in
            // prefix ends, along its heading; every curvature within R_min.
            let leaves_tangent = sm.pieces.first().is_some_and(|p| {
                p.start().dist(lead.poly[0]) < 1e-9
                    && p.start_tangent()
                        .is_some_and(|t| wrap(t.y.atan2(t.x) - lead.heading).abs() < 1e-6)
            });
            if sm.curvature_ok && sm.max_curvature <= (1.0 + 1e-9) / self.r_min && leaves_tangent {
                let mut pieces = lead.prefix.clone();
                pieces.extend(sm.pieces);
                // A plan to the goal arrives along the goal's heading, when it has one.
                if let Some(yaw) = self.base.goal_yaw {
                    if pieces.last().is_some_and(|p| p.end() == self.base.goal) {
                        let ends = Ends {
                            start: pose.p,
                            goal: self.base.goal,
                            start_yaw: None,
                            goal_yaw: Some(yaw),
                        };
                        let tol = self.post.goal_yaw_tolerance;
                        match fit_headings(checker, &pieces, &ends, tol, r) {
                            Ok(fitted) => pieces = fitted,
                            Err(_) => continue,
                        }
                    }
                }
                let table = PathTable::new(&pieces, self.spacing);
                let mut polyline = lead
                    .prefix
                    .first()
                    .map(|_| vec![pose.p])
                    .unwrap_or_default();
                polyline.extend(poly);
                let vertex_s = vertex_arc_lengths(&table, &polyline);
                return Some(Plan {
                    polyline,
                    vertex_s,
                    table,
                });
            }
        }
        None
    }

    /// Replan from `pose` at time `now`, given the plan in force (for a detour) and the
    /// conflict that triggered the replan.
    pub fn replan(
        &self,
        pose: &Pose,
        now: Real,
        old: Option<(&Plan, Real)>,
        conflict: Option<Conflict>,
        seed: u64,
    ) -> Outcome {
        let goal = self.base.goal;
        let mut calls = (0, 0.0);
        let mut disks: Vec<(Point, Real)> = Vec::new();
        if let Some(c) = conflict {
            disks.extend(self.predicted(c.obstacle, c.t, now));
        }
        // A cheap local detour: rejoin the old plan at its first vertex well past the conflict
        // and keep the rest of its polyline (checked in time like any plan).
        if let (true, Some((plan, s_now)), Some(c)) = (self.detour, old, conflict) {
            let s_c = s_now + self.speed * (c.t - now);
            let clear = s_c
                + 2.0 * (self.obstacles[c.obstacle].radius + self.margin.at(c.t - now))
                + 4.0 * self.r_plan;
            if let Some(k) = plan.vertex_s.iter().position(|&s| s > clear) {
                if k + 1 < plan.polyline.len() {
                    let world = self.world(&disks, &[pose.p, plan.polyline[k]]);
                    if let Some(p) = self.plan_once(
                        &world,
                        pose,
                        plan.polyline[k],
                        &plan.polyline[k + 1..],
                        seed,
                        &mut calls,
                    ) {
                        if self.check(&p.table, 0.0, now).is_none() {
                            return Outcome {
                                plan: Some(p),
                                kind: "detour",
                                planner_calls: calls.0,
                                planner_s: calls.1,
                                rounds: 1,
                            };
                        }
                    }
                }
            }
        }
        let mut rounds = 0;
        for round in 0..self.rounds {
            if std::time::Instant::now() >= self.deadline {
                break;
            }
            rounds = round as u32 + 1;
            let world = self.world(&disks, &[pose.p, goal]);
            let Some(p) = self.plan_once(
                &world,
                pose,
                goal,
                &[],
                seed.wrapping_add(1000 * round as u64),
                &mut calls,
            ) else {
                break;
            };
            match self.check(&p.table, 0.0, now) {
                None => {
                    return Outcome {
                        plan: Some(p),
                        kind: "full",
                        planner_calls: calls.0,
                        planner_s: calls.1,
                        rounds: round as u32 + 1,
                    }
                }
                Some(c) => disks.extend(self.predicted(c.obstacle, c.t, now)),
            }
        }
        Outcome {
            plan: None,
            kind: "none",
            planner_calls: calls.0,
            planner_s: calls.1,
            rounds,
        }
    }
}

/// Arc length along `table` of each vertex of the polyline it smooths (the closest point,
/// searched forward from the previous vertex).
fn vertex_arc_lengths(table: &PathTable, poly: &[Point]) -> Vec<Real> {
    let mut s = 0.0;
    poly.iter()
        .map(|&v| {
            let pr = table.project(v, s, table.length());
            s = pr.s;
            s
        })
        .collect()
}
