//! The closed loop: track the plan, predict, check in time, replan or stop.

use super::config::SimConfig;
use super::log::{SimError, SimLog};
use super::motion::MovingObstacle;
use super::planning::{Drive, SimPlanning};
use super::replan::Replanner;
use super::run::Run;
use super::timed::{clearance, Margin};
use super::tracker::Tracker;
use crate::geometry::Real;
use crate::params::ParameterError;
use crate::pipeline::PlannerConfig;
use crate::world::{CollisionChecker, RobotSpec, Scenario, ScenarioError, World};

/// The cross-track tolerance the tracker meets on curvature-feasible plans at the default
/// rate and gains, metres (tested in `tests/dynamic.rs`).
pub const TRACK_TOLERANCE: Real = 0.05;

/// The declared simulation parameters.
pub fn sim_param_specs() -> Vec<crate::params::ParamSpec> {
    SimConfig::specs()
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
    check_log_size(scenario, sim)?;
    check_turn_radius(scenario, sim)?;
    let started = std::time::Instant::now();
    let world = World::new(scenario.clone())?;
    let obstacles = MovingObstacle::all(scenario);
    check_start(scenario, &obstacles)?;
    let drive = Drive::of(scenario, sim);
    let limit = std::time::Duration::from_secs_f64(sim.wall_time_s);
    let deadline = started.checked_add(limit).unwrap_or(started);
    let rp = replanner(scenario, &world, sim, planning, &obstacles, drive, deadline)?;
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
    let per_sample = numbers_per_sample(scenario);
    let mut k: u64 = 0;
    loop {
        let t = k as Real * run.log.dt;
        let hit = run.contacts(&world, &pose, t);
        // A cancelled run ends as if its time were up (the caller, who cancelled, knows).
        let cancelled = crate::cancel::requested().then_some(super::SimOutcome::Timeout);
        let reserve = run.log.samples.len() as Real * per_sample * sim.wall_time_per_number_us;
        let late = (started.elapsed().as_secs_f64() + reserve * 1e-6 > sim.wall_time_s)
            .then_some(super::SimOutcome::WallTime);
        if let Some(o) = cancelled
            .or(late)
            .or_else(|| run.end(sim, scenario, &pose, t, hit))
        {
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

/// Numbers a log holds per sample: t, x, y, theta, u, and the centre of each moving obstacle.
fn numbers_per_sample(scenario: &Scenario) -> Real {
    5.0 + 2.0 * scenario.moving_obstacles.len() as Real
}

/// The log of a run to `t_max` fits in `max_log_numbers`; a parameter error naming the
/// settings otherwise.
fn check_log_size(scenario: &Scenario, sim: &SimConfig) -> Result<(), ParameterError> {
    let samples = (sim.t_max * sim.control_hz).ceil() + 1.0;
    let per_sample = numbers_per_sample(scenario);
    let numbers = samples * per_sample;
    if numbers <= sim.max_log_numbers as Real {
        return Ok(());
    }
    Err(ParameterError::Conflict {
        names: "t_max, control_hz",
        message: format!(
            "a run of t_max {} s at control_hz {} Hz logs {samples:.0} samples of {per_sample:.0} numbers ({numbers:.3e}), more than max_log_numbers {}: lower t_max or control_hz (or raise max_log_numbers, 8 bytes each)",
            sim.t_max, sim.control_hz, sim.max_log_numbers
        ),
    })
}

/// The plans' turning radius, R_min (Eq. 10, at the speed driven) times `turn_headroom`, is
/// one the planners take; a parameter error naming what sets it otherwise.
fn check_turn_radius(scenario: &Scenario, sim: &SimConfig) -> Result<(), ParameterError> {
    let drive = Drive::of(scenario, sim);
    let r = drive.r_min * sim.turn_headroom;
    if r <= crate::world::MAX_MAGNITUDE {
        return Ok(());
    }
    Err(ParameterError::Conflict {
        names: "turn_headroom",
        message: format!(
            "R_min = speed {} m/s / U_max {} rad/s = {:e} m, times turn_headroom {}, is {r:e} m, above the largest turning radius {:e} m: lower the speed or raise the robot's max_angular_speed",
            drive.speed, drive.u_max, drive.r_min, sim.turn_headroom, crate::world::MAX_MAGNITUDE
        ),
    })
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
    deadline: std::time::Instant,
) -> Result<Replanner<'a>, ScenarioError> {
    let rr = scenario.robot_radius();
    let checker = world.checker();
    // The goal must stay reachable with the margin; near the start (or wherever the node has
    // less) each plan takes the margin the node has there (`Replanner::world`), so a start
    // touching a wall costs the margin only until the node has left it.
    let tm = sim
        .track_margin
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
        deadline,
    })
}
