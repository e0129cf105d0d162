//! The closed loop: track the plan, predict, check in time, replan or stop.

use super::config::SimConfig;
use super::log::{Contact, PlanRecord, ReplanRecord, SimError, SimLog, SimOutcome, SIM_FORMAT};
use super::motion::MovingObstacle;
use super::replan::{Plan, Replanner};
use super::timed::{clearance, Margin};
use super::tracker::{Pose, Sample, Tracker};
use crate::geometry::Real;
use crate::params::ParameterError;
use crate::pipeline::{self, PlannerConfig};
use crate::postprocess::{PostConfig, SmoothMode};
use crate::world::{CollisionChecker, RobotSpec, Scenario, ScenarioError, World};
use serde_json::Value;
use std::time::Instant;

/// The cross-track tolerance the tracker meets on curvature-feasible plans at the default
/// rate and gains, metres (tested in `tests/dynamic.rs`).
pub const TRACK_TOLERANCE: Real = 0.05;

/// The declared simulation parameters.
pub fn sim_param_specs() -> Vec<crate::params::ParamSpec> {
    SimConfig::specs()
}

/// How the closed loop plans: the first plan's search and post-processing, and every
/// replan's.
#[derive(Clone, Debug, PartialEq)]
pub struct SimPlanning {
    /// The first plan's search.
    pub first: PlannerConfig,
    /// The first plan's post-processing (its `min_turn_radius` decides R_plan).
    pub first_post: PostConfig,
    /// Every replan's search.
    pub replan: PlannerConfig,
    /// Every replan's post-processing.
    pub replan_post: PostConfig,
}

impl SimPlanning {
    /// The closed loop's planning for a planner configured as `cfg` and `post` (as its preset
    /// leaves it; a caller's own parameters go on top): plain RRT prunes, smooths optimally and
    /// repairs; plans are smoothed with R_min · `turn_headroom`; replans search with
    /// `replan_max_iterations` as their budget (a failing search would otherwise run to the
    /// planner's own, seconds) and without tightening unless `replan_tighten`.
    pub fn new(
        cfg: PlannerConfig,
        mut post: PostConfig,
        scenario: &Scenario,
        sim: &SimConfig,
    ) -> Self {
        if matches!(cfg, PlannerConfig::Rrt(_)) {
            post.prune = true;
            post.smoothing = SmoothMode::Optimal;
            post.repair = true;
        }
        post.min_turn_radius = Drive::of(scenario, sim).r_min * sim.turn_headroom;
        let mut replan = cfg.clone();
        let budget = sim.replan_max_iterations;
        match &mut replan {
            PlannerConfig::Rrt(c) => c.max_iterations = budget,
            PlannerConfig::Mrrt(c) => c.max_iterations = budget,
            PlannerConfig::RrtConnect(c) => c.max_iterations = budget,
            PlannerConfig::RrtStar(c) => c.max_iterations = budget,
            // Refused by `simulate`.
            PlannerConfig::Visibility(_) => {}
        }
        let replan_post = PostConfig {
            tighten: post.tighten && sim.replan_tighten,
            ..post.clone()
        };
        SimPlanning {
            first: cfg,
            first_post: post,
            replan,
            replan_post,
        }
    }
}

/// The node's speed, U_max and R_min (Eq. 10).
#[derive(Clone, Copy, Debug)]
struct Drive {
    speed: Real,
    u_max: Real,
    r_min: Real,
}

impl Drive {
    fn of(scenario: &Scenario, sim: &SimConfig) -> Self {
        let robot = scenario.robot.as_ref();
        let speed = if sim.speed > 0.0 {
            sim.speed
        } else {
            robot.and_then(|r| r.speed).unwrap_or(1.0)
        };
        let u_max = robot
            .and_then(|r| r.max_angular_speed)
            .unwrap_or(speed / scenario.min_turn_radius());
        Drive {
            speed,
            u_max,
            r_min: speed / u_max,
        }
    }
}

struct Run<'a> {
    log: SimLog,
    rp: Replanner<'a>,
    plan: Option<Plan>,
    s: Real,
    stopped_since: Option<Real>,
    next_retry: Real,
    seed: u64,
    retry: Real,
    /// Whether the node touched each moving obstacle at the last sample.
    in_contact: Vec<bool>,
    /// Whether it touched a static obstacle at the last sample.
    in_static_contact: bool,
}

/// Simulate the node driving from the scenario's start to its goal among its moving
/// obstacles, planning as `planning` says (a sampling planner). Deterministic for a seed,
/// wall-clock latencies aside. Tools name the planner and give the parameters by name through
/// [`crate::registry::simulate`].
///
/// ```
/// use mrrt_core::dynamic::{simulate, SimConfig, SimOutcome, SimPlanning};
/// use mrrt_core::pipeline::PlannerConfig;
/// use mrrt_core::planners::MrrtConfig;
/// use mrrt_core::postprocess::PostConfig;
/// use mrrt_core::Scenario;
/// // One obstacle crosses the straight line y = 10 at x = 20 when the node gets there (t = 18).
/// let s = Scenario::from_json_str(r#"{"format": "mrrt-scenario/1", "bounds": [0, 0, 40, 20],
///     "start": [2, 10], "goal": [38, 10],
///     "moving_obstacles": [{"center": [20, 1], "radius": 0.6, "velocity": [0, 0.5]}]}"#).unwrap();
/// let sim = SimConfig::default();
/// let mrrt = PlannerConfig::Mrrt(MrrtConfig::default());
/// let planning = SimPlanning::new(mrrt, PostConfig::default(), &s, &sim);
/// let log = simulate(&s, &sim, &planning, 1).unwrap();
/// assert_eq!(log.outcome, SimOutcome::Reached);
/// assert!(log.replans[0].t < 18.0 && log.contacts.is_empty());
/// ```
///
/// Cost per control step: one in-time check of the rest of the plan (see
/// [`super::timed::first_conflict`]); per replan, a few planner calls (one per lead-in tried,
/// per round) and one smoothing each.
pub fn simulate(
    scenario: &Scenario,
    sim: &SimConfig,
    planning: &SimPlanning,
    seed: u64,
) -> Result<SimLog, SimError> {
    if [&planning.first, &planning.replan]
        .iter()
        .any(|c| matches!(c, PlannerConfig::Visibility(_)))
    {
        return Err(ParameterError::UnfitPlanner {
            planner: planning.first.kind().name(),
            needs:
                "simulate replans with a sampling planner: mrrt or rrt (or rrt_connect, rrt_star)",
        }
        .into());
    }
    let world = World::new(scenario.clone())?;
    let obstacles = MovingObstacle::all(scenario);
    check_start(scenario, &obstacles)?;
    let drive = Drive::of(scenario, sim);
    let rp = replanner(scenario, &world, sim, planning, &obstacles, drive)?;
    let mut run = Run::new(rp, sim, planning, drive, seed);
    let Some(mut pose) = run.first_plan(scenario, planning) else {
        return Ok(run.log);
    };
    let tracker = Tracker {
        speed: drive.speed,
        max_angular_speed: drive.u_max,
        dt: run.log.dt,
        gain: sim.track_gain,
    };
    let mut k: u64 = 0;
    loop {
        let t = k as Real * run.log.dt;
        let hit = run.contacts(&world, &pose, t);
        if let Some(o) = run.end(sim, scenario, &pose, t, hit) {
            run.log.outcome = o;
            run.record(&pose, t, 0.0);
            break;
        }
        run.decide(&pose, t, k);
        let u = run.act(&tracker, &pose);
        run.record(&pose, t, u);
        if run.stopped_since.is_none() {
            pose = pose.step(drive.speed, u, run.log.dt);
            run.log.driven_length += drive.speed * run.log.dt;
        }
        k += 1;
    }
    if let Some(t0) = run.stopped_since {
        let t1 = run.log.samples.last().map_or(t0, |s| s.t);
        run.log.stops.push([t0, t1]);
    }
    Ok(run.log)
}

/// No moving obstacle may overlap the node at the start.
fn check_start(scenario: &Scenario, obstacles: &[MovingObstacle]) -> Result<(), ScenarioError> {
    let rr = scenario.robot_radius();
    match obstacles
        .iter()
        .position(|o| clearance(scenario.start, rr, o, 0.0) < 0.0)
    {
        Some(j) => Err(ScenarioError::new(
            format!("moving_obstacles[{j}]"),
            "overlaps the robot at the start at t = 0",
        )),
        None => Ok(()),
    }
}

/// What every replan of the run shares: the planning scenario (static obstacles only, the
/// robot grown by the tracking margin, no more than the start and the goal allow), the
/// first plan's configurations, the margins of the in-time check.
fn replanner<'a>(
    scenario: &Scenario,
    world: &World,
    sim: &SimConfig,
    planning: &SimPlanning,
    obstacles: &'a [MovingObstacle],
    drive: Drive,
) -> Result<Replanner<'a>, ScenarioError> {
    let rr = scenario.robot_radius();
    let checker = world.checker();
    let tm = sim
        .track_margin
        .min(0.9 * checker.clearance(scenario.start))
        .min(0.9 * checker.clearance(scenario.goal))
        .max(0.0);
    let robot = scenario.robot.clone().unwrap_or(RobotSpec {
        radius: rr,
        speed: None,
        max_angular_speed: None,
        min_turn_radius: None,
    });
    let mut base = scenario.clone();
    base.moving_obstacles.clear();
    base.robot = Some(RobotSpec {
        radius: rr + tm,
        ..robot
    });
    let dt = 1.0 / sim.control_hz;
    // Between two control steps the node and an obstacle close in by at most (v + v_j) dt; half
    // of that, plus the tracking tolerance, is the least margin that keeps contact from
    // happening between steps.
    let fastest = obstacles.iter().map(|o| o.max_speed).fold(0.0, Real::max);
    let between_steps = (drive.speed + fastest) * dt / 2.0 + TRACK_TOLERANCE;
    Ok(Replanner {
        base,
        real: World::new(scenario.clone())?,
        track_margin: tm,
        obstacles,
        cfg: planning.first.clone(),
        post: planning.first_post.clone(),
        r_plan: planning.first_post.min_turn_radius.max(drive.r_min),
        r_min: drive.r_min,
        robot_radius: rr,
        speed: drive.speed,
        horizon: sim.horizon_s,
        margin: Margin {
            base: sim.margin0.max(between_steps),
            growth: sim.margin_growth,
        },
        rounds: sim.conflict_rounds as usize,
        max_calls: sim.max_planner_calls.min(u32::MAX as u64) as u32,
        window: sim.predict_window_s,
        step: sim.predict_step_s,
        spacing: sim.table_spacing,
        detour: sim.detour,
    })
}

fn world_for(rp: &Replanner<'_>) -> World {
    World::build(rp.base.clone()).expect("the base scenario is valid")
}

impl<'a> Run<'a> {
    fn new(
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
    fn first_plan(&mut self, scenario: &Scenario, planning: &SimPlanning) -> Option<Pose> {
        let t0 = Instant::now();
        let first = pipeline::plan(
            &world_for(&self.rp),
            scenario.start,
            scenario.goal,
            &self.rp.cfg,
            &self.rp.post,
            self.seed,
        );
        self.log.planner_params = first.params.to_value();
        let pose = Pose {
            p: scenario.start,
            theta: first
                .path
                .pieces
                .first()
                .and_then(|p| p.start_tangent())
                .map_or(0.0, |t| t.y.atan2(t.x)),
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
    fn contacts(&mut self, world: &World, pose: &Pose, t: Real) -> bool {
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
    fn end(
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
    fn decide(&mut self, pose: &Pose, t: Real, k: u64) {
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
    fn act(&mut self, tracker: &Tracker, pose: &Pose) -> Real {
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

    fn record(&mut self, pose: &Pose, t: Real, u: Real) {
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
