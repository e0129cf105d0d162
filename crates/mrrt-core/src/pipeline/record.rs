//! The `mrrt-result/1` record of a plan (docs/result-format.md), written once: the full record,
//! its summary (the record without its bulk) and the post-processed path of a polyline smoothed
//! on its own all serialise from the fields below.

use crate::geometry::{Point, Real};
use crate::path::Piece;
use crate::planners::{Status, Tree};
use crate::postprocess::{CornerReport, PostConfig, RepairReport, Smoothed};
use serde::ser::SerializeStruct;
use serde::{Serialize, Serializer};
use serde_json::Value;

use super::PlannerConfig;

/// The format string of a result file.
pub const RESULT_FORMAT: &str = "mrrt-result/1";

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
    /// Whether the search's path came from M-RRT's guide (a raster's chain) and not a tree.
    pub guided: bool,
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
    pub(crate) fn from_trees(start: &Tree, goal: Option<&Tree>) -> Self {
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

/// The resolved parameters of a plan (every declared one, defaults included): kept as the
/// configurations and written out only when the record is (a plan that is never saved never
/// pays for building that map).
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// The search.
    pub config: PlannerConfig,
    /// The post-processing.
    pub post: PostConfig,
}

impl Params {
    /// The parameters as the record's JSON object: the planner's, then the post-processing's
    /// (the exact planner has only `min_turn_radius` of those).
    pub fn to_value(&self) -> Value {
        let mut v = match &self.config {
            PlannerConfig::Rrt(c) => c.to_json(),
            PlannerConfig::Mrrt(c) => c.to_json(),
            PlannerConfig::RrtConnect(c) => c.to_json(),
            PlannerConfig::RrtStar(c) => c.to_json(),
            PlannerConfig::Visibility(c) => c.to_json(),
        };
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

/// A number as the record writes it: `null` when unbounded.
fn finite(x: Real) -> Option<Real> {
    x.is_finite().then_some(x)
}

/// What post-processing made of a polyline: the polyline smoothed (after pruning, tightening
/// and repair, as asked), the final pieces and what they are worth. A plan's record holds one;
/// smoothing a given polyline returns one on its own, where `polyline` keeps its name (in a
/// plan's record it is `pruned_path`).
#[derive(Clone, Debug, PartialEq)]
pub struct PathRecord {
    /// The polyline smoothed.
    pub polyline: Vec<Point>,
    /// The final path.
    pub pieces: Vec<Piece>,
    /// Exact arc length of `pieces` (infinite, `null` in the file, when there is no path).
    pub length: Real,
    /// Largest curvature along `pieces` (infinite, `null` in the file, when unbounded: a sharp
    /// corner, or no path).
    pub max_curvature: Real,
    /// R_min used, metres.
    pub min_turn_radius: Real,
    /// Whether every corner meets R_min and is collision-free.
    pub curvature_ok: bool,
    /// Each smoothed corner: cut, curvature, feasibility.
    pub corners: Vec<CornerReport>,
    /// What the repair step did.
    pub repair: RepairReport,
    /// The path's smallest distance to the grown obstacles, metres (exact to disks, to
    /// within 1e-4 m below to grid cells; infinite with no path or no obstacle).
    pub min_clearance: Real,
}

impl PathRecord {
    /// The path of a plan whose start is its goal: one line piece of length zero (so that
    /// every planner returns a piece to sample, as the exact one does).
    pub(crate) fn standing(at: Point, min_turn_radius: Real) -> Self {
        PathRecord {
            polyline: vec![at, at],
            pieces: vec![Piece::Line { a: at, b: at }],
            length: 0.0,
            max_curvature: 0.0,
            min_turn_radius,
            curvature_ok: true,
            corners: Vec::new(),
            repair: RepairReport::default(),
            min_clearance: Real::INFINITY,
        }
    }

    /// No path: nothing smoothed, unbounded length and curvature.
    pub(crate) fn none(min_turn_radius: Real) -> Self {
        PathRecord {
            polyline: Vec::new(),
            pieces: Vec::new(),
            length: Real::INFINITY,
            max_curvature: Real::INFINITY,
            min_turn_radius,
            curvature_ok: false,
            corners: Vec::new(),
            repair: RepairReport::default(),
            min_clearance: Real::INFINITY,
        }
    }

    /// The record of `polyline` smoothed into `smoothed` with R_min `min_turn_radius`.
    pub(crate) fn smoothed(
        polyline: Vec<Point>,
        smoothed: Smoothed,
        repair: RepairReport,
        min_turn_radius: Real,
    ) -> Self {
        PathRecord {
            polyline,
            pieces: smoothed.pieces,
            length: smoothed.length,
            max_curvature: smoothed.max_curvature,
            min_turn_radius,
            curvature_ok: smoothed.curvature_ok,
            corners: smoothed.corners,
            repair,
            min_clearance: Real::INFINITY,
        }
    }

    /// Replace the pieces (a lead-in, a lead-out, a cut at the goal region), their length and
    /// curvature measured again.
    pub(crate) fn set_pieces(&mut self, pieces: Vec<Piece>) {
        self.length = crate::path::pieces_length(&pieces);
        self.max_curvature = pieces.iter().map(Piece::max_curvature).fold(0.0, Real::max);
        self.curvature_ok = self.curvature_ok && self.max_curvature <= 1.0 / self.min_turn_radius;
        self.pieces = pieces;
    }

    /// Write the fields into `m`, the polyline under `polyline_key`; the corner reports only
    /// when `whole`.
    fn write_fields<M: SerializeStruct>(
        &self,
        m: &mut M,
        polyline_key: &'static str,
        whole: bool,
    ) -> Result<(), M::Error> {
        m.serialize_field(polyline_key, &self.polyline)?;
        m.serialize_field("pieces", &self.pieces)?;
        m.serialize_field("length", &finite(self.length))?;
        m.serialize_field("max_curvature", &finite(self.max_curvature))?;
        m.serialize_field("min_turn_radius", &self.min_turn_radius)?;
        m.serialize_field("curvature_ok", &self.curvature_ok)?;
        m.serialize_field("min_clearance", &finite(self.min_clearance))?;
        if whole {
            m.serialize_field("corners", &self.corners)?;
        }
        m.serialize_field("repair", &self.repair)
    }
}

impl Serialize for PathRecord {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_struct("PathRecord", 8)?;
        self.write_fields(&mut m, "polyline", true)?;
        m.end()
    }
}

/// Everything a plan produced: the `mrrt-result/1` record.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanResult {
    /// Always `"mrrt-result/1"`.
    pub format: &'static str,
    /// Planner name (as its configuration names it).
    pub planner: &'static str,
    /// Seed used.
    pub seed: u64,
    /// How the search ended.
    pub status: Status,
    /// Why there is no path, when the search found one that the ends' headings could not be
    /// joined to.
    pub reason: Option<String>,
    /// The resolved parameters.
    pub params: Params,
    /// Start.
    pub start: Point,
    /// Goal.
    pub goal: Point,
    /// The heading asked for at the start, radians.
    pub start_yaw: Option<Real>,
    /// The heading asked for at the goal, radians.
    pub goal_yaw: Option<Real>,
    /// The path the post-processing started from: the tree's, or the guide's way when `stats.guided`.
    pub raw_path: Vec<Point>,
    /// The path after greedy deletion (and tightening, when on), smoothed: its polyline is the
    /// record's `pruned_path`.
    pub path: PathRecord,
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

impl PlanResult {
    /// Whether a path was found.
    pub fn ok(&self) -> bool {
        self.status == Status::Exact
    }

    /// The record as JSON text.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("a result always serialises")
    }

    /// The record without its bulk (the tree, the search areas, the raw tree path, the
    /// resolved parameters and the per-corner reports): what a caller needs at once,
    /// serialised exactly as those fields of the full record are. A binding hands this over
    /// eagerly and the rest only when asked.
    pub fn summary(&self) -> Summary<'_> {
        Summary(self)
    }

    /// Write the record, in the file's order; the bulk only when `whole`.
    fn write<S: Serializer>(&self, s: S, whole: bool) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_struct("PlanResult", if whole { 25 } else { 20 })?;
        m.serialize_field("format", self.format)?;
        m.serialize_field("planner", self.planner)?;
        m.serialize_field("seed", &self.seed)?;
        m.serialize_field("status", &self.status)?;
        m.serialize_field("reason", &self.reason)?;
        if whole {
            m.serialize_field("params", &self.params)?;
        }
        m.serialize_field("start", &self.start)?;
        m.serialize_field("goal", &self.goal)?;
        m.serialize_field("start_yaw", &self.start_yaw)?;
        m.serialize_field("goal_yaw", &self.goal_yaw)?;
        if whole {
            m.serialize_field("raw_path", &self.raw_path)?;
        }
        self.path.write_fields(&mut m, "pruned_path", whole)?;
        m.serialize_field("timing", &self.timing)?;
        m.serialize_field("stats", &self.stats)?;
        if whole {
            m.serialize_field("tree", &self.tree)?;
            m.serialize_field("areas", &self.areas)?;
        }
        m.serialize_field("rho", &self.rho)?;
        m.end()
    }
}

impl Serialize for PlanResult {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.write(s, true)
    }
}

/// A view of a [`PlanResult`] without its bulk ([`PlanResult::summary`]).
#[derive(Clone, Copy, Debug)]
pub struct Summary<'a>(pub &'a PlanResult);

impl Serialize for Summary<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.0.write(s, false)
    }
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
