//! Where tools enter: planners by name, parameters by name (JSON values) resolved into the
//! typed configurations of [`crate::pipeline`], the parameter declarations `mrrt params` lists,
//! and plan-by-name helpers. The CLI, the Python package and the benchmark all come through
//! here, so a parameter is declared once and a bad one is reported the same way everywhere.

mod missions;

pub use missions::{simulate, wsn_mission, wsn_param_specs};

use crate::geometry::{Point, Real};
use crate::params::{ParamSpec, ParameterError};
use crate::pipeline::{self, Ends, PathRecord, PlanResult, PlannerConfig, PlannerKind};
use crate::planners::{MrrtConfig, RrtConfig, RrtConnectConfig, RrtStarConfig};
use crate::postprocess::{PostConfig, SmoothMode};
use crate::reference::VisibilityConfig;
use crate::world::{CollisionChecker, World};
use serde::Serialize;
use serde_json::{Map, Value};
use std::borrow::Cow;

/// A named starting configuration of a planner: its search and post-processing before the
/// given parameters apply.
struct Preset {
    /// Name, as `preset=NAME` selects it.
    name: &'static str,
    /// What it is, for `mrrt params` (which lists a `preset` parameter only for a planner
    /// with several presets; empty otherwise).
    doc: &'static str,
    /// The configurations.
    config: fn() -> (PlannerConfig, PostConfig),
}

/// A planner as tools know it.
struct Entry {
    /// Which planner (its name is the kind's).
    kind: PlannerKind,
    /// Its presets, `default` first.
    presets: &'static [Preset],
}

/// Post-processing off: the path stays the search's polyline (R_min still decides
/// `curvature_ok`).
fn no_post() -> PostConfig {
    PostConfig {
        prune: false,
        tighten: false,
        smoothing: SmoothMode::None,
        repair: false,
        ..PostConfig::default()
    }
}

/// The post-processing parameters the exact planner takes: its path is final, but it keeps a
/// hard clearance, ends in a goal region and is judged against R_min.
const EXACT_POST: [&str; 3] = ["clearance", "goal_radius", "min_turn_radius"];

/// The planners tools can name, in the order they are listed.
const PLANNERS: [Entry; 6] = [
    Entry {
        kind: PlannerKind::Rrt,
        presets: &[Preset {
            name: "default",
            doc: "",
            // The §2 baseline returns its tree path as it is (its post-processed variant is a
            // parameter change away: prune=true tighten=true smoothing=optimal repair=true).
            config: || {
                let post = PostConfig {
                    turn_margin: 0.0,
                    ..no_post()
                };
                (PlannerConfig::Rrt(RrtConfig::default()), post)
            },
        }],
    },
    Entry {
        kind: PlannerKind::Mrrt,
        presets: &[
            Preset {
                name: "default",
                doc: "default (our best)",
                config: || {
                    let cfg = PlannerConfig::Mrrt(MrrtConfig::default());
                    let post = PostConfig {
                        escape: true,
                        ..PostConfig::default()
                    };
                    (cfg, post)
                },
            },
            Preset {
                name: "paper",
                doc: "paper (the paper's §4 procedure, unchanged)",
                // The paper's pipeline: greedy deletion and minimum-angle-priority smoothing.
                config: || {
                    let post = PostConfig {
                        prune: true,
                        smoothing: SmoothMode::Paper,
                        turn_margin: 0.0,
                        ..no_post()
                    };
                    (PlannerConfig::Mrrt(MrrtConfig::paper()), post)
                },
            },
        ],
    },
    Entry {
        kind: PlannerKind::RrtConnect,
        presets: &[Preset {
            name: "default",
            doc: "",
            config: || {
                let cfg = PlannerConfig::RrtConnect(RrtConnectConfig::default());
                (cfg, PostConfig::default())
            },
        }],
    },
    Entry {
        kind: PlannerKind::RrtStar,
        presets: &[Preset {
            name: "default",
            doc: "",
            config: || {
                let cfg = PlannerConfig::RrtStar(RrtStarConfig::default());
                (cfg, PostConfig::default())
            },
        }],
    },
    Entry {
        kind: PlannerKind::InformedRrtStar,
        presets: &[Preset {
            name: "default",
            doc: "",
            config: || {
                let cfg = RrtStarConfig {
                    informed: true,
                    ..RrtStarConfig::default()
                };
                (PlannerConfig::RrtStar(cfg), PostConfig::default())
            },
        }],
    },
    Entry {
        kind: PlannerKind::Visibility,
        presets: &[Preset {
            name: "default",
            doc: "",
            // The exact path is final: no post-processing.
            config: || {
                let cfg = PlannerConfig::Visibility(VisibilityConfig::default());
                (cfg, no_post())
            },
        }],
    },
];

/// The planners, by the names tools use.
pub fn planner_names() -> Vec<&'static str> {
    PLANNERS.iter().map(|e| e.kind.name()).collect()
}

fn entry(planner: &str) -> Result<&'static Entry, ParameterError> {
    PLANNERS
        .iter()
        .find(|e| e.kind.name() == planner)
        .ok_or_else(|| ParameterError::UnknownPlanner {
            given: planner.to_string(),
            known: planner_names(),
        })
}

/// The configurations `params`' `preset` (or the default) selects for `planner`.
fn preset(
    planner: &str,
    params: &Map<String, Value>,
) -> Result<(PlannerConfig, PostConfig), ParameterError> {
    let name = match params.get("preset") {
        None => "default",
        Some(Value::String(s)) => s.as_str(),
        Some(v) => {
            return Err(ParameterError::WrongKind {
                name: "preset".into(),
                expected: "a preset name",
                got: v.to_string(),
            })
        }
    };
    let e = entry(planner)?;
    let p =
        e.presets
            .iter()
            .find(|p| p.name == name)
            .ok_or_else(|| ParameterError::UnknownPreset {
                planner: planner.to_string(),
                preset: name.to_string(),
                known: e.presets.iter().map(|p| p.name).collect(),
            })?;
    Ok((p.config)())
}

/// Set every entry of `params` but `preset` on the configurations of `planner`: a search
/// parameter on `cfg`, a post-processing one on `post` (the exact planner takes only
/// `min_turn_radius` of those), each checked against its declaration.
fn apply(
    planner: &str,
    cfg: &mut PlannerConfig,
    post: &mut PostConfig,
    params: &Map<String, Value>,
) -> Result<(), ParameterError> {
    for (k, v) in params.iter().filter(|(k, _)| *k != "preset") {
        let set = match cfg {
            PlannerConfig::Rrt(c) => c.set(k, v),
            PlannerConfig::Mrrt(c) => c.set(k, v),
            PlannerConfig::RrtConnect(c) => c.set(k, v),
            PlannerConfig::RrtStar(c) => c.set(k, v),
            PlannerConfig::Visibility(c) => c.set(k, v),
        };
        let post_applies =
            !matches!(cfg, PlannerConfig::Visibility(_)) || EXACT_POST.contains(&k.as_str());
        match set {
            Err(ParameterError::UnknownName { .. }) if post_applies => post.set(k, v),
            other => other,
        }
        .map_err(|e| match e {
            ParameterError::UnknownName { name, .. } => ParameterError::UnknownName {
                name,
                owner: Some(planner.to_string()),
                known: param_specs(planner)
                    .unwrap_or_default()
                    .iter()
                    .map(|s| s.name)
                    .collect(),
                also: None,
            },
            other => other,
        })?;
    }
    Ok(())
}

/// Resolve `params` (name → JSON value) for `planner`: a `preset` first (M-RRT: `default` or
/// `paper`), then every other entry, each checked against its declaration.
pub fn resolve(
    planner: &str,
    params: &Map<String, Value>,
) -> Result<(PlannerConfig, PostConfig), ParameterError> {
    let (mut cfg, mut post) = preset(planner, params)?;
    apply(planner, &mut cfg, &mut post, params)?;
    Ok((cfg, post))
}

/// Every parameter of `planner`, with its default, unit, range and meaning.
pub fn param_specs(planner: &str) -> Result<Vec<ParamSpec>, ParameterError> {
    let e = entry(planner)?;
    let (cfg, post) = (e.presets[0].config)();
    let mut specs = Vec::new();
    if e.presets.len() > 1 {
        let names: Vec<&str> = e.presets.iter().map(|p| p.name).collect();
        let docs: Vec<&str> = e.presets.iter().map(|p| p.doc).collect();
        specs.push(ParamSpec {
            name: "preset",
            kind: Cow::Owned(format!("one of: {}", names.join(" "))),
            default: Value::String(e.presets[0].name.into()),
            min: None,
            max: None,
            unit: "",
            doc: Cow::Owned(format!(
                "Named configuration applied before the other parameters: {}.",
                docs.join(" or ")
            )),
        });
    }
    specs.extend(match &cfg {
        PlannerConfig::Rrt(_) => RrtConfig::specs(),
        PlannerConfig::Mrrt(_) => MrrtConfig::specs(),
        PlannerConfig::RrtConnect(_) => RrtConnectConfig::specs(),
        PlannerConfig::Visibility(_) => VisibilityConfig::specs(),
        PlannerConfig::RrtStar(c) => {
            let d = c.to_json();
            RrtStarConfig::specs()
                .into_iter()
                .map(|mut s| {
                    s.default = d[s.name].clone();
                    s
                })
                .collect()
        }
    });
    let defaults = post.to_json();
    let exact = matches!(cfg, PlannerConfig::Visibility(_));
    for mut s in PostConfig::specs()
        .into_iter()
        .filter(|s| !exact || EXACT_POST.contains(&s.name))
    {
        s.default = defaults[s.name].clone();
        specs.push(s);
    }
    Ok(specs)
}

/// Plan from the scenario's start to its goal (with their headings, when given) with the
/// planner named `planner`.
pub fn plan(
    world: &World,
    planner: &str,
    seed: u64,
    params: &Map<String, Value>,
) -> Result<PlanResult, ParameterError> {
    let s = world.scenario();
    let ends = Ends {
        start: s.start,
        goal: s.goal,
        start_yaw: s.start_yaw,
        goal_yaw: s.goal_yaw,
    };
    plan_ends(world, &ends, planner, seed, params)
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
    plan_ends(world, &Ends::points(start, goal), planner, seed, params)
}

/// Plan between two ends, each with an optional heading.
pub fn plan_ends(
    world: &World,
    ends: &Ends,
    planner: &str,
    seed: u64,
    params: &Map<String, Value>,
) -> Result<PlanResult, ParameterError> {
    let (cfg, post) = resolve(planner, params)?;
    let exact = matches!(cfg, PlannerConfig::Visibility(_));
    if exact && ends.has_heading() {
        return Err(ParameterError::UnfitPlanner {
            planner: "visibility",
            needs: "visibility finds the shortest path of a point and cannot honour a start or goal yaw; give [x, y] ends, or use mrrt, rrt, rrt_connect or rrt_star",
        });
    }
    check_clearance(world, ends, &post)?;
    Ok(pipeline::plan_ends(world, ends, &cfg, &post, seed))
}

/// A hard clearance must leave the start and the goal free.
fn check_clearance(world: &World, ends: &Ends, post: &PostConfig) -> Result<(), ParameterError> {
    if post.clearance <= 0.0 {
        return Ok(());
    }
    for (name, p) in [("start", ends.start), ("goal", ends.goal)] {
        let have = world.checker().obstacle_clearance(p);
        // Only a free end can be judged: an end inside an obstacle is its own status.
        if world.checker().point_free(p) && have <= post.clearance {
            return Err(ParameterError::Conflict {
                names: "clearance",
                message: format!(
                    "{} m leaves no free space at the {name} ({}, {}), which is {have:.4} m from the nearest obstacle; lower the clearance below that or move the {name}",
                    post.clearance, p.x, p.y
                ),
            });
        }
    }
    Ok(())
}

/// Build ahead of planning what a plan from the scenario's start to its goal with these
/// parameters would build on its first call ([`pipeline::prepare`]).
pub fn prepare(
    world: &World,
    planner: &str,
    params: &Map<String, Value>,
) -> Result<(), ParameterError> {
    let (cfg, post) = resolve(planner, params)?;
    let s = world.scenario();
    pipeline::prepare(world, s.start, s.goal, &cfg, &post);
    Ok(())
}

/// Smooth any free polyline in `world`. `params` may hold the post-processing parameters
/// (`smoothing`, `repair`, `min_turn_radius`; `prune` and `tighten`, off unless given, apply
/// first).
pub fn smooth_path(
    world: &World,
    path: &[Point],
    params: &Map<String, Value>,
) -> Result<PathRecord, ParameterError> {
    let mut post = PostConfig {
        prune: false,
        tighten: false,
        ..PostConfig::default()
    };
    for (k, v) in params {
        post.set(k, v)?;
    }
    pipeline::smooth_path(world, path, &post).ok_or(ParameterError::InvalidPath {
        problem: "needs at least two points, all finite",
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
    use crate::world::CollisionChecker;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_declared_planner_resolves_to_its_own_kind() {
        for e in &PLANNERS {
            let (cfg, _) = resolve(e.kind.name(), &Map::new()).expect("the default preset");
            assert_eq!(cfg.kind(), e.kind);
            assert_eq!(e.presets[0].name, "default");
        }
    }
}
