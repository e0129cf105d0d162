//! The union graph ([`Graph::Union`], what the planner searches) against the plain tangent
//! graph ([`Graph::Plain`]): the same status and the same length (to 10⁻⁹ relative) on random
//! worlds of every kind that makes the union's boundary differ from the disks' circles (walls,
//! traps, dense fields, mixed radii, touching and nested disks) and on the hard families.

use super::*;
use crate::geometry::{Aabb, Disk};
use crate::sampling::Rng;
use crate::scenarios::HardMap;
use crate::world::World;
use proptest::prelude::*;
use std::f64::consts::TAU;

/// Side of the random worlds, metres.
const W: Real = 40.0;
const H: Real = 30.0;

/// A free point of `w` drawn from `rng` (a few tries).
pub(super) fn free_point(w: &DiskWorld, rng: &mut Rng) -> Option<Point> {
    let b = w.bounds();
    (0..50).map(|_| rng.point_in(b)).find(|&p| w.point_free(p))
}

/// Check a lower bound `bound(disk, x)` on the distance from `x` to `g` in `w` (`disk`: the
/// disk whose circle `x` lies on, if any) against the exact plain-graph distance: never above
/// it from four free points drawn from `rng`, nor from the point of each one's nearest circle
/// (measured from just outside it), and consistent: across `segments` free segments from each
/// point (seven in ten of them within `short` on each axis, the others within 30 m) it changes
/// by no more than the segment's length.
pub(super) fn check_lower_bound(
    w: &DiskWorld,
    g: Point,
    rng: &mut Rng,
    short: Real,
    segments: usize,
    bound: impl Fn(Option<u32>, Point) -> Real,
) -> Result<(), TestCaseError> {
    for _ in 0..4 {
        let Some(x) = free_point(w, rng) else {
            continue;
        };
        let exact = shortest_path_plain(w, x, g);
        let h = bound(None, x);
        if exact.ok() {
            prop_assert!(
                h <= exact.length + 1e-9,
                "bound {h} above the distance {}",
                exact.length
            );
        }
        // The point of the circle of x's nearest disk, and a point just outside it.
        if let Some((i, d)) = w.disks().iter().enumerate().min_by(|a, b| {
            (a.1.center.dist(x) - a.1.radius).total_cmp(&(b.1.center.dist(x) - b.1.radius))
        }) {
            let n = (x - d.center) * (1.0 / x.dist(d.center));
            let on = d.center + n * d.radius;
            let out = d.center + n * (d.radius + 1e-7);
            if w.point_free(out) {
                let exact = shortest_path_plain(w, out, g);
                if exact.ok() {
                    let h = bound(Some(i as u32), on);
                    prop_assert!(
                        h <= exact.length + 1e-7 + 1e-9,
                        "rim bound {h} above {}",
                        exact.length
                    );
                }
            }
        }
        for _ in 0..segments {
            let reach = if rng.unit() < 0.7 { short } else { 30.0 };
            let y = x + Point::new(rng.range(-reach, reach), rng.range(-reach, reach));
            if w.point_free(y) && w.segment_free(x, y) {
                let (hx, hy) = (bound(None, x), bound(None, y));
                let len = x.dist(y);
                prop_assert!(
                    hx <= len + hy + 1e-9 && hy <= len + hx + 1e-9,
                    "h {hx} and {hy} across a free segment of {len}"
                );
            }
        }
    }
    Ok(())
}

/// A world of kind `kind` drawn from `seed`: 0 scattered disks of mixed radii, 1 walls of
/// overlapping disks with gaps, 2 a C-shaped trap, 3 a dense field of small disks, 4 chains of
/// touching disks and disks nested in others, 5 all of them at once.
pub(super) fn random_world(kind: u8, seed: u64) -> (DiskWorld, Point, Point) {
    let mut rng = Rng::new(seed);
    let area = Aabb::new(Point::new(-2.0, -2.0), Point::new(W + 2.0, H + 2.0));
    let mut disks = Vec::new();
    let mut start = None;
    let k = if kind == 5 { 0..5 } else { kind..kind + 1 };
    for kind in k {
        match kind {
            0 => {
                let n = (rng.next_u64() % 25) as usize;
                disks.extend(rng.disks(n, area, (0.2, 5.0)));
            }
            1 => {
                for _ in 0..1 + rng.next_u64() % 3 {
                    let x = rng.range(5.0, W - 5.0);
                    let r = rng.range(0.5, 2.0);
                    let step = r * rng.range(0.6, 2.0);
                    let gap = rng.range(0.0, H);
                    let half = rng.range(0.0, 3.0);
                    let tilt = rng.range(-0.3, 0.3);
                    let mut y = -r;
                    while y <= H + r {
                        if (y - gap).abs() > half {
                            disks.push(Disk::new(Point::new(x + tilt * (y - H / 2.0), y), r));
                        }
                        y += step;
                    }
                }
            }
            2 => {
                let c = Point::new(rng.range(5.0, W - 5.0), rng.range(5.0, H - 5.0));
                if rng.unit() < 0.5 {
                    start = Some(c);
                }
                let radius = rng.range(3.0, 9.0);
                let r = rng.range(0.5, 1.5);
                let open = rng.range(0.1, 1.2);
                let facing = rng.range(0.0, TAU);
                let mut a = facing + open;
                while a < facing + TAU - open {
                    disks.push(Disk::new(c + Point::new(a.cos(), a.sin()) * radius, r));
                    a += rng.range(0.8, 1.9) * r / radius;
                }
            }
            3 => {
                let n = 30 + (rng.next_u64() % 90) as usize;
                disks.extend(rng.disks(n, area, (0.2, 1.2)));
            }
            _ => {
                for _ in 0..1 + rng.next_u64() % 4 {
                    let mut at = rng.point_in(area);
                    let mut r = rng.range(0.3, 3.0);
                    let along = if rng.unit() < 0.5 {
                        Point::new(1.0, 0.0)
                    } else {
                        Point::new(0.0, 1.0)
                    };
                    for _ in 0..2 + rng.next_u64() % 5 {
                        disks.push(Disk::new(at, r));
                        if rng.unit() < 0.3 {
                            disks.push(Disk::new(at, r * rng.range(0.2, 1.0)));
                        }
                        let next = rng.range(0.3, 3.0);
                        at += along * (r + next);
                        r = next;
                    }
                }
            }
        }
    }
    let b = Aabb::new(Point::new(0.0, 0.0), Point::new(W, H));
    let w = DiskWorld::new(b, disks, 0.0);
    // Free ends where a few draws find them (the rest test the invalid statuses).
    let free_point = |rng: &mut Rng| {
        let mut p = rng.point_in(b);
        for _ in 0..20 {
            if w.point_free(p) {
                break;
            }
            p = rng.point_in(b);
        }
        p
    };
    let s = start.unwrap_or_else(|| free_point(&mut rng));
    let g = free_point(&mut rng);
    (w, s, g)
}

fn same(w: &DiskWorld, s: Point, g: Point) -> Result<(), String> {
    let (union, plain) = (shortest_path(w, s, g), shortest_path_plain(w, s, g));
    if union.status != plain.status {
        return Err(format!(
            "status {:?}, plain {:?}",
            union.status, plain.status
        ));
    }
    if union.ok() && (union.length - plain.length).abs() > 1e-9 * plain.length.max(1.0) {
        return Err(format!("length {}, plain {}", union.length, plain.length));
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]
    #[test]
    fn the_union_graph_finds_the_plain_graphs_lengths(kind in 0u8..6, seed in any::<u64>()) {
        let (w, s, g) = random_world(kind, seed);
        prop_assert_eq!(same(&w, s, g), Ok(()));
    }
}

#[test]
fn the_union_graph_finds_the_plain_graphs_lengths_on_the_hard_maps() {
    for map in HardMap::ALL {
        for seed in 0..4 {
            let sc = map.generate(seed);
            let w = World::new(sc.clone()).expect("a generated map is valid");
            let r = same(w.disks(), sc.start, sc.goal);
            assert_eq!(r, Ok(()), "{} seed {seed}", map.name());
        }
    }
}

#[test]
fn a_straight_wall_keeps_its_end_disks_and_a_ring_its_outer_face() {
    // A wall of 11 overlapping disks across x = 20 (y = 5 .. 25), start and goal either side.
    let wall: Vec<Disk> = (0..11)
        .map(|k| Disk::new(Point::new(20.0, 5.0 + 2.0 * k as Real), 1.5))
        .collect();
    let w = DiskWorld::new(Aabb::new(Point::new(0.0, 0.0), Point::new(W, H)), wall, 0.0);
    let (s, g) = (Point::new(5.0, 15.0), Point::new(35.0, 15.0));
    let recessed: Vec<bool> = (0..11)
        .map(|k| super::pocket::recessed(&w, &super::rim::Rim::new(&w, k), s, g))
        .collect();
    assert_eq!(
        recessed,
        [vec![false], vec![true; 9], vec![false]].concat(),
        "only the end disks stay"
    );
    assert_eq!(same(&w, s, g), Ok(()));
    // A ring of overlapping disks round the start: every disk keeps its outer face.
    let c = Point::new(20.0, 15.0);
    let ring: Vec<Disk> = (0..24)
        .map(|k| {
            let a = TAU * k as Real / 24.0;
            Disk::new(c + Point::new(a.cos(), a.sin()) * 8.0, 1.5)
        })
        .collect();
    let w = DiskWorld::new(Aabb::new(Point::new(0.0, 0.0), Point::new(W, H)), ring, 0.0);
    assert!((0..24).all(|k| !super::pocket::recessed(&w, &super::rim::Rim::new(&w, k), c, g)));
}
