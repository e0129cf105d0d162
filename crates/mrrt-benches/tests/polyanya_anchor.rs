//! The polyanya anchor against its oracles: polyanya's lengths against our exact search on a
//! real map, the mesh against the cells it is built from, the depth check against depths
//! worked out by hand.

use std::path::Path;

use glam::Vec2;
use mrrt_benches::anchor::{
    grid_mesh, length_tolerance, penetration, run_map, AnchorConfig, Frame, DEPTH_TOLERANCE,
};
use mrrt_core::planners::Status;
use mrrt_core::world::maps::{load_map, Unknown};
use mrrt_core::world::OccupancyGrid;
use mrrt_core::Point;

fn grid(rows: &[&str], res: f64, origin: Point) -> OccupancyGrid {
    OccupancyGrid::from_rows_top_down(rows, res, origin, |c| c == '@')
}

#[test]
fn polyanya_and_our_exact_search_agree_on_the_maze() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/maps/movingai/maze-32-32-2.map");
    let g = load_map(&path, Unknown::Blocked).expect("the example map loads");
    let res = g.resolution();
    let cfg = AnchorConfig {
        queries: 3,
        ..AnchorConfig::default()
    };
    let m = run_map("maze-32-32-2.map", g, &cfg).expect("the mesh builds");
    assert_eq!(m.queries.len(), 3);
    for q in &m.queries {
        assert_eq!(q.ours_status, Status::Exact, "{q:?}");
        let theirs = q.theirs_path.as_ref().expect("polyanya finds the path");
        let tol = length_tolerance(res, theirs.len());
        assert!(
            (q.ours_length - q.theirs_length).abs() <= tol,
            "ours {} polyanya {} tolerance {tol}",
            q.ours_length,
            q.theirs_length
        );
        assert!(q.ours_length <= q.theirs_length + tol);
        assert!(q.ours_depth <= DEPTH_TOLERANCE, "ours enters a cell: {q:?}");
        assert!(q.theirs_depth <= 1e-2 * res, "polyanya cuts deep: {q:?}");
        assert_eq!(theirs.first(), Some(&q.ends[0]));
        assert!(theirs.last().unwrap().dist(q.ends[1]) <= 1e-5 * res);
    }
}

#[test]
fn the_mesh_has_a_rectangle_a_run_and_joins_cells_by_sides_only() {
    // Two runs a row; column 3 is blocked, so column 4 is a region of its own.
    let g = grid(&["...@.", "@..@.", "..@@."], 1.0, Point::new(0.0, 0.0));
    let m = grid_mesh(&g, Frame::Cells).expect("the mesh builds");
    assert_eq!(m.polygons, 6);
    // Across shared sides: from the middle run to the top-left run.
    let p = m.mesh.path(Vec2::new(1.5, 1.5), Vec2::new(0.5, 2.5));
    assert!(p.is_some());
    assert!(m
        .mesh
        .path(Vec2::new(1.5, 1.5), Vec2::new(4.5, 1.5))
        .is_none());
}

#[test]
fn cells_touching_at_a_corner_block_a_point() {
    // Free cells (0, 0) and (1, 1) meet only at the point (1, 1).
    let g = grid(&["@.", ".@"], 1.0, Point::new(0.0, 0.0));
    let m = grid_mesh(&g, Frame::Cells).expect("the mesh builds");
    assert_eq!(m.polygons, 2);
    assert!(m
        .mesh
        .path(Vec2::new(0.5, 0.5), Vec2::new(1.5, 1.5))
        .is_none());
}

#[test]
fn polyanya_bends_round_a_wall_on_a_shifted_map() {
    // A wall in the middle column but its top cell; metres far from the origin, 5 cm cells.
    let (res, o) = (0.05, Point::new(-15.1, -25.0));
    let g = grid(&["...", ".@.", ".@."], res, o);
    let cfg = AnchorConfig {
        queries: 3,
        ..AnchorConfig::default()
    };
    let m = run_map("wall", g.clone(), &cfg).expect("the mesh builds");
    assert_eq!(m.polygons, 5);
    assert_eq!(m.queries.len(), 3);
    for q in &m.queries {
        let tol = length_tolerance(res, q.theirs_path.as_ref().map_or(0, Vec::len));
        assert!((q.ours_length - q.theirs_length).abs() <= tol, "{q:?}");
    }
    let p = grid_mesh(&g, Frame::Cells)
        .unwrap()
        .mesh
        .path(Vec2::new(0.5, 0.5), Vec2::new(2.5, 0.5))
        .expect("round the wall");
    // Up to the wall's top corners and down again (in cells): two sides of sqrt(0.5² + 1.5²)
    // and one across.
    let want = 2.0 * (0.25f32 + 2.25).sqrt() + 1.0;
    assert!((p.length - want).abs() < 1e-4, "{} vs {want}", p.length);
}

#[test]
fn the_depth_check_finds_what_is_worked_out_by_hand() {
    let g = grid(&["...", ".@.", "..."], 2.0, Point::new(10.0, 20.0));
    // Through the blocked cell's centre: half a side deep.
    let d = penetration(&g, &[Point::new(11.0, 23.0), Point::new(15.0, 23.0)]);
    assert!((d - 1.0).abs() < 1e-12, "{d}");
    // Along its top side, and round it: never inside.
    let round = [
        Point::new(11.0, 25.0),
        Point::new(16.0, 24.0),
        Point::new(16.0, 21.0),
    ];
    assert!(penetration(&g, &round) <= 0.0);
    // Across the corner (12, 24), the line y = x + 12 - e: inside for x in (12, 12 + e), at
    // most e / 2 from the sides there, far between the 1/64-cell samples.
    let e = 1e-7;
    let d = penetration(
        &g,
        &[Point::new(11.0, 23.0 - e), Point::new(13.0, 25.0 - e)],
    );
    let want = e / 2.0;
    assert!((d - want).abs() < 1e-12, "{d} vs {want}");
    // Leaving the grid counts too.
    let d = penetration(&g, &[Point::new(11.0, 21.0), Point::new(9.5, 21.0)]);
    assert!((d - 0.5).abs() < 1e-12, "{d}");
}

#[test]
fn exact_grid_search_at_radius_zero_finds_the_shortest_path() {
    // Radius 0 is taken as a billionth of a cell, and the search checks its tangents against
    // the cells shrunk by a hair below it: the answers equal those at 1e-8 of a cell.
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/maps/movingai/maze-32-32-2.map");
    let g = load_map(&path, Unknown::Blocked).expect("the example map loads");
    let at = |radius_cells| {
        let cfg = AnchorConfig {
            queries: 3,
            radius_cells,
            ..AnchorConfig::default()
        };
        run_map("maze-32-32-2.map", g.clone(), &cfg).expect("the mesh builds")
    };
    let (zero, tiny) = (at(0.0), at(1e-8));
    for (z, t) in zero.queries.iter().zip(&tiny.queries) {
        assert_eq!(z.ours_status, Status::Exact);
        assert!((z.ours_length - t.ours_length).abs() < 1e-6, "{z:?}");
    }
}
