//! Map files read into occupancy grids: ROS 2 Nav2 `map_server` maps (a YAML file naming a PGM,
//! PNG or BMP image) and MovingAI benchmark maps (`.map`). Every error names the file and the
//! field, and says what is allowed.
//!
//! Frame: y up, the file's first row at the top, as the map is drawn. MovingAI cell (column c,
//! row r from the top) is the square `[c, c+1] × [H-1-r, H-r]`; a Nav2 pixel (row r from the
//! top, column c) is `[ox + c·res, ox + (c+1)·res] × [oy + (H-1-r)·res, oy + (H-r)·res]`, with
//! `origin: [ox, oy, yaw]` the pose of the lower-left pixel.

use super::cells::OccupancyGrid;
use super::scenario::{ScenarioError, MAX_MAGNITUDE};
use crate::geometry::{Point, Real};
use std::path::{Path, PathBuf};

/// What an unknown cell of a Nav2 map is (MovingAI maps have none).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Unknown {
    /// Blocked, as a careful robot treats what it has not seen (the default).
    #[default]
    Blocked,
    /// Free.
    Free,
}

/// How a Nav2 map's pixels become occupancy (the `mode` field).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MapMode {
    /// Occupied above `occupied_thresh`, free below `free_thresh`, unknown between.
    Trinary,
    /// As trinary, with the values between the thresholds scaled to 1..99 (free for a robot:
    /// only 100 is lethal) and a transparent pixel unknown.
    Scale,
    /// The pixel value itself: 0..=100 an occupancy value (100 occupied), anything else unknown.
    Raw,
}

/// The smallest cell side a map may have, metres.
pub const MIN_RESOLUTION: Real = 1e-6;

fn err(file: &Path, field: &str, message: impl Into<String>) -> ScenarioError {
    ScenarioError::new(format!("{}: {field}", file.display()), message)
}

/// Read a map file by its suffix: `.yaml`/`.yml` (Nav2 map_server) or `.map` (MovingAI).
pub fn load_map(path: &Path, unknown: Unknown) -> Result<OccupancyGrid, ScenarioError> {
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("yaml" | "yml") => load_nav2(path, unknown),
        Some("map") => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| err(path, "file", format!("cannot be read: {e}")))?;
            parse_movingai(&text, path)
        }
        _ => Err(err(
            path,
            "file",
            "is not a map file this version reads: give a Nav2 map_server YAML (.yaml) or a MovingAI map (.map)",
        )),
    }
}

/// A MovingAI `.map`: the header `type octile`, `height H`, `width W`, `map`, then H rows of
/// W characters; `@ O T W` blocked, `. G S` free. Cells are 1 x 1, the origin at (0, 0).
pub fn parse_movingai(text: &str, file: &Path) -> Result<OccupancyGrid, ScenarioError> {
    let mut lines = text.lines().enumerate();
    let mut header = |key: &str| -> Result<String, ScenarioError> {
        let (i, line) = lines.next().ok_or_else(|| {
            err(
                file,
                key,
                format!("missing: the header ends before `{key}`"),
            )
        })?;
        let mut parts = line.split_whitespace();
        match (parts.next(), parts.next()) {
            (Some(k), v) if k == key => Ok(v.unwrap_or("").to_string()),
            _ => Err(err(
                file,
                &format!("line {}", i + 1),
                format!("expected `{key}` here (a MovingAI header is type, height, width, map), got {line:?}"),
            )),
        }
    };
    header("type")?;
    let size = |v: String, key: &str| -> Result<usize, ScenarioError> {
        v.parse::<usize>()
            .ok()
            .filter(|&n| n > 0 && n <= 1 << 16)
            .ok_or_else(|| {
                err(
                    file,
                    key,
                    format!("must be a whole number in 1..=65536, got {v:?}"),
                )
            })
    };
    let h = size(header("height")?, "height")?;
    let w = size(header("width")?, "width")?;
    header("map")?;
    let mut grid = OccupancyGrid::new(w, h, 1.0, Point::new(0.0, 0.0));
    let mut rows = 0;
    for (i, line) in lines {
        let line = line.trim_end_matches('\r');
        if rows == h {
            if line.trim().is_empty() {
                continue;
            }
            return Err(err(
                file,
                &format!("line {}", i + 1),
                format!("more than the {h} rows the header gives"),
            ));
        }
        let n = line.chars().count();
        if n != w {
            return Err(err(
                file,
                &format!("line {}", i + 1),
                format!("row {rows} has {n} cells, the header says width {w}"),
            ));
        }
        for (c, ch) in line.chars().enumerate() {
            match ch {
                '@' | 'O' | 'T' | 'W' => grid.set(c, h - 1 - rows, true),
                '.' | 'G' | 'S' => {}
                _ => {
                    return Err(err(
                        file,
                        &format!("line {}", i + 1),
                        format!(
                            "unknown cell {ch:?} in column {c} (blocked: @ O T W; free: . G S)"
                        ),
                    ))
                }
            }
        }
        rows += 1;
    }
    if rows < h {
        return Err(err(
            file,
            "map",
            format!("{rows} rows, the header says height {h}"),
        ));
    }
    Ok(grid)
}

/// The fields of a Nav2 map YAML, checked.
#[derive(Debug, Clone)]
pub struct Nav2Meta {
    /// The image, resolved against the YAML's folder.
    pub image: PathBuf,
    /// Metres per pixel.
    pub resolution: Real,
    /// `[x, y, yaw]` of the lower-left pixel.
    pub origin: [Real; 3],
    /// Whether white means occupied.
    pub negate: bool,
    /// Occupancy above which a pixel is occupied.
    pub occupied_thresh: Real,
    /// Occupancy below which a pixel is free.
    pub free_thresh: Real,
    /// How pixels become occupancy.
    pub mode: MapMode,
}

/// Read and check a Nav2 map_server YAML file's fields (the image is not read).
pub fn read_nav2_yaml(path: &Path) -> Result<Nav2Meta, ScenarioError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| err(path, "file", format!("cannot be read: {e}")))?;
    parse_nav2_yaml(&text, path)
}

/// Check the fields of a Nav2 map_server YAML text read from `path` (which names the file in
/// errors and is the folder a relative `image` is taken from).
pub fn parse_nav2_yaml(text: &str, path: &Path) -> Result<Nav2Meta, ScenarioError> {
    use yaml_rust2::{Yaml, YamlLoader};
    let docs = YamlLoader::load_from_str(text)
        .map_err(|e| err(path, "file", format!("is not valid YAML: {e}")))?;
    let doc = docs.into_iter().next().unwrap_or(Yaml::Null);
    let Yaml::Hash(map) = &doc else {
        return Err(err(
            path,
            "file",
            "must be a YAML mapping of fields (image, resolution, origin, ...)",
        ));
    };
    let get = |key: &str| map.get(&Yaml::String(key.to_string()));
    let number = |key: &str, y: &Yaml| -> Result<Real, ScenarioError> {
        match y {
            Yaml::Real(s) => s.parse::<Real>().ok(),
            Yaml::Integer(i) => Some(*i as Real),
            _ => None,
        }
        .filter(|v| v.is_finite())
        .ok_or_else(|| {
            err(
                path,
                key,
                format!("must be a finite number, got {}", show(y)),
            )
        })
    };
    let required = |key: &str, what: &str| {
        get(key).ok_or_else(|| err(path, key, format!("missing: a Nav2 map gives {what}")))
    };
    let image = match required("image", "the image file (PGM, PNG or BMP)")? {
        Yaml::String(s) if !s.is_empty() => s.clone(),
        y => {
            return Err(err(
                path,
                "image",
                format!("must be a file name, got {}", show(y)),
            ))
        }
    };
    let resolution = number("resolution", required("resolution", "metres per pixel")?)?;
    if resolution <= 0.0 {
        return Err(err(
            path,
            "resolution",
            format!("must be > 0 (metres per pixel), got {resolution}"),
        ));
    }
    if !(MIN_RESOLUTION..=MAX_MAGNITUDE).contains(&resolution) {
        return Err(err(
            path,
            "resolution",
            format!("must lie in [{MIN_RESOLUTION:e}, {MAX_MAGNITUDE:e}] metres per pixel, got {resolution:e}"),
        ));
    }
    let origin = match required("origin", "the pose [x, y, yaw] of the lower-left pixel")? {
        Yaml::Array(v) if v.len() == 3 => [
            number("origin[0]", &v[0])?,
            number("origin[1]", &v[1])?,
            number("origin[2]", &v[2])?,
        ],
        y => {
            return Err(err(
                path,
                "origin",
                format!("must be [x, y, yaw], got {}", show(y)),
            ))
        }
    };
    if let Some(k) = (0..2).find(|&k| origin[k].abs() > MAX_MAGNITUDE) {
        return Err(err(
            path,
            &format!("origin[{k}]"),
            format!(
                "{:e} is out of range: a map must lie within +/-{MAX_MAGNITUDE:e} m (shift it to a local origin)",
                origin[k]
            ),
        ));
    }
    let negate = match required("negate", "negate (0 or 1)")? {
        Yaml::Integer(i) if *i == 0 || *i == 1 => *i == 1,
        Yaml::Boolean(b) => *b,
        y => {
            return Err(err(
                path,
                "negate",
                format!("must be 0 or 1, got {}", show(y)),
            ))
        }
    };
    let thresh = |key: &str| -> Result<Real, ScenarioError> {
        let v = number(key, required(key, &format!("{key} (between 0 and 1)"))?)?;
        if (0.0..=1.0).contains(&v) {
            Ok(v)
        } else {
            Err(err(path, key, format!("must be in [0, 1], got {v}")))
        }
    };
    let occupied_thresh = thresh("occupied_thresh")?;
    let free_thresh = thresh("free_thresh")?;
    if free_thresh >= occupied_thresh {
        return Err(err(
            path,
            "free_thresh",
            format!("must be below occupied_thresh ({occupied_thresh}), got {free_thresh}"),
        ));
    }
    let mode = match get("mode") {
        None => MapMode::Trinary,
        Some(Yaml::String(s)) => match s.as_str() {
            "trinary" => MapMode::Trinary,
            "scale" => MapMode::Scale,
            "raw" => MapMode::Raw,
            other => {
                return Err(err(
                    path,
                    "mode",
                    format!("must be trinary, scale or raw, got {other:?}"),
                ))
            }
        },
        Some(y) => {
            return Err(err(
                path,
                "mode",
                format!("must be trinary, scale or raw, got {}", show(y)),
            ))
        }
    };
    let dir = path.parent().unwrap_or(Path::new("."));
    Ok(Nav2Meta {
        image: dir.join(image),
        resolution,
        origin,
        negate,
        occupied_thresh,
        free_thresh,
        mode,
    })
}

fn show(y: &yaml_rust2::Yaml) -> String {
    use yaml_rust2::Yaml;
    match y {
        Yaml::Real(s) => s.clone(),
        Yaml::Integer(i) => i.to_string(),
        Yaml::String(s) => format!("{s:?}"),
        Yaml::Boolean(b) => b.to_string(),
        Yaml::Array(_) => "a list".into(),
        Yaml::Hash(_) => "a mapping".into(),
        Yaml::Null => "nothing".into(),
        _ => "an unreadable value".into(),
    }
}

/// A Nav2 map: its YAML, then its image, each pixel read as map_server reads it.
pub fn load_nav2(path: &Path, unknown: Unknown) -> Result<OccupancyGrid, ScenarioError> {
    let meta = read_nav2_yaml(path)?;
    unrotated(&meta, path)?;
    let reader = image::ImageReader::open(&meta.image).map_err(|e| {
        err(
            path,
            "image",
            format!("{} cannot be read: {e}", meta.image.display()),
        )
    })?;
    nav2_from_image(reader, &meta, unknown, path)
}

/// A Nav2 map from its checked fields and the bytes of its image (as the file at
/// `meta.image` would hold them); `yaml` names the map in errors.
pub fn nav2_from_image_bytes(
    bytes: &[u8],
    meta: &Nav2Meta,
    unknown: Unknown,
    yaml: &Path,
) -> Result<OccupancyGrid, ScenarioError> {
    unrotated(meta, yaml)?;
    let reader = image::ImageReader::new(std::io::BufReader::new(std::io::Cursor::new(bytes)));
    nav2_from_image(reader, meta, unknown, yaml)
}

/// A map whose origin has no yaw (rotated maps are refused, naming `origin`).
fn unrotated(meta: &Nav2Meta, yaml: &Path) -> Result<(), ScenarioError> {
    if meta.origin[2] == 0.0 {
        return Ok(());
    }
    Err(err(
        yaml,
        "origin",
        format!(
            "a rotated map (yaw {}) is not supported yet: rotate the image so that yaw is 0",
            meta.origin[2]
        ),
    ))
}

fn nav2_from_image<R: std::io::BufRead + std::io::Seek>(
    reader: image::ImageReader<R>,
    meta: &Nav2Meta,
    unknown: Unknown,
    yaml: &Path,
) -> Result<OccupancyGrid, ScenarioError> {
    let img = read_image(reader, &meta.image, yaml)?;
    let far = [
        meta.origin[0] + Real::from(img.width()) * meta.resolution,
        meta.origin[1] + Real::from(img.height()) * meta.resolution,
    ];
    if far.iter().any(|v| v.abs() > MAX_MAGNITUDE) {
        return Err(err(
            yaml,
            "resolution",
            format!(
                "{} x {} pixels of {} m from the origin reach ({:e}, {:e}): a map must lie within +/-{MAX_MAGNITUDE:e} m",
                img.width(),
                img.height(),
                meta.resolution,
                far[0],
                far[1]
            ),
        ));
    }
    Ok(nav2_grid(&img, meta, unknown))
}

fn read_image<R: std::io::BufRead + std::io::Seek>(
    reader: image::ImageReader<R>,
    image: &Path,
    yaml: &Path,
) -> Result<image::DynamicImage, ScenarioError> {
    use image::ImageFormat;
    let field = |m: String| err(yaml, "image", m);
    let reader = reader
        .with_guessed_format()
        .map_err(|e| field(format!("{} cannot be read: {e}", image.display())))?;
    match reader.format() {
        Some(ImageFormat::Pnm | ImageFormat::Png | ImageFormat::Bmp) => {}
        _ => {
            return Err(field(format!(
                "{} is not a PGM, PNG or BMP image",
                image.display()
            )))
        }
    }
    let img = reader
        .decode()
        .map_err(|e| field(format!("{} cannot be decoded: {e}", image.display())))?;
    if img.width() == 0 || img.height() == 0 {
        return Err(field(format!("{} has no pixels", image.display())));
    }
    Ok(img)
}

/// Occupancy of one pixel as map_server computes it: 100 occupied, 0 free, -1 unknown, or a
/// value between.
pub fn nav2_value(rgba: [u16; 4], has_alpha: bool, meta: &Nav2Meta) -> i8 {
    let q = 65535.0;
    let (r, g, b, a) = (
        rgba[0] as Real,
        rgba[1] as Real,
        rgba[2] as Real,
        rgba[3] as Real,
    );
    // Trinary mode averages the alpha in with the colours.
    let shade = if meta.mode == MapMode::Trinary && has_alpha {
        (r + g + b + a) / 4.0 / q
    } else {
        (r + g + b) / 3.0 / q
    };
    let occ = if meta.negate { shade } else { 1.0 - shade };
    match meta.mode {
        MapMode::Trinary => {
            if meta.occupied_thresh < occ {
                100
            } else if occ < meta.free_thresh {
                0
            } else {
                -1
            }
        }
        MapMode::Scale => {
            if has_alpha && rgba[3] != u16::MAX {
                -1
            } else if meta.occupied_thresh < occ {
                100
            } else if occ < meta.free_thresh {
                0
            } else {
                ((occ - meta.free_thresh) / (meta.occupied_thresh - meta.free_thresh) * 100.0)
                    .round() as i8
            }
        }
        MapMode::Raw => {
            let v = (shade * 255.0).round();
            if (0.0..=100.0).contains(&v) {
                v as i8
            } else {
                -1
            }
        }
    }
}

fn nav2_grid(img: &image::DynamicImage, meta: &Nav2Meta, unknown: Unknown) -> OccupancyGrid {
    let (w, h) = (img.width() as usize, img.height() as usize);
    let has_alpha = img.color().has_alpha();
    let origin = Point::new(meta.origin[0], meta.origin[1]);
    let mut grid = OccupancyGrid::new(w, h, meta.resolution, origin);
    let mut mark = |x: usize, y: usize, v: i8| {
        if v == 100 || (v == -1 && unknown == Unknown::Blocked) {
            grid.set(x, h - 1 - y, true);
        }
    };
    if let image::DynamicImage::ImageLuma8(buf) = img {
        // The usual map: one byte a pixel, read in place (256 shades, each judged once).
        let mut table = [0i8; 256];
        for (v, t) in table.iter_mut().enumerate() {
            let q = v as u16 * 257;
            *t = nav2_value([q, q, q, u16::MAX], false, meta);
        }
        for (i, &p) in buf.as_raw().iter().enumerate() {
            mark(i % w, i / w, table[p as usize]);
        }
    } else {
        for (x, y, p) in img.to_rgba16().enumerate_pixels() {
            mark(x as usize, y as usize, nav2_value(p.0, has_alpha, meta));
        }
    }
    grid
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str, body: &[u8]) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("mrrt-maps-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, body).unwrap();
        p
    }

    #[test]
    fn a_movingai_map_is_read_top_row_first() {
        let text = "type octile\nheight 3\nwidth 4\nmap\n@...\n.T..\n...W\n";
        let g = parse_movingai(text, Path::new("m.map")).unwrap();
        assert_eq!((g.width(), g.height(), g.blocked_count()), (4, 3, 3));
        // File row 0 is the top: '@' at column 0 is cell (0, 2).
        assert!(g.is_blocked(0, 2) && g.is_blocked(1, 1) && g.is_blocked(3, 0));
        assert!(!g.is_blocked(0, 0));
    }

    #[test]
    fn a_bad_movingai_map_names_the_line() {
        for (text, want) in [
            (
                "type octile\nheight 2\nwidth 3\nmap\n...\n..\n",
                "line 6: row 1 has 2 cells",
            ),
            ("type octile\nheight 2\nwidth 3\nmap\n...\n", "map: 1 rows"),
            ("type octile\nheight x\n", "height: must be a whole number"),
            ("type octile\nwidth 3\n", "line 2: expected `height`"),
            (
                "type octile\nheight 1\nwidth 2\nmap\n.?\n",
                "unknown cell '?'",
            ),
        ] {
            let e = parse_movingai(text, Path::new("m.map"))
                .unwrap_err()
                .to_string();
            assert!(e.starts_with("m.map: ") && e.contains(want), "{e}");
        }
    }

    #[test]
    fn nav2_pixels_follow_map_server() {
        let meta = Nav2Meta {
            image: PathBuf::new(),
            resolution: 0.05,
            origin: [0.0; 3],
            negate: false,
            occupied_thresh: 0.65,
            free_thresh: 0.196,
            mode: MapMode::Trinary,
        };
        let grey = |v: u8| [v as u16 * 257, v as u16 * 257, v as u16 * 257, u16::MAX];
        assert_eq!(nav2_value(grey(0), false, &meta), 100); // black: occupied
        assert_eq!(nav2_value(grey(254), false, &meta), 0); // white: free
        assert_eq!(nav2_value(grey(205), false, &meta), -1); // map_saver's grey: unknown
        let neg = Nav2Meta {
            negate: true,
            ..meta.clone()
        };
        assert_eq!(nav2_value(grey(0), false, &neg), 0);
        let scale = Nav2Meta {
            mode: MapMode::Scale,
            ..meta.clone()
        };
        // (1 - 150/255 - 0.196) / (0.65 - 0.196) = 0.475: 48 of 100.
        assert_eq!(nav2_value(grey(150), false, &scale), 48);
        assert_eq!(nav2_value([0, 0, 0, 0], true, &scale), -1);
        let raw = Nav2Meta {
            mode: MapMode::Raw,
            ..meta
        };
        assert_eq!(nav2_value(grey(100), false, &raw), 100);
        assert_eq!(nav2_value(grey(40), false, &raw), 40);
        assert_eq!(nav2_value(grey(255), false, &raw), -1);
    }

    #[test]
    fn a_nav2_map_loads_with_its_image_and_reports_bad_fields() {
        // A 3 x 2 binary PGM: top row black, white, grey; bottom row white.
        let mut pgm = b"P5\n3 2\n255\n".to_vec();
        pgm.extend([0u8, 254, 205, 254, 254, 254]);
        tmp("t.pgm", &pgm);
        let yaml = tmp(
            "t.yaml",
            b"image: t.pgm\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
        );
        let g = load_nav2(&yaml, Unknown::Blocked).unwrap();
        assert_eq!((g.width(), g.height(), g.blocked_count()), (3, 2, 2));
        assert!(g.is_blocked(0, 1) && g.is_blocked(2, 1) && !g.is_blocked(1, 1));
        assert_eq!(g.origin(), Point::new(1.0, 2.0));
        assert_eq!(load_nav2(&yaml, Unknown::Free).unwrap().blocked_count(), 1);
        for (body, want) in [
            ("image: t.pgm\nresolution: 0\norigin: [0,0,0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.1\n", "resolution: must be > 0"),
            ("image: t.pgm\nresolution: 1\norigin: [0,0,0]\nnegate: 0\noccupied_thresh: 1.5\nfree_thresh: 0.1\n", "occupied_thresh: must be in [0, 1]"),
            ("image: t.pgm\nresolution: 1\norigin: [0,0,0]\nnegate: 0\noccupied_thresh: 0.5\nfree_thresh: 0.6\n", "free_thresh: must be below"),
            ("image: t.pgm\nresolution: 1\norigin: [0,0,0]\nnegate: 0\noccupied_thresh: 0.5\nfree_thresh: 0.1\nmode: fancy\n", "mode: must be trinary"),
            ("image: none.pgm\nresolution: 1\norigin: [0,0,0]\nnegate: 0\noccupied_thresh: 0.5\nfree_thresh: 0.1\n", "image: "),
            ("image: t.yaml\nresolution: 1\norigin: [0,0,0]\nnegate: 0\noccupied_thresh: 0.5\nfree_thresh: 0.1\n", "is not a PGM, PNG or BMP"),
            ("resolution: 1\n", "image: missing"),
            ("image: t.pgm\nresolution: 1\norigin: [0,0]\nnegate: 0\noccupied_thresh: 0.5\nfree_thresh: 0.1\n", "origin: must be [x, y, yaw]"),
            ("- a\n- b\n", "must be a YAML mapping"),
        ] {
            let bad = tmp("bad.yaml", body.as_bytes());
            let e = load_nav2(&bad, Unknown::Blocked).unwrap_err().to_string();
            assert!(e.contains("bad.yaml: ") && e.contains(want), "{e}");
        }
    }
}
