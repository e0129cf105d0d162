//! Every answer of the grid world against brute force over all cells, computed another way:
//! the distance from a shape to a square by minimising along the shape (golden-section search
//! on a segment, where the distance is convex; dense sampling and refinement on a curve).

use super::*;
use crate::sampling::Rng;
use std::sync::Arc;

fn random_grid(rng: &mut Rng, max_side: Real, max_fill: Real, res: Real) -> OccupancyGrid {
    let w = 1 + rng.range(0.0, max_side) as usize;
    let h = 1 + rng.range(0.0, max_side) as usize;
    let fill = rng.range(0.0, max_fill);
    let origin = Point::new(rng.range(-5.0, 5.0), rng.range(-5.0, 5.0));
    let mut g = OccupancyGrid::new(w, h, res, origin);
    for r in 0..h {
        for c in 0..w {
            if rng.unit() < fill {
                g.set(c, r, true);
            }
        }
    }
    g
}

/// Distance from `p` to the closed box, written out from the box's sides.
fn box_distance(p: Point, b: &Aabb) -> Real {
    let cx = p.x.clamp(b.min.x, b.max.x);
    let cy = p.y.clamp(b.min.y, b.max.y);
    ((p.x - cx).powi(2) + (p.y - cy).powi(2)).sqrt()
}

fn golden_min(f: impl Fn(Real) -> Real, mut lo: Real, mut hi: Real) -> Real {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..200 {
        let (m1, m2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if f(m1) < f(m2) {
            hi = m2;
        } else {
            lo = m1;
        }
    }
    f(0.5 * (lo + hi)).min(f(0.0)).min(f(1.0))
}

/// The distance from the segment to the nearest blocked cell, over every cell.
fn segment_oracle(g: &OccupancyGrid, a: Point, b: Point) -> Real {
    let mut best = Real::INFINITY;
    for r in 0..g.height() {
        for c in 0..g.width() {
            if g.is_blocked(c, r) {
                let bx = g.cell_box(c, r);
                best = best.min(golden_min(|t| box_distance(a.lerp(b, t), &bx), 0.0, 1.0));
            }
        }
    }
    best
}

fn curve_oracle(g: &OccupancyGrid, q: &QuadBezier) -> Real {
    path_oracle(g, |t| q.eval(t))
}

/// The distance from the curve `at(t)`, `t` in [0, 1], to the nearest blocked cell, over
/// every cell: dense sampling along it, refined around the nearest sample by golden-section
/// search.
fn path_oracle(g: &OccupancyGrid, at: impl Fn(Real) -> Point) -> Real {
    let mut best = Real::INFINITY;
    for r in 0..g.height() {
        for c in 0..g.width() {
            if !g.is_blocked(c, r) {
                continue;
            }
            let bx = g.cell_box(c, r);
            let f = |t: Real| box_distance(at(t.clamp(0.0, 1.0)), &bx);
            let n = 400;
            let (mut k, mut m) = (0, Real::INFINITY);
            for i in 0..=n {
                let v = f(i as Real / n as Real);
                if v < m {
                    (k, m) = (i, v);
                }
            }
            let (lo, hi) = ((k as Real - 1.0) / n as Real, (k as Real + 1.0) / n as Real);
            best = best
                .min(m)
                .min(golden_min(|t| f(lo + t * (hi - lo)), 0.0, 1.0));
        }
    }
    best
}

fn world(g: OccupancyGrid, radius: Real) -> CellWorld {
    let bounds = g.extent().inflate(-radius);
    CellWorld::new(Arc::new(g), radius, bounds)
}

#[test]
fn segments_agree_with_brute_force_over_all_cells() {
    let mut rng = Rng::new(11);
    let mut checked = 0;
    for _ in 0..300 {
        let res = rng.range(0.05, 2.0);
        let g = random_grid(&mut rng, 20.0, 0.9, res);
        let radius = if rng.unit() < 0.2 {
            0.0
        } else {
            rng.range(0.0, 1.5) * res
        };
        let ext = g.extent().inflate(res);
        let w = world(g.clone(), radius);
        for _ in 0..20 {
            let a = rng.point_in(ext);
            let b = if rng.unit() < 0.1 {
                a
            } else {
                rng.point_in(ext)
            };
            let d = segment_oracle(&g, a, b);
            if radius > 0.0 && (d - radius).abs() < 1e-7 || radius == 0.0 && d < 1e-7 {
                continue; // grazing: floating point decides
            }
            assert_eq!(
                w.segment_hits(a, b),
                d < radius || (radius == 0.0 && d == 0.0),
                "{a:?} {b:?} r {radius} d {d}"
            );
            checked += 1;
        }
    }
    assert!(checked > 4000);
}

#[test]
fn segment_distance_is_the_distance_to_the_nearest_cell_within_its_limit() {
    let mut rng = Rng::new(12);
    let (mut exact, mut beyond) = (0, 0);
    for _ in 0..400 {
        let res = rng.range(0.05, 2.0);
        let fill = if rng.unit() < 0.3 { 0.05 } else { 0.6 };
        let g = random_grid(&mut rng, 24.0, fill, res);
        // Ends well outside the map too: the band must grow past the map's edge.
        let ext = g.extent().inflate(rng.range(0.0, 10.0) * res);
        let w = world(g.clone(), 0.5 * res);
        for _ in 0..15 {
            let a = rng.point_in(ext);
            let b = if rng.unit() < 0.1 {
                a
            } else {
                rng.point_in(ext)
            };
            let d = segment_oracle(&g, a, b);
            if d.is_infinite() {
                assert_eq!(w.piece_distance(&Piece::Line { a, b }, Real::INFINITY), d);
                continue;
            }
            let limit = if rng.unit() < 0.5 {
                Real::INFINITY
            } else {
                rng.range(0.0, 3.0) * d.min(100.0)
            };
            let got = w.piece_distance(&Piece::Line { a, b }, limit);
            if (d - limit).abs() <= 1e-9 {
                continue; // at the limit: floating point decides which side
            }
            if d <= limit {
                assert!((got - d).abs() <= 1e-9 * (1.0 + d), "{a:?} {b:?} {got} {d}");
                exact += 1;
            } else {
                assert!(
                    got > limit && got >= d - 1e-9,
                    "{a:?} {b:?} {got} {d} {limit}"
                );
                beyond += 1;
            }
        }
    }
    assert!(exact > 3000 && beyond > 300, "{exact} {beyond}");
}

#[test]
fn at_zero_radius_touching_a_cell_is_a_hit_and_walls_have_no_seams() {
    // Two cells meeting at a corner: a point robot may not slip through the corner.
    let mut g = OccupancyGrid::new(3, 2, 1.0, Point::new(0.0, 0.0));
    g.set(0, 0, true);
    g.set(1, 1, true);
    g.set(2, 1, true);
    let w = world(g, 0.0);
    assert!(w.segment_hits(Point::new(0.0, 2.0), Point::new(2.0, 0.0)));
    // Along a cell's side: touching, a hit; a millionth of a metre off it: free.
    assert!(w.segment_hits(Point::new(0.0, 1.0), Point::new(0.9, 1.0)));
    assert!(!w.segment_hits(Point::new(0.0, 1.000001), Point::new(0.9, 1.000001)));
    // The seam between two blocked cells is inside the wall.
    assert!(w.segment_hits(Point::new(2.0, 1.2), Point::new(2.0, 1.8)));
    // Grown by 0.1: a line 0.05 from the cells is blocked, one just over 0.1 away is free.
    let w = w.grown(0.1);
    assert!(w.segment_hits(Point::new(0.0, 1.05), Point::new(0.5, 1.05)));
    assert!(!w.segment_hits(Point::new(0.0, 1.100001), Point::new(0.5, 1.100001)));
}

#[test]
fn points_and_clearance_agree_with_brute_force() {
    let mut rng = Rng::new(12);
    for _ in 0..200 {
        let res = rng.range(0.05, 2.0);
        let g = random_grid(&mut rng, 25.0, 0.8, res);
        let radius = rng.range(0.0, 1.0) * res;
        let w = world(g.clone(), radius);
        for _ in 0..30 {
            let p = rng.point_in(g.extent().inflate(res));
            let mut d = Real::INFINITY;
            for r in 0..g.height() {
                for c in 0..g.width() {
                    if g.is_blocked(c, r) {
                        d = d.min(box_distance(p, &g.cell_box(c, r)));
                    }
                }
            }
            if (d - radius).abs() > 1e-9 && !(radius == 0.0 && d < 1e-9) {
                assert_eq!(w.point_hits(p), d < radius, "{p:?} r {radius} d {d}");
            }
            let b = w.bounds();
            let wall = (p.x - b.min.x)
                .min(b.max.x - p.x)
                .min(p.y - b.min.y)
                .min(b.max.y - p.y);
            let want = if wall < 0.0 {
                wall
            } else {
                wall.min(d - radius)
            };
            assert!(
                (w.clearance(p) - want).abs() < 1e-9,
                "{p:?}: {} vs {want}",
                w.clearance(p)
            );
        }
    }
}

#[test]
fn piece_distance_of_curves_and_arcs_is_the_distance_to_the_nearest_cell() {
    let mut rng = Rng::new(19);
    let (mut exact, mut beyond, mut touching) = (0, 0, 0);
    for _ in 0..200 {
        let res = rng.range(0.1, 1.5);
        let fill = if rng.unit() < 0.3 { 0.05 } else { 0.6 };
        let g = random_grid(&mut rng, 12.0, fill, res);
        let ext = g.extent().inflate(rng.range(0.0, 6.0) * res);
        let w = world(g.clone(), 0.5 * res);
        for k in 0..10 {
            let (piece, d) = if k % 2 == 0 {
                let q = QuadBezier::new(rng.point_in(ext), rng.point_in(ext), rng.point_in(ext));
                (Piece::QuadBezier(q), curve_oracle(&g, &q))
            } else {
                let centre = rng.point_in(ext);
                let rad = rng.range(0.05, 0.6) * ext.width().max(ext.height());
                let a0 = rng.range(-7.0, 7.0);
                let a1 = a0 + rng.range(-6.5, 6.5);
                let arc = CircleArc::new(centre, rad, a0, a1);
                let piece = Piece::Arc {
                    center: centre,
                    radius: rad,
                    start_angle: a0,
                    end_angle: a1,
                };
                (piece, path_oracle(&g, |t| arc.eval(t)))
            };
            if d.is_infinite() {
                assert_eq!(w.piece_distance(&piece, Real::INFINITY), d);
                continue;
            }
            let limit = if rng.unit() < 0.5 {
                Real::INFINITY
            } else {
                rng.range(0.0, 3.0) * d.min(100.0)
            };
            let got = w.piece_distance(&piece, limit);
            // The oracle samples: it may stand a little above the true distance, and a curve
            // that touches a cell reads a small positive distance there.
            let tol = 1e-7 * (1.0 + d);
            if (d - limit).abs() <= tol {
                continue;
            }
            if d <= limit {
                assert!(
                    got <= d + tol && got >= d - tol,
                    "{piece:?} got {got} oracle {d}"
                );
                if d < tol {
                    touching += 1;
                }
                exact += 1;
            } else {
                assert!(got > limit && got >= d - tol, "{piece:?} {got} {d} {limit}");
                beyond += 1;
            }
        }
    }
    assert!(
        exact > 1000 && beyond > 80 && touching > 200,
        "{exact} {beyond} {touching}"
    );
}

#[test]
fn curves_agree_with_brute_force_over_all_cells() {
    let mut rng = Rng::new(13);
    let mut checked = 0;
    for _ in 0..150 {
        let res = rng.range(0.1, 1.5);
        let g = random_grid(&mut rng, 12.0, 0.7, res);
        // Radii up to four cells (a Nav2 robot's), where a corner's disk reaches past the
        // cells beside it.
        let radius = if rng.unit() < 0.2 {
            0.0
        } else {
            rng.range(0.0, 4.0) * res
        };
        let ext = g.extent().inflate(res);
        let w = world(g.clone(), radius);
        for _ in 0..10 {
            let q = QuadBezier::new(rng.point_in(ext), rng.point_in(ext), rng.point_in(ext));
            let d = curve_oracle(&g, &q);
            if (d - radius).abs() < 1e-6 || (radius == 0.0 && d < 1e-6) {
                continue;
            }
            assert_eq!(w.curve_hits(&q), d < radius, "{q:?} r {radius} d {d}");
            checked += 1;
        }
    }
    assert!(checked > 1000);
}

#[test]
fn components_count_a_wall_once_and_extents_cover_its_cells() {
    let rows = [
        "..........",
        ".####.....",
        "....#..#..",
        "....#.....",
        "..........",
    ];
    let g = OccupancyGrid::from_rows_top_down(&rows, 1.0, Point::new(0.0, 0.0), |c| c == '#');
    assert_eq!(g.blocked_count(), 7);
    // Row 0 of the file is the top: "#" at file row 1, column 1 is cell (1, 3).
    assert!(g.is_blocked(1, 3) && !g.is_blocked(1, 1));
    let w = world(g, 0.2);
    // A vertical line at x = 4.5 crosses the L-shaped wall: one obstacle, spanning x 1..5.
    let (a, b) = (Point::new(4.5, 0.0), Point::new(4.5, 5.0));
    let merged = w.crossing_extents(a, b, true);
    assert_eq!(merged.len(), 1);
    // The normal of a line pointing up is -x: offsets run from -(5 - 4.5) - r to (4.5 - 1) + r.
    let iv = merged[0];
    assert!(
        (iv.lo - (-0.5 - 0.2)).abs() < 1e-12 && (iv.hi - (3.5 + 0.2)).abs() < 1e-12,
        "{iv:?}"
    );
    assert_eq!(w.crossing_extents(a, b, false).len(), 3);
    assert!((w.obstacle_area() - 7.0).abs() < 1e-12);
}

#[test]
fn the_rim_is_the_blocked_cells_with_a_free_or_missing_neighbour() {
    let mut rng = Rng::new(29);
    for case in 0..300 {
        // Widths across word boundaries (63, 64, 65, 128, ...) as well as random ones.
        let w = [1, 63, 64, 65, 127, 128, 129][case % 7] + rng.range(0.0, 3.0) as usize;
        let h = 1 + rng.range(0.0, 40.0) as usize;
        let fill = rng.range(0.3, 1.0);
        let mut g = OccupancyGrid::new(w, h, 0.5, Point::new(-1.0, 2.0));
        for r in 0..h {
            for c in 0..w {
                if rng.unit() < fill {
                    g.set(c, r, true);
                }
            }
        }
        let rim = g.rim();
        let mut count = 0;
        for r in 0..h {
            for c in 0..w {
                let open = (-1i64..=1).any(|dy| {
                    (-1i64..=1).any(|dx| {
                        let (x, y) = (c as i64 + dx, r as i64 + dy);
                        x < 0
                            || y < 0
                            || x >= w as i64
                            || y >= h as i64
                            || !g.is_blocked(x as usize, y as usize)
                    })
                });
                let want = g.is_blocked(c, r) && open;
                assert_eq!(rim.is_blocked(c, r), want, "{w} x {h}: cell ({c}, {r})");
                count += want as usize;
            }
        }
        assert_eq!(rim.blocked_count(), count);
    }
}

#[test]
fn component_hulls_are_the_hulls_of_all_their_rim_corners() {
    let mut rng = Rng::new(23);
    let mut parts = 0;
    for _ in 0..300 {
        let res = rng.range(0.05, 2.0);
        let fill = rng.range(0.05, 0.9);
        let g = random_grid(&mut rng, 30.0, fill, res);
        let w = world(g.clone(), 0.3 * res);
        let comps = w.components();
        // Brute force: every rim cell's four corners, by the label the flood fill gave.
        let mut corners = vec![Vec::new(); comps.hulls.len()];
        for r in 0..g.height() {
            for c in 0..g.width() {
                if w.rim.is_blocked(c, r) {
                    let id = comps.label[r * g.width() + c] as usize;
                    corners[id].extend(g.cell_box(c, r).corners());
                }
            }
        }
        for (id, pts) in corners.iter().enumerate() {
            assert_eq!(comps.hulls[id], convex_hull(pts), "component {id}");
            parts += 1;
        }
    }
    assert!(parts > 1000, "{parts}");
}

#[test]
fn a_large_map_is_cheap_to_hold() {
    let g = OccupancyGrid::new(8192, 8192, 0.05, Point::new(0.0, 0.0));
    assert!(g.bytes() <= 8192 * 8192 / 8);
}

/// How deep `p` is inside the box (negative outside): the nearest side's distance.
fn depth(p: Point, b: &Aabb) -> Real {
    (p.x - b.min.x)
        .min(b.max.x - p.x)
        .min(p.y - b.min.y)
        .min(b.max.y - p.y)
}

#[test]
fn at_zero_radius_a_segment_hits_by_meeting_a_cell() {
    let mut rng = Rng::new(14);
    let (mut hits, mut misses) = (0, 0);
    for _ in 0..300 {
        let res = rng.range(0.05, 2.0);
        let g = random_grid(&mut rng, 15.0, 0.8, res);
        let w = world(g.clone(), 0.0);
        let ext = g.extent().inflate(res);
        for _ in 0..20 {
            let (a, b) = (rng.point_in(ext), rng.point_in(ext));
            // The depth along a segment is concave: its maximum by golden-section search.
            let mut deepest = Real::NEG_INFINITY;
            for r in 0..g.height() {
                for c in 0..g.width() {
                    if g.is_blocked(c, r) {
                        let bx = g.cell_box(c, r);
                        deepest = deepest.max(-golden_min(|t| -depth(a.lerp(b, t), &bx), 0.0, 1.0));
                    }
                }
            }
            if deepest.abs() < 1e-7 {
                continue;
            }
            assert_eq!(w.segment_hits(a, b), deepest > 0.0, "{a:?} {b:?}");
            if deepest > 0.0 {
                hits += 1
            } else {
                misses += 1
            }
        }
    }
    assert!(hits > 1000 && misses > 1000, "{hits} {misses}");
}

#[test]
fn arcs_agree_with_brute_force_over_all_cells() {
    let mut rng = Rng::new(17);
    let mut checked = 0;
    let (mut hits, mut misses) = (0, 0);
    for _ in 0..150 {
        let res = rng.range(0.1, 1.5);
        let g = random_grid(&mut rng, 12.0, 0.6, res);
        let radius = if rng.unit() < 0.2 {
            0.0
        } else {
            rng.range(0.0, 1.0) * res
        };
        let ext = g.extent().inflate(res);
        let w = world(g.clone(), radius);
        for _ in 0..10 {
            let centre = rng.point_in(ext);
            let rad = rng.range(0.05, 0.6) * ext.width().max(ext.height());
            let a0 = rng.range(-7.0, 7.0);
            let sweep = rng.range(-6.5, 6.5);
            let arc = CircleArc::new(centre, rad, a0, a0 + sweep);
            let d = path_oracle(&g, |t| arc.eval(t));
            if (d - radius).abs() < 1e-6 || (radius == 0.0 && d < 1e-6) {
                continue;
            }
            let hit = w.arc_hits(&arc);
            assert_eq!(hit, d < radius, "{arc:?} r {radius} d {d}");
            if hit {
                hits += 1;
            } else {
                misses += 1;
            }
            checked += 1;
        }
    }
    assert!(
        checked > 1000 && hits > 100 && misses > 100,
        "{hits} {misses}"
    );
}

#[test]
fn corners_near_a_triangle_are_the_region_corners_each_once() {
    let mut rng = Rng::new(17);
    let mut found = 0;
    for _ in 0..300 {
        let res = rng.range(0.05, 2.0);
        let g = random_grid(&mut rng, 16.0, 0.7, res);
        let w = world(g.clone(), 0.0);
        let ext = g.extent().inflate(res);
        let t = [rng.point_in(ext), rng.point_in(ext), rng.point_in(ext)];
        let reach = rng.range(0.0, 1.5) * res;
        let mut seen = Vec::new();
        let _ = w.visit_corners_near_convex(&t, reach, |p| {
            seen.push(p);
            ControlFlow::Continue(())
        });
        // Every lattice point, classified from its four cells.
        let blocked = |c: i64, r: i64| c >= 0 && r >= 0 && g.is_blocked(c as usize, r as usize);
        let near = |p: Point| {
            in_triangle(p, &t)
                || (0..3).any(|i| {
                    let (a, b) = (t[i], t[(i + 1) % 3]);
                    golden_min(|s| a.lerp(b, s).dist(p), 0.0, 1.0) <= reach
                })
        };
        for y in 0..=g.height() as i64 {
            for x in 0..=g.width() as i64 {
                // The region's boundary edges at the point (each between a blocked and a free
                // cell): the boundary turns there unless it goes straight through.
                let (left, right) = (
                    blocked(x - 1, y - 1) != blocked(x - 1, y),
                    blocked(x, y - 1) != blocked(x, y),
                );
                let (down, up) = (
                    blocked(x - 1, y - 1) != blocked(x, y - 1),
                    blocked(x - 1, y) != blocked(x, y),
                );
                let edges = [left, right, down, up];
                let straight =
                    edges == [true, true, false, false] || edges == [false, false, true, true];
                let turn = edges.iter().any(|&e| e) && !straight;
                let p = Point::new(
                    g.origin().x + x as Real * res,
                    g.origin().y + y as Real * res,
                );
                let times = seen.iter().filter(|&&s| s.dist(p) < 1e-9 * res).count();
                assert!(times <= 1, "{p:?} reported {times} times");
                if times == 1 {
                    assert!(turn, "{p:?} is no corner");
                }
                if turn && near(p) {
                    assert_eq!(times, 1, "{p:?} within {reach} of {t:?} missed");
                    found += 1;
                }
            }
        }
    }
    assert!(found > 2000, "{found}");
}

#[test]
fn steps_among_clear_raster_cells_are_free() {
    let mut rng = Rng::new(31);
    let (mut steps, mut tight_steps) = (0, 0);
    for n in 0..400 {
        let res = rng.range(0.05, 2.0);
        let g = random_grid(&mut rng, 40.0, 0.5, res);
        // Radii below and above half a square, rasters of the grid's own cells and of several.
        let radius = res * rng.range(0.0, 3.0);
        let w = world(g.clone(), radius);
        let cells = if n % 2 == 0 {
            96
        } else {
            1 + rng.range(0.0, 6.0) as usize
        };
        let r = w.build_raster(cells);
        let clear = |i: usize, j: usize| r.is_clear(i, j);
        let mut checked = 0;
        for j in 0..r.ny {
            for i in 0..r.nx {
                if !clear(i, j) {
                    continue;
                }
                let a = r.centre(i, j);
                assert!(w.bounds.contains(a), "a clear centre outside the bounds");
                let side = [(i + 1, j), (i, j + 1)];
                let mut ends: Vec<(usize, usize)> =
                    side.into_iter().filter(|&(x, y)| clear(x, y)).collect();
                if clear(i + 1, j) && clear(i, j + 1) && clear(i + 1, j + 1) {
                    ends.push((i + 1, j + 1));
                }
                if i > 0 && clear(i - 1, j) && clear(i, j + 1) && clear(i - 1, j + 1) {
                    ends.push((i - 1, j + 1));
                }
                for (x, y) in ends {
                    let b = r.centre(x, y);
                    steps += 1;
                    if r.is_tight(i, j) || r.is_tight(x, y) {
                        tight_steps += 1;
                    }
                    assert!(!w.segment_hits(a, b), "grid {n}: {a:?}-{b:?} hits");
                    // Brute force over every cell on a few steps of each raster.
                    if checked < 12 && rng.unit() < 0.05 {
                        checked += 1;
                        let d = segment_oracle(&g, a, b);
                        assert!(d >= radius - 1e-9, "grid {n}: {a:?}-{b:?} {d} < {radius}");
                    }
                }
            }
        }
    }
    // The claims do work: many steps touching tight cells are among them.
    assert!(
        steps > 20_000 && tight_steps > 10_000,
        "{steps} {tight_steps}"
    );
}

#[test]
fn a_raster_claims_no_clear_cell_near_a_blocked_one() {
    let mut rng = Rng::new(32);
    for _ in 0..200 {
        let res = rng.range(0.05, 2.0);
        let g = random_grid(&mut rng, 30.0, 0.4, res);
        let radius = res * rng.range(0.0, 3.0);
        let w = world(g.clone(), radius);
        let r = w.build_raster(1 + rng.range(0.0, 8.0) as usize);
        for j in 0..r.ny {
            for i in 0..r.nx {
                let o = r.origin + Point::new(i as Real, j as Real) * r.cell;
                let sq = Aabb::new(o, o + Point::new(r.cell, r.cell));
                // The nearest blocked cell to the square, and whether one overlaps it.
                let (mut near, mut overlap) = (Real::INFINITY, false);
                for row in 0..g.height() {
                    for c in 0..g.width() {
                        if g.is_blocked(c, row) {
                            let b = g.cell_box(c, row);
                            let dx = (b.min.x - sq.max.x).max(sq.min.x - b.max.x);
                            let dy = (b.min.y - sq.max.y).max(sq.min.y - b.max.y);
                            overlap |= dx < -1e-9 * res && dy < -1e-9 * res;
                            near = near.min(dx.max(0.0).hypot(dy.max(0.0)));
                        }
                    }
                }
                if r.is_clear(i, j) {
                    assert!(!overlap && 0.5 * r.cell + near > radius, "cell {i},{j}");
                } else if !r.is_blocked(i, j) {
                    // Claims are taken back only within a billionth of the scale of the rule.
                    let tol = 1e-8 * (r.cell + radius);
                    assert!(
                        overlap || 0.5 * r.cell + near <= radius + tol,
                        "cell {i},{j}"
                    );
                }
            }
        }
    }
}

#[test]
fn curves_near_the_corners_inside_a_wall_agree_with_brute_force() {
    // A wall three cells thick: its cells meet at corners along its sides, where only the
    // cross boxes of the cells beside a corner answer for its disk.
    let mut g = OccupancyGrid::new(12, 9, 0.5, Point::new(0.0, 0.0));
    for c in 2..10 {
        for r in 3..6 {
            g.set(c, r, true);
        }
    }
    let mut rng = Rng::new(17);
    let (mut hits, mut misses) = (0, 0);
    for k in 0..3000 {
        let radius = rng.range(0.05, 1.5);
        let w = world(g.clone(), radius);
        // A corner on the wall's top or bottom side, between two of its cells.
        let x = 0.5 * (3 + k % 7) as Real;
        let y = if k % 2 == 0 { 3.0 } else { 1.5 };
        let out = if k % 2 == 0 { 1.0 } else { -1.0 };
        let tip = Point::new(x, y + out * rng.range(0.0, 2.0 * radius));
        let q = match k % 3 {
            // Straight along the line through the corner, towards the wall.
            0 => QuadBezier::new(
                Point::new(x, y + out * (radius + 1.0)),
                Point::new(x, y + out * (radius + 0.5)),
                tip,
            ),
            // Bent, its nearest point the tip, just beside the line.
            1 => QuadBezier::new(
                Point::new(x - 1.0, y + out * (radius + 1.0)),
                tip + Point::new(rng.range(-0.01, 0.01), 0.0),
                Point::new(x + 1.0, y + out * (radius + 1.0)),
            ),
            _ => QuadBezier::new(
                Point::new(x + rng.range(-2.0, 2.0), y + out * (radius + 1.0)),
                Point::new(x + rng.range(-1.0, 1.0), y + out * rng.range(0.0, 1.0)),
                tip,
            ),
        };
        let d = curve_oracle(&g, &q);
        if (d - radius).abs() < 1e-6 {
            continue;
        }
        assert_eq!(w.curve_hits(&q), d < radius, "{q:?} r {radius} d {d}");
        if d < radius {
            hits += 1;
        } else {
            misses += 1;
        }
    }
    assert!(hits > 500 && misses > 500, "{hits} {misses}");
}
