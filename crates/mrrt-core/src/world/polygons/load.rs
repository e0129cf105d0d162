//! Polygon files read into [`Polygon`]s: GeoJSON (a FeatureCollection, a Feature or a bare
//! geometry, its Polygons and MultiPolygons; the `geojson` crate reads it) and WKT (POLYGON,
//! MULTIPOLYGON, or a GEOMETRYCOLLECTION of them; the `wkt` crate reads it). Every ring is
//! checked (finite coordinates within [`MAX_MAGNITUDE`], at least 3 distinct points, simple,
//! holes inside the shell: `geo`'s validation), and every error names the file and the field.

use super::Polygon;
use crate::geometry::{Point, Real};
use crate::world::scenario::{ScenarioError, MAX_MAGNITUDE};
use std::path::Path;

/// What a polygon file holds: its polygons and, when it gives them (a GeoJSON `bbox`), its
/// bounds `[xmin, ymin, xmax, ymax]`.
#[derive(Clone, Debug, PartialEq)]
pub struct PolygonFile {
    /// The polygons, in the file's order (a MultiPolygon's parts one by one).
    pub polygons: Vec<Polygon>,
    /// The bounds the file gives, if any.
    pub bounds: Option<[Real; 4]>,
}

fn err(file: &Path, field: &str, message: impl Into<String>) -> ScenarioError {
    ScenarioError::new(format!("{}: {field}", file.display()), message)
}

/// Whether a file's suffix names a polygon file: `.geojson`, `.json` or `.wkt`.
pub fn is_polygon_file(path: &Path) -> bool {
    matches!(suffix(path).as_deref(), Some("geojson" | "json" | "wkt"))
}

fn suffix(path: &Path) -> Option<String> {
    path.extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
}

/// Read a polygon file by its suffix: `.geojson` or `.json` (GeoJSON), `.wkt` (WKT).
pub fn load_polygons(path: &Path) -> Result<PolygonFile, ScenarioError> {
    let read = || {
        std::fs::read_to_string(path).map_err(|e| err(path, "file", format!("cannot be read: {e}")))
    };
    match suffix(path).as_deref() {
        Some("geojson" | "json") => parse_geojson(&read()?, path),
        Some("wkt") => parse_wkt(&read()?, path),
        _ => Err(err(
            path,
            "file",
            "is not a polygon file this version reads: give GeoJSON (.geojson, .json) or WKT (.wkt)",
        )),
    }
}

/// Check one polygon given as rings (the shell first, then the holes; each ring open or
/// closed): `Err((ring index, message))` names the ring at fault.
pub fn check_polygon(rings: Vec<Vec<[Real; 2]>>) -> Result<Polygon, (usize, String)> {
    use geo::algorithm::validation::{InvalidPolygon, RingRole, Validation};
    if rings.is_empty() {
        return Err((0, "a polygon needs a shell ring".into()));
    }
    let mut out = Vec::with_capacity(rings.len());
    for (k, ring) in rings.into_iter().enumerate() {
        let mut pts: Vec<Point> = Vec::with_capacity(ring.len());
        for (i, [x, y]) in ring.into_iter().enumerate() {
            if !(x.is_finite() && y.is_finite()) {
                return Err((k, format!("point {i} ({x}, {y}) is not finite")));
            }
            if x.abs() > MAX_MAGNITUDE || y.abs() > MAX_MAGNITUDE {
                return Err((k, format!(
                    "point {i} ({x:e}, {y:e}) is out of range: polygons must lie within +/-{MAX_MAGNITUDE:e} m (shift them to a local origin)"
                )));
            }
            let p = Point::new(x, y);
            if pts.last() != Some(&p) {
                pts.push(p);
            }
        }
        while pts.len() > 1 && pts.first() == pts.last() {
            pts.pop();
        }
        let mut distinct = pts.clone();
        distinct.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
        distinct.dedup();
        if distinct.len() < 3 {
            return Err((
                k,
                format!(
                    "a ring needs at least 3 distinct points, got {}",
                    distinct.len()
                ),
            ));
        }
        out.push(pts);
    }
    let shell = out.remove(0);
    let poly = Polygon::new(shell, out);
    let ring = |r: &RingRole| match r {
        RingRole::Exterior => 0,
        RingRole::Interior(n) => n + 1,
    };
    match poly.to_geo().check_validation() {
        Ok(()) => Ok(poly),
        Err(e) => Err(match &e {
            InvalidPolygon::SelfIntersection(r) => (
                ring(r),
                "the ring crosses or touches itself (it must be simple)".into(),
            ),
            InvalidPolygon::InteriorRingNotContainedInExteriorRing(r) => (
                ring(r),
                "this hole is not inside the polygon's shell".into(),
            ),
            InvalidPolygon::IntersectingRingsOnALine(a, b)
            | InvalidPolygon::IntersectingRingsOnAnArea(a, b) => (
                ring(b),
                format!(
                    "rings {} and {} overlap (a hole may touch another ring at points only)",
                    ring(a),
                    ring(b)
                ),
            ),
            InvalidPolygon::TooFewPointsInRing(r) | InvalidPolygon::NonFiniteCoord(r, _) => {
                (ring(r), e.to_string())
            }
        }),
    }
}

/// A GeoJSON text read from `file` (which names it in errors).
pub fn parse_geojson(text: &str, file: &Path) -> Result<PolygonFile, ScenarioError> {
    use geojson::{GeoJson, Geometry, GeometryValue};
    let value: serde_json::Value = serde_json::from_str(text)
        .map_err(|e| err(file, "file", format!("is not valid JSON: {e}")))?;
    let gj: GeoJson = serde_path_to_error::deserialize(value).map_err(|e| {
        let path = e.path().to_string();
        let field = if path == "." {
            "file".to_string()
        } else {
            path
        };
        err(
            file,
            &field,
            format!("is not valid GeoJSON: {}", e.into_inner()),
        )
    })?;
    let (geometries, bbox): (Vec<(String, Option<Geometry>)>, _) = match gj {
        GeoJson::FeatureCollection(fc) => (
            fc.features
                .into_iter()
                .enumerate()
                .map(|(i, f)| (format!("features[{i}].geometry"), f.geometry))
                .collect(),
            fc.bbox,
        ),
        GeoJson::Feature(f) => (vec![("geometry".into(), f.geometry)], f.bbox),
        GeoJson::Geometry(g) => {
            let bbox = g.bbox.clone();
            (vec![("geometry".into(), Some(g))], bbox)
        }
    };
    let mut polygons = Vec::new();
    let position = |field: &str, p: &geojson::Position| -> Result<[Real; 2], ScenarioError> {
        match p.as_slice() {
            [x, y, ..] => Ok([*x, *y]),
            _ => Err(err(file, field, "a position needs two coordinates [x, y]")),
        }
    };
    let mut add = |field: String, rings: &[Vec<geojson::Position>]| {
        let mut rs = Vec::with_capacity(rings.len());
        for (k, ring) in rings.iter().enumerate() {
            let mut r = Vec::with_capacity(ring.len());
            for (i, p) in ring.iter().enumerate() {
                r.push(position(&format!("{field}[{k}][{i}]"), p)?);
            }
            rs.push(r);
        }
        let poly = check_polygon(rs).map_err(|(k, m)| err(file, &format!("{field}[{k}]"), m))?;
        polygons.push(poly);
        Ok::<(), ScenarioError>(())
    };
    for (field, g) in geometries {
        let Some(g) = g else { continue };
        match &g.value {
            GeometryValue::Polygon { coordinates } => {
                add(format!("{field}.coordinates"), coordinates)?
            }
            GeometryValue::MultiPolygon { coordinates } => {
                for (j, poly) in coordinates.iter().enumerate() {
                    add(format!("{field}.coordinates[{j}]"), poly)?;
                }
            }
            other => {
                return Err(err(
                    file,
                    &format!("{field}.type"),
                    format!(
                        "is {}: obstacles are Polygon or MultiPolygon geometries",
                        other.type_name()
                    ),
                ))
            }
        }
    }
    if polygons.is_empty() {
        return Err(err(
            file,
            "file",
            "holds no Polygon or MultiPolygon: there are no obstacles to read",
        ));
    }
    let bounds = match bbox.as_deref() {
        None => None,
        Some([x0, y0, x1, y1]) => Some([*x0, *y0, *x1, *y1]),
        Some([x0, y0, _, x1, y1, _]) => Some([*x0, *y0, *x1, *y1]),
        Some(b) => {
            return Err(err(
                file,
                "bbox",
                format!("must be [xmin, ymin, xmax, ymax], got {} numbers", b.len()),
            ))
        }
    };
    if let Some(b) = bounds {
        if b.iter().any(|v| !v.is_finite()) || b[2] <= b[0] || b[3] <= b[1] {
            return Err(err(
                file,
                "bbox",
                format!("must be finite with xmin < xmax and ymin < ymax, got {b:?}"),
            ));
        }
    }
    Ok(PolygonFile { polygons, bounds })
}

/// A WKT text (one POLYGON, MULTIPOLYGON or GEOMETRYCOLLECTION of them) read from `file`.
pub fn parse_wkt(text: &str, file: &Path) -> Result<PolygonFile, ScenarioError> {
    use std::str::FromStr;
    use wkt::Wkt;
    let geom = Wkt::<Real>::from_str(text.trim())
        .map_err(|e| err(file, "file", format!("is not valid WKT: {e}")))?;
    let mut polygons = Vec::new();
    fn walk(
        g: &Wkt<Real>,
        field: &str,
        file: &Path,
        out: &mut Vec<Polygon>,
    ) -> Result<(), ScenarioError> {
        let mut add = |field: String, p: &wkt::types::Polygon<Real>| {
            let rings = p
                .rings()
                .iter()
                .map(|r| r.coords().iter().map(|c| [c.x, c.y]).collect())
                .collect();
            let poly = check_polygon(rings)
                .map_err(|(k, m)| err(file, &format!("{field} ring {k}"), m))?;
            out.push(poly);
            Ok::<(), ScenarioError>(())
        };
        match g {
            Wkt::Polygon(p) => add(field.to_string(), p),
            Wkt::MultiPolygon(mp) => {
                for (j, p) in mp.polygons().iter().enumerate() {
                    add(format!("{field} polygon {j}"), p)?;
                }
                Ok(())
            }
            Wkt::GeometryCollection(gc) => {
                for (j, g) in gc.geometries().iter().enumerate() {
                    walk(g, &format!("{field} geometry {j}"), file, out)?;
                }
                Ok(())
            }
            other => Err(err(
                file,
                field,
                format!(
                    "is a {}: obstacles are POLYGON or MULTIPOLYGON geometries",
                    wkt_name(other)
                ),
            )),
        }
    }
    let top = match &geom {
        Wkt::Polygon(_) => "POLYGON",
        Wkt::MultiPolygon(_) => "MULTIPOLYGON",
        _ => "geometry",
    };
    walk(&geom, top, file, &mut polygons)?;
    if polygons.is_empty() {
        return Err(err(
            file,
            "file",
            "holds no POLYGON: there are no obstacles to read",
        ));
    }
    Ok(PolygonFile {
        polygons,
        bounds: None,
    })
}

fn wkt_name(g: &wkt::Wkt<Real>) -> &'static str {
    use wkt::Wkt;
    match g {
        Wkt::Point(_) => "POINT",
        Wkt::LineString(_) => "LINESTRING",
        Wkt::Polygon(_) => "POLYGON",
        Wkt::MultiPoint(_) => "MULTIPOINT",
        Wkt::MultiLineString(_) => "MULTILINESTRING",
        Wkt::MultiPolygon(_) => "MULTIPOLYGON",
        Wkt::GeometryCollection(_) => "GEOMETRYCOLLECTION",
    }
}

/// The bounds of a scenario made from polygons whose file gives none: their bounding box
/// grown on every side by 5 % of its larger side plus the robot's diameter, so the robot can
/// pass round the outermost polygons.
pub fn padded_bounds(polygons: &[Polygon], robot_radius: Real) -> [Real; 4] {
    let pts: Vec<Point> = polygons.iter().flat_map(|p| p.shell.clone()).collect();
    let b = crate::geometry::Aabb::from_points(&pts)
        .unwrap_or_else(|| crate::geometry::Aabb::new(Point::default(), Point::new(1.0, 1.0)));
    let pad = 0.05 * b.width().max(b.height()) + 2.0 * robot_radius;
    [b.min.x - pad, b.min.y - pad, b.max.x + pad, b.max.y + pad]
}
