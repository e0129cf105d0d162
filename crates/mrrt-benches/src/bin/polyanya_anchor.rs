//! Our exact any-angle planner beside the `polyanya` crate on the grid maps.
//!
//! ```text
//! cargo run --release -p mrrt-benches --bin polyanya_anchor -- [--queries N] [--seed S] [--radius-cells R]
//!     [--frame cells|metres] [MAP ...]
//! ```
//!
//! Without maps: every `examples/maps/movingai/*.map` and `examples/maps/ros/*.yaml`. Prints,
//! for each map, polyanya's mesh (build time, polygons) and each query (both times, both
//! lengths, their ratio, how deep each path goes into a blocked cell), then a markdown summary.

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

fn main() -> ExitCode {
    let mut cfg = AnchorConfig::default();
    let mut maps = Vec::new();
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
            _ => false,
        };
        if !ok {
            eprintln!("bad option {a} {v}: --queries N, --seed S, --radius-cells R or --frame cells|metres");
            return ExitCode::FAILURE;
        }
    }
    if maps.is_empty() {
        maps = default_maps();
    }

    println!(
        "# polyanya anchor\npolyanya {} (f32, rectangle mesh of horizontal free runs, in {}, as \
         `--frame` says) vs our exact grid search (robot radius {:e} of a cell, near a point robot); {} \
         queries a map, seed {}, both ends cell centres in one free region at least \
         {} of the free space's diagonal apart; depth = deepest point inside a blocked cell \
         (metres, dense sampling, bad past {:e} m)",
        anchor::POLYANYA_VERSION,
        match cfg.frame {
            Frame::Cells => "cells from the map's origin",
            Frame::Metres => "the map's metres",
        },
        cfg.radius_cells,
        cfg.queries,
        cfg.seed,
        anchor::MIN_SPREAD,
        DEPTH_TOLERANCE
    );
    let mut records = Vec::new();
    for path in &maps {
        let name = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        let grid = match load_map(path, Unknown::Blocked) {
            Ok(g) => g,
            Err(e) => {
                eprintln!("{}: {e}", path.display());
                return ExitCode::FAILURE;
            }
        };
        match anchor::run_map(&name, grid, &cfg) {
            Ok(m) => {
                print_map(&m);
                records.push(m);
            }
            Err(e) => {
                eprintln!("{name}: polyanya would not build the mesh: {e}");
                return ExitCode::FAILURE;
            }
        }
    }

    println!("\n## Cut corners");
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
        let bad: Vec<_> = all.iter().filter(|q| depth(q) > DEPTH_TOLERANCE).collect();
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
        println!(
            "{who}: {} of {paths} paths enter a blocked cell; deepest {:.3e} m ({:.3e} of a cell)",
            bad.len(),
            deepest.1,
            deepest.0
        );
    }

    let f32_gap = records
        .iter()
        .flat_map(|m| &m.queries)
        .filter(|q| q.theirs_path.is_some())
        .map(|q| (q.theirs_reported - q.theirs_length).abs())
        .fold(0.0, Real::max);
    println!(
        "polyanya's own f32 length differs from the f64 sum of its path by at most {f32_gap:.3e} m"
    );

    println!("\n## Summary (medians over queries; the last row over all maps)\n");
    print!("{}", anchor::summary_table(&records));
    println!(
        "\nmachine: 2 shared cores (another developer building), timings noisy; one run of each \
         query, no warm-up"
    );
    ExitCode::SUCCESS
}
