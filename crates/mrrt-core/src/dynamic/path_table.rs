//! A smoothed path sampled densely by arc length, for driving it and for placing the node on
//! it in time: positions, headings and signed curvatures, and a bound on how far the sampled
//! polyline is from the exact pieces.

use crate::geometry::{Point, Real};
use crate::path::Piece;

/// A path sampled at most `spacing` apart along each curved piece (lines are one segment).
#[derive(Clone, Debug, PartialEq)]
pub struct PathTable {
    /// The pieces sampled.
    pub pieces: Vec<Piece>,
    /// Arc length along the sampled polyline at each sample, metres (0 first).
    pub s: Vec<Real>,
    /// The samples.
    pub p: Vec<Point>,
    /// Heading of the exact path at each sample, radians.
    pub heading: Vec<Real>,
    /// Signed curvature of the exact path at each sample (positive turning left), 1/m. A
    /// joint appears twice (end of one piece, start of the next).
    pub curvature: Vec<Real>,
    /// An upper bound on the distance from any point of the sampled polyline to the exact path,
    /// metres (the chord error of the curved pieces).
    pub slack: Real,
}

/// The closest point of a table to a query point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projection {
    /// Segment index (from sample `index` to `index + 1`).
    pub index: usize,
    /// Arc length of the closest point, metres.
    pub s: Real,
    /// The closest point.
    pub point: Point,
    /// Path heading there, radians.
    pub heading: Real,
    /// Signed cross-track error: positive when the query is left of the path, metres.
    pub cross_track: Real,
}

fn angle(v: Point) -> Real {
    v.y.atan2(v.x)
}

impl PathTable {
    /// Sample `pieces` (end to end, at least one) at most `spacing` metres apart on curves.
    /// O(total length / spacing).
    pub fn new(pieces: &[Piece], spacing: Real) -> PathTable {
        let mut t = PathTable {
            pieces: pieces.to_vec(),
            s: Vec::new(),
            p: Vec::new(),
            heading: Vec::new(),
            curvature: Vec::new(),
            slack: 0.0,
        };
        for piece in pieces {
            let len = piece.length();
            let n = match piece {
                Piece::Line { .. } => 1,
                _ => ((len / spacing).ceil() as usize).clamp(1, 100_000),
            };
            let h = 1.0 / n as Real;
            // Each piece keeps its own first sample (a zero-length segment at each joint), so that
            // interpolation along a segment only ever mixes values of one piece.
            for i in 0..=n {
                let u = i as Real * h;
                let q = piece.eval(u);
                let (hd, c) = Self::tangent(piece, u);
                let s =
                    t.p.last()
                        .map_or(0.0, |&last| t.s[t.s.len() - 1] + last.dist(q));
                t.p.push(q);
                t.s.push(s);
                t.heading.push(hd);
                t.curvature.push(c);
            }
            let chord = match piece {
                Piece::Line { .. } => 0.0,
                // |B''| = 2 |p0 - 2 p1 + p2| is constant; a chord over parameter step h is within
                // |B''| h² / 8 of the curve.
                Piece::QuadBezier(q) => q.second_derivative().norm() * h * h / 8.0,
                Piece::Arc {
                    radius,
                    start_angle,
                    end_angle,
                    ..
                } => radius * (1.0 - ((end_angle - start_angle).abs() * h / 2.0).cos()),
            };
            t.slack = t.slack.max(chord);
        }
        t
    }

    fn tangent(piece: &Piece, u: Real) -> (Real, Real) {
        match piece {
            Piece::Line { a, b } => (angle(*b - *a), 0.0),
            Piece::QuadBezier(q) => {
                let d = q.derivative(u);
                let d = if d.norm() > 0.0 { d } else { q.p2 - q.p0 };
                (angle(d), q.curvature(u))
            }
            Piece::Arc {
                radius,
                start_angle,
                end_angle,
                ..
            } => {
                let th = start_angle + u * (end_angle - start_angle);
                let sign = (end_angle - start_angle).signum();
                (th + sign * std::f64::consts::FRAC_PI_2, sign / radius)
            }
        }
    }

    /// Length of the sampled polyline, metres.
    pub fn length(&self) -> Real {
        *self.s.last().unwrap_or(&0.0)
    }

    /// The segment holding arc length `s` (clamped to the path).
    pub fn segment_at(&self, s: Real) -> usize {
        if self.p.len() < 2 {
            return 0;
        }
        self.s
            .partition_point(|&x| x <= s)
            .saturating_sub(1)
            .min(self.p.len() - 2)
    }

    /// The point of the sampled polyline at arc length `s` (clamped to the path): driven at
    /// speed v, it moves at exactly v.
    pub fn at(&self, s: Real) -> Point {
        if self.p.len() < 2 {
            return self.p.first().copied().unwrap_or_default();
        }
        let k = self.segment_at(s);
        let len = self.s[k + 1] - self.s[k];
        let f = if len > 0.0 {
            ((s - self.s[k]) / len).clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.p[k].lerp(self.p[k + 1], f)
    }

    /// Signed curvature at arc length `s`, interpolated between samples (clamped).
    pub fn curvature_at(&self, s: Real) -> Real {
        if self.p.len() < 2 {
            return 0.0;
        }
        let k = self.segment_at(s);
        let len = self.s[k + 1] - self.s[k];
        let f = if len > 0.0 {
            ((s - self.s[k]) / len).clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.curvature[k] * (1.0 - f) + self.curvature[k + 1] * f
    }

    /// The closest point to `q` among the segments whose arc lengths meet `[s_lo, s_hi]`.
    pub fn project(&self, q: Point, s_lo: Real, s_hi: Real) -> Projection {
        let n = self.p.len();
        if n < 2 {
            let p = self.p.first().copied().unwrap_or_default();
            return Projection {
                index: 0,
                s: 0.0,
                point: p,
                heading: self.heading.first().copied().unwrap_or(0.0),
                cross_track: 0.0,
            };
        }
        let (k0, k1) = (self.segment_at(s_lo), self.segment_at(s_hi));
        let mut best: Option<(Real, Projection)> = None;
        for k in k0..=k1 {
            let (a, b) = (self.p[k], self.p[k + 1]);
            let ab = b - a;
            let l2 = ab.norm2();
            let f = if l2 > 0.0 {
                ((q - a).dot(ab) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let c = a + ab * f;
            let d2 = q.dist2(c);
            if best.as_ref().is_none_or(|(bd, _)| d2 < *bd) {
                // Interpolate the heading the short way round.
                let (h0, h1) = (self.heading[k], self.heading[k + 1]);
                let dh = (h1 - h0 + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                    - std::f64::consts::PI;
                let heading = h0 + f * dh;
                let tangent = Point::new(heading.cos(), heading.sin());
                best = Some((
                    d2,
                    Projection {
                        index: k,
                        s: self.s[k] + f * (self.s[k + 1] - self.s[k]),
                        point: c,
                        heading,
                        cross_track: tangent.cross(q - c),
                    },
                ));
            }
        }
        best.expect("at least one segment").1
    }
}
