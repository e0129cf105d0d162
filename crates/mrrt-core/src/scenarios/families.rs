//! The generators of the hard families beyond the first four ([`HardMap`]): walls with narrow
//! gaps, nested traps, mazes, corridors with near-equal alternatives, walls of about 500
//! disks, and paper-style maps drawn with a varying size, start and goal. Each draws from its
//! own stream (the seed mixed with a constant), in [0, 100]², with the paper's 120 static and
//! 4 other mobile nodes.

use super::{assemble, HardMap};
use crate::geometry::{Point, Real};
use crate::reference::shortest_path;
use crate::sampling::Rng;
use crate::world::{ObstacleSpec, Scenario, World, DEFAULT_MOBILE_RADIUS, DEFAULT_STATIC_RADIUS};
use std::collections::BTreeSet;
use std::f64::consts::TAU;

/// Side of the workspace, metres.
const SIDE: Real = 100.0;

/// How close (metres) a node of one of these families may come to an obstacle, surface to
/// surface: more than the robot's diameter, so no node closes a gap the obstacles leave open.
const NODE_CLEARANCE: Real = 4.0 * DEFAULT_MOBILE_RADIUS + 0.4;

/// A uniform integer in `lo..=hi`.
fn pick(rng: &mut Rng, lo: u64, hi: u64) -> u64 {
    lo + rng.next_u64() % (hi - lo + 1)
}

fn circle(center: Point, radius: Real) -> ObstacleSpec {
    ObstacleSpec::Circle { center, radius }
}

/// Start, goal and obstacles of a map.
pub(super) type Layout = (Point, Point, Vec<ObstacleSpec>);

/// The stream of these families for `seed`.
fn stream(seed: u64) -> Rng {
    Rng::new(seed ^ 0x6661_6d69_6c69_6573)
}

/// Map `map` drawn by `draw` from its stream for `seed`, then its nodes
/// ([`nodes`]).
pub(super) fn drawn(map: &HardMap, seed: u64, draw: fn(&mut Rng) -> Layout) -> Scenario {
    let mut rng = stream(seed);
    let (start, goal, obstacles) = draw(&mut rng);
    let statics = nodes(
        &mut rng,
        120,
        DEFAULT_STATIC_RADIUS,
        &obstacles,
        start,
        goal,
    );
    let mobiles = nodes(&mut rng, 4, DEFAULT_MOBILE_RADIUS, &obstacles, start, goal);
    assemble(
        format!("{}-seed{seed}", map.name()),
        SIDE,
        obstacles,
        statics,
        mobiles,
        start,
        goal,
    )
}

/// `gaps` ([`WallSpec::GAPS`]).
pub(super) fn gaps(rng: &mut Rng) -> Layout {
    gapped_walls(rng, &WallSpec::GAPS)
}

/// `walls500` ([`WallSpec::FIVE_HUNDRED`]).
pub(super) fn walls500(rng: &mut Rng) -> Layout {
    gapped_walls(rng, &WallSpec::FIVE_HUNDRED)
}

/// `n` nodes of radius `r`, uniform, each more than [`NODE_CLEARANCE`] from every obstacle
/// and 1 m clear of the start and goal (after inflation).
fn nodes(
    rng: &mut Rng,
    n: usize,
    r: Real,
    obstacles: &[ObstacleSpec],
    start: Point,
    goal: Point,
) -> Vec<Point> {
    let rr = DEFAULT_MOBILE_RADIUS;
    let mut v = Vec::with_capacity(n);
    while v.len() < n {
        let c = Point::new(rng.range(0.0, SIDE), rng.range(0.0, SIDE));
        let free = c.dist(start) > r + rr + 1.0
            && c.dist(goal) > r + rr + 1.0
            && obstacles.iter().all(|o| match o {
                ObstacleSpec::Circle { center, radius } => {
                    c.dist(*center) > radius + r + NODE_CLEARANCE
                }
            });
        if free {
            v.push(c);
        }
    }
    v
}

/// How a family of walls across the start–goal line is drawn.
struct WallSpec {
    /// Fewest and most walls.
    walls: (u64, u64),
    /// Disk radius, metres.
    radius: Real,
    /// Distance between neighbouring disk centres along a wall, metres.
    step: Real,
    /// Range of a gap's half-width, metres: the disks whose centres lie closer than it to the
    /// gap's centre are left out.
    half_width: (Real, Real),
    /// Accepted range of the estimated optimum over the straight line.
    ratio: (Real, Real),
}

impl WallSpec {
    /// `gaps`: 3–6 walls of disks of radius 1.5 m, 2 m apart.
    const GAPS: WallSpec = WallSpec {
        walls: (3, 6),
        radius: 1.5,
        step: 2.0,
        half_width: (2.2, 3.2),
        ratio: (1.19, 1.39),
    };
    /// `walls500`: 5 walls of disks of radius 0.8 m, 1 m apart (about 500 disks).
    const FIVE_HUNDRED: WallSpec = WallSpec {
        walls: (5, 5),
        radius: 0.8,
        step: 1.0,
        half_width: (1.6, 2.4),
        ratio: (1.19, 1.39),
    };
}

/// Walls across the line from (5, 50) to (95, 50), evenly spaced from x = 20 to x = 80, each
/// from y = 0 to y = 100 with one or two gaps (at least 15 m apart); the gaps are redrawn
/// until the shortest path through the gap openings (walls as lines) is within `spec.ratio`
/// of the straight line.
fn gapped_walls(rng: &mut Rng, spec: &WallSpec) -> Layout {
    let (start, goal) = (Point::new(5.0, 50.0), Point::new(95.0, 50.0));
    let k = pick(rng, spec.walls.0, spec.walls.1) as usize;
    let xs: Vec<Real> = (0..k)
        .map(|i| 20.0 + 60.0 * i as Real / (k - 1) as Real)
        .collect();
    let ys: Vec<Real> = (0..)
        .map(|i| i as Real * spec.step)
        .take_while(|&y| y <= SIDE + 1e-9)
        .collect();
    let grown = spec.radius + DEFAULT_MOBILE_RADIUS;
    loop {
        // Per wall: the gaps (centre, half-width) and their free openings after inflation.
        let mut walls: Vec<Vec<(Real, Real)>> = Vec::with_capacity(k);
        for _ in 0..k {
            let mut gaps = vec![(
                rng.range(8.0, 92.0),
                rng.range(spec.half_width.0, spec.half_width.1),
            )];
            if rng.unit() < 0.5 {
                let g = rng.range(8.0, 92.0);
                if (g - gaps[0].0).abs() >= 15.0 {
                    gaps.push((g, rng.range(spec.half_width.0, spec.half_width.1)));
                }
            }
            walls.push(gaps);
        }
        let kept = |y: Real, gaps: &[(Real, Real)]| gaps.iter().all(|&(g, h)| (y - g).abs() > h);
        let openings: Vec<Vec<(Real, Real)>> = walls
            .iter()
            .map(|gaps| {
                gaps.iter()
                    .map(|&(g, _)| {
                        let below = ys.iter().rev().find(|&&y| y < g && kept(y, gaps));
                        let above = ys.iter().find(|&&y| y > g && kept(y, gaps));
                        (
                            below.map_or(0.0, |y| y + grown),
                            above.map_or(SIDE, |y| y - grown),
                        )
                    })
                    .collect()
            })
            .collect();
        let best = through_windows(start, goal, &xs, &openings);
        let ratio = best / start.dist(goal);
        if ratio >= spec.ratio.0 && ratio <= spec.ratio.1 {
            let mut obstacles = Vec::new();
            for (x, gaps) in xs.iter().zip(&walls) {
                for &y in &ys {
                    if kept(y, gaps) {
                        obstacles.push(circle(Point::new(*x, y), spec.radius));
                    }
                }
            }
            return (start, goal, obstacles);
        }
    }
}

/// The shortest polyline from `start` to `goal` crossing each vertical line `xs[i]` inside one
/// of its windows `(lo, hi)`: every choice of windows, each point clamped to its window in
/// turn until the length settles (the length is convex in the points).
fn through_windows(start: Point, goal: Point, xs: &[Real], windows: &[Vec<(Real, Real)>]) -> Real {
    let mut best = Real::INFINITY;
    let choices: usize = windows.iter().map(Vec::len).product();
    for mut c in 0..choices {
        let win: Vec<(Real, Real)> = windows
            .iter()
            .map(|w| {
                let pick = w[c % w.len()];
                c /= w.len();
                pick
            })
            .collect();
        let mut ys: Vec<Real> = win.iter().map(|&(lo, hi)| 0.5 * (lo + hi)).collect();
        for _ in 0..200 {
            for i in 0..xs.len() {
                let (pa, pb) = (
                    if i == 0 {
                        start
                    } else {
                        Point::new(xs[i - 1], ys[i - 1])
                    },
                    if i + 1 == xs.len() {
                        goal
                    } else {
                        Point::new(xs[i + 1], ys[i + 1])
                    },
                );
                // The point of the line x = xs[i] on the segment pa–pb, clamped to the window.
                let t = (xs[i] - pa.x) / (pb.x - pa.x);
                let y = pa.y + t * (pb.y - pa.y);
                ys[i] = y.clamp(win[i].0, win[i].1);
            }
        }
        let mut at = start;
        let mut len = 0.0;
        for (x, y) in xs.iter().zip(&ys) {
            let p = Point::new(*x, *y);
            len += at.dist(p);
            at = p;
        }
        best = best.min(len + at.dist(goal));
    }
    best
}

/// C-shaped rings of overlapping disks (radius 1 m, 1.4 m apart along the ring) around the
/// start (20, 50), the goal (80, 50) or both: 2 or 3 concentric rings each, the innermost of
/// radius 5.5–7 m and each next one 4.5–5.5 m larger, every ring open on an arc of half-angle
/// 22°–45° facing a uniform direction at least 90° away from the opening of the ring inside it.
pub(super) fn nested(rng: &mut Rng) -> Layout {
    let (start, goal) = (Point::new(20.0, 50.0), Point::new(80.0, 50.0));
    let around: &[Point] = match pick(rng, 0, 2) {
        0 => &[start],
        1 => &[goal],
        _ => &[start, goal],
    };
    let mut obstacles = Vec::new();
    for &c in around {
        let rings = pick(rng, 2, 3);
        let mut radius = rng.range(5.5, 7.0);
        let mut facing = rng.range(0.0, TAU);
        for _ in 0..rings {
            let open = rng.range(22.0, 45.0).to_radians();
            let mut a = facing + open;
            while a <= facing + TAU - open + 1e-9 {
                obstacles.push(circle(c + Point::new(a.cos(), a.sin()) * radius, 1.0));
                a += 1.4 / radius;
            }
            radius += rng.range(4.5, 5.5);
            facing += rng.range(0.25, 0.75) * TAU;
        }
    }
    (start, goal, obstacles)
}

/// A maze of 8 × 8 cells of 12.5 m: the walls between cells are rows of overlapping disks
/// (radius 1 m, 1.5625 m apart, one at every lattice point of a wall); a random depth-first
/// search opens a spanning tree of passages and a further 10% of the remaining inner walls are
/// opened for loops. The start is the centre of a uniform cell of the left column, the goal
/// of one of the right column.
pub(super) fn maze(rng: &mut Rng) -> Layout {
    const N: usize = 8;
    const STEPS: usize = 8; // lattice steps per cell side
    let cell = SIDE / N as Real;
    // open_right[x][y]: the wall between (x, y) and (x + 1, y) is open; open_up likewise.
    let mut open_right = [[false; N]; N];
    let mut open_up = [[false; N]; N];
    let mut seen = [[false; N]; N];
    let mut stack = vec![(
        pick(rng, 0, N as u64 - 1) as usize,
        pick(rng, 0, N as u64 - 1) as usize,
    )];
    seen[stack[0].0][stack[0].1] = true;
    while let Some(&(x, y)) = stack.last() {
        let mut next = Vec::with_capacity(4);
        if x > 0 && !seen[x - 1][y] {
            next.push((x - 1, y));
        }
        if x + 1 < N && !seen[x + 1][y] {
            next.push((x + 1, y));
        }
        if y > 0 && !seen[x][y - 1] {
            next.push((x, y - 1));
        }
        if y + 1 < N && !seen[x][y + 1] {
            next.push((x, y + 1));
        }
        if next.is_empty() {
            stack.pop();
            continue;
        }
        let (nx, ny) = next[pick(rng, 0, next.len() as u64 - 1) as usize];
        if nx != x {
            open_right[x.min(nx)][y] = true;
        } else {
            open_up[x][y.min(ny)] = true;
        }
        seen[nx][ny] = true;
        stack.push((nx, ny));
    }
    for x in 0..N {
        for y in 0..N {
            if x + 1 < N && !open_right[x][y] && rng.unit() < 0.1 {
                open_right[x][y] = true;
            }
            if y + 1 < N && !open_up[x][y] && rng.unit() < 0.1 {
                open_up[x][y] = true;
            }
        }
    }
    // Lattice points of the closed inner walls, each once.
    let mut lattice = BTreeSet::new();
    for x in 0..N {
        for y in 0..N {
            if x + 1 < N && !open_right[x][y] {
                for s in 0..=STEPS {
                    lattice.insert(((x + 1) * STEPS, y * STEPS + s));
                }
            }
            if y + 1 < N && !open_up[x][y] {
                for s in 0..=STEPS {
                    lattice.insert((x * STEPS + s, (y + 1) * STEPS));
                }
            }
        }
    }
    let unit = cell / STEPS as Real;
    let obstacles = lattice
        .into_iter()
        .map(|(i, j)| circle(Point::new(i as Real * unit, j as Real * unit), 1.0))
        .collect();
    let centre =
        |x: usize, y: usize| Point::new((x as Real + 0.5) * cell, (y as Real + 0.5) * cell);
    let start = centre(0, pick(rng, 0, N as u64 - 1) as usize);
    let goal = centre(N - 1, pick(rng, 0, N as u64 - 1) as usize);
    (start, goal, obstacles)
}

/// 4–7 walls across the line from (5, 50) to (95, 50), evenly spaced from x = 20 to x = 80, of
/// disks of radius 1.2 m, 1.6 m apart, each with 4 or 6 gaps placed symmetrically about the
/// line (`50 ± (j + ½) s`, spacing s uniform 7–10 m per map, each gap moved by up to 0.4 m):
/// every wall offers two nearly equal ways past the line, so there are 2^walls nearly equal
/// corridors from start to goal.
pub(super) fn corridors(rng: &mut Rng) -> Layout {
    let (start, goal) = (Point::new(5.0, 50.0), Point::new(95.0, 50.0));
    let k = pick(rng, 4, 7) as usize;
    let s = rng.range(7.0, 10.0);
    let mut obstacles = Vec::new();
    for i in 0..k {
        let x = 20.0 + 60.0 * i as Real / (k - 1) as Real;
        let pairs = pick(rng, 2, 3) as i32;
        let gaps: Vec<Real> = (-pairs..pairs)
            .map(|j| 50.0 + (j as Real + 0.5) * s + rng.range(-0.4, 0.4))
            .collect();
        let mut y = 0.0;
        while y <= SIDE + 1e-9 {
            if gaps.iter().all(|g| (y - g).abs() > 2.0) {
                obstacles.push(circle(Point::new(x, y), 1.2));
            }
            y += 1.6;
        }
    }
    (start, goal, obstacles)
}

/// The 8 places a `scatter` map's start and goal are drawn from: the corners and the middles
/// of the edges, 5 m in, counter-clockwise from the lower left.
const ANCHORS: [(Real, Real); 8] = [
    (5.0, 5.0),
    (50.0, 5.0),
    (95.0, 5.0),
    (95.0, 50.0),
    (95.0, 95.0),
    (50.0, 95.0),
    (5.0, 95.0),
    (5.0, 50.0),
];

/// A paper-style map drawn independently of the paper's: 20–100 obstacles of radius 1–3 m
/// uniform in the workspace, the start at one of the [`ANCHORS`] and the goal at one of the
/// three across from it, each moved by up to 10 m along its edge (corners stay); obstacles and
/// nodes clear the start and goal by 1 m (after inflation) as in the paper's maps, and the
/// whole map is redrawn while the exact planner finds no path.
pub(super) fn scatter(seed: u64) -> Scenario {
    let rng = &mut stream(seed);
    let rr = DEFAULT_MOBILE_RADIUS;
    loop {
        let n = pick(rng, 20, 100) as usize;
        let a = pick(rng, 0, 7) as usize;
        let b = (a + pick(rng, 3, 5) as usize) % 8;
        let mut place = |i: usize| {
            let (x, y) = ANCHORS[i];
            let shift = rng.range(-10.0, 10.0);
            match i % 4 {
                1 => Point::new(x + shift, y),
                3 => Point::new(x, y + shift),
                _ => Point::new(x, y),
            }
        };
        let (start, goal) = (place(a), place(b));
        let clear = |c: Point, r: Real| c.dist(start) > r + rr + 1.0 && c.dist(goal) > r + rr + 1.0;
        let mut obstacles = Vec::with_capacity(n);
        while obstacles.len() < n {
            let r = rng.range(1.0, 3.0);
            let c = Point::new(rng.range(0.0, SIDE), rng.range(0.0, SIDE));
            if clear(c, r) {
                obstacles.push(circle(c, r));
            }
        }
        let mut nodes = |n: usize, r: Real| {
            let mut v = Vec::with_capacity(n);
            while v.len() < n {
                let c = Point::new(rng.range(0.0, SIDE), rng.range(0.0, SIDE));
                if clear(c, r) {
                    v.push(c);
                }
            }
            v
        };
        let statics = nodes(120, DEFAULT_STATIC_RADIUS);
        let mobiles = nodes(4, DEFAULT_MOBILE_RADIUS);
        let s = assemble(
            format!("scatter-seed{seed}"),
            SIDE,
            obstacles,
            statics,
            mobiles,
            start,
            goal,
        );
        let reachable = World::new(s.clone())
            .map(|w| shortest_path(w.disks(), start, goal).ok())
            .unwrap_or(false);
        if reachable {
            return s;
        }
    }
}
