use super::{Aabb, Point, Real};

/// A quadratic Bézier piece `B(t) = (1-t)² p0 + 2t(1-t) p1 + t² p2`, `t ∈ [0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuadBezier {
    /// Start point.
    pub p0: Point,
    /// Control point.
    pub p1: Point,
    /// End point.
    pub p2: Point,
}

/// 16-point Gauss–Legendre nodes and weights on [-1, 1] (positive half).
const GL16: [(Real, Real); 8] = [
    (0.095_012_509_837_637_44, 0.189_450_610_455_068_5),
    (0.281_603_550_779_258_9, 0.182_603_415_044_923_6),
    (0.458_016_777_657_227_4, 0.169_156_519_395_002_5),
    (0.617_876_244_402_643_7, 0.149_595_988_816_576_7),
    (0.755_404_408_355_003, 0.124_628_971_255_533_9),
    (0.865_631_202_387_831_8, 0.095_158_511_682_492_78),
    (0.944_575_023_073_232_6, 0.062_253_523_938_647_89),
    (0.989_400_934_991_649_9, 0.027_152_459_411_754_09),
];

impl QuadBezier {
    /// A piece from its three control points.
    pub const fn new(p0: Point, p1: Point, p2: Point) -> Self {
        Self { p0, p1, p2 }
    }

    /// `B'(0) = 2 (p1 - p0)`.
    fn d0(&self) -> Point {
        (self.p1 - self.p0) * 2.0
    }
    /// `B'' = 2 (p0 - 2 p1 + p2)`, constant along the piece.
    pub fn second_derivative(&self) -> Point {
        (self.p0 - self.p1 * 2.0 + self.p2) * 2.0
    }
    /// The point at parameter `t`.
    pub fn eval(&self, t: Real) -> Point {
        let s = 1.0 - t;
        self.p0 * (s * s) + self.p1 * (2.0 * s * t) + self.p2 * (t * t)
    }
    /// The first derivative at `t`.
    pub fn derivative(&self, t: Real) -> Point {
        self.d0() + self.second_derivative() * t
    }
    /// Signed curvature at `t` (positive for a left turn); 0 where the speed vanishes.
    pub fn curvature(&self, t: Real) -> Real {
        let d1 = self.derivative(t);
        let s = d1.norm();
        if s == 0.0 {
            return 0.0;
        }
        d1.cross(self.second_derivative()) / (s * s * s)
    }

    /// The largest unsigned curvature on `[0, 1]`, exactly.
    ///
    /// A quadratic Bézier is an arc of a parabola, whose curvature peaks at its vertex
    /// (where `B'(t)·B'' = 0`) and decreases away from it, so the maximum on `[0, 1]` is at the
    /// vertex when it lies inside, otherwise at the nearer end.
    pub fn max_curvature(&self) -> Real {
        let dd = self.second_derivative();
        let d0 = self.d0();
        let b2 = dd.norm2();
        let t_star = if b2 > 0.0 { -(d0.dot(dd)) / b2 } else { 0.0 };
        let t = t_star.clamp(0.0, 1.0);
        self.curvature(t).abs()
    }

    /// Exact arc length.
    ///
    /// `|B'(t)| = sqrt(a t² + b t + c)`, integrated in closed form through `asinh`; nearly
    /// straight pieces, where that form loses digits to cancellation, use 16-point
    /// Gauss–Legendre on an integrand that is then a polynomial to within rounding.
    pub fn length(&self) -> Real {
        let d0 = self.d0();
        let dd = self.second_derivative();
        let a = dd.norm2();
        let b = 2.0 * d0.dot(dd);
        let c = d0.norm2();
        if a <= 1e-8 * c || a == 0.0 {
            return self.length_gauss(0.0, 1.0);
        }
        // |B'|² = a ((t + h)² + k²)
        let h = b / (2.0 * a);
        let k2 = (c / a - h * h).max(0.0);
        let k = k2.sqrt();
        let g = |u: Real| -> Real {
            let r = (u * u + k2).sqrt();
            if k <= 1e-300 {
                0.5 * u * u.abs()
            } else {
                0.5 * (u * r + k2 * (u / k).asinh())
            }
        };
        a.sqrt() * (g(1.0 + h) - g(h))
    }

    /// Arc length of `t ∈ [t0, t1]` by 16-point Gauss–Legendre quadrature.
    pub fn length_gauss(&self, t0: Real, t1: Real) -> Real {
        let m = 0.5 * (t0 + t1);
        let r = 0.5 * (t1 - t0);
        let mut s = 0.0;
        for &(x, w) in GL16.iter() {
            s += w * (self.derivative(m - r * x).norm() + self.derivative(m + r * x).norm());
        }
        s * r
    }

    /// Tight bounding box (extremes of each coordinate).
    pub fn aabb(&self) -> Aabb {
        let mut b = Aabb::new(self.p0, self.p0).include(self.p2);
        let d0 = self.d0();
        let dd = self.second_derivative();
        for (num, den) in [(d0.x, dd.x), (d0.y, dd.y)] {
            if den != 0.0 {
                let t = -num / den;
                if t > 0.0 && t < 1.0 {
                    b = b.include(self.eval(t));
                }
            }
        }
        b
    }

    /// Parameter of the point of the piece closest to `q`, and the squared distance.
    ///
    /// The squared distance `g(t) = |B(t) - q|²` is a quartic; its minima on `[0, 1]` are at
    /// the ends or at roots of the cubic `g'`. The roots of `g''` (a quadratic) split `[0, 1]`
    /// into pieces where `g'` is monotone, and each sign change is bisected to full precision,
    /// so no root is missed and none is approximate beyond rounding.
    pub fn closest_param(&self, q: Point) -> (Real, Real) {
        let a = self.d0();
        let bb = self.second_derivative();
        let w = self.p0 - q;
        // g'(t)/2 = k3 t³ + k2 t² + k1 t + k0
        let k3 = 0.5 * bb.dot(bb);
        let k2 = 1.5 * a.dot(bb);
        let k1 = a.dot(a) + w.dot(bb);
        let k0 = w.dot(a);
        let gp = |t: Real| ((k3 * t + k2) * t + k1) * t + k0;
        let mut cuts: [Real; 4] = [0.0, 1.0, 1.0, 1.0];
        let mut n = 1;
        for r in quadratic_roots(3.0 * k3, 2.0 * k2, k1)
            .into_iter()
            .flatten()
        {
            if r > 0.0 && r < 1.0 {
                cuts[n] = r;
                n += 1;
            }
        }
        cuts[n] = 1.0;
        n += 1;
        cuts[..n].sort_by(|x, y| x.total_cmp(y));
        let mut best_t = 0.0;
        let mut best_d = self.p0.dist2(q);
        let d_end = self.p2.dist2(q);
        if d_end < best_d {
            best_t = 1.0;
            best_d = d_end;
        }
        for win in cuts[..n].windows(2) {
            let (mut lo, mut hi) = (win[0], win[1]);
            let (glo, ghi) = (gp(lo), gp(hi));
            // A minimum of g is where g' goes from negative to positive.
            if !(glo < 0.0 && ghi > 0.0) {
                continue;
            }
            for _ in 0..64 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if gp(mid) < 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let t = 0.5 * (lo + hi);
            let d = self.eval(t).dist2(q);
            if d < best_d {
                best_d = d;
                best_t = t;
            }
        }
        (best_t, best_d)
    }

    /// Exact distance from `q` to the piece.
    pub fn dist_to_point(&self, q: Point) -> Real {
        self.closest_param(q).1.sqrt()
    }
}

/// Real roots of `a x² + b x + c` (numerically stable form); a linear equation when `a = 0`.
fn quadratic_roots(a: Real, b: Real, c: Real) -> [Option<Real>; 2] {
    if a == 0.0 {
        return [(b != 0.0).then(|| -c / b), None];
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return [None, None];
    }
    let s = disc.sqrt();
    let q = -0.5 * (b + b.signum() * s);
    if q == 0.0 {
        return [Some(0.0), None];
    }
    [Some(q / a), Some(c / q)]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn simpson_length(q: &QuadBezier, n: usize) -> Real {
        let h = 1.0 / n as Real;
        let mut s = q.derivative(0.0).norm() + q.derivative(1.0).norm();
        for i in 1..n {
            let w = if i % 2 == 1 { 4.0 } else { 2.0 };
            s += w * q.derivative(i as Real * h).norm();
        }
        s * h / 3.0
    }

    #[test]
    fn length_matches_numerical_integration() {
        let cases = [
            QuadBezier::new(
                Point::new(0.0, 0.0),
                Point::new(1.0, 2.0),
                Point::new(3.0, 0.0),
            ),
            QuadBezier::new(
                Point::new(0.0, 0.0),
                Point::new(1.0, 0.0),
                Point::new(1.0, 1.0),
            ),
            QuadBezier::new(
                Point::new(0.0, 0.0),
                Point::new(5.0, 0.001),
                Point::new(10.0, 0.0),
            ),
            QuadBezier::new(
                Point::new(-2.0, 1.0),
                Point::new(4.0, -3.0),
                Point::new(0.5, 7.0),
            ),
            // A nearly folded piece: the control point far beyond the chord.
            QuadBezier::new(
                Point::new(0.0, 0.0),
                Point::new(10.0, 0.1),
                Point::new(0.0, 0.2),
            ),
        ];
        for q in cases {
            let exact = q.length();
            let num = simpson_length(&q, 200_000);
            assert!(
                (exact - num).abs() < 1e-7 * num.max(1.0),
                "{q:?}: {exact} vs {num}"
            );
        }
    }

    #[test]
    fn straight_and_collinear_lengths() {
        let q = QuadBezier::new(
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(2.0, 0.0),
        );
        assert!((q.length() - 2.0).abs() < 1e-12);
        // Collinear with a reversal: goes out to x = 2.5 and back to 1 (length 2.5 + 1.5 = 4).
        let q = QuadBezier::new(
            Point::new(0.0, 0.0),
            Point::new(5.0, 0.0),
            Point::new(1.0, 0.0),
        );
        let num = simpson_length(&q, 400_000);
        assert!((q.length() - num).abs() < 1e-6, "{} vs {num}", q.length());
        let far = q.eval(5.0 / 9.0).x;
        assert!((far - 25.0 / 9.0).abs() < 1e-12);
        assert!((q.length() - (far + (far - 1.0))).abs() < 1e-9);
    }

    #[test]
    fn corner_curvature_peak_formula() {
        // Corner at the origin, legs of length d along directions with interior angle alpha.
        for &alpha in &[0.3, 1.0, std::f64::consts::FRAC_PI_2, 2.0, 2.9] {
            for &d in &[0.1, 1.0, 7.5] {
                let u_in = Point::new(1.0, 0.0);
                let u_out = Point::new(alpha.cos(), alpha.sin());
                let q = QuadBezier::new(u_in * d, Point::new(0.0, 0.0), u_out * d);
                let half = alpha / 2.0;
                let formula = half.cos() / (d * half.sin().powi(2));
                assert!((q.curvature(0.5).abs() - formula).abs() < 1e-9 * formula);
                assert!((q.max_curvature() - formula).abs() < 1e-9 * formula);
                // Dense sampling never exceeds the peak.
                for i in 0..=1000 {
                    let k = q.curvature(i as Real / 1000.0).abs();
                    assert!(k <= formula * (1.0 + 1e-9));
                }
            }
        }
    }

    #[test]
    fn closest_param_matches_dense_search() {
        let q = QuadBezier::new(
            Point::new(0.0, 0.0),
            Point::new(2.0, 4.0),
            Point::new(4.0, 0.0),
        );
        let mut state = 12345u64;
        for _ in 0..2000 {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let x = (state >> 11) as Real / (1u64 << 53) as Real * 8.0 - 2.0;
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let y = (state >> 11) as Real / (1u64 << 53) as Real * 8.0 - 2.0;
            let p = Point::new(x, y);
            let exact = q.dist_to_point(p);
            let dense = (0..=20_000)
                .map(|i| q.eval(i as Real / 20_000.0).dist(p))
                .fold(Real::INFINITY, Real::min);
            assert!(exact <= dense + 1e-12, "{p:?}: {exact} > {dense}");
            assert!(dense - exact < 1e-6, "{p:?}: {exact} vs {dense}");
        }
    }

    #[test]
    fn aabb_holds_the_curve() {
        let q = QuadBezier::new(
            Point::new(0.0, 0.0),
            Point::new(3.0, 5.0),
            Point::new(-1.0, 1.0),
        );
        let b = q.aabb();
        for i in 0..=1000 {
            let p = q.eval(i as Real / 1000.0);
            assert!(b.inflate(1e-12).contains(p));
        }
        assert!(b.max.y < 5.0 && b.max.y > 2.0);
    }
}
