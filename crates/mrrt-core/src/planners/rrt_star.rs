//! RRT* (Karaman & Frazzoli 2011) and Informed RRT* (Gammell et al. 2014): asymptotically
//! optimal RRT that chooses the cheapest parent among neighbours and rewires them, with
//! sampling restricted to the ellipse that can still improve the solution once one is found.

use super::extend::Budget;
use super::tree::Tree;
use super::{settled, SearchOutcome, Status};
use crate::geometry::{Point, Real};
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
        let c = &self.config;
        let bounds = checker.bounds();
        let mut out = SearchOutcome::empty(Status::Timeout, start);
        let free_area = (bounds.area() - checker.obstacle_area()).max(bounds.area() * 0.01);
        // gamma* of RRT* in the plane: 2 (1 + 1/2)^(1/2) (measure / pi)^(1/2).
        let gamma_of =
            |area: Real| c.rewire_factor * 2.0 * (1.5 * area / std::f64::consts::PI).sqrt();
        let mut tree = Tree::new(start);
        let mut cost: Vec<Real> = vec![0.0];
        let mut children: Vec<Vec<u32>> = vec![Vec::new()];
        // Nodes joined to the goal by a free segment shorter than a step.
        let mut goal_links: Vec<usize> = Vec::new();
        let c_min = start.dist(goal);
        let mut budget = Budget::new(c.max_iterations, c.time_limit);
        while budget.tick() {
            let c_best = best_goal(&tree, &cost, &goal_links, goal).map(|(_, cb)| cb);
            if c_best.is_some_and(|cb| cb <= c_min * (1.0 + 1e-12)) {
                break; // the straight line: nothing left to improve
            }
            // sample: the informed ellipse once a solution exists, else the workspace
            let q_rand = match (c.informed, c_best) {
                (true, Some(cb)) => match sample_ellipse(rng, start, goal, c_min, cb, &bounds) {
                    Some(q) => q,
                    None => continue,
                },
                _ if rng.unit() < c.goal_bias => goal,
                _ => rng.point_in(bounds),
            };
            let near = tree.nearest(q_rand);
            let q_near = tree.points()[near];
            let d = q_near.dist(q_rand);
            if d == 0.0 {
                continue;
            }
            let q_new = if d <= c.step {
                q_rand
            } else {
                q_near + (q_rand - q_near) * (c.step / d)
            };
            if !bounds.contains(q_new) || !checker.segment_free(q_near, q_new) {
                continue;
            }
            let n = tree.len() as Real;
            // Informed RRT* measures the informed set, not the whole free space: once the
            // ellipse is small the rewiring radius shrinks with it (else every node of a dense
            // ellipse would be a neighbour of every new one).
            let measure = match (c.informed, c_best) {
                (true, Some(cb)) => free_area.min(ellipse_area(c_min, cb)),
                _ => free_area,
            };
            let radius = (gamma_of(measure) * ((n + 1.0).ln() / (n + 1.0)).sqrt()).min(c.step);
            let mut neighbours = tree.within(q_new, radius);
            // choose the parent that makes q_new cheapest (cheapest candidates checked first)
            neighbours.sort_by(|&a, &b| {
                (cost[a] + tree.points()[a].dist(q_new))
                    .total_cmp(&(cost[b] + tree.points()[b].dist(q_new)))
                    .then(a.cmp(&b))
            });
            let mut parent = near;
            let mut best = cost[near] + d.min(c.step);
            for &x in &neighbours {
                let cx = cost[x] + tree.points()[x].dist(q_new);
                if cx >= best {
                    break;
                }
                if checker.segment_free(tree.points()[x], q_new) {
                    parent = x;
                    best = cx;
                    break;
                }
            }
            let new = tree.add(q_new, parent);
            cost.push(best);
            children.push(Vec::new());
            children[parent].push(new as u32);
            // rewire the neighbours through q_new where that is cheaper
            for &x in &neighbours {
                if x == parent || x == 0 {
                    continue;
                }
                let via = best + q_new.dist(tree.points()[x]);
                if via < cost[x] && checker.segment_free(q_new, tree.points()[x]) {
                    let old = tree.parent(x).expect("only the root has no parent");
                    children[old].retain(|&k| k as usize != x);
                    children[new].push(x as u32);
                    tree.set_parent(x, new);
                    let delta = cost[x] - via;
                    let mut stack = vec![x];
                    while let Some(k) = stack.pop() {
                        cost[k] -= delta;
                        stack.extend(children[k].iter().map(|&j| j as usize));
                    }
                }
            }
            if q_new.dist(goal) < c.step && checker.segment_free(q_new, goal) {
                goal_links.push(new);
            }
        }
        out.iterations = budget.used;
        out.rounds = 1;
        if let Some((last, _)) = best_goal(&tree, &cost, &goal_links, goal) {
            out.status = Status::Exact;
            out.path = tree.path_to(last);
            if *out.path.last().expect("a path has nodes") != goal {
                out.path.push(goal);
            }
        }
        out.tree = tree;
        out
    }
}

/// Area of the ellipse with focal distance `c_min` and major axis `c_best`.
fn ellipse_area(c_min: Real, c_best: Real) -> Real {
    std::f64::consts::PI * (c_best / 2.0) * ((c_best * c_best - c_min * c_min).max(0.0)).sqrt()
        / 2.0
}

/// The node through which the goal is cheapest, and that cost.
fn best_goal(tree: &Tree, cost: &[Real], links: &[usize], goal: Point) -> Option<(usize, Real)> {
    links
        .iter()
        .map(|&i| (i, cost[i] + tree.points()[i].dist(goal)))
        .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
}

/// A uniform point of the ellipse with foci `s`, `g` and major axis `c_best`, inside the
/// bounds (`None` when the draw fell outside them: the caller draws again next iteration).
fn sample_ellipse(
    rng: &mut Rng,
    s: Point,
    g: Point,
    c_min: Real,
    c_best: Real,
    bounds: &crate::geometry::Aabb,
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
