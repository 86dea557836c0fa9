//! The work of [`super::SectionModel::database`] known before anything is built: the panel count
//! of every mesh level (exactly what [`super::Mesh::new`] produces), the peak memory and the
//! floating-point work, so that a case can be refused before it allocates (docs/SECTION_SOLVER.md,
//! "Work estimate").
//!
//! Per level, with N panels, C free-surface and truncation panels (the per-frequency system),
//! P panels on each truncation boundary, m radiation modes, b = 2 blocks on a mirror-symmetric
//! mesh (even and odd halves of R = N/2 rows and C/2 coupled panels) or b = 1, and T rayon
//! threads solving frequencies at once, the dense matrices held at the same time are
//! - building the influence matrices: G and H (2 N² reals) and the integrated rows (2 N²/b);
//! - the per-mesh factorization: G and H, and per block its A₀′ and LU (2 R²), G_C and
//!   W = A₀′⁻¹ G_C (2 R C/b), P (C²/b²);
//! - the frequency loop: the kept P, QᵀW per block, and per thread the far-field maps (two P×P
//!   complex, their mode integrals and products ≈ 7 P² reals) and one block's complex system and
//!   its LU (4 (C/b)² reals) with the products of the truncation columns (6 (C/b) P reals);
//!
//! 8 bytes per real; the peak is the largest of the three phases on the finest level, plus the
//! results. Work: (2/3) R³ per block for the real LU, 2 R² (C/b + m) for W and the radiation
//! solutions, N²/b influence entries (two closed-form panel integrals each, counted as
//! [`FLOPS_PER_INFLUENCE_ENTRY`]); per frequency 4 P³ for the two Dirichlet-to-Neumann products,
//! and per block (8/3)(C/b)³ for the complex LU, 8 (C/b)² (m + 2) for its solve and 4 (C/b) P² for
//! the truncation products. Every figure is an f64 or saturating integer: absurd mesh options
//! give huge numbers, never an overflow.

use super::bem::{plan_edges, MeshOptions, PanelKind, PlannedEdge};
use super::geometry::Section;

/// Real floating-point operations counted for one influence entry (two closed-form panel
/// integrals, direct and image: two atan2, four logarithms and about forty products).
pub const FLOPS_PER_INFLUENCE_ENTRY: f64 = 160.0;

/// The predicted cost of [`super::SectionModel::database`].
#[derive(Debug, Clone, PartialEq)]
pub struct WorkEstimate {
    /// Panels of every mesh level solved, coarsest first (saturating at `usize::MAX`).
    pub panels_per_level: Vec<usize>,
    /// Size |C| of the per-frequency system of every level (free-surface and truncation panels;
    /// split into two halves on a mirror-symmetric mesh).
    pub reduced_system_per_level: Vec<usize>,
    /// Whether the mesh is mirror-symmetric and the even/odd split will be used.
    pub mirror_symmetric: bool,
    /// Frequencies solved at once (rayon threads), each with its own per-frequency buffers.
    pub parallel_copies: usize,
    /// Peak memory of the dense matrices held at once, bytes (saturating).
    pub peak_memory_bytes: u64,
    /// Floating-point operations of the once-per-mesh work of every level.
    pub flops_per_mesh: Vec<f64>,
    /// Floating-point operations of one frequency on every level.
    pub flops_per_frequency: Vec<f64>,
    /// Everything for the given number of frequencies.
    pub total_flops: f64,
}

/// Whether a planned mesh is its own mirror image about x = 0 (every edge has a partner with
/// mirrored, reversed ends and the same count, and no panel midpoint lies on x = 0), as
/// [`super::bem::mirror_map`] will find on the built mesh.
fn planned_mirror_symmetric(plan: &[PlannedEdge]) -> bool {
    let scale = plan
        .iter()
        .flat_map(|e| [e.start, e.end])
        .flatten()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let tolerance = 1e-9 * (1.0 + scale);
    let near = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() <= tolerance && (a[1] - b[1]).abs() <= tolerance;
    plan.iter().all(|e| {
        let on_axis = e.start[0].abs() <= tolerance && e.end[0].abs() <= tolerance;
        let mirrored = |p: [f64; 2]| [-p[0], p[1]];
        !on_axis
            && plan
                .iter()
                .any(|f| f.panels == e.panels && near(f.start, mirrored(e.end)) && near(f.end, mirrored(e.start)))
    })
}

/// The work of [`super::SectionModel::database`] on `section` with `options` for `frequencies`
/// frequencies: callable before the model is built (the case checker compares it with its
/// limits). Cost: the edge plan only (quadratic in the polygon vertices, independent of the
/// panel counts).
pub fn work_estimate(section: &Section, options: &MeshOptions, frequencies: usize) -> WorkEstimate {
    let modes = if section.chamber.is_some() { 4.0 } else { 3.0 };
    let threads = rayon::current_num_threads().max(1);
    let t = threads as f64;
    let n_frequencies = frequencies as f64;
    let mut estimate = WorkEstimate {
        panels_per_level: Vec::new(),
        reduced_system_per_level: Vec::new(),
        mirror_symmetric: false,
        parallel_copies: threads,
        peak_memory_bytes: 0,
        flops_per_mesh: Vec::new(),
        flops_per_frequency: Vec::new(),
        total_flops: 0.0,
    };
    let mut peak: f64 = 0.0;
    for level in options.levels() {
        let plan = plan_edges(section, &level);
        let sum = |keep: &dyn Fn(PanelKind) -> bool| -> f64 {
            plan.iter().filter(|e| keep(e.kind)).map(|e| e.panels as f64).sum()
        };
        let n = sum(&|_| true);
        let left = sum(&|k| k == PanelKind::TruncationLeft);
        let right = sum(&|k| k == PanelKind::TruncationRight);
        let c = sum(&|k| k == PanelKind::FreeSurface) + left + right;
        let p = left.max(right);
        let symmetric = options.exploit_symmetry && planned_mirror_symmetric(&plan);
        estimate.mirror_symmetric = symmetric;
        let blocks = if symmetric { 2.0 } else { 1.0 };
        let (rows, coupled) = (n / blocks, c / blocks);
        let influence = 2.0 * n * n + 2.0 * n * rows;
        let factorization = 2.0 * n * n + blocks * (2.0 * rows * rows + 2.0 * rows * coupled + coupled * coupled);
        let kept = blocks * (coupled * coupled + 2.0 * modes * coupled + modes * modes);
        let per_frequency = 7.0 * p * p + 4.0 * coupled * coupled + 6.0 * coupled * p + 2.0 * coupled * (modes + 2.0);
        let frequency_loop = kept + t * per_frequency;
        peak = peak.max(8.0 * influence.max(factorization).max(frequency_loop));
        let mesh_flops = FLOPS_PER_INFLUENCE_ENTRY * n * rows
            + blocks
                * ((2.0 / 3.0) * rows.powi(3) + 2.0 * rows * rows * (coupled + modes) + 4.0 * modes * rows * coupled);
        let frequency_flops = 4.0 * p.powi(3)
            + blocks
                * ((8.0 / 3.0) * coupled.powi(3) + 8.0 * coupled * coupled * (modes + 2.0) + 4.0 * coupled * p * p);
        estimate
            .panels_per_level
            .push(plan.iter().fold(0usize, |total, e| total.saturating_add(e.panels)));
        estimate.reduced_system_per_level.push(c as usize);
        estimate.flops_per_mesh.push(mesh_flops);
        estimate.flops_per_frequency.push(frequency_flops);
        estimate.total_flops += mesh_flops + n_frequencies * frequency_flops;
    }
    // The results of every level: A, B (m² reals) and two X (2m complex) per frequency.
    let results = options.levels().len() as f64 * n_frequencies * 8.0 * (2.0 * modes * modes + 4.0 * modes);
    // `as` saturates; the sums of panel counts are exact integers below 2⁵³.
    estimate.peak_memory_bytes = (peak + results) as u64;
    estimate
}
