//! The search tree: nodes, parents, and an incremental k-d tree for nearest-neighbour queries.

use crate::geometry::{Point, Real};

const NONE: u32 = u32::MAX;

/// A rooted tree of free configurations, each joined to its parent by a free segment.
///
/// Nearest-neighbour queries use an incremental 2-d tree built in insertion order; RRT inserts
/// points in random order, so the tree stays shallow (expected O(log n) per insertion and per
/// query), and nothing is rebuilt when the tree grows across rounds.
#[derive(Clone, Debug)]
pub struct Tree {
    points: Vec<Point>,
    parents: Vec<u32>,
    children: Vec<[u32; 2]>,
}

impl Tree {
    /// A tree holding only `root`.
    pub fn new(root: Point) -> Self {
        Self { points: vec![root], parents: vec![NONE], children: vec![[NONE, NONE]] }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.points.len()
    }
    /// Never empty (the root is always there); for clippy's sake.
    pub fn is_empty(&self) -> bool {
        false
    }
    /// The node positions, root first.
    pub fn points(&self) -> &[Point] {
        &self.points
    }
    /// The parent of each node (`None` for the root).
    pub fn parent(&self, i: usize) -> Option<usize> {
        let p = self.parents[i];
        (p != NONE).then_some(p as usize)
    }
    /// Parents as signed indices, -1 for the root (the result file's form).
    pub fn parent_indices(&self) -> Vec<i64> {
        self.parents.iter().map(|&p| if p == NONE { -1 } else { p as i64 }).collect()
    }

    /// Add `p` as a child of node `parent`; returns its index.
    pub fn add(&mut self, p: Point, parent: usize) -> usize {
        let id = self.points.len() as u32;
        self.points.push(p);
        self.parents.push(parent as u32);
        self.children.push([NONE, NONE]);
        // Insert into the k-d tree: descend from the root, x and y splits alternating.
        let mut node = 0usize;
        let mut depth = 0usize;
        loop {
            let q = self.points[node];
            let side = if depth % 2 == 0 { (p.x >= q.x) as usize } else { (p.y >= q.y) as usize };
            let c = self.children[node][side];
            if c == NONE {
                self.children[node][side] = id;
                return id as usize;
            }
            node = c as usize;
            depth += 1;
        }
    }

    /// The node nearest to `q` (ties: the one found first, deterministically).
    pub fn nearest(&self, q: Point) -> usize {
        let mut best = 0usize;
        let mut best_d = self.points[0].dist2(q);
        // Stack of (node, depth, squared distance from q to the node's region bound).
        let mut stack: Vec<(u32, u32, Real)> = Vec::with_capacity(64);
        stack.push((0, 0, 0.0));
        while let Some((node, depth, bound)) = stack.pop() {
            if bound >= best_d {
                continue;
            }
            let n = node as usize;
            let p = self.points[n];
            let d = p.dist2(q);
            if d < best_d {
                best_d = d;
                best = n;
            }
            let diff = if depth % 2 == 0 { q.x - p.x } else { q.y - p.y };
            let (near, far) = if diff >= 0.0 { (1, 0) } else { (0, 1) };
            let [c_near, c_far] = [self.children[n][near], self.children[n][far]];
            if c_far != NONE {
                stack.push((c_far, depth + 1, diff * diff));
            }
            if c_near != NONE {
                stack.push((c_near, depth + 1, 0.0));
            }
        }
        best
    }

    /// The path from the root to node `i`.
    pub fn path_to(&self, i: usize) -> Vec<Point> {
        let mut out = vec![self.points[i]];
        let mut cur = i;
        while let Some(p) = self.parent(cur) {
            out.push(self.points[p]);
            cur = p;
        }
        out.reverse();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;

    #[test]
    fn nearest_matches_linear_scan() {
        let mut rng = Rng::new(11);
        let mut t = Tree::new(Point::new(50.0, 50.0));
        for _ in 0..3000 {
            let p = Point::new(rng.range(0.0, 100.0), rng.range(0.0, 100.0));
            let parent = t.nearest(p);
            t.add(p, parent);
        }
        for _ in 0..2000 {
            let q = Point::new(rng.range(-20.0, 120.0), rng.range(-20.0, 120.0));
            let k = t.nearest(q);
            let brute = t.points().iter().map(|p| p.dist2(q)).fold(Real::INFINITY, Real::min);
            assert_eq!(t.points()[k].dist2(q), brute);
        }
        let path = t.path_to(2999);
        assert_eq!(path[0], Point::new(50.0, 50.0));
        assert_eq!(*path.last().unwrap(), t.points()[2999]);
    }
}
