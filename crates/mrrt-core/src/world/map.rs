//! The world a scenario builds: its disks (obstacles and sensor nodes) and, when it names an
//! occupancy grid or polygons, the grid's cells and the polygons, each grown by the robot
//! radius. A point, segment or curve is free when it is free of all of them.

use super::cells::CellWorld;
use super::checker::{CollisionChecker, CoverageQueries, Interval};
use super::disks::DiskWorld;
use super::polygons::PolygonWorld;
use super::raster::Raster;
use crate::geometry::{Aabb, CircleArc, Point, QuadBezier, Real};
use std::sync::Arc;

/// Disks, and the grown cells of an occupancy grid and grown polygons when there are some.
/// With neither every query is the disk world's own (its exact corner queries included);
/// with either the corner queries are built on the exact collision queries of all.
pub struct MapWorld {
    disks: DiskWorld,
    cells: Option<CellWorld>,
    polygons: Option<PolygonWorld>,
}

impl MapWorld {
    /// The disk world and, optionally, grown cells (confined to the same bounds).
    pub fn new(disks: DiskWorld, cells: Option<CellWorld>) -> Self {
        MapWorld {
            disks,
            cells,
            polygons: None,
        }
    }
    /// The same world with grown polygons too (confined to the same bounds).
    pub fn with_polygons(self, polygons: Option<PolygonWorld>) -> Self {
        MapWorld { polygons, ..self }
    }
    /// The grown polygons, when the world has some.
    pub fn polygons(&self) -> Option<&PolygonWorld> {
        self.polygons.as_ref()
    }
    /// Whether the world has obstacles beside its disks (grid cells or polygons).
    pub fn has_map(&self) -> bool {
        self.cells.is_some() || self.polygons.is_some()
    }
    /// Whether no grid cell and no polygon of the map meets the closed triangle `t` without
    /// meeting its boundary (each by a point of it inside `t`: a cell's centre, a vertex).
    pub fn map_clear_inside(&self, t: &[Point; 3]) -> bool {
        self.cells.as_ref().is_none_or(|c| c.no_cell_centre_in(t))
            && self.polygons.as_ref().is_none_or(|p| p.no_vertex_in(t))
    }
    /// Whether the corner region of a smoothing cut is free of the map's cells and polygons
    /// (bounds and disks aside).
    pub fn map_corner_region_free(&self, q: &QuadBezier) -> bool {
        self.cells.as_ref().is_none_or(|c| c.corner_region_free(q))
            && self
                .polygons
                .as_ref()
                .is_none_or(|p| p.corner_region_free(q))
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
        if let Some(p) = &self.polygons {
            p.prepare_components();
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
            polygons: self.polygons.as_ref().map(|p| p.grown(margin)),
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
        self.disks.point_free(p)
            && self.cells.as_ref().is_none_or(|c| !c.point_hits(p))
            && self.polygons.as_ref().is_none_or(|c| !c.point_hits(p))
    }
    #[inline]
    fn segment_free(&self, a: Point, b: Point) -> bool {
        self.disks.segment_free(a, b)
            && self.cells.as_ref().is_none_or(|c| !c.segment_hits(a, b))
            && self.polygons.as_ref().is_none_or(|c| !c.segment_hits(a, b))
    }
    #[inline]
    fn bezier_free(&self, q: &QuadBezier) -> bool {
        self.disks.bezier_free(q)
            && self.cells.as_ref().is_none_or(|c| !c.curve_hits(q))
            && self.polygons.as_ref().is_none_or(|c| !c.curve_hits(q))
    }
    #[inline]
    fn arc_free(&self, arc: &CircleArc) -> bool {
        self.disks.arc_free(arc)
            && self.cells.as_ref().is_none_or(|c| c.arc_free(arc))
            && self.polygons.as_ref().is_none_or(|c| c.arc_free(arc))
    }
    #[inline]
    fn clearance(&self, p: Point) -> Real {
        let d = self.disks.clearance(p);
        let d = self.cells.as_ref().map_or(d, |c| d.min(c.clearance(p)));
        self.polygons.as_ref().map_or(d, |c| d.min(c.clearance(p)))
    }

    fn obstacle_clearance(&self, p: Point) -> Real {
        let d = self.disks.obstacle_clearance(p);
        let d = self
            .cells
            .as_ref()
            .map_or(d, |c| d.min(c.obstacle_clearance(p)));
        self.polygons
            .as_ref()
            .map_or(d, |c| d.min(c.obstacle_clearance(p)))
    }
}

impl CoverageQueries for MapWorld {
    fn obstacle_area(&self) -> Real {
        self.disks.obstacle_area()
            + self.cells.as_ref().map_or(0.0, |c| c.obstacle_area())
            + self.polygons.as_ref().map_or(0.0, |c| c.obstacle_area())
    }
    fn guide_first(&self) -> bool {
        self.has_map()
    }
    fn guide_raster(&self, cells: usize) -> Option<Arc<Raster>> {
        let grid = match (&self.cells, &self.polygons) {
            (None, None) => return self.disks.guide_raster(cells),
            (Some(c), None) => c.guide_raster(cells)?,
            (None, Some(p)) => p.guide_raster(cells)?,
            // A grid and polygons together: no raster (the rounds search).
            (Some(_), Some(_)) => return None,
        };
        if self.disks.disks().is_empty() {
            return Some(grid);
        }
        let mut r = Arc::unwrap_or_clone(grid);
        self.disks.block_raster(&mut r);
        Some(Arc::new(r))
    }
    fn crossing_extents(&self, a: Point, b: Point, merge_touching: bool) -> Vec<Interval> {
        let mut out = self.disks.crossing_extents(a, b, merge_touching);
        if let Some(c) = &self.cells {
            out.extend(c.crossing_extents(a, b, merge_touching));
        }
        if let Some(c) = &self.polygons {
            out.extend(c.crossing_extents(a, b, merge_touching));
        }
        out
    }
}
