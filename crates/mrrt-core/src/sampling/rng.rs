use crate::geometry::{Aabb, Point, Real};

/// xoshiro256** seeded through SplitMix64: small, fast, and the same stream on every platform
/// and every version of this crate (a seed is a promise of the same result, bit for bit).
#[derive(Clone, Debug)]
pub struct Rng {
    s: [u64; 4],
}

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        let mut z = seed;
        let mut next = || {
            z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut x = z;
            x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            x ^ (x >> 31)
        };
        Self {
            s: [next(), next(), next(), next()],
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let r = self.s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = self.s[1] << 17;
        self.s[2] ^= self.s[0];
        self.s[3] ^= self.s[1];
        self.s[1] ^= self.s[2];
        self.s[0] ^= self.s[3];
        self.s[2] ^= t;
        self.s[3] = self.s[3].rotate_left(45);
        r
    }

    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> Real {
        (self.next_u64() >> 11) as Real * (1.0 / (1u64 << 53) as Real)
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: Real, hi: Real) -> Real {
        lo + (hi - lo) * self.unit()
    }

    /// A uniform point of the box `b` (x drawn first, then y).
    pub fn point_in(&mut self, b: Aabb) -> Point {
        let x = self.range(b.min.x, b.max.x);
        Point::new(x, self.range(b.min.y, b.max.y))
    }

    /// `n` random disks for tests: centres uniform in `area`, radii uniform in `radii`
    /// (drawn x, y, radius, disk after disk).
    #[cfg(test)]
    pub(crate) fn disks(
        &mut self,
        n: usize,
        area: crate::geometry::Aabb,
        radii: (Real, Real),
    ) -> Vec<crate::geometry::Disk> {
        (0..n)
            .map(|_| {
                let center = self.point_in(area);
                crate::geometry::Disk::new(center, self.range(radii.0, radii.1))
            })
            .collect()
    }

    /// A random free polyline of `n` points in `checker` for tests: a uniform start in the
    /// bounds, then steps of uniform direction and length 1–16 m, each kept when free (`None`
    /// when the start is not free, or after 200 steps).
    #[cfg(test)]
    pub(crate) fn walk<C: crate::world::CollisionChecker + ?Sized>(
        &mut self,
        checker: &C,
        n: usize,
    ) -> Option<Vec<crate::geometry::Point>> {
        use crate::geometry::Point;
        let b = checker.bounds();
        let mut p = vec![Point::new(
            b.min.x + self.unit() * b.width(),
            b.min.y + self.unit() * b.height(),
        )];
        if !checker.point_free(p[0]) {
            return None;
        }
        for _ in 0..200 {
            if p.len() == n {
                return Some(p);
            }
            let a = self.unit() * std::f64::consts::TAU;
            let l = 1.0 + self.unit() * 15.0;
            let q = *p.last().unwrap() + Point::new(a.cos(), a.sin()) * l;
            if checker.segment_free(*p.last().unwrap(), q) {
                p.push(q);
            }
        }
        None
    }

    /// A random simple polygon of `k` vertices for tests: star-shaped around `center` (the
    /// vertices at sorted random angles, at random distances in `reach`).
    #[cfg(test)]
    pub(crate) fn star_polygon(
        &mut self,
        k: usize,
        center: crate::geometry::Point,
        reach: (Real, Real),
    ) -> Vec<crate::geometry::Point> {
        let mut angles: Vec<Real> = (0..k)
            .map(|_| self.range(0.0, std::f64::consts::TAU))
            .collect();
        angles.sort_by(|a, b| a.total_cmp(b));
        angles
            .iter()
            .map(|&t| {
                center
                    + crate::geometry::Point::new(t.cos(), t.sin()) * self.range(reach.0, reach.1)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_stream_and_uniform() {
        let mut a = Rng::new(7);
        let mut b = Rng::new(7);
        let mut sum = 0.0;
        for _ in 0..100_000 {
            let x = a.unit();
            assert_eq!(x.to_bits(), b.unit().to_bits());
            assert!((0.0..1.0).contains(&x));
            sum += x;
        }
        assert!((sum / 100_000.0 - 0.5).abs() < 0.01);
        assert_ne!(Rng::new(1).next_u64(), Rng::new(2).next_u64());
    }

    #[test]
    fn a_point_in_a_box_is_x_then_y_and_inside() {
        let b = Aabb::new(Point::new(-3.0, 10.0), Point::new(5.0, 12.0));
        let (mut a, mut r) = (Rng::new(11), Rng::new(11));
        for _ in 0..1000 {
            let p = a.point_in(b);
            let x = r.range(b.min.x, b.max.x);
            assert_eq!(p, Point::new(x, r.range(b.min.y, b.max.y)));
            assert!(b.contains(p));
        }
    }
}
