//! A lower bound on the distance to the goal that follows corridors: king moves on a lattice
//! of square cells, for the search's heuristic where the rooms see no bottleneck (a maze).
//!
//! The bounds are covered by square cells of side `a`. A cell is *blocked* when the disks
//! cover it, as far as a test that is never wrong in that direction tells: inside one disk, or
//! inside the union of two (a union of two disks has no hole, so it covers the square when it
//! covers the square's four sides); radii are shrunk by [`SHRINK`] first, so a blocked cell
//! holds no point a path may touch. Every other cell is *open*. A breadth-first search from
//! the goal's cell over open cells, a step to any of the eight neighbours, gives each cell its
//! count `K` of king moves.
//!
//! **The bound.** Cut a free path of length L from x to the goal into ⌊L/a⌋ + 1 equal pieces:
//! each is shorter than `a`, so the cells of its two ends are neighbours (or one cell), and the
//! ends are free, so those cells are open. That is a king walk from x's cell to the goal's of
//! at most L/a + 1 steps, hence `L ≥ a (K − 1)`: every free point of a cell of count `K` is at
//! least `B = a max(0, K − 1)` from the goal (∞ when no walk reaches the goal's cell: nothing
//! there reaches the goal).
//!
//! **Consistency.** A* needs more than a bound: one that changes along a free path by no more
//! than the path's length. The cell values jump, so the heuristic at x in cell c is the
//! lower envelope over the open cells c' of the 3 × 3 block around c,
//!
//! `h(x) = min_{c'} ( B(c') + d∞(x, c') )`,
//!
//! with `d∞` the Chebyshev distance to the square of c' (0 for c itself, so `h(x) ≤ B(c)`, a
//! lower bound). In a cell it is 1-Lipschitz for `d∞`, hence for the Euclidean distance. At a
//! point y where a free path passes from c into a neighbour c₂ (across a side or a corner),
//! the cells of c's block outside c₂'s lie a full cell away from y and next to c, so their
//! terms are at least `B(c) − a + a = B(c)`, the term of c itself: both blocks give the same
//! minimum, over the cells they share. A free path only passes through open cells, so `h`
//! changes along it by at most its length. A wall of disks at least `2√2 a` thick keeps every
//! cell of one side from being a neighbour of a cell of the other, so the walk goes round it.
//!
//! **Candidates.** The same cells with counts from the start bound the distance from the
//! start the same way, so a path that touches a disk is at least the least `B_start(c) +
//! B_goal(c)` over the open cells c of the disk's bounding box (the touching point lies in one
//! of them): the search gives no tangents to a disk whose least sum is above its bound.
//!
//! The bound is about `K a`: the length of the path in king moves, near the true length along
//! an axis-parallel corridor and `1/√2` of it along a diagonal one, whatever the walls'
//! widths; the search takes the larger of it and the straight line, and of the rooms' bound
//! where that sees further from the start.

use crate::geometry::{Disk, Point, Real};
use crate::world::{CollisionChecker, DiskWorld};

/// How far the disks' radii are shrunk before a cell is judged covered, metres: far above the
/// search's tolerance.
const SHRINK: Real = 1e-6;

/// The cell side, as a fraction of the smallest disk radius: a wall of overlapping disks of
/// equal radii is then thick enough (2√2 cells) for the walk not to step across it wherever
/// neighbours overlap by a tenth of their diameter or more.
const SIDE_PER_RADIUS: Real = 0.3;

/// The most cells the lattice has (the side grows beyond the radius rule to keep to it).
const MAX_CELLS: usize = 1 << 15;

/// The most disks a cell's pair test looks at (more only weakens the bound).
const PAIR_DISKS: usize = 6;

/// A cell's count while blocked.
const BLOCKED: u32 = u32::MAX;

/// A cell's count while no walk from the goal's cell has reached it.
const UNSEEN: u32 = u32::MAX - 1;

/// The king-move lower bound on the distance to one goal (see the module doc).
pub(crate) struct Lattice {
    /// The lower-left corner of cell (0, 0).
    origin: Point,
    side: Real,
    nx: usize,
    ny: usize,
    /// Per cell, row-major from the lower left with a border of blocked cells one cell wide
    /// (cell (i, j) at `(j + 1) (nx + 2) + i + 1`): the count `K`, [`BLOCKED`], or [`UNSEEN`]
    /// when no walk reaches the goal's cell.
    count: Vec<u32>,
}

impl Lattice {
    /// The lattice of `world` for the goal `goal` (a free point of the bounds). `None` for a
    /// world without disks, or a goal in a blocked cell (not free).
    pub(crate) fn new(world: &DiskWorld, goal: Point) -> Option<Lattice> {
        let disks = world.disks();
        let bounds = world.bounds();
        let r_min = disks
            .iter()
            .map(|d| d.radius)
            .fold(Real::INFINITY, Real::min);
        if !r_min.is_finite() || bounds.area() <= 0.0 {
            return None;
        }
        let floor = (bounds.area() / MAX_CELLS as Real).sqrt();
        let side = (SIDE_PER_RADIUS * r_min).max(floor);
        let nx = ((bounds.width() / side).ceil() as usize).max(1);
        let ny = ((bounds.height() / side).ceil() as usize).max(1);
        let (origin, w) = (bounds.min, nx + 2);
        let at = |i: usize, j: usize| (j + 1) * w + i + 1;
        let mut count = vec![BLOCKED; w * (ny + 2)];
        for j in 0..ny {
            count[at(0, j)..at(0, j) + nx].fill(UNSEEN);
        }
        // (cell, disk) for the disks that reach into a cell without covering it.
        let mut partial: Vec<(u32, u32)> = Vec::new();
        let span = |lo: Real, hi: Real, o: Real, n: usize| {
            let a = ((lo - o) / side).floor().max(0.0) as usize;
            let b = (((hi - o) / side).floor().max(0.0) as usize).min(n - 1);
            a..=b
        };
        for (id, d) in disks.iter().enumerate() {
            let rho = d.radius - SHRINK;
            if rho <= 0.0 {
                continue;
            }
            let c = d.center;
            let xs = span(c.x - rho, c.x + rho, origin.x, nx);
            for j in span(c.y - rho, c.y + rho, origin.y, ny) {
                let (y0, y1) = (
                    origin.y + j as Real * side,
                    origin.y + (j + 1) as Real * side,
                );
                let far_y = (c.y - y0).abs().max((c.y - y1).abs());
                let near_y = (y0 - c.y).max(c.y - y1).max(0.0);
                for i in xs.clone() {
                    let (x0, x1) = (
                        origin.x + i as Real * side,
                        origin.x + (i + 1) as Real * side,
                    );
                    let far_x = (c.x - x0).abs().max((c.x - x1).abs());
                    let near_x = (x0 - c.x).max(c.x - x1).max(0.0);
                    let cell = at(i, j);
                    if far_x * far_x + far_y * far_y <= rho * rho {
                        count[cell] = BLOCKED;
                    } else if near_x * near_x + near_y * near_y < rho * rho {
                        partial.push((cell as u32, id as u32));
                    }
                }
            }
        }
        partial.sort_unstable();
        for group in partial.chunk_by(|a, b| a.0 == b.0) {
            let cell = group[0].0 as usize;
            if count[cell] == BLOCKED || group.len() < 2 {
                continue;
            }
            let (i, j) = (cell % w - 1, cell / w - 1);
            let lo = Point::new(origin.x + i as Real * side, origin.y + j as Real * side);
            let corners = [
                lo,
                lo + Point::new(side, 0.0),
                lo + Point::new(side, side),
                lo + Point::new(0.0, side),
            ];
            let ids = &group[..group.len().min(PAIR_DISKS)];
            'pairs: for (k, &(_, p)) in ids.iter().enumerate() {
                for &(_, q) in &ids[k + 1..] {
                    let pair = [disks[p as usize], disks[q as usize]];
                    if (0..4).all(|s| side_covered(corners[s], corners[(s + 1) % 4], &pair)) {
                        count[cell] = BLOCKED;
                        break 'pairs;
                    }
                }
            }
        }
        let lattice = Lattice {
            origin,
            side,
            nx,
            ny,
            count,
        };
        let source = lattice.cell_of(goal);
        if lattice.count[source] == BLOCKED {
            return None;
        }
        let mut count = lattice.count;
        breadth_first(&mut count, w, source);
        Some(Lattice { count, ..lattice })
    }

    /// The same lattice (the same blocked cells) with its counts from `source` instead: the
    /// bound on the distance from `source`. `None` when `source` is in a blocked cell.
    pub(crate) fn rebased(&self, source: Point) -> Option<Lattice> {
        let src = self.cell_of(source);
        if self.count[src] == BLOCKED {
            return None;
        }
        let mut count: Vec<u32> = self
            .count
            .iter()
            .map(|&k| if k == BLOCKED { BLOCKED } else { UNSEEN })
            .collect();
        breadth_first(&mut count, self.nx + 2, src);
        Some(Lattice {
            origin: self.origin,
            side: self.side,
            nx: self.nx,
            ny: self.ny,
            count,
        })
    }

    /// A lower bound on the length of a free path from the source of `from_start` to this
    /// lattice's that touches the disk `d` (∞ when none can): the least sum of the two cell
    /// bounds over the open cells of the disk's bounding box, where the point it touches lies.
    pub(crate) fn through_disk(&self, from_start: &Lattice, d: &Disk) -> Real {
        let w = self.nx + 2;
        let reach = Point::new(d.radius + SHRINK, d.radius + SHRINK);
        let (lo, hi) = (
            self.cell_of(d.center - reach),
            self.cell_of(d.center + reach),
        );
        let mut best = u32::MAX;
        for j in lo / w..=hi / w {
            for c in j * w + lo % w..=j * w + hi % w {
                let (kg, ks) = (self.count[c], from_start.count[c]);
                if kg < UNSEEN && ks < UNSEEN {
                    best = best.min(kg.saturating_sub(1) + ks.saturating_sub(1));
                }
            }
        }
        if best == u32::MAX {
            Real::INFINITY
        } else {
            self.side * best as Real
        }
    }

    /// The index in `count` of the cell holding `x`, or of the cell of the bounds nearest it.
    fn cell_of(&self, x: Point) -> usize {
        let i = ((x.x - self.origin.x) / self.side).floor();
        let j = ((x.y - self.origin.y) / self.side).floor();
        let i = i.clamp(0.0, (self.nx - 1) as Real) as usize;
        let j = j.clamp(0.0, (self.ny - 1) as Real) as usize;
        (j + 1) * (self.nx + 2) + i + 1
    }

    /// The side of a cell, metres.
    #[cfg(test)]
    pub(crate) fn side(&self) -> Real {
        self.side
    }

    /// The lower bound `h(x)` on the distance from the free point `x` to the goal (see the
    /// module doc); a point outside the bounds is taken with the cell of the bounds nearest it.
    pub(crate) fn bound(&self, x: Point) -> Real {
        let (a, w) = (self.side, self.nx + 2);
        let c = self.cell_of(x);
        let (i, j) = (c % w - 1, c / w - 1);
        let (x0, y0) = (self.origin.x + i as Real * a, self.origin.y + j as Real * a);
        // The distance from x to the column (row) of cells left of (below) its own, its own,
        // and the one right of (above) it.
        let gap = [x.x - x0, 0.0, x0 + a - x.x].map(|d| d.max(0.0));
        let gap_y = [x.y - y0, 0.0, y0 + a - x.y].map(|d| d.max(0.0));
        let mut best = Real::INFINITY;
        for (dj, gy) in gap_y.iter().enumerate() {
            let row = c + dj * w - w;
            for (di, gx) in gap.iter().enumerate() {
                let k = self.count[row + di - 1];
                if k < UNSEEN {
                    best = best.min(a * k.saturating_sub(1) as Real + gx.max(*gy));
                }
            }
        }
        best
    }
}

/// Give every cell of `count` that is not blocked ([`UNSEEN`]) its count of king moves from
/// `source`, breadth-first (rows `w` wide with a blocked border, so every neighbour of an inner
/// cell is an offset away); cells no walk reaches stay unseen.
fn breadth_first(count: &mut [u32], w: usize, source: usize) {
    let offsets = [1, w - 1, w, w + 1].map(|o| o as isize);
    let offsets = [offsets, offsets.map(|o| -o)].concat();
    let (mut frontier, mut next) = (vec![source], Vec::new());
    count[source] = 0;
    let mut k = 0;
    while !frontier.is_empty() {
        k += 1;
        for &c in &frontier {
            for &o in &offsets {
                let n = c.wrapping_add_signed(o);
                if count[n] == UNSEEN {
                    count[n] = k;
                    next.push(n);
                }
            }
        }
        std::mem::swap(&mut frontier, &mut next);
        next.clear();
    }
}

/// Whether the side `p`–`q` of a cell lies in the union of the two disks `pair`, their radii
/// shrunk by [`SHRINK`].
fn side_covered(p: Point, q: Point, pair: &[Disk; 2]) -> bool {
    let d = q - p;
    let len2 = d.norm2();
    // The parameter interval [t0, t1] of the side inside each disk (empty: t0 > t1).
    let inside = |disk: &Disk| {
        let rho = disk.radius - SHRINK;
        let f = p - disk.center;
        let b = f.dot(d) / len2;
        let c = (f.norm2() - rho * rho) / len2;
        let disc = b * b - c;
        if disc < 0.0 {
            (1.0, 0.0)
        } else {
            let s = disc.sqrt();
            (-b - s, -b + s)
        }
    };
    let (a, b) = (inside(&pair[0]), inside(&pair[1]));
    let covers = |x: (Real, Real)| x.0 <= 0.0 && x.1 >= 1.0;
    if covers(a) || covers(b) {
        return true;
    }
    // Two intervals cover [0, 1] when one starts at or before 0, the other ends at or after 1,
    // and they meet.
    let (first, second) = if a.0 <= b.0 { (a, b) } else { (b, a) };
    first.0 <= 0.0 && second.1 >= 1.0 && second.0 <= first.1 && first.0 <= first.1
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Aabb;
    use crate::reference::shortest_path_plain;
    use crate::reference::union_tests::{check_lower_bound, free_point, random_world};
    use crate::sampling::Rng;
    use crate::scenarios::HardMap;
    use crate::world::World;
    use proptest::prelude::*;

    /// The lower-left corner of the cell at index `c` of `l.count`.
    fn corner(l: &Lattice, c: usize) -> Point {
        let w = l.nx + 2;
        let (i, j) = (c % w - 1, c / w - 1);
        l.origin + Point::new(i as Real, j as Real) * l.side
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(1500))]
        /// Never above the true distance, from free points and from the free rims, and
        /// consistent: across any free segment it changes by no more than the segment's length.
        #[test]
        fn the_lattice_bound_is_admissible_and_consistent(kind in 0u8..6, seed in any::<u64>()) {
            let (w, _, g) = random_world(kind, seed);
            if !w.point_free(g) {
                return Ok(());
            }
            let Some(lattice) = Lattice::new(&w, g) else {
                prop_assert!(w.disks().is_empty(), "no lattice for a free goal among disks");
                return Ok(());
            };
            prop_assert_eq!(lattice.bound(g), 0.0);
            let mut rng = Rng::new(seed ^ 0x1a77);
            let short = 2.0 * lattice.side();
            check_lower_bound(&w, g, &mut rng, short, 8, |_, x| lattice.bound(x))?;
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]
        /// A blocked cell holds no free point (checked on a 9 × 9 grid of its points against
        /// the disks themselves).
        #[test]
        fn a_blocked_cell_holds_no_free_point(kind in 0u8..6, seed in any::<u64>()) {
            let (w, _, g) = random_world(kind, seed);
            let Some(lattice) = Lattice::new(&w, g) else { return Ok(()) };
            for (c, &k) in lattice.count.iter().enumerate() {
                if k != BLOCKED || c < lattice.nx + 2 || c % (lattice.nx + 2) == 0
                    || c % (lattice.nx + 2) == lattice.nx + 1 || c / (lattice.nx + 2) > lattice.ny {
                    continue; // open, or the border
                }
                let lo = corner(&lattice, c);
                for a in 0..9 {
                    for b in 0..9 {
                        let p = lo + Point::new(a as Real, b as Real) * (lattice.side / 8.0);
                        let inside = w.disks().iter().any(|d| p.dist(d.center) < d.radius);
                        prop_assert!(inside, "blocked cell at {lo:?} holds the free point {p:?}");
                    }
                }
            }
        }

        /// A side the pair test calls covered is covered (every one of 200 points of it lies in
        /// one of the two shrunk disks), and a side whose points all lie well inside is called
        /// covered.
        #[test]
        fn the_pair_test_covers_what_it_says(c in prop::array::uniform8(-3.0f64..3.0), r in prop::array::uniform2(0.3f64..3.0)) {
            let (p, q) = (Point::new(c[0], c[1]), Point::new(c[2], c[3]));
            prop_assume!(p.dist(q) > 1e-3);
            let pair = [Disk::new(Point::new(c[4], c[5]), r[0]), Disk::new(Point::new(c[6], c[7]), r[1])];
            let within = |x: Point, margin: Real| pair.iter().any(|d| x.dist(d.center) <= d.radius - SHRINK - margin);
            let points = (0..=200).map(|k| p + (q - p) * (k as Real / 200.0));
            if side_covered(p, q, &pair) {
                for x in points {
                    prop_assert!(within(x, -1e-12), "{x:?} is not covered");
                }
            } else {
                // Not covered: some point of the side, found finely enough, lies outside.
                let fine = (0..=20_000).map(|k| p + (q - p) * (k as Real / 20_000.0));
                let outside = fine.clone().any(|x| !within(x, -1e-9));
                let deep = fine.clone().all(|x| within(x, 1e-3));
                prop_assert!(outside || !deep, "a side deep in the disks is called uncovered");
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(600))]
        /// From the start, the rebased lattice is never above the true distance, and the
        /// bound through a disk is never above the shortest path for the disks it touches.
        #[test]
        fn the_start_lattice_and_the_bound_through_a_disk_never_exceed_a_path(
            kind in 0u8..6,
            seed in any::<u64>(),
        ) {
            let (w, s, g) = random_world(kind, seed);
            if !w.point_free(s) || !w.point_free(g) {
                return Ok(());
            }
            let Some(to_goal) = Lattice::new(&w, g) else { return Ok(()) };
            let Some(from_start) = to_goal.rebased(s) else {
                return Err(TestCaseError::fail("a free start in a blocked cell"));
            };
            prop_assert_eq!(from_start.bound(s), 0.0);
            let exact = shortest_path_plain(&w, s, g);
            if exact.ok() {
                for p in &exact.polyline {
                    for d in w.disks() {
                        if (p.dist(d.center) - d.radius).abs() < 1e-7 {
                            let lb = to_goal.through_disk(&from_start, d);
                            prop_assert!(lb <= exact.length + 1e-9,
                                "through {d:?}: {lb} above the path's {}", exact.length);
                        }
                    }
                }
            }
            let mut rng = Rng::new(seed ^ 0x57a7);
            for _ in 0..3 {
                let Some(x) = free_point(&w, &mut rng) else { continue };
                let there = shortest_path_plain(&w, s, x);
                if there.ok() {
                    let h = from_start.bound(x);
                    prop_assert!(h <= there.length + 1e-9, "{h} above {}", there.length);
                }
            }
        }
    }

    #[test]
    fn in_a_maze_the_bound_follows_the_corridors() {
        // Every seed of the maze family: never above the exact distance from the start, and
        // where the optimum winds (over 1.5 times the straight line) the lattice sees at least
        // 60 % of it, where the straight line sees under two thirds.
        let mut winding = 0;
        for seed in 0..4 {
            let sc = HardMap::ALL
                .into_iter()
                .find(|m| m.name() == "maze")
                .expect("the maze family")
                .generate(seed);
            let world = World::new(sc.clone()).expect("a generated map is valid");
            let w = world.disks();
            let lattice = Lattice::new(w, sc.goal).expect("a free goal");
            let exact = shortest_path_plain(w, sc.start, sc.goal).length;
            let h = lattice.bound(sc.start);
            assert!(h <= exact + 1e-9, "seed {seed}: {h} above {exact}");
            if exact > 1.5 * sc.start.dist(sc.goal) {
                winding += 1;
                assert!(h >= 0.6 * exact, "seed {seed}: {h} of {exact}");
            }
        }
        assert!(winding > 0, "no seed winds");
    }

    #[test]
    fn behind_a_wall_the_bound_goes_round_its_end() {
        // A wall of overlapping disks (radius 1, 1.5 apart) across x = 20 from y = 0 to 24; the
        // way round its top end is open.
        let disks: Vec<Disk> = (0..=16)
            .map(|k| Disk::new(Point::new(20.0, 1.5 * k as Real), 1.0))
            .collect();
        let w = DiskWorld::new(
            Aabb::new(Point::new(0.0, 0.0), Point::new(40.0, 30.0)),
            disks,
            0.0,
        );
        let (x, g) = (Point::new(15.0, 5.0), Point::new(25.0, 5.0));
        let lattice = Lattice::new(&w, g).expect("a free goal");
        let h = lattice.bound(x);
        let exact = shortest_path_plain(&w, x, g).length;
        // King moves up from y = 5 to the wall's top (y = 25) and back down: about 40 m, where
        // the straight line is 10 m.
        assert!(h <= exact && h > 36.0, "{h}, exact {exact}");
        // Beside the goal, on its side, the bound is at most the straight line.
        let y = Point::new(27.0, 6.0);
        assert!(lattice.bound(y) <= y.dist(g) + 1e-12);
    }
}
