//! One closed-loop run's state and its steps: the first plan, contacts, the end test, the
//! decision to keep, replan or stop, and the control applied.

use super::config::SimConfig;
use super::log::{Contact, PlanRecord, ReplanRecord, SimLog, SimOutcome, SIM_FORMAT};
use super::planning::{Drive, SimPlanning};
use super::replan::{Plan, Replanner};
use super::timed::clearance;
use super::tracker::{Pose, Sample, Tracker};
use crate::geometry::Real;
use crate::pipeline;
use crate::world::{CollisionChecker, Scenario, World};
use serde_json::Value;
use std::time::Instant;

/// A run in progress: its log so far, the plan in force and where along it the node is, and
/// whether (since when) it stands still.
pub(super) struct Run<'a> {
    pub(super) log: SimLog,
    rp: Replanner<'a>,
    plan: Option<Plan>,
    /// Arc length along the plan's table the tracker has reached, metres.
    s: Real,
    pub(super) stopped_since: Option<Real>,
    /// When to try a replan again while stopped.
    next_retry: Real,
    seed: u64,
    /// Seconds between retries while stopped.
    retry: Real,
    /// Whether the node touched each moving obstacle at the last sample.
    in_contact: Vec<bool>,
    /// Whether it touched a static obstacle at the last sample.
    in_static_contact: bool,
}

/// The static planning world of the run from `at`: the robot grown by the tracking margin,
/// or by the margin it has at `at` when that is less.
fn world_for(rp: &Replanner<'_>, at: crate::geometry::Point) -> World {
    let mut s = rp.base.clone();
    let have = rp.real.checker().clearance(at);
    if have < rp.track_margin + 1e-3 {
        if let Some(robot) = &mut s.robot {
            robot.radius = rp.robot_radius + (0.9 * have).clamp(0.0, rp.track_margin);
        }
    }
    World::build(s).expect("the base scenario is valid")
}

impl<'a> Run<'a> {
    pub(super) fn new(
        rp: Replanner<'a>,
        sim: &SimConfig,
        planning: &SimPlanning,
        drive: Drive,
        seed: u64,
    ) -> Self {
        let n = rp.obstacles.len();
        Run {
            log: SimLog {
                format: SIM_FORMAT,
                samples: Vec::new(),
                obstacle_positions: Vec::new(),
                replans: Vec::new(),
                outcome: SimOutcome::Stuck,
                min_clearance: Real::INFINITY,
                plans: Vec::new(),
                contacts: Vec::new(),
                stops: Vec::new(),
                config: sim.to_json(),
                planner_params: Value::Null,
                planner: planning.first.kind().name().to_string(),
                seed,
                driven_length: 0.0,
                time_to_goal: None,
                speed: drive.speed,
                max_angular_speed: drive.u_max,
                min_turn_radius: drive.r_min,
                plan_turn_radius: rp.r_plan,
                robot_radius: rp.robot_radius,
                dt: 1.0 / sim.control_hz,
                initial_plan_latency_s: 0.0,
                max_cross_track: 0.0,
            },
            rp,
            plan: None,
            s: 0.0,
            stopped_since: None,
            next_retry: 0.0,
            seed,
            retry: sim.retry_s,
            in_contact: vec![false; n],
            in_static_contact: false,
        }
    }

    /// The first plan: static, its heading the node's initial heading, then checked in time
    /// like any other (conflict-driven rounds from the start pose); from then on the replans'
    /// configurations apply. The start pose, or `None` when the run ends here (no static path:
    /// stuck at t = 0).
    pub(super) fn first_plan(
        &mut self,
        scenario: &Scenario,
        planning: &SimPlanning,
    ) -> Option<Pose> {
        let t0 = Instant::now();
        let first = pipeline::plan(
            &world_for(&self.rp, scenario.start),
            scenario.start,
            scenario.goal,
            &self.rp.cfg,
            &self.rp.post,
            self.seed,
        );
        self.log.planner_params = first.params.to_value();
        let pose = Pose {
            p: scenario.start,
            theta: scenario.start_yaw.unwrap_or_else(|| {
                first
                    .path
                    .pieces
                    .first()
                    .and_then(|p| p.start_tangent())
                    .map_or(0.0, |t| t.y.atan2(t.x))
            }),
        };
        if first.ok() {
            let out = self.rp.replan(&pose, 0.0, None, None, self.seed);
            self.log.initial_plan_latency_s = t0.elapsed().as_secs_f64();
            if let Some(p) = out.plan {
                self.adopt(p, 0.0);
            }
        }
        self.rp.cfg = planning.replan.clone();
        self.rp.post = planning.replan_post.clone();
        if self.plan.is_none() {
            self.log.initial_plan_latency_s = t0.elapsed().as_secs_f64();
            if !first.ok() {
                self.log.outcome = SimOutcome::Stuck;
                self.record(&pose, 0.0, 0.0);
                return None;
            }
            self.stopped_since = Some(0.0);
            self.next_retry = self.retry;
        }
        Some(pose)
    }

    /// Record the contacts that begin at this sample and the clearance; whether the node ran
    /// into something it could have avoided.
    pub(super) fn contacts(&mut self, world: &World, pose: &Pose, t: Real) -> bool {
        let stopped = self.stopped_since.is_some();
        let static_clear = world.checker().clearance(pose.p);
        let mut clear = static_clear;
        let mut hit = false;
        let rr = self.rp.robot_radius;
        for (j, o) in self.rp.obstacles.iter().enumerate() {
            let c = clearance(pose.p, rr, o, t);
            clear = clear.min(c);
            let touching = c < 0.0;
            if touching && !self.in_contact[j] {
                self.log.contacts.push(Contact {
                    t,
                    kind: "moving",
                    obstacle: Some(j),
                    unavoidable: stopped,
                });
                hit |= !stopped;
            }
            self.in_contact[j] = touching;
        }
        if static_clear < 0.0 && !self.in_static_contact {
            self.log.contacts.push(Contact {
                t,
                kind: "static",
                obstacle: None,
                unavoidable: false,
            });
            hit = true;
        }
        self.in_static_contact = static_clear < 0.0;
        self.log.min_clearance = self.log.min_clearance.min(clear);
        hit
    }

    /// How the run ends at this sample, if it does.
    pub(super) fn end(
        &mut self,
        sim: &SimConfig,
        scenario: &Scenario,
        pose: &Pose,
        t: Real,
        hit: bool,
    ) -> Option<SimOutcome> {
        if hit {
            Some(SimOutcome::Collision)
        } else if pose.p.dist(scenario.goal) <= sim.goal_tolerance {
            self.log.time_to_goal = Some(t);
            Some(SimOutcome::Reached)
        } else if t >= sim.t_max {
            Some(SimOutcome::Timeout)
        } else if self
            .stopped_since
            .is_some_and(|since| t - since >= sim.stuck_s)
        {
            Some(SimOutcome::Stuck)
        } else {
            None
        }
    }

    /// Keep the plan while its rest is conflict-free; else replan; else stop (and retry).
    pub(super) fn decide(&mut self, pose: &Pose, t: Real, k: u64) {
        match &self.plan {
            Some(plan) if self.stopped_since.is_none() => {
                if let Some(c) = self.rp.check(&plan.table, self.s, t) {
                    let reason = format!(
                        "conflict with moving_obstacles[{}] predicted at t = {:.2} s",
                        c.obstacle, c.t
                    );
                    self.replan(pose, t, k, Some(c), reason);
                }
            }
            _ => {
                if t + 1e-9 >= self.next_retry {
                    self.replan(pose, t, k, None, "retry after stopping".into());
                }
            }
        }
    }

    /// The angular speed applied from this sample: the tracker's along the plan, 0 stopped.
    pub(super) fn act(&mut self, tracker: &Tracker, pose: &Pose) -> Real {
        match (&self.plan, self.stopped_since) {
            (Some(plan), None) => {
                let (u, pr) = tracker.control(&plan.table, pose, self.s);
                self.s = pr.s;
                self.log.max_cross_track = self.log.max_cross_track.max(pr.cross_track.abs());
                u
            }
            _ => 0.0,
        }
    }

    pub(super) fn record(&mut self, pose: &Pose, t: Real, u: Real) {
        self.log.samples.push(Sample {
            t,
            x: pose.p.x,
            y: pose.p.y,
            theta: pose.theta,
            u,
        });
        self.log
            .obstacle_positions
            .push(self.rp.obstacles.iter().map(|o| o.position(t)).collect());
    }

    fn adopt(&mut self, plan: Plan, t: Real) {
        self.log.plans.push(PlanRecord {
            t,
            pieces: plan.pieces().to_vec(),
        });
        self.plan = Some(plan);
        self.s = 0.0;
    }

    /// Replan at control step `k` (time `t`); adopt the plan or stop.
    fn replan(
        &mut self,
        pose: &Pose,
        t: Real,
        k: u64,
        conflict: Option<super::timed::Conflict>,
        reason: String,
    ) {
        let (seed, retry) = (self.seed, self.retry);
        let t0 = Instant::now();
        let old = self
            .plan
            .as_ref()
            .filter(|_| self.stopped_since.is_none())
            .map(|p| (p, self.s));
        let out = self.rp.replan(
            pose,
            t,
            old,
            conflict,
            seed.wrapping_add(k.wrapping_mul(0x9e37_79b9)),
        );
        let latency = t0.elapsed().as_secs_f64();
        self.log.replans.push(ReplanRecord {
            t,
            latency_s: latency,
            reason,
            result: out.kind,
            planner_calls: out.planner_calls,
            planner_s: out.planner_s,
            rounds: out.rounds,
        });
        match out.plan {
            Some(p) => {
                self.adopt(p, t);
                if let Some(t0) = self.stopped_since.take() {
                    self.log.stops.push([t0, t]);
                }
            }
            None => {
                if self.stopped_since.is_none() {
                    self.stopped_since = Some(t);
                }
                self.next_retry = t + retry;
            }
        }
    }
}
