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
mod record;

pub use config::{PlannerConfig, PlannerKind};
pub use record::{
    Params, PathRecord, PlanResult, Stats, Summary, Timing, TreeRecord, RESULT_FORMAT,
};

use crate::geometry::{Point, Real};
use crate::planners::{Density, Mrrt, Rrt, RrtConnect, RrtStar, SearchOutcome, Status};
use crate::postprocess::{
    self, CornerQueries, PostConfig, RepairReport, Scoped, SmoothMode, SmoothOptions,
};
use crate::reference::{grid_shortest_path, Visibility, VisibilityConfig};
use crate::sampling::Rng;
use crate::world::{CollisionChecker, Counting, CoverageQueries, MapWorld, World};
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
    let r_min = turn_radius(world, post);
    if let PlannerConfig::Visibility(c) = cfg {
        return exact_plan(world, start, goal, c, post, r_min, seed);
    }
    let t0 = Instant::now();
    // The search, `clearance · R_min` from the obstacles where a path keeps that margin.
    let checker = Counting::new(world.checker());
    let margin = plan_margin(world, start, goal, post.clearance * r_min);
    let margin_world = (margin > 0.0).then(|| world.with_margin(margin));
    let density = Density {
        rho: world.coverage_density(),
        static_area: world.static_area(),
    };
    let search_in = |c: &Counting<&MapWorld>| search(density, c, cfg, start, goal, seed);
    let (found, margin_checker) = match &margin_world {
        Some(mw) => {
            let with_margin = Counting::new(&**mw);
            let found = search_in(&with_margin);
            if found.status == Status::Exact {
                (found, Some(with_margin))
            } else {
                // No path keeps the margin (a gap narrower than it): plan without, in what is
                // left of the one time limit.
                let left = cfg.with_time_left(cfg.time_limit() - t0.elapsed().as_secs_f64());
                (search(density, &checker, &left, start, goal, seed), None)
            }
        }
        None => (search_in(&checker), None),
    };
    let t_search = t0.elapsed().as_secs_f64();
    let (path, t_prune, t_smooth) = if found.status == Status::Exact && start == goal {
        (PathRecord::standing(start, r_min), 0.0, 0.0)
    } else if found.status == Status::Exact {
        let t1 = Instant::now();
        // §3.4: greedy deletion, then tightening, in the world the search used.
        let pruned = match &margin_checker {
            Some(mc) => simplify(mc, &found.path, post),
            None => simplify(&checker, &found.path, post),
        };
        let t2 = Instant::now();
        // §3.5: smoothing within R_min in the true world, then repair.
        let path = smooth_stage(&checker, pruned, post, r_min);
        let t3 = Instant::now();
        (path, (t2 - t1).as_secs_f64(), (t3 - t2).as_secs_f64())
    } else {
        (PathRecord::none(r_min), 0.0, 0.0)
    };
    let collision_checks = checker.count() + margin_checker.as_ref().map_or(0, |c| c.count());
    PlanResult {
        format: RESULT_FORMAT,
        planner: cfg.kind().name(),
        seed,
        status: found.status,
        params: Params {
            config: cfg.clone(),
            post: post.clone(),
        },
        start,
        goal,
        raw_path: found.path,
        path,
        stats: Stats {
            iterations: found.iterations,
            tree_nodes: found.tree.len() + found.goal_tree.as_ref().map_or(0, |t| t.len()),
            rounds: found.rounds,
            round_widths: found.round_widths,
            collision_checks,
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

/// One search of a sampling planner in any world that answers the collision and coverage
/// queries, its random numbers drawn from `seed`; `density` is the world's Eq. 1 figures.
fn search<C: CoverageQueries + ?Sized>(
    density: Density,
    checker: &C,
    cfg: &PlannerConfig,
    start: Point,
    goal: Point,
    seed: u64,
) -> SearchOutcome {
    let mut rng = Rng::new(seed);
    match cfg {
        PlannerConfig::Rrt(c) => Rrt::new(c.clone()).solve(checker, start, goal, &mut rng),
        PlannerConfig::Mrrt(c) => Mrrt {
            config: c.clone(),
            density: Some(density),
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
    start: Point,
    goal: Point,
    cfg: &VisibilityConfig,
    post: &PostConfig,
    r_min: Real,
    seed: u64,
) -> PlanResult {
    let t0 = Instant::now();
    // On a grid (the registry refuses a grid with disks) the grid's own exact search.
    let exact = match world.checker().cells() {
        Some(cells) => grid_shortest_path(cells, start, goal, cfg.time_limit),
        None => Visibility::new(cfg.clone()).solve(world.disks(), start, goal),
    };
    let max_curvature = if exact.ok() {
        exact.max_curvature()
    } else {
        Real::INFINITY
    };
    PlanResult {
        format: RESULT_FORMAT,
        planner: PlannerKind::Visibility.name(),
        seed,
        status: exact.status,
        params: Params {
            config: PlannerConfig::Visibility(cfg.clone()),
            post: post.clone(),
        },
        start,
        goal,
        raw_path: exact.polyline.clone(),
        path: PathRecord {
            polyline: exact.polyline,
            pieces: exact.pieces,
            length: exact.length,
            max_curvature,
            min_turn_radius: r_min,
            curvature_ok: exact.status == Status::Exact && max_curvature <= 1.0 / r_min,
            corners: Vec::new(),
            repair: RepairReport::default(),
        },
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
fn plan_margin(world: &World, start: Point, goal: Point, wanted: Real) -> Real {
    wanted
        .min(0.999 * world.checker().clearance(start))
        .min(0.999 * world.checker().clearance(goal))
}

/// Build, ahead of planning, what a plan from `start` to `goal` with these configurations
/// would otherwise build on its first call (the world grown by the clearance margin, kept by
/// `world`, and for M-RRT the clusters of overlapping disks), so that a timed plan measures
/// planning only, as a planner's set-up is excluded elsewhere.
pub fn prepare(world: &World, start: Point, goal: Point, cfg: &PlannerConfig, post: &PostConfig) {
    if matches!(cfg, PlannerConfig::Visibility(_)) {
        return;
    }
    let margin = plan_margin(
        world,
        start,
        goal,
        post.clearance * turn_radius(world, post),
    );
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
