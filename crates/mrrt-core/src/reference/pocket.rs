//! Disks no shortest path needs: those whose free boundary lies in pockets of the union.
//!
//! Let a free arc F of disk A run from where neighbour N₁ covers A's circle to where N₂ does
//! (N₁ ≠ N₂, both overlapping A), and let H be the convex hull of N₁ ∪ N₂, bounded by the two
//! outer bitangent segments L and L' of N₁ and N₂ and arcs of their circles. Suppose F lies in
//! H, both L and L' are free and inside the bounds, and neither the start nor the goal lies in
//! H. A path can enter the interior of H only across L or L' (elsewhere the interior of H is
//! the interior of N₁ or N₂ near its boundary), and the chain N₁ ∪ A ∪ N₂, which meets both
//! circle arcs of H's boundary, separates the side of L from the side of L'. So a path that
//! touches F inside H enters and leaves H across the same bitangent, and the free chord along
//! that bitangent between the two crossings is shorter, unless the path is that chord; where F
//! touches L itself, the path along L passes A without turning on it. No shortest path needs A
//! when every free arc of A is such an arc: the search leaves A out of its tangent graph (A is
//! still an obstacle). A straight wall of equal overlapping disks keeps only its two end disks.

use super::rim::{diamond, FreeArc, Rim, PERIOD};
use super::tangent::{tangent, Turn};
use super::{segment_enters, TOLERANCE};
use crate::geometry::{Point, Real, Segment};
use crate::world::{CollisionChecker, DiskWorld};
use std::ops::ControlFlow;

/// Whether no shortest path from `start` to `goal` needs the disk of `rim`: part of its circle
/// is blocked and every free arc of it lies in a pocket between its two neighbours (see the
/// module doc). O(arcs × cells crossed by the bitangents).
pub(crate) fn recessed(world: &DiskWorld, rim: &Rim, start: Point, goal: Point) -> bool {
    rim.is_blocked()
        && rim
            .free_arcs()
            .iter()
            .all(|arc| in_pocket(world, rim, arc, start, goal))
}

fn in_pocket(world: &DiskWorld, rim: &Rim, arc: &FreeArc, start: Point, goal: Point) -> bool {
    let (Some(i), Some(j)) = (arc.from.0, arc.to.0) else {
        return false;
    };
    if i == j {
        return false;
    }
    let (n1, n2) = (world.disks()[i as usize], world.disks()[j as usize]);
    // Neither end in H (H lies within max(r₁, r₂) of the segment between the centres).
    let centres = Segment::new(n1.center, n2.center);
    let reach = n1.radius.max(n2.radius) + TOLERANCE;
    if [start, goal]
        .iter()
        .any(|&p| centres.dist2_to_point(p) <= reach * reach)
    {
        return false;
    }
    // The two outer bitangents, free and in the bounds.
    let bounds = world.bounds().inflate(TOLERANCE);
    let mut corners = Vec::with_capacity(2);
    for turn in Turn::BOTH {
        let Some(t) = tangent(n1.center, n1.radius, turn, n2.center, n2.radius, turn) else {
            return false;
        };
        if !bounds.contains(t.from) || !bounds.contains(t.to) || !clear(world, t.from, t.to, [i, j])
        {
            return false;
        }
        corners.push((t.from, t.to));
    }
    // F within the quadrilateral of the bitangents' ends (so within H), to rounding.
    let quad = [corners[0].0, corners[0].1, corners[1].1, corners[1].0];
    let area: Real = (0..4).map(|k| quad[k].cross(quad[(k + 1) % 4])).sum();
    if area == 0.0 {
        return false;
    }
    (0..4).all(|k| {
        let (a, b) = (quad[k], quad[(k + 1) % 4]);
        let Some(edge) = (b - a).normalized() else {
            return true; // a zero edge (the bitangents meet) bounds nothing
        };
        // The outward normal: right of the edge for a counter-clockwise quadrilateral.
        let out = if area > 0.0 {
            -edge.perp()
        } else {
            edge.perp()
        };
        support(rim, arc, out) <= out.dot(a) + 1e-10
    })
}

/// The largest `u · x` over the points x of the arc `arc` of `rim` (u a unit vector).
fn support(rim: &Rim, arc: &FreeArc, u: Point) -> Real {
    let (from, to) = (arc.from.1, arc.to.1);
    let (a, b, w) = (diamond(from), diamond(to), diamond(u));
    if (w - a).rem_euclid(PERIOD) <= (b - a).rem_euclid(PERIOD) {
        u.dot(rim.center) + rim.radius
    } else {
        u.dot(rim.center) + rim.radius * u.dot(from).max(u.dot(to))
    }
}

/// Whether the segment `a`–`b` enters no disk but `skip` deeper than the tolerance.
fn clear(world: &DiskWorld, a: Point, b: Point, skip: [u32; 2]) -> bool {
    let s = Segment::new(a, b);
    let disks = world.disks();
    world
        .visit_near_segment(a, b, |id| {
            if !skip.contains(&id) && segment_enters(&s, &disks[id as usize]) {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        })
        .is_continue()
}
