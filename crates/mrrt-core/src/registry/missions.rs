//! The tools' entries of the closed-loop simulation (`mrrt simulate`) and of sensor-network
//! missions (`mrrt wsn`): one map of parameters by name, split into the tool's own
//! configuration and the planner's.

use super::{apply, param_specs, preset, resolve};
use crate::dynamic::{self, SimConfig, SimError, SimLog, SimPlanning};
use crate::params::{AlsoKnown, ParamSpec, ParameterError};
use crate::world::Scenario;
use crate::wsn::{self, WsnConfig, WsnError, WsnReport};
use serde_json::{Map, Value};

/// Simulate the node among the scenario's moving obstacles ([`dynamic::simulate`]), replanning
/// with `planner`. `params` holds simulation parameters ([`SimConfig`]) and planner
/// parameters together; a planner parameter given applies to the first plan and to every
/// replan, over the simulation's defaults ([`SimPlanning::new`]).
pub fn simulate(
    scenario: &Scenario,
    planner: &str,
    seed: u64,
    params: &Map<String, Value>,
) -> Result<SimLog, SimError> {
    let mut sim = SimConfig::default();
    let own: Vec<&'static str> = SimConfig::specs().iter().map(|s| s.name).collect();
    let mut rest = Map::new();
    for (k, v) in params {
        if own.contains(&k.as_str()) {
            sim.set(k, v)?;
        } else {
            rest.insert(k.clone(), v.clone());
        }
    }
    let (cfg, post) = preset(planner, &rest)?;
    let mut planning = SimPlanning::new(cfg, post, scenario, &sim);
    let also_simulation = |e| match e {
        ParameterError::UnknownName {
            name, owner, known, ..
        } => ParameterError::UnknownName {
            name,
            owner,
            known,
            also: Some(AlsoKnown::Listed {
                heading: "simulation",
                names: own.clone(),
            }),
        },
        other => other,
    };
    apply(
        planner,
        &mut planning.first,
        &mut planning.first_post,
        &rest,
    )
    .map_err(also_simulation)?;
    apply(
        planner,
        &mut planning.replan,
        &mut planning.replan_post,
        &rest,
    )
    .map_err(also_simulation)?;
    dynamic::simulate(scenario, &sim, &planning, seed)
}

/// Run a sensor-network mission (`mrrt wsn`, docs/wsn.md): coverage before and after the
/// scenario's failures, targets, assignment, reservations, the `mrrt-wsn/1` report. `params`
/// holds the mission's parameters ([`WsnConfig`]) and any M-RRT parameter.
pub fn wsn_mission(
    scenario: &Scenario,
    params: &Map<String, Value>,
) -> Result<WsnReport, WsnError> {
    let mut cfg = WsnConfig::default();
    let mut planner = Map::new();
    for (k, v) in params {
        match cfg.set(k, v) {
            Ok(()) => {}
            Err(ParameterError::UnknownName { .. }) => {
                planner.insert(k.clone(), v.clone());
            }
            Err(e) => return Err(e.into()),
        }
    }
    let (pcfg, post) = resolve("mrrt", &planner).map_err(|e| match e {
        ParameterError::UnknownName { name, .. } => ParameterError::UnknownName {
            name,
            owner: Some("wsn".into()),
            known: WsnConfig::specs().iter().map(|s| s.name).collect(),
            also: Some(AlsoKnown::Planner {
                title: "M-RRT",
                name: "mrrt",
            }),
        },
        other => other,
    })?;
    wsn::wsn_mission(scenario, &cfg, &pcfg, &post)
}

/// Every parameter of a mission: its own, then the M-RRT planner's.
pub fn wsn_param_specs() -> Vec<ParamSpec> {
    let mut v = WsnConfig::specs();
    v.extend(param_specs("mrrt").expect("mrrt is a planner"));
    v
}
