//! The plan pipeline, typed end to end: the search (in the world grown by the clearance
//! margin when a path keeps it), greedy node deletion (§3.4), tightening, smoothing with a
//! guaranteed turning radius (§3.5) and repair, written into one [`PlanResult`], the
//! `mrrt-result/1` record. Tools reach it by name through [`crate::registry`]; Rust callers
//! build the configurations ([`PlannerConfig`], [`PostConfig`]) directly.
//!
//! ```
//! use mrrt_core::pipeline::{plan, PlannerConfig};
//! use mrrt_core::planners::MrrtConfig;
//! use mrrt_core::postprocess::PostConfig;
//! use mrrt_core::scenarios::Builtin;
//! use mrrt_core::World;
//! let world = World::new(Builtin::by_name("low_density").unwrap().generate(0)).unwrap();
//! let s = world.scenario();
//! let cfg = PlannerConfig::Mrrt(MrrtConfig::default());
//! let r = plan(&world, s.start, s.goal, &cfg, &PostConfig::default(), 0);
//! assert!(r.ok() && r.path.curvature_ok);
//! ```

mod config;
pub mod ends;
mod record;

pub use ends::Ends;

pub use config::{PlannerConfig, PlannerKind};
pub use record::{
    Params, PathRecord, PlanResult, Stats, Summary, Timing, TreeRecord, RESULT_FORMAT,
};

use crate::geometry::{Point, Pose, Real};
use crate::path::Piece;
use crate::planners::{
    dubins_connect, Density, DubinsConnectConfig, DubinsOutcome, Mrrt, Rrt, RrtConnect,
    RrtConnectConfig, RrtStar, SearchOutcome, Status, Steering,
};
use crate::postprocess::{
    self, CornerQueries, PostConfig, RepairReport, Scoped, SmoothMode, SmoothOptions,
};
use crate::reference::{
    grid_shortest_path, map_shortest_path, polygon_shortest_path, Visibility, VisibilityConfig,
};
use crate::sampling::Rng;
use crate::world::{CollisionChecker, Counting, CoverageQueries, MapWorld, World};
use std::sync::Arc;
use std::time::Instant;

/// Plan from `start` to `goal` in `world` (any two states: replanning starts anywhere), as
/// Fig. 14 ends: search, delete nodes greedily, tighten, smooth within R_min, repair.
/// Deterministic for a seed. Collision queries of every phase are counted in
/// `stats.collision_checks`; the exact planner ([`PlannerConfig::Visibility`]) returns its
/// lines and arcs without post-processing.
pub fn plan(
    world: &World,
    start: Point,
    goal: Point,
    cfg: &PlannerConfig,
    post: &PostConfig,
    seed: u64,
) -> PlanResult {
    plan_ends(world, &Ends::points(start, goal), cfg, post, seed)
}

/// A world as a plan uses it: the scenario's own, or one grown by a margin.
enum Held<'a> {
    Own(&'a MapWorld),
    Grown(Arc<MapWorld>),
}

impl std::ops::Deref for Held<'_> {
    type Target = MapWorld;
    fn deref(&self) -> &MapWorld {
        match self {
            Held::Own(w) => w,
            Held::Grown(w) => w,
        }
    }
}

/// `world`'s checker grown by `margin` metres (itself for 0).
fn grown(world: &World, margin: Real) -> Held<'_> {
    if margin > 0.0 {
        Held::Grown(world.with_margin(margin))
    } else {
        Held::Own(world.checker())
    }
}

/// The margins a plan uses, each metres beyond the hard clearance: the search's (preferred
/// clearance and room to turn), and for each candidate of the trade between clearance and
/// length, the polyline's and the curves'.
struct Margins {
    search: Real,
    candidates: Vec<(Real, Real)>,
    /// Whether the last candidate simplifies the polyline of the one before it again against
    /// the obstacles themselves (no margin), when [`pull_tight_gain`] promises enough, rather
    /// than the search's path.
    pull_tight: bool,
}

impl Margins {
    fn of(base: &MapWorld, ends: &Ends, post: &PostConfig, r_min: Real) -> Margins {
        let cap = |m: Real| plan_margin(base, ends.start, ends.goal, m);
        let turn = post.turn_margin * r_min;
        let prefer = post.preferred_clearance;
        let mut candidates: Vec<(Real, Real)> = if prefer > 0.0 {
            [1.0, 0.5, 0.0]
                .iter()
                .map(|k| (cap(k * prefer + turn), cap(k * prefer)))
                .collect()
        } else {
            vec![(cap(turn), 0.0)]
        };
        // The room to turn is for the smoothing: where the curves fit without it (an
        // obstacle's rim bends no tighter than R_min), the polyline pulled tight against the
        // obstacles is shorter, and the better of the two is kept.
        let pull_tight = post.tighten && candidates.last().is_some_and(|&(line, _)| line > 0.0);
        if pull_tight {
            candidates.push((0.0, 0.0));
        }
        Margins {
            search: cap(prefer + turn),
            candidates,
            pull_tight,
        }
    }
}

/// Plan between two ends, each with an optional heading (see [`plan`] and [`ends`]): the
/// path keeps the hard clearance, trades the preferred one against length, leaves and arrives
/// along the headings, and ends in the goal region.
pub fn plan_ends(
    world: &World,
    ends: &Ends,
    cfg: &PlannerConfig,
    post: &PostConfig,
    seed: u64,
) -> PlanResult {
    let (start, goal) = (ends.start, ends.goal);
    let r_min = turn_radius(world, post);
    if let PlannerConfig::Visibility(c) = cfg {
        return exact_plan(world, ends, c, post, r_min, seed);
    }
    if let PlannerConfig::RrtConnect(c) = cfg {
        if c.steering == Steering::Dubins {
            return dubins_plan(world, ends, cfg, c, post, r_min, seed);
        }
    }
    let t0 = Instant::now();
    let base = grown(world, post.clearance);
    let checker = Counting::new(&*base);
    let margins = Margins::of(&base, ends, post, r_min);
    let density = Density {
        rho: world.coverage_density(),
        static_area: world.static_area(),
    };
    let mut checks = 0;
    // The search, the margins further from the obstacles where a path keeps them.
    let mut found = None;
    if margins.search > 0.0 {
        let held = grown(world, post.clearance + margins.search);
        let with_margin = Counting::new(&*held);
        let f = search(density, &with_margin, cfg, start, goal, seed, true);
        checks += with_margin.count();
        if f.status == Status::Exact {
            found = Some((f, true));
        }
    }
    let (mut found, kept_margin) = found.unwrap_or_else(|| {
        // No path keeps the margin (a gap narrower than it): plan without, in what is left
        // of the one time limit.
        let cfg = match margins.search > 0.0 {
            true => cfg.with_time_left(cfg.time_limit() - t0.elapsed().as_secs_f64()),
            false => cfg.clone(),
        };
        (
            search(density, &checker, &cfg, start, goal, seed, false),
            false,
        )
    });
    let t_search = t0.elapsed().as_secs_f64();
    let mut status = found.status;
    let mut reason = None;
    let (path, t_prune, t_smooth) = if found.status == Status::Exact && start == goal {
        // Standing at the goal, or turning on the spot by the shortest free Dubins loop.
        match ends::turn_in_place(&checker, ends, r_min) {
            Ok(None) => (PathRecord::standing(start, r_min), 0.0, 0.0),
            Ok(Some(pieces)) => {
                let mut path = PathRecord::standing(start, r_min);
                path.set_pieces(pieces);
                (path, 0.0, 0.0)
            }
            Err(failure) => {
                status = Status::NoPath;
                reason = Some(failure.reason(r_min));
                (PathRecord::none(r_min), 0.0, 0.0)
            }
        }
    } else if found.status == Status::Exact {
        let (candidates, pull_tight) = match kept_margin {
            true => (margins.candidates.clone(), margins.pull_tight),
            false => (vec![(0.0, 0.0)], false),
        };
        let (mut t_prune, mut t_smooth) = (0.0, 0.0);
        let mut best: Option<(Real, PathRecord, Real, Option<Vec<Point>>)> = None;
        // The polyline, guide's way and line margin of the candidate before the pull-tight
        // one, kept only for it.
        let mut previous: Option<(Vec<Point>, Option<Vec<Point>>, Real)> = None;
        let last = candidates.len() - 1;
        for (i, (line_margin, curve_margin)) in candidates.into_iter().enumerate() {
            let t1 = Instant::now();
            // §3.4: greedy deletion, then tightening, in a world the found path is free in.
            let line_world = grown(world, post.clearance + line_margin);
            let line_checker = Counting::new(&*line_world);
            let (pruned, way) = match previous.take() {
                // Free in a world grown further, so free in this one: simplified again, it
                // is pulled against the obstacles.
                Some((p, way, margin)) => {
                    let gain = pull_tight_gain(&p, margin);
                    if gain <= PULL_TIGHT * crate::path::polyline_length(&p) {
                        break;
                    }
                    (simplify(&line_checker, &p, post), way)
                }
                None => {
                    let pruned = simplify(&line_checker, &found.path, post);
                    match second_way(cfg, &found, &line_checker, &pruned, t0, post) {
                        Some((raw, alt)) => (alt, Some(raw)),
                        None => (pruned, None),
                    }
                }
            };
            if pull_tight && i + 1 == last {
                previous = Some((pruned.clone(), way.clone(), line_margin));
            }
            checks += line_checker.count();
            let t2 = Instant::now();
            // §3.5: smoothing within R_min, then repair.
            let curve_world = grown(world, post.clearance + curve_margin);
            let curve_checker = Counting::new(&*curve_world);
            let rec = smooth_stage(&curve_checker, pruned, post, r_min);
            checks += curve_checker.count();
            t_prune += (t2 - t1).as_secs_f64();
            t_smooth += t2.elapsed().as_secs_f64();
            let cost = path_cost(world, &rec, post);
            let better = match &best {
                None => true,
                Some((c, b, _, _)) => (rec.curvature_ok, -cost) > (b.curvature_ok, -*c),
            };
            if better {
                best = Some((cost, rec, curve_margin, way));
            }
        }
        let (_, mut path, curve_margin, way) = best.expect("one candidate at least");
        if let Some(raw) = way {
            // The guide's way is what was pruned: the record's raw path and flag say so.
            (found.path, found.guided) = (raw, true);
        }
        let t3 = Instant::now();
        if ends.has_heading() {
            // The lead-in and lead-out keep the curves' margin where they can, else only the
            // hard clearance.
            let fit = |c: &dyn CollisionChecker| {
                ends::fit_headings(c, &path.pieces, ends, post.goal_yaw_tolerance, r_min)
            };
            let kept = if curve_margin > 0.0 {
                let held = grown(world, post.clearance + curve_margin);
                let with_margin = Counting::new(&*held);
                let fitted = fit(&with_margin).ok();
                checks += with_margin.count();
                fitted
            } else {
                None
            };
            match kept.map_or_else(|| fit(&checker), Ok) {
                Ok(pieces) => path.set_pieces(pieces),
                Err(failure) => {
                    status = Status::NoPath;
                    reason = Some(failure.reason(r_min));
                    path = PathRecord::none(r_min);
                }
            }
        }
        // A heading no lead-in meets, or corners the smoother could not bring within R_min,
        // with headings asked for: a car needs a path it can drive, so the car-like search
        // (Dubins curves between poses) gets what is left of the time limit.
        if ends.has_heading() && (status == Status::NoPath || !path.curvature_ok) {
            let left = cfg.time_limit() - t0.elapsed().as_secs_f64();
            if left > 0.0 {
                let (out, dubins) = dubins_search(
                    &checker,
                    ends,
                    r_min,
                    DubinsConnectConfig::default().max_iterations,
                    left,
                    seed,
                );
                if out.status == Status::Exact {
                    status = Status::Exact;
                    reason = None;
                    path = dubins;
                }
            }
        }
        t_smooth += t3.elapsed().as_secs_f64();
        (path, t_prune, t_smooth)
    } else {
        (PathRecord::none(r_min), 0.0, 0.0)
    };
    let mut path = path;
    finish_path(world, &mut path, ends, post);
    checks += checker.count();
    PlanResult {
        format: RESULT_FORMAT,
        planner: cfg.kind().name(),
        seed,
        status,
        reason,
        params: Params {
            config: cfg.clone(),
            post: post.clone(),
        },
        start,
        goal,
        start_yaw: ends.start_yaw,
        goal_yaw: ends.goal_yaw,
        raw_path: found.path,
        path,
        stats: Stats {
            iterations: found.iterations,
            tree_nodes: found.tree.len() + found.goal_tree.as_ref().map_or(0, |t| t.len()),
            rounds: found.rounds,
            round_widths: found.round_widths,
            collision_checks: checks,
            guided: found.guided,
        },
        tree: TreeRecord::from_trees(&found.tree, found.goal_tree.as_ref()),
        areas: found.areas,
        rho: world.coverage_density(),
        timing: Timing {
            search: t_search,
            prune: t_prune,
            smooth: t_smooth,
            total: t0.elapsed().as_secs_f64(),
        },
    }
}

/// The car-like baseline's record: RRT-Connect over Dubins curves between poses in the world
/// grown by the hard clearance, shortcut, its lines and arcs final. An end without a yaw faces
/// the other end.
fn dubins_plan(
    world: &World,
    ends: &Ends,
    cfg: &PlannerConfig,
    c: &RrtConnectConfig,
    post: &PostConfig,
    r_min: Real,
    seed: u64,
) -> PlanResult {
    let t0 = Instant::now();
    let (start, goal) = (ends.start, ends.goal);
    let base = grown(world, post.clearance);
    let checker = Counting::new(&*base);
    let (out, mut path) =
        dubins_search(&checker, ends, r_min, c.max_iterations, c.time_limit, seed);
    let polyline = path.polyline.clone();
    finish_path(world, &mut path, ends, post);
    let total = t0.elapsed().as_secs_f64();
    PlanResult {
        format: RESULT_FORMAT,
        planner: cfg.kind().name(),
        seed,
        status: out.status,
        reason: None,
        params: Params {
            config: cfg.clone(),
            post: post.clone(),
        },
        start,
        goal,
        start_yaw: ends.start_yaw,
        goal_yaw: ends.goal_yaw,
        raw_path: polyline,
        path,
        stats: Stats {
            iterations: out.iterations,
            tree_nodes: out.tree_nodes,
            rounds: 0,
            round_widths: Vec::new(),
            collision_checks: checker.count(),
            guided: false,
        },
        tree: TreeRecord::default(),
        areas: Vec::new(),
        rho: world.coverage_density(),
        timing: Timing {
            search: total,
            total,
            ..Timing::default()
        },
    }
}

/// RRT-Connect over Dubins curves from the start pose to the goal pose in `checker` (an end
/// without a yaw faces the other end), and its path's record.
fn dubins_search<C: CollisionChecker + ?Sized>(
    checker: &C,
    ends: &Ends,
    r_min: Real,
    max_iterations: u64,
    time_limit: Real,
    seed: u64,
) -> (DubinsOutcome, PathRecord) {
    let (start, goal) = (ends.start, ends.goal);
    let toward = (goal - start).normalized().map_or(0.0, |d| d.y.atan2(d.x));
    let from = Pose {
        p: start,
        yaw: ends.start_yaw.unwrap_or(toward),
    };
    let to = Pose {
        p: goal,
        yaw: ends.goal_yaw.unwrap_or(toward),
    };
    let dc = DubinsConnectConfig {
        radius: r_min,
        max_iterations,
        time_limit: time_limit.max(1e-6),
        ..DubinsConnectConfig::default()
    };
    let out = dubins_connect(checker, from, to, &dc, &mut Rng::new(seed));
    let polyline: Vec<Point> = out.poses.iter().map(|q| q.p).collect();
    let found = out.status == Status::Exact;
    let path = if found && out.pieces.is_empty() {
        PathRecord::standing(start, r_min)
    } else if found {
        let max_curvature = out
            .pieces
            .iter()
            .map(Piece::max_curvature)
            .fold(0.0, Real::max);
        PathRecord {
            polyline,
            length: out.length,
            max_curvature,
            min_turn_radius: r_min,
            curvature_ok: max_curvature <= 1.0 / r_min,
            corners: Vec::new(),
            repair: RepairReport::default(),
            min_clearance: Real::INFINITY,
            pieces: out.pieces.clone(),
        }
    } else {
        PathRecord::none(r_min)
    };
    (out, path)
}

/// The goal region's cut and the measured clearance of a found path.
fn finish_path(world: &World, path: &mut PathRecord, ends: &Ends, post: &PostConfig) {
    if path.pieces.is_empty() {
        return;
    }
    if post.goal_radius > 0.0 {
        let cut = ends::cut_at_goal(
            &path.pieces,
            ends.goal,
            post.goal_radius,
            ends.goal_yaw,
            post.goal_yaw_tolerance,
        );
        path.set_pieces(cut);
    }
    path.min_clearance = ends::path_clearance(world.checker(), &path.pieces, CLEARANCE_TOLERANCE);
}

/// How closely a path's reported clearance is measured, metres.
const CLEARANCE_TOLERANCE: Real = 1e-4;

/// A smoothed path's cost in the trade between length and the preferred clearance: its
/// length plus `clearance_weight` times the integral of how far it falls short of
/// `clearance + preferred_clearance` (the integral by the midpoint rule, a few hundred
/// samples along the path).
fn path_cost(world: &World, rec: &PathRecord, post: &PostConfig) -> Real {
    let wanted = post.clearance + post.preferred_clearance;
    if post.preferred_clearance <= 0.0 || post.clearance_weight <= 0.0 || !rec.length.is_finite() {
        return rec.length;
    }
    const SAMPLES: usize = 400;
    let step = (rec.length / SAMPLES as Real).max(1e-3);
    let mut shortfall = 0.0;
    for piece in &rec.pieces {
        let len = piece.length();
        let n = (len / step).ceil().max(1.0) as usize;
        for k in 0..n {
            let p = piece.eval((k as Real + 0.5) / n as Real);
            let d = world.checker().obstacle_clearance(p);
            shortfall += (wanted - d).max(0.0) * len / n as Real;
        }
    }
    rec.length + post.clearance_weight * shortfall
}

/// One search of a sampling planner in any world that answers the collision and coverage
/// queries, its random numbers drawn from `seed`; `density` is the world's Eq. 1 figures;
/// `optional` when the plan falls back to another world if it fails (see [`Mrrt::optional`]).
fn search<C: CoverageQueries + ?Sized>(
    density: Density,
    checker: &C,
    cfg: &PlannerConfig,
    start: Point,
    goal: Point,
    seed: u64,
    optional: bool,
) -> SearchOutcome {
    let mut rng = Rng::new(seed);
    match cfg {
        PlannerConfig::Rrt(c) => Rrt::new(c.clone()).solve(checker, start, goal, &mut rng),
        PlannerConfig::Mrrt(c) => Mrrt {
            config: c.clone(),
            density: Some(density),
            optional,
        }
        .solve(checker, start, goal, &mut rng),
        PlannerConfig::RrtConnect(c) => {
            RrtConnect::new(c.clone()).solve(checker, start, goal, &mut rng)
        }
        PlannerConfig::RrtStar(c) => RrtStar::new(c.clone()).solve(checker, start, goal, &mut rng),
        PlannerConfig::Visibility(_) => unreachable!("the exact planner does not sample"),
    }
}

/// The exact planner's record: its lines and arcs as the pieces, the tangent polyline (start,
/// tangent points, goal) as raw and pruned path, no tree and no post-processing.
fn exact_plan(
    world: &World,
    ends: &Ends,
    cfg: &VisibilityConfig,
    post: &PostConfig,
    r_min: Real,
    seed: u64,
) -> PlanResult {
    let (start, goal) = (ends.start, ends.goal);
    let t0 = Instant::now();
    let base = grown(world, post.clearance);
    // On a grid or among polygons alone their own exact search; with disks beside them (or
    // both kinds of map) the corner search over all of them.
    let no_disks = base.disks().disks().is_empty();
    let exact = match (base.cells(), base.polygons()) {
        (Some(cells), None) if no_disks => grid_shortest_path(cells, start, goal, cfg.time_limit),
        (None, Some(polygons)) if no_disks => {
            polygon_shortest_path(polygons, start, goal, cfg.time_limit)
        }
        (None, None) => Visibility::new(cfg.clone()).solve(base.disks(), start, goal),
        _ => map_shortest_path(&base, start, goal, cfg.time_limit),
    };
    let max_curvature = if exact.ok() {
        exact.max_curvature()
    } else {
        Real::INFINITY
    };
    let mut path = PathRecord {
        polyline: exact.polyline.clone(),
        pieces: exact.pieces,
        length: exact.length,
        max_curvature,
        min_turn_radius: r_min,
        curvature_ok: exact.status == Status::Exact && max_curvature <= 1.0 / r_min,
        corners: Vec::new(),
        repair: RepairReport::default(),
        min_clearance: Real::INFINITY,
    };
    finish_path(world, &mut path, ends, post);
    PlanResult {
        format: RESULT_FORMAT,
        planner: PlannerKind::Visibility.name(),
        seed,
        status: exact.status,
        reason: None,
        params: Params {
            config: PlannerConfig::Visibility(cfg.clone()),
            post: post.clone(),
        },
        start,
        goal,
        start_yaw: None,
        goal_yaw: None,
        raw_path: exact.polyline,
        path,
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
            guided: false,
        },
        tree: TreeRecord::default(),
        areas: Vec::new(),
        rho: world.coverage_density(),
    }
}

/// R_min for `post`: its own, or the scenario's.
pub fn turn_radius(world: &World, post: &PostConfig) -> Real {
    if post.min_turn_radius > 0.0 {
        post.min_turn_radius
    } else {
        world.scenario().min_turn_radius()
    }
}

/// How far from the obstacles the polyline is planned: `wanted` (`clearance · R_min`, so that
/// the smoother has room to turn; the curves may use it), never more than the start and goal
/// allow.
fn plan_margin(world: &MapWorld, start: Point, goal: Point, wanted: Real) -> Real {
    wanted
        .min(0.999 * world.clearance(start))
        .min(0.999 * world.clearance(goal))
}

/// Build, ahead of planning, what a plan from `start` to `goal` with these configurations
/// would otherwise build on its first call (the world grown by the clearance margin, kept by
/// `world`, and for M-RRT the clusters of overlapping disks), so that a timed plan measures
/// planning only, as a planner's set-up is excluded elsewhere.
pub fn prepare(world: &World, start: Point, goal: Point, cfg: &PlannerConfig, post: &PostConfig) {
    if matches!(cfg, PlannerConfig::Visibility(_)) {
        return;
    }
    let base = grown(world, post.clearance);
    let margins = Margins::of(
        &base,
        &Ends::points(start, goal),
        post,
        turn_radius(world, post),
    );
    let search = grown(world, post.clearance + margins.search);
    if let PlannerConfig::Mrrt(c) = cfg {
        search.prepare_clusters();
        if c.guide {
            crate::planners::guide::raster_of(&*search);
            if margins.search > 0.0 {
                crate::planners::guide::raster_of(&*base);
                base.prepare_clusters();
            }
        }
    }
    for (line, curve) in margins.candidates {
        grown(world, post.clearance + line);
        grown(world, post.clearance + curve);
    }
}

/// Greedy deletion, tightening and escaping to a shorter homotopy class, as `post` asks.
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
    if post.escape {
        p = postprocess::escape(checker, &p).0;
    }
    p
}

/// The guide's way, raw and then pruned and tightened, when it is shorter than `pruned` (the
/// tree's path after the same steps) and M-RRT's guide is on but did not give the tree's
/// path: a path longer than the straight line by more than [`SECOND_WAY`] may have taken the
/// wrong side of an obstacle, which tightening cannot leave.
fn second_way<C: CoverageQueries + CornerQueries + ?Sized>(
    cfg: &PlannerConfig,
    found: &SearchOutcome,
    checker: &C,
    pruned: &[Point],
    t0: Instant,
    post: &PostConfig,
) -> Option<(Vec<Point>, Vec<Point>)> {
    let PlannerConfig::Mrrt(c) = cfg else {
        return None;
    };
    let (start, goal) = (*pruned.first()?, *pruned.last()?);
    let len = crate::path::polyline_length(pruned);
    if !c.guide || found.guided || len <= start.dist(goal) * (1.0 + SECOND_WAY) {
        return None;
    }
    let deadline = t0 + std::time::Duration::from_secs_f64(c.time_limit);
    let way = crate::planners::guide::guide_path(checker, start, goal, Some(deadline))?;
    let alt = simplify(checker, &way, post);
    (crate::path::polyline_length(&alt) < len - 1e-9).then_some((way, alt))
}

/// What pulling `path`, tight against obstacles grown by `margin`, against the obstacles
/// themselves would save at most where it wraps round them: the margin times the path's
/// total turn (a path offset by `margin` round a convex obstacle is longer by that).
fn pull_tight_gain(path: &[Point], margin: Real) -> Real {
    let turn: Real = path
        .windows(3)
        .filter_map(|w| {
            let (a, b) = ((w[1] - w[0]).normalized()?, (w[2] - w[1]).normalized()?);
            Some(a.cross(b).atan2(a.dot(b)).abs())
        })
        .sum();
    margin * turn
}

/// The least saving, as a share of the polyline's length, that [`pull_tight_gain`]
/// must promise before a plan pulls its polyline tight against the obstacles.
const PULL_TIGHT: Real = 0.002;

/// How much longer than the straight line a tree's path may be before the guide's way is
/// tried beside it ([`second_way`]).
const SECOND_WAY: Real = 0.02;

/// Smoothing within `r_min` as `post` asks, with repair when on.
fn smooth_stage<C: CornerQueries + ?Sized>(
    checker: &C,
    path: Vec<Point>,
    post: &PostConfig,
    r_min: Real,
) -> PathRecord {
    let opts = SmoothOptions {
        min_turn_radius: r_min,
        mode: post.smoothing,
    };
    // Every curve, cut and line of the smoothing lies in the hull of the polyline.
    if post.repair && post.smoothing != SmoothMode::None {
        let (polyline, smoothed, repair) =
            postprocess::smooth_with_repair(&Scoped::new(checker, &path), &path, &opts);
        PathRecord::smoothed(polyline, smoothed, repair, r_min)
    } else {
        let smoothed = postprocess::smooth(&Scoped::new(checker, &path), &path, &opts);
        PathRecord::smoothed(path, smoothed, RepairReport::default(), r_min)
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

/// Post-process any free polyline in `world` as `post` asks (pruning and tightening first when
/// set, then smoothing and repair); `None` when the path has fewer than two points or one that
/// is not finite.
pub fn smooth_path(world: &World, path: &[Point], post: &PostConfig) -> Option<PathRecord> {
    if path.len() < 2 || path.iter().any(|p| !p.is_finite()) {
        return None;
    }
    let simplified = simplify(world.checker(), path, post);
    Some(smooth_stage(
        world.checker(),
        simplified,
        post,
        turn_radius(world, post),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Aabb, Disk};
    use crate::planners::MrrtConfig;
    use crate::world::DiskWorld;

    /// A wall of disks at x = 50 from y = 10 to the top, with a gap at y in (53, 62); from
    /// (10, 45) to (90, 45) the way round its lower end is a path in the wrong class, which
    /// tightening keeps.
    fn wall() -> (DiskWorld, Vec<Disk>) {
        let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(100.0, 100.0));
        let disks: Vec<Disk> = (0..37)
            .map(|i| Point::new(50.0, 11.25 + 2.5 * i as Real))
            .filter(|c| !(53.0..63.0).contains(&c.y))
            .map(|c| Disk::new(c, 1.6))
            .collect();
        (DiskWorld::new(bounds, disks.clone(), 0.0), disks)
    }

    fn free_by_sampling(disks: &[Disk], path: &[Point]) -> bool {
        path.windows(2).all(|w| {
            let n = (w[0].dist(w[1]) / 0.005).ceil().max(1.0) as usize;
            (0..=n).all(|k| {
                let q = w[0] + (w[1] - w[0]) * (k as Real / n as Real);
                disks.iter().all(|d| q.dist(d.center) >= d.radius - 1e-9)
            })
        })
    }

    #[test]
    fn the_guides_way_replaces_a_tree_path_round_the_wrong_end_of_a_wall() {
        let (w, disks) = wall();
        let (s, g) = (Point::new(10.0, 45.0), Point::new(90.0, 45.0));
        // Without escape, which would find the gap itself here.
        let post = PostConfig::default();
        let mut found = SearchOutcome::empty(Status::Exact, s);
        found.path = vec![s, Point::new(50.0, 5.0), g];
        assert!(free_by_sampling(&disks, &found.path));
        let pruned = simplify(&w, &found.path, &post);
        let cfg = PlannerConfig::Mrrt(MrrtConfig::default());
        let t0 = Instant::now();
        let (raw, alt) = second_way(&cfg, &found, &w, &pruned, t0, &post).expect("the gap");
        let len = crate::path::polyline_length;
        assert!(
            len(&alt) < len(&pruned) - 10.0,
            "{} {}",
            len(&alt),
            len(&pruned)
        );
        assert_eq!((raw[0], alt[0], *alt.last().unwrap()), (s, s, g));
        assert!(free_by_sampling(&disks, &raw) && free_by_sampling(&disks, &alt));
        assert!(alt
            .iter()
            .any(|p| (p.x - 50.0).abs() < 3.0 && (52.0..62.0).contains(&p.y)));
        // Not for the paper's procedure, a path the guide gave, or one near the straight line.
        let paper = PlannerConfig::Mrrt(MrrtConfig::paper());
        assert!(second_way(&paper, &found, &w, &pruned, t0, &post).is_none());
        found.guided = true;
        assert!(second_way(&cfg, &found, &w, &pruned, t0, &post).is_none());
        found.guided = false;
        assert!(second_way(&cfg, &found, &w, &alt, t0, &post).is_none());
    }
}
