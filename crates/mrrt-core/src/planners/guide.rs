//! M-RRT's guide: a first connection from a coarse raster of the free space, for when the
//! corridor around the straight baseline holds no path.
//!
//! The world gives a raster ([`CoverageQueries::guide_raster`]) whose cells are blocked in the
//! grown obstacles and tight near them. A* over its free cells (8-connected, a diagonal step
//! between two free side neighbours, or past a blocked one from or to a tight cell; as
//! heuristic the larger of the octile distance and
//! the bound of the raster's landmarks, [`Landmarks`], built on the raster's first search and
//! kept with it) finds the shortest chain of cells from the cell of the start to the cell of
//! the goal, each cell standing as its centre or as a free point of its own
//! ([`Raster::point`]); a step to or from a tight cell is taken only when the world finds the
//! segment free, or without asking when the raster marks every cell it runs through clear (a
//! grid's raster: see [`Raster`]). Runs of steps in one direction become one segment, and every
//! segment of the polyline start, cells, goal is then checked exactly by the world: the raster
//! only chooses the way round the obstacles (the homotopy class), and the path is free by the
//! same queries as every other path. A chain through the raster is within 8 % of the shortest
//! path at the raster's resolution, so the class it takes is the shortest one or one nearly as
//! short; greedy deletion and tightening then pull it straight as they do a tree's path.

use crate::geometry::Point;
use crate::world::{CoverageQueries, Landmarks, Raster};
use std::cell::RefCell;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::sync::Arc;
use std::time::Instant;

/// The cells the guide asks for along the longer side of a world of disks (a grid world's own
/// cells are used up to 4 times as many).
pub const GUIDE_CELLS: usize = 96;

/// A free polyline from `start` to `goal` through the raster, or `None` when the raster has no
/// chain between their cells, a segment of it is not free, or `deadline` passes.
pub fn guide_path<C: CoverageQueries + ?Sized>(
    checker: &C,
    start: Point,
    goal: Point,
    deadline: Option<Instant>,
) -> Option<Vec<Point>> {
    let raster = raster_of(checker)?;
    through(
        checker,
        &raster,
        Some(raster.landmarks()),
        start,
        goal,
        deadline,
    )
}

/// As [`guide_path`], and when that finds no free way, through rasters two and then four times
/// finer (while `deadline` allows): a gap narrower than a cell may hold no cell centre, so that
/// a coarse raster closes it. The finer rasters are built for the call and searched with the
/// octile heuristic alone; this is for a plan that would otherwise widen its corridor round
/// after round, not for every plan.
pub fn guide_path_refining<C: CoverageQueries + ?Sized>(
    checker: &C,
    start: Point,
    goal: Point,
    deadline: Option<Instant>,
) -> Option<Vec<Point>> {
    let coarse = raster_of(checker)?;
    let landmarks = Some(coarse.landmarks());
    if let Some(path) = through(checker, &coarse, landmarks, start, goal, deadline) {
        return Some(path);
    }
    let mut last = Some((coarse.nx, coarse.ny));
    for k in [2, 4] {
        if deadline.is_some_and(|d| Instant::now() > d) {
            return None;
        }
        let raster = checker.guide_raster(GUIDE_CELLS * k)?;
        // A grid world's raster may already be at its own cells' resolution.
        if last == Some((raster.nx, raster.ny)) {
            continue;
        }
        last = Some((raster.nx, raster.ny));
        if let Some(path) = through(checker, &raster, None, start, goal, deadline) {
            return Some(path);
        }
    }
    None
}

/// The guide's way from `start` to `goal` through `raster` (see [`guide_path`]).
fn through<C: CoverageQueries + ?Sized>(
    checker: &C,
    raster: &Raster,
    landmarks: Option<&Landmarks>,
    start: Point,
    goal: Point,
    deadline: Option<Instant>,
) -> Option<Vec<Point>> {
    let from = entry(checker, raster, start)?;
    let to = entry(checker, raster, goal)?;
    let chain = astar(raster, from, to, landmarks, deadline, |a, b| {
        checker.segment_free(a, b)
    })?;
    let mut path = vec![start];
    let mut last_dir = None;
    // A cell with a point of its own, and its neighbours in the chain, are kept: the steps to
    // and from it are the ones checked.
    let own: Vec<bool> = chain.iter().map(|&(i, j)| raster.has_point(i, j)).collect();
    for (k, w) in chain.windows(2).enumerate() {
        let dir = (w[1].0 as i64 - w[0].0 as i64, w[1].1 as i64 - w[0].1 as i64);
        let keep = own[k] || own[k + 1] || (k > 0 && own[k - 1]);
        if last_dir != Some(dir) || keep {
            path.push(raster.point(w[0].0, w[0].1));
            last_dir = Some(dir);
        }
    }
    let end = chain.last().expect("a chain holds its first cell");
    path.push(raster.point(end.0, end.1));
    path.push(goal);
    path.dedup();
    path.windows(2)
        .all(|s| checker.segment_free(s[0], s[1]))
        .then_some(path)
}

/// The raster the guide searches in `checker`'s world, with its landmarks: built by the first
/// call (kept by the world), which [`crate::pipeline::prepare`] makes ahead of a timed plan.
pub fn raster_of<C: CoverageQueries + ?Sized>(checker: &C) -> Option<Arc<Raster>> {
    let raster = checker.guide_raster(GUIDE_CELLS)?;
    raster.landmarks();
    Some(raster)
}

/// The free cell nearest `p` (within two cells) whose centre `p` sees.
fn entry<C: CoverageQueries + ?Sized>(
    checker: &C,
    raster: &Raster,
    p: Point,
) -> Option<(usize, usize)> {
    let (i, j) = raster.cell_of(p)?;
    let mut near = Vec::new();
    for dj in -2i64..=2 {
        for di in -2i64..=2 {
            let (x, y) = (i as i64 + di, j as i64 + dj);
            if x >= 0 && y >= 0 && !raster.is_blocked(x as usize, y as usize) {
                let c = raster.point(x as usize, y as usize);
                near.push((c.dist(p), x as usize, y as usize));
            }
        }
    }
    near.sort_by(|a, b| a.0.total_cmp(&b.0));
    near.into_iter()
        .find(|&(_, x, y)| checker.segment_free(p, raster.point(x, y)))
        .map(|(_, x, y)| (x, y))
}

/// The shortest 8-connected chain of free cells from `from` to `to`, both included: A* with
/// the octile distance as heuristic, or the larger of it and the bound of `landmarks` (the
/// raster's, [`Raster::landmarks`]) when given. Either heuristic is consistent, so the chain's
/// cost is the same; the landmarks' expands fewer cells.
fn astar(
    r: &Raster,
    from: (usize, usize),
    to: (usize, usize),
    landmarks: Option<&Landmarks>,
    deadline: Option<Instant>,
    step_free: impl Fn(Point, Point) -> bool,
) -> Option<Vec<(usize, usize)>> {
    let run = |s: &mut Scratch| search(r, from, to, landmarks, deadline, &step_free, s);
    SCRATCH.with(|scratch| match scratch.try_borrow_mut() {
        Ok(mut s) => run(&mut s),
        Err(_) => run(&mut Scratch::default()),
    })
}

/// One cell's search state: valid only when `stamp` is the current search's.
#[derive(Clone, Copy, Default)]
struct Node {
    stamp: u32,
    g: f32,
    h: f32,
    parent: u32,
}

/// The search's arrays, kept between searches on one thread: a raster's cells are never
/// reset (a search bumps the stamp instead), and the memory is not asked of the system again
/// for each plan. It holds at most the largest raster searched on the thread (12 bytes a
/// cell, and the heap).
#[derive(Default)]
struct Scratch {
    nodes: Vec<Node>,
    stamp: u32,
    heap: Vec<Reverse<u64>>,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::default();
}

fn search(
    r: &Raster,
    from: (usize, usize),
    to: (usize, usize),
    landmarks: Option<&Landmarks>,
    deadline: Option<Instant>,
    step_free: &impl Fn(Point, Point) -> bool,
    scratch: &mut Scratch,
) -> Option<Vec<(usize, usize)>> {
    // The cells with a blocked border one cell wide, so no step needs a bounds test.
    let w = r.nx + 2;
    let state = r.padded();
    let n = state.len();
    let free = |k: usize| state[k] != Raster::BLOCKED;
    let tight = |k: usize| state[k] & Raster::TIGHT != 0;
    let clear = |k: usize| state[k] & Raster::CLEAR != 0;
    let id = |c: (usize, usize)| (c.1 + 1) * w + c.0 + 1;
    let cell = |k: usize| (k % w - 1, k / w - 1);
    let wi = w as isize;
    // The side steps, then the diagonals: the index offset, the column and row offsets, the
    // step's length and, for a diagonal, the offsets of the two side neighbours it passes
    // between (0 for a side step).
    const S: f32 = 1.0;
    const D: f32 = std::f32::consts::SQRT_2;
    let steps: [(isize, isize, isize, f32, isize, isize); 8] = [
        (1, 1, 0, S, 0, 0),
        (-1, -1, 0, S, 0, 0),
        (wi, 0, 1, S, 0, 0),
        (-wi, 0, -1, S, 0, 0),
        (wi + 1, 1, 1, D, 1, wi),
        (-wi + 1, 1, -1, D, 1, -wi),
        (wi - 1, -1, 1, D, -1, wi),
        (-wi - 1, -1, -1, D, -1, -wi),
    ];
    if scratch.nodes.len() < n {
        scratch.nodes.resize(n, Node::default());
    }
    scratch.stamp = scratch.stamp.wrapping_add(1);
    if scratch.stamp == 0 {
        scratch.nodes.fill(Node::default());
        scratch.stamp = 1;
    }
    let stamp = scratch.stamp;
    let nodes = &mut scratch.nodes[..n];
    let g_of = |nodes: &[Node], k: usize| {
        if nodes[k].stamp == stamp {
            nodes[k].g
        } else {
            f32::INFINITY
        }
    };
    // The octile distance to the goal from padded column x and row y (no division).
    let (gx, gy) = (to.0 + 1, to.1 + 1);
    let octile = |x: usize, y: usize| {
        let (dx, dy) = (x.abs_diff(gx) as f32, y.abs_diff(gy) as f32);
        dx.max(dy) + (std::f32::consts::SQRT_2 - 1.0) * dx.min(dy)
    };
    let (k0, k1) = (id(from), id(to));
    let at_goal = landmarks.map(|l| *l.of(k1));
    let h = |x: usize, y: usize, k: usize| match (landmarks, &at_goal) {
        (Some(l), Some(g)) => octile(x, y).max(Landmarks::bound(l.of(k), g)),
        _ => octile(x, y),
    };
    // Keys: f (non-negative, so its bits order as the number) above the cell's index.
    let key = |f: f32, k: usize| Reverse(((f.to_bits() as u64) << 32) | k as u64);
    let mut heap = BinaryHeap::from(std::mem::take(&mut scratch.heap));
    heap.clear();
    let h0 = h(from.0 + 1, from.1 + 1, k0);
    nodes[k0] = Node {
        stamp,
        g: 0.0,
        h: h0,
        parent: u32::MAX,
    };
    heap.push(key(h0, k0));
    let mut pops = 0u64;
    let found = loop {
        let Some(Reverse(top)) = heap.pop() else {
            break None;
        };
        let k = (top & 0xffff_ffff) as usize;
        let f = f32::from_bits((top >> 32) as u32);
        let gk = nodes[k].g;
        let (x, y) = (k % w, k / w);
        if f > gk + nodes[k].h {
            continue;
        }
        pops += 1;
        if pops % 4096 == 0 && deadline.is_some_and(|d| Instant::now() > d) {
            break None;
        }
        if k == k1 {
            let mut chain = vec![cell(k)];
            let mut at = k;
            while nodes[at].parent != u32::MAX {
                at = nodes[at].parent as usize;
                chain.push(cell(at));
            }
            chain.reverse();
            break Some(chain);
        }
        // A step is checked when it touches a tight cell, unless the cells it runs through
        // are all clear.
        let (tight_k, clear_k) = (tight(k), clear(k));
        for &(d, sx, sy, step, ex, ey) in &steps {
            let kn = k.wrapping_add_signed(d);
            if !free(kn) {
                continue;
            }
            let mut sure = clear_k && clear(kn);
            if ex != 0 {
                let (e0, e1) = (k.wrapping_add_signed(ex), k.wrapping_add_signed(ey));
                if free(e0) && free(e1) {
                    sure = sure && clear(e0) && clear(e1);
                } else if tight_k || tight(kn) {
                    // Past a blocked side neighbour only by a step the world checks: the
                    // cells of a narrow channel running diagonally touch at corners only.
                    sure = false;
                } else {
                    continue;
                }
            }
            let gn = gk + step;
            if gn >= g_of(nodes, kn)
                || !(sure || !(tight_k || tight(kn)) || checked(r, step_free, w, k, kn))
            {
                continue;
            }
            let hn = if nodes[kn].stamp == stamp {
                nodes[kn].h
            } else {
                h(x.wrapping_add_signed(sx), y.wrapping_add_signed(sy), kn)
            };
            if hn == f32::INFINITY {
                continue;
            }
            nodes[kn] = Node {
                stamp,
                g: gn,
                h: hn,
                parent: k as u32,
            };
            heap.push(key(gn + hn, kn));
        }
    };
    scratch.heap = heap.into_vec();
    found
}

/// Whether the world finds the step between the centres of padded cells `k` and `kn` free
/// (kept out of the search's loop: most steps need no query).
#[cold]
#[inline(never)]
fn checked(
    r: &Raster,
    step_free: &impl Fn(Point, Point) -> bool,
    w: usize,
    k: usize,
    kn: usize,
) -> bool {
    let point = |k: usize| r.point(k % w - 1, k / w - 1);
    step_free(point(k), point(kn))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Aabb, Disk, Real};
    use crate::world::{CollisionChecker, DiskWorld};

    #[test]
    fn goes_round_a_wall_through_its_gap_and_is_free() {
        let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(100.0, 100.0));
        // A wall at x = 50 with a gap at y in (70, 76).
        let disks = (0..40)
            .map(|i| Point::new(50.0, 1.25 + 2.5 * i as Real))
            .filter(|c| !(68.0..78.0).contains(&c.y))
            .map(|c| Disk::new(c, 1.6))
            .collect();
        let w = DiskWorld::new(bounds, disks, 0.0);
        let (s, g) = (Point::new(10.0, 20.0), Point::new(90.0, 20.0));
        let path = guide_path(&w, s, g, None).expect("a way through the gap");
        assert_eq!((path[0], *path.last().unwrap()), (s, g));
        assert!(path.windows(2).all(|p| w.segment_free(p[0], p[1])));
        assert!(path.iter().any(|p| p.y > 66.0), "{path:?}");
    }

    /// The cells of `r` that are not blocked, row by row.
    fn free_cells(r: &Raster) -> Vec<(usize, usize)> {
        (0..r.ny)
            .flat_map(|j| (0..r.nx).map(move |i| (i, j)))
            .filter(|&(i, j)| !r.is_blocked(i, j))
            .collect()
    }

    /// A `w` x `h` grid of cells of a random side, each blocked with a random probability
    /// between 0.05 and `fill`, grown by a random radius of up to `radius` cells.
    fn random_cells(
        rng: &mut crate::sampling::Rng,
        w: usize,
        h: usize,
        fill: Real,
        radius: Real,
    ) -> crate::world::CellWorld {
        let res = rng.range(0.05, 1.0);
        let mut g = crate::world::OccupancyGrid::new(w, h, res, Point::new(0.0, 0.0));
        let fill = rng.range(0.05, fill);
        for r in 0..h {
            for c in 0..w {
                if rng.unit() < fill {
                    g.set(c, r, true);
                }
            }
        }
        let radius = res * rng.range(0.0, radius);
        let bounds = g.extent().inflate(-radius);
        crate::world::CellWorld::new(Arc::new(g), radius, bounds)
    }

    #[test]
    fn clear_cells_spare_checks_and_change_no_chain() {
        use std::cell::Cell;
        let mut rng = crate::sampling::Rng::new(41);
        let (mut with, mut without, mut chains) = (0u64, 0u64, 0);
        for n in 0..150 {
            let world = random_cells(&mut rng, 8 + (n % 50), 8 + (n * 7 % 60), 0.4, 2.5);
            let cells = if n % 3 == 0 { 4 } else { GUIDE_CELLS };
            let claimed = world.guide_raster(cells).expect("a grid has a raster");
            let plain = claimed.without_claims();
            let free = free_cells(&claimed);
            if free.len() < 2 {
                continue;
            }
            for _ in 0..4 {
                let from = free[rng.range(0.0, free.len() as Real) as usize % free.len()];
                let to = free[rng.range(0.0, free.len() as Real) as usize % free.len()];
                let count = |r: &Raster, k: &Cell<u64>| {
                    astar(r, from, to, Some(r.landmarks()), None, |a, b| {
                        k.set(k.get() + 1);
                        world.segment_free(a, b)
                    })
                };
                let (k1, k2) = (Cell::new(0), Cell::new(0));
                let (a, b) = (count(&claimed, &k1), count(&plain, &k2));
                assert_eq!(a, b, "grid {n}: {from:?} -> {to:?}");
                chains += usize::from(a.is_some());
                with += k1.get();
                without += k2.get();
            }
        }
        assert!(chains > 100, "{chains}");
        // A diagonal past a blocked side cell is checked with or without claims.
        assert!(
            with * 2 < without,
            "{with} checks with claims, {without} without"
        );
    }

    /// A chain's cost: side steps 1, diagonal steps the square root of 2.
    fn cost(chain: &[(usize, usize)]) -> f64 {
        chain
            .windows(2)
            .map(|w| {
                let (dx, dy) = (w[0].0.abs_diff(w[1].0), w[0].1.abs_diff(w[1].1));
                assert!(dx.max(dy) == 1, "not a step: {w:?}");
                if dx + dy == 2 {
                    std::f64::consts::SQRT_2
                } else {
                    1.0
                }
            })
            .sum()
    }

    #[test]
    fn landmarks_leave_the_chains_cost_unchanged() {
        let mut rng = crate::sampling::Rng::new(7);
        let mut chains = 0;
        for n in 0..200 {
            let world: Box<dyn CoverageQueries> = if n % 2 == 0 {
                let (w, h) = (6 + (n % 70), 6 + (n * 13 % 80));
                Box::new(random_cells(&mut rng, w, h, 0.45, 1.5))
            } else {
                let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(100.0, 100.0));
                let count = 20 + n % 200;
                let disks = (0..count)
                    .map(|_| {
                        let c = Point::new(rng.range(0.0, 100.0), rng.range(0.0, 100.0));
                        Disk::new(c, rng.range(0.5, 6.0))
                    })
                    .collect();
                Box::new(DiskWorld::new(bounds, disks, rng.range(0.0, 1.0)))
            };
            let r = world.guide_raster(GUIDE_CELLS).expect("a raster");
            let free = free_cells(&r);
            if free.len() < 2 {
                continue;
            }
            for _ in 0..5 {
                let pick = |rng: &mut crate::sampling::Rng| {
                    free[rng.range(0.0, free.len() as Real) as usize % free.len()]
                };
                let (from, to) = (pick(&mut rng), pick(&mut rng));
                let step_free = |a, b| world.segment_free(a, b);
                let plain = astar(&r, from, to, None, None, step_free);
                let with = astar(&r, from, to, Some(r.landmarks()), None, step_free);
                match (&plain, &with) {
                    (Some(a), Some(b)) => {
                        assert_eq!((b[0], *b.last().unwrap()), (from, to));
                        assert!(b.iter().all(|&(i, j)| !r.is_blocked(i, j)));
                        let (ca, cb) = (cost(a), cost(b));
                        assert!(
                            (ca - cb).abs() <= 1e-4 * ca.max(1.0),
                            "world {n}: {ca} {cb}"
                        );
                        chains += 1;
                    }
                    (None, None) => {}
                    _ => panic!("world {n}: {from:?} -> {to:?}: {plain:?} against {with:?}"),
                }
            }
        }
        assert!(chains > 500, "{chains}");
    }

    #[test]
    fn no_chain_into_a_closed_ring() {
        let w = crate::planners::closed_ring();
        assert!(guide_path(&w, Point::new(10.0, 10.0), Point::new(50.0, 50.0), None).is_none());
    }
}
