//! RRT* (Karaman & Frazzoli 2011) and Informed RRT* (Gammell et al. 2014): asymptotically
//! optimal RRT that chooses the cheapest parent among neighbours and rewires them, with
//! sampling restricted to the ellipse that can still improve the solution once one is found.

use super::extend::Budget;
use super::tree::Tree;
use super::{settled, SearchOutcome, Status};
use crate::geometry::{Aabb, Point, Real};
use crate::params::{check_range, declare_config, finite_or_none};
use crate::sampling::Rng;
use crate::world::CoverageQueries;

declare_config! {
    /// Configuration of [`RrtStar`].
    pub struct RrtStarConfig {
        /// Step: the largest distance from q_near to q_new, and the largest rewiring radius.
        step: Real = 3.0, unit "m", range [1e-6, 1e9];
        /// Probability of sampling the goal instead of a random point.
        goal_bias: Real = 0.05, unit "", range [0.0, 1.0];
        /// Rewiring radius factor: r = factor · gamma* · sqrt(ln n / n), gamma* the RRT* constant of the free area.
        rewire_factor: Real = 1.1, unit "", range [1.0, 100.0];
        /// Sample the informed ellipse once a solution exists (Informed RRT*).
        informed: bool = false, unit "", range [0, 1];
        /// Iterations (samples); RRT* is anytime and uses them all, keeping the best path.
        max_iterations: u64 = 3000, unit "", range [1, 1e12];
        /// Wall-clock limit; the best path found by then is returned.
        time_limit: Real = 10.0, unit "s", range [1e-6, 1e9];
    }
}

/// RRT*, optionally informed.
#[derive(Clone, Debug, Default)]
pub struct RrtStar {
    /// Its configuration.
    pub config: RrtStarConfig,
}

impl RrtStar {
    /// A planner with configuration `config`.
    pub fn new(config: RrtStarConfig) -> Self {
        Self { config }
    }

    /// Search from `start` to `goal`; every iteration is used, and the cheapest path found is
    /// returned (status `timeout` when none was).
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
        let mut search = Search::new(&self.config, checker, start, goal);
        let mut budget = Budget::new(self.config.max_iterations, self.config.time_limit);
        while !search.tree.is_full() && budget.tick() {
            let c_best = search.best_goal().map(|(_, cb)| cb);
            if c_best.is_some_and(|cb| cb <= search.c_min * (1.0 + 1e-12)) {
                break; // the straight line: nothing left to improve
            }
            // sample: the informed ellipse once a solution exists, else the workspace
            let Some(q_rand) = search.sample(rng, c_best) else {
                continue;
            };
            // nearest: the tree node closest to the sample
            let near = search.tree.nearest(q_rand);
            // steer: at most a step towards the sample, along a free segment
            let Some((q_new, d)) = search.steer(near, q_rand) else {
                continue;
            };
            // near neighbours: the nodes within the shrinking rewiring radius
            let mut neighbours = search.tree.within(q_new, search.rewire_radius(c_best));
            // choose parent: the neighbour that makes q_new cheapest
            let (parent, cost) = search.choose_parent(q_new, near, d, &mut neighbours);
            let new = search.insert(q_new, parent, cost);
            // rewire: the neighbours through q_new where that is cheaper
            search.rewire(new, &neighbours);
            // goal link: remember q_new when it sees the goal within a step
            search.link_goal(new);
        }
        search.outcome(budget.used)
    }
}

/// The state of one RRT* search: the tree, each node's cost from the start, each node's
/// children (to carry a rewired node's cost change down its subtree), and the nodes that can
/// reach the goal.
struct Search<'a, C: ?Sized> {
    config: &'a RrtStarConfig,
    checker: &'a C,
    bounds: Aabb,
    start: Point,
    goal: Point,
    /// The start-goal distance: the shortest any path can be, metres.
    c_min: Real,
    /// The free area, at least 1 % of the workspace, square metres.
    free_area: Real,
    tree: Tree,
    cost: Vec<Real>,
    children: Vec<Vec<u32>>,
    /// Nodes joined to the goal by a free segment shorter than a step.
    goal_links: Vec<usize>,
}

impl<'a, C: CoverageQueries + ?Sized> Search<'a, C> {
    /// A tree holding only `start`.
    fn new(config: &'a RrtStarConfig, checker: &'a C, start: Point, goal: Point) -> Self {
        let bounds = checker.bounds();
        Self {
            config,
            checker,
            bounds,
            start,
            goal,
            c_min: start.dist(goal),
            free_area: (bounds.area() - checker.obstacle_area()).max(bounds.area() * 0.01),
            tree: Tree::new(start),
            cost: vec![0.0],
            children: vec![Vec::new()],
            goal_links: Vec::new(),
        }
    }

    /// The node through which the goal is cheapest, and that cost (O(goal links)).
    fn best_goal(&self) -> Option<(usize, Real)> {
        self.goal_links
            .iter()
            .map(|&i| (i, self.cost[i] + self.tree.points()[i].dist(self.goal)))
            .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
    }

    /// A random point: with Informed RRT* and a solution of cost `c_best`, uniform in the
    /// informed ellipse (`None` when the draw fell outside the bounds); otherwise the goal with
    /// probability `goal_bias`, else uniform in the workspace.
    fn sample(&self, rng: &mut Rng, c_best: Option<Real>) -> Option<Point> {
        match (self.config.informed, c_best) {
            (true, Some(cb)) => {
                sample_ellipse(rng, self.start, self.goal, self.c_min, cb, &self.bounds)
            }
            _ if rng.unit() < self.config.goal_bias => Some(self.goal),
            _ => Some(rng.point_in(self.bounds)),
        }
    }

    /// q_new: `q_rand` itself when it lies within a step of node `near`, else the point a step
    /// from `near` towards it; with the distance from `near` to `q_rand`. `None` when `q_rand`
    /// is `near` itself, or q_new is outside the bounds or not reachable by a free segment.
    fn steer(&self, near: usize, q_rand: Point) -> Option<(Point, Real)> {
        let step = self.config.step;
        let q_near = self.tree.points()[near];
        let d = q_near.dist(q_rand);
        if d == 0.0 {
            return None;
        }
        let q_new = if d <= step {
            q_rand
        } else {
            q_near + (q_rand - q_near) * (step / d)
        };
        (self.bounds.contains(q_new) && self.checker.segment_free(q_near, q_new))
            .then_some((q_new, d))
    }

    /// The RRT* rewiring radius for the next node, r = factor · gamma* · sqrt(ln n / n), at
    /// most a step. Informed RRT* measures the informed set, not the whole free space: once the
    /// ellipse is small the radius shrinks with it (else every node of a dense ellipse would be
    /// a neighbour of every new one).
    fn rewire_radius(&self, c_best: Option<Real>) -> Real {
        let measure = match (self.config.informed, c_best) {
            (true, Some(cb)) => self.free_area.min(ellipse_area(self.c_min, cb)),
            _ => self.free_area,
        };
        // gamma* of RRT* in the plane: 2 (1 + 1/2)^(1/2) (measure / pi)^(1/2).
        let gamma = self.config.rewire_factor * 2.0 * (1.5 * measure / std::f64::consts::PI).sqrt();
        let n = self.tree.len() as Real + 1.0;
        (gamma * (n.ln() / n).sqrt()).min(self.config.step)
    }

    /// The parent that makes `q_new` cheapest, and q_new's cost through it: the cheapest
    /// neighbour joined to q_new by a free segment, else `near` (at distance `d` from the
    /// sample). Sorts `neighbours` by the cost through them, so that the cheapest candidates
    /// are checked first and the search stops at the first free one.
    fn choose_parent(
        &self,
        q_new: Point,
        near: usize,
        d: Real,
        neighbours: &mut [usize],
    ) -> (usize, Real) {
        let points = self.tree.points();
        let via = |x: usize| self.cost[x] + points[x].dist(q_new);
        neighbours.sort_by(|&a, &b| via(a).total_cmp(&via(b)).then(a.cmp(&b)));
        let mut parent = near;
        let mut best = self.cost[near] + d.min(self.config.step);
        for &x in neighbours.iter() {
            let cx = via(x);
            if cx >= best {
                break;
            }
            if self.checker.segment_free(points[x], q_new) {
                parent = x;
                best = cx;
                break;
            }
        }
        (parent, best)
    }

    /// Add `q_new` under `parent` at cost `cost`; its index.
    fn insert(&mut self, q_new: Point, parent: usize, cost: Real) -> usize {
        let new = self.tree.add(q_new, parent);
        self.cost.push(cost);
        self.children.push(Vec::new());
        self.children[parent].push(new as u32);
        new
    }

    /// Re-parent each neighbour (but the root and `new`'s parent) onto node `new` when that is
    /// cheaper and the segment is free, lowering the cost of its whole subtree.
    fn rewire(&mut self, new: usize, neighbours: &[usize]) {
        let q_new = self.tree.points()[new];
        let parent = self.tree.parent(new).expect("a new node has a parent");
        let best = self.cost[new];
        for &x in neighbours {
            if x == parent || x == 0 {
                continue;
            }
            let via = best + q_new.dist(self.tree.points()[x]);
            if via < self.cost[x] && self.checker.segment_free(q_new, self.tree.points()[x]) {
                let old = self.tree.parent(x).expect("only the root has no parent");
                self.children[old].retain(|&k| k as usize != x);
                self.children[new].push(x as u32);
                self.tree.set_parent(x, new);
                let delta = self.cost[x] - via;
                let mut stack = vec![x];
                while let Some(k) = stack.pop() {
                    self.cost[k] -= delta;
                    stack.extend(self.children[k].iter().map(|&j| j as usize));
                }
            }
        }
    }

    /// Record node `new` as a goal link when the goal lies within a step along a free segment.
    fn link_goal(&mut self, new: usize) {
        let q_new = self.tree.points()[new];
        if q_new.dist(self.goal) < self.config.step && self.checker.segment_free(q_new, self.goal) {
            self.goal_links.push(new);
        }
    }

    /// The outcome after `iterations`: the cheapest path to the goal (status `exact`), or
    /// none (status `timeout`), with the tree.
    fn outcome(self, iterations: u64) -> SearchOutcome {
        let mut out = SearchOutcome::empty(Status::Timeout, self.start);
        out.iterations = iterations;
        out.rounds = 1;
        if let Some((last, _)) = self.best_goal() {
            out.status = Status::Exact;
            out.path = self.tree.path_to(last);
            if *out.path.last().expect("a path has nodes") != self.goal {
                out.path.push(self.goal);
            }
        }
        out.tree = self.tree;
        out
    }
}

/// Area of the ellipse with focal distance `c_min` and major axis `c_best`.
fn ellipse_area(c_min: Real, c_best: Real) -> Real {
    std::f64::consts::PI * (c_best / 2.0) * ((c_best * c_best - c_min * c_min).max(0.0)).sqrt()
        / 2.0
}

/// A uniform point of the ellipse with foci `s`, `g` and major axis `c_best`, inside the
/// bounds (`None` when the draw fell outside them: the caller draws again next iteration).
fn sample_ellipse(
    rng: &mut Rng,
    s: Point,
    g: Point,
    c_min: Real,
    c_best: Real,
    bounds: &Aabb,
) -> Option<Point> {
    let a = c_best / 2.0;
    let b = ((c_best * c_best - c_min * c_min).max(0.0)).sqrt() / 2.0;
    let (r, t) = (rng.unit().sqrt(), rng.unit() * std::f64::consts::TAU);
    let (x, y) = (a * r * t.cos(), b * r * t.sin());
    let e1 = (g - s).normalized().unwrap_or(Point::new(1.0, 0.0));
    let p = s.lerp(g, 0.5) + e1 * x + e1.perp() * y;
    bounds.contains(p).then_some(p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Aabb, Disk};
    use crate::world::{CollisionChecker, DiskWorld};

    #[test]
    fn costs_stay_consistent_and_more_iterations_do_not_hurt() {
        let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(50.0, 50.0));
        let disks = vec![
            Disk::new(Point::new(25.0, 25.0), 8.0),
            Disk::new(Point::new(10.0, 30.0), 3.0),
        ];
        let w = DiskWorld::new(bounds, disks, 0.0);
        let (s, g) = (Point::new(5.0, 5.0), Point::new(45.0, 45.0));
        for informed in [false, true] {
            let mut lens = Vec::new();
            for iters in [1500u64, 6000] {
                let cfg = RrtStarConfig {
                    informed,
                    max_iterations: iters,
                    ..RrtStarConfig::default()
                };
                let out = RrtStar::new(cfg).solve(&w, s, g, &mut Rng::new(3));
                assert_eq!(out.status, Status::Exact);
                for seg in out.path.windows(2) {
                    assert!(w.segment_free(seg[0], seg[1]));
                }
                lens.push(out.path.windows(2).map(|q| q[0].dist(q[1])).sum::<Real>());
            }
            // Same seed: the longer run extends the shorter one, so it is never worse.
            assert!(lens[1] <= lens[0] + 1e-9, "{lens:?}");
            // Around an 8 m disk the optimum is about 57.6 m; RRT* gets within 10%.
            assert!(lens[1] < 57.6 * 1.1, "{lens:?}");
        }
    }
}
