//! The search tree: nodes, parents, and an incremental k-d tree for nearest-neighbour queries.

use crate::geometry::{Point, Real};

const NONE: u32 = u32::MAX;
/// Balance factor of the scapegoat k-d tree: a subtree is rebuilt when one side holds more
/// than this fraction of it and an insertion went too deep.
const ALPHA: Real = 0.7;
/// Trees up to this size answer nearest-neighbour queries by a linear scan, which is faster
/// than any index at that size.
const LINEAR_SCAN_MAX: usize = 128;

/// A rooted tree of free configurations, each joined to its parent by a free segment.
///
/// Nearest-neighbour queries use a 2-d tree kept balanced scapegoat-style: RRT inserts points
/// next to existing ones, often in a sweep along the corridor, which would make a plain
/// insertion k-d tree a chain; when an insertion lands deeper than `log_{1/0.7} n + 2`, the
/// highest unbalanced subtree on its path is rebuilt around medians. Insertion is amortised
/// O(log² n), a query O(log n) expected; nothing is rebuilt wholesale as the tree grows
/// across rounds. Results are deterministic (ties go to the lower index).
#[derive(Clone, Debug)]
pub struct Tree {
    points: Vec<Point>,
    parents: Vec<u32>,
    kd: KdTree,
}

/// Built only once the tree outgrows [`LINEAR_SCAN_MAX`] (then from all its points at once);
/// most searches on small maps finish before that.
#[derive(Clone, Debug)]
struct KdTree {
    root: u32,
    children: Vec<[u32; 2]>,
    size: Vec<u32>,
    /// Scratch: the insertion path (kept to spare an allocation per insertion).
    path: Vec<u32>,
}

impl Tree {
    /// A tree holding only `root`.
    pub fn new(root: Point) -> Self {
        // Room for a typical search (a few dozen to a hundred nodes) without regrowing.
        let mut points = Vec::with_capacity(128);
        let mut parents = Vec::with_capacity(128);
        points.push(root);
        parents.push(NONE);
        Self {
            points,
            parents,
            kd: KdTree {
                root: NONE,
                children: Vec::new(),
                size: Vec::new(),
                path: Vec::new(),
            },
        }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.points.len()
    }
    /// Never empty (the root is always there).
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
        self.parents
            .iter()
            .map(|&p| if p == NONE { -1 } else { p as i64 })
            .collect()
    }

    /// Add `p` as a child of node `parent`; returns its index.
    pub fn add(&mut self, p: Point, parent: usize) -> usize {
        let id = self.points.len() as u32;
        self.points.push(p);
        self.parents.push(parent as u32);
        match self.points.len() {
            n if n <= LINEAR_SCAN_MAX => {}
            n if n == LINEAR_SCAN_MAX + 1 => self.kd.build_all(&self.points),
            _ => self.kd.insert(&self.points, id),
        }
        id as usize
    }

    /// The node nearest to `q` (ties: the lower index).
    pub fn nearest(&self, q: Point) -> usize {
        if self.points.len() <= LINEAR_SCAN_MAX {
            let mut best = 0;
            let mut best_d = Real::INFINITY;
            for (i, p) in self.points.iter().enumerate() {
                let d = p.dist2(q);
                if d < best_d {
                    best_d = d;
                    best = i;
                }
            }
            return best;
        }
        self.kd.nearest(&self.points, q)
    }

    /// Every node within distance `r` of `q` (inclusive), in increasing index order.
    pub fn within(&self, q: Point, r: Real) -> Vec<usize> {
        let r2 = r * r;
        let mut out: Vec<usize> = if self.points.len() <= LINEAR_SCAN_MAX {
            (0..self.points.len())
                .filter(|&i| self.points[i].dist2(q) <= r2)
                .collect()
        } else {
            self.kd.within(&self.points, q, r2)
        };
        out.sort_unstable();
        out
    }

    /// Re-attach node `i` to a new parent (RRT* rewiring). The caller keeps the tree acyclic.
    pub fn set_parent(&mut self, i: usize, parent: usize) {
        self.parents[i] = parent as u32;
    }

    /// The path from the root to node `i`.
    pub fn path_to(&self, i: usize) -> Vec<Point> {
        let mut out = Vec::with_capacity(64);
        out.push(self.points[i]);
        let mut cur = i;
        while let Some(p) = self.parent(cur) {
            out.push(self.points[p]);
            cur = p;
        }
        out.reverse();
        out
    }
}

fn coord(p: Point, depth: usize) -> Real {
    if depth % 2 == 0 {
        p.x
    } else {
        p.y
    }
}

impl KdTree {
    /// Index every point of `pts` (balanced, around medians).
    fn build_all(&mut self, pts: &[Point]) {
        self.children = vec![[NONE, NONE]; pts.len()];
        self.size = vec![1; pts.len()];
        let mut ids: Vec<u32> = (0..pts.len() as u32).collect();
        self.root = self.build(pts, &mut ids, 0);
    }

    fn insert(&mut self, pts: &[Point], id: u32) {
        self.children.push([NONE, NONE]);
        self.size.push(1);
        let p = pts[id as usize];
        let mut path = std::mem::take(&mut self.path);
        path.clear();
        let mut node = self.root;
        let mut depth = 0usize;
        loop {
            path.push(node);
            self.size[node as usize] += 1;
            let side = (coord(p, depth) >= coord(pts[node as usize], depth)) as usize;
            let c = self.children[node as usize][side];
            depth += 1;
            if c == NONE {
                self.children[node as usize][side] = id;
                break;
            }
            node = c;
        }
        let n = pts.len() as Real;
        let max_depth = (n.ln() / (1.0 / ALPHA).ln()).floor() as usize + 2;
        if depth > max_depth {
            // The highest ancestor on the path whose heavier child holds more than ALPHA of it.
            path.push(id);
            for (k, w) in path.windows(2).enumerate() {
                let (a, child) = (w[0] as usize, w[1] as usize);
                if self.size[child] as Real > ALPHA * self.size[a] as Real {
                    let parent = if k == 0 { None } else { Some(path[k - 1]) };
                    self.rebuild(pts, w[0], k, parent);
                    break;
                }
            }
        }
        self.path = path;
    }

    fn rebuild(&mut self, pts: &[Point], top: u32, depth: usize, parent: Option<u32>) {
        let mut ids = Vec::with_capacity(self.size[top as usize] as usize);
        let mut stack = vec![top];
        while let Some(n) = stack.pop() {
            ids.push(n);
            for c in self.children[n as usize] {
                if c != NONE {
                    stack.push(c);
                }
            }
        }
        ids.sort_unstable();
        let new_top = self.build(pts, &mut ids, depth);
        match parent {
            None => self.root = new_top,
            Some(par) => {
                let slot = self.children[par as usize]
                    .iter()
                    .position(|&c| c == top)
                    .expect("parent links to the subtree");
                self.children[par as usize][slot] = new_top;
            }
        }
    }

    fn build(&mut self, pts: &[Point], ids: &mut [u32], depth: usize) -> u32 {
        if ids.is_empty() {
            return NONE;
        }
        let mid = ids.len() / 2;
        ids.select_nth_unstable_by(mid, |&a, &b| {
            coord(pts[a as usize], depth)
                .total_cmp(&coord(pts[b as usize], depth))
                .then(a.cmp(&b))
        });
        let node = ids[mid];
        // Everything at the median coordinate goes right, as insertion sends it: in place,
        // the left part splits into [below | at the median], and the median node moves in
        // front of those at its coordinate: [below | node | at the median, right part].
        let m = coord(pts[node as usize], depth);
        let mut lt = 0;
        for i in 0..mid {
            if coord(pts[ids[i] as usize], depth) < m {
                ids.swap(i, lt);
                lt += 1;
            }
        }
        ids[lt..=mid].rotate_right(1);
        let (left, rest) = ids.split_at_mut(lt);
        let (_, right) = rest.split_at_mut(1);
        let (nl, nr) = (left.len(), right.len());
        let lc = self.build(pts, left, depth + 1);
        let rc = self.build(pts, right, depth + 1);
        self.children[node as usize] = [lc, rc];
        self.size[node as usize] = (nl + nr + 1) as u32;
        node
    }

    fn within(&self, pts: &[Point], q: Point, r2: Real) -> Vec<usize> {
        let mut out = Vec::new();
        let mut stack: Vec<(u32, u32)> = vec![(self.root, 0)];
        while let Some((node, depth)) = stack.pop() {
            let n = node as usize;
            let p = pts[n];
            if p.dist2(q) <= r2 {
                out.push(n);
            }
            let diff = coord(q, depth as usize) - coord(p, depth as usize);
            let [l, r] = self.children[n];
            // Left holds coordinates below the split, right those at or above it.
            if l != NONE && (diff < 0.0 || diff * diff <= r2) {
                stack.push((l, depth + 1));
            }
            if r != NONE && (diff >= 0.0 || diff * diff <= r2) {
                stack.push((r, depth + 1));
            }
        }
        out
    }

    fn nearest(&self, pts: &[Point], q: Point) -> usize {
        let mut best = u32::MAX;
        let mut best_d = Real::INFINITY;
        // Stack of (node, depth, squared distance from q to the node's side of the split).
        let mut stack: Vec<(u32, u32, Real)> = Vec::with_capacity(64);
        stack.push((self.root, 0, 0.0));
        while let Some((node, depth, bound)) = stack.pop() {
            if bound > best_d {
                continue;
            }
            let n = node as usize;
            let p = pts[n];
            let d = p.dist2(q);
            if d < best_d || (d == best_d && node < best) {
                best_d = d;
                best = node;
            }
            let diff = coord(q, depth as usize) - coord(p, depth as usize);
            let (near, far) = if diff >= 0.0 { (1, 0) } else { (0, 1) };
            let [c_near, c_far] = [self.children[n][near], self.children[n][far]];
            if c_far != NONE {
                stack.push((c_far, depth + 1, diff * diff));
            }
            if c_near != NONE {
                stack.push((c_near, depth + 1, 0.0));
            }
        }
        best as usize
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
        for i in 0..3000 {
            // Random points, then a sorted sweep (the case that degenerates a plain k-d
            // tree), then duplicates of existing coordinates.
            let p = if i < 1000 {
                Point::new(rng.range(0.0, 100.0), rng.range(0.0, 100.0))
            } else if i < 2000 {
                Point::new(i as Real * 0.05, i as Real * 0.03)
            } else {
                let k = (rng.unit() * t.len() as Real) as usize;
                Point::new(t.points()[k].x, rng.range(0.0, 100.0))
            };
            let parent = t.nearest(p);
            t.add(p, parent);
            if i % 97 == 0 {
                let q = Point::new(rng.range(-20.0, 120.0), rng.range(-20.0, 120.0));
                let brute = t
                    .points()
                    .iter()
                    .map(|p| p.dist2(q))
                    .fold(Real::INFINITY, Real::min);
                assert_eq!(t.points()[t.nearest(q)].dist2(q), brute);
            }
        }
        for _ in 0..2000 {
            let q = Point::new(rng.range(-20.0, 120.0), rng.range(-20.0, 120.0));
            let k = t.nearest(q);
            let brute = t
                .points()
                .iter()
                .map(|p| p.dist2(q))
                .fold(Real::INFINITY, Real::min);
            assert_eq!(t.points()[k].dist2(q), brute);
        }
        for _ in 0..500 {
            let q = Point::new(rng.range(0.0, 100.0), rng.range(0.0, 100.0));
            let r = rng.range(0.0, 15.0);
            let brute: Vec<usize> = (0..t.len())
                .filter(|&i| t.points()[i].dist2(q) <= r * r)
                .collect();
            assert_eq!(t.within(q, r), brute);
        }
        let path = t.path_to(2999);
        assert_eq!(path[0], Point::new(50.0, 50.0));
        assert_eq!(*path.last().unwrap(), t.points()[2999]);
    }
}
