use super::load::{check_polygon, parse_geojson, parse_wkt};
use super::*;
use crate::sampling::Rng;
use std::path::Path;

/// A random star-shaped polygon (simple by construction) around `c`, sometimes with a
/// smaller star-shaped hole.
fn star(rng: &mut Rng, c: Point, size: Real, hole: bool) -> Polygon {
    let ring = |rng: &mut Rng, r0: Real, r1: Real, n: usize, ccw: bool| -> Vec<Point> {
        let mut pts: Vec<Point> = (0..n)
            .map(|k| {
                let t = (k as Real + rng.range(0.0, 0.8)) / n as Real * std::f64::consts::TAU;
                let r = rng.range(r0, r1);
                c + Point::new(t.cos(), t.sin()) * r
            })
            .collect();
        if !ccw {
            pts.reverse();
        }
        pts
    };
    let n = 3 + (rng.range(0.0, 6.0) as usize);
    let shell = ring(rng, 0.6 * size, size, n, true);
    let holes = if hole {
        vec![ring(rng, 0.1 * size, 0.3 * size, 4, false)]
    } else {
        Vec::new()
    };
    Polygon::new(shell, holes)
}

fn world(seed: u64, radius: Real) -> PolygonWorld {
    let mut rng = Rng::new(seed);
    let polys = (0..12)
        .map(|_| {
            let c = Point::new(rng.range(2.0, 18.0), rng.range(2.0, 18.0));
            let hole = rng.range(0.0, 1.0) < 0.5;
            let size = rng.range(1.0, 3.0);
            star(&mut rng, c, size, hole)
        })
        .collect();
    let b = Aabb::new(Point::new(0.0, 0.0), Point::new(20.0, 20.0));
    PolygonWorld::new(Arc::new(PolygonMap::new(polys)), radius, b, b)
}

/// Brute force: every edge, and the parity of every ring of each polygon.
fn brute_signed(w: &PolygonWorld, p: Point) -> Real {
    let mut d = Real::INFINITY;
    let mut inside = false;
    for poly in w.map().polygons() {
        let mut odd = false;
        for ring in poly.rings() {
            for k in 0..ring.len() {
                let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
                d = d.min(dist2_point_segment(p, a, b).sqrt());
                if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x)
                {
                    odd = !odd;
                }
            }
        }
        inside |= odd;
    }
    if inside {
        -d
    } else {
        d
    }
}

#[test]
fn clearance_and_point_queries_match_brute_force() {
    for seed in 0..4 {
        let w = world(seed, 0.3);
        let mut rng = Rng::new(100 + seed);
        for _ in 0..2000 {
            let p = Point::new(rng.range(0.0, 20.0), rng.range(0.0, 20.0));
            let want = brute_signed(&w, p);
            assert!((w.signed_distance(p) - want).abs() < 1e-12, "{p:?}");
            assert_eq!(w.point_hits(p), want < w.radius(), "{p:?}");
        }
    }
}

// A segment or curve called free never has a sample nearer than the radius; one called
// blocked has a sample nearer than the radius plus the sampling step.
#[test]
fn segment_and_curve_queries_match_dense_sampling() {
    for (seed, r) in [(1, 0.0), (2, 0.25), (3, 0.7)] {
        let w = world(seed, r);
        let rr = w.radius();
        let mut rng = Rng::new(200 + seed);
        let (mut free, mut hit) = (0, 0);
        for _ in 0..600 {
            let mut pick = || Point::new(rng.range(0.0, 20.0), rng.range(0.0, 20.0));
            let (a, m, b) = (pick(), pick(), pick());
            let b = a + (b - a) * 0.3;
            let m = a + (m - a) * 0.3;
            let q = QuadBezier::new(a, m, b);
            let n = 1500;
            for (blocked, f) in [
                (
                    w.segment_hits(a, b),
                    Box::new(|t: Real| a.lerp(b, t)) as Box<dyn Fn(Real) -> Point>,
                ),
                (w.curve_hits(&q), Box::new(|t: Real| q.eval(t))),
            ] {
                let least = (0..=n)
                    .map(|i| brute_signed(&w, f(i as Real / n as Real)))
                    .fold(Real::INFINITY, Real::min);
                if blocked {
                    hit += 1;
                    assert!(least < rr + 20.0 / n as Real, "blocked but {least}");
                } else {
                    free += 1;
                    assert!(least >= rr - 1e-12, "free but {least}");
                }
            }
        }
        assert!(free > 100 && hit > 100, "{free} free, {hit} hit");
    }
}

#[test]
fn touching_polygons_leave_no_seam_and_form_one_component() {
    let sq = |x: Real| {
        Polygon::new(
            vec![
                Point::new(x, 0.0),
                Point::new(x + 1.0, 0.0),
                Point::new(x + 1.0, 1.0),
                Point::new(x, 1.0),
            ],
            Vec::new(),
        )
    };
    let b = Aabb::new(Point::new(-2.0, -2.0), Point::new(4.0, 3.0));
    let w = PolygonWorld::new(Arc::new(PolygonMap::new(vec![sq(0.0), sq(1.0)])), 0.0, b, b);
    // Along the shared edge, and across it.
    assert!(w.segment_hits(Point::new(1.0, -1.0), Point::new(1.0, 2.0)));
    assert!(!w.segment_hits(Point::new(-1.0, 1.0), Point::new(3.0, 1.0 + 1e-6)));
    assert!((w.obstacle_area() - 2.0).abs() < 1e-9);
    let ext = w.crossing_extents(Point::new(-1.0, 0.5), Point::new(3.0, 0.5), true);
    assert_eq!(ext.len(), 1);
    assert_eq!(
        w.crossing_extents(Point::new(-1.0, 0.5), Point::new(3.0, 0.5), false)
            .len(),
        2
    );
}

#[test]
fn a_hole_is_free_space() {
    let outer = vec![
        Point::new(0.0, 0.0),
        Point::new(10.0, 0.0),
        Point::new(10.0, 10.0),
        Point::new(0.0, 10.0),
    ];
    let hole = vec![
        Point::new(2.0, 2.0),
        Point::new(2.0, 8.0),
        Point::new(8.0, 8.0),
        Point::new(8.0, 2.0),
    ];
    let b = Aabb::new(Point::new(-1.0, -1.0), Point::new(11.0, 11.0));
    let map = Arc::new(PolygonMap::new(vec![Polygon::new(outer, vec![hole])]));
    let w = PolygonWorld::new(map, 0.5, b, b);
    assert!(w.point_free(Point::new(5.0, 5.0)));
    assert!(!w.point_free(Point::new(1.0, 5.0)));
    assert!(!w.point_free(Point::new(2.4, 5.0)));
    assert!(w.segment_free(Point::new(3.0, 3.0), Point::new(7.0, 7.0)));
    assert!((w.obstacle_clearance(Point::new(5.0, 5.0)) - 2.5).abs() < 1e-12);
    assert!((w.obstacle_area() - 64.0).abs() < 1e-9);
}

#[test]
fn loaders_read_polygons_with_holes() {
    let gj = r#"{"type": "FeatureCollection", "bbox": [0, 0, 20, 10], "features": [
        {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon",
         "coordinates": [[[0,0],[4,0],[4,4],[0,4],[0,0]], [[1,1],[1,2],[2,2],[2,1],[1,1]]]}},
        {"type": "Feature", "properties": null, "geometry": {"type": "MultiPolygon",
         "coordinates": [[[[5,0],[6,0],[6,1],[5,0]]], [[[7,0],[8,0],[8,1],[7,0]]]]}}]}"#;
    let f = parse_geojson(gj, Path::new("b.geojson")).unwrap();
    assert_eq!(f.polygons.len(), 3);
    assert_eq!(f.polygons[0].holes.len(), 1);
    assert_eq!(f.polygons[0].shell.len(), 4);
    assert_eq!(f.bounds, Some([0.0, 0.0, 20.0, 10.0]));
    let wkt = "MULTIPOLYGON(((0 0,4 0,4 4,0 4,0 0),(1 1,1 2,2 2,2 1,1 1)),((5 0,6 0,6 1,5 0)))";
    let f = parse_wkt(wkt, Path::new("b.wkt")).unwrap();
    assert_eq!(f.polygons.len(), 2);
    assert_eq!(f.bounds, None);
}

#[test]
fn bad_polygon_files_name_the_file_and_the_field() {
    for (text, want) in [
        ("{", "b.geojson: file: is not valid JSON"),
        (
            r#"{"type": "Point", "coordinates": [1, 2]}"#,
            "b.geojson: geometry.type: is Point: obstacles are Polygon or MultiPolygon",
        ),
        (
            r#"{"type": "Polygon", "coordinates": [[[0,0],[1,1],[0,0]]]}"#,
            "b.geojson: geometry.coordinates[0]: a ring needs at least 3 distinct points, got 2",
        ),
        (
            r#"{"type": "Polygon", "coordinates": [[[0,0],[2,2],[2,0],[0,2],[0,0]]]}"#,
            "b.geojson: geometry.coordinates[0]: the ring crosses",
        ),
        (
            r#"{"type": "Polygon", "coordinates": [[[0,0],[2,0],[2,2],[0,2]], [[3,3],[4,3],[4,4]]]}"#,
            "b.geojson: geometry.coordinates[1]: this hole is not inside",
        ),
        (
            r#"{"type": "Polygon", "coordinates": [[[0,0],[2,0],[2,"x"]]]}"#,
            "b.geojson: ",
        ),
        (
            r#"{"type": "FeatureCollection", "features": []}"#,
            "b.geojson: file: holds no Polygon",
        ),
        (
            r#"{"type": "Polygon", "bbox": [0, 0, 1], "coordinates": [[[0,0],[2,0],[2,2]]]}"#,
            "b.geojson: bbox: must be [xmin, ymin, xmax, ymax]",
        ),
    ] {
        let e = parse_geojson(text, Path::new("b.geojson"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with(want), "{e}");
        assert!(!e.contains('\n'), "{e}");
    }
    for (text, want) in [
        ("POLYGON((0 0, 1 1", "b.wkt: file: is not valid WKT"),
        ("POINT(1 2)", "b.wkt: geometry: is a POINT"),
        (
            "POLYGON((0 0,1 0,1e400 1,0 0))",
            "b.wkt: POLYGON ring 0: point 2",
        ),
    ] {
        let e = parse_wkt(text, Path::new("b.wkt")).unwrap_err().to_string();
        assert!(e.starts_with(want), "{e}");
    }
    assert_eq!(
        check_polygon(vec![vec![[0.0, 0.0], [1.0, 0.0], [Real::NAN, 1.0]]])
            .unwrap_err()
            .0,
        0
    );
}

// The exact arc query against dense sampling, and never freer than the clearance walk says.
#[test]
fn arc_queries_match_dense_sampling() {
    use crate::geometry::CircleArc;
    use crate::world::RequiredOnly;
    let w = world(7, 0.3);
    let mut rng = Rng::new(300);
    let (mut free, mut hit) = (0, 0);
    for _ in 0..1500 {
        let c = Point::new(rng.range(1.0, 19.0), rng.range(1.0, 19.0));
        let arc = CircleArc {
            center: c,
            radius: rng.range(0.2, 2.0),
            start_angle: rng.range(-4.0, 4.0),
            end_angle: rng.range(-4.0, 4.0),
        };
        let exact = w.arc_free(&arc);
        let n = 1500;
        let least = (0..=n)
            .map(|i| {
                let p = arc.eval(i as Real / n as Real);
                brute_signed(&w, p) - w.radius()
            })
            .fold(Real::INFINITY, Real::min);
        let inside = w.bounds().contains(arc.aabb().min) && w.bounds().contains(arc.aabb().max);
        if exact {
            free += 1;
            assert!(least >= -1e-12 && inside, "free but {least}");
        } else {
            hit += 1;
            assert!(
                least < 3.0 * 6.0 / n as Real || !inside,
                "blocked but {least}"
            );
        }
        assert!(!RequiredOnly(&w).arc_free(&arc) || exact);
    }
    assert!(free > 100 && hit > 100, "{free} free, {hit} hit");
}
