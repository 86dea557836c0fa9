//! Cross-sections of floating OWCs: solid pieces (closed polygons, rigidly joined above water)
//! and the chamber's internal free surface between two of them (PHYSICS.md §1, §3).

use std::path::{Path, PathBuf};

use crate::error::{Error, Number, Result};

/// A point (x, z), m.
pub type Point = [f64; 2];

/// A validated section in water of depth h.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// Solid pieces, each a closed polygon in counter-clockwise order (last vertex ≠ first).
    pub pieces: Vec<Vec<Point>>,
    /// The chamber's free surface [x_start, x_end] at z = 0, m (the piston), if any.
    pub chamber: Option<(f64, f64)>,
    /// Water depth h, m.
    pub water_depth_m: f64,
    /// The file the section was read from (named in messages).
    pub origin: PathBuf,
    /// The case field of the section, e.g. `hydrodynamics.polygons` (named in messages).
    pub field: String,
}

/// A point as messages print it: `(x, z)` with compact numbers.
fn point_text(p: Point) -> String {
    format!("({}, {})", Number(p[0]), Number(p[1]))
}

/// Where a piece meets the still water level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waterline {
    /// Left end x_a, m.
    pub start_x_m: f64,
    /// Right end x_b, m.
    pub end_x_m: f64,
}

/// The classic floating two-wall OWC: two rectangular walls around the chamber.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoWall {
    /// Width of the chamber between the inner faces of the walls, m.
    pub chamber_width_m: f64,
    /// Draft of the front (−x, upwave) wall, m.
    pub front_draft_m: f64,
    /// Thickness of the front wall, m.
    pub front_thickness_m: f64,
    /// Draft of the rear (+x) wall, m.
    pub rear_draft_m: f64,
    /// Thickness of the rear wall, m.
    pub rear_thickness_m: f64,
    /// x of the chamber centre from the pitch axis, m.
    pub chamber_centre_x_m: f64,
    /// Height of the walls above the water (they join through the roof), m.
    pub freeboard_m: f64,
}

impl TwoWall {
    /// The pieces and chamber of this OWC.
    pub fn pieces(&self) -> (Vec<Vec<Point>>, (f64, f64)) {
        let c = self.chamber_centre_x_m;
        let half = 0.5 * self.chamber_width_m;
        let top = self.freeboard_m;
        let rectangle = |x0: f64, x1: f64, draft: f64| vec![[x0, -draft], [x1, -draft], [x1, top], [x0, top]];
        let front = rectangle(c - half - self.front_thickness_m, c - half, self.front_draft_m);
        let rear = rectangle(c + half, c + half + self.rear_thickness_m, self.rear_draft_m);
        (vec![front, rear], (c - half, c + half))
    }
}

/// Twice the signed area of a polygon (positive when counter-clockwise), m².
fn twice_signed_area(polygon: &[Point]) -> f64 {
    (0..polygon.len())
        .map(|i| {
            let [x0, z0] = polygon[i];
            let [x1, z1] = polygon[(i + 1) % polygon.len()];
            x0 * z1 - x1 * z0
        })
        .sum()
}

fn segments_cross(a: Point, b: Point, c: Point, d: Point) -> bool {
    let orient = |p: Point, q: Point, r: Point| (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
    let (d1, d2) = (orient(c, d, a), orient(c, d, b));
    let (d3, d4) = (orient(a, b, c), orient(a, b, d));
    (d1 * d2 < 0.0) && (d3 * d4 < 0.0)
}

/// Distance from p to the segment ab, m.
fn point_segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let (ab, ap) = ([b[0] - a[0], b[1] - a[1]], [p[0] - a[0], p[1] - a[1]]);
    let length2 = ab[0] * ab[0] + ab[1] * ab[1];
    let t = ((ap[0] * ab[0] + ap[1] * ab[1]) / length2).clamp(0.0, 1.0);
    (ap[0] - t * ab[0]).hypot(ap[1] - t * ab[1])
}

/// Whether p lies strictly inside the polygon (even-odd rule; vertices in order, not repeated).
fn inside(p: Point, polygon: &[Point]) -> bool {
    let n = polygon.len();
    let mut crossings = 0;
    for i in 0..n {
        let (a, b) = (polygon[i], polygon[(i + 1) % n]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if x > p[0] {
                crossings += 1;
            }
        }
    }
    crossings % 2 == 1
}

impl Section {
    /// Validates pieces given as closed polygons (the last vertex repeats the first) and an
    /// optional chamber interval; `field` names the case field in messages.
    pub fn new(
        closed_polygons: &[Vec<Point>],
        chamber: Option<(f64, f64)>,
        water_depth_m: f64,
        origin: &Path,
        field: &str,
    ) -> Result<Section> {
        let invalid = |what: String, rule: String| Error::invalid(origin, format!("{field}{what}"), rule);
        if closed_polygons.is_empty() {
            return Err(invalid(
                ".pieces".into(),
                "the section needs at least one solid piece".into(),
            ));
        }
        let mut pieces = Vec::new();
        for (p, polygon) in closed_polygons.iter().enumerate() {
            let name = format!(".pieces[{p}]");
            if polygon.len() < 4 {
                return Err(invalid(
                    name,
                    "a closed polygon needs at least 3 vertices and the repeated first one".into(),
                ));
            }
            if polygon.iter().flatten().any(|v| !v.is_finite()) {
                return Err(invalid(name, "vertices must be finite numbers (m)".into()));
            }
            if polygon[0] != polygon[polygon.len() - 1] {
                return Err(invalid(
                    name,
                    format!(
                        "open polygon: the last vertex {} must repeat the first {} (m)",
                        point_text(polygon[polygon.len() - 1]),
                        point_text(polygon[0])
                    ),
                ));
            }
            let mut vertices: Vec<Point> = polygon[..polygon.len() - 1].to_vec();
            let n = vertices.len();
            for i in 0..n {
                if vertices[i] == vertices[(i + 1) % n] {
                    return Err(invalid(name, format!("vertex {i} is repeated")));
                }
                for j in (i + 2)..n {
                    if i == 0 && j == n - 1 {
                        continue;
                    }
                    if segments_cross(vertices[i], vertices[(i + 1) % n], vertices[j], vertices[(j + 1) % n]) {
                        return Err(invalid(
                            name,
                            format!("self-intersecting polygon: edges {i} and {j} cross"),
                        ));
                    }
                }
            }
            let area = twice_signed_area(&vertices);
            if area.abs() < 1e-12 {
                return Err(invalid(
                    name,
                    "the polygon encloses no area (zero thickness cannot be meshed)".into(),
                ));
            }
            if area < 0.0 {
                vertices.reverse();
            }
            if let Some(v) = vertices.iter().find(|v| v[1] <= -water_depth_m) {
                return Err(invalid(
                    name,
                    format!(
                        "vertex {} lies at or below the seabed z = −{} m: walls deeper than the water",
                        point_text(*v),
                        Number(water_depth_m)
                    ),
                ));
            }
            if vertices.iter().all(|v| v[1] >= 0.0) {
                return Err(invalid(name, "the piece lies entirely above the water".into()));
            }
            pieces.push(vertices);
        }
        let section = Section {
            pieces,
            chamber,
            water_depth_m,
            origin: origin.to_path_buf(),
            field: field.to_string(),
        };
        let mut waterlines = Vec::new();
        for (p, piece) in section.pieces.iter().enumerate() {
            match section.waterline(p)? {
                Some(w) => waterlines.push((w, p)),
                None if piece.iter().any(|v| v[1] >= 0.0) => {
                    return Err(invalid(
                        format!(".pieces[{p}]"),
                        "a piece must cross the still water level exactly twice, or lie fully under it".into(),
                    ))
                }
                None => {}
            }
        }
        waterlines.sort_by(|a, b| a.0.start_x_m.total_cmp(&b.0.start_x_m));
        for pair in waterlines.windows(2) {
            if pair[1].0.start_x_m <= pair[0].0.end_x_m {
                return Err(invalid(
                    ".pieces".into(),
                    format!(
                        "pieces {} and {} overlap at the still water level",
                        pair[0].1, pair[1].1
                    ),
                ));
            }
        }
        if waterlines.is_empty() {
            return Err(invalid(
                ".pieces".into(),
                "no piece pierces the still water level: the body cannot float".into(),
            ));
        }
        if let Some((start, end)) = chamber {
            if !(start.is_finite() && end.is_finite() && end > start) {
                return Err(invalid(
                    ".chamber_free_surface_m".into(),
                    format!(
                        "a chamber with no free surface: [{}, {}] m must have end > start",
                        Number(start),
                        Number(end)
                    ),
                ));
            }
            let scale = 1e-9 * (1.0 + start.abs() + end.abs());
            let matches = waterlines
                .windows(2)
                .any(|w| (w[0].0.end_x_m - start).abs() <= scale && (w[1].0.start_x_m - end).abs() <= scale);
            if !matches {
                return Err(invalid(
                    ".chamber_free_surface_m".into(),
                    format!(
                        "[{}, {}] m must be exactly the free surface between two pieces' waterlines ({})",
                        Number(start),
                        Number(end),
                        waterlines
                            .iter()
                            .map(|(w, _)| format!("[{}, {}]", Number(w.start_x_m), Number(w.end_x_m)))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            }
        }
        for (p, piece) in section.pieces.iter().enumerate() {
            for (q, other) in section.pieces.iter().enumerate().skip(p + 1) {
                let crossing = (0..piece.len()).any(|i| {
                    (0..other.len()).any(|j| {
                        segments_cross(
                            piece[i],
                            piece[(i + 1) % piece.len()],
                            other[j],
                            other[(j + 1) % other.len()],
                        )
                    })
                });
                if crossing {
                    return Err(invalid(".pieces".into(), format!("pieces {p} and {q} intersect")));
                }
                // Pieces that touch leave no water between them at the contact (a sealed pocket,
                // coincident panels); one inside the other is no fluid boundary at all.
                let scale = piece.iter().chain(other).flatten().fold(0.0f64, |m, v| m.max(v.abs()));
                let gap = (0..piece.len())
                    .flat_map(|i| (0..other.len()).map(move |j| (i, j)))
                    .map(|(i, j)| {
                        let (a, b) = (piece[i], piece[(i + 1) % piece.len()]);
                        let (c, d) = (other[j], other[(j + 1) % other.len()]);
                        point_segment_distance(a, c, d)
                            .min(point_segment_distance(b, c, d))
                            .min(point_segment_distance(c, a, b))
                            .min(point_segment_distance(d, a, b))
                    })
                    .fold(f64::INFINITY, f64::min);
                if gap <= 1e-9 * (1.0 + scale) {
                    return Err(invalid(
                        ".pieces".into(),
                        format!("pieces {p} and {q} touch: there must be water between the pieces of a section"),
                    ));
                }
                for (inner, outer, a, b) in [(other, piece, q, p), (piece, other, p, q)] {
                    if inside(inner[0], outer) {
                        return Err(invalid(".pieces".into(), format!("piece {a} lies inside piece {b}")));
                    }
                }
            }
        }
        Ok(section)
    }

    /// The waterline of piece `p`, or `None` if it lies fully under water. Errors when the piece
    /// crosses z = 0 other than twice.
    pub fn waterline(&self, p: usize) -> Result<Option<Waterline>> {
        let piece = &self.pieces[p];
        let n = piece.len();
        let mut crossings = Vec::new();
        for i in 0..n {
            let (a, b) = (piece[i], piece[(i + 1) % n]);
            let (wet_a, wet_b) = (a[1] < 0.0, b[1] < 0.0);
            if wet_a != wet_b {
                let t = a[1] / (a[1] - b[1]);
                crossings.push(a[0] + t * (b[0] - a[0]));
            }
        }
        match crossings.len() {
            0 => Ok(None),
            2 => Ok(Some(Waterline {
                start_x_m: crossings[0].min(crossings[1]),
                end_x_m: crossings[0].max(crossings[1]),
            })),
            k => Err(Error::invalid(
                &self.origin,
                format!("{}.pieces[{p}]", self.field),
                format!("crosses the still water level {k} times; a piece must cross it exactly twice"),
            )),
        }
    }

    /// The submerged boundary of piece `p` traversed with the water on the left (clockwise
    /// around the piece): from the right waterline point to the left one, or closed when the piece
    /// is fully submerged (then the first point is repeated at the end).
    pub fn wetted_chain(&self, p: usize) -> Vec<Point> {
        let piece = &self.pieces[p];
        let n = piece.len();
        // Counter-clockwise: the downward crossing starts the submerged run, the upward one ends it.
        let mut chain = Vec::new();
        let start = (0..n).find(|&i| piece[i][1] >= 0.0 && piece[(i + 1) % n][1] < 0.0);
        match start {
            None => {
                chain.extend(piece.iter().copied());
                chain.push(piece[0]);
            }
            Some(i0) => {
                let cross = |a: Point, b: Point| {
                    let t = a[1] / (a[1] - b[1]);
                    [a[0] + t * (b[0] - a[0]), 0.0]
                };
                chain.push(cross(piece[i0], piece[(i0 + 1) % n]));
                let mut i = (i0 + 1) % n;
                while piece[i][1] < 0.0 {
                    chain.push(piece[i]);
                    let next = (i + 1) % n;
                    if piece[next][1] >= 0.0 {
                        chain.push(cross(piece[i], piece[next]));
                        break;
                    }
                    i = next;
                }
            }
        }
        chain.reverse();
        chain
    }

    /// Waterlines of the piercing pieces, sorted by x.
    pub fn waterlines(&self) -> Vec<(usize, Waterline)> {
        let mut lines: Vec<(usize, Waterline)> = (0..self.pieces.len())
            .filter_map(|p| self.waterline(p).ok().flatten().map(|w| (p, w)))
            .collect();
        lines.sort_by(|a, b| a.1.start_x_m.total_cmp(&b.1.start_x_m));
        lines
    }

    /// Horizontal extent of the pieces, m.
    pub fn x_range(&self) -> (f64, f64) {
        let xs = self.pieces.iter().flatten().map(|v| v[0]);
        (
            xs.clone().fold(f64::INFINITY, f64::min),
            xs.fold(f64::NEG_INFINITY, f64::max),
        )
    }

    /// Smallest feature: the shortest wetted edge, wall thickness or gap, m.
    pub fn smallest_feature_m(&self) -> f64 {
        let mut smallest = f64::INFINITY;
        for p in 0..self.pieces.len() {
            let chain = self.wetted_chain(p);
            for w in chain.windows(2) {
                smallest = smallest.min(((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt());
            }
        }
        let lines = self.waterlines();
        for (_, w) in &lines {
            smallest = smallest.min(w.end_x_m - w.start_x_m);
        }
        for pair in lines.windows(2) {
            smallest = smallest.min(pair[1].1.start_x_m - pair[0].1.end_x_m);
        }
        smallest
    }

    /// Submerged area (m² per unit width) and its centroid (x, z) of every piece together.
    pub fn displaced_area(&self) -> (f64, Point) {
        let (mut area, mut mx, mut mz) = (0.0, 0.0, 0.0);
        for piece in &self.pieces {
            let clipped = clip_below_waterline(piece);
            let n = clipped.len();
            for i in 0..n {
                let [x0, z0] = clipped[i];
                let [x1, z1] = clipped[(i + 1) % n];
                let cross = x0 * z1 - x1 * z0;
                area += 0.5 * cross;
                mx += (x0 + x1) * cross / 6.0;
                mz += (z0 + z1) * cross / 6.0;
            }
        }
        (area, [mx / area, mz / area])
    }
}

/// The part of a counter-clockwise polygon with z ≤ 0 (Sutherland–Hodgman on one half-plane).
fn clip_below_waterline(polygon: &[Point]) -> Vec<Point> {
    let n = polygon.len();
    let mut out = Vec::new();
    for i in 0..n {
        let (a, b) = (polygon[i], polygon[(i + 1) % n]);
        let (in_a, in_b) = (a[1] <= 0.0, b[1] <= 0.0);
        if in_a {
            out.push(a);
        }
        if in_a != in_b {
            let t = a[1] / (a[1] - b[1]);
            out.push([a[0] + t * (b[0] - a[0]), 0.0]);
        }
    }
    out
}
