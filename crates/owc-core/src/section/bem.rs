//! Rankine-source boundary elements for the 2D (x, z) section in finite depth, with the seabed
//! taken exactly by an image source and the far field by eigenfunction expansions
//! (propagating and evanescent modes, PHYSICS §2) at the two truncation boundaries.
//!
//! Green's second identity with G = −(1/2π)(ln r + ln r′) (r′ from the image below z = −h):
//!     ½ φ_i + Σ_j H_ij φ_j − Σ_j G_ij q_j = 0,    q = ∂φ/∂n, n out of the fluid,
//! piecewise-constant panels, collocation at their midpoints, the panel integrals in closed form.
//! Boundary conditions: hull and chamber lid (the rigid piston) q = n_j of the mode; free surface
//! q = (ω²/g) φ; truncation q = T φ (+ the incident wave's part), T the Dirichlet-to-Neumann map of
//! the outgoing modes. Direct Rankine formulation over the whole fluid boundary: no irregular
//! frequencies. H and G do not depend on ω; [`super::solver`] factors what does not depend on ω
//! once per mesh, so each frequency costs one LU of about half the panels' size.

use std::f64::consts::PI;

use faer::prelude::*;
use num_complex::Complex64;
use rayon::prelude::*;

use super::geometry::{Point, Section};
use crate::error::{Error, Number, Result};
use crate::waves;

/// Role of a panel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PanelKind {
    /// Open free surface, z = 0.
    FreeSurface,
    /// Wetted hull.
    Hull,
    /// Chamber free surface (the piston), z = 0.
    Lid,
    /// Truncation boundary at x = x_L (outward normal −x).
    TruncationLeft,
    /// Truncation boundary at x = x_R (outward normal +x).
    TruncationRight,
}

/// Order of convergence of the panel method on the graded meshes, as measured between the
/// levels h/4, h/8, h/16 (median 1.86–1.89 over four sections; docs/SECTION_SOLVER.md): the
/// Richardson exponent where an entry's own observed order is not meaningful
/// ([`super::richardson`]).
pub const RICHARDSON_ORDER: f64 = 1.9;

/// A straight boundary panel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Panel {
    /// First end, m.
    pub start: Point,
    /// Second end, m.
    pub end: Point,
    /// What boundary it belongs to.
    pub kind: PanelKind,
}

impl Panel {
    /// Length, m.
    pub fn length(&self) -> f64 {
        (self.end[0] - self.start[0]).hypot(self.end[1] - self.start[1])
    }
    /// Midpoint (the collocation point), m.
    pub fn midpoint(&self) -> Point {
        [0.5 * (self.start[0] + self.end[0]), 0.5 * (self.start[1] + self.end[1])]
    }
    /// Unit normal out of the fluid (the fluid lies to the left of start → end).
    pub fn normal(&self) -> Point {
        let l = self.length();
        [(self.end[1] - self.start[1]) / l, -(self.end[0] - self.start[0]) / l]
    }
}

/// Mesh resolution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshOptions {
    /// Target panel size on the free surface and the truncation boundaries, m.
    pub panel_size_m: f64,
    /// Largest panel size on the hull and the chamber lid, m (near small features the panels
    /// are smaller: `panels_per_feature`).
    pub body_panel_size_m: f64,
    /// Distance from the body to each truncation boundary, m.
    pub truncation_distance_m: f64,
    /// Fewest panels on any straight edge.
    pub minimum_panels_per_edge: usize,
    /// Grading exponent q of the panels towards the ends of hull, lid and free-surface edges.
    pub grading: f64,
    /// Panels across each local feature of an edge (its own length, the wall thickness or gap it
    /// faces), and no end panel larger than a neighbouring edge's feature size (the local
    /// grading rule, docs/SECTION_SOLVER.md).
    pub panels_per_feature: f64,
    /// Every panel of the base mesh split into this many (1: the base mesh; [`Self::refined`]
    /// doubles it, so successive levels are nested).
    pub subdivisions: usize,
    /// Solve on this mesh and on the ones with every panel halved and quartered, and extrapolate
    /// (Richardson with the observed order per entry, docs/SECTION_SOLVER.md).
    pub richardson_extrapolation: bool,
    /// Split a mirror-symmetric mesh into even and odd half-size systems (same answer, a quarter
    /// of the LU work).
    pub exploit_symmetry: bool,
}

/// The panels of a section, ordered along the fluid boundary.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// Panels.
    pub panels: Vec<Panel>,
    /// Water depth, m.
    pub water_depth_m: f64,
}

/// The node of `count` panels graded with exponent q at parameter u = i / count.
fn graded_point(start: Point, end: Point, u: f64, grading: f64) -> Point {
    // Grading exponent q ≥ 1 clusters panels at both ends (corners, where the flow is singular):
    // s = ½ (2u)^q on the first half, mirrored on the second; q = 1 is uniform.
    let s = if u <= 0.5 {
        0.5 * (2.0 * u).powf(grading)
    } else {
        1.0 - 0.5 * (2.0 * (1.0 - u)).powf(grading)
    };
    [start[0] + s * (end[0] - start[0]), start[1] + s * (end[1] - start[1])]
}

/// One straight edge of the fluid boundary and its panel count (before any allocation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannedEdge {
    /// First end, m.
    pub start: Point,
    /// Second end, m.
    pub end: Point,
    /// What boundary it belongs to.
    pub kind: PanelKind,
    /// Whether its panels are graded towards both ends.
    pub graded: bool,
    /// Panels on it (saturating: absurd options give `usize::MAX`, never an overflow).
    pub panels: usize,
}

/// Closest distance from p to the segment ab, m.
fn point_segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let (ab, ap) = ([b[0] - a[0], b[1] - a[1]], [p[0] - a[0], p[1] - a[1]]);
    let length2 = ab[0] * ab[0] + ab[1] * ab[1];
    let t = if length2 > 0.0 {
        ((ap[0] * ab[0] + ap[1] * ab[1]) / length2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (ap[0] - t * ab[0]).hypot(ap[1] - t * ab[1])
}

/// Points along an edge at which the gap it faces is measured.
const FACING_SAMPLES: usize = 16;

impl MeshOptions {
    /// The same mesh with every panel halved (nested: every node of this mesh is a node of the
    /// refined one).
    pub fn refined(&self) -> MeshOptions {
        MeshOptions {
            subdivisions: self.subdivisions.saturating_mul(2),
            richardson_extrapolation: false,
            ..*self
        }
    }

    /// The mesh levels [`crate::section::SectionModel::database`] solves on: this mesh alone, or
    /// with Richardson extrapolation this mesh, the one with every panel halved and the one with
    /// every panel quartered.
    pub fn levels(&self) -> Vec<MeshOptions> {
        let base = MeshOptions {
            richardson_extrapolation: false,
            ..*self
        };
        if self.richardson_extrapolation {
            let fine = base.refined();
            vec![base, fine, fine.refined()]
        } else {
            vec![base]
        }
    }
}

/// The edges of the fluid boundary of `section` in the order [`Mesh::new`] meshes them, with
/// their panel counts: left truncation (down), right truncation (up), the still water level from
/// right to left with detours around the pieces, then the fully submerged pieces. Nothing is
/// allocated per panel, so this is how the work of a mesh is known before it is built.
///
/// Panel size of an edge (the local grading rule): its feature length ℓ is the smaller of its
/// own length and the gap it faces (the nearest boundary that is closer to a point of the edge
/// than the edge's own ends are: a wall's thickness, the water between two pieces), and its
/// middle panels are at most min(cap, ℓ / panels_per_feature), cap the far-field size (free
/// surface) or the body size (hull, lid). Its end panels — ½(2/n)^q of its length for n panels
/// graded with exponent q — are at most the feature size of the edge they meet, so a tiny edge
/// refines only the ends of its neighbours, by a count that grows as √(L/ℓ) for q = 2.
pub fn plan_edges(section: &Section, options: &MeshOptions) -> Vec<PlannedEdge> {
    let h = section.water_depth_m;
    let (x_min, x_max) = section.x_range();
    let (x_left, x_right) = (
        x_min - options.truncation_distance_m,
        x_max + options.truncation_distance_m,
    );
    // Loops of (start, end, kind, graded): the outer boundary, then each submerged piece.
    let mut loops: Vec<Vec<(Point, Point, PanelKind, bool)>> = Vec::new();
    let mut outer = vec![
        ([x_left, 0.0], [x_left, -h], PanelKind::TruncationLeft, false),
        ([x_right, -h], [x_right, 0.0], PanelKind::TruncationRight, false),
    ];
    let lines = section.waterlines();
    let mut x = x_right;
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + a.abs() + b.abs());
    for (p, line) in lines.iter().rev() {
        let is_lid = matches!(section.chamber, Some((s, e)) if close(s, line.end_x_m) && close(e, x));
        let kind = if is_lid { PanelKind::Lid } else { PanelKind::FreeSurface };
        outer.push(([x, 0.0], [line.end_x_m, 0.0], kind, true));
        for w in section.wetted_chain(*p).windows(2) {
            outer.push((w[0], w[1], PanelKind::Hull, true));
        }
        x = line.start_x_m;
    }
    outer.push(([x, 0.0], [x_left, 0.0], PanelKind::FreeSurface, true));
    loops.push(outer);
    for p in 0..section.pieces.len() {
        if section.waterline(p).ok().flatten().is_none() {
            let chain = section.wetted_chain(p);
            loops.push(chain.windows(2).map(|w| (w[0], w[1], PanelKind::Hull, true)).collect());
        }
    }
    // Every edge with its loop and position, for neighbours and facing gaps.
    let edges: Vec<(usize, usize)> = loops
        .iter()
        .enumerate()
        .flat_map(|(l, edges)| (0..edges.len()).map(move |i| (l, i)))
        .collect();
    let get = |(l, i): (usize, usize)| loops[l][i];
    let is_truncation = |kind: PanelKind| matches!(kind, PanelKind::TruncationLeft | PanelKind::TruncationRight);
    let neighbours = |(l, i): (usize, usize)| {
        let n = loops[l].len();
        [(l, (i + n - 1) % n), (l, (i + 1) % n)]
    };
    let length = |(a, b, _, _): (Point, Point, PanelKind, bool)| (b[0] - a[0]).hypot(b[1] - a[1]);
    // The gap edge e faces: the nearest other (non-truncation, non-adjacent) edge at a sample
    // point of e that is closer than e's own nearer end (so a corner is not a gap).
    let facing_gap = |e: (usize, usize)| -> f64 {
        let (a, b, kind, _) = get(e);
        if is_truncation(kind) {
            return f64::INFINITY;
        }
        let adjacent = neighbours(e);
        let l = length(get(e));
        let mut gap = f64::INFINITY;
        for s in 0..FACING_SAMPLES {
            let u = (s as f64 + 0.5) / FACING_SAMPLES as f64;
            let x = [a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1])];
            let to_end = u.min(1.0 - u) * l;
            for &f in &edges {
                let (c, d, other_kind, _) = get(f);
                if f == e || adjacent.contains(&f) || is_truncation(other_kind) {
                    continue;
                }
                let distance = point_segment_distance(x, c, d);
                if distance < to_end {
                    gap = gap.min(distance);
                }
            }
        }
        gap
    };
    // Middle panel size of every edge, m.
    let feature_size = |e: (usize, usize)| -> f64 {
        let edge = get(e);
        let cap = match edge.2 {
            PanelKind::Hull | PanelKind::Lid => options.body_panel_size_m,
            _ => options.panel_size_m,
        };
        if is_truncation(edge.2) {
            cap
        } else {
            cap.min(length(edge).min(facing_gap(e)) / options.panels_per_feature)
        }
    };
    let sizes: Vec<f64> = edges.iter().map(|&e| feature_size(e)).collect();
    let index_of = |e: (usize, usize)| edges.iter().position(|&f| f == e).unwrap_or(0);
    let subdivisions = options.subdivisions.max(1) as f64;
    edges
        .iter()
        .enumerate()
        .map(|(k, &e)| {
            let (start, end, kind, graded) = get(e);
            let l = length(get(e));
            let q = if graded { options.grading } else { 1.0 };
            // Graded edges have middle panels q times longer than the mean.
            let mut base = (q * l / sizes[k]).ceil();
            // End panels (L/2)(2/n)^q no larger than the neighbours' feature size.
            if graded {
                for f in neighbours(e) {
                    let size = sizes[index_of(f)];
                    base = base.max((2.0 * (0.5 * l / size).powf(1.0 / q)).ceil());
                }
            }
            let base = base.max(options.minimum_panels_per_edge as f64);
            let mut count = base * subdivisions;
            // An edge that is its own mirror image (x → −x) gets an even count, so that no panel
            // straddles x = 0 and a symmetric section has a mirror-symmetric mesh.
            let self_mirrored =
                (start[0] + end[0]).abs() < 1e-12 * (1.0 + start[0].abs()) && (start[1] - end[1]).abs() < 1e-12;
            if self_mirrored && count % 2.0 == 1.0 {
                count += 1.0;
            }
            PlannedEdge {
                start,
                end,
                kind,
                graded,
                // `as` saturates (and NaN, from meaningless options, gives 0 → the minimum).
                panels: (count as usize).max(options.minimum_panels_per_edge.max(1)),
            }
        })
        .collect()
}

impl Mesh {
    /// Meshes the fluid boundary of a section ([`plan_edges`]).
    ///
    /// # Panics
    /// When the panels cannot be allocated (absurd mesh options): check
    /// [`crate::section::work_estimate`] first, or use [`Mesh::try_new`].
    pub fn new(section: &Section, options: &MeshOptions) -> Mesh {
        match Mesh::try_new(section, options) {
            Ok(mesh) => mesh,
            Err(error) => panic!("{error}"),
        }
    }

    /// [`Mesh::new`], with an allocation failure returned as an error naming the section's file.
    pub fn try_new(section: &Section, options: &MeshOptions) -> Result<Mesh> {
        let plan = plan_edges(section, options);
        let total = plan.iter().fold(0usize, |sum, e| sum.saturating_add(e.panels));
        let mut panels = Vec::new();
        panels.try_reserve_exact(total).map_err(|_| {
            Error::invalid(
                &section.origin,
                section.field.clone(),
                format!(
                    "the mesh of {} panels cannot be allocated ({} bytes): coarsen the mesh options",
                    Number(total as f64),
                    Number(total as f64 * std::mem::size_of::<Panel>() as f64)
                ),
            )
        })?;
        for edge in &plan {
            let q = if edge.graded { options.grading } else { 1.0 };
            let count = edge.panels;
            for i in 0..count {
                panels.push(Panel {
                    start: graded_point(edge.start, edge.end, i as f64 / count as f64, q),
                    end: graded_point(edge.start, edge.end, (i + 1) as f64 / count as f64, q),
                    kind: edge.kind,
                });
            }
        }
        Ok(Mesh {
            panels,
            water_depth_m: section.water_depth_m,
        })
    }

    /// Indices of the panels of one kind.
    pub fn indices(&self, kind: PanelKind) -> Vec<usize> {
        (0..self.panels.len())
            .filter(|&i| self.panels[i].kind == kind)
            .collect()
    }
}

/// A panel's frame for the closed-form integrals: start point, unit tangent and normal, length.
#[derive(Debug, Clone, Copy)]
struct Frame {
    start: Point,
    tangent: Point,
    normal: Point,
    length: f64,
}

impl Frame {
    fn new(panel: &Panel) -> Frame {
        let length = panel.length();
        Frame {
            start: panel.start,
            tangent: [
                (panel.end[0] - panel.start[0]) / length,
                (panel.end[1] - panel.start[1]) / length,
            ],
            normal: panel.normal(),
            length,
        }
    }

    /// ∫_panel ln r ds and ∫_panel ∂(ln r)/∂n_y ds from the point x (closed forms). In the
    /// panel's frame (u along it from x's foot, η the normal offset) the primitive of ln r is
    /// ½ u ln(u² + η²) − u + η atan(u/η), and the normal integral is −Δ, Δ = atan(u₂/η) − atan(u₁/η)
    /// the angle the panel subtends at x — one atan2, since |Δ| < π off the panel. `on_panel`:
    /// x is the panel's own midpoint, where η = 0 exactly (rounding would otherwise leave a tiny
    /// η on a slanted panel and turn the principal value 0 of the angle into ±π).
    fn log_integrals(&self, x: Point, on_panel: bool) -> (f64, f64) {
        let d = [x[0] - self.start[0], x[1] - self.start[1]];
        let xi = d[0] * self.tangent[0] + d[1] * self.tangent[1];
        let eta = if on_panel {
            0.0
        } else {
            d[0] * self.normal[0] + d[1] * self.normal[1]
        };
        let (u1, u2) = (-xi, self.length - xi);
        let log_term = |u: f64| {
            let r2 = u * u + eta * eta;
            if r2 > 0.0 {
                0.5 * u * r2.ln()
            } else {
                0.0
            }
        };
        // On the panel's own line (η = 0) the angle term vanishes (the ½ of the jump is added
        // separately for the panel itself).
        let angle = if eta == 0.0 {
            0.0
        } else {
            (eta * (u2 - u1)).atan2(eta * eta + u1 * u2)
        };
        let log_integral = log_term(u2) - log_term(u1) - self.length + eta * angle;
        (log_integral, -angle)
    }
}

/// The frequency-independent influence matrices (row-major N×N): G and H with the seabed image.
#[derive(Debug, Clone)]
pub struct Influence {
    /// ∫ G over panel j from the midpoint of panel i.
    pub single_layer: Mat<f64>,
    /// ∫ ∂G/∂n over panel j from the midpoint of panel i.
    pub double_layer: Mat<f64>,
    /// Mirror partner of every panel when the mesh is symmetric about x = 0.
    pub mirror: Option<Vec<usize>>,
}

impl Influence {
    /// Builds G and H for the mesh. On a mirror-symmetric mesh only one row of each mirror pair
    /// is integrated: G[P i, P j] = G[i, j], and likewise H.
    pub fn new(mesh: &Mesh) -> Influence {
        let n = mesh.panels.len();
        let h = mesh.water_depth_m;
        let mirror = mirror_map(mesh);
        let integrated: Vec<usize> = match &mirror {
            Some(m) => (0..n).filter(|&i| i < m[i]).collect(),
            None => (0..n).collect(),
        };
        // Rows in parallel (rayon): every entry is two closed-form panel integrals.
        let frames: Vec<Frame> = mesh.panels.iter().map(Frame::new).collect();
        let rows: Vec<Vec<(f64, f64)>> = integrated
            .par_iter()
            .map(|&i| {
                let x = mesh.panels[i].midpoint();
                let image = [x[0], -2.0 * h - x[1]];
                frames
                    .iter()
                    .enumerate()
                    .map(|(j, frame)| {
                        let (g_direct, h_direct) = frame.log_integrals(x, j == i);
                        let (g_image, h_image) = frame.log_integrals(image, false);
                        (-(g_direct + g_image) / (2.0 * PI), -(h_direct + h_image) / (2.0 * PI))
                    })
                    .collect()
            })
            .collect();
        // Where each row comes from: (integrated row, mirrored?).
        let mut source = vec![(0, false); n];
        for (r, &i) in integrated.iter().enumerate() {
            source[i] = (r, false);
            if let Some(m) = &mirror {
                source[m[i]] = (r, true);
            }
        }
        let entry = |i: usize, j: usize| -> (f64, f64) {
            match (source[i], &mirror) {
                ((r, true), Some(m)) => rows[r][m[j]],
                ((r, _), _) => rows[r][j],
            }
        };
        // Rows into column-major matrices tile by tile, so that neither the reads along the rows
        // nor the writes down the columns leave the cache (a plain column-by-column fill took
        // longer than the integration at 1000 panels).
        const TILE: usize = 32;
        let mut single_layer = Mat::<f64>::zeros(n, n);
        let mut double_layer = Mat::<f64>::zeros(n, n);
        for i0 in (0..n).step_by(TILE) {
            for j0 in (0..n).step_by(TILE) {
                for j in j0..(j0 + TILE).min(n) {
                    for i in i0..(i0 + TILE).min(n) {
                        let (g, h) = entry(i, j);
                        single_layer[(i, j)] = g;
                        double_layer[(i, j)] = h;
                    }
                }
            }
        }
        Influence {
            single_layer,
            double_layer,
            mirror,
        }
    }
}

/// Vertical eigenfunctions of the truncation boundaries at one frequency.
struct Modes {
    /// λ_m: ik for the propagating mode, κ_n for the evanescent ones (∂/∂n = −λ outgoing).
    lambda: Vec<Complex64>,
    /// Panel integrals F_mj = ∫_panel f_m dz of the truncation panels (P panels).
    integrals: Vec<Vec<f64>>,
    /// ∫_{−h}^0 f_m² dz.
    norms: Vec<f64>,
}

impl Modes {
    fn new(k: f64, evanescent: &[f64], h: f64, panels: &[Panel]) -> Modes {
        let mut lambda = vec![Complex64::new(0.0, k)];
        let mut integrals = Vec::new();
        let mut norms = Vec::new();
        // f_0 = cosh k(z+h)/cosh kh, written with exponentials to stay finite for large kh.
        let decay = (-2.0 * k * h).exp();
        let primitive0 = |z: f64| ((k * z).exp() - (-k * (z + 2.0 * h)).exp()) / (k * (1.0 + decay));
        integrals.push(
            panels
                .iter()
                .map(|p| (primitive0(p.end[1]) - primitive0(p.start[1])).abs())
                .collect(),
        );
        let c2 = (1.0 + decay) * (1.0 + decay);
        norms.push(((1.0 - decay * decay) / (2.0 * k) + 2.0 * h * decay) / c2 * 1.0);
        for &kappa in evanescent {
            lambda.push(Complex64::new(kappa, 0.0));
            let primitive = |z: f64| (kappa * (z + h)).sin() / kappa;
            integrals.push(
                panels
                    .iter()
                    .map(|p| {
                        let (lo, hi) = if p.start[1] < p.end[1] {
                            (p.start[1], p.end[1])
                        } else {
                            (p.end[1], p.start[1])
                        };
                        primitive(hi) - primitive(lo)
                    })
                    .collect(),
            );
            norms.push(0.5 * h + (2.0 * kappa * h).sin() / (4.0 * kappa));
        }
        Modes {
            lambda,
            integrals,
            norms,
        }
    }

    /// T_ij = −Σ_m λ_m (F_mi / L_i) F_mj / N_m: the evanescent (real) part as one real product,
    /// the propagating mode (λ_0 = ik) as a rank-one imaginary part.
    fn dirichlet_to_neumann(&self, panels: &[Panel]) -> Mat<Complex64> {
        let p = panels.len();
        let evanescent = self.lambda.len() - 1;
        let scaled = Mat::<f64>::from_fn(p, evanescent, |i, m| {
            self.lambda[m + 1].re * self.integrals[m + 1][i] / (self.norms[m + 1] * panels[i].length())
        });
        let plain = Mat::<f64>::from_fn(evanescent, p, |m, j| self.integrals[m + 1][j]);
        let real = &scaled * &plain;
        Mat::from_fn(p, p, |i, j| {
            let propagating =
                self.lambda[0] * (self.integrals[0][i] / panels[i].length()) * self.integrals[0][j] / self.norms[0];
            -(Complex64::from(real[(i, j)]) + propagating)
        })
    }
}

/// The frequency-dependent boundary data at one ω: wavenumber, free-surface parameter, the
/// Dirichlet-to-Neumann maps of both truncations, and the incident waves' sources.
pub(crate) struct FarField {
    /// Propagating wavenumber k, rad/m.
    pub wavenumber_rad_m: f64,
    /// K = ω²/g, 1/m.
    pub frequency_parameter: f64,
    /// Panel indices of the left and right truncation boundaries.
    pub left: Vec<usize>,
    pub right: Vec<usize>,
    /// T on the left and right truncation panels (q = T φ for outgoing waves), 1/m.
    pub t_left: Mat<Complex64>,
    pub t_right: Mat<Complex64>,
    /// ∂φ_I/∂n − T φ_I on the left panels for the wave towards +x, and on the right panels for
    /// the wave towards −x (unit elevation amplitude at x = 0), m/s.
    pub source_towards_positive_x: Vec<Complex64>,
    pub source_towards_negative_x: Vec<Complex64>,
}

impl FarField {
    pub(crate) fn new(mesh: &Mesh, omega_rad_s: f64, gravity_m_s2: f64) -> FarField {
        let h = mesh.water_depth_m;
        let k = waves::wavenumber(omega_rad_s, h, gravity_m_s2);
        let left = mesh.indices(PanelKind::TruncationLeft);
        let right = mesh.indices(PanelKind::TruncationRight);
        let left_panels: Vec<Panel> = left.iter().map(|&i| mesh.panels[i]).collect();
        let right_panels: Vec<Panel> = right.iter().map(|&i| mesh.panels[i]).collect();
        let evanescent = waves::evanescent_wavenumbers(omega_rad_s, h, gravity_m_s2, left.len().max(right.len()));
        let modes_left = Modes::new(k, &evanescent[..left.len().saturating_sub(1)], h, &left_panels);
        let modes_right = Modes::new(k, &evanescent[..right.len().saturating_sub(1)], h, &right_panels);
        let t_left = modes_left.dirichlet_to_neumann(&left_panels);
        let t_right = modes_right.dirichlet_to_neumann(&right_panels);
        let incident = |x: f64, z: f64, direction: f64| -> Complex64 {
            // φ_I = (i g/ω) cosh k(z+h)/cosh kh e^{−i k x direction}: unit elevation amplitude at x = 0.
            let depth = ((k * z).exp() + (-k * (z + 2.0 * h)).exp()) / (1.0 + (-2.0 * k * h).exp());
            Complex64::new(0.0, gravity_m_s2 / omega_rad_s) * depth * Complex64::new(0.0, -k * x * direction).exp()
        };
        let source = |direction: f64, t: &Mat<Complex64>, panels: &[Panel]| -> Vec<Complex64> {
            // Panel averages of φ_I on the incoming boundary.
            let x_b = panels[0].start[0];
            let average: Vec<Complex64> = panels
                .iter()
                .map(|p| {
                    let steps = 8;
                    (0..steps)
                        .map(|s| {
                            let u = (s as f64 + 0.5) / steps as f64;
                            incident(x_b, p.start[1] + u * (p.end[1] - p.start[1]), direction)
                        })
                        .sum::<Complex64>()
                        / steps as f64
                })
                .collect();
            // Outward normal: −x on the left, +x on the right; ∂φ_I/∂n = i k φ_I on the incoming side.
            (0..panels.len())
                .map(|b| {
                    let mut t_phi = Complex64::new(0.0, 0.0);
                    for c in 0..panels.len() {
                        t_phi += t[(b, c)] * average[c];
                    }
                    Complex64::new(0.0, k) * average[b] - t_phi
                })
                .collect()
        };
        let source_towards_positive_x = source(1.0, &t_left, &left_panels);
        let source_towards_negative_x = source(-1.0, &t_right, &right_panels);
        FarField {
            wavenumber_rad_m: k,
            frequency_parameter: omega_rad_s * omega_rad_s / gravity_m_s2,
            left,
            right,
            t_left,
            t_right,
            source_towards_positive_x,
            source_towards_negative_x,
        }
    }
}

/// Potentials of the radiation problems (one per mode column) and the two diffraction problems.
pub struct Solution {
    /// φ on every panel: columns are the modes given, then waves towards +x, then towards −x.
    pub potential: Mat<Complex64>,
    /// Propagating wavenumber, rad/m.
    pub wavenumber_rad_m: f64,
}

/// Solves every radiation mode (`normal_velocity`: N×M, q on each panel for unit velocity of
/// each mode; zero off the hull and lid) and the two diffraction problems at ω (rad/s) with one
/// dense LU of the whole boundary (or of its even and odd halves): the reference for the reduced
/// [`super::solver::Solver`], which is what the section model uses.
pub fn solve(
    mesh: &Mesh,
    influence: &Influence,
    normal_velocity: &Mat<f64>,
    omega_rad_s: f64,
    gravity_m_s2: f64,
    exploit_symmetry: bool,
) -> Solution {
    let n = mesh.panels.len();
    let far = FarField::new(mesh, omega_rad_s, gravity_m_s2);
    let g = &influence.single_layer;
    let mut matrix = Mat::<Complex64>::from_fn(n, n, |i, j| {
        let mut value = Complex64::from(influence.double_layer[(i, j)]);
        if i == j {
            value += 0.5;
        }
        if mesh.panels[j].kind == PanelKind::FreeSurface {
            value -= g[(i, j)] * far.frequency_parameter;
        }
        value
    });
    // −G_block T: one dense product per truncation boundary.
    for (block, t) in [(&far.left, &far.t_left), (&far.right, &far.t_right)] {
        let g_block = Mat::<Complex64>::from_fn(n, block.len(), |i, c| Complex64::from(g[(i, block[c])]));
        let product = &g_block * t;
        for i in 0..n {
            for (b, &j) in block.iter().enumerate() {
                matrix[(i, j)] -= product[(i, b)];
            }
        }
    }

    // Right-hand sides: G q0 for the modes; G s for the incident waves, s = ∂φ_I/∂n − T φ_I on
    // the boundary the wave comes in through.
    let modes = normal_velocity.ncols();
    let mut rhs = Mat::<Complex64>::zeros(n, modes + 2);
    let radiation = g * normal_velocity;
    for m in 0..modes {
        for i in 0..n {
            rhs[(i, m)] = Complex64::from(radiation[(i, m)]);
        }
    }
    for (column, block, source) in [
        (modes, &far.left, &far.source_towards_positive_x),
        (modes + 1, &far.right, &far.source_towards_negative_x),
    ] {
        for i in 0..n {
            let mut sum = Complex64::new(0.0, 0.0);
            for (b, &j) in block.iter().enumerate() {
                sum += g[(i, j)] * source[b];
            }
            rhs[(i, column)] = sum;
        }
    }
    let mirror = if exploit_symmetry {
        influence.mirror.as_deref()
    } else {
        None
    };
    let potential = match mirror {
        Some(mirror) => solve_by_symmetry(&matrix, &rhs, mirror),
        None => matrix.partial_piv_lu().solve(&rhs),
    };
    Solution {
        potential,
        wavenumber_rad_m: far.wavenumber_rad_m,
    }
}

/// For a mesh symmetric about x = 0 with no panel on the axis: the mirror partner of every
/// panel (same length, midpoint x → −x), or `None`.
pub fn mirror_map(mesh: &Mesh) -> Option<Vec<usize>> {
    let n = mesh.panels.len();
    let scale = mesh.panels.iter().map(|p| p.length()).fold(0.0, f64::max);
    let tolerance = 1e-9 * (1.0 + scale);
    let mut partner = Vec::with_capacity(n);
    for panel in &mesh.panels {
        let [x, z] = panel.midpoint();
        if x.abs() <= tolerance {
            return None;
        }
        let length = panel.length();
        let j = mesh.panels.iter().position(|other| {
            let [xj, zj] = other.midpoint();
            (xj + x).abs() <= tolerance && (zj - z).abs() <= tolerance && (other.length() - length).abs() <= tolerance
        })?;
        partner.push(j);
    }
    Some(partner)
}

/// Solves M φ = b for a mirror-symmetric M (M[P i, P j] = M[i, j]) as two half-size systems,
/// even φ_e = (φ + Pφ)/2 and odd φ_o = (φ − Pφ)/2 on the panels with x > 0: a quarter of the
/// LU work, the same answer.
fn solve_by_symmetry(matrix: &Mat<Complex64>, rhs: &Mat<Complex64>, mirror: &[usize]) -> Mat<Complex64> {
    // One panel of each mirror pair: the one with the lower index.
    let half: Vec<usize> = (0..mirror.len()).filter(|&i| i < mirror[i]).collect();
    let m = half.len();
    let columns = rhs.ncols();
    let mut solution = Mat::<Complex64>::zeros(mirror.len(), columns);
    for sign in [1.0, -1.0] {
        let reduced = Mat::<Complex64>::from_fn(m, m, |a, b| {
            let (i, j) = (half[a], half[b]);
            matrix[(i, j)] + matrix[(i, mirror[j])] * sign
        });
        let reduced_rhs = Mat::<Complex64>::from_fn(m, columns, |a, c| {
            let i = half[a];
            (rhs[(i, c)] + rhs[(mirror[i], c)] * sign) * 0.5
        });
        let part = reduced.partial_piv_lu().solve(&reduced_rhs);
        for (a, &i) in half.iter().enumerate() {
            for c in 0..columns {
                solution[(i, c)] += part[(a, c)];
                solution[(mirror[i], c)] += part[(a, c)] * sign;
            }
        }
    }
    solution
}
