//! The default dynamic scenarios: a built-in map plus seeded moving obstacles.

use super::Builtin;
use crate::geometry::{Point, Real, Segment};
use crate::sampling::Rng;
use crate::world::{MovingObstacleSpec, Scenario, DEFAULT_MOBILE_RADIUS};

/// The most moving obstacles a drawn scenario may ask for.
pub const MAX_MOVING: usize = 1000;

/// How the moving obstacles of a dynamic scenario are drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicMap {
    /// Number of moving obstacles.
    pub n_moving: usize,
    /// Largest obstacle speed, m/s (each draws its speed uniformly in [0.3, 1] of it).
    pub max_speed: Real,
}

impl DynamicMap {
    /// `dynamic`: 10 moving obstacles up to the node's own speed (1 m/s).
    pub const DEFAULT: DynamicMap = DynamicMap {
        n_moving: 10,
        max_speed: 1.0,
    };

    /// Add the moving obstacles to `base`, drawn with `seed`. Radii are uniform in 0.3–1 m;
    /// even-numbered obstacles move at constant velocity (a uniform direction) and reflect at
    /// the walls, odd-numbered ones run a closed loop of 3 or 4 waypoints within 20 m (per
    /// axis) of a uniform first one. Nothing starts within `r + 0.2 + 3` m of the start or the
    /// goal, and no loop passes within `r + 0.2 + 1` m of them (a constant-velocity obstacle may
    /// cross them later).
    pub fn add_to(&self, mut base: Scenario, seed: u64) -> Scenario {
        let mut rng = Rng::new(seed ^ 0x6479_6e61_6d69_6373);
        let ws = base.workspace();
        let (start, goal) = (base.start, base.goal);
        let rr = DEFAULT_MOBILE_RADIUS;
        let mut tries = 0usize;
        while base.moving_obstacles.len() < self.n_moving && tries < 100_000 * self.n_moving.max(1)
        {
            tries += 1;
            let r = rng.range(0.3, 1.0);
            // A hair inside, so that the file's decimal numbers read back inside too.
            let inside = ws.inflate(-r - 1e-9);
            let pick = |rng: &mut Rng| {
                Point::new(
                    rng.range(inside.min.x, inside.max.x),
                    rng.range(inside.min.y, inside.max.y),
                )
            };
            let speed = self.max_speed * rng.range(0.3, 1.0);
            let c = pick(&mut rng);
            if c.dist(start) < r + rr + 3.0 || c.dist(goal) < r + rr + 3.0 {
                continue;
            }
            let spec = if base.moving_obstacles.len() % 2 == 0 {
                let a = rng.range(0.0, std::f64::consts::TAU);
                MovingObstacleSpec {
                    radius: r,
                    center: Some(c),
                    velocity: Some(Point::new(a.cos(), a.sin()) * speed),
                    waypoints: None,
                    speed: None,
                }
            } else {
                let n = if rng.unit() < 0.5 { 3 } else { 4 };
                let mut w = vec![c];
                while w.len() < n {
                    let p = c + Point::new(rng.range(-20.0, 20.0), rng.range(-20.0, 20.0));
                    w.push(Point::new(
                        p.x.clamp(inside.min.x, inside.max.x),
                        p.y.clamp(inside.min.y, inside.max.y),
                    ));
                }
                let mut closed = w.clone();
                closed.push(w[0]);
                let near = closed.windows(2).any(|e| {
                    let s = Segment::new(e[0], e[1]);
                    s.dist_to_point(start) < r + rr + 1.0 || s.dist_to_point(goal) < r + rr + 1.0
                });
                if near || w.iter().all(|p| *p == w[0]) {
                    continue;
                }
                MovingObstacleSpec {
                    radius: r,
                    center: None,
                    velocity: None,
                    waypoints: Some(w),
                    speed: Some(speed),
                }
            };
            base.moving_obstacles.push(spec);
        }
        if let Some(name) = &mut base.name {
            *name = format!("{name}-{}moving", base.moving_obstacles.len());
        }
        base
    }
}

/// A built-in map (any name [`Builtin::by_name`] knows that is not itself dynamic) plus
/// `n_moving` moving obstacles of speed up to `max_speed`, drawn with `seed`.
pub fn dynamic_scenario(
    map: &str,
    n_moving: usize,
    max_speed: Real,
    seed: u64,
) -> Result<Scenario, String> {
    if n_moving > MAX_MOVING {
        return Err(format!(
            "n_moving: must be at most {MAX_MOVING}, got {n_moving}"
        ));
    }
    if !(max_speed > 0.0 && max_speed <= crate::world::MAX_MAGNITUDE) {
        return Err(format!(
            "max_speed: must be a number in (0, {:e}] m/s, got {max_speed}",
            crate::world::MAX_MAGNITUDE
        ));
    }
    let base = match Builtin::by_name(map).map_err(|e| format!("map: {e}"))? {
        Builtin::Dynamic(base, _) => Builtin::Paper(base),
        other => other,
    };
    Ok(DynamicMap {
        n_moving,
        max_speed,
    }
    .add_to(base.generate(seed), seed))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamic::MovingObstacle;
    use crate::world::World;

    #[test]
    fn dynamic_scenarios_are_valid_seeded_and_clear_of_the_start() {
        for seed in 0..5 {
            for (map, n) in [("low_density", 5), ("hundred", 50)] {
                let s = dynamic_scenario(map, n, 1.0, seed).unwrap();
                assert_eq!(s, dynamic_scenario(map, n, 1.0, seed).unwrap());
                assert_eq!(s.moving_obstacles.len(), n);
                let text = serde_json::to_string(&s).unwrap();
                let back = Scenario::from_json_str(&text).unwrap();
                assert!(World::new(back).is_ok());
                for o in MovingObstacle::all(&s) {
                    assert!(o.position(0.0).dist(s.start) > o.radius + 0.2 + 3.0);
                    assert!(o.max_speed <= 1.0);
                }
            }
        }
        let d = Builtin::by_name("dynamic").unwrap().generate(3);
        assert_eq!(d.moving_obstacles.len(), DynamicMap::DEFAULT.n_moving);
        assert!(dynamic_scenario("nope", 3, 1.0, 0).is_err());
        assert!(dynamic_scenario("low_density", 3, 0.0, 0).is_err());
    }
}
