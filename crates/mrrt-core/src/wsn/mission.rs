//! The mission, step by step: coverage, targets, the cost matrix of planned M-RRT lengths, the
//! assignment, reservations, and the report.

use super::assign::assign;
use super::coverage::{coverage_fraction, covered_area_with_cells, Region};
use super::raster::Raster;
use super::report::{NodeReport, WsnReport, WsnTiming, WSN_FORMAT};
use super::schedule::{sample_path, schedule, Reservation};
use super::setup::{node_scenario, setup, Setup};
use super::targets::{choose_targets, Target, TargetProblem};
use super::{Priority, WsnConfig};
use crate::geometry::{Aabb, Disk, Point, Real};
use crate::params::ParameterError;
use crate::path::Piece;
use crate::pipeline::{self, Params, PlanResult, PlannerConfig};
use crate::postprocess::PostConfig;
use crate::world::{ObstacleSpec, Scenario, ScenarioError, World};
use serde_json::Value;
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

/// Most cells of a grid a mission lays over its workspace (coverage raster, reachability).
const MAX_GRID_CELLS: Real = 2e7;
/// Most candidate target positions of the grid.
const MAX_CANDIDATES: Real = 2e5;

/// Run a mission on `scenario`: its own parameters `cfg`, every node-target pair planned with
/// `planner` and `post` (M-RRT, as tools run it; [`crate::registry::wsn_mission`] takes them by
/// name).
pub fn wsn_mission(
    scenario: &Scenario,
    cfg: &WsnConfig,
    planner: &PlannerConfig,
    post: &PostConfig,
) -> Result<WsnReport, WsnError> {
    let t0 = Instant::now();
    let su = setup(scenario, cfg)?;
    Mission::check_grids(scenario, cfg)?;
    let gap = su.speed * cfg.time_step + cfg.extra_margin;
    let s0 = su.starts[0];
    let base = World::build(node_scenario(scenario, &su, gap, s0, s0, Vec::new()))?;
    let m = Mission {
        scenario,
        cfg,
        gap,
        su,
        base,
    };
    let coverage = Coverage::new(scenario, &m.su, &m.base);
    m.check_starts()?;
    let (chosen, candidates) = m.targets(&coverage)?;
    let targets: Vec<Point> = chosen.iter().map(|t| t.position).collect();
    let t_targets = t0.elapsed().as_secs_f64();
    let plans = m.plans(&targets, planner, post, t0)?;
    let cost: Vec<Vec<Option<Real>>> = plans
        .iter()
        .map(|row| {
            row.iter()
                .map(|p| p.as_ref().map(|r| r.path.length))
                .collect()
        })
        .collect();
    let t_plans = t0.elapsed().as_secs_f64() - t_targets;
    let mut assignment = assign(&cost);
    let order = priority_order(&assignment, &cost, cfg.priority);
    m.check_trajectory_size(&order, &assignment, &cost)?;
    let moves = m.reserve(&order, &assignment, &plans);
    let nodes = m.nodes(&mut assignment, &order, &plans, &moves);
    let mut repaired = coverage.working.clone();
    repaired.extend(nodes.iter().filter_map(|nd| {
        nd.target
            .map(|j| Disk::new(targets[j], m.su.mobile_sensing))
    }));
    let moved = nodes.iter().filter(|nd| nd.status == "moved");
    let trajectories = trajectories(&moves.positions, cfg.time_step);
    m.check_hand_over(&trajectories, t0)?;
    let t_total = t0.elapsed().as_secs_f64();
    let rect = scenario.workspace();
    Ok(WsnReport {
        format: WSN_FORMAT,
        params: params_record(cfg, planner, post),
        failed: m.su.failed.clone(),
        static_sensing_radius: m.su.static_sensing,
        mobile_sensing_radius: m.su.mobile_sensing,
        coverage_before: coverage_fraction(&coverage.all, rect),
        coverage_after_failure: coverage_fraction(&coverage.working, rect),
        coverage_after_repair: coverage_fraction(&repaired, rect),
        free_coverage: [
            coverage.of_free(&coverage.all),
            coverage.of_free(&coverage.working),
            coverage.of_free(&repaired),
        ],
        target_gains: chosen.iter().map(|t| t.gain).collect(),
        targets,
        candidates,
        cost_matrix: cost,
        assignment,
        priority_order: order.into_iter().filter(|&i| moves.scheduled[i]).collect(),
        node_radius: m.su.node_radius,
        speed: m.su.speed,
        time_step: cfg.time_step,
        gap: m.gap,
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

/// The mission's parameters with the planner's resolved ones (as every plan of the matrix
/// records them) under `planner`.
fn params_record(cfg: &WsnConfig, planner: &PlannerConfig, post: &PostConfig) -> Value {
    let mut v = cfg.to_json();
    if let Value::Object(o) = &mut v {
        let resolved = Params {
            config: planner.clone(),
            post: post.clone(),
        };
        o.insert("planner".into(), resolved.to_value());
    }
    v
}

/// Every node's `[t, x, y]` at each time step.
fn trajectories(positions: &[Vec<Point>], time_step: Real) -> Vec<Vec<[Real; 3]>> {
    positions
        .iter()
        .map(|ps| {
            ps.iter()
                .enumerate()
                .map(|(t, p)| [t as Real * time_step, p.x, p.y])
                .collect()
        })
        .collect()
}

/// What every step of a mission reads.
struct Mission<'a> {
    scenario: &'a Scenario,
    cfg: &'a WsnConfig,
    su: Setup,
    /// Clearance kept between nodes beyond their radii: speed · time_step + extra_margin.
    gap: Real,
    /// The world of the map alone (grid, polygons: loaded once), whose indexes every node
    /// world shares.
    base: World,
}

/// The sensing discs of the static nodes, and the obstacles (disks, a grid's blocked cells,
/// polygons), for coverage (exact).
struct Coverage {
    rect: Aabb,
    /// Every static node's disc.
    all: Vec<Disk>,
    /// The discs of the nodes that did not fail.
    working: Vec<Disk>,
    obstacles: Vec<Disk>,
    /// The grid's blocked cells (none without a grid).
    cells: Vec<Aabb>,
    /// The polygons' part of the workspace (a scenario has a grid or polygons, not both).
    region: Option<Region>,
    /// The area of the workspace the obstacles cover.
    blocked: Real,
}

impl Coverage {
    fn new(scenario: &Scenario, su: &Setup, base: &World) -> Self {
        let rect = scenario.workspace();
        let static_discs = |skip_failed: bool| -> Vec<Disk> {
            su.statics
                .iter()
                .enumerate()
                .filter(|(i, _)| !skip_failed || su.failed.binary_search(i).is_err())
                .map(|(_, p)| Disk::new(*p, su.static_sensing))
                .collect()
        };
        let obstacles: Vec<Disk> = scenario
            .obstacles
            .iter()
            .map(|o| {
                let ObstacleSpec::Circle { center, radius } = o;
                Disk::new(*center, *radius)
            })
            .collect();
        let mut cells = Vec::new();
        if let Some(cw) = base.checker().cells() {
            let g = cw.grid();
            for r in 0..g.height() {
                for c in 0..g.width() {
                    if g.is_blocked(c, r) {
                        cells.push(g.cell_box(c, r));
                    }
                }
            }
        }
        let region = base
            .checker()
            .polygons()
            .and_then(|p| Region::new(p.map().clone(), rect));
        let mut c = Coverage {
            rect,
            all: static_discs(false),
            working: static_discs(true),
            blocked: 0.0,
            obstacles,
            cells,
            region,
        };
        c.blocked = c.with_obstacles(&[]);
        c
    }

    /// |(D ∪ O) ∩ R| for the discs D, O the obstacles: |(D ∪ O_disks ∪ cells) ∩ R| plus the
    /// polygons' part P, less what of P the discs cover.
    fn with_obstacles(&self, discs: &[Disk]) -> Real {
        let mut all = discs.to_vec();
        all.extend_from_slice(&self.obstacles);
        let mut area = covered_area_with_cells(&all, &self.cells, self.rect);
        if let Some(p) = &self.region {
            area += p.area() - p.covered(&all);
        }
        area
    }

    /// The fraction of the free area `discs` cover: |(U ∪ O) ∩ R| − |O ∩ R| over
    /// |R| − |O ∩ R|, O the obstacles (disks, blocked cells, polygons).
    fn of_free(&self, discs: &[Disk]) -> Real {
        let covered = self.with_obstacles(discs);
        ((covered - self.blocked) / (self.rect.area() - self.blocked)).clamp(0.0, 1.0)
    }
}

/// Where the nodes are at each time step, which of them were scheduled, and for how many
/// steps each moves.
struct Moves {
    positions: Vec<Vec<Point>>,
    scheduled: Vec<bool>,
    moving_steps: Vec<usize>,
}

impl Mission<'_> {
    /// The world a node plans in from `start` to `goal` among `others`, sharing the map's
    /// indexes with the base world; start and goal checked free when `checked`.
    fn world(
        &self,
        start: Point,
        goal: Point,
        others: Vec<Point>,
        checked: bool,
    ) -> Result<World, ScenarioError> {
        let s = self.node_world(start, goal, others);
        if checked {
            World::new_beside(s, &self.base)
        } else {
            World::build_beside(s, &self.base)
        }
    }

    /// The scenario node `i` plans in from `start` to `goal` among `others`.
    fn node_world(&self, start: Point, goal: Point, others: Vec<Point>) -> Scenario {
        node_scenario(self.scenario, &self.su, self.gap, start, goal, others)
    }

    /// Every start must be free of the obstacles, the static nodes and the other mobile nodes.
    fn check_starts(&self) -> Result<(), ScenarioError> {
        let starts = &self.su.starts;
        for (i, &p) in starts.iter().enumerate() {
            let others: Vec<Point> = (0..starts.len())
                .filter(|&k| k != i)
                .map(|k| starts[k])
                .collect();
            self.world(p, p, others, true).map_err(|e| {
                ScenarioError::new(
                    format!("mobile_nodes.positions[{i}]"),
                    format!(
                        "a mobile node must start clear of everything by its radius plus {:.3} m (speed x time_step + extra_margin): {}",
                        self.gap, e.message
                    ),
                )
            })?;
        }
        Ok(())
    }

    /// Targets: greedy maximum coverage on the raster of the working nodes' coverage (a
    /// grid's blocked cells counted covered); the chosen ones and the number of candidates.
    fn targets(&self, coverage: &Coverage) -> Result<(Vec<Target>, usize), ScenarioError> {
        let rect = self.scenario.workspace();
        let mut raster = Raster::new(rect, self.cfg.raster_cell);
        for d in &coverage.working {
            raster.paint(d);
        }
        for b in &coverage.cells {
            raster.paint_box(b);
        }
        if let Some(p) = &coverage.region {
            raster.paint_where(|c| p.contains(c));
        }
        let s0 = self.su.starts[0];
        let park = self.world(s0, s0, self.su.starts.clone(), false)?;
        let pass = &self.base;
        Ok(choose_targets(&TargetProblem {
            covered: &raster,
            sensing_radius: self.su.mobile_sensing,
            park: park.checker(),
            pass: pass.checker(),
            starts: &self.su.starts,
            separation: 2.0 * (self.su.node_radius + self.gap),
            spacing: self.cfg.candidate_spacing,
            count: self.su.starts.len(),
        }))
    }

    /// The cost matrix's plans: node i to target j, the other starts and targets as
    /// obstacles (`None` where no path was found).
    fn plans(
        &self,
        targets: &[Point],
        planner: &PlannerConfig,
        post: &PostConfig,
        t0: Instant,
    ) -> Result<Vec<Vec<Option<PlanResult>>>, WsnError> {
        let (n, m) = (self.su.starts.len(), targets.len());
        // The time left, or the error once the limit has passed (`pair` of n m, 1-based).
        let left = |pair: usize| -> Result<Real, WsnError> {
            let left = self.cfg.wall_time_s - t0.elapsed().as_secs_f64();
            if left > 0.0 && !crate::cancel::requested() {
                return Ok(left);
            }
            Err(ParameterError::Conflict {
                names: "wall_time_s",
                message: format!(
                    "the mission passed its wall-clock limit of {} s while planning (pair {pair} of {}): raise wall_time_s, or lower the planner's time_limit or max_iterations",
                    self.cfg.wall_time_s,
                    n * m
                ),
            }
            .into())
        };
        let mut plans: Vec<Vec<Option<PlanResult>>> = vec![vec![None; m]; n];
        for (i, row) in plans.iter_mut().enumerate() {
            for (j, cell) in row.iter_mut().enumerate() {
                let planner = planner.with_time_left(left(i * m + j + 1)?);
                let mut others: Vec<Point> = (0..n)
                    .filter(|&k| k != i)
                    .map(|k| self.su.starts[k])
                    .collect();
                others.extend((0..m).filter(|&k| k != j).map(|k| targets[k]));
                let (from, to) = (self.su.starts[i], targets[j]);
                let Ok(world) = self.world(from, to, others, true) else {
                    continue;
                };
                let seed = pair_seed(self.cfg.seed, i, j);
                let r = pipeline::plan(&world, from, to, &planner, post, seed);
                if r.ok() && r.path.length.is_finite() {
                    *cell = Some(r);
                }
            }
        }
        // A plan cut short by the limit is no answer about its pair.
        left(n * m)?;
        Ok(plans)
    }

    /// The mission, with the work after it (handing its trajectories over, checking and
    /// writing them: `wall_time_per_number_us` each), ends inside `wall_time_s`; an error
    /// naming the limit otherwise.
    fn check_hand_over(
        &self,
        trajectories: &[Vec<[Real; 3]>],
        t0: Instant,
    ) -> Result<(), WsnError> {
        let numbers: usize = trajectories.iter().map(|t| 3 * t.len()).sum();
        let reserve = numbers as Real * self.cfg.wall_time_per_number_us * 1e-6;
        let spent = t0.elapsed().as_secs_f64();
        if spent + reserve <= self.cfg.wall_time_s && !crate::cancel::requested() {
            return Ok(());
        }
        Err(ParameterError::Conflict {
            names: "wall_time_s",
            message: format!(
                "the mission took {spent:.3} s and its trajectories ({numbers} numbers) need about {reserve:.3} s more to hand over, past its wall-clock limit of {} s: raise wall_time_s or time_step",
                self.cfg.wall_time_s
            ),
        }
        .into())
    }

    /// The grids target selection lays over the workspace (the coverage raster, the
    /// candidates, the reachability flood) stay within [`MAX_GRID_CELLS`] and
    /// [`MAX_CANDIDATES`]; a parameter error naming the setting (or the bounds) otherwise,
    /// before anything is allocated.
    fn check_grids(scenario: &Scenario, cfg: &WsnConfig) -> Result<(), WsnError> {
        let rect = scenario.workspace();
        let (w, h) = (rect.width(), rect.height());
        let cells = |c: Real| (w / c).ceil().max(1.0) * (h / c).ceil().max(1.0);
        let least = |n: Real| (w * h / n).sqrt();
        let raster = cells(cfg.raster_cell);
        if raster > MAX_GRID_CELLS {
            return Err(ParameterError::Conflict {
                names: "raster_cell",
                message: format!(
                    "a coverage raster of {} m cells over the {w} x {h} m workspace has {raster:.3e} cells, more than {MAX_GRID_CELLS:.0e}: raise raster_cell to at least {:.3} m",
                    cfg.raster_cell,
                    least(MAX_GRID_CELLS)
                ),
            }
            .into());
        }
        let candidates = (w / cfg.candidate_spacing + 1.0) * (h / cfg.candidate_spacing + 1.0);
        if candidates > MAX_CANDIDATES {
            return Err(ParameterError::Conflict {
                names: "candidate_spacing",
                message: format!(
                    "a grid of candidate targets every {} m over the {w} x {h} m workspace has {candidates:.3e} points, more than {MAX_CANDIDATES:.0e}: raise candidate_spacing to at least {:.3} m",
                    cfg.candidate_spacing,
                    least(MAX_CANDIDATES)
                ),
            }
            .into());
        }
        let flood = (cfg.candidate_spacing * 0.25).clamp(0.1, 0.25);
        if cells(flood) > MAX_GRID_CELLS {
            let side = (MAX_GRID_CELLS * flood * flood).sqrt();
            return Err(ScenarioError::new(
                "bounds",
                format!(
                    "a mission floods the workspace in cells of {flood} m to find the reachable targets; {w} x {h} m would take {:.3e} of them, more than {MAX_GRID_CELLS:.0e}: a mission's workspace is at most about {side:.0} m x {side:.0} m in area",
                    cells(flood)
                ),
            )
            .into());
        }
        Ok(())
    }

    /// The movers' trajectories, sampled every `speed * time_step` along their paths, fit in
    /// `max_trajectory_numbers`; a parameter error naming the settings otherwise.
    fn check_trajectory_size(
        &self,
        order: &[usize],
        assignment: &[Option<usize>],
        cost: &[Vec<Option<Real>>],
    ) -> Result<(), ParameterError> {
        let ds = 0.999 * self.su.speed * self.cfg.time_step;
        let steps: Real = order
            .iter()
            .filter_map(|&i| assignment[i].and_then(|j| cost[i][j]))
            .map(|length| (length / ds).ceil() + 1.0)
            .sum();
        let numbers = 2.0 * steps;
        if numbers <= self.cfg.max_trajectory_numbers as Real {
            return Ok(());
        }
        Err(ParameterError::Conflict {
            names: "speed, time_step",
            message: format!(
                "the movers' trajectories at {} m/s sampled every {} s hold {numbers:.3e} numbers, more than max_trajectory_numbers {}: raise speed or time_step (or max_trajectory_numbers, up to 3.5e6)",
                self.su.speed, self.cfg.time_step, self.cfg.max_trajectory_numbers
            ),
        })
    }

    /// Reservations: nodes that stay are reserved at their start for good, then the movers in
    /// priority order, each waiting where it must.
    fn reserve(
        &self,
        order: &[usize],
        assignment: &[Option<usize>],
        plans: &[Vec<Option<PlanResult>>],
    ) -> Moves {
        let n = self.su.starts.len();
        let ds = 0.999 * self.su.speed * self.cfg.time_step;
        let mut moves = Moves {
            positions: self.su.starts.iter().map(|p| vec![*p]).collect(),
            scheduled: vec![false; n],
            moving_steps: vec![0usize; n],
        };
        for (rank, &i) in order.iter().enumerate() {
            let j = assignment[i].expect("ordered nodes are assigned");
            let plan = plans[i][j].as_ref().expect("assigned pairs are feasible");
            let path = sample_path(&plan.path.pieces, ds);
            let higher: Vec<Reservation> = (0..n)
                .filter(|&k| !order[rank..].contains(&k))
                .map(|k| Reservation {
                    positions: &moves.positions[k],
                    radius: self.su.node_radius,
                })
                .collect();
            if let Some(p) = schedule(&path, self.su.node_radius, self.gap, &higher) {
                moves.moving_steps[i] = path.len() - 1;
                moves.positions[i] = p;
                moves.scheduled[i] = true;
            }
        }
        moves
    }

    /// Each node's report; the assignment of a node that did not move is cleared.
    fn nodes(
        &self,
        assignment: &mut [Option<usize>],
        order: &[usize],
        plans: &[Vec<Option<PlanResult>>],
        moves: &Moves,
    ) -> Vec<NodeReport> {
        let step = self.cfg.time_step;
        let mut nodes = Vec::with_capacity(assignment.len());
        for i in 0..assignment.len() {
            let rank = order.iter().position(|&k| k == i);
            let plan = assignment[i].and_then(|j| plans[i][j].as_ref());
            let (status, pieces) = match (assignment[i], moves.scheduled[i]) {
                (None, _) => ("idle", Vec::new()),
                (Some(_), false) => ("unscheduled", Vec::new()),
                (Some(_), true) => ("moved", plan.map_or(Vec::new(), |p| p.path.pieces.clone())),
            };
            if status != "moved" {
                assignment[i] = None;
            }
            let curvature_ok = status == "moved" && plan.is_some_and(|p| p.path.curvature_ok);
            let length: Real = pieces.iter().map(Piece::length).sum();
            let turn = turning(&pieces);
            let time = (moves.positions[i].len() - 1) as Real * step;
            nodes.push(NodeReport {
                index: i,
                status,
                start: self.su.starts[i],
                target: assignment[i],
                length,
                curvature_ok,
                turning: turn,
                energy: length + self.cfg.turn_weight * turn,
                time,
                wait: time - moves.moving_steps[i] as Real * step,
                plan_seed: assignment[i].map_or(0, |j| pair_seed(self.cfg.seed, i, j)),
                priority: if status == "moved" { rank } else { None },
                pieces,
            });
        }
        nodes
    }
}

/// The assigned nodes in the order they reserve space-time.
fn priority_order(
    assignment: &[Option<usize>],
    cost: &[Vec<Option<Real>>],
    priority: Priority,
) -> Vec<usize> {
    let mut order: Vec<usize> = (0..assignment.len())
        .filter(|&i| assignment[i].is_some())
        .collect();
    let len_of = |i: usize| assignment[i].and_then(|j| cost[i][j]).unwrap_or(0.0);
    match priority {
        Priority::LongestFirst => {
            order.sort_by(|&a, &b| len_of(b).total_cmp(&len_of(a)).then(a.cmp(&b)))
        }
        Priority::ShortestFirst => {
            order.sort_by(|&a, &b| len_of(a).total_cmp(&len_of(b)).then(a.cmp(&b)))
        }
        Priority::Index => {}
    }
    order
}
