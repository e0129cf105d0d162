use crate::geometry::Point;
use crate::world::CollisionChecker;

/// Greedy node deletion of §3.4.
///
/// From each anchor (the first is the start), nodes further along the path are selected one
/// by one while the straight line from the anchor to the selected node is free; at the first
/// blocked line, the node selected just before becomes the next anchor (step 3). The pass is
/// repeated on its own output until the number of nodes stops changing (step 4).
///
/// Assumes consecutive points of `path` are joined by free segments (a tree path is); then
/// the result is free too, starts and ends where `path` does and is never longer (triangle
/// inequality). Returns the pruned path and whether anything was removed.
///
/// Cost: O(n²) segment queries in the worst case per pass, O(n) when long shortcuts exist.
pub fn prune<C: CollisionChecker + ?Sized>(checker: &C, path: &[Point]) -> (Vec<Point>, bool) {
    let mut cur: Vec<Point> = path.to_vec();
    let mut changed = false;
    loop {
        let next = prune_pass(checker, &cur);
        if next.len() == cur.len() {
            return (cur, changed);
        }
        changed = true;
        cur = next;
    }
}

fn prune_pass<C: CollisionChecker + ?Sized>(checker: &C, p: &[Point]) -> Vec<Point> {
    if p.len() <= 2 {
        return p.to_vec();
    }
    let mut out = Vec::with_capacity(p.len());
    out.push(p[0]);
    let mut anchor = 0;
    while anchor < p.len() - 1 {
        // Step 3: advance while the anchor sees the selected node.
        let mut j = anchor + 1;
        while j + 1 < p.len() && checker.segment_free(p[anchor], p[j + 1]) {
            j += 1;
        }
        out.push(p[j]);
        anchor = j;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Aabb, Disk};
    use crate::path::polyline_length;
    use crate::world::DiskWorld;

    #[test]
    fn removes_what_is_visible_and_keeps_what_is_not() {
        let bounds = Aabb::new(Point::new(0.0, 0.0), Point::new(20.0, 20.0));
        let w = DiskWorld::new(bounds, vec![Disk::new(Point::new(10.0, 10.0), 2.0)], 0.0);
        // A zig-zag around the disk: must keep one vertex above it.
        let path = [
            Point::new(2.0, 10.0),
            Point::new(4.0, 11.0),
            Point::new(6.0, 12.5),
            Point::new(10.0, 13.0),
            Point::new(14.0, 12.5),
            Point::new(16.0, 11.0),
            Point::new(18.0, 10.0),
        ];
        let (out, changed) = prune(&w, &path);
        assert!(changed);
        assert_eq!(out.first(), path.first());
        assert_eq!(out.last(), path.last());
        assert!(out.len() < path.len() && out.len() >= 3);
        assert!(polyline_length(&out) <= polyline_length(&path));
        for s in out.windows(2) {
            assert!(w.segment_free(s[0], s[1]));
        }
        // In empty space everything goes.
        let empty = DiskWorld::new(bounds, vec![], 0.0);
        let (out, _) = prune(&empty, &path);
        assert_eq!(out, vec![path[0], path[6]]);
    }
}
