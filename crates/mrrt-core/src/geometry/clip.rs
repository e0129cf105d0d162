//! Clipping to an axis-aligned box: a segment (Liang–Barsky), a convex polygon
//! (Sutherland–Hodgman), and how far a ray runs inside.

use super::{Aabb, Point, Real};

/// The part of the segment `a`–`b` inside the closed box (Liang–Barsky), `None` when they do
/// not meet. The ends are `a.lerp(b, t)` for the entry and exit parameters, so a segment
/// wholly inside comes back unchanged. O(1).
pub fn clip_segment(a: Point, b: Point, bx: &Aabb) -> Option<(Point, Point)> {
    let d = b - a;
    let (mut t0, mut t1) = (0.0, 1.0);
    for (p, q) in [
        (-d.x, a.x - bx.min.x),
        (d.x, bx.max.x - a.x),
        (-d.y, a.y - bx.min.y),
        (d.y, bx.max.y - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = Real::max(t0, r);
            } else {
                t1 = Real::min(t1, r);
            }
        }
    }
    (t0 <= t1).then(|| (a.lerp(b, t0), a.lerp(b, t1)))
}

/// The convex polygon `poly` clipped to the closed box (Sutherland–Hodgman, one box side after
/// another), in the same vertex order; empty when they do not meet. O(n) for n vertices (each
/// side adds at most one vertex to a convex polygon).
pub fn clip_polygon(poly: Vec<Point>, b: &Aabb) -> Vec<Point> {
    // Each side of the box as an inward normal and offset: inside where n · p + c >= 0.
    let planes: [(Point, Real); 4] = [
        (Point::new(1.0, 0.0), -b.min.x),
        (Point::new(-1.0, 0.0), b.max.x),
        (Point::new(0.0, 1.0), -b.min.y),
        (Point::new(0.0, -1.0), b.max.y),
    ];
    let mut out = poly;
    for (n, c) in planes {
        if out.is_empty() {
            break;
        }
        let input = std::mem::take(&mut out);
        out.reserve(input.len() + 1);
        let side = |p: Point| n.dot(p) + c;
        for i in 0..input.len() {
            let cur = input[i];
            let prev = input[(i + input.len() - 1) % input.len()];
            let (sc, sp) = (side(cur), side(prev));
            if sc >= 0.0 {
                if sp < 0.0 {
                    out.push(prev.lerp(cur, sp / (sp - sc)));
                }
                out.push(cur);
            } else if sp >= 0.0 {
                out.push(prev.lerp(cur, sp / (sp - sc)));
            }
        }
    }
    out
}

/// The largest `t ≥ 0` with `p + t u` in the closed box, for `p` inside it (`∞` for `u = 0`).
/// O(1).
pub fn ray_in_box(b: &Aabb, p: Point, u: Point) -> Real {
    let mut t = Real::INFINITY;
    for (pc, uc, lo, hi) in [(p.x, u.x, b.min.x, b.max.x), (p.y, u.y, b.min.y, b.max.y)] {
        if uc > 0.0 {
            t = t.min((hi - pc) / uc);
        } else if uc < 0.0 {
            t = t.min((lo - pc) / uc);
        }
    }
    t.max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;

    fn unit_box() -> Aabb {
        Aabb::new(Point::new(0.0, 0.0), Point::new(10.0, 6.0))
    }

    fn random_point(rng: &mut Rng) -> Point {
        Point::new(rng.range(-5.0, 15.0), rng.range(-5.0, 11.0))
    }

    // Brute force: 400 points along the segment, each inside the box exactly when it lies
    // between the clipped ends (up to the spacing of the samples).
    #[test]
    fn clipped_segment_is_the_part_inside() {
        let (bx, mut rng) = (unit_box(), Rng::new(1));
        let mut met = 0;
        for _ in 0..1000 {
            let (a, b) = (random_point(&mut rng), random_point(&mut rng));
            let clip = clip_segment(a, b, &bx);
            let len = a.dist(b);
            let n = 400;
            let inside: Vec<Real> = (0..=n)
                .map(|k| k as Real / n as Real)
                .filter(|&t| bx.contains(a.lerp(b, t)))
                .collect();
            match clip {
                None => assert!(inside.is_empty(), "{a:?} {b:?} meets the box"),
                Some((p, q)) => {
                    met += 1;
                    assert!(bx.inflate(1e-9).contains(p) && bx.inflate(1e-9).contains(q));
                    let (tp, tq) = (a.dist(p) / len, a.dist(q) / len);
                    for &t in &inside {
                        assert!(t >= tp - 1e-9 && t <= tq + 1e-9, "{t} outside [{tp}, {tq}]");
                    }
                    let step = 1.0 / n as Real;
                    if let (Some(&lo), Some(&hi)) = (inside.first(), inside.last()) {
                        assert!(lo - tp <= step + 1e-9 && tq - hi <= step + 1e-9);
                    }
                }
            }
        }
        assert!(met > 300, "only {met} segments met the box");
    }

    fn convex_contains(poly: &[Point], p: Point) -> bool {
        let n = poly.len();
        n >= 3 && (0..n).all(|k| (poly[(k + 1) % n] - poly[k]).cross(p - poly[k]) >= 0.0)
    }

    // Brute force: a random point lies in the clipped polygon exactly when it lies in both the
    // polygon and the box (points within 1e-9 of a boundary are not judged).
    #[test]
    fn clipped_polygon_is_the_intersection() {
        let (bx, mut rng) = (unit_box(), Rng::new(2));
        let mut judged = 0;
        for _ in 0..300 {
            let c = random_point(&mut rng);
            let (w, h, ang) = (
                rng.range(0.5, 12.0),
                rng.range(0.5, 12.0),
                rng.range(0.0, 6.3),
            );
            let (u, v) = (
                Point::new(ang.cos(), ang.sin()),
                Point::new(-ang.sin(), ang.cos()),
            );
            // A rotated rectangle, counter-clockwise.
            let poly = vec![
                c - u * w - v * h,
                c + u * w - v * h,
                c + u * w + v * h,
                c - u * w + v * h,
            ];
            let clipped = clip_polygon(poly.clone(), &bx);
            for _ in 0..100 {
                let p = random_point(&mut rng);
                let near_edge = |q: &[Point]| {
                    (0..q.len()).any(|k| {
                        crate::geometry::Segment::new(q[k], q[(k + 1) % q.len()]).dist_to_point(p)
                            < 1e-9
                    })
                };
                if near_edge(&poly) || near_edge(&bx.corners()) {
                    continue;
                }
                judged += 1;
                let want = convex_contains(&poly, p) && bx.contains(p);
                assert_eq!(convex_contains(&clipped, p), want, "{p:?} {poly:?}");
            }
        }
        assert!(judged > 29_000);
    }

    // Brute force: march along the ray in small steps; the last step inside is the answer.
    #[test]
    fn ray_leaves_the_box_where_marching_does() {
        let (bx, mut rng) = (unit_box(), Rng::new(3));
        for _ in 0..1000 {
            let p = Point::new(rng.range(0.0, 10.0), rng.range(0.0, 6.0));
            let ang = rng.range(0.0, std::f64::consts::TAU);
            let u = Point::new(ang.cos(), ang.sin()) * rng.range(0.5, 2.0);
            let t = ray_in_box(&bx, p, u);
            let step = 1e-3;
            let marched = (0..)
                .map(|k| k as Real * step)
                .take_while(|&s| bx.contains(p + u * s))
                .last()
                .unwrap();
            assert!(
                t >= marched - 1e-9 && t < marched + step,
                "{t} vs {marched}"
            );
        }
        let centre = Point::new(5.0, 3.0);
        assert_eq!(ray_in_box(&bx, centre, Point::default()), Real::INFINITY);
    }
}
