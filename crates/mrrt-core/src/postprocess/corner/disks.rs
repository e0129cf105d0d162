//! The disk world's exact corner queries.

use super::cut::disk_cut_limit;
use super::detour::detour_around;
use super::relax::{flip_chain, relax_corner, Indexed};
use super::{chamfer_by_bisection, CornerQueries, CornerScope};
use crate::geometry::{Aabb, Point, Real};
use crate::world::{CollisionChecker, DiskWorld};
use std::ops::ControlFlow;

fn indexed(w: &DiskWorld) -> Indexed<'_> {
    Indexed {
        disks: w.disks(),
        grid: w.grid(),
    }
}

impl CornerQueries for DiskWorld {
    /// Exact: a point `x = v + λ (a − v) + μ (b − v)` (λ, μ ≥ 0) is first swept at
    /// `s = λ + μ`, a linear function of `x`, so each disk is first touched at the minimum of a
    /// linear function over the disk cut by the wedge: at the disk's extreme point against the
    /// gradient when that lies in the wedge, otherwise where a wedge ray enters the disk.
    fn chamfer_limit(&self, v: Point, a: Point, b: Point) -> Real {
        let (ea, eb) = (a - v, b - v);
        let det = ea.cross(eb);
        if det.abs() <= 1e-12 * ea.norm() * eb.norm() || self.segment_free(a, b) {
            return 1.0; // a straight corner, or the whole cut is free
        }
        // σ(x) = g · (x − v) with g = M⁻ᵀ (1, 1), M = [ea eb].
        let g = Point::new(eb.y - ea.y, ea.x - eb.x) / det;
        let gn = g.norm();
        let ray_entry = |e: Point, c: Point, r: Real| -> Option<Real> {
            // |v + t e − c|² = r², smallest root with the chord reaching t ≥ 0
            let w = v - c;
            let (qa, qb, qc) = (e.norm2(), 2.0 * w.dot(e), w.norm2() - r * r);
            let disc = qb * qb - 4.0 * qa * qc;
            if disc < 0.0 {
                return None;
            }
            let sq = disc.sqrt();
            let (t1, t2) = ((-qb - sq) / (2.0 * qa), (-qb + sq) / (2.0 * qa));
            (t2 >= 0.0).then_some(t1.max(0.0))
        };
        let tri = Aabb::new(v, v).include(a).include(b);
        let mut best: Real = 1.0;
        let _ = self.grid().visit_box(&tri, |id| {
            let d = &self.disks()[id as usize];
            let x = d.center - g * (d.radius / gn);
            let rel = x - v;
            let lam = rel.cross(eb) / det;
            let mu = ea.cross(rel) / det;
            let s = if lam >= 0.0 && mu >= 0.0 {
                lam + mu
            } else {
                let ra = ray_entry(ea, d.center, d.radius).unwrap_or(Real::INFINITY);
                let rb = ray_entry(eb, d.center, d.radius).unwrap_or(Real::INFINITY);
                ra.min(rb)
            };
            best = best.min(s);
            ControlFlow::Continue(())
        });
        let s = (best * (1.0 - 1e-6)).clamp(0.0, 1.0);
        if self.segment_free(v.lerp(a, s), v.lerp(b, s)) {
            s
        } else {
            // Rounding at a tangency (or a chamfer leaving the bounds): the general method.
            chamfer_by_bisection(self, v, a, b, s)
        }
    }

    /// Exact (to a millionth, backed off for rounding at tangencies): the first cut at which the
    /// growing corner region meets a disk, from the disks near the corner's triangle (the
    /// argument is in the `cut` module).
    fn corner_cut_limit(&self, apex: Point, u_in: Point, u_out: Point, max_cut: Real) -> Real {
        disk_cut_limit(&self.bounds(), &indexed(self), apex, u_in, u_out, max_cut)
    }

    fn relax_corner(&self, a: Point, v: Point, b: Point) -> Option<Point> {
        let x = relax_corner(&indexed(self), a, v, b)?;
        (self.segment_free(a, x) && self.segment_free(x, b)).then_some(x)
    }

    fn relaxes_corners(&self) -> bool {
        true
    }

    fn flip_chain(&self, a: Point, vs: &[Point], b: Point) -> Option<Point> {
        let x = flip_chain(&indexed(self), a, vs, b)?;
        (self.segment_free(a, x) && self.segment_free(x, b)).then_some(x)
    }

    /// Around the cluster of overlapping disks that `p`–`q` meets first: the ray from `p` and
    /// the ray from `q` tangent to the cluster's outermost disks on that side, where they meet.
    fn detours(&self, p: Point, q: Point) -> Option<[Option<Point>; 2]> {
        let group = self.first_cluster_on_segment(p, q)?;
        let around = |left| detour_around(self.disks(), group, &self.bounds(), p, q, left);
        Some([around(true), around(false)])
    }

    fn corner_scope(&self, pts: &[Point]) -> Option<CornerScope<'_>> {
        CornerScope::new(self.disks(), self.grid(), self.bounds(), pts)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;
    use crate::world::RequiredOnly;

    #[test]
    fn exact_chamfer_limit_matches_bisection() {
        let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(100.0, 100.0));
        let w = DiskWorld::new(bounds, Rng::new(21).disks(300, bounds, (0.2, 4.2)), 0.0);
        let mut r = Rng::new(5);
        let mut tested = 0;
        while tested < 1000 {
            let v = Point::new(r.unit() * 100.0, r.unit() * 100.0);
            let a = v + Point::new(r.unit() - 0.5, r.unit() - 0.5) * 20.0;
            let b = v + Point::new(r.unit() - 0.5, r.unit() - 0.5) * 20.0;
            if !(w.segment_free(v, a) && w.segment_free(v, b)) {
                continue;
            }
            tested += 1;
            let exact = w.chamfer_limit(v, a, b);
            let bisect = RequiredOnly(&w).chamfer_limit(v, a, b);
            assert!(w.segment_free(v.lerp(a, exact), v.lerp(b, exact)));
            // Bisection assumes monotonicity and may jump past a disk lying wholly inside the
            // triangle; the exact answer stops at the first touch.
            let inside = |c: Point| {
                let (p, q, o) = (
                    (a - v).cross(c - v),
                    (b - a).cross(c - a),
                    (v - b).cross(c - b),
                );
                (p >= 0.0 && q >= 0.0 && o >= 0.0) || (p <= 0.0 && q <= 0.0 && o <= 0.0)
            };
            let enclosed = w.disks().iter().any(|d| inside(d.center));
            assert!(exact <= bisect + 1e-5, "{exact} vs {bisect}");
            assert!(
                enclosed || (exact - bisect).abs() < 1e-5,
                "{exact} vs {bisect} at {v:?} {a:?} {b:?}"
            );
        }
    }
}
