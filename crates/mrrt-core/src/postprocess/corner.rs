//! The corner queries of tightening and smoothing: how far a corner can be cut, and where a
//! corner can move. [`CornerQueries`] has a generic answer to each, built on the
//! [`CollisionChecker`] queries alone, so a new world is correct (sound) at once with an empty
//! impl; [`DiskWorld`](crate::DiskWorld) answers exactly and fast. Layers forward them by
//! [`CornerLayer`], as they forward the world's queries by [`Layer`].

mod cut;
mod detour;
mod disks;
mod map;
mod relax;
mod scope;

pub use scope::{CornerScope, Scoped};

use crate::geometry::{bisect, Point, Real};
use crate::world::{CollisionChecker, Counting, Layer, RequiredOnly};

/// What tightening and smoothing ask of a world about corners, beyond [`CollisionChecker`].
///
/// Every method has a generic default that is sound for any checker (it never reports a
/// region free that is not): a new world writes `impl CornerQueries for MyWorld {}` and gets
/// corner cutting; a world that answers [`relax_corner`](Self::relax_corner) and
/// [`flip_chain`](Self::flip_chain) exactly says so in
/// [`relaxes_corners`](Self::relaxes_corners), and tightening then relaxes corners toward
/// tangency instead.
///
/// ```
/// use mrrt_core::postprocess::{tighten, CornerQueries};
/// use mrrt_core::{Aabb, CollisionChecker, Point, QuadBezier, Real, Segment};
///
/// /// A new kind of world: one round obstacle of radius 2 at the origin.
/// struct Pillar;
/// impl CollisionChecker for Pillar {
///     fn bounds(&self) -> Aabb {
///         Aabb::new(Point::new(-10.0, -10.0), Point::new(10.0, 10.0))
///     }
///     fn point_free(&self, p: Point) -> bool {
///         self.clearance(p) >= 0.0
///     }
///     fn segment_free(&self, a: Point, b: Point) -> bool {
///         self.point_free(a) && self.point_free(b)
///             && Segment::new(a, b).dist_to_point(Point::default()) >= 2.0
///     }
///     fn bezier_free(&self, q: &QuadBezier) -> bool {
///         let bx = q.aabb();
///         self.bounds().contains(bx.min) && self.bounds().contains(bx.max)
///             && q.dist_to_point(Point::default()) >= 2.0
///     }
///     fn clearance(&self, p: Point) -> Real {
///         let b = self.bounds();
///         let wall = (p.x - b.min.x).min(b.max.x - p.x).min(p.y - b.min.y).min(b.max.y - p.y);
///         wall.min(p.norm() - 2.0)
///     }
/// }
/// impl CornerQueries for Pillar {}
///
/// let path = [
///     Point::new(-8.0, 0.0),
///     Point::new(-3.0, 6.0),
///     Point::new(3.0, 6.0),
///     Point::new(8.0, 0.0),
/// ];
/// let (tight, changed) = tighten(&Pillar, &path);
/// assert!(changed && tight.windows(2).all(|s| Pillar.segment_free(s[0], s[1])));
/// ```
pub trait CornerQueries: CollisionChecker {
    /// The largest `s` in `[0, 1]` for which the chamfer `v + s (a − v)` – `v + s (b − v)` is
    /// free, given free legs `v`–`a` and `v`–`b`. The triangle the chamfer sweeps grows with
    /// `s`, so freedom is monotone in `s`; this default bisects to 2⁻³⁰ with segment queries,
    /// and implementations may answer exactly. The result is backed off by a millionth of
    /// itself so that sub-segments of the chamfer stay free under rounding.
    fn chamfer_limit(&self, v: Point, a: Point, b: Point) -> Real {
        if self.segment_free(v.lerp(a, 1.0), v.lerp(b, 1.0)) {
            return 1.0;
        }
        chamfer_by_bisection(self, v, a, b, 1.0)
    }

    /// The largest cut `d` in `[0, max_cut]` for which the corner region at `apex` is free:
    /// the closed region bounded by the legs `apex`–`apex + d·u_in`, `apex`–`apex + d·u_out`
    /// and the corner curve `QuadBezier(apex + u_in·d, apex, apex + u_out·d)` (unit `u_in`,
    /// `u_out`, not parallel; 0 otherwise). The region is the union of the corner curves of all
    /// smaller cuts, so freedom is monotone in `d`, and every smaller cut's curve is free too.
    /// This default is sound for any checker and conservative (exact legs and curve, the region
    /// between them covered by clearance disks); implementations may answer exactly.
    fn corner_cut_limit(&self, apex: Point, u_in: Point, u_out: Point, max_cut: Real) -> Real {
        cut::generic_cut_limit(self, apex, u_in, u_out, max_cut)
    }

    /// A better corner between `a` and `b` for the free legs `a`–`v`–`b`: a point `v'` in the
    /// triangle `a v b`, with free legs `a`–`v'`–`b`, shorter, and leaving every obstacle on
    /// the side it was (the region between the two corners is free), as close to `a`–`b` as the
    /// obstacles allow (the legs tangent to them). `None` when there is none to offer; this
    /// default offers none, and implementations may answer exactly.
    fn relax_corner(&self, a: Point, v: Point, b: Point) -> Option<Point> {
        let _ = (a, v, b);
        None
    }

    /// Whether [`relax_corner`](Self::relax_corner) and [`flip_chain`](Self::flip_chain) answer
    /// exactly (the tightening then relaxes; otherwise it cuts corners). This default: no.
    fn relaxes_corners(&self) -> bool {
        false
    }

    /// One corner replacing the chain `a`–`vs`–`b` that passes the obstacles inside the chain's
    /// polygon on the other side, when that is shorter and its legs are free (a change of
    /// homotopy class that [`relax_corner`](Self::relax_corner) never makes). This default
    /// offers none.
    fn flip_chain(&self, a: Point, vs: &[Point], b: Point) -> Option<Point> {
        let _ = (a, vs, b);
        None
    }

    /// The corners that take the segment `p`–`q` around the first group of obstacles it meets
    /// from `p` (for disks: the cluster of mutually overlapping disks), on its left and on its
    /// right (seen from `p` toward `q`): for each side, a corner `t` whose legs `p`–`t` and
    /// `t`–`q` touch the group and leave it on that side, `t` in the bounds (the legs may meet
    /// other obstacles). A side is `None` when one corner cannot pass the group there (the
    /// group reaches round `p` or `q`, or the corner would leave the bounds). The whole answer
    /// is `None` when `p`–`q` is free, or when the world offers no detours (this default).
    fn detours(&self, p: Point, q: Point) -> Option<[Option<Point>; 2]> {
        let _ = (p, q);
        None
    }

    /// A short list of the obstacles that matter to the segment, curve, cut-limit, relaxation
    /// and flip queries inside the convex hull of `pts`, answering those exactly as this
    /// checker would (an optional speed-up for the many local queries of one tightening or
    /// smoothing; [`Scoped`] routes them). This default offers none.
    fn corner_scope(&self, pts: &[Point]) -> Option<CornerScope<'_>> {
        let _ = pts;
        None
    }
}

/// The largest chamfer `s` in `[0, hi]` that bisection on segment queries certifies (30
/// halvings), backed off by a millionth of itself. Cost: 30 segment queries.
fn chamfer_by_bisection<C: CollisionChecker + ?Sized>(
    c: &C,
    v: Point,
    a: Point,
    b: Point,
    hi: Real,
) -> Real {
    bisect(hi, 30, |s| c.segment_free(v.lerp(a, s), v.lerp(b, s))) * (1.0 - 1e-6)
}

/// A query of [`CornerQueries`], as the value a layer's
/// [`corner_hook`](CornerLayer::corner_hook) sees.
#[derive(Clone, Copy, Debug)]
pub enum CornerQuery<'q> {
    /// [`CornerQueries::chamfer_limit`].
    Chamfer {
        /// The corner.
        v: Point,
        /// The end of one leg.
        a: Point,
        /// The end of the other leg.
        b: Point,
    },
    /// [`CornerQueries::corner_cut_limit`].
    CornerCut {
        /// The corner.
        apex: Point,
        /// Unit direction of the incoming leg, from the corner.
        u_in: Point,
        /// Unit direction of the outgoing leg, from the corner.
        u_out: Point,
        /// The largest cut asked about.
        max_cut: Real,
    },
    /// [`CornerQueries::relax_corner`].
    Relax {
        /// The point before the corner.
        a: Point,
        /// The corner.
        v: Point,
        /// The point after the corner.
        b: Point,
    },
    /// [`CornerQueries::relaxes_corners`].
    RelaxesCorners,
    /// [`CornerQueries::flip_chain`].
    Flip {
        /// The point before the chain.
        a: Point,
        /// The chain's corners.
        vs: &'q [Point],
        /// The point after the chain.
        b: Point,
    },
    /// [`CornerQueries::detours`].
    Detours {
        /// The start of the segment.
        p: Point,
        /// The end of the segment.
        q: Point,
    },
    /// [`CornerQueries::corner_scope`], of the hull of these points.
    Scope(&'q [Point]),
}

impl CornerQuery<'_> {
    /// Whether the query counts as a collision check (the `collision_checks` statistic): the
    /// cut limits, relaxations and flips; not whether corners relax, nor building a scope.
    pub fn counted(&self) -> bool {
        match self {
            CornerQuery::Chamfer { .. }
            | CornerQuery::CornerCut { .. }
            | CornerQuery::Relax { .. }
            | CornerQuery::Flip { .. }
            | CornerQuery::Detours { .. } => true,
            CornerQuery::RelaxesCorners | CornerQuery::Scope(_) => false,
        }
    }
}

/// A corner hook's answer to a [`CornerQuery`]: of the kind the query asks for (an answer of
/// another kind is ignored, and the query goes on to the inner checker).
pub enum CornerAnswer<'s> {
    /// To the chamfer and cut limits.
    Limit(Real),
    /// To a relaxation or a flip.
    Corner(Option<Point>),
    /// To [`CornerQuery::Detours`].
    Detours(Option<[Option<Point>; 2]>),
    /// To [`CornerQuery::RelaxesCorners`].
    Exact(bool),
    /// To [`CornerQuery::Scope`].
    Scope(Option<CornerScope<'s>>),
}

impl<'s> CornerAnswer<'s> {
    fn limit(self) -> Option<Real> {
        match self {
            CornerAnswer::Limit(s) => Some(s),
            _ => None,
        }
    }
    fn corner(self) -> Option<Option<Point>> {
        match self {
            CornerAnswer::Corner(x) => Some(x),
            _ => None,
        }
    }
    fn detours(self) -> Option<Option<[Option<Point>; 2]>> {
        match self {
            CornerAnswer::Detours(d) => Some(d),
            _ => None,
        }
    }
    fn exact(self) -> Option<bool> {
        match self {
            CornerAnswer::Exact(e) => Some(e),
            _ => None,
        }
    }
    fn scope(self) -> Option<Option<CornerScope<'s>>> {
        match self {
            CornerAnswer::Scope(s) => Some(s),
            _ => None,
        }
    }
}

/// A [`Layer`] on the post-processing side: a layer is a [`CornerQueries`] whenever its inner
/// checker is, each corner query going to [`corner_hook`](Self::corner_hook) first and on to
/// the inner checker unless the hook answers it.
pub trait CornerLayer: Layer {
    /// Sees each corner query before the inner checker does; `Some` answers it instead. This
    /// default only passes queries on.
    #[inline]
    fn corner_hook(&self, q: CornerQuery<'_>) -> Option<CornerAnswer<'_>> {
        let _ = q;
        None
    }
}

impl<L: CornerLayer> CornerQueries for L
where
    L::Inner: CornerQueries,
{
    #[inline]
    fn chamfer_limit(&self, v: Point, a: Point, b: Point) -> Real {
        self.corner_hook(CornerQuery::Chamfer { v, a, b })
            .and_then(CornerAnswer::limit)
            .unwrap_or_else(|| self.inner().chamfer_limit(v, a, b))
    }
    #[inline]
    fn corner_cut_limit(&self, apex: Point, u_in: Point, u_out: Point, max_cut: Real) -> Real {
        let q = CornerQuery::CornerCut {
            apex,
            u_in,
            u_out,
            max_cut,
        };
        self.corner_hook(q)
            .and_then(CornerAnswer::limit)
            .unwrap_or_else(|| self.inner().corner_cut_limit(apex, u_in, u_out, max_cut))
    }
    #[inline]
    fn relax_corner(&self, a: Point, v: Point, b: Point) -> Option<Point> {
        self.corner_hook(CornerQuery::Relax { a, v, b })
            .and_then(CornerAnswer::corner)
            .unwrap_or_else(|| self.inner().relax_corner(a, v, b))
    }
    #[inline]
    fn relaxes_corners(&self) -> bool {
        self.corner_hook(CornerQuery::RelaxesCorners)
            .and_then(CornerAnswer::exact)
            .unwrap_or_else(|| self.inner().relaxes_corners())
    }
    #[inline]
    fn flip_chain(&self, a: Point, vs: &[Point], b: Point) -> Option<Point> {
        self.corner_hook(CornerQuery::Flip { a, vs, b })
            .and_then(CornerAnswer::corner)
            .unwrap_or_else(|| self.inner().flip_chain(a, vs, b))
    }
    #[inline]
    fn detours(&self, p: Point, q: Point) -> Option<[Option<Point>; 2]> {
        self.corner_hook(CornerQuery::Detours { p, q })
            .and_then(CornerAnswer::detours)
            .unwrap_or_else(|| self.inner().detours(p, q))
    }
    #[inline]
    fn corner_scope(&self, pts: &[Point]) -> Option<CornerScope<'_>> {
        self.corner_hook(CornerQuery::Scope(pts))
            .and_then(CornerAnswer::scope)
            .unwrap_or_else(|| self.inner().corner_scope(pts))
    }
}

impl<C: ?Sized> CornerLayer for &C {}

/// Counts the corner queries ([`CornerQuery::counted`]), and hands its counter to the inner
/// checker's scopes so that their answers count too.
impl<C: CornerQueries> CornerLayer for Counting<C> {
    #[inline]
    fn corner_hook(&self, q: CornerQuery<'_>) -> Option<CornerAnswer<'_>> {
        if let CornerQuery::Scope(pts) = q {
            let scope = self.inner().corner_scope(pts);
            return Some(CornerAnswer::Scope(
                scope.map(|s| s.counted(self.counter())),
            ));
        }
        if q.counted() {
            self.bump();
        }
        None
    }
}

/// Every corner query by its generic default.
impl<C: CollisionChecker> CornerQueries for RequiredOnly<C> {}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Aabb, Disk};
    use crate::path::polyline_length;
    use crate::postprocess::{smooth, tighten, SmoothMode, SmoothOptions};
    use crate::sampling::Rng;
    use crate::world::DiskWorld;

    /// A world of 1 to 15 random disks in a 50 m square.
    fn random_disks(rng: &mut Rng) -> Vec<Disk> {
        let n = 1 + (rng.range(0.0, 15.0) as usize);
        rng.disks(n, SQUARE, (0.5, 5.0))
    }

    const SQUARE: Aabb = Aabb::new(Point::new(0.0, 0.0), Point::new(50.0, 50.0));

    /// Brute force: 400 points of the piece, each outside every disk (to rounding).
    fn piece_outside(disks: &[Disk], piece: &crate::path::Piece) -> bool {
        (0..=400).all(|k| {
            let p = piece.eval(k as Real / 400.0);
            disks.iter().all(|d| p.dist(d.center) >= d.radius - 1e-7)
        })
    }

    // A world that answers only the required queries (its corner queries all by default) is
    // tightened and smoothed soundly: every segment and curve free by brute force, no path
    // longer, the ends kept.
    #[test]
    fn the_generic_corner_queries_tighten_and_smooth_soundly() {
        let mut rng = Rng::new(12);
        let (mut tightened, mut curved) = (0, 0);
        for _ in 0..150 {
            let disks = random_disks(&mut rng);
            let w = DiskWorld::new(SQUARE, disks.clone(), 0.0);
            let Some(path) = rng.walk(&w, 6) else {
                continue;
            };
            let generic = RequiredOnly(&w);
            assert!(!generic.relaxes_corners());
            let (t, changed) = tighten(&generic, &path);
            tightened += changed as usize;
            assert!(polyline_length(&t) <= polyline_length(&path) + 1e-9);
            assert_eq!((t[0], *t.last().unwrap()), (path[0], *path.last().unwrap()));
            for s in t.windows(2) {
                let line = crate::path::Piece::Line { a: s[0], b: s[1] };
                assert!(piece_outside(&disks, &line), "tightened leg enters a disk");
            }
            let opts = SmoothOptions {
                min_turn_radius: 0.5,
                mode: SmoothMode::Optimal,
            };
            for polyline in [&path, &t] {
                for piece in &smooth(&generic, polyline, &opts).pieces {
                    curved += matches!(piece, crate::path::Piece::QuadBezier(_)) as usize;
                    assert!(piece_outside(&disks, piece), "smoothed piece enters a disk");
                }
            }
        }
        assert!(tightened > 100 && curved > 400, "{tightened} {curved}");
    }

    // Each corner query once through the counter: the cut limits, relaxations and flips count,
    // whether corners relax and building a scope do not, and the answers a scope gives on the
    // counter's behalf count too.
    #[test]
    fn counting_counts_the_corner_queries_and_the_scopes_answers() {
        let mut rng = Rng::new(13);
        let mut scoped_answers = 0;
        for _ in 0..100 {
            let w = DiskWorld::new(SQUARE, random_disks(&mut rng), 0.0);
            let c = Counting::new(&w);
            let mut pick = || Point::new(rng.range(1.0, 49.0), rng.range(1.0, 49.0));
            let (a, v, b) = (pick(), pick(), pick());
            let (u_in, u_out) = ((a - v).normalized().unwrap(), (b - v).normalized().unwrap());
            assert!(c.relaxes_corners());
            assert_eq!(c.chamfer_limit(v, a, b), w.chamfer_limit(v, a, b));
            assert_eq!(
                c.corner_cut_limit(v, u_in, u_out, 5.0),
                w.corner_cut_limit(v, u_in, u_out, 5.0)
            );
            assert_eq!(c.relax_corner(a, v, b), w.relax_corner(a, v, b));
            assert_eq!(c.flip_chain(a, &[v], b), w.flip_chain(a, &[v], b));
            assert_eq!(c.count(), 4);
            let scoped = Scoped::new(&c, &[a, v, b]);
            assert_eq!(c.count(), 4);
            let m = a.lerp(b, 0.5).lerp(v, 0.5);
            assert_eq!(scoped.segment_free(a, m), w.segment_free(a, m));
            assert_eq!(c.count(), 5);
            // One count for the relaxation, and one for each new leg a scope checks itself.
            assert_eq!(scoped.relax_corner(a, v, b), w.relax_corner(a, v, b));
            assert!((6..=8).contains(&c.count()), "{}", c.count());
            scoped_answers += w.corner_scope(&[a, v, b]).is_some() as usize;
        }
        assert!(scoped_answers > 80, "only {scoped_answers} scopes");
    }
}
