//! The search tree: nodes, parents, and an incremental k-d tree for nearest-neighbour queries.

use crate::geometry::{Point, Real};

const NONE: u32 = u32::MAX;
/// Balance factor of the scapegoat k-d tree: a subtree is rebuilt when one side holds more
/// than this fraction of it and an insertion went too deep.
const ALPHA: Real = 0.7;
/// Trees up to this size answer nearest-neighbour queries by a linear scan, which is faster
/// than any index at that size.
const LINEAR_SCAN_MAX: usize = 128;
/// Most nodes a search tree takes (about 100 MB with its index): a search whose tree is full
/// ends as if its budget were spent, so no setting (a tiny step, a huge time limit) grows a
/// search's memory without bound.
pub const MAX_TREE_NODES: usize = 2_500_000;

/// A rooted tree of free configurations, each joined to its parent by a free segment.
///
/// Nearest-neighbour queries use a bucketed 2-d tree kept balanced scapegoat-style: leaves
/// hold up to `LEAF_MAX` points and split at their median along their wider side when they
/// overflow; RRT inserts points next to existing ones, often in a sweep along the corridor,
/// which would make the splits a chain, so when an insertion lands deeper than
/// `log_{1/0.7}(leaves) + 2`, the highest unbalanced subtree on its path is rebuilt around
/// medians. A query descends a few levels and scans a few buckets. Insertion is amortised
/// O(log² n), a query O(log n) expected; nothing is rebuilt wholesale as the tree grows across
/// rounds. Results are exact and deterministic (ties go to the lower index).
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
    nodes: Vec<KdNode>,
    /// The point ids of each leaf (indexed by [`KdNode::bucket`]).
    buckets: Vec<Vec<u32>>,
    /// The bounding box of each bucket's points: `[min x, min y, max x, max y]`.
    boxes: Vec<[Real; 4]>,
    /// Nodes and buckets freed by rebuilds, for reuse.
    free_nodes: Vec<u32>,
    free_buckets: Vec<u32>,
    leaves: usize,
    /// Scratch: the insertion path (kept to spare an allocation per insertion).
    path: Vec<u32>,
}

/// A split (`bucket == NONE`: points with `coord(axis) < at` left, the others right) or a
/// leaf (its points in `buckets[bucket]`).
#[derive(Clone, Copy, Debug)]
struct KdNode {
    at: Real,
    child: [u32; 2],
    /// Points in the subtree.
    size: u32,
    axis: u8,
    bucket: u32,
}

/// A leaf splits when it holds more points than this: a scan of a leaf's points, skipped when
/// its bounding box is farther than the best so far, costs less than more levels of splits
/// (8 to 48 measured on the 10,000-obstacle world: 32 and up did best).
const LEAF_MAX: usize = 32;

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
                nodes: Vec::new(),
                buckets: Vec::new(),
                boxes: Vec::new(),
                free_nodes: Vec::new(),
                free_buckets: Vec::new(),
                leaves: 0,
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

    /// Whether the tree holds `MAX_TREE_NODES` nodes and takes no more.
    pub fn is_full(&self) -> bool {
        self.points.len() >= MAX_TREE_NODES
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

fn coord(p: Point, axis: u8) -> Real {
    if axis == 0 {
        p.x
    } else {
        p.y
    }
}

impl KdTree {
    /// Index every point of `pts` (balanced, around medians).
    fn build_all(&mut self, pts: &[Point]) {
        self.nodes.clear();
        self.buckets.clear();
        self.boxes.clear();
        self.free_nodes.clear();
        self.free_buckets.clear();
        self.leaves = 0;
        let mut ids: Vec<u32> = (0..pts.len() as u32).collect();
        self.root = self.build(pts, &mut ids);
    }

    fn new_node(&mut self, node: KdNode) -> u32 {
        match self.free_nodes.pop() {
            Some(i) => {
                self.nodes[i as usize] = node;
                i
            }
            None => {
                self.nodes.push(node);
                (self.nodes.len() - 1) as u32
            }
        }
    }

    fn leaf(&mut self, pts: &[Point], ids: &[u32]) -> u32 {
        let bucket = match self.free_buckets.pop() {
            Some(b) => {
                self.buckets[b as usize].clear();
                self.buckets[b as usize].extend_from_slice(ids);
                b
            }
            None => {
                let mut v = Vec::with_capacity(LEAF_MAX + 1);
                v.extend_from_slice(ids);
                self.buckets.push(v);
                self.boxes.push([0.0; 4]);
                (self.buckets.len() - 1) as u32
            }
        };
        self.boxes[bucket as usize] = bounding(pts, ids);
        self.leaves += 1;
        self.new_node(KdNode {
            at: 0.0,
            child: [NONE, NONE],
            size: ids.len() as u32,
            axis: 0,
            bucket,
        })
    }

    /// A balanced subtree over `ids`: a leaf when they fit one, else a split at the median of
    /// the wider side of their box (reordering `ids`).
    fn build(&mut self, pts: &[Point], ids: &mut [u32]) -> u32 {
        if ids.len() <= LEAF_MAX {
            return self.leaf(pts, ids);
        }
        let Some((axis, at, k)) = split_of(pts, ids) else {
            // Every point at one place: one (oversized) leaf.
            return self.leaf(pts, ids);
        };
        let (left, right) = ids.split_at_mut(k);
        let lc = self.build(pts, left);
        let rc = self.build(pts, right);
        self.new_node(KdNode {
            at,
            child: [lc, rc],
            size: (left.len() + right.len()) as u32,
            axis,
            bucket: NONE,
        })
    }

    fn insert(&mut self, pts: &[Point], id: u32) {
        let p = pts[id as usize];
        let mut path = std::mem::take(&mut self.path);
        path.clear();
        let mut node = self.root;
        loop {
            path.push(node);
            let n = &mut self.nodes[node as usize];
            n.size += 1;
            if n.bucket != NONE {
                break;
            }
            node = n.child[(coord(p, n.axis) >= n.at) as usize];
        }
        let depth = path.len() - 1;
        let b = self.nodes[node as usize].bucket as usize;
        self.buckets[b].push(id);
        let bx = &mut self.boxes[b];
        *bx = [
            bx[0].min(p.x),
            bx[1].min(p.y),
            bx[2].max(p.x),
            bx[3].max(p.y),
        ];
        if self.buckets[b].len() > LEAF_MAX {
            // Split the leaf where it is: its node becomes the split, its bucket the left leaf.
            let mut ids = std::mem::take(&mut self.buckets[b]);
            if let Some((axis, at, k)) = split_of(pts, &mut ids) {
                let rc = self.leaf(pts, &ids[k..]);
                ids.truncate(k);
                self.boxes[b] = bounding(pts, &ids);
                self.buckets[b] = ids;
                let lc = self.new_node(KdNode {
                    at: 0.0,
                    child: [NONE, NONE],
                    size: k as u32,
                    axis: 0,
                    bucket: b as u32,
                });
                let n = &mut self.nodes[node as usize];
                (n.at, n.axis, n.child, n.bucket) = (at, axis, [lc, rc], NONE);
            } else {
                self.buckets[b] = ids;
            }
        }
        let max_depth = ((self.leaves.max(1) as Real).ln() / (1.0 / ALPHA).ln()) as usize + 2;
        if depth > max_depth {
            // The highest ancestor on the path whose heavier child holds more than ALPHA of it.
            for k in 0..path.len() - 1 {
                let (a, child) = (path[k] as usize, path[k + 1] as usize);
                if self.nodes[child].size as Real > ALPHA * self.nodes[a].size as Real {
                    let parent = (k > 0).then(|| path[k - 1]);
                    self.rebuild(pts, path[k], parent);
                    break;
                }
            }
        }
        self.path = path;
    }

    fn rebuild(&mut self, pts: &[Point], top: u32, parent: Option<u32>) {
        let mut ids = Vec::with_capacity(self.nodes[top as usize].size as usize);
        let mut stack = vec![top];
        while let Some(n) = stack.pop() {
            let node = self.nodes[n as usize];
            self.free_nodes.push(n);
            if node.bucket != NONE {
                ids.extend_from_slice(&self.buckets[node.bucket as usize]);
                self.free_buckets.push(node.bucket);
                self.leaves -= 1;
            } else {
                stack.extend(node.child);
            }
        }
        let new_top = self.build(pts, &mut ids);
        match parent {
            None => self.root = new_top,
            Some(par) => {
                let n = &mut self.nodes[par as usize];
                let slot = n
                    .child
                    .iter()
                    .position(|&c| c == top)
                    .expect("parent links to the subtree");
                n.child[slot] = new_top;
            }
        }
    }

    fn within(&self, pts: &[Point], q: Point, r2: Real) -> Vec<usize> {
        let mut out = Vec::new();
        let mut stack: Vec<u32> = vec![self.root];
        while let Some(node) = stack.pop() {
            let n = &self.nodes[node as usize];
            if n.bucket != NONE {
                out.extend(
                    self.buckets[n.bucket as usize]
                        .iter()
                        .filter(|&&i| pts[i as usize].dist2(q) <= r2)
                        .map(|&i| i as usize),
                );
                continue;
            }
            let diff = coord(q, n.axis) - n.at;
            // Left holds coordinates below the split, right those at or above it.
            if diff < 0.0 || diff * diff <= r2 {
                stack.push(n.child[0]);
            }
            if diff >= 0.0 || diff * diff <= r2 {
                stack.push(n.child[1]);
            }
        }
        out
    }

    fn nearest(&self, pts: &[Point], q: Point) -> usize {
        let mut best = u32::MAX;
        let mut best_d = Real::INFINITY;
        // Stack of (node, squared distance from q to the node's side of its parent's split).
        let mut stack: Vec<(u32, Real)> = Vec::with_capacity(64);
        stack.push((self.root, 0.0));
        while let Some((node, bound)) = stack.pop() {
            if bound > best_d {
                continue;
            }
            let n = &self.nodes[node as usize];
            if n.bucket != NONE {
                let [x0, y0, x1, y1] = self.boxes[n.bucket as usize];
                let dx = (x0 - q.x).max(q.x - x1).max(0.0);
                let dy = (y0 - q.y).max(q.y - y1).max(0.0);
                if dx * dx + dy * dy > best_d {
                    continue;
                }
                for &i in &self.buckets[n.bucket as usize] {
                    let d = pts[i as usize].dist2(q);
                    if d < best_d || (d == best_d && i < best) {
                        best_d = d;
                        best = i;
                    }
                }
                continue;
            }
            let diff = coord(q, n.axis) - n.at;
            let near = (diff >= 0.0) as usize;
            stack.push((n.child[1 - near], diff * diff));
            stack.push((n.child[near], bound));
        }
        best as usize
    }
}

/// The bounding box of the points `ids`: `[min x, min y, max x, max y]`.
fn bounding(pts: &[Point], ids: &[u32]) -> [Real; 4] {
    ids.iter().fold(
        [
            Real::INFINITY,
            Real::INFINITY,
            Real::NEG_INFINITY,
            Real::NEG_INFINITY,
        ],
        |[a, b, c, d], &i| {
            let p = pts[i as usize];
            [a.min(p.x), b.min(p.y), c.max(p.x), d.max(p.y)]
        },
    )
}

/// Where to split `ids` (more than one leaf's worth): the wider side of their box, at the
/// median coordinate; reorders `ids` to [below `at` | at or above] and returns
/// `(axis, at, count below)`, or `None` when all the points coincide.
fn split_of(pts: &[Point], ids: &mut [u32]) -> Option<(u8, Real, usize)> {
    let (mut lo, mut hi) = (
        Point::new(Real::INFINITY, Real::INFINITY),
        Point::new(Real::NEG_INFINITY, Real::NEG_INFINITY),
    );
    for &i in ids.iter() {
        let p = pts[i as usize];
        lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    let wide = if hi.x - lo.x >= hi.y - lo.y { 0 } else { 1 };
    for axis in [wide, 1 - wide] {
        let c = |i: u32| coord(pts[i as usize], axis);
        let mid = ids.len() / 2;
        ids.select_nth_unstable_by(mid, |&a, &b| c(a).total_cmp(&c(b)));
        let mut at = c(ids[mid]);
        // [below | at the median] to the left of mid, the median and above from it.
        let mut k = 0;
        for j in 0..mid {
            if c(ids[j]) < at {
                ids.swap(j, k);
                k += 1;
            }
        }
        if k == 0 {
            // Nothing below the median: split above it instead, if anything is.
            let Some(next) = ids
                .iter()
                .map(|&i| c(i))
                .filter(|&v| v > at)
                .min_by(Real::total_cmp)
            else {
                continue;
            };
            at = next;
            for j in 0..ids.len() {
                if c(ids[j]) < at {
                    ids.swap(j, k);
                    k += 1;
                }
            }
        }
        return Some((axis, at, k));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;

    /// The brute-force answer: the lowest index at the smallest distance.
    fn brute_nearest(t: &Tree, q: Point) -> usize {
        let mut best = 0;
        for (i, p) in t.points().iter().enumerate() {
            if p.dist2(q) < t.points()[best].dist2(q) {
                best = i;
            }
        }
        best
    }

    #[test]
    fn nearest_matches_linear_scan() {
        let mut rng = Rng::new(11);
        let mut t = Tree::new(Point::new(50.0, 50.0));
        for i in 0..3600 {
            // Random points, then a sorted sweep (the case that degenerates a plain k-d
            // tree), then duplicates of existing coordinates, then copies of one point (a
            // bucket that cannot split) and of random existing points (ties).
            let p = if i < 1000 {
                Point::new(rng.range(0.0, 100.0), rng.range(0.0, 100.0))
            } else if i < 2000 {
                Point::new(i as Real * 0.05, i as Real * 0.03)
            } else if i < 3000 {
                let k = (rng.unit() * t.len() as Real) as usize;
                Point::new(t.points()[k].x, rng.range(0.0, 100.0))
            } else if i < 3300 {
                Point::new(37.5, 62.5)
            } else {
                t.points()[(rng.unit() * t.len() as Real) as usize]
            };
            let parent = t.nearest(p);
            t.add(p, parent);
            if i % 97 == 0 {
                let q = Point::new(rng.range(-20.0, 120.0), rng.range(-20.0, 120.0));
                assert_eq!(t.nearest(q), brute_nearest(&t, q));
            }
        }
        for k in 0..3000 {
            let q = if k % 3 == 0 {
                // On a tree point: a tie between its copies.
                t.points()[(rng.unit() * t.len() as Real) as usize]
            } else {
                Point::new(rng.range(-20.0, 120.0), rng.range(-20.0, 120.0))
            };
            assert_eq!(t.nearest(q), brute_nearest(&t, q));
        }
        for _ in 0..500 {
            let q = Point::new(rng.range(0.0, 100.0), rng.range(0.0, 100.0));
            let r = rng.range(0.0, 15.0);
            let brute: Vec<usize> = (0..t.len())
                .filter(|&i| t.points()[i].dist2(q) <= r * r)
                .collect();
            assert_eq!(t.within(q, r), brute);
        }
        let path = t.path_to(3599);
        assert_eq!(path[0], Point::new(50.0, 50.0));
        assert_eq!(*path.last().unwrap(), t.points()[3599]);
    }

    #[test]
    fn ties_between_points_go_to_the_lower_index() {
        // A lattice in shuffled order: a query at a cell's centre is equally far from four
        // points, usually in different buckets.
        let mut rng = Rng::new(5);
        let mut lattice: Vec<Point> = (0..1600)
            .map(|k| Point::new((k % 40) as Real, (k / 40) as Real))
            .collect();
        for i in (1..lattice.len()).rev() {
            lattice.swap(i, (rng.unit() * (i + 1) as Real) as usize);
        }
        let mut t = Tree::new(Point::new(-1.0, -1.0));
        for &p in &lattice {
            t.add(p, 0);
        }
        for i in 0..39 {
            for j in 0..39 {
                let q = Point::new(i as Real + 0.5, j as Real + 0.5);
                assert_eq!(t.nearest(q), brute_nearest(&t, q), "at {q:?}");
            }
        }
    }
}
