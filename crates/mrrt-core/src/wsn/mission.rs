//! The mission, step by step: coverage, targets, the cost matrix of planned M-RRT lengths, the
//! assignment, reservations, and the report.

use super::assign::assign;
use super::coverage::{coverage_fraction, covered_area};
use super::raster::Raster;
use super::report::{NodeReport, WsnReport, WsnTiming, WSN_FORMAT};
use super::schedule::{sample_path, schedule, Reservation};
use super::setup::{node_scenario, resolve, setup};
use super::targets::{choose_targets, TargetProblem};
use super::Priority;
use crate::api::{self, PlanResult};
use crate::geometry::{Disk, Point, Real};
use crate::params::ParameterError;
use crate::path::Piece;
use crate::world::{Scenario, ScenarioError, World};
use serde_json::{Map, Value};
use std::time::Instant;

/// Why a mission could not run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum WsnError {
    /// The scenario is unfit (for a mission).
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A parameter is bad.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
}

/// Total absolute turning along a chain of pieces, radians (inside each piece and at joints).
pub fn turning(pieces: &[Piece]) -> Real {
    let angle = |u: Option<Point>, v: Option<Point>| match (u, v) {
        (Some(u), Some(v)) => u.cross(v).atan2(u.dot(v)).abs(),
        _ => 0.0,
    };
    let mut total = 0.0;
    for (k, p) in pieces.iter().enumerate() {
        total += match p {
            Piece::Line { .. } => 0.0,
            // A parabola's tangent turns one way only: the angle between its end tangents.
            Piece::QuadBezier(_) => angle(p.start_tangent(), p.end_tangent()),
            Piece::Arc {
                start_angle,
                end_angle,
                ..
            } => (end_angle - start_angle).abs(),
        };
        if k > 0 {
            total += angle(pieces[k - 1].end_tangent(), p.start_tangent());
        }
    }
    total
}

fn pair_seed(seed: u64, i: usize, j: usize) -> u64 {
    seed ^ ((i as u64 + 1) << 32 | (j as u64 + 1)).wrapping_mul(0x9E37_79B9_7F4A_7C15)
}

/// Run a mission on `scenario` with `params` (the mission's and the planner's, by name).
pub fn wsn_mission(
    scenario: &Scenario,
    params: &Map<String, Value>,
) -> Result<WsnReport, WsnError> {
    let t0 = Instant::now();
    let (cfg, planner_params) = resolve(params)?;
    let su = setup(scenario, &cfg)?;
    let rect = scenario.workspace();
    let gap = su.speed * cfg.time_step + cfg.extra_margin;
    let n = su.starts.len();

    // Coverage before and after the failures (exact).
    let static_discs = |skip_failed: bool| -> Vec<Disk> {
        su.statics
            .iter()
            .enumerate()
            .filter(|(i, _)| !skip_failed || su.failed.binary_search(i).is_err())
            .map(|(_, p)| Disk::new(*p, su.static_sensing))
            .collect()
    };
    let working = static_discs(true);
    let coverage_before = coverage_fraction(&static_discs(false), rect);
    let coverage_after_failure = coverage_fraction(&working, rect);
    // Of the free area: |(U ∪ O) ∩ R| − |O ∩ R| over |R| − |O ∩ R|, O the obstacles.
    let obstacles: Vec<Disk> = scenario
        .obstacles
        .iter()
        .map(|o| {
            let crate::world::ObstacleSpec::Circle { center, radius } = o;
            Disk::new(*center, *radius)
        })
        .collect();
    let blocked = covered_area(&obstacles, rect);
    let free_fraction = |discs: &[Disk]| {
        let mut all = discs.to_vec();
        all.extend_from_slice(&obstacles);
        ((covered_area(&all, rect) - blocked) / (rect.area() - blocked)).clamp(0.0, 1.0)
    };

    // Every start must be free of the obstacles, the static nodes and the other mobile nodes.
    for i in 0..n {
        let others: Vec<Point> = (0..n).filter(|&k| k != i).map(|k| su.starts[k]).collect();
        let s = node_scenario(scenario, &su, gap, su.starts[i], su.starts[i], others);
        World::new(s).map_err(|e| {
            ScenarioError::new(
                format!("mobile_nodes.positions[{i}]"),
                format!(
                    "a mobile node must start clear of everything by its radius plus {gap:.3} m (speed x time_step + extra_margin): {}",
                    e.message
                ),
            )
        })?;
    }

    // Targets: greedy maximum coverage on the raster.
    let mut raster = Raster::new(rect, cfg.raster_cell);
    for d in &working {
        raster.paint(d);
    }
    let park = World::build(node_scenario(
        scenario,
        &su,
        gap,
        su.starts[0],
        su.starts[0],
        su.starts.clone(),
    ))?;
    let mut no_mobiles = node_scenario(scenario, &su, gap, su.starts[0], su.starts[0], Vec::new());
    no_mobiles.mobile_nodes = None;
    let pass = World::build(no_mobiles)?;
    let (chosen, candidates) = choose_targets(&TargetProblem {
        covered: &raster,
        sensing_radius: su.mobile_sensing,
        park: park.checker(),
        pass: pass.checker(),
        starts: &su.starts,
        separation: 2.0 * (su.node_radius + gap),
        spacing: cfg.candidate_spacing,
        count: n,
    });
    let targets: Vec<Point> = chosen.iter().map(|t| t.position).collect();
    let t_targets = t0.elapsed().as_secs_f64();

    // The cost matrix: node i to target j, the other starts and targets as obstacles.
    let m = targets.len();
    let mut plans: Vec<Vec<Option<PlanResult>>> = vec![vec![None; m]; n];
    for (i, row) in plans.iter_mut().enumerate() {
        for (j, cell) in row.iter_mut().enumerate() {
            let mut others: Vec<Point> = (0..n).filter(|&k| k != i).map(|k| su.starts[k]).collect();
            others.extend((0..m).filter(|&k| k != j).map(|k| targets[k]));
            let Ok(world) = World::new(node_scenario(
                scenario,
                &su,
                gap,
                su.starts[i],
                targets[j],
                others,
            )) else {
                continue;
            };
            let r = api::plan_between(
                &world,
                su.starts[i],
                targets[j],
                "mrrt",
                pair_seed(cfg.seed, i, j),
                &planner_params,
            )?;
            if r.ok() && r.length.is_finite() {
                *cell = Some(r);
            }
        }
    }
    let cost: Vec<Vec<Option<Real>>> = plans
        .iter()
        .map(|row| row.iter().map(|p| p.as_ref().map(|r| r.length)).collect())
        .collect();
    let t_plans = t0.elapsed().as_secs_f64() - t_targets;

    // Assignment and the order of reservations.
    let mut assignment = assign(&cost);
    let mut order: Vec<usize> = (0..n).filter(|&i| assignment[i].is_some()).collect();
    let len_of = |i: usize| assignment[i].and_then(|j| cost[i][j]).unwrap_or(0.0);
    match cfg.priority {
        Priority::LongestFirst => {
            order.sort_by(|&a, &b| len_of(b).total_cmp(&len_of(a)).then(a.cmp(&b)))
        }
        Priority::ShortestFirst => {
            order.sort_by(|&a, &b| len_of(a).total_cmp(&len_of(b)).then(a.cmp(&b)))
        }
        Priority::Index => {}
    }

    // Reservations: nodes that stay are reserved at their start for good, then the movers in
    // priority order, each waiting where it must.
    let ds = 0.999 * su.speed * cfg.time_step;
    let mut positions: Vec<Vec<Point>> = su.starts.iter().map(|p| vec![*p]).collect();
    let mut scheduled = vec![false; n];
    let mut moving_steps = vec![0usize; n];
    for (rank, &i) in order.iter().enumerate() {
        let j = assignment[i].expect("ordered nodes are assigned");
        let plan = plans[i][j].as_ref().expect("assigned pairs are feasible");
        let path = sample_path(&plan.pieces, ds);
        let higher: Vec<Reservation> = (0..n)
            .filter(|&k| !order[rank..].contains(&k))
            .map(|k| Reservation {
                positions: &positions[k],
                radius: su.node_radius,
            })
            .collect();
        if let Some(p) = schedule(&path, su.node_radius, gap, &higher) {
            moving_steps[i] = path.len() - 1;
            positions[i] = p;
            scheduled[i] = true;
        }
    }
    let mut nodes = Vec::with_capacity(n);
    for i in 0..n {
        let rank = order.iter().position(|&k| k == i);
        let (status, pieces) = match (assignment[i], scheduled[i]) {
            (None, _) => ("idle", Vec::new()),
            (Some(_), false) => ("unscheduled", Vec::new()),
            (Some(j), true) => (
                "moved",
                plans[i][j]
                    .as_ref()
                    .map_or(Vec::new(), |p| p.pieces.clone()),
            ),
        };
        if status != "moved" {
            assignment[i] = None;
        }
        let curvature_ok = status == "moved"
            && assignment[i]
                .and_then(|j| plans[i][j].as_ref())
                .is_some_and(|p| p.curvature_ok);
        let length: Real = pieces.iter().map(Piece::length).sum();
        let turn = turning(&pieces);
        let time = (positions[i].len() - 1) as Real * cfg.time_step;
        nodes.push(NodeReport {
            index: i,
            status,
            start: su.starts[i],
            target: assignment[i],
            length,
            curvature_ok,
            turning: turn,
            energy: length + cfg.turn_weight * turn,
            time,
            wait: time - moving_steps[i] as Real * cfg.time_step,
            plan_seed: assignment[i].map_or(0, |j| pair_seed(cfg.seed, i, j)),
            priority: if status == "moved" { rank } else { None },
            pieces,
        });
    }
    let mut repaired = working.clone();
    repaired.extend(
        nodes
            .iter()
            .filter_map(|nd| nd.target.map(|j| Disk::new(targets[j], su.mobile_sensing))),
    );
    let trajectories: Vec<Vec<[Real; 3]>> = positions
        .iter()
        .map(|ps| {
            ps.iter()
                .enumerate()
                .map(|(t, p)| [t as Real * cfg.time_step, p.x, p.y])
                .collect()
        })
        .collect();
    // The planner's resolved parameters, as every plan of the matrix records them.
    let planner_json = plans.iter().flatten().flatten().next().map_or_else(
        || Value::Object(planner_params.clone()),
        |r| r.params.to_value(),
    );
    let mut params_json = cfg.to_json();
    if let Value::Object(o) = &mut params_json {
        o.insert("planner".into(), planner_json);
    }
    let moved = nodes.iter().filter(|nd| nd.status == "moved");
    let t_total = t0.elapsed().as_secs_f64();
    Ok(WsnReport {
        format: WSN_FORMAT,
        params: params_json,
        failed: su.failed.clone(),
        static_sensing_radius: su.static_sensing,
        mobile_sensing_radius: su.mobile_sensing,
        coverage_before,
        coverage_after_failure,
        coverage_after_repair: coverage_fraction(&repaired, rect),
        free_coverage: [
            free_fraction(&static_discs(false)),
            free_fraction(&working),
            free_fraction(&repaired),
        ],
        target_gains: chosen.iter().map(|t| t.gain).collect(),
        targets,
        candidates,
        cost_matrix: cost,
        assignment,
        priority_order: order.into_iter().filter(|&i| scheduled[i]).collect(),
        node_radius: su.node_radius,
        speed: su.speed,
        time_step: cfg.time_step,
        gap,
        total_length: moved.clone().map(|nd| nd.length).sum(),
        total_energy: moved.clone().map(|nd| nd.energy).sum(),
        makespan: nodes.iter().map(|nd| nd.time).fold(0.0, Real::max),
        nodes,
        trajectories,
        timing: WsnTiming {
            targets: t_targets,
            plans: t_plans,
            schedule: t_total - t_targets - t_plans,
            total: t_total,
        },
        scenario: scenario.clone(),
    })
}
