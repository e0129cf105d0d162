//! M-RRT (Tang, Ma, Xue 2024, Fig. 14): RRT restricted to a corridor around the start–goal
//! baseline, sized from the obstacle coverage density and widened after each failed round.
//! Each round grows one tree from the start (Fig. 8) or, with `bidirectional`, two trees from
//! start and goal toward each other (RRT-Connect inside the corridor).

use super::bidirectional::BiTrees;
use super::extend::{Budget, Grow, Grown, Growth, OneTree};
use super::guide::{guide_path, guide_path_refining};
use super::tree::Tree;
use super::{settled, SearchOutcome, Status};
use crate::geometry::{clip_segment, Aabb, Point, Real};
use crate::params::{check_range, declare_config, finite_or_none, Derived};
use crate::sampling::{Corridor, Rng};
use crate::world::{CollisionChecker, CoverageQueries};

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
        /// N: iterations (samples) per round before the area is widened.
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
        /// Take the first connection from a coarse raster of the free space (A* through its cells, then checked exactly, refining the raster twice if it finds no way; see docs/algorithm.md) when the first round finds no path, or before any round on a grid map, and try its way beside a tree path that stays more than 2 % longer than the straight line; the rounds go on if it finds none.
        guide: bool = true, unit "", range [0, 1];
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
            guide: false,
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
    /// Whether the plan can do without this search's path (a search in the world grown by a
    /// margin, which falls back to the world without it): where the guide goes first and
    /// finds no chain, the search then ends at once (status timeout) instead of widening the
    /// corridor round after round in a world where the margin closed every way.
    pub optional: bool,
}

impl Mrrt {
    /// A planner with configuration `config`.
    pub fn new(config: MrrtConfig) -> Self {
        Self {
            config,
            density: None,
            optional: false,
        }
    }

    /// Search from `start` to `goal` (any free states: replanning starts anywhere). With
    /// `bidirectional` the returned `tree` is the start tree and the goal tree is in
    /// `goal_tree`.
    pub fn solve<C: CoverageQueries + ?Sized>(
        &self,
        checker: &C,
        start: Point,
        goal: Point,
        rng: &mut Rng,
    ) -> SearchOutcome {
        if let Some(done) = settled(checker, start, goal) {
            return done;
        }
        let t0 = std::time::Instant::now();
        let c = &self.config;
        if c.try_direct && checker.segment_free(start, goal) {
            let mut direct = SearchOutcome::empty(Status::Exact, start);
            direct.path = vec![start, goal];
            direct.tree.add(goal, 0);
            return direct;
        }
        let deadline = t0 + std::time::Duration::from_secs_f64(c.time_limit);
        // The guide before any round where the world asks for it (a map of walls and rooms).
        let mut guide = c.guide;
        if guide && checker.guide_first() {
            // A search that may fail (in a world grown by a margin) does not refine the raster.
            let way = match self.optional {
                true => guide_path(checker, start, goal, Some(deadline)),
                false => guide_path_refining(checker, start, goal, Some(deadline)),
            };
            if let Some(path) = way {
                return SearchOutcome {
                    path,
                    guided: true,
                    ..SearchOutcome::empty(Status::Exact, start)
                };
            }
            if self.optional {
                return SearchOutcome::empty(Status::Timeout, start);
            }
            guide = false;
        }
        let bounds = checker.bounds();
        // 1. Init d_free: the given width or Eq. 2, then Eqs. 3–5.
        let mut width = self.initial_width(checker, start, goal);
        // What every round grows: one tree (Fig. 8), or two with `bidirectional`.
        let mut trees = Trees::new(c, start, goal);
        let mut budget = Budget::new(c.max_iterations, c.time_limit);
        let (mut round_widths, mut areas) = (Vec::new(), Vec::new());
        let mut guided = false;
        // 2. While no path: search the restricted area for N iterations.
        let end = loop {
            // The area of half-width d_free around the baseline (§3.1), kept for plots.
            let area = width.area(start, goal, bounds);
            round_widths.push(width.d_free);
            areas.push(area.polygon.clone());
            // Random_Configuration draws from the area; Collision_Border keeps every node in it.
            let mut sample = |r: &mut Rng| area.sample(r).unwrap_or(start);
            let admit = |p: Point| area.contains(p) && bounds.contains(p);
            let n = c.iterations_per_round;
            match trees.grow_round(checker, rng, &mut budget, n, &mut sample, &admit) {
                // The guide, once: the way round the obstacles that blocked the corridor.
                Grown::RoundOver if guide && round_widths.len() == 1 => {
                    match guide_path_refining(checker, start, goal, Some(deadline)) {
                        Some(path) => {
                            guided = true;
                            break Grown::Met(path);
                        }
                        None => self.widen(checker, start, goal, bounds, &mut width),
                    }
                }
                // 3. Extend(d_free): Eqs. 6–8.
                Grown::RoundOver => self.widen(checker, start, goal, bounds, &mut width),
                end => break end,
            }
        };
        SearchOutcome {
            rounds: round_widths.len() as u32,
            round_widths,
            areas,
            guided,
            ..SearchOutcome::grown(end, trees.into_trees(), budget.used)
        }
    }

    /// Step 1 of Fig. 14: d_free_init, given or by Eq. 2 from the baseline start→goal of length
    /// L_d, then widened by Eqs. 3–5 for the obstacles that cross the baseline.
    fn initial_width<C: CoverageQueries + ?Sized>(
        &self,
        checker: &C,
        start: Point,
        goal: Point,
    ) -> Width {
        let c = &self.config;
        let bounds = checker.bounds();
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
        Width {
            d_free,
            d_free_init,
            rho,
            k: 0,
            s_max: if c.s_max > 0.0 {
                c.s_max
            } else {
                bounds.diagonal()
            },
        }
    }

    /// Step 3 of Fig. 14, Extend(d_free): Eq. 6 with d_exp given or by Eq. 7, then Eq. 8.
    /// Once d_free exceeds S the whole workspace is sampled and d_free stays.
    fn widen<C: CoverageQueries + ?Sized>(
        &self,
        checker: &C,
        start: Point,
        goal: Point,
        bounds: Aabb,
        width: &mut Width,
    ) {
        if width.whole() {
            return;
        }
        let c = &self.config;
        width.k += 1;
        let d_exp = match c.d_exp {
            Derived::Given(x) => x,
            // Eq. 7
            Derived::Density => c.r_exp * width.rho * width.d_free_init / width.k as Real,
        };
        // Eq. 6
        width.d_free += d_exp.max(1e-9 * width.d_free.max(1.0));
        // Eq. 8: an obstacle across the widened border is taken in whole, so the tree can pass
        // around its far side.
        if let Some(far) =
            border_extent(checker, start, goal, width.d_free, bounds, c.merge_touching)
        {
            width.d_free = width.d_free.max(far + c.cross_margin);
        }
    }
}

/// The search area's half-width d_free across the rounds, and what Eq. 7 needs to widen it.
#[derive(Clone, Copy, Debug)]
struct Width {
    /// d_free, metres.
    d_free: Real,
    /// d_free_init, the width Eq. 7 scales, metres.
    d_free_init: Real,
    /// rho of Eq. 1.
    rho: Real,
    /// k of Eq. 7: the widenings so far.
    k: u32,
    /// S: past it the whole workspace is sampled, metres.
    s_max: Real,
}

impl Width {
    /// Whether d_free is past S.
    fn whole(&self) -> bool {
        self.d_free > self.s_max
    }

    /// The search area of this width (past S, one that covers the whole workspace).
    fn area(&self, start: Point, goal: Point, bounds: Aabb) -> Corridor {
        let half_width = if self.whole() {
            2.0 * bounds.diagonal()
        } else {
            self.d_free
        };
        Corridor::new(start, goal, half_width, bounds)
    }
}

/// What each round grows inside the area, chosen once per search by `bidirectional`.
enum Trees {
    /// One tree from the start, extended toward samples of the area with goal bias (Fig. 8).
    One(OneTree),
    /// Two trees, from start and goal, grown toward each other (RRT-Connect in the area).
    Two(BiTrees),
}

impl Trees {
    /// Two trees with `bidirectional`, else one.
    fn new(c: &MrrtConfig, start: Point, goal: Point) -> Self {
        if c.bidirectional {
            Trees::Two(BiTrees::new(start, goal, c.step))
        } else {
            Trees::One(OneTree::new(
                start,
                Growth {
                    step: c.step,
                    goal_bias: c.goal_bias,
                    goal,
                    connect: c.connect,
                },
            ))
        }
    }

    /// Step 2 of Fig. 14: N iterations inside the area that `sample` draws from and `admit`
    /// bounds; the trees are kept from one round to the next.
    fn grow_round<C: CollisionChecker + ?Sized>(
        &mut self,
        checker: &C,
        rng: &mut Rng,
        budget: &mut Budget,
        n: u64,
        sample: &mut impl FnMut(&mut Rng) -> Point,
        admit: &impl Fn(Point) -> bool,
    ) -> Grown {
        match self {
            Trees::One(one) => one.grow(checker, rng, budget, n, sample, admit),
            Trees::Two(bi) => match bi.grow(checker, rng, budget, n, sample, admit) {
                // Two trees stop as soon as a round has used the last iteration; one tree
                // finds it out at the first tick of the next round (and counts that round).
                Grown::RoundOver if budget.used >= budget.max_iterations => Grown::BudgetSpent,
                end => end,
            },
        }
    }

    /// The start tree, and the goal tree if there is one.
    fn into_trees(self) -> (Tree, Option<Tree>) {
        match self {
            Trees::One(one) => one.into_trees(),
            Trees::Two(bi) => bi.into_trees(),
        }
    }
}

/// Eqs. 3–4: for each obstacle crossing the baseline, Obs_i is the smaller of its two
/// perpendicular extents across it; Obs_cross is their maximum (`None` when nothing crosses).
pub(crate) fn obs_cross<C: CoverageQueries + ?Sized>(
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
fn border_extent<C: CoverageQueries + ?Sized>(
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
        let Some((a, b)) = clip_segment(a, b, &bounds) else {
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
    fn an_unreachable_goal_spends_the_whole_budget_with_one_tree_or_two() {
        // The goal inside a closed ring of disks.
        let w = crate::planners::closed_ring();
        let (s, g) = (Point::new(10.0, 10.0), Point::new(50.0, 50.0));
        // Two trees stop with the round that used the last iteration; one tree opens one more
        // round and stops at its first tick.
        for (bidirectional, rounds) in [(true, 5), (false, 6)] {
            let cfg = MrrtConfig {
                bidirectional,
                max_iterations: 1000,
                ..MrrtConfig::default()
            };
            let out = Mrrt::new(cfg).solve(&w, s, g, &mut Rng::new(2));
            assert_eq!(out.status, Status::Timeout);
            assert!(out.path.is_empty());
            assert_eq!(out.iterations, 1000);
            assert_eq!(out.rounds, rounds, "bidirectional {bidirectional}");
            assert_eq!(out.goal_tree.is_some(), bidirectional);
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
