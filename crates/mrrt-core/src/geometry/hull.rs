//! The convex hull of a point set.

use super::Point;

/// The convex hull of `pts`, counter-clockwise, without points on its edges (Andrew's
/// monotone chain); fewer than three points when they are all on one line (the distinct
/// points, sorted, when there are fewer than three). O(n log n) for n points.
pub fn convex_hull(pts: &[Point]) -> Vec<Point> {
    let mut p: Vec<Point> = pts.to_vec();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    // The lower chain left to right, then the upper one back; each drops its last point,
    // which starts the other.
    let mut hull: Vec<Point> = Vec::with_capacity(2 * p.len());
    for chain in [&p[..], &p.iter().rev().copied().collect::<Vec<_>>()[..]] {
        let start = hull.len();
        for &q in chain {
            while hull.len() >= start + 2
                && (hull[hull.len() - 1] - hull[hull.len() - 2]).cross(q - hull[hull.len() - 2])
                    <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;

    // Brute force: `p`–`q` is a hull edge, counter-clockwise, when every other point lies
    // strictly to its left (random points are in general position).
    #[test]
    fn hull_edges_are_the_pairs_with_every_point_on_one_side() {
        let mut rng = Rng::new(4);
        for case in 0..300 {
            let n = 3 + case % 40;
            let pts: Vec<Point> = (0..n)
                .map(|_| Point::new(rng.range(-10.0, 10.0), rng.range(-10.0, 10.0)))
                .collect();
            let mut want: Vec<(usize, usize)> = Vec::new();
            for i in 0..n {
                for j in 0..n {
                    let e = pts[j] - pts[i];
                    let left = (0..n)
                        .filter(|&k| k != i && k != j)
                        .all(|k| e.cross(pts[k] - pts[i]) > 0.0);
                    if i != j && left {
                        want.push((i, j));
                    }
                }
            }
            let hull = convex_hull(&pts);
            let index = |p: Point| pts.iter().position(|&q| q == p).expect("an input point");
            let mut got: Vec<(usize, usize)> = (0..hull.len())
                .map(|k| (index(hull[k]), index(hull[(k + 1) % hull.len()])))
                .collect();
            got.sort_unstable();
            want.sort_unstable();
            assert_eq!(got, want, "case {case}");
        }
    }

    #[test]
    fn points_on_one_line_have_no_hull() {
        let line: Vec<Point> = (0..5)
            .map(|k| Point::new(k as f64, 2.0 * k as f64))
            .collect();
        assert_eq!(convex_hull(&line).len(), 2);
        let same = [Point::new(1.0, 1.0); 4];
        assert_eq!(convex_hull(&same), vec![Point::new(1.0, 1.0)]);
    }
}
