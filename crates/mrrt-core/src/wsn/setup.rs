//! What a mission reads before it starts: what it needs of the scenario (sensing radii, mobile nodes, failures), and the world each node
//! plans in (assumption 1: the other mobile nodes are obstacles).

use super::WsnConfig;
use crate::geometry::{Point, Real};
use crate::world::{NodeSet, RobotSpec, Scenario, ScenarioError, DEFAULT_MOBILE_RADIUS};
use serde_json::Value;

/// The scenario fields a mission never reads: each mobile node plans from its own position to
/// its target, so a mission file may leave the scenario's `start` and `goal` out.
pub const UNUSED_FIELDS: [&str; 2] = ["start", "goal"];

/// Give a mission file's JSON object the [`UNUSED_FIELDS`] it leaves out, as the centre of its
/// `bounds` (a point every robot that fits in the workspace fits at), so that it reads as a
/// [`Scenario`]; returns the names filled in, which the mission's report leaves out again.
/// A value that is not an object, or whose `bounds` are not four numbers, is left alone: the
/// scenario's own validation then names the bad field.
pub fn fill_unused_fields(scenario: &mut Value) -> Vec<&'static str> {
    let Some(obj) = scenario.as_object_mut() else {
        return Vec::new();
    };
    let bounds: Option<Vec<f64>> = obj
        .get("bounds")
        .and_then(Value::as_array)
        .and_then(|b| b.iter().map(Value::as_f64).collect());
    let Some([x0, y0, x1, y1]) = bounds.and_then(|b| <[f64; 4]>::try_from(b).ok()) else {
        return Vec::new();
    };
    let centre = Value::from(vec![0.5 * (x0 + x1), 0.5 * (y0 + y1)]);
    let mut filled = Vec::new();
    for name in UNUSED_FIELDS {
        if !obj.contains_key(name) {
            obj.insert(name.to_string(), centre.clone());
            filled.push(name);
        }
    }
    filled
}

/// What the mission reads from the scenario.
pub(super) struct Setup {
    pub(super) starts: Vec<Point>,
    pub(super) statics: Vec<Point>,
    pub(super) static_sensing: Real,
    pub(super) mobile_sensing: Real,
    pub(super) node_radius: Real,
    pub(super) speed: Real,
    pub(super) r_min: Real,
    pub(super) failed: Vec<usize>,
}

pub(super) fn setup(s: &Scenario, cfg: &WsnConfig) -> Result<Setup, ScenarioError> {
    s.validate()?;
    if s.polygons.is_some() && s.grid.is_some() {
        return Err(ScenarioError::new(
            "polygons",
            "mrrt wsn measures coverage on a grid map or among polygons, not both at once: give the floor as one of them",
        ));
    }
    let Some(st) = &s.static_nodes else {
        return Err(ScenarioError::new(
            "static_nodes",
            "mrrt wsn needs static nodes with a sensing_radius",
        ));
    };
    let static_sensing = st.sensing_radius.ok_or_else(|| {
        ScenarioError::new(
            "static_nodes.sensing_radius",
            "is required by mrrt wsn: the sensing range of every static node, metres (e.g. 8)",
        )
    })?;
    let mobile = s
        .mobile_nodes
        .as_ref()
        .filter(|m| !m.positions.is_empty())
        .ok_or_else(|| {
            ScenarioError::new(
                "mobile_nodes.positions",
                "mrrt wsn needs at least one mobile node (the nodes that move to repair coverage)",
            )
        })?;
    let speed = if cfg.speed > 0.0 {
        cfg.speed
    } else {
        s.robot.as_ref().and_then(|r| r.speed).unwrap_or(1.0)
    };
    Ok(Setup {
        starts: mobile.positions.clone(),
        statics: st.positions.clone(),
        static_sensing,
        mobile_sensing: mobile.sensing_radius.unwrap_or(static_sensing),
        node_radius: mobile.radius.unwrap_or(DEFAULT_MOBILE_RADIUS),
        speed,
        r_min: s.min_turn_radius(),
        failed: s
            .failures
            .as_ref()
            .map_or(Vec::new(), |f| f.resolve(st.positions.len())),
    })
}

/// The scenario node `i` plans in: the robot is the mobile node grown by `gap`, every other
/// mobile position in `others` is an obstacle (assumption 1), start and goal its own.
pub(super) fn node_scenario(
    base: &Scenario,
    su: &Setup,
    gap: Real,
    start: Point,
    goal: Point,
    others: Vec<Point>,
) -> Scenario {
    let mut s = base.clone();
    s.robot = Some(RobotSpec {
        radius: su.node_radius + gap,
        speed: Some(su.speed),
        max_angular_speed: None,
        min_turn_radius: Some(su.r_min),
    });
    s.mobile_nodes = (!others.is_empty()).then_some(NodeSet {
        radius: Some(su.node_radius),
        positions: others,
        sensing_radius: None,
    });
    s.start = start;
    s.goal = goal;
    s.failures = None;
    s
}
