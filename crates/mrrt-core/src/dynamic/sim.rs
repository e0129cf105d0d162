//! The closed loop: track the plan, predict, check in time, replan or stop.

use super::config::SimConfig;
use super::log::{Contact, PlanRecord, ReplanRecord, SimError, SimLog, SimOutcome, SIM_FORMAT};
use super::motion::MovingObstacle;
use super::replan::{Plan, Replanner};
use super::timed::{clearance, Margin};
use super::tracker::{Pose, Sample, Tracker};
use crate::api::{self, PlanResult};
use crate::geometry::Real;
use crate::params::ParameterError;
use crate::world::{CollisionChecker, Scenario, ScenarioError, World};
use serde_json::{Map, Value};
use std::time::Instant;

/// The cross-track tolerance the tracker meets on curvature-feasible plans at the default
/// rate and gains, metres (tested in `tests/dynamic.rs`).
pub const TRACK_TOLERANCE: Real = 0.05;

/// The declared simulation parameters.
pub fn sim_param_specs() -> Vec<crate::params::ParamSpec> {
    SimConfig::specs()
}

/// Split `params` into the simulation's (checked against their declaration) and the rest
/// (the planner's).
fn split(params: &Map<String, Value>) -> Result<(SimConfig, Map<String, Value>), ParameterError> {
    let mut sim = SimConfig::default();
    let names: Vec<&str> = SimConfig::specs().iter().map(|s| s.name).collect();
    let mut rest = Map::new();
    for (k, v) in params {
        if names.contains(&k.as_str()) {
            sim.set(k, v)?;
        } else {
            rest.insert(k.clone(), v.clone());
        }
    }
    Ok((sim, rest))
}

/// Resolve the planner's parameters for the simulation: smoothing on (optimal, with pruning
/// and repair, unless given) and `min_turn_radius` R_min · headroom unless given. Returns the
/// configuration and the planning turning radius.
fn planner_config(
    planner: &str,
    mut rest: Map<String, Value>,
    r_min: Real,
    headroom: Real,
) -> Result<(api::PlannerConfig, crate::postprocess::PostConfig, Real), ParameterError> {
    if planner == "rrt" {
        for (k, v) in [
            ("prune", Value::Bool(true)),
            ("smoothing", Value::String("optimal".into())),
            ("repair", Value::Bool(true)),
        ] {
            rest.entry(k).or_insert(v);
        }
    }
    rest.entry("min_turn_radius")
        .or_insert(serde_json::json!(r_min * headroom));
    let (cfg, post) = api::resolve(planner, &rest).map_err(|mut e| {
        if e.message.starts_with("unknown parameter") {
            let names: Vec<&str> = SimConfig::specs().iter().map(|s| s.name).collect();
            e.message = format!("{}; simulation: {}", e.message, names.join(", "));
        }
        e
    })?;
    if matches!(cfg, api::PlannerConfig::Visibility(_)) {
        return Err(ParameterError::new(
            "planner",
            "simulate replans with a sampling planner: mrrt or rrt (or rrt_connect, rrt_star)",
        ));
    }
    let r_plan = post.min_turn_radius.max(r_min);
    Ok((cfg, post, r_plan))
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
}

/// Simulate the node driving from the scenario's start to its goal among its moving
/// obstacles. `params` holds simulation parameters ([`SimConfig`]) and planner parameters
/// (passed to the planner). Deterministic for a seed, wall-clock latencies aside.
///
/// ```
/// use mrrt_core::dynamic::{simulate, SimOutcome};
/// use mrrt_core::Scenario;
/// // One obstacle crosses the straight line y = 10 at x = 20 when the node gets there (t = 18).
/// let s = Scenario::from_json_str(r#"{"format": "mrrt-scenario/1", "bounds": [0, 0, 40, 20],
///     "start": [2, 10], "goal": [38, 10],
///     "moving_obstacles": [{"center": [20, 1], "radius": 0.6, "velocity": [0, 0.5]}]}"#).unwrap();
/// let log = simulate(&s, "mrrt", 1, &serde_json::Map::new()).unwrap();
/// assert_eq!(log.outcome, SimOutcome::Reached);
/// assert!(log.replans[0].t < 18.0 && log.contacts.is_empty());
/// ```
///
/// Cost per control step: one in-time check of the rest of the plan (see
/// [`super::timed::first_conflict`]); per replan, a few planner calls (one per lead-in tried,
/// per round) and one smoothing each.
pub fn simulate(
    scenario: &Scenario,
    planner: &str,
    seed: u64,
    params: &Map<String, Value>,
) -> Result<SimLog, SimError> {
    let world = World::new(scenario.clone())?;
    let obstacles = MovingObstacle::all(scenario);
    let rr = scenario.robot_radius();
    for (j, o) in obstacles.iter().enumerate() {
        if clearance(scenario.start, rr, o, 0.0) < 0.0 {
            return Err(ScenarioError::new(
                format!("moving_obstacles[{j}]"),
                "overlaps the robot at the start at t = 0",
            )
            .into());
        }
    }
    // Speed, U_max and R_min (Eq. 10).
    let robot = scenario.robot.clone().unwrap_or(crate::world::RobotSpec {
        radius: rr,
        speed: None,
        max_angular_speed: None,
        min_turn_radius: None,
    });
    let (cfg, rest) = split(params)?;
    let speed = if cfg.speed > 0.0 {
        cfg.speed
    } else {
        robot.speed.unwrap_or(1.0)
    };
    let u_max = robot
        .max_angular_speed
        .unwrap_or(speed / scenario.min_turn_radius());
    let r_min = speed / u_max;
    // Replans: a search budget (a failing search would otherwise run to the planner's own
    // budget, seconds) and no tightening, unless given.
    let mut rest_replan = rest.clone();
    rest_replan
        .entry("max_iterations")
        .or_insert(Value::from(cfg.replan_max_iterations));
    if !cfg.replan_tighten {
        rest_replan.entry("tighten").or_insert(Value::Bool(false));
    }
    let (pcfg, post, r_plan) = planner_config(planner, rest, r_min, cfg.turn_headroom)?;
    let (pcfg_replan, post_replan, _) =
        planner_config(planner, rest_replan, r_min, cfg.turn_headroom)?;
    // The planning scenario: static obstacles only, the robot grown by the tracking margin
    // (no more than the start and the goal allow).
    let checker = world.checker();
    let tm = cfg
        .track_margin
        .min(0.9 * checker.clearance(scenario.start))
        .min(0.9 * checker.clearance(scenario.goal))
        .max(0.0);
    let mut base = scenario.clone();
    base.moving_obstacles.clear();
    base.robot = Some(crate::world::RobotSpec {
        radius: rr + tm,
        ..robot
    });
    let dt = 1.0 / cfg.control_hz;
    // Between two control steps the node and an obstacle close in by at most (v + v_j) dt; half
    // of that, plus the tracking tolerance, is the least margin that keeps contact from
    // happening between steps.
    let fastest = obstacles.iter().map(|o| o.max_speed).fold(0.0, Real::max);
    let between_steps = (speed + fastest) * dt / 2.0 + TRACK_TOLERANCE;
    let rp = Replanner {
        base,
        real: World::new(scenario.clone())?,
        track_margin: tm,
        obstacles: &obstacles,
        planner: planner.to_string(),
        cfg: pcfg,
        post: post.clone(),
        r_plan,
        r_min,
        robot_radius: rr,
        speed,
        horizon: cfg.horizon_s,
        margin: Margin {
            base: cfg.margin0.max(between_steps),
            growth: cfg.margin_growth,
        },
        rounds: cfg.conflict_rounds as usize,
        max_calls: cfg.max_planner_calls.min(u32::MAX as u64) as u32,
        window: cfg.predict_window_s,
        step: cfg.predict_step_s,
        spacing: cfg.table_spacing,
        detour: cfg.detour,
    };
    let mut run = Run {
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
            config: cfg.to_json(),
            planner_params: Value::Null,
            planner: planner.to_string(),
            seed,
            driven_length: 0.0,
            time_to_goal: None,
            speed,
            max_angular_speed: u_max,
            min_turn_radius: r_min,
            plan_turn_radius: r_plan,
            robot_radius: rr,
            dt,
            initial_plan_latency_s: 0.0,
            max_cross_track: 0.0,
        },
        rp,
        plan: None,
        s: 0.0,
        stopped_since: None,
        next_retry: 0.0,
        seed,
        retry: cfg.retry_s,
    };
    // The first plan: static, its heading the node's initial heading, then checked in time
    // like any other (conflict-driven rounds from the start pose).
    let t0 = Instant::now();
    let first: PlanResult = api::run(
        &world_for(&run.rp),
        scenario.start,
        scenario.goal,
        planner,
        seed,
        &run.rp.cfg,
        &run.rp.post,
    );
    run.log.planner_params = first.params.to_value();
    let mut pose = Pose {
        p: scenario.start,
        theta: first
            .pieces
            .first()
            .and_then(|p| p.start_tangent())
            .map_or(0.0, |t| t.y.atan2(t.x)),
    };
    if first.ok() {
        let out = run.rp.replan(&pose, 0.0, None, None, seed);
        run.log.initial_plan_latency_s = t0.elapsed().as_secs_f64();
        if let Some(p) = out.plan {
            run.adopt(p, 0.0);
        }
    }
    run.rp.cfg = pcfg_replan;
    run.rp.post = post_replan;
    if run.plan.is_none() {
        run.log.initial_plan_latency_s = t0.elapsed().as_secs_f64();
        if !first.ok() {
            run.log.outcome = SimOutcome::Stuck;
            run.record(&pose, 0.0, 0.0);
            return Ok(run.log);
        }
        run.stopped_since = Some(0.0);
        run.next_retry = cfg.retry_s;
    }
    let tracker = Tracker {
        speed,
        max_angular_speed: u_max,
        dt,
        gain: cfg.track_gain,
    };
    let mut in_contact = vec![false; obstacles.len()];
    let mut in_static_contact = false;
    let mut k: u64 = 0;
    loop {
        let t = k as Real * dt;
        let stopped = run.stopped_since.is_some();
        // Contacts at this sample.
        let static_clear = checker.clearance(pose.p);
        let mut clear = static_clear;
        let mut hit = false;
        for (j, o) in obstacles.iter().enumerate() {
            let c = clearance(pose.p, rr, o, t);
            clear = clear.min(c);
            let touching = c < 0.0;
            if touching && !in_contact[j] {
                run.log.contacts.push(Contact {
                    t,
                    kind: "moving",
                    obstacle: Some(j),
                    unavoidable: stopped,
                });
                hit |= !stopped;
            }
            in_contact[j] = touching;
        }
        if static_clear < 0.0 && !in_static_contact {
            run.log.contacts.push(Contact {
                t,
                kind: "static",
                obstacle: None,
                unavoidable: false,
            });
            hit = true;
        }
        in_static_contact = static_clear < 0.0;
        run.log.min_clearance = run.log.min_clearance.min(clear);
        let end = if hit {
            Some(SimOutcome::Collision)
        } else if pose.p.dist(scenario.goal) <= cfg.goal_tolerance {
            run.log.time_to_goal = Some(t);
            Some(SimOutcome::Reached)
        } else if t >= cfg.t_max {
            Some(SimOutcome::Timeout)
        } else if stopped && t - run.stopped_since.unwrap_or(t) >= cfg.stuck_s {
            Some(SimOutcome::Stuck)
        } else {
            None
        };
        if let Some(o) = end {
            run.log.outcome = o;
            run.record(&pose, t, 0.0);
            break;
        }
        // Decide: keep the plan while its rest is conflict-free; else replan; else stop.
        match &run.plan {
            Some(plan) if run.stopped_since.is_none() => {
                if let Some(c) = run.rp.check(&plan.table, run.s, t) {
                    let reason = format!(
                        "conflict with moving_obstacles[{}] predicted at t = {:.2} s",
                        c.obstacle, c.t
                    );
                    run.replan(&pose, t, k, Some(c), reason);
                }
            }
            _ => {
                if t + 1e-9 >= run.next_retry {
                    run.replan(&pose, t, k, None, "retry after stopping".into());
                }
            }
        }
        // Act.
        let u = match (&run.plan, run.stopped_since) {
            (Some(plan), None) => {
                let (u, pr) = tracker.control(&plan.table, &pose, run.s);
                run.s = pr.s;
                run.log.max_cross_track = run.log.max_cross_track.max(pr.cross_track.abs());
                u
            }
            _ => 0.0,
        };
        run.record(&pose, t, u);
        if run.stopped_since.is_none() {
            pose = pose.step(speed, u, dt);
            run.log.driven_length += speed * dt;
        }
        k += 1;
    }
    if let Some(t0) = run.stopped_since {
        let t1 = run.log.samples.last().map_or(t0, |s| s.t);
        run.log.stops.push([t0, t1]);
    }
    Ok(run.log)
}

fn world_for(rp: &Replanner<'_>) -> World {
    World::build(rp.base.clone()).expect("the base scenario is valid")
}

impl Run<'_> {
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
