//! The scenario file (`mrrt-scenario/1`) and the world built from it.

use super::cells::{CellWorld, OccupancyGrid};
use super::checker::CoverageQueries;
use super::disks::DiskWorld;
use super::map::MapWorld;
use super::maps::{self, Unknown};
use super::polygons::{load, Polygon, PolygonMap, PolygonWorld};
use crate::geometry::{Aabb, Disk, Point, Real};
use serde::{Deserialize, Serialize};

/// The `format` string of a scenario file.
pub const SCENARIO_FORMAT: &str = "mrrt-scenario/1";
/// Radius of a static sensor node, metres, when the file gives none (the paper's §4: r = 0.1).
pub const DEFAULT_STATIC_RADIUS: Real = 0.1;
/// Radius of a mobile node (and of the robot), metres, when the file gives none (§4: R = 0.2).
pub const DEFAULT_MOBILE_RADIUS: Real = 0.2;
/// The largest magnitude of a coordinate, a radius, a speed or a turning radius in a scenario.
/// Within it a squared distance keeps nine digits below a millimetre of the 1e-9 tolerances
/// the geometry uses; beyond it (UTM northings, say) shift the map to a local origin.
pub const MAX_MAGNITUDE: Real = 1e6;
/// The smallest width and height of the bounds, metres.
pub const MIN_EXTENT: Real = 1e-3;
/// The smallest turning radius a scenario may ask for, metres.
pub const MIN_TURN_RADIUS: Real = 1e-6;

/// A problem: the workspace, its obstacles and nodes, the robot, start and goal.
///
/// In the file, `start` and `goal` are `[x, y]` or `[x, y, yaw]`: the yaw (radians,
/// counter-clockwise from +x) is kept in [`Scenario::start_yaw`] and [`Scenario::goal_yaw`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(from = "ScenarioFile", into = "ScenarioFile")]
pub struct Scenario {
    /// Always `"mrrt-scenario/1"`.
    pub format: String,
    /// Optional human-readable name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// `[xmin, ymin, xmax, ymax]`, metres.
    pub bounds: [Real; 4],
    /// The robot; defaults to a mobile node of radius 0.2 m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<RobotSpec>,
    /// Obstacles (un-inflated).
    #[serde(default)]
    pub obstacles: Vec<ObstacleSpec>,
    /// Static sensor nodes: obstacles too (assumption 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub static_nodes: Option<NodeSet>,
    /// The other mobile nodes: obstacles too (assumption 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mobile_nodes: Option<NodeSet>,
    /// Start, metres.
    pub start: Point,
    /// Goal, metres.
    pub goal: Point,
    /// The robot's heading at the start, radians; `None` leaves it free.
    #[serde(skip)]
    pub start_yaw: Option<Real>,
    /// The heading asked for at the goal, radians; `None` leaves it free.
    #[serde(skip)]
    pub goal_yaw: Option<Real>,
    /// Static nodes that have failed (sensor-network missions, `mrrt wsn`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failures: Option<Failures>,
    /// Obstacles that move: the planners never see them; the closed loop of `crate::dynamic`
    /// does.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub moving_obstacles: Vec<MovingObstacleSpec>,
    /// An occupancy grid beside the disks: a map file, or rows of cells given inline.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grid: Option<GridSpec>,
    /// Polygon obstacles beside the disks (and the grid): a GeoJSON or WKT file, or the
    /// polygons inline.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub polygons: Option<PolygonSpec>,
}

/// The scenario as its file spells it: `start` and `goal` with an optional yaw.
#[derive(Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    format: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    name: Option<String>,
    bounds: [Real; 4],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    robot: Option<RobotSpec>,
    #[serde(default)]
    obstacles: Vec<ObstacleSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    static_nodes: Option<NodeSet>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    mobile_nodes: Option<NodeSet>,
    start: Endpoint,
    goal: Endpoint,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    failures: Option<Failures>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    moving_obstacles: Vec<MovingObstacleSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    grid: Option<GridSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    polygons: Option<PolygonSpec>,
}

impl From<ScenarioFile> for Scenario {
    fn from(f: ScenarioFile) -> Self {
        Scenario {
            format: f.format,
            name: f.name,
            bounds: f.bounds,
            robot: f.robot,
            obstacles: f.obstacles,
            static_nodes: f.static_nodes,
            mobile_nodes: f.mobile_nodes,
            failures: f.failures,
            moving_obstacles: f.moving_obstacles,
            grid: f.grid,
            polygons: f.polygons,
            start: f.start.at,
            goal: f.goal.at,
            start_yaw: f.start.yaw,
            goal_yaw: f.goal.yaw,
        }
    }
}

impl From<Scenario> for ScenarioFile {
    fn from(s: Scenario) -> Self {
        ScenarioFile {
            format: s.format,
            name: s.name,
            bounds: s.bounds,
            robot: s.robot,
            obstacles: s.obstacles,
            static_nodes: s.static_nodes,
            mobile_nodes: s.mobile_nodes,
            failures: s.failures,
            moving_obstacles: s.moving_obstacles,
            grid: s.grid,
            polygons: s.polygons,
            start: Endpoint {
                at: s.start,
                yaw: s.start_yaw,
            },
            goal: Endpoint {
                at: s.goal,
                yaw: s.goal_yaw,
            },
        }
    }
}

/// A start or goal in a file: `[x, y]`, or `[x, y, yaw]` with the heading in radians.
#[derive(Clone, Copy)]
struct Endpoint {
    at: Point,
    yaw: Option<Real>,
}

impl Serialize for Endpoint {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self.yaw {
            Some(yaw) => [self.at.x, self.at.y, yaw].serialize(s),
            None => [self.at.x, self.at.y].serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for Endpoint {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_seq(EndpointVisitor)
    }
}

/// Reads `[x, y]` or `[x, y, yaw]`, saying how many numbers a list of another length held.
struct EndpointVisitor;

impl<'de> serde::de::Visitor<'de> for EndpointVisitor {
    type Value = Endpoint;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a point [x, y] or a pose [x, y, yaw]")
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Endpoint, A::Error> {
        let wrong = |n: usize| {
            serde::de::Error::custom(format!(
                "must be a point [x, y] or a pose [x, y, yaw], got a list of {n}"
            ))
        };
        let x: Real = seq.next_element()?.ok_or_else(|| wrong(0))?;
        let y: Real = seq.next_element()?.ok_or_else(|| wrong(1))?;
        let yaw: Option<Real> = seq.next_element()?;
        let mut n = 2 + usize::from(yaw.is_some());
        while seq.next_element::<serde::de::IgnoredAny>()?.is_some() {
            n += 1;
        }
        if n > 3 {
            return Err(wrong(n));
        }
        Ok(Endpoint {
            at: Point::new(x, y),
            yaw,
        })
    }
}

/// An occupancy grid in a scenario: a map file (`file`), or its rows inline (`rows`, top row
/// first, `#` blocked and `.` free, with `resolution` and `origin`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSpec {
    /// A Nav2 map_server YAML (`.yaml`) or a MovingAI map (`.map`); a relative path is taken
    /// from the folder the scenario file is in.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// The rows of cells, top row first: `#` blocked, `.` free.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rows: Option<Vec<String>>,
    /// Side of a cell of inline rows, metres (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resolution: Option<Real>,
    /// Lower-left corner of inline rows, metres (default [0, 0]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<Point>,
    /// What an unknown cell of a Nav2 map is: `blocked` (default) or `free`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unknown: Option<Unknown>,
}

impl GridSpec {
    fn validate(&self) -> Result<(), ScenarioError> {
        match (&self.file, &self.rows) {
            (Some(_), Some(_)) | (None, None) => return Err(ScenarioError::new(
                "grid",
                "give either `file` (a map file) or `rows` (the cells inline), not both or neither",
            )),
            (Some(f), None) => {
                if f.is_empty() {
                    return Err(ScenarioError::new("grid.file", "must name a map file"));
                }
                if self.resolution.is_some() || self.origin.is_some() {
                    return Err(ScenarioError::new(
                        "grid",
                        "`resolution` and `origin` belong to inline `rows`; a map file gives its own",
                    ));
                }
            }
            (None, Some(rows)) => {
                let w = rows.first().map_or(0, |r| r.chars().count());
                if w == 0 {
                    return Err(ScenarioError::new(
                        "grid.rows",
                        "must hold at least one cell",
                    ));
                }
                for (i, r) in rows.iter().enumerate() {
                    if r.chars().count() != w {
                        return Err(ScenarioError::new(
                            format!("grid.rows[{i}]"),
                            format!("has {} cells, row 0 has {w}", r.chars().count()),
                        ));
                    }
                    if let Some(c) = r.chars().find(|c| *c != '#' && *c != '.') {
                        return Err(ScenarioError::new(
                            format!("grid.rows[{i}]"),
                            format!("holds {c:?}: a cell is `#` (blocked) or `.` (free)"),
                        ));
                    }
                }
                if let Some(res) = self.resolution {
                    positive("grid.resolution", res)?;
                }
                if let Some(o) = self.origin {
                    finite_point("grid.origin", o)?;
                }
            }
        }
        Ok(())
    }

    /// Read the grid: the file, or the inline rows.
    pub fn load(&self) -> Result<OccupancyGrid, ScenarioError> {
        self.validate()?;
        if let Some(f) = &self.file {
            return maps::load_map(std::path::Path::new(f), self.unknown.unwrap_or_default());
        }
        let rows: Vec<&str> = self.rows.iter().flatten().map(String::as_str).collect();
        Ok(OccupancyGrid::from_rows_top_down(
            &rows,
            self.resolution.unwrap_or(1.0),
            self.origin.unwrap_or_default(),
            |c| c == '#',
        ))
    }
}

/// Polygon obstacles in a scenario: a polygon file (`file`: GeoJSON or WKT), or the polygons
/// inline (`shapes`: each a list of rings `[[x, y], ...]`, the shell first, then the holes).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolygonSpec {
    /// A GeoJSON (`.geojson`, `.json`) or WKT (`.wkt`) file; a relative path is taken from the
    /// folder the scenario file is in.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// The polygons inline: each a list of rings, the shell first, each ring a list of
    /// `[x, y]` points (closed or not).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shapes: Option<Vec<Vec<Vec<[Real; 2]>>>>,
}

impl PolygonSpec {
    fn validate(&self) -> Result<(), ScenarioError> {
        match (&self.file, &self.shapes) {
            (Some(_), Some(_)) | (None, None) => Err(ScenarioError::new(
                "polygons",
                "give either `file` (a GeoJSON or WKT file) or `shapes` (the polygons inline), not both or neither",
            )),
            (Some(f), None) if f.is_empty() => Err(ScenarioError::new(
                "polygons.file",
                "must name a GeoJSON or WKT file",
            )),
            (None, Some(shapes)) if shapes.is_empty() => Err(ScenarioError::new(
                "polygons.shapes",
                "must hold at least one polygon",
            )),
            _ => Ok(()),
        }
    }

    /// Read the polygons (the file, or the inline shapes), each checked.
    pub fn load(&self) -> Result<Vec<Polygon>, ScenarioError> {
        self.validate()?;
        if let Some(f) = &self.file {
            return Ok(load::load_polygons(std::path::Path::new(f))?.polygons);
        }
        let mut out = Vec::new();
        for (i, rings) in self.shapes.iter().flatten().enumerate() {
            let p = load::check_polygon(rings.clone())
                .map_err(|(k, m)| ScenarioError::new(format!("polygons.shapes[{i}][{k}]"), m))?;
            out.push(p);
        }
        Ok(out)
    }
}

/// The robot: its radius and its turning limit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// Radius, metres (>= 0; 0 is a point robot). Default 0.2.
    #[serde(default = "default_mobile_radius")]
    pub radius: Real,
    /// Forward speed v, m/s (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<Real>,
    /// Largest angular speed U_max, rad/s (> 0). With `speed`, gives R_min = v / U_max (Eq. 10).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_angular_speed: Option<Real>,
    /// Smallest turning radius R_min, metres (> 0), given directly instead of by Eq. 10.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_turn_radius: Option<Real>,
}

fn default_mobile_radius() -> Real {
    DEFAULT_MOBILE_RADIUS
}

/// An obstacle in the scenario file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(
    tag = "type",
    rename_all = "snake_case",
    deny_unknown_fields,
    from = "ObstacleFields"
)]
pub enum ObstacleSpec {
    /// A circle.
    Circle {
        /// Centre, metres.
        center: Point,
        /// Radius, metres (> 0).
        radius: Real,
    },
}

/// The kinds of [`ObstacleSpec`], as the `type` field names them.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case")]
enum ObstacleKind {
    Circle,
}

/// An obstacle's fields as a file holds them, read as a plain object (so that an error names
/// the field inside it, which an internally tagged enum's buffered reading cannot).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObstacleFields {
    #[serde(rename = "type")]
    kind: ObstacleKind,
    center: Point,
    radius: Real,
}

impl From<ObstacleFields> for ObstacleSpec {
    fn from(f: ObstacleFields) -> Self {
        match f.kind {
            ObstacleKind::Circle => ObstacleSpec::Circle {
                center: f.center,
                radius: f.radius,
            },
        }
    }
}

/// A set of equal nodes (static sensors or mobile nodes).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NodeSet {
    /// Node radius, metres (> 0); when absent, 0.1 for static nodes and 0.2 for mobile nodes
    /// (the paper's §4).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<Real>,
    /// Node positions, metres.
    #[serde(default)]
    pub positions: Vec<Point>,
    /// Sensing radius, metres (> 0): required on the static nodes by `mrrt wsn`; on the mobile
    /// nodes it defaults to the static nodes' one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensing_radius: Option<Real>,
}

/// A bad scenario: which field, and what is wrong with it.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct ScenarioError {
    /// The field, as a path (`obstacles[3].radius`).
    pub field: String,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl ScenarioError {
    /// An error about `field`.
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            message: message.into(),
        }
    }
}

/// A reading error as a field and a message in the file's terms: the field itself for a
/// missing one, "a number" where serde says `f64`, the obstacle's shape where it names the
/// enum.
fn serde_error<E: std::fmt::Display>(e: serde_path_to_error::Error<E>) -> ScenarioError {
    let path = e.path().to_string();
    // `.` is the root, `?` a key that is not a string.
    let root = path == "." || path == "?";
    let message = e.into_inner().to_string();
    if let Some(name) = message
        .strip_prefix("missing field `")
        .and_then(|m| m.split('`').next())
    {
        let field = if root {
            name.to_string()
        } else {
            format!("{path}.{name}")
        };
        return ScenarioError::new(field, "is required");
    }
    let field = if root { "scenario".to_string() } else { path };
    ScenarioError::new(field, reading_message(&message))
}

/// The fields that hold objects of named fields are objects (serde would also read a struct
/// from a list of its fields in order, which a file never means).
fn objects_where_meant(v: &serde_json::Value) -> Result<(), ScenarioError> {
    use serde_json::Value;
    let object = |field: String, v: &Value| match v {
        Value::Array(_) => Err(ScenarioError::new(
            field,
            "must be an object of named fields, got a list",
        )),
        _ => Ok(()),
    };
    object("scenario".into(), v)?;
    let Value::Object(top) = v else {
        return Ok(());
    };
    for key in [
        "robot",
        "static_nodes",
        "mobile_nodes",
        "failures",
        "grid",
        "polygons",
    ] {
        if let Some(x) = top.get(key) {
            object(key.into(), x)?;
        }
    }
    for key in ["obstacles", "moving_obstacles"] {
        if let Some(Value::Array(items)) = top.get(key) {
            for (i, x) in items.iter().enumerate() {
                object(format!("{key}[{i}]"), x)?;
            }
        }
    }
    Ok(())
}

/// serde's words for a value of the wrong kind, in the file's terms.
pub fn reading_message(message: &str) -> String {
    // serde_json appends " at line L column C" for text; the field path already says where.
    let message = match message.rfind(" at line ") {
        Some(i) if message[i..].contains(" column ") => &message[..i],
        _ => message,
    };
    let expected = |what: &str| -> String {
        match what {
            "f64" | "f32" => "a number".to_string(),
            "u64" | "u32" | "usize" | "u16" | "u8" => "a whole number >= 0".to_string(),
            "i64" | "i32" => "a whole number".to_string(),
            "a boolean" | "bool" => "true or false".to_string(),
            "internally tagged enum ObstacleSpec" => {
                "an obstacle {\"type\": \"circle\", \"center\": [x, y], \"radius\": r}".to_string()
            }
            w if w.starts_with("struct ") || w.starts_with("a map") => {
                "an object of named fields".to_string()
            }
            w => w.to_string(),
        }
    };
    let got = |what: &str| -> String {
        let what = what
            .replace("boolean ", "")
            .replace("floating point ", "")
            .replace("integer ", "")
            .replace("string ", "")
            .replace('`', "");
        match what.as_str() {
            "map" => "an object".to_string(),
            "sequence" => "a list".to_string(),
            "unit value" | "null" => "null".to_string(),
            _ => what,
        }
    };
    for prefix in ["invalid type: ", "invalid value: "] {
        if let Some(rest) = message.strip_prefix(prefix) {
            if let Some((g, e)) = rest.split_once(", expected ") {
                return format!("must be {}, got {}", expected(e), got(g));
            }
        }
    }
    if let Some(e) = message.strip_prefix("expected ") {
        return format!("must be {}", expected(e));
    }
    if let Some(rest) = message.strip_prefix("unknown variant `") {
        if let Some((v, e)) = rest.split_once("`, expected ") {
            return format!("unknown type `{v}`: expected {e}");
        }
    }
    message.to_string()
}

/// A number as a message shows it: in exponent form when very large or very small.
fn shown(v: Real) -> String {
    if v != 0.0 && !(1e-4..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

fn finite(field: &str, v: Real) -> Result<(), ScenarioError> {
    if !v.is_finite() {
        return Err(ScenarioError::new(
            field,
            format!("must be a finite number, got {v}"),
        ));
    }
    if v.abs() > MAX_MAGNITUDE {
        return Err(ScenarioError::new(
            field,
            format!(
                "{} is out of range: coordinates and sizes must lie within +/-{MAX_MAGNITUDE:e} m \
                 (shift a map with large coordinates to a local origin)",
                shown(v)
            ),
        ));
    }
    Ok(())
}
fn positive(field: &str, v: Real) -> Result<(), ScenarioError> {
    finite(field, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(ScenarioError::new(field, format!("must be > 0, got {v}")))
    }
}
/// Whether `v` is finite and within [`MAX_MAGNITUDE`] (the quick test before [`finite`]).
fn in_range(v: Real) -> bool {
    v.abs() <= MAX_MAGNITUDE
}
fn finite_point(field: &str, p: Point) -> Result<(), ScenarioError> {
    finite(&format!("{field}[0]"), p.x)?;
    finite(&format!("{field}[1]"), p.y)
}

impl Scenario {
    /// Parse a scenario from JSON text, naming the field of any error.
    pub fn from_json_str(text: &str) -> Result<Scenario, ScenarioError> {
        let value: serde_json::Value = serde_json::from_str(text)
            .map_err(|e| ScenarioError::new("scenario", format!("is not valid JSON: {e}")))?;
        Scenario::from_value(value)
    }

    /// A scenario from a JSON value (as a file holds it), naming the field of any error.
    pub fn from_value(value: serde_json::Value) -> Result<Scenario, ScenarioError> {
        objects_where_meant(&value)?;
        let s: Scenario = serde_path_to_error::deserialize(value).map_err(serde_error)?;
        s.validate()?;
        Ok(s)
    }

    /// The robot radius, metres.
    pub fn robot_radius(&self) -> Real {
        self.robot
            .as_ref()
            .map_or(DEFAULT_MOBILE_RADIUS, |r| r.radius)
    }

    /// The static-node radius in force, metres.
    pub fn static_radius(&self) -> Real {
        self.static_nodes
            .as_ref()
            .and_then(|s| s.radius)
            .unwrap_or(DEFAULT_STATIC_RADIUS)
    }

    /// The smallest turning radius R_min, metres: given, or v / U_max (Eq. 10), or by default
    /// R_move + R_static (the radius the paper's §3.5 turns on).
    pub fn min_turn_radius(&self) -> Real {
        if let Some(r) = &self.robot {
            if let Some(m) = r.min_turn_radius {
                return m;
            }
            if let (Some(v), Some(u)) = (r.speed, r.max_angular_speed) {
                return v / u;
            }
        }
        self.robot_radius() + self.static_radius()
    }

    /// The workspace rectangle.
    pub fn workspace(&self) -> Aabb {
        let [x0, y0, x1, y1] = self.bounds;
        Aabb::new(Point::new(x0, y0), Point::new(x1, y1))
    }

    /// Check every number and every relation the planners rely on; the first problem found is
    /// returned, naming its field. The checks run in this order: format, bounds, robot,
    /// obstacles, moving obstacles, node sets, failures, then start and goal.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.validate_format()?;
        self.validate_bounds()?;
        if let Some(r) = &self.robot {
            r.validate()?;
        }
        self.validate_obstacles()?;
        if let Some(g) = &self.grid {
            g.validate()?;
        }
        if let Some(p) = &self.polygons {
            p.validate()?;
        }
        for (i, m) in self.moving_obstacles.iter().enumerate() {
            m.validate(&format!("moving_obstacles[{i}]"), self.workspace())?;
        }
        for (name, set) in [
            ("static_nodes", &self.static_nodes),
            ("mobile_nodes", &self.mobile_nodes),
        ] {
            if let Some(s) = set {
                s.validate(name)?;
            }
        }
        if let Some(f) = &self.failures {
            f.validate(self.static_nodes.as_ref().map_or(0, |s| s.positions.len()))?;
        }
        self.validate_endpoints()
    }

    /// The format string is [`SCENARIO_FORMAT`].
    fn validate_format(&self) -> Result<(), ScenarioError> {
        if self.format == SCENARIO_FORMAT {
            return Ok(());
        }
        Err(ScenarioError::new(
            "format",
            format!("must be \"{SCENARIO_FORMAT}\", got {:?}", self.format),
        ))
    }

    /// The bounds are finite and span a rectangle of positive width and height.
    fn validate_bounds(&self) -> Result<(), ScenarioError> {
        for (i, v) in self.bounds.iter().enumerate() {
            finite(&format!("bounds[{i}]"), *v)?;
        }
        let [x0, y0, x1, y1] = self.bounds;
        if x1 - x0 < MIN_EXTENT && x1 > x0 || y1 - y0 < MIN_EXTENT && y1 > y0 {
            return Err(ScenarioError::new(
                "bounds",
                format!(
                    "spans {} x {} m: the width and the height must be at least {MIN_EXTENT} m",
                    shown(x1 - x0),
                    shown(y1 - y0)
                ),
            ));
        }
        if x1 <= x0 || y1 <= y0 {
            return Err(ScenarioError::new(
                "bounds",
                format!(
                    "must be [xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax, got {:?}",
                    self.bounds
                ),
            ));
        }
        Ok(())
    }

    /// Every obstacle has a finite centre and a positive radius (O(n); field names are
    /// formatted only for an error, since a world may have thousands of obstacles).
    fn validate_obstacles(&self) -> Result<(), ScenarioError> {
        for (i, o) in self.obstacles.iter().enumerate() {
            match o {
                ObstacleSpec::Circle { center, radius }
                    if !(in_range(center.x)
                        && in_range(center.y)
                        && *radius > 0.0
                        && *radius <= MAX_MAGNITUDE) =>
                {
                    finite_point(&format!("obstacles[{i}].center"), *center)?;
                    positive(&format!("obstacles[{i}].radius"), *radius)?;
                }
                ObstacleSpec::Circle { .. } => {}
            }
        }
        Ok(())
    }

    /// The robot fits in the workspace, and start and goal are finite points at which the
    /// whole robot lies inside the bounds.
    fn validate_endpoints(&self) -> Result<(), ScenarioError> {
        let free = self.workspace().inflate(-self.robot_radius());
        if free.width() < 0.0 || free.height() < 0.0 {
            return Err(ScenarioError::new(
                "robot.radius",
                "is larger than half the workspace: nothing is free",
            ));
        }
        for (name, yaw) in [("start", self.start_yaw), ("goal", self.goal_yaw)] {
            if let Some(yaw) = yaw {
                finite(&format!("{name}[2]"), yaw)?;
            }
        }
        for (name, p) in [("start", self.start), ("goal", self.goal)] {
            finite_point(name, p)?;
            if !free.contains(p) {
                return Err(ScenarioError::new(
                    name,
                    format!(
                        "({}, {}) is outside the bounds {:?} shrunk by the robot radius {} (the whole robot must fit)",
                        p.x,
                        p.y,
                        self.bounds,
                        self.robot_radius()
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// A turning radius R_min (given, or speed / max_angular_speed) within
/// [[`MIN_TURN_RADIUS`], [`MAX_MAGNITUDE`]].
fn turn_radius_in_range(field: &str, r: Real) -> Result<(), ScenarioError> {
    if (MIN_TURN_RADIUS..=MAX_MAGNITUDE).contains(&r) {
        return Ok(());
    }
    Err(ScenarioError::new(
        field,
        format!(
            "gives a smallest turning radius of {r:e} m: it must lie in [{MIN_TURN_RADIUS:e}, {MAX_MAGNITUDE:e}] m"
        ),
    ))
}

impl RobotSpec {
    /// The radius is finite and >= 0, the speeds and the turning radius are positive, and the
    /// turning limit is given one way only: `min_turn_radius`, or `speed` with
    /// `max_angular_speed` (Eq. 10).
    fn validate(&self) -> Result<(), ScenarioError> {
        finite("robot.radius", self.radius)?;
        if self.radius < 0.0 {
            return Err(ScenarioError::new(
                "robot.radius",
                format!("must be >= 0 (0 is a point robot), got {}", self.radius),
            ));
        }
        if let Some(v) = self.speed {
            positive("robot.speed", v)?;
        }
        if let Some(u) = self.max_angular_speed {
            positive("robot.max_angular_speed", u)?;
        }
        if let Some(m) = self.min_turn_radius {
            positive("robot.min_turn_radius", m)?;
            turn_radius_in_range("robot.min_turn_radius", m)?;
            if self.max_angular_speed.is_some() {
                return Err(ScenarioError::new(
                    "robot.min_turn_radius",
                    "give either min_turn_radius or speed with max_angular_speed (Eq. 10), not both",
                ));
            }
        }
        if self.max_angular_speed.is_some() && self.speed.is_none() {
            return Err(ScenarioError::new(
                "robot.speed",
                "is needed with max_angular_speed (R_min = speed / max_angular_speed)",
            ));
        }
        if let (Some(v), Some(u)) = (self.speed, self.max_angular_speed) {
            turn_radius_in_range("robot.max_angular_speed", v / u)?;
        }
        Ok(())
    }
}

impl NodeSet {
    /// The radii are positive and the positions finite; `name` is the set's field
    /// (`static_nodes` or `mobile_nodes`).
    fn validate(&self, name: &str) -> Result<(), ScenarioError> {
        if let Some(r) = self.radius {
            positive(&format!("{name}.radius"), r)?;
        }
        if let Some(r) = self.sensing_radius {
            positive(&format!("{name}.sensing_radius"), r)?;
        }
        for (i, p) in self.positions.iter().enumerate() {
            if !(in_range(p.x) && in_range(p.y)) {
                finite_point(&format!("{name}.positions[{i}]"), *p)?;
            }
        }
        Ok(())
    }
}

/// An obstacle that moves: either `center` + `velocity` (constant velocity, reflecting at the
/// workspace walls so that the whole disk stays inside) or `waypoints` + `speed` (a closed loop
/// through the waypoints at constant speed, at the first waypoint at t = 0).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MovingObstacleSpec {
    /// Radius, metres (> 0).
    pub radius: Real,
    /// Position at t = 0, metres (constant-velocity kind).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub center: Option<Point>,
    /// Velocity, m/s (constant-velocity kind; `[0, 0]` stands still).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<Point>,
    /// Loop vertices, metres (waypoint kind; at least 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub waypoints: Option<Vec<Point>>,
    /// Speed along the loop, m/s (waypoint kind; > 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<Real>,
}

impl MovingObstacleSpec {
    fn validate(&self, field: &str, workspace: Aabb) -> Result<(), ScenarioError> {
        positive(&format!("{field}.radius"), self.radius)?;
        let inside = workspace.inflate(-self.radius);
        if inside.width() < 0.0 || inside.height() < 0.0 {
            return Err(ScenarioError::new(
                format!("{field}.radius"),
                "is larger than half the workspace",
            ));
        }
        let check_inside = |name: String, p: Point| -> Result<(), ScenarioError> {
            finite_point(&name, p)?;
            if inside.contains(p) {
                Ok(())
            } else {
                Err(ScenarioError::new(
                    name,
                    format!(
                        "({}, {}) puts the disk of radius {} outside the bounds (it must lie in the bounds shrunk by the radius)",
                        p.x, p.y, self.radius
                    ),
                ))
            }
        };
        match (self.center, self.velocity, &self.waypoints, self.speed) {
            (Some(c), Some(v), None, None) => {
                check_inside(format!("{field}.center"), c)?;
                finite_point(&format!("{field}.velocity"), v)
            }
            (None, None, Some(w), Some(s)) => {
                positive(&format!("{field}.speed"), s)?;
                if w.len() < 2 {
                    return Err(ScenarioError::new(
                        format!("{field}.waypoints"),
                        format!("needs at least 2 points, got {}", w.len()),
                    ));
                }
                for (k, p) in w.iter().enumerate() {
                    check_inside(format!("{field}.waypoints[{k}]"), *p)?;
                }
                if w.iter().all(|p| *p == w[0]) {
                    return Err(ScenarioError::new(
                        format!("{field}.waypoints"),
                        "are all the same point: the loop has no length",
                    ));
                }
                Ok(())
            }
            _ => Err(ScenarioError::new(
                field,
                "give either center and velocity (constant velocity) or waypoints and speed (a loop), with radius",
            )),
        }
    }

    /// The largest speed the obstacle ever moves at, m/s.
    pub fn max_speed(&self) -> Real {
        match (self.velocity, self.speed) {
            (Some(v), _) => v.norm(),
            (None, Some(s)) => s,
            (None, None) => 0.0,
        }
    }
}

/// A scenario made ready to plan in: obstacles and nodes inflated by the robot radius
/// (assumption 4), indexed, and the paper's derived quantities.
pub struct World {
    scenario: Scenario,
    map: MapWorld,
    /// Which entry of the scenario each inflated disk came from: `(kind, index)`.
    origins: Vec<(&'static str, usize)>,
    /// Worlds with every disk grown by a clearance margin, built on first use per margin.
    margins: std::sync::Mutex<Vec<(Real, std::sync::Arc<MapWorld>)>>,
}

impl World {
    /// Validate `scenario` and build its world; start and goal must be free.
    pub fn new(scenario: Scenario) -> Result<World, ScenarioError> {
        let w = World::build(scenario)?;
        w.check_endpoint("start", w.scenario.start)?;
        w.check_endpoint("goal", w.scenario.goal)?;
        Ok(w)
    }

    /// Validate `scenario` and build its world without checking start and goal against the
    /// obstacles (for replanning from arbitrary states; the planners report such states as
    /// `invalid_start` / `invalid_goal`).
    pub fn build(scenario: Scenario) -> Result<World, ScenarioError> {
        World::build_inner(scenario, None)
    }

    /// [`World::new`], taking the grid and polygons of `base` (their loaded map, indexes and
    /// guide rasters) when `scenario` names the same ones, instead of reading them again: the
    /// many worlds of one map (a mission's nodes, each with the others as obstacles).
    pub fn new_beside(scenario: Scenario, base: &World) -> Result<World, ScenarioError> {
        let w = World::build_inner(scenario, Some(base))?;
        w.check_endpoint("start", w.scenario.start)?;
        w.check_endpoint("goal", w.scenario.goal)?;
        Ok(w)
    }

    /// [`World::build`] beside `base`, as [`World::new_beside`].
    pub fn build_beside(scenario: Scenario, base: &World) -> Result<World, ScenarioError> {
        World::build_inner(scenario, Some(base))
    }

    fn build_inner(scenario: Scenario, base: Option<&World>) -> Result<World, ScenarioError> {
        scenario.validate()?;
        let rr = scenario.robot_radius();
        let mut disks = Vec::new();
        let mut origins = Vec::new();
        let mut area = 0.0;
        for (i, o) in scenario.obstacles.iter().enumerate() {
            let ObstacleSpec::Circle { center, radius } = o;
            disks.push(Disk::new(*center, radius + rr));
            origins.push(("obstacles", i));
            area += Disk::new(*center, *radius).area();
        }
        // Eq. 1 counts obstacles and static nodes; the other mobile nodes are added to A_Obs too
        // (they are obstacles by assumption 1).
        for (kind, set, default) in [
            (
                "static_nodes",
                &scenario.static_nodes,
                DEFAULT_STATIC_RADIUS,
            ),
            (
                "mobile_nodes",
                &scenario.mobile_nodes,
                DEFAULT_MOBILE_RADIUS,
            ),
        ] {
            if let Some(s) = set {
                let r = s.radius.unwrap_or(default);
                for (i, p) in s.positions.iter().enumerate() {
                    disks.push(Disk::new(*p, r + rr));
                    origins.push((kind, i));
                    area += Disk::new(*p, r).area();
                }
            }
        }
        let free = scenario.workspace().inflate(-rr);
        let same = |b: &World| {
            b.scenario.grid == scenario.grid && b.scenario.polygons == scenario.polygons
        };
        let base = base.filter(|b| same(b)).map(|b| &b.map);
        let cells = match (&scenario.grid, base.and_then(MapWorld::cells)) {
            (Some(_), Some(c)) => Some(c.regrown(rr, free)),
            (Some(g), None) => Some(CellWorld::new(std::sync::Arc::new(g.load()?), rr, free)),
            (None, _) => None,
        };
        let polygons = match (&scenario.polygons, base.and_then(MapWorld::polygons)) {
            (Some(_), Some(p)) => Some(p.regrown(rr, free, scenario.workspace())),
            (Some(p), None) => Some(PolygonWorld::new(
                std::sync::Arc::new(PolygonMap::new(p.load()?)),
                rr,
                free,
                scenario.workspace(),
            )),
            (None, _) => None,
        };
        Ok(World {
            map: MapWorld::new(DiskWorld::new(free, disks, area), cells).with_polygons(polygons),
            origins,
            scenario,
            margins: Default::default(),
        })
    }

    fn check_endpoint(&self, name: &str, p: Point) -> Result<(), ScenarioError> {
        let disks = self.map.disks();
        if let Some(k) = disks
            .disks()
            .iter()
            .position(|d| p.dist2(d.center) < d.radius * d.radius)
        {
            let (kind, i) = self.origins[k];
            return Err(ScenarioError::new(
                name,
                format!(
                    "({}, {}) is inside {kind}[{i}] inflated by the robot radius {} (it must be at least {:.6} m from its centre)",
                    p.x,
                    p.y,
                    self.scenario.robot_radius(),
                    disks.disks()[k].radius
                ),
            ));
        }
        if let Some(cells) = self.map.cells() {
            if cells.point_hits(p) {
                let g = cells.grid();
                let d = cells.cell_distance(p, Real::INFINITY);
                return Err(ScenarioError::new(
                    name,
                    format!(
                        "({}, {}) is {} a blocked cell of the grid ({} x {} cells of {} m), nearer than the robot radius {}: move it to a free cell at least that far from every blocked one",
                        p.x,
                        p.y,
                        if d == 0.0 { "inside".to_string() } else { format!("{d:.4} m from") },
                        g.width(),
                        g.height(),
                        g.resolution(),
                        self.scenario.robot_radius()
                    ),
                ));
            }
        }
        if let Some(polygons) = self.map.polygons() {
            if polygons.point_hits(p) {
                let d = polygons.signed_distance(p);
                return Err(ScenarioError::new(
                    name,
                    format!(
                        "({}, {}) is {} a polygon, nearer than the robot radius {}: move it to free space at least that far from every polygon",
                        p.x,
                        p.y,
                        if d <= 0.0 { "inside".to_string() } else { format!("{d:.4} m from") },
                        self.scenario.robot_radius()
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Where each inflated disk came from: `(list name, index)`.
    pub fn origins(&self) -> &[(&'static str, usize)] {
        &self.origins
    }
    /// The scenario this world was built from.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }
    /// The collision checker: the inflated disks and, with a grid, its grown cells, in the
    /// deflated workspace.
    pub fn checker(&self) -> &MapWorld {
        &self.map
    }
    /// The inflated disks alone (the exact reference and the sensor-network missions plan
    /// among disks only).
    pub fn disks(&self) -> &DiskWorld {
        self.map.disks()
    }
    /// Whether the world has an occupancy grid.
    pub fn has_grid(&self) -> bool {
        self.map.cells().is_some()
    }
    /// Whether the world has polygon obstacles.
    pub fn has_polygons(&self) -> bool {
        self.map.polygons().is_some()
    }
    /// The checker with every inflated disk and grown cell grown by a further `margin` metres
    /// (the bounds unchanged), for planning a polyline that leaves the smoother room to turn.
    /// Built once per margin value and kept (O(n) the first time).
    pub fn with_margin(&self, margin: Real) -> std::sync::Arc<MapWorld> {
        let mut cache = self.margins.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, w)) = cache.iter().find(|(m, _)| *m == margin) {
            return w.clone();
        }
        let w = std::sync::Arc::new(self.map.grown(margin));
        cache.push((margin, w.clone()));
        w
    }

    /// The inflated disks, obstacles first, then static nodes, then mobile nodes.
    pub fn inflated_disks(&self) -> &[Disk] {
        self.map.disks().disks()
    }
    /// Eq. 1: rho = (A_Obs + N_static · A_Static) / A_s, with A_s the workspace area.
    pub fn coverage_density(&self) -> Real {
        self.map.obstacle_area() / self.scenario.workspace().area()
    }
    /// Number of static nodes.
    pub fn static_count(&self) -> usize {
        self.scenario
            .static_nodes
            .as_ref()
            .map_or(0, |s| s.positions.len())
    }
    /// Area of one static node, A_Static, square metres.
    pub fn static_area(&self) -> Real {
        Disk::new(Point::default(), self.scenario.static_radius()).area()
    }
}

/// Which static nodes have failed: listed, or drawn at random with a seed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Failures {
    /// Indices into `static_nodes.positions` (distinct, in range).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nodes: Option<Vec<usize>>,
    /// How many static nodes fail, drawn uniformly without replacement (with `seed`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<usize>,
    /// Seed of the draw (with `count`; default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
}

impl Failures {
    fn validate(&self, n_static: usize) -> Result<(), ScenarioError> {
        match (&self.nodes, self.count) {
            (Some(_), Some(_)) => Err(ScenarioError::new(
                "failures",
                "give either nodes (a list of indices) or count (with a seed), not both",
            )),
            (None, None) => Err(ScenarioError::new(
                "failures",
                "needs nodes (a list of static-node indices) or count (with a seed)",
            )),
            (Some(nodes), None) => {
                if self.seed.is_some() {
                    return Err(ScenarioError::new(
                        "failures.seed",
                        "only applies with count (the listed nodes are not drawn)",
                    ));
                }
                for (k, &i) in nodes.iter().enumerate() {
                    if i >= n_static {
                        return Err(ScenarioError::new(
                            format!("failures.nodes[{k}]"),
                            match n_static {
                                0 => format!("static node {i} does not exist: the scenario has no static nodes"),
                                1 => format!("static node {i} does not exist: there is one static node (index 0)"),
                                n => format!("static node {i} does not exist: there are {n} static nodes (indices 0 to {})", n - 1),
                            },
                        ));
                    }
                    if nodes[..k].contains(&i) {
                        return Err(ScenarioError::new(
                            format!("failures.nodes[{k}]"),
                            format!("static node {i} is listed twice"),
                        ));
                    }
                }
                Ok(())
            }
            (None, Some(c)) if c > n_static => Err(ScenarioError::new(
                "failures.count",
                format!("{c} failures but only {n_static} static nodes"),
            )),
            (None, Some(_)) => Ok(()),
        }
    }

    /// The failed static nodes, ascending: the listed ones, or `count` drawn without
    /// replacement from `n_static` with `seed` (a partial Fisher–Yates shuffle; the same seed
    /// gives the same nodes). Assumes the scenario was validated.
    pub fn resolve(&self, n_static: usize) -> Vec<usize> {
        let mut out = match (&self.nodes, self.count) {
            (Some(nodes), _) => nodes.clone(),
            (None, Some(c)) => {
                let mut rng = crate::sampling::Rng::new(self.seed.unwrap_or(0) ^ 0x6661_696c);
                let mut idx: Vec<usize> = (0..n_static).collect();
                for k in 0..c.min(n_static) {
                    let j = k + (rng.next_u64() % (n_static - k) as u64) as usize;
                    idx.swap(k, j);
                }
                idx.truncate(c.min(n_static));
                idx
            }
            (None, None) => Vec::new(),
        };
        out.sort_unstable();
        out
    }
}
