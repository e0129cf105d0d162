//! M-RRT (Tang, Ma, Xue 2024, Fig. 14): RRT restricted to a corridor around the start–goal
//! baseline, sized from the obstacle coverage density and widened after each failed round.

use super::extend::{Budget, Growth, Step};
use super::rrt_connect::{BiTrees, Grown};
use super::tree::Tree;
use super::{settled, SearchOutcome, Status};
use crate::geometry::{Aabb, Point, Real};
use crate::params::{check_range, declare_config, finite_or_none, Derived};
use crate::sampling::{Corridor, Rng};
use crate::world::CollisionChecker;

declare_config! {
    /// Configuration of [`Mrrt`]. The defaults are our best configuration; [`MrrtConfig::paper`]
    /// is the paper's §4 setup, kept unchanged as the reference.
    pub struct MrrtConfig {
        /// Step d_step: the largest distance from q_near to q_new (the paper: 3).
        step: Real = 5.0, unit "m", range [1e-6, 1e9];
        /// Probability of sampling the goal instead of a random point of the area (the paper: 0.05); one tree only: with `bidirectional` each iteration extends one tree toward a sample and connects the other to it, so no goal sample is drawn.
        goal_bias: Real = 0.3, unit "", range [0.0, 1.0];
        /// On a goal sample, keep stepping toward the goal while each step is free (RRT-Connect's greedy CONNECT); false is the paper's single step. One tree only: with `bidirectional` the second tree always connects.
        connect: bool = true, unit "", range [0, 1];
        /// N: RRT iterations per round before the area is widened.
        iterations_per_round: u64 = 200, unit "", range [1, 1e12];
        /// Initial half-width d_free_init of the search area: metres, or "density" for Eq. 2, [M·rho·A_static / L_d] (never below one step).
        d_free_init: Derived = Derived::Given(10.0), unit "m", range [0.0, 1e9];
        /// M of Eq. 2 (the paper's §4 uses 1).
        density_m: Real = 1.0, unit "", range [0.0, 1e12];
        /// Clearance added to Obs_cross (Eqs. 3–5) and to the extent of obstacles across a widened border (Eq. 8).
        cross_margin: Real = 1.0, unit "m", range [0.0, 1e9];
        /// Merge mutually overlapping obstacles before measuring Obs_i (a wall of disks counts as one obstacle).
        merge_touching: bool = true, unit "", range [0, 1];
        /// Widening step d_exp after a failed round (Eq. 6): metres, or "density" for Eq. 7, (1/k)·R_exp·rho·d_free_init.
        d_exp: Derived = Derived::Given(2.0), unit "m", range [0.0, 1e9];
        /// R_exp, the coefficient of Eq. 7.
        r_exp: Real = 20.0, unit "", range [0.0, 1e12];
        /// S: once d_free exceeds it, the whole workspace is sampled; 0 means the workspace diagonal.
        s_max: Real = 0.0, unit "m", range [0.0, 1e12];
        /// Grow two trees, from start and goal, toward each other inside the area (RRT-Connect in the corridor) instead of one tree from the start (the paper's Fig. 8).
        bidirectional: bool = true, unit "", range [0, 1];
        /// Try the straight segment start–goal before growing a tree.
        try_direct: bool = true, unit "", range [0, 1];
        /// Iterations (samples) in all rounds before giving up with status timeout.
        max_iterations: u64 = 200_000, unit "", range [1, 1e12];
        /// Wall-clock limit of the search before giving up with status timeout.
        time_limit: Real = 10.0, unit "s", range [1e-6, 1e9];
    }
}

impl MrrtConfig {
    /// The paper's §4 procedure and parameters: d_step = 3, d_free = 10, d_exp = 2, N = 200,
    /// M = 1, Obs_cross without margin, obstacles measured one by one, no direct shortcut.
    pub fn paper() -> Self {
        Self {
            step: 3.0,
            goal_bias: 0.05,
            connect: false,
            iterations_per_round: 200,
            d_free_init: Derived::Given(10.0),
            density_m: 1.0,
            cross_margin: 0.0,
            merge_touching: false,
            d_exp: Derived::Given(2.0),
            r_exp: 20.0,
            s_max: 0.0,
            try_direct: false,
            bidirectional: false,
            ..Self::default()
        }
    }
}

/// What Eqs. 1, 2 and 7 need to know of the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Density {
    /// rho, the obstacle coverage density of Eq. 1.
    pub rho: Real,
    /// A_Static, the area of one static node, square metres.
    pub static_area: Real,
}

/// The M-RRT planner.
#[derive(Clone, Debug, Default)]
pub struct Mrrt {
    /// Its configuration.
    pub config: MrrtConfig,
    /// The world's density figures; when `None`, rho is the checker's obstacle area over its
    /// bounds and A_Static that of a node of the default radius 0.1 m.
    pub density: Option<Density>,
}

impl Mrrt {
    /// A planner with configuration `config`.
    pub fn new(config: MrrtConfig) -> Self {
        Self {
            config,
            density: None,
        }
    }

    /// Search from `start` to `goal` (any free states: replanning starts anywhere).
    pub fn solve<C: CollisionChecker + ?Sized>(
        &self,
        checker: &C,
        start: Point,
        goal: Point,
        rng: &mut Rng,
    ) -> SearchOutcome {
        if let Some(done) = settled(checker, start, goal) {
            return done;
        }
        let c = &self.config;
        let bounds = checker.bounds();
        let mut out = SearchOutcome::invalid(Status::Timeout, start);
        if c.try_direct && checker.segment_free(start, goal) {
            out.status = Status::Exact;
            out.path = vec![start, goal];
            out.tree.add(goal, 0);
            return out;
        }

        // 1. Init d_free: the baseline start→goal of length L_d, Eq. 2 or the given width,
        //    then Eqs. 3–5 for obstacles that cross the baseline.
        let l_d = start.dist(goal);
        let Density { rho, static_area } = self.density.unwrap_or(Density {
            rho: checker.obstacle_area() / bounds.area().max(Real::MIN_POSITIVE),
            static_area: std::f64::consts::PI * crate::world::DEFAULT_STATIC_RADIUS.powi(2),
        });
        let d_free_init = match c.d_free_init {
            Derived::Given(w) => w,
            // Eq. 2, floored at one step: on the paper's own maps it rounds down to 0.
            Derived::Density => (c.density_m * rho * static_area / l_d).floor().max(c.step),
        };
        let mut d_free = d_free_init;
        if let Some(obs_cross) = obs_cross(checker, start, goal, c.merge_touching) {
            // Eq. 5: the area must be wide enough to pass the obstacle on its shorter side.
            d_free = d_free.max(obs_cross + c.cross_margin);
        }
        let s_max = if c.s_max > 0.0 {
            c.s_max
        } else {
            bounds.diagonal()
        };

        let growth = Growth {
            step: c.step,
            goal_bias: c.goal_bias,
            goal,
            connect: c.connect,
        };
        let mut bi = c.bidirectional.then(|| BiTrees::new(start, goal));
        let mut budget = Budget::new(c.max_iterations, c.time_limit);
        let mut k = 0u32;
        // 2. While no path: search the restricted area for N iterations.
        loop {
            let whole = d_free > s_max;
            let area = Corridor::new(
                start,
                goal,
                if whole {
                    2.0 * bounds.diagonal()
                } else {
                    d_free
                },
                bounds,
            );
            out.rounds += 1;
            out.round_widths.push(d_free);
            out.areas.push(area.polygon.clone());
            let mut sample = |r: &mut Rng| area.sample(r).unwrap_or(start);
            let admit = |p: Point| area.contains(p) && bounds.contains(p);
            if let Some(bi) = bi.as_mut() {
                match bi.grow(
                    checker,
                    rng,
                    c.step,
                    &mut budget,
                    c.iterations_per_round,
                    &mut sample,
                    &admit,
                ) {
                    Grown::Met(path) => {
                        out.status = Status::Exact;
                        out.path = path;
                    }
                    Grown::BudgetSpent => {}
                    Grown::RoundOver => {}
                }
                if out.status == Status::Exact || budget.used >= c.max_iterations || budget.spent()
                {
                    out.iterations = budget.used;
                    let [ts, tg] =
                        std::mem::replace(&mut bi.trees, [Tree::new(start), Tree::new(goal)]);
                    out.tree = ts;
                    out.goal_tree = Some(tg);
                    return out;
                }
            }
            for _ in 0..(if bi.is_some() {
                0
            } else {
                c.iterations_per_round
            }) {
                if !budget.tick() {
                    out.iterations = budget.used;
                    return out;
                }
                // Extend_Tree of Fig. 8: Collision_Border keeps every node inside the area.
                let step = growth.extend(checker, &mut out.tree, rng, &mut sample, |p| {
                    area.contains(p) && bounds.contains(p)
                });
                if let Step::Reached(g) = step {
                    out.status = Status::Exact;
                    out.path = out.tree.path_to(g);
                    out.iterations = budget.used;
                    return out;
                }
            }
            if whole {
                // The whole workspace is being sampled: keep going until the budget ends.
                continue;
            }
            // 3. Extend(d_free): Eq. 6 with d_exp given or Eq. 7.
            k += 1;
            let d_exp = match c.d_exp {
                Derived::Given(x) => x,
                Derived::Density => c.r_exp * rho * d_free_init / k as Real,
            };
            d_free += d_exp.max(1e-9 * d_free.max(1.0));
            // Eq. 8: an obstacle across the widened border is taken in whole, so the tree can
            // pass around its far side.
            if let Some(far) = border_extent(checker, start, goal, d_free, bounds, c.merge_touching)
            {
                d_free = d_free.max(far + c.cross_margin);
            }
        }
    }
}

/// Eqs. 3–4: for each obstacle crossing the baseline, Obs_i is the smaller of its two
/// perpendicular extents across it; Obs_cross is their maximum (`None` when nothing crosses).
pub(crate) fn obs_cross<C: CollisionChecker + ?Sized>(
    checker: &C,
    start: Point,
    goal: Point,
    merge: bool,
) -> Option<Real> {
    checker
        .crossing_extents(start, goal, merge)
        .into_iter()
        .map(|iv| iv.hi.max(0.0).min((-iv.lo).max(0.0)))
        .reduce(Real::max)
}

/// The farthest offset from the baseline reached by an obstacle that meets either long border
/// of the area of half-width `d_free` (`None` when none does).
fn border_extent<C: CollisionChecker + ?Sized>(
    checker: &C,
    start: Point,
    goal: Point,
    d_free: Real,
    bounds: Aabb,
    merge: bool,
) -> Option<Real> {
    let dir = (goal - start).normalized()?;
    let n = dir.perp();
    let mut far: Option<Real> = None;
    for side in [1.0, -1.0] {
        let a = start - dir * d_free + n * (side * d_free);
        let b = goal + dir * d_free + n * (side * d_free);
        let Some((a, b)) = clip_segment(a, b, bounds) else {
            continue;
        };
        for iv in checker.crossing_extents(a, b, merge) {
            // Offsets are relative to the border line; the outer side is away from the baseline.
            let outer = if side > 0.0 {
                d_free + iv.hi
            } else {
                d_free - iv.lo
            };
            far = Some(far.map_or(outer, |f: Real| f.max(outer)));
        }
    }
    far
}

/// Liang–Barsky clip of a segment to a box.
fn clip_segment(a: Point, b: Point, bx: Aabb) -> Option<(Point, Point)> {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Disk;
    use crate::world::DiskWorld;

    #[test]
    fn obs_cross_is_the_smaller_side_of_the_largest_crossing() {
        let bounds = Aabb::new(Point::new(0.0, -50.0), Point::new(100.0, 50.0));
        // Disk A crosses with extents +4 / −2 (Obs = 2); disk B with +1 / −5 (Obs = 1);
        // disk C does not cross.
        let disks = vec![
            Disk::new(Point::new(30.0, 1.0), 3.0),
            Disk::new(Point::new(60.0, -2.0), 3.0),
            Disk::new(Point::new(80.0, 10.0), 3.0),
        ];
        let w = DiskWorld::new(bounds, disks, 0.0);
        let oc = obs_cross(&w, Point::new(0.0, 0.0), Point::new(100.0, 0.0), false).unwrap();
        assert!((oc - 2.0).abs() < 1e-12, "{oc}");
        assert!(obs_cross(&w, Point::new(0.0, 20.0), Point::new(100.0, 20.0), false).is_none());
    }

    #[test]
    fn finds_a_path_around_a_wall_by_widening() {
        // A wall of overlapping disks across the baseline, open only far from it.
        let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(100.0, 100.0));
        let disks = (0..30)
            .map(|i| Disk::new(Point::new(50.0, 12.0 + 2.5 * i as Real), 1.6))
            .collect();
        let w = DiskWorld::new(bounds, disks, 0.0);
        let (s, g) = (Point::new(10.0, 50.0), Point::new(90.0, 50.0));
        for cfg in [MrrtConfig::default(), MrrtConfig::paper()] {
            let out = Mrrt::new(cfg).solve(&w, s, g, &mut Rng::new(5));
            assert_eq!(out.status, Status::Exact);
            assert_eq!((out.path[0], *out.path.last().unwrap()), (s, g));
            for seg in out.path.windows(2) {
                assert!(w.segment_free(seg[0], seg[1]));
            }
            assert!(out.round_widths.windows(2).all(|x| x[1] > x[0]));
            assert_eq!(out.round_widths.len() as u32, out.rounds);
        }
    }

    #[test]
    fn nodes_never_leave_the_area_of_their_round() {
        let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(100.0, 100.0));
        let disks = vec![Disk::new(Point::new(50.0, 50.0), 8.0)];
        let w = DiskWorld::new(bounds, disks, 0.0);
        let (s, g) = (Point::new(10.0, 10.0), Point::new(90.0, 90.0));
        let out = Mrrt::new(MrrtConfig::paper()).solve(&w, s, g, &mut Rng::new(1));
        assert_eq!(out.status, Status::Exact);
        let last = Corridor::new(s, g, *out.round_widths.last().unwrap(), bounds);
        for &p in out.tree.points() {
            assert!(last.contains(p) || p == g, "{p:?} outside the final area");
        }
    }
}
