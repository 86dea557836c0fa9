//! Per-frequency results and the one table that defines every CSV column (name, unit, meaning).

use num_complex::Complex64;

use crate::assembly::{CoupledSystem, Model};
use crate::dof::Dof;
use crate::frequency::FrequencyResponse;

/// Everything reported for one model at one frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyDomainRow {
    /// The model solved.
    pub model: Model,
    /// Wave frequency ω, rad/s.
    pub omega_rad_s: f64,
    /// Propagating wavenumber k, rad/m.
    pub wavenumber_rad_m: f64,
    /// Water depth h, m.
    pub water_depth_m: f64,
    /// Regular wave height H, m.
    pub wave_height_m: f64,
    /// Complex amplitude of each DOF (canonical order); `None` where the model holds it fixed.
    pub displacement: [Option<Complex64>; 4],
    /// Water surface relative to the chamber roof, −f_p·ξ̂ / S_w, m.
    pub relative_stroke_m: Complex64,
    /// Chamber gauge pressure p̂, Pa.
    pub pressure_pa: Complex64,
    /// Turbine volume flux Q̂, m³/s.
    pub volume_flux_m3_s: Complex64,
    /// Turbine conductance G (or orifice G_eq), m³ s⁻¹ Pa⁻¹.
    pub conductance_m3_s_pa: f64,
    /// Mean pneumatic power P̄, W.
    pub mean_power_w: f64,
    /// Incident wave power over the reference width, W.
    pub incident_power_w: f64,
    /// Added-mass diagonal A_jj (kg, or kg·m² for pitch); `None` where fixed.
    pub added_mass: [Option<f64>; 4],
    /// Radiation-damping diagonal B_jj (N·s/m, or N·m·s/rad for pitch); `None` where fixed.
    pub radiation_damping: [Option<f64>; 4],
    /// Chamber water depth l, m (PHYSICS §7).
    pub chamber_water_depth_m: f64,
    /// Water density ρ, kg/m³.
    pub water_density_kg_m3: f64,
    /// Gravity g, m/s².
    pub gravity_m_s2: f64,
    /// Linear solves of the describing-function iteration.
    pub describing_function_iterations: usize,
}

impl FrequencyDomainRow {
    /// Collects the reported quantities of a solved system.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        system: &CoupledSystem,
        response: &FrequencyResponse,
        wavenumber_rad_m: f64,
        water_depth_m: f64,
        wave_height_m: f64,
        incident_power_w: f64,
        free_surface_area_m2: f64,
        chamber_water_depth_m: f64,
        water_density_kg_m3: f64,
        gravity_m_s2: f64,
    ) -> Self {
        let mut displacement = [None; 4];
        let mut added_mass = [None; 4];
        let mut radiation_damping = [None; 4];
        for (i, dof) in system.model.dofs().iter().enumerate() {
            displacement[dof.index()] = Some(response.displacement[i]);
            added_mass[dof.index()] = Some(system.added_mass[(i, i)]);
            radiation_damping[dof.index()] = Some(system.radiation_damping[(i, i)]);
        }
        let fp_xi: Complex64 = system
            .pressure_force
            .iter()
            .zip(response.displacement.iter())
            .map(|(f, x)| x * *f)
            .sum();
        FrequencyDomainRow {
            model: system.model,
            omega_rad_s: system.omega_rad_s,
            wavenumber_rad_m,
            water_depth_m,
            wave_height_m,
            displacement,
            relative_stroke_m: -fp_xi / free_surface_area_m2,
            pressure_pa: response.pressure_pa,
            volume_flux_m3_s: response.volume_flux_m3_s,
            conductance_m3_s_pa: response.conductance_m3_s_pa,
            mean_power_w: response.mean_power_w,
            incident_power_w,
            added_mass,
            radiation_damping,
            chamber_water_depth_m,
            water_density_kg_m3,
            gravity_m_s2,
            describing_function_iterations: response.describing_function_iterations,
        }
    }

    /// Capture width ratio P̄ / P_reg, dimensionless.
    pub fn capture_width_ratio(&self) -> f64 {
        self.mean_power_w / self.incident_power_w
    }

    /// Seed's length scale ρ l^s of DOF `dof` (s = 3 translations, 5 pitch), kg or kg·m².
    fn inertia_scale(&self, dof: Dof) -> f64 {
        let power = if dof.is_rotation() { 5 } else { 3 };
        self.water_density_kg_m3 * self.chamber_water_depth_m.powi(power)
    }

    /// m* = A_jj / (ρ l³) (pitch: ρ l⁵), seed eq. 25.
    pub fn added_mass_coefficient(&self, dof: Dof) -> Option<f64> {
        self.added_mass[dof.index()].map(|a| a / self.inertia_scale(dof))
    }

    /// c* = B_jj / (ρ l³ ω) (pitch: ρ l⁵ ω), seed eq. 26.
    pub fn radiation_damping_coefficient(&self, dof: Dof) -> Option<f64> {
        self.radiation_damping[dof.index()]
            .map(|b| b / (self.inertia_scale(dof) * self.omega_rad_s))
    }

    /// |Z*| = |m* + i c*|, seed eq. 27.
    pub fn impedance_coefficient(&self, dof: Dof) -> Option<f64> {
        Some(
            self.added_mass_coefficient(dof)?
                .hypot(self.radiation_damping_coefficient(dof)?),
        )
    }

    /// P* = P̄ / (ρ g l³ ω³), seed eq. 28; unit m·s² as the seed defines it.
    pub fn power_coefficient(&self) -> f64 {
        self.mean_power_w
            / (self.water_density_kg_m3
                * self.gravity_m_s2
                * self.chamber_water_depth_m.powi(3)
                * self.omega_rad_s.powi(3))
    }
}

/// One cell of a CSV row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell {
    /// A text value.
    Text(&'static str),
    /// A number, written in shortest round-trip form.
    Number(f64),
    /// A count.
    Count(usize),
    /// No value (a DOF the model holds fixed).
    Empty,
}

impl Cell {
    /// The text written to the CSV file.
    pub fn render(&self) -> String {
        match self {
            Cell::Text(t) => (*t).to_string(),
            Cell::Number(v) => format!("{v:?}"),
            Cell::Count(n) => n.to_string(),
            Cell::Empty => String::new(),
        }
    }
}

/// A CSV column: its header, unit and meaning, and how to read it off a row.
pub struct Column<R> {
    /// Header text (snake case, unit suffix).
    pub name: &'static str,
    /// SI unit, `-` for dimensionless, `text` for labels.
    pub unit: &'static str,
    /// What the column holds.
    pub description: &'static str,
    /// Extracts the value.
    pub value: fn(&R) -> Cell,
}

fn number(v: Option<f64>) -> Cell {
    v.map(Cell::Number).unwrap_or(Cell::Empty)
}

macro_rules! dof_columns {
    ($dof:expr, $name:literal, $unit:literal, $scale:literal) => {
        [
            Column {
                name: concat!($name, "_amplitude_", $unit),
                unit: $unit,
                description: concat!(
                    "amplitude |ξ̂| of ",
                    $name,
                    " (empty where the model holds it fixed)"
                ),
                value: |r: &FrequencyDomainRow| {
                    number(r.displacement[$dof.index()].map(|x| x.norm()))
                },
            },
            Column {
                name: concat!($name, "_phase_rad"),
                unit: "rad",
                description: concat!(
                    "phase of ",
                    $name,
                    " against the incident wave elevation at x = 0, e^{+iωt}"
                ),
                value: |r: &FrequencyDomainRow| {
                    number(r.displacement[$dof.index()].map(|x| x.arg()))
                },
            },
            Column {
                name: concat!($name, "_added_mass_coefficient"),
                unit: "-",
                description: concat!("seed's m* = A_jj / (", $scale, ") of ", $name, " (eq. 25)"),
                value: |r: &FrequencyDomainRow| number(r.added_mass_coefficient($dof)),
            },
            Column {
                name: concat!($name, "_radiation_damping_coefficient"),
                unit: "-",
                description: concat!(
                    "seed's c* = B_jj / (",
                    $scale,
                    " ω) of ",
                    $name,
                    " (eq. 26)"
                ),
                value: |r: &FrequencyDomainRow| number(r.radiation_damping_coefficient($dof)),
            },
            Column {
                name: concat!($name, "_impedance_coefficient"),
                unit: "-",
                description: concat!("seed's |Z*| = |m* + i c*| of ", $name, " (eq. 27)"),
                value: |r: &FrequencyDomainRow| number(r.impedance_coefficient($dof)),
            },
        ]
    };
}

/// Columns of `frequency_domain.csv`, in order.
pub fn frequency_domain_columns() -> Vec<Column<FrequencyDomainRow>> {
    let mut columns: Vec<Column<FrequencyDomainRow>> = vec![
        Column {
            name: "model",
            unit: "text",
            description:
                "`sdof` (water column, body fixed) or `mdof` (surge, heave, pitch and water column)",
            value: |r| Cell::Text(r.model.name()),
        },
        Column {
            name: "omega_rad_s",
            unit: "rad/s",
            description: "wave frequency ω",
            value: |r| Cell::Number(r.omega_rad_s),
        },
        Column {
            name: "period_s",
            unit: "s",
            description: "wave period T = 2π/ω",
            value: |r| Cell::Number(crate::waves::period_from_omega(r.omega_rad_s)),
        },
        Column {
            name: "wavenumber_rad_m",
            unit: "rad/m",
            description: "propagating wavenumber k of ω² = g k tanh(kh)",
            value: |r| Cell::Number(r.wavenumber_rad_m),
        },
        Column {
            name: "kh",
            unit: "-",
            description: "relative depth k h",
            value: |r| Cell::Number(r.wavenumber_rad_m * r.water_depth_m),
        },
        Column {
            name: "wave_height_m",
            unit: "m",
            description: "regular wave height H = 2a",
            value: |r| Cell::Number(r.wave_height_m),
        },
    ];
    columns.extend(dof_columns!(Dof::Surge, "surge", "m", "ρ l³"));
    columns.extend(dof_columns!(Dof::Heave, "heave", "m", "ρ l³"));
    columns.extend(dof_columns!(Dof::Pitch, "pitch", "rad", "ρ l⁵"));
    columns.extend(dof_columns!(Dof::Piston, "piston", "m", "ρ l³"));
    columns.extend([
        Column {
            name: "relative_stroke_amplitude_m",
            unit: "m",
            description: "amplitude of the water surface relative to the chamber, |f_p·ξ̂| / S_w",
            value: |r: &FrequencyDomainRow| Cell::Number(r.relative_stroke_m.norm()),
        },
        Column {
            name: "chamber_pressure_amplitude_pa",
            unit: "Pa",
            description: "amplitude |p̂| of the chamber gauge pressure",
            value: |r| Cell::Number(r.pressure_pa.norm()),
        },
        Column {
            name: "chamber_pressure_phase_rad",
            unit: "rad",
            description: "phase of p̂ against the incident wave elevation at x = 0",
            value: |r| Cell::Number(r.pressure_pa.arg()),
        },
        Column {
            name: "volume_flux_amplitude_m3_s",
            unit: "m³/s",
            description: "amplitude |Q̂| of the air volume flux out through the turbine",
            value: |r| Cell::Number(r.volume_flux_m3_s.norm()),
        },
        Column {
            name: "pto_conductance_m3_s_pa",
            unit: "m³/(s·Pa)",
            description: "turbine conductance G, or the orifice's describing-function G_eq = 3π/(8 K_q |Q̂|)",
            value: |r| Cell::Number(r.conductance_m3_s_pa),
        },
        Column {
            name: "mean_pneumatic_power_w",
            unit: "W",
            description: "mean pneumatic power P̄ = ½ G |p̂|²",
            value: |r| Cell::Number(r.mean_power_w),
        },
        Column {
            name: "incident_power_w",
            unit: "W",
            description: "incident wave power over the reference width, P_reg = ρ g H² B c_g / 8 (seed eq. 37)",
            value: |r| Cell::Number(r.incident_power_w),
        },
        Column {
            name: "capture_width_ratio",
            unit: "-",
            description: "CWR = P̄ / P_reg (seed eq. 36, as a fraction, not %)",
            value: |r| Cell::Number(r.capture_width_ratio()),
        },
        Column {
            name: "power_coefficient_m_s2",
            unit: "m·s²",
            description: "seed's P* = P̄ / (ρ g l³ ω³) (eq. 28); not dimensionless as defined",
            value: |r| Cell::Number(r.power_coefficient()),
        },
        Column {
            name: "describing_function_iterations",
            unit: "-",
            description: "linear solves of the orifice describing-function iteration (1 for a linear turbine)",
            value: |r| Cell::Count(r.describing_function_iterations),
        },
    ]);
    columns
}
