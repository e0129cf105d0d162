//! The world a scenario builds: its disks (obstacles and sensor nodes) and, when it names an
//! occupancy grid, the grid's cells, each grown by the robot radius. A point, segment or curve
//! is free when it is free of both.

use super::cells::CellWorld;
use super::checker::{CollisionChecker, CoverageQueries, Interval};
use super::disks::DiskWorld;
use crate::geometry::{Aabb, CircleArc, Point, QuadBezier, Real};

/// Disks, and the grown cells of an occupancy grid when there is one. Without cells every
/// query is the disk world's own (its exact corner queries included); with cells the corner
/// queries are the generic, sound defaults built on the collision queries of both.
pub struct MapWorld {
    disks: DiskWorld,
    cells: Option<CellWorld>,
}

impl MapWorld {
    /// The disk world and, optionally, grown cells (confined to the same bounds).
    pub fn new(disks: DiskWorld, cells: Option<CellWorld>) -> Self {
        MapWorld { disks, cells }
    }
    /// The disks.
    pub fn disks(&self) -> &DiskWorld {
        &self.disks
    }
    /// The grown cells, when the world has a grid.
    pub fn cells(&self) -> Option<&CellWorld> {
        self.cells.as_ref()
    }
    /// Build the clusters of overlapping disks now (M-RRT asks for them on its first plan).
    pub fn prepare_clusters(&self) {
        self.disks.prepare_clusters();
        if let Some(c) = &self.cells {
            c.prepare_components();
        }
    }
    /// The same world with every disk and cell grown by `margin` more (the bounds unchanged).
    pub fn grown(&self, margin: Real) -> MapWorld {
        let disks = self
            .disks
            .disks()
            .iter()
            .map(|d| crate::geometry::Disk::new(d.center, d.radius + margin))
            .collect();
        MapWorld {
            disks: DiskWorld::new(self.disks.bounds(), disks, self.disks.obstacle_area()),
            cells: self.cells.as_ref().map(|c| c.grown(margin)),
        }
    }
}

impl CollisionChecker for MapWorld {
    #[inline]
    fn bounds(&self) -> Aabb {
        self.disks.bounds()
    }
    #[inline]
    fn point_free(&self, p: Point) -> bool {
        self.disks.point_free(p) && self.cells.as_ref().is_none_or(|c| !c.point_hits(p))
    }
    #[inline]
    fn segment_free(&self, a: Point, b: Point) -> bool {
        self.disks.segment_free(a, b) && self.cells.as_ref().is_none_or(|c| !c.segment_hits(a, b))
    }
    #[inline]
    fn bezier_free(&self, q: &QuadBezier) -> bool {
        self.disks.bezier_free(q) && self.cells.as_ref().is_none_or(|c| !c.curve_hits(q))
    }
    #[inline]
    fn arc_free(&self, arc: &CircleArc) -> bool {
        match &self.cells {
            None => self.disks.arc_free(arc),
            Some(c) => self.disks.arc_free(arc) && c.arc_free(arc),
        }
    }
    #[inline]
    fn clearance(&self, p: Point) -> Real {
        let d = self.disks.clearance(p);
        match &self.cells {
            None => d,
            Some(c) => d.min(c.clearance(p)),
        }
    }

    fn obstacle_clearance(&self, p: Point) -> Real {
        let d = self.disks.obstacle_clearance(p);
        match &self.cells {
            None => d,
            Some(c) => d.min(c.obstacle_clearance(p)),
        }
    }
}

impl CoverageQueries for MapWorld {
    fn obstacle_area(&self) -> Real {
        self.disks.obstacle_area() + self.cells.as_ref().map_or(0.0, |c| c.obstacle_area())
    }
    fn crossing_extents(&self, a: Point, b: Point, merge_touching: bool) -> Vec<Interval> {
        let mut out = self.disks.crossing_extents(a, b, merge_touching);
        if let Some(c) = &self.cells {
            out.extend(c.crossing_extents(a, b, merge_touching));
        }
        out
    }
}
