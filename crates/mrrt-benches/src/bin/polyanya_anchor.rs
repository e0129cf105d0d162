//! Our exact any-angle planner beside the `polyanya` crate on the grid maps.
//!
//! ```text
//! cargo run --release -p mrrt-benches --bin polyanya_anchor -- [--queries N] [--seed S] [--radius-cells R]
//!     [--frame cells|metres] [--report FILE.md] [MAP ...]
//! ```
//!
//! Without maps: every `examples/maps/movingai/*.map` and `examples/maps/ros/*.yaml`. Prints,
//! for each map, polyanya's mesh (build time, polygons) and each query (both times, both
//! lengths, their ratio, how deep each path goes into a blocked cell), then a markdown summary;
//! `--report` runs both frames and writes the document docs/polyanya-anchor.md is.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use mrrt_benches::anchor::{self, AnchorConfig, Frame, MapRecord, DEPTH_TOLERANCE};
use mrrt_core::world::maps::{load_map, Unknown};
use mrrt_core::Real;

fn default_maps() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/maps");
    let mut maps = Vec::new();
    for (dir, ext) in [("movingai", "map"), ("ros", "yaml")] {
        let Ok(entries) = std::fs::read_dir(root.join(dir)) else {
            continue;
        };
        let mut found: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == ext))
            .collect();
        found.sort();
        maps.extend(found);
    }
    maps
}

fn print_map(m: &MapRecord) {
    println!(
        "\n## {} ({} x {} cells, {} m a cell)\npolyanya mesh: {:.3} ms, {} polygons, {} vertices; \
         our CellWorld: {:.3} ms",
        m.name, m.width, m.height, m.resolution, m.mesh_ms, m.polygons, m.vertices, m.world_ms
    );
    println!(
        "{:>3} {:>10} {:>12} {:>10} {:>12} {:>15} {:>11} {:>11}",
        "q", "ours ms", "ours m", "poly ms", "poly m", "ratio", "ours depth", "poly depth"
    );
    for (i, q) in m.queries.iter().enumerate() {
        let status = if q.both() {
            String::new()
        } else {
            format!(
                "  ours {:?}, polyanya {}",
                q.ours_status,
                if q.theirs_path.is_some() {
                    "path"
                } else {
                    "none"
                }
            )
        };
        println!(
            "{:>3} {:>10.3} {:>12.6} {:>10.3} {:>12.6} {:>15.12} {:>11.2e} {:>11.2e}{}",
            i,
            q.ours_ms,
            q.ours_length,
            q.theirs_ms,
            q.theirs_length,
            q.ratio(),
            q.ours_depth,
            q.theirs_depth,
            status
        );
    }
}

/// What `--report` writes before the tables: how the anchor is run and read.
const METHOD: &str = "\
- **Polyanya's mesh**: one rectangle per maximal horizontal run of free cells, each side split \
at the ends of the runs above and below it, so that neighbours share whole edges. Its build \
time (runs, vertices, `Mesh::new` with polyanya's baking) is reported apart from the queries. \
In the first table the mesh is in cells counted from the map's origin (integers, exact in \
`f32`); in the second (`--frame metres`) in the map's metres.
- **Our search**: `reference::grid_shortest_path` (what `visibility` runs on a grid), the cells \
grown by 1e-8 of a cell (`--radius-cells`): near a point robot, as polyanya's paths are.
- **Queries**: seed 2024 by default, a fixed linear congruential stream: cell centres in one \
4-connected free region, at least 40 % of the free cells' bounding-box diagonal apart.
- **Check**: both paths are sampled every 1/64 of a cell, at every grid-line crossing, and at \
the deepest point of each piece inside a cell; a path is bad where it goes more than 1e-9 m \
into a blocked cell (or out of the grid).
- Times are one run of each query, no warm-up, on a shared machine: they move by tens of \
percent from run to run; read the medians and their ratio.
- Why two frames: polyanya's tolerances are absolute (its side test takes a cross product \
under 1e-4 as on the edge), about a tenth of a 3 cm cell; a mesh in cells keeps its \
coordinates whole numbers. The second table shows what a mesh in metres does on the Nav2 \
maps (the MovingAI maps have 1 m cells at the origin, so nothing changes there).
";

/// Run every map in `cfg`'s frame, printing each as it goes; the records, or the reason it
/// cannot.
fn run_frame(maps: &[PathBuf], cfg: &AnchorConfig) -> Result<Vec<MapRecord>, String> {
    let mut records = Vec::new();
    for path in maps {
        let name = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        let grid =
            load_map(path, Unknown::Blocked).map_err(|e| format!("{}: {e}", path.display()))?;
        let m = anchor::run_map(&name, grid, cfg)
            .map_err(|e| format!("{name}: polyanya would not build the mesh: {e}"))?;
        print_map(&m);
        records.push(m);
    }
    Ok(records)
}

/// The summary of one frame's run: the table, the paths that cut corners, polyanya's f32 gap.
fn summary(records: &[MapRecord]) -> String {
    let mut out = anchor::summary_table(records);
    out.push('\n');
    for (who, depth, found) in [
        (
            "polyanya",
            (|q: &anchor::QueryRecord| q.theirs_depth) as fn(&anchor::QueryRecord) -> Real,
            (|q: &anchor::QueryRecord| q.theirs_path.is_some()) as fn(&anchor::QueryRecord) -> bool,
        ),
        ("visibility", |q| q.ours_depth, |q| q.ours_path.len() > 1),
    ] {
        let all: Vec<_> = records.iter().flat_map(|m| &m.queries).collect();
        let paths = all.iter().filter(|q| found(q)).count();
        let bad = all.iter().filter(|q| depth(q) > DEPTH_TOLERANCE).count();
        let deepest = records
            .iter()
            .flat_map(|m| {
                m.queries
                    .iter()
                    .map(move |q| (depth(q) / m.resolution, depth(q)))
            })
            .fold(
                (0.0, 0.0),
                |a: (Real, Real), b| if b.0 > a.0 { b } else { a },
            );
        out += &format!(
            "- {who}: {bad} of {paths} paths enter a blocked cell; deepest {:.3e} m ({:.3e} of a cell)\n",
            deepest.1, deepest.0
        );
    }
    let f32_gap = records
        .iter()
        .flat_map(|m| &m.queries)
        .filter(|q| q.theirs_path.is_some())
        .map(|q| (q.theirs_reported - q.theirs_length).abs())
        .fold(0.0, Real::max);
    out += &format!(
        "- polyanya's own f32 length differs from the f64 sum of its path by at most {f32_gap:.3e} m\n"
    );
    out
}

fn main() -> ExitCode {
    let mut cfg = AnchorConfig::default();
    let mut maps = Vec::new();
    let mut report = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if !a.starts_with("--") {
            maps.push(PathBuf::from(a));
            continue;
        }
        let v = args.next().unwrap_or_default();
        let ok = match a.as_str() {
            "--queries" => v.parse().map(|v| cfg.queries = v).is_ok(),
            "--seed" => v.parse().map(|v| cfg.seed = v).is_ok(),
            "--radius-cells" => v.parse().map(|v| cfg.radius_cells = v).is_ok(),
            "--frame" => match v.as_str() {
                "cells" => Some(Frame::Cells),
                "metres" => Some(Frame::Metres),
                _ => None,
            }
            .map(|f| cfg.frame = f)
            .is_some(),
            "--report" => {
                report = Some(PathBuf::from(&v));
                !v.is_empty()
            }
            _ => false,
        };
        if !ok {
            eprintln!(
                "bad option {a} {v}: --queries N, --seed S, --radius-cells R, --frame cells|metres \
                 or --report FILE.md"
            );
            return ExitCode::FAILURE;
        }
    }
    if maps.is_empty() {
        maps = default_maps();
    }
    println!(
        "# polyanya anchor\npolyanya {} (f32, rectangle mesh of horizontal free runs) vs our exact \
         grid search (robot radius {:e} of a cell, near a point robot); {} queries a map, seed {}, \
         both ends cell centres in one free region at least {} of the free space's diagonal \
         apart; depth = deepest point inside a blocked cell (metres, dense sampling, bad past \
         {:e} m)",
        anchor::POLYANYA_VERSION,
        cfg.radius_cells,
        cfg.queries,
        cfg.seed,
        anchor::MIN_SPREAD,
        DEPTH_TOLERANCE
    );
    // With --report, both frames (cells, then metres); else the one asked for.
    let frames = match report {
        Some(_) => vec![Frame::Cells, Frame::Metres],
        None => vec![cfg.frame],
    };
    let mut sections = Vec::new();
    for frame in frames {
        let cfg = AnchorConfig { frame, ..cfg };
        let records = match run_frame(&maps, &cfg) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("{e}");
                return ExitCode::FAILURE;
            }
        };
        let text = summary(&records);
        println!("\n## Summary, mesh in {frame:?} (medians over queries; the last row over all maps)\n\n{text}");
        sections.push((frame, text));
    }
    if let Some(path) = report {
        let mut doc = format!(
            "# Polyanya anchor: our exact grid search beside polyanya\n\n\
             Generated by `cargo run --release -p mrrt-benches --bin polyanya_anchor -- --report \
             {}` (crates/mrrt-benches/src/bin/polyanya_anchor.rs); do not edit. polyanya {}, {} \
             queries a map, on every map of `examples/maps/movingai` and `examples/maps/ros`.\n\n{METHOD}",
            path.display(),
            anchor::POLYANYA_VERSION,
            cfg.queries
        );
        for (frame, text) in &sections {
            let title = match frame {
                Frame::Cells => "Mesh in cells",
                Frame::Metres => "Mesh in metres (`--frame metres`)",
            };
            doc += &format!("\n## {title}\n\n{text}");
        }
        if let Err(e) = std::fs::write(&path, doc) {
            eprintln!("{}: {e}", path.display());
            return ExitCode::FAILURE;
        }
        println!("report written   {}", path.display());
    }
    ExitCode::SUCCESS
}
