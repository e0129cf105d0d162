//! One entry point for tools: planners by name, parameters by name, results as the
//! `mrrt-result/1` record. The CLI, the Python package and the benchmark all go through here,
//! so a parameter is declared once and a result has one shape.

use crate::geometry::{Point, Real};
use crate::params::{ParamSpec, ParameterError};
use crate::path::{polyline_length, Piece};
use crate::planners::{
    Density, Mrrt, MrrtConfig, Rrt, RrtConfig, RrtConnect, RrtConnectConfig, RrtStar,
    RrtStarConfig, SearchOutcome, Status,
};
use crate::postprocess::{
    self, CornerReport, PostConfig, RepairReport, SmoothMode, SmoothOptions, Smoothed,
};
use crate::postprocess::{CornerQueries, Scoped};
use crate::reference::{Visibility, VisibilityConfig};
use crate::sampling::Rng;
use crate::world::{CollisionChecker, Counting, DiskWorld, World};
use serde::{Serialize, Serializer};
use serde_json::{Map, Value};
use std::time::Instant;

/// The format string of a result file.
pub const RESULT_FORMAT: &str = "mrrt-result/1";

/// The planners, by the names tools use.
pub fn planner_names() -> Vec<&'static str> {
    vec![
        "rrt",
        "mrrt",
        "rrt_connect",
        "rrt_star",
        "informed_rrt_star",
        "visibility",
    ]
}

fn unknown_planner(name: &str) -> ParameterError {
    ParameterError::new(
        "planner",
        format!(
            "unknown planner {name:?}; known: {}",
            planner_names().join(", ")
        ),
    )
}

/// A planner's configuration: the search and the post-processing.
#[derive(Clone, Debug, PartialEq)]
pub enum PlannerConfig {
    /// Plain RRT.
    Rrt(RrtConfig),
    /// M-RRT.
    Mrrt(MrrtConfig),
    /// RRT-Connect.
    RrtConnect(RrtConnectConfig),
    /// RRT* (informed when its `informed` is set).
    RrtStar(RrtStarConfig),
    /// The exact shortest path over the tangent visibility graph ([`crate::reference`]).
    Visibility(VisibilityConfig),
}

impl PlannerConfig {
    fn set(&mut self, k: &str, v: &Value) -> Result<(), ParameterError> {
        match self {
            PlannerConfig::Rrt(c) => c.set(k, v),
            PlannerConfig::Mrrt(c) => c.set(k, v),
            PlannerConfig::RrtConnect(c) => c.set(k, v),
            PlannerConfig::RrtStar(c) => c.set(k, v),
            PlannerConfig::Visibility(c) => c.set(k, v),
        }
    }
    fn to_json(&self) -> Value {
        match self {
            PlannerConfig::Rrt(c) => c.to_json(),
            PlannerConfig::Mrrt(c) => c.to_json(),
            PlannerConfig::RrtConnect(c) => c.to_json(),
            PlannerConfig::RrtStar(c) => c.to_json(),
            PlannerConfig::Visibility(c) => c.to_json(),
        }
    }
}

fn rrt_star_default(planner: &str) -> RrtStarConfig {
    RrtStarConfig {
        informed: planner == "informed_rrt_star",
        ..RrtStarConfig::default()
    }
}

fn default_post(planner: &str, preset: &str) -> PostConfig {
    match (planner, preset) {
        // The §2 baseline returns its tree path as it is (its post-processed variant is a
        // parameter change away: prune=true tighten=true smoothing=optimal repair=true).
        ("rrt", _) => PostConfig {
            prune: false,
            tighten: false,
            smoothing: SmoothMode::None,
            repair: false,
            clearance: 0.0,
            ..PostConfig::default()
        },
        // The paper's pipeline: greedy deletion and minimum-angle-priority smoothing only.
        ("mrrt", "paper") => PostConfig {
            prune: true,
            tighten: false,
            smoothing: SmoothMode::Paper,
            repair: false,
            clearance: 0.0,
            ..PostConfig::default()
        },
        // The exact path is final: no post-processing (R_min still decides curvature_ok).
        ("visibility", _) => PostConfig {
            prune: false,
            tighten: false,
            smoothing: SmoothMode::None,
            repair: false,
            ..PostConfig::default()
        },
        _ => PostConfig::default(),
    }
}

/// Resolve `params` (name → JSON value) for `planner`: a `preset` first (M-RRT: `default` or
/// `paper`), then every other entry, each checked against its declaration.
pub fn resolve(
    planner: &str,
    params: &Map<String, Value>,
) -> Result<(PlannerConfig, PostConfig), ParameterError> {
    let preset = match params.get("preset") {
        None => "default".to_string(),
        Some(Value::String(s)) => s.clone(),
        Some(v) => {
            return Err(ParameterError::new(
                "preset",
                format!("expected a preset name, got {v}"),
            ))
        }
    };
    let mut post = default_post(planner, &preset);
    let mut cfg = match planner {
        "rrt" if preset == "default" => PlannerConfig::Rrt(RrtConfig::default()),
        "rrt_connect" if preset == "default" => {
            PlannerConfig::RrtConnect(RrtConnectConfig::default())
        }
        "rrt_star" | "informed_rrt_star" if preset == "default" => {
            PlannerConfig::RrtStar(rrt_star_default(planner))
        }
        "visibility" if preset == "default" => {
            PlannerConfig::Visibility(VisibilityConfig::default())
        }
        "rrt" | "rrt_connect" | "rrt_star" | "informed_rrt_star" | "visibility" => {
            return Err(ParameterError::new(
                "preset",
                format!("{planner} has no presets"),
            ))
        }
        "mrrt" => PlannerConfig::Mrrt(MrrtConfig::preset(&preset)?),
        other => return Err(unknown_planner(other)),
    };
    for (k, v) in params {
        if k == "preset" {
            continue;
        }
        match cfg.set(k, v) {
            Ok(()) => {}
            Err(e) if e.message.starts_with("unknown parameter") => {
                let post_applies = planner != "visibility" || k == "min_turn_radius";
                let set = if post_applies {
                    post.set(k, v)
                } else {
                    Err(ParameterError::new(k.as_str(), "unknown parameter"))
                };
                set.map_err(|pe| {
                    if pe.message.starts_with("unknown parameter") {
                        let names: Vec<&str> = param_specs(planner)
                            .unwrap_or_default()
                            .iter()
                            .map(|s| s.name)
                            .collect();
                        ParameterError::new(
                            k.as_str(),
                            format!(
                                "unknown parameter for {planner}; known: {}",
                                names.join(", ")
                            ),
                        )
                    } else {
                        pe
                    }
                })?;
            }
            Err(e) => return Err(e),
        }
    }
    Ok((cfg, post))
}

/// Every parameter of `planner`, with its default, unit, range and meaning.
pub fn param_specs(planner: &str) -> Result<Vec<ParamSpec>, ParameterError> {
    let mut specs = match planner {
        "rrt" => RrtConfig::specs(),
        "rrt_connect" => RrtConnectConfig::specs(),
        "visibility" => VisibilityConfig::specs(),
        "rrt_star" | "informed_rrt_star" => {
            let d = rrt_star_default(planner).to_json();
            RrtStarConfig::specs()
                .into_iter()
                .map(|mut s| {
                    s.default = d[s.name].clone();
                    s
                })
                .collect()
        }
        "mrrt" => {
            let mut v = vec![ParamSpec {
                name: "preset",
                kind: "one of: default paper",
                default: Value::String("default".into()),
                min: None,
                max: None,
                unit: "",
                doc: "Named configuration applied before the other parameters: default (our best) or paper (the paper's §4 procedure, unchanged).",
            }];
            v.extend(MrrtConfig::specs());
            v
        }
        other => return Err(unknown_planner(other)),
    };
    let post = default_post(planner, "default").to_json();
    for mut s in PostConfig::specs()
        .into_iter()
        .filter(|s| planner != "visibility" || s.name == "min_turn_radius")
    {
        s.default = post[s.name].clone();
        specs.push(s);
    }
    Ok(specs)
}

fn ser_finite<S: Serializer>(x: &Real, s: S) -> Result<S::Ok, S::Error> {
    if x.is_finite() {
        s.serialize_f64(*x)
    } else {
        s.serialize_none()
    }
}

/// Seconds spent in each phase.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Timing {
    /// Tree search.
    pub search: Real,
    /// Pruning and tightening.
    pub prune: Real,
    /// Smoothing (and repair).
    pub smooth: Real,
    /// All of it.
    pub total: Real,
}

impl Timing {
    /// The phases as `(name, seconds)`, named and ordered as in the record.
    pub fn named(&self) -> [(&'static str, Real); 4] {
        [
            ("search", self.search),
            ("prune", self.prune),
            ("smooth", self.smooth),
            ("total", self.total),
        ]
    }
}

/// Search statistics.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Stats {
    /// Iterations (samples drawn).
    pub iterations: u64,
    /// Nodes in the tree.
    pub tree_nodes: usize,
    /// Rounds of search.
    pub rounds: u32,
    /// The area's half-width d_free in each round, metres.
    pub round_widths: Vec<Real>,
    /// Point, segment and curve collision queries, all phases.
    pub collision_checks: u64,
}

/// The tree as the result file stores it.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct TreeRecord {
    /// Node positions, root first.
    pub points: Vec<Point>,
    /// Parent of each node, -1 for the root.
    pub parents: Vec<i64>,
}

impl TreeRecord {
    /// The start tree, followed by the goal tree of a bidirectional search (its root's parent
    /// is -1 too, and its other parents are offset by the start tree's size).
    fn from_trees(start: &crate::planners::Tree, goal: Option<&crate::planners::Tree>) -> Self {
        let mut rec = TreeRecord {
            points: start.points().to_vec(),
            parents: start.parent_indices(),
        };
        if let Some(g) = goal {
            let off = rec.points.len() as i64;
            rec.points.extend_from_slice(g.points());
            rec.parents.extend(
                g.parent_indices()
                    .into_iter()
                    .map(|p| if p < 0 { p } else { p + off }),
            );
        }
        rec
    }
}

/// Everything a plan produced: the `mrrt-result/1` record.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlanResult {
    /// Always `"mrrt-result/1"`.
    pub format: &'static str,
    /// Planner name.
    pub planner: String,
    /// Seed used.
    pub seed: u64,
    /// How the search ended.
    pub status: Status,
    /// The resolved parameters.
    pub params: Params,
    /// Start.
    pub start: Point,
    /// Goal.
    pub goal: Point,
    /// The tree path.
    pub raw_path: Vec<Point>,
    /// The path after greedy deletion (and tightening, when on): the polyline smoothed.
    pub pruned_path: Vec<Point>,
    /// The final path.
    pub pieces: Vec<Piece>,
    /// Exact arc length of `pieces` (null when no path).
    #[serde(serialize_with = "ser_finite")]
    pub length: Real,
    /// Largest curvature along `pieces` (null when unbounded: a sharp corner, or no path).
    #[serde(serialize_with = "ser_finite")]
    pub max_curvature: Real,
    /// R_min used, metres.
    pub min_turn_radius: Real,
    /// Whether every corner meets R_min and is collision-free.
    pub curvature_ok: bool,
    /// Each smoothed corner: cut, curvature, feasibility.
    pub corners: Vec<CornerReport>,
    /// What the repair step did.
    pub repair: RepairReport,
    /// Seconds per phase.
    pub timing: Timing,
    /// Statistics.
    pub stats: Stats,
    /// The search tree.
    pub tree: TreeRecord,
    /// The search-area polygon of each round (empty for RRT).
    pub areas: Vec<Vec<Point>>,
    /// rho, the obstacle coverage density of Eq. 1.
    pub rho: Real,
}

/// The resolved parameters of a plan (every declared one, defaults included): kept as the
/// configurations and written out only when the record is (a plan that is never saved never
/// pays for building that map).
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    config: PlannerConfig,
    post: PostConfig,
}

impl Params {
    /// The parameters as the record's JSON object: the planner's, then the post-processing's
    /// (the exact planner has only `min_turn_radius` of those).
    pub fn to_value(&self) -> Value {
        let mut v = self.config.to_json();
        if let (Value::Object(m), Value::Object(p)) = (&mut v, self.post.to_json()) {
            if matches!(self.config, PlannerConfig::Visibility(_)) {
                if let Some(r) = p.get("min_turn_radius") {
                    m.insert("min_turn_radius".into(), r.clone());
                }
            } else {
                m.extend(p);
            }
        }
        v
    }
}

impl Serialize for Params {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.to_value().serialize(s)
    }
}

impl PlanResult {
    /// Whether a path was found.
    pub fn ok(&self) -> bool {
        self.status == Status::Exact
    }
    /// The record as JSON text.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("a result always serialises")
    }
}

/// The record without its bulk (the tree, the search areas, the raw tree path, the resolved
/// parameters and the per-corner reports): what a caller needs at once, serialised exactly as
/// those fields of the full record are. A binding
/// hands this over eagerly and the rest only when asked.
#[derive(Debug, Serialize)]
pub struct PlanSummary<'a> {
    /// Always `"mrrt-result/1"`.
    pub format: &'static str,
    /// Planner name.
    pub planner: &'a str,
    /// Seed used.
    pub seed: u64,
    /// How the search ended.
    pub status: Status,
    /// Start.
    pub start: Point,
    /// Goal.
    pub goal: Point,
    /// The polyline smoothed.
    pub pruned_path: &'a [Point],
    /// The final path.
    pub pieces: &'a [Piece],
    /// Exact arc length of `pieces` (null when no path).
    #[serde(serialize_with = "ser_finite")]
    pub length: Real,
    /// Largest curvature along `pieces` (null when unbounded).
    #[serde(serialize_with = "ser_finite")]
    pub max_curvature: Real,
    /// R_min used, metres.
    pub min_turn_radius: Real,
    /// Whether every corner meets R_min and is collision-free.
    pub curvature_ok: bool,
    /// What the repair step did.
    pub repair: &'a RepairReport,
    /// Seconds per phase.
    pub timing: Timing,
    /// Statistics.
    pub stats: &'a Stats,
    /// rho, the obstacle coverage density of Eq. 1.
    pub rho: Real,
}

impl PlanResult {
    /// The record without the tree, the areas, the raw path, the parameters and the corners.
    pub fn summary(&self) -> PlanSummary<'_> {
        PlanSummary {
            format: self.format,
            planner: &self.planner,
            seed: self.seed,
            status: self.status,
            start: self.start,
            goal: self.goal,
            pruned_path: &self.pruned_path,
            pieces: &self.pieces,
            length: self.length,
            max_curvature: self.max_curvature,
            min_turn_radius: self.min_turn_radius,
            curvature_ok: self.curvature_ok,
            repair: &self.repair,
            timing: self.timing,
            stats: &self.stats,
            rho: self.rho,
        }
    }
}

/// Plan from the scenario's start to its goal.
pub fn plan(
    world: &World,
    planner: &str,
    seed: u64,
    params: &Map<String, Value>,
) -> Result<PlanResult, ParameterError> {
    let s = world.scenario();
    plan_between(world, s.start, s.goal, planner, seed, params)
}

/// Plan between any two states of the world (replanning starts anywhere).
pub fn plan_between(
    world: &World,
    start: Point,
    goal: Point,
    planner: &str,
    seed: u64,
    params: &Map<String, Value>,
) -> Result<PlanResult, ParameterError> {
    let (cfg, post) = resolve(planner, params)?;
    Ok(run(world, start, goal, planner, seed, &cfg, &post))
}

/// Run a resolved configuration.
pub fn run(
    world: &World,
    start: Point,
    goal: Point,
    planner: &str,
    seed: u64,
    cfg: &PlannerConfig,
    post: &PostConfig,
) -> PlanResult {
    if let PlannerConfig::Visibility(c) = cfg {
        return run_visibility(world, start, goal, planner, seed, c, post);
    }
    let t0 = Instant::now();
    let r_min = turn_radius(world, post);
    let margin = plan_margin(world, start, goal, post);
    let margin_world = (margin > 0.0).then(|| world.with_margin(margin));
    let search_in = |checker: &Counting<&DiskWorld>| -> SearchOutcome {
        let mut rng = Rng::new(seed);
        match cfg {
            PlannerConfig::Rrt(c) => Rrt::new(c.clone()).solve(checker, start, goal, &mut rng),
            PlannerConfig::Mrrt(c) => {
                let density = Density {
                    rho: world.coverage_density(),
                    static_area: world.static_area(),
                };
                Mrrt {
                    config: c.clone(),
                    density: Some(density),
                }
                .solve(checker, start, goal, &mut rng)
            }
            PlannerConfig::RrtConnect(c) => {
                RrtConnect::new(c.clone()).solve(checker, start, goal, &mut rng)
            }
            PlannerConfig::RrtStar(c) => {
                RrtStar::new(c.clone()).solve(checker, start, goal, &mut rng)
            }
            PlannerConfig::Visibility(_) => unreachable!("run_visibility answers it"),
        }
    };
    let checker = Counting::new(world.checker());
    let (search, plan_checker) = match &margin_world {
        Some(mw) => {
            let with_margin = Counting::new(&**mw);
            let found = search_in(&with_margin);
            if found.status == Status::Exact {
                (found, Some(with_margin))
            } else {
                // No path keeps the margin (a gap narrower than it): plan without.
                (search_in(&checker), None)
            }
        }
        None => (search_in(&checker), None),
    };
    let t_search = t0.elapsed().as_secs_f64();
    let params = Params {
        config: cfg.clone(),
        post: post.clone(),
    };
    let mut result = PlanResult {
        format: RESULT_FORMAT,
        planner: planner.to_string(),
        seed,
        status: search.status,
        params,
        start,
        goal,
        raw_path: search.path.clone(),
        pruned_path: Vec::new(),
        pieces: Vec::new(),
        length: Real::INFINITY,
        max_curvature: Real::INFINITY,
        min_turn_radius: r_min,
        curvature_ok: false,
        corners: Vec::new(),
        repair: RepairReport::default(),
        timing: Timing {
            search: t_search,
            ..Timing::default()
        },
        stats: Stats {
            iterations: search.iterations,
            tree_nodes: search.tree.len() + search.goal_tree.as_ref().map_or(0, |t| t.len()),
            rounds: search.rounds,
            round_widths: search.round_widths.clone(),
            collision_checks: 0,
        },
        tree: TreeRecord::from_trees(&search.tree, search.goal_tree.as_ref()),
        areas: search.areas.clone(),
        rho: world.coverage_density(),
    };
    if search.status == Status::Exact {
        let t1 = Instant::now();
        let pruned = match &plan_checker {
            Some(mc) => simplify(mc, &search.path, post),
            None => simplify(&checker, &search.path, post),
        };
        let t2 = Instant::now();
        let (polyline, smoothed, repair) = smooth_stage(&checker, &pruned, post, r_min);
        let t3 = Instant::now();
        result.pruned_path = polyline;
        result.length = smoothed.length;
        result.max_curvature = smoothed.max_curvature;
        result.curvature_ok = smoothed.curvature_ok;
        result.pieces = smoothed.pieces;
        result.corners = smoothed.corners;
        result.repair = repair;
        result.timing.prune = (t2 - t1).as_secs_f64();
        result.timing.smooth = (t3 - t2).as_secs_f64();
    }
    result.stats.collision_checks =
        checker.count() + plan_checker.as_ref().map_or(0, |c| c.count());
    result.timing.total = t0.elapsed().as_secs_f64();
    result
}

/// R_min for `post`: its own, or the scenario's.
fn turn_radius(world: &World, post: &PostConfig) -> Real {
    if post.min_turn_radius > 0.0 {
        post.min_turn_radius
    } else {
        world.scenario().min_turn_radius()
    }
}

/// How far from the obstacles the polyline is planned: `clearance · R_min` (never more than the
/// start and goal allow), so that the smoother has room to turn; the curves may use it.
fn plan_margin(world: &World, start: Point, goal: Point, post: &PostConfig) -> Real {
    (post.clearance * turn_radius(world, post))
        .min(0.999 * world.checker().clearance(start))
        .min(0.999 * world.checker().clearance(goal))
}

/// Build, ahead of planning, what a plan from the scenario's start to its goal with these
/// parameters would otherwise build on its first call (the world grown by the clearance
/// margin, kept by `world`, and for M-RRT the clusters of overlapping disks), so that a timed plan measures planning only, as a planner's
/// set-up is excluded elsewhere.
pub fn prepare(
    world: &World,
    planner: &str,
    params: &Map<String, Value>,
) -> Result<(), ParameterError> {
    let (cfg, post) = resolve(planner, params)?;
    if !matches!(cfg, PlannerConfig::Visibility(_)) {
        let s = world.scenario();
        let margin = plan_margin(world, s.start, s.goal, &post);
        let mrrt = matches!(cfg, PlannerConfig::Mrrt(_));
        if margin > 0.0 {
            let w = world.with_margin(margin);
            if mrrt {
                w.prepare_clusters();
            }
        } else if mrrt {
            world.checker().prepare_clusters();
        }
    }
    Ok(())
}

/// The exact planner's record: its lines and arcs as the pieces, the tangent polyline (start,
/// tangent points, goal) as raw and pruned path, no tree and no post-processing.
fn run_visibility(
    world: &World,
    start: Point,
    goal: Point,
    planner: &str,
    seed: u64,
    cfg: &VisibilityConfig,
    post: &PostConfig,
) -> PlanResult {
    let t0 = Instant::now();
    let exact = Visibility::new(cfg.clone()).solve(world.checker(), start, goal);
    let r_min = if post.min_turn_radius > 0.0 {
        post.min_turn_radius
    } else {
        world.scenario().min_turn_radius()
    };
    let params = Params {
        config: PlannerConfig::Visibility(cfg.clone()),
        post: post.clone(),
    };
    let max_curvature = if exact.ok() {
        exact.max_curvature()
    } else {
        Real::INFINITY
    };
    PlanResult {
        format: RESULT_FORMAT,
        planner: planner.to_string(),
        seed,
        status: exact.status,
        params,
        start,
        goal,
        raw_path: exact.polyline.clone(),
        pruned_path: exact.polyline,
        pieces: exact.pieces,
        length: exact.length,
        max_curvature,
        min_turn_radius: r_min,
        curvature_ok: exact.status == Status::Exact && max_curvature <= 1.0 / r_min,
        corners: Vec::new(),
        repair: RepairReport::default(),
        timing: Timing {
            search: exact.seconds,
            total: t0.elapsed().as_secs_f64(),
            ..Timing::default()
        },
        stats: Stats {
            iterations: exact.stats.expanded,
            tree_nodes: 0,
            rounds: exact.stats.passes,
            round_widths: Vec::new(),
            collision_checks: exact.stats.segment_checks,
        },
        tree: TreeRecord::default(),
        areas: Vec::new(),
        rho: world.coverage_density(),
    }
}

/// Greedy deletion then tightening, as `post` asks.
fn simplify<C: CornerQueries + ?Sized>(
    checker: &C,
    raw: &[Point],
    post: &PostConfig,
) -> Vec<Point> {
    let mut p = raw.to_vec();
    if post.prune {
        p = postprocess::prune(checker, &p).0;
    }
    if post.tighten {
        p = postprocess::tighten(checker, &p).0;
    }
    p
}

fn smooth_stage<C: CornerQueries + ?Sized>(
    checker: &C,
    path: &[Point],
    post: &PostConfig,
    r_min: Real,
) -> (Vec<Point>, Smoothed, RepairReport) {
    let opts = SmoothOptions {
        min_turn_radius: r_min,
        mode: post.smoothing,
    };
    // Every curve, cut and line of the smoothing lies in the hull of the polyline.
    let checker = &Scoped::new(checker, path);
    if post.repair && post.smoothing != SmoothMode::None {
        postprocess::smooth_with_repair(checker, path, &opts)
    } else {
        (
            path.to_vec(),
            postprocess::smooth(checker, path, &opts),
            RepairReport::default(),
        )
    }
}

/// Greedy node deletion (§3.4) of any free polyline in `world`.
pub fn prune_path(world: &World, path: &[Point]) -> Vec<Point> {
    postprocess::prune(world.checker(), path).0
}

/// Tightening of any free polyline in `world` (see [`postprocess::tighten`]).
pub fn tighten_path(world: &World, path: &[Point]) -> Vec<Point> {
    postprocess::tighten(world.checker(), path).0
}

/// What [`smooth_path`] returns.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SmoothOutput {
    /// The polyline actually smoothed (after repair, if any).
    pub polyline: Vec<Point>,
    /// Pieces.
    pub pieces: Vec<Piece>,
    /// Exact length.
    #[serde(serialize_with = "ser_finite")]
    pub length: Real,
    /// Largest curvature (null when unbounded).
    #[serde(serialize_with = "ser_finite")]
    pub max_curvature: Real,
    /// R_min used.
    pub min_turn_radius: Real,
    /// Whether every corner is feasible.
    pub curvature_ok: bool,
    /// Corner reports.
    pub corners: Vec<CornerReport>,
    /// What repair did.
    pub repair: RepairReport,
}

/// Smooth any free polyline in `world`. `params` may hold `smoothing`, `repair` and
/// `min_turn_radius` (the post-processing parameters; `prune`/`tighten` apply first when set).
pub fn smooth_path(
    world: &World,
    path: &[Point],
    params: &Map<String, Value>,
) -> Result<SmoothOutput, ParameterError> {
    let mut post = PostConfig {
        prune: false,
        tighten: false,
        ..PostConfig::default()
    };
    for (k, v) in params {
        post.set(k, v)?;
    }
    if path.len() < 2 || path.iter().any(|p| !p.is_finite()) {
        return Err(ParameterError::new(
            "path",
            "needs at least two points, all finite",
        ));
    }
    let r_min = if post.min_turn_radius > 0.0 {
        post.min_turn_radius
    } else {
        world.scenario().min_turn_radius()
    };
    let simplified = simplify(world.checker(), path, &post);
    let (polyline, s, repair) = smooth_stage(world.checker(), &simplified, &post, r_min);
    Ok(SmoothOutput {
        polyline,
        pieces: s.pieces,
        length: s.length,
        max_curvature: s.max_curvature,
        min_turn_radius: r_min,
        curvature_ok: s.curvature_ok,
        corners: s.corners,
        repair,
    })
}

/// One inflated disk, and where it came from.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DiskInfo {
    /// Centre.
    pub center: Point,
    /// Inflated radius.
    pub radius: Real,
    /// `obstacles`, `static_nodes` or `mobile_nodes`.
    pub kind: &'static str,
    /// Index within its list in the scenario.
    pub index: usize,
}

/// What a world looks like to the planner.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WorldInfo {
    /// rho (Eq. 1).
    pub rho: Real,
    /// Robot radius.
    pub robot_radius: Real,
    /// R_min in force.
    pub min_turn_radius: Real,
    /// Where the point robot may be: `[xmin, ymin, xmax, ymax]`.
    pub free_bounds: [Real; 4],
    /// Inflated disks.
    pub disks: Vec<DiskInfo>,
}

/// Describe `world`.
pub fn world_info(world: &World) -> WorldInfo {
    let b = world.checker().bounds();
    WorldInfo {
        rho: world.coverage_density(),
        robot_radius: world.scenario().robot_radius(),
        min_turn_radius: world.scenario().min_turn_radius(),
        free_bounds: [b.min.x, b.min.y, b.max.x, b.max.y],
        disks: world
            .inflated_disks()
            .iter()
            .zip(world.origins())
            .map(|(d, &(kind, index))| DiskInfo {
                center: d.center,
                radius: d.radius,
                kind,
                index,
            })
            .collect(),
    }
}

/// Length of a polyline (re-exported for tools).
pub fn path_length(path: &[Point]) -> Real {
    polyline_length(path)
}

/// Run a sensor-network mission (`mrrt wsn`, docs/wsn.md): coverage before and after the
/// scenario's failures, targets, assignment, reservations, the `mrrt-wsn/1` report.
pub fn wsn_mission(
    scenario: &crate::world::Scenario,
    params: &Map<String, Value>,
) -> Result<crate::wsn::WsnReport, crate::wsn::WsnError> {
    crate::wsn::wsn_mission(scenario, params)
}

/// Every parameter of a mission: its own, then the M-RRT planner's.
pub fn wsn_param_specs() -> Vec<ParamSpec> {
    crate::wsn::wsn_param_specs()
}

#[cfg(test)]
mod tests {
    use super::Timing;

    #[test]
    fn named_timing_matches_the_record() {
        let t = Timing {
            search: 1.0,
            prune: 2.0,
            smooth: 3.0,
            total: 6.0,
        };
        let record = serde_json::to_value(t).expect("serialises");
        let fields = record.as_object().expect("an object");
        assert_eq!(fields.len(), t.named().len());
        for (name, seconds) in t.named() {
            assert_eq!(fields[name].as_f64(), Some(seconds), "{name}");
        }
    }
}
