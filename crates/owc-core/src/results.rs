//! Per-frequency results and the one table that defines every CSV column (name, unit, meaning).

use num_complex::Complex64;

use crate::assembly::{CoupledSystem, Model};
use crate::bounds::{PowerBounds, UnitPowerBounds};
use crate::dof::Dof;
use crate::frequency::FrequencyResponse;
use crate::pto::PneumaticLaw;
use crate::radiation::{kernel_unit, KernelRow};
use crate::sea_state::{AnnualEnergyRow, SeaStateRow};
use crate::time_domain::{ChainStatistics, NewtonStatistics, Sample, TimeDomainRun};
use crate::validity::{ValidityLimits, ValidityRatios};

/// Everything reported for one model at one frequency: from the frequency domain, or from the
/// first harmonics of a time-domain run (then `time_domain` holds what only a run has).
#[derive(Debug, Clone, PartialEq)]
pub struct ResponseRow {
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
    /// Heading β of the regular waves, degrees from +x (`waves.heading_deg`: 0 or 180).
    pub wave_heading_deg: f64,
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
    /// Reference width B of the capture width ratio, m.
    pub reference_width_m: f64,
    /// What the model could absorb at this frequency and wave height (crate::bounds).
    pub power_bounds: PowerBounds,
    /// The case's limits of a linear answer (crate::validity).
    pub validity_limits: ValidityLimits,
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
    /// Evaluations of the describing-function residual plus the final response (1 for a linear
    /// turbine, 0 in the time domain).
    pub describing_function_iterations: usize,
    /// Equivalent linear damping of the quadratic drags by the describing function
    /// (crate::drag): water column on the stroke (N·s/m), surge (N·s/m), heave (N·s/m), pitch
    /// (N·m·s/rad); zero where a drag is off, and in the time domain (which applies them exactly).
    pub drag_damping: [f64; 4],
    /// What only a time-domain run reports.
    pub time_domain: Option<TimeDomainSummary>,
    /// The PTO law's name (crate::pto).
    pub pto_law: &'static str,
    /// Mean turbine shaft and electrical power (a turbine of a curve; crate::pto), W; `None`
    /// for the other laws and in the time domain.
    pub power_chain: Option<crate::pto::PowerChain>,
}

/// Time-domain quantities beyond the harmonic amplitudes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeDomainSummary {
    /// Largest |p| over the averaging window, Pa.
    pub peak_pressure_pa: f64,
    /// Mean pneumatic power over the window before the averaging window, W.
    pub previous_mean_power_w: f64,
    /// Residual of the power balance (P_exc − P_rad − P_pneu − P_drag) / P_exc over the window,
    /// dimensionless; `None` where P_exc = 0 but the other terms are not (see [`ratio`]).
    pub energy_balance_residual: Option<f64>,
    /// Time step, s.
    pub time_step_s: f64,
    /// Newton statistics.
    pub newton: NewtonStatistics,
    /// The chain beyond the chamber over the window (a turbine of a curve).
    pub chain: Option<ChainStatistics>,
}

/// What a row needs besides the system and its response: the wave and the scales.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RowContext {
    /// Propagating wavenumber k, rad/m.
    pub wavenumber_rad_m: f64,
    /// Water depth h, m.
    pub water_depth_m: f64,
    /// Regular wave height H, m.
    pub wave_height_m: f64,
    /// Heading β of the regular waves, degrees from +x.
    pub wave_heading_deg: f64,
    /// Incident wave power over the reference width, W.
    pub incident_power_w: f64,
    /// Reference width B of the capture width ratio, m.
    pub reference_width_m: f64,
    /// Inner free-surface area S_w, m².
    pub free_surface_area_m2: f64,
    /// Chamber water depth l, m.
    pub chamber_water_depth_m: f64,
    /// Water density ρ, kg/m³.
    pub water_density_kg_m3: f64,
    /// Gravity g, m/s².
    pub gravity_m_s2: f64,
    /// The case's limits of a linear answer.
    pub validity_limits: ValidityLimits,
    /// The PTO law at the case's air density.
    pub power_take_off: crate::pto::Law,
}

impl ResponseRow {
    /// Collects the reported quantities of a solved system.
    pub fn new(system: &CoupledSystem, response: &FrequencyResponse, context: &RowContext) -> Self {
        let RowContext {
            wavenumber_rad_m,
            water_depth_m,
            wave_height_m,
            wave_heading_deg,
            incident_power_w,
            reference_width_m,
            free_surface_area_m2,
            chamber_water_depth_m,
            water_density_kg_m3,
            gravity_m_s2,
            validity_limits,
            power_take_off,
        } = *context;
        let mut displacement = [None; 4];
        let mut added_mass = [None; 4];
        let mut radiation_damping = [None; 4];
        for (i, dof) in system.model.dofs().iter().enumerate() {
            displacement[dof.index()] = Some(response.displacement[i]);
            added_mass[dof.index()] = Some(system.added_mass[(i, i)]);
            radiation_damping[dof.index()] = Some(system.radiation_damping[(i, i)]);
        }
        let volume_change = system.volume_change(&response.displacement);
        ResponseRow {
            model: system.model,
            omega_rad_s: system.omega_rad_s,
            wavenumber_rad_m,
            water_depth_m,
            wave_height_m,
            wave_heading_deg,
            displacement,
            relative_stroke_m: -volume_change / free_surface_area_m2,
            pressure_pa: response.pressure_pa,
            volume_flux_m3_s: response.volume_flux_m3_s,
            conductance_m3_s_pa: response.conductance_m3_s_pa,
            mean_power_w: response.mean_power_w,
            incident_power_w,
            reference_width_m,
            power_bounds: UnitPowerBounds::of(system).at_amplitude(crate::waves::regular::amplitude_m(wave_height_m)),
            validity_limits,
            added_mass,
            radiation_damping,
            chamber_water_depth_m,
            water_density_kg_m3,
            gravity_m_s2,
            describing_function_iterations: response.describing_function_iterations,
            drag_damping: [0.0; 4],
            time_domain: None,
            pto_law: power_take_off.label(),
            power_chain: power_take_off.harmonic_power_chain(response.volume_flux_m3_s.norm()),
        }
    }

    /// How far the response goes towards the case's limits of a linear answer (> 1: beyond).
    pub fn validity(&self) -> ValidityRatios {
        let amplitude = |dof: Dof| self.displacement[dof.index()].map(|x| x.norm());
        self.validity_limits.ratios(
            amplitude(Dof::Pitch),
            amplitude(Dof::Heave),
            self.relative_stroke_m.norm(),
        )
    }

    /// A row from the first harmonics of a time-domain run of `system`.
    pub fn from_time_domain(system: &CoupledSystem, run: &TimeDomainRun, context: &RowContext) -> Self {
        let dofs = system.model.dofs();
        let displacement = nalgebra::DVector::from_fn(dofs.len(), |i, _| run.displacement[dofs[i].index()]);
        let pressure = run.pressure_pa.norm();
        let response = FrequencyResponse {
            displacement,
            pressure_pa: run.pressure_pa,
            volume_flux_m3_s: run.volume_flux_m3_s,
            conductance_m3_s_pa: if pressure > 0.0 {
                run.volume_flux_m3_s.norm() / pressure
            } else {
                f64::NAN
            },
            mean_power_w: run.mean_power_w,
            describing_function_iterations: 0,
        };
        let mut row = ResponseRow::new(system, &response, context);
        // The run's own means, not the describing function's estimate from |Q̂₁|.
        row.power_chain = run.chain.map(|c| crate::pto::PowerChain {
            shaft_power_w: c.shaft_power_w,
            electrical_power_w: c.electrical_power_w,
            rotor_speed_rad_s: c.rotor_speed_mean_rad_s,
        });
        let e = run.energy;
        row.time_domain = Some(TimeDomainSummary {
            peak_pressure_pa: run.peak_pressure_pa,
            previous_mean_power_w: run.previous_mean_power_w,
            energy_balance_residual: ratio(
                e.excitation_w - e.radiation_w - e.pneumatic_w - e.drag_w,
                e.excitation_w,
            ),
            time_step_s: run.time_step_s,
            newton: run.newton,
            chain: run.chain,
        });
        row
    }

    /// Capture width ratio P̄ / P_reg, dimensionless.
    pub fn capture_width_ratio(&self) -> f64 {
        self.mean_power_w / self.incident_power_w
    }

    /// Capture width of a power P (W): P / J with J = P_reg / B the incident power per metre of
    /// crest, m.
    pub fn capture_width_of_m(&self, power_w: f64) -> f64 {
        power_w / self.incident_power_w * self.reference_width_m
    }

    /// Capture width ratio of a power P (W): P / P_reg, dimensionless.
    pub fn capture_width_ratio_of(&self, power_w: f64) -> f64 {
        power_w / self.incident_power_w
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
        self.radiation_damping[dof.index()].map(|b| b / (self.inertia_scale(dof) * self.omega_rad_s))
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

pub(crate) fn number(v: Option<f64>) -> Cell {
    v.map(Cell::Number).unwrap_or(Cell::Empty)
}

/// `numerator / denominator` where the quotient has a value: 0 / 0 is 0 (two quantities that
/// are both exactly zero — a closed chamber's power in both domains — do not differ), x / 0 for
/// x ≠ 0 has none (an empty cell).
pub fn ratio(numerator: f64, denominator: f64) -> Option<f64> {
    if denominator != 0.0 {
        Some(numerator / denominator)
    } else if numerator == 0.0 {
        Some(0.0)
    } else {
        None
    }
}

/// A number where it is finite, an empty cell where it is undefined (NaN or ±∞).
pub(crate) fn finite(v: f64) -> Cell {
    number(Some(v).filter(|v| v.is_finite()))
}

/// Phase of a complex amplitude, rad; none for a zero amplitude (the phase of nothing).
fn phase(z: Complex64) -> Option<f64> {
    (z != Complex64::new(0.0, 0.0)).then(|| z.arg())
}

macro_rules! dof_columns {
    ($dof:expr, $name:literal, $unit:literal, $scale:literal) => {
        [
            Column {
                name: concat!($name, "_amplitude_", $unit),
                unit: $unit,
                description: concat!("amplitude |ξ̂| of ", $name, " (empty where the model holds it fixed)"),
                value: |r: &ResponseRow| number(r.displacement[$dof.index()].map(|x| x.norm())),
            },
            Column {
                name: concat!($name, "_phase_rad"),
                unit: "rad",
                description: concat!(
                    "phase of ",
                    $name,
                    " against the incident wave elevation at x = 0, e^{+iωt} (empty where the amplitude is 0)"
                ),
                value: |r: &ResponseRow| number(r.displacement[$dof.index()].and_then(phase)),
            },
            Column {
                name: concat!($name, "_added_mass_coefficient"),
                unit: "-",
                description: concat!("seed's m* = A_jj / (", $scale, ") of ", $name, " (eq. 25)"),
                value: |r: &ResponseRow| number(r.added_mass_coefficient($dof)),
            },
            Column {
                name: concat!($name, "_radiation_damping_coefficient"),
                unit: "-",
                description: concat!("seed's c* = B_jj / (", $scale, " ω) of ", $name, " (eq. 26)"),
                value: |r: &ResponseRow| number(r.radiation_damping_coefficient($dof)),
            },
            Column {
                name: concat!($name, "_impedance_coefficient"),
                unit: "-",
                description: concat!("seed's |Z*| = |m* + i c*| of ", $name, " (eq. 27)"),
                value: |r: &ResponseRow| number(r.impedance_coefficient($dof)),
            },
        ]
    };
}

/// The three columns of one power bound (power, capture width, capture width ratio) for a row
/// type with a `power_bounds` field and `capture_width_of_m` / `capture_width_ratio_of`.
macro_rules! bound_columns {
    ($row:ty, $name:literal, $what:literal, $power:expr) => {
        [
            Column {
                name: concat!("bound_", $name, "_power_w"),
                unit: "W",
                description: concat!(
                    "upper bound on P̄: ",
                    $what,
                    " (docs/BOUNDS.md; empty where unbounded or undefined)"
                ),
                value: |r: &$row| number(($power)(&r.power_bounds).filter(|p: &f64| p.is_finite())),
            },
            Column {
                name: concat!("bound_", $name, "_capture_width_m"),
                unit: "m",
                description: concat!(
                    "that bound's capture width (power over the incident power per metre of crest): ",
                    $what
                ),
                value: |r: &$row| {
                    number(
                        ($power)(&r.power_bounds)
                            .map(|p| r.capture_width_of_m(p))
                            .filter(|w: &f64| w.is_finite()),
                    )
                },
            },
            Column {
                name: concat!("bound_", $name, "_capture_width_ratio"),
                unit: "-",
                description: concat!("that bound's capture width over the reference width B: ", $what),
                value: |r: &$row| {
                    number(
                        ($power)(&r.power_bounds)
                            .map(|p| r.capture_width_ratio_of(p))
                            .filter(|c: &f64| c.is_finite()),
                    )
                },
            },
        ]
    };
}

/// The bound columns of a row type (all modes, reactive and passive chamber PTO, the passive
/// conductance); `$where` says what the bounds are of (a regular wave, a sea state).
macro_rules! all_bound_columns {
    ($row:ty, $conductance:literal) => {{
        let mut columns: Vec<Column<$row>> = Vec::new();
        columns.extend(bound_columns!(
            $row,
            "all_modes",
            "every DOF of the model with optimal (reactive) control, (a²/8) Xᴴ B⁺ X",
            |b: &PowerBounds| Some(b.all_modes_w)
        ));
        columns.extend(bound_columns!(
            $row,
            "reactive_pto",
            "the chamber PTO alone with the optimal complex conductance Y*, a² q² / (8 Re Y)",
            |b: &PowerBounds| b.reactive_pto_w
        ));
        columns.extend(bound_columns!(
            $row,
            "passive_pto",
            "the chamber PTO alone with the best real conductance, a² q² / (4 (|Y| + Re Y)) at G = |Y|",
            |b: &PowerBounds| b.passive_pto_w
        ));
        columns.push(Column {
            name: "bound_passive_pto_conductance_m3_s_pa",
            unit: "m³/(s·Pa)",
            description: $conductance,
            value: |r: &$row| number(r.power_bounds.passive_conductance_m3_s_pa.filter(|g| g.is_finite())),
        });
        columns
    }};
}

/// Columns of `frequency_domain.csv`, in order.
pub fn frequency_domain_columns() -> Vec<Column<ResponseRow>> {
    let mut columns: Vec<Column<ResponseRow>> = vec![
        Column {
            name: "model",
            unit: "text",
            description: "`sdof` (water column, body fixed) or `mdof` (surge, heave, pitch and water column)",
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
        Column {
            name: "heading_deg",
            unit: "deg",
            description: "heading β of the regular waves, degrees from +x, the direction they travel (`waves.heading_deg`: 0 towards +x, 180 towards −x)",
            value: |r| Cell::Number(r.wave_heading_deg),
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
            value: |r: &ResponseRow| Cell::Number(r.relative_stroke_m.norm()),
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
            description: "phase of p̂ against the incident wave elevation at x = 0 (empty where |p̂| = 0)",
            value: |r| number(phase(r.pressure_pa)),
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
            description: "turbine conductance G (0 for a closed chamber), or the orifice's describing-function G_eq = 3π/(8 K_q |Q̂|); time domain: |Q̂₁|/|p̂₁| of the first harmonics; empty where undefined (no flow through an orifice, |p̂₁| = 0)",
            value: |r| finite(r.conductance_m3_s_pa),
        },
        Column {
            name: "mean_pneumatic_power_w",
            unit: "W",
            description: "mean pneumatic power P̄ = ½ G |p̂|² (time domain: mean of p Q over the averaging window)",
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
    ]);
    columns.extend(all_bound_columns!(
        ResponseRow,
        "the real conductance |Y| that reaches the passive bound (Y = iω (f_pᵀ Z⁻¹ f_p + C_a), the chamber's admittance)"
    ));
    columns.extend([
        Column {
            name: "validity_pitch_ratio",
            unit: "-",
            description: "pitch amplitude over `validity.maximum_pitch_rad` (default 0.25 rad): > 1 is beyond the linear range (empty where pitch is fixed)",
            value: |r: &ResponseRow| number(r.validity().pitch),
        },
        Column {
            name: "validity_stroke_ratio",
            unit: "-",
            description: "relative stroke amplitude over `validity.maximum_relative_stroke_m` (default: the air column's height V₀/S_w): > 1 is beyond the linear range",
            value: |r| Cell::Number(r.validity().relative_stroke),
        },
        Column {
            name: "validity_heave_ratio",
            unit: "-",
            description: "heave amplitude over `validity.maximum_heave_m` (empty where heave is fixed or no limit is set)",
            value: |r| number(r.validity().heave),
        },
        Column {
            name: "beyond_linear_range",
            unit: "text",
            description: "the limits exceeded, `;`-separated (`pitch`, `stroke`, `heave`); empty within all of them",
            value: |r| Cell::Text(r.validity().label()),
        },
    ]);
    columns.extend([
        Column {
            name: "describing_function_iterations",
            unit: "-",
            description: "evaluations of the orifice describing-function residual until G is within the case's tolerance of G_eq (Newton's method from a closed-form start: 1–4 evaluations; bracket and Brent, 5–8, at a frequency where the motion block Z alone is singular), plus 1 for the final response (1 for a linear turbine, 0 in the time domain)",
            value: |r: &ResponseRow| Cell::Count(r.describing_function_iterations),
        },
        Column {
            name: "water_column_drag_damping_n_s_m",
            unit: "N·s/m",
            description: "equivalent linear damping (8/(3π)) c_w |û| of the water column's quadratic drag on the stroke u (describing function; 0 without drag and in the time domain, which applies the drag exactly)",
            value: |r: &ResponseRow| Cell::Number(r.drag_damping[0]),
        },
        Column {
            name: "surge_drag_damping_n_s_m",
            unit: "N·s/m",
            description: "equivalent linear damping (8/(3π)) c_1 |ξ̇̂1| of the hull's quadratic surge drag (0 without it, where surge is fixed, and in the time domain)",
            value: |r: &ResponseRow| Cell::Number(r.drag_damping[1]),
        },
        Column {
            name: "heave_drag_damping_n_s_m",
            unit: "N·s/m",
            description: "equivalent linear damping (8/(3π)) c_3 |ξ̇̂3| of the hull's quadratic heave drag (0 without it, where heave is fixed, and in the time domain)",
            value: |r: &ResponseRow| Cell::Number(r.drag_damping[2]),
        },
        Column {
            name: "pitch_drag_damping_n_m_s_rad",
            unit: "N·m·s/rad",
            description: "equivalent linear damping (8/(3π)) c_5 |ξ̇̂5| of the hull's quadratic pitch drag (0 without it, where pitch is fixed, and in the time domain)",
            value: |r: &ResponseRow| Cell::Number(r.drag_damping[3]),
        },
    ]);
    columns.extend(power_chain_columns());
    columns
}

/// The PTO's label and the chain beyond the chamber (crate::pto): in frequency_domain.csv and
/// time_domain.csv (where the chain is empty: the run records no shaft power).
fn power_chain_columns() -> [Column<ResponseRow>; 5] {
    [
        Column {
            name: "pto_law",
            unit: "text",
            description: "the PTO law: linear_turbine, orifice, wells_turbine or biradial_turbine (pto.type)",
            value: |r: &ResponseRow| Cell::Text(r.pto_law),
        },
        Column {
            name: "turbine_shaft_power_w",
            unit: "W",
            description: "mean turbine shaft power ⟨ρ Ω³ D⁵ Π(Φ)⟩ over the period of the describing function's harmonic flux at the rotor's constant or settled speed (a turbine of a curve; docs/PTO.md), in the time domain the run's mean; empty for the other laws",
            value: |r: &ResponseRow| number(r.power_chain.map(|c| c.shaft_power_w)),
        },
        Column {
            name: "electrical_power_w",
            unit: "W",
            description: "mean electrical power: ⟨min(η_gen P_t, P_rated)⟩ at constant speed, min(η_gen T_gen Ω, P_rated) with a speed control (η_gen constant or of the load P_in/P_rated, pto.generator_efficiency_file) (a turbine of a curve with its generator), in the time domain the run's mean; empty as turbine_shaft_power_w",
            value: |r: &ResponseRow| number(r.power_chain.map(|c| c.electrical_power_w)),
        },
        Column {
            name: "turbine_efficiency",
            unit: "-",
            description: "turbine_shaft_power_w / mean_pneumatic_power_w (the valve's flow counts in the pneumatic power); empty as turbine_shaft_power_w",
            value: |r: &ResponseRow| number(r.power_chain.and_then(|c| ratio(c.shaft_power_w, r.mean_power_w))),
        },
        Column {
            name: "rotor_speed_rad_s",
            unit: "rad/s",
            description: "the turbine rotor's speed: constant, or the one its control law settles to for the wave (the mean torque balance, docs/PTO.md); in the time domain the mean over the window; empty as turbine_shaft_power_w",
            value: |r: &ResponseRow| number(r.power_chain.map(|c| c.rotor_speed_rad_s)),
        },
    ]
}

fn chain_value(r: &ResponseRow, f: fn(&ChainStatistics) -> f64) -> Cell {
    number(r.time_domain.as_ref().and_then(|t| t.chain.as_ref()).map(f))
}

fn time_domain_value(r: &ResponseRow, f: fn(&TimeDomainSummary) -> Cell) -> Cell {
    r.time_domain.as_ref().map(f).unwrap_or(Cell::Empty)
}

/// Columns of `time_domain.csv`: those of `frequency_domain.csv` (amplitudes and phases are the
/// first harmonics over the averaging window), then the run's own.
pub fn time_domain_columns() -> Vec<Column<ResponseRow>> {
    let mut columns = frequency_domain_columns();
    columns.extend([
        Column {
            name: "peak_chamber_pressure_pa",
            unit: "Pa",
            description: "largest |p(t)| over the averaging window",
            value: |r: &ResponseRow| time_domain_value(r, |t| Cell::Number(t.peak_pressure_pa)),
        },
        Column {
            name: "steady_state_power_change",
            unit: "-",
            description: "(P̄ − P̄_prev) / P̄, P̄_prev over the window just before the averaging window: near 0 in steady state; 0 when both are 0 (a closed chamber), empty when only P̄ is",
            value: |r| match &r.time_domain {
                Some(t) => number(ratio(r.mean_power_w - t.previous_mean_power_w, r.mean_power_w)),
                None => Cell::Empty,
            },
        },
        Column {
            name: "energy_balance_residual",
            unit: "-",
            description: "(P_exc − P_rad − P̄ − P_drag) / P_exc over the averaging window: excitation work against radiated, pneumatic and drag energy; 0 when every term is 0, empty when only P_exc is",
            value: |r| time_domain_value(r, |t| number(t.energy_balance_residual)),
        },
        Column {
            name: "time_step_s",
            unit: "s",
            description: "time step Δt",
            value: |r| time_domain_value(r, |t| Cell::Number(t.time_step_s)),
        },
        Column {
            name: "time_steps",
            unit: "-",
            description: "time steps taken",
            value: |r| time_domain_value(r, |t| Cell::Count(t.newton.steps)),
        },
        Column {
            name: "newton_iterations",
            unit: "-",
            description: "Newton iterations over all steps; each is one evaluation of the step's scalar chamber-pressure equation, the linear mechanics being eliminated (before 2026-12-14: one 5×5 solve of the whole state)",
            value: |r| time_domain_value(r, |t| Cell::Count(t.newton.iterations)),
        },
        Column {
            name: "newton_iterations_max_per_step",
            unit: "-",
            description: "largest number of Newton iterations (scalar pressure-equation evaluations) of one step",
            value: |r| time_domain_value(r, |t| Cell::Count(t.newton.maximum_iterations_per_step)),
        },
        Column {
            name: "rotor_speed_std_rad_s",
            unit: "rad/s",
            description: "standard deviation of the rotor speed Ω(t) over the window (a turbine of a curve; 0 at constant speed); empty for the other laws",
            value: |r| chain_value(r, |c| c.rotor_speed_std_rad_s),
        },
        Column {
            name: "rotor_speed_min_rad_s",
            unit: "rad/s",
            description: "least rotor speed over the window; empty as rotor_speed_std_rad_s",
            value: |r| chain_value(r, |c| c.rotor_speed_min_rad_s),
        },
        Column {
            name: "rotor_speed_max_rad_s",
            unit: "rad/s",
            description: "largest rotor speed over the window; empty as rotor_speed_std_rad_s",
            value: |r| chain_value(r, |c| c.rotor_speed_max_rad_s),
        },
        Column {
            name: "generator_input_power_w",
            unit: "W",
            description: "mean mechanical input T_gen Ω of the generator (at constant speed: the shaft power) over the window; empty as rotor_speed_std_rad_s",
            value: |r| chain_value(r, |c| c.generator_input_w),
        },
        Column {
            name: "generator_efficiency",
            unit: "-",
            description: "electrical_power_w / generator_input_power_w: the generator's mean efficiency over the window, its rating's shedding included (as irregular_time_domain.csv's); 0 when both are 0; empty as rotor_speed_std_rad_s",
            value: |r| {
                number(
                    r.time_domain
                        .as_ref()
                        .and_then(|t| t.chain.as_ref())
                        .and_then(|c| ratio(c.electrical_power_w, c.generator_input_w)),
                )
            },
        },
        Column {
            name: "brake_power_w",
            unit: "W",
            description: "mean power of the overspeed brake above pto.maximum_rotor_speed_rad_s over the window; empty as rotor_speed_std_rad_s",
            value: |r| chain_value(r, |c| c.brake_power_w),
        },
        Column {
            name: "rotor_energy_balance_residual",
            unit: "-",
            description: "(P̄_t − P̄_gen − P̄_brake − Δ(½IΩ²)/T_window) / P̄_t, the means by the trapezoidal rule: the rotor's energy balance over the window, O(Δt²); 0 when P̄_t is 0; empty as rotor_speed_std_rad_s",
            value: |r| {
                chain_value(r, |c| {
                    let residual = c.shaft_power_w
                        - c.generator_input_w
                        - c.brake_power_w
                        - c.net_power_trapezoid_correction_w
                        - c.rotor_kinetic_energy_change_j / c.window_s;
                    ratio(residual, c.shaft_power_w).unwrap_or(0.0)
                })
            },
        },
        Column {
            name: "valve_flux_mean_abs_m3_s",
            unit: "m³/s",
            description: "mean |Q_v| through the relief valve over the window (0 without one); empty as rotor_speed_std_rad_s",
            value: |r| chain_value(r, |c| c.valve_flux_mean_abs_m3_s),
        },
        Column {
            name: "valve_bypass_share",
            unit: "-",
            description: "Σ|Q_v| / Σ|Q|: the share of the chamber's flux the relief valve bypasses over the window; empty as rotor_speed_std_rad_s",
            value: |r| chain_value(r, |c| c.bypassed_flux_share),
        },
    ]);
    columns
}

/// Frequency domain and time domain side by side for one model and frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct ComparisonRow {
    /// Frequency-domain row.
    pub frequency_domain: ResponseRow,
    /// Time-domain row.
    pub time_domain: ResponseRow,
}

/// Columns of `comparison.csv`.
pub fn comparison_columns() -> Vec<Column<ComparisonRow>> {
    vec![
        Column {
            name: "model",
            unit: "text",
            description: "`sdof` or `mdof`",
            value: |r| Cell::Text(r.frequency_domain.model.name()),
        },
        Column {
            name: "omega_rad_s",
            unit: "rad/s",
            description: "wave frequency ω",
            value: |r| Cell::Number(r.frequency_domain.omega_rad_s),
        },
        Column {
            name: "period_s",
            unit: "s",
            description: "wave period T",
            value: |r| Cell::Number(crate::waves::period_from_omega(r.frequency_domain.omega_rad_s)),
        },
        Column {
            name: "heading_deg",
            unit: "deg",
            description: "heading β of the regular waves, degrees from +x (`waves.heading_deg`)",
            value: |r| Cell::Number(r.frequency_domain.wave_heading_deg),
        },
        Column {
            name: "fd_mean_pneumatic_power_w",
            unit: "W",
            description: "frequency-domain P̄ (orifice: describing function)",
            value: |r| Cell::Number(r.frequency_domain.mean_power_w),
        },
        Column {
            name: "td_mean_pneumatic_power_w",
            unit: "W",
            description: "time-domain P̄",
            value: |r| Cell::Number(r.time_domain.mean_power_w),
        },
        Column {
            name: "power_relative_difference",
            unit: "-",
            description: "(P̄_td − P̄_fd) / P̄_td; 0 when both are 0 (a closed chamber), empty when only P̄_td is",
            value: |r| {
                number(ratio(
                    r.time_domain.mean_power_w - r.frequency_domain.mean_power_w,
                    r.time_domain.mean_power_w,
                ))
            },
        },
        Column {
            name: "fd_capture_width_ratio",
            unit: "-",
            description: "frequency-domain CWR",
            value: |r| Cell::Number(r.frequency_domain.capture_width_ratio()),
        },
        Column {
            name: "td_capture_width_ratio",
            unit: "-",
            description: "time-domain CWR",
            value: |r| Cell::Number(r.time_domain.capture_width_ratio()),
        },
        Column {
            name: "fd_chamber_pressure_amplitude_pa",
            unit: "Pa",
            description: "frequency-domain |p̂|",
            value: |r| Cell::Number(r.frequency_domain.pressure_pa.norm()),
        },
        Column {
            name: "td_chamber_pressure_amplitude_pa",
            unit: "Pa",
            description: "time-domain first-harmonic |p̂₁|",
            value: |r| Cell::Number(r.time_domain.pressure_pa.norm()),
        },
        Column {
            name: "td_peak_chamber_pressure_pa",
            unit: "Pa",
            description: "time-domain largest |p(t)|",
            value: |r| time_domain_value(&r.time_domain, |t| Cell::Number(t.peak_pressure_pa)),
        },
    ]
}

macro_rules! series_dof {
    ($i:literal, $name:literal, $unit:literal) => {
        [
            Column {
                name: concat!($name, "_displacement_", $unit),
                unit: $unit,
                description: concat!($name, " displacement (0 where the model holds it fixed)"),
                value: |s: &Sample| Cell::Number(s.displacement[$i]),
            },
            Column {
                name: concat!($name, "_velocity_", $unit, "_s"),
                unit: concat!($unit, "/s"),
                description: concat!($name, " velocity"),
                value: |s: &Sample| Cell::Number(s.velocity[$i]),
            },
        ]
    };
}

/// Columns of the time-series files.
pub fn time_series_columns() -> Vec<Column<Sample>> {
    let mut columns: Vec<Column<Sample>> = vec![
        Column {
            name: "time_s",
            unit: "s",
            description: "time t",
            value: |s| Cell::Number(s.time_s),
        },
        Column {
            name: "wave_elevation_m",
            unit: "m",
            description: "incident wave elevation η(t) at x = 0 (with the excitation's ramp)",
            value: |s| Cell::Number(s.elevation_m),
        },
    ];
    columns.extend(series_dof!(0, "surge", "m"));
    columns.extend(series_dof!(1, "heave", "m"));
    columns.extend(series_dof!(2, "pitch", "rad"));
    columns.extend(series_dof!(3, "piston", "m"));
    columns.extend([
        Column {
            name: "chamber_pressure_pa",
            unit: "Pa",
            description: "chamber gauge pressure p",
            value: |s: &Sample| Cell::Number(s.pressure_pa),
        },
        Column {
            name: "volume_flux_m3_s",
            unit: "m³/s",
            description: "air volume flux Q out through the turbine",
            value: |s: &Sample| Cell::Number(s.volume_flux_m3_s),
        },
        Column {
            name: "pneumatic_power_w",
            unit: "W",
            description: "instantaneous pneumatic power p Q",
            value: |s: &Sample| Cell::Number(s.pneumatic_power_w),
        },
        Column {
            name: "turbine_shaft_power_w",
            unit: "W",
            description: "instantaneous turbine shaft power T_t Ω (a turbine of a curve); empty for the other laws",
            value: |s: &Sample| number(s.chain.map(|c| c.shaft_power_w)),
        },
        Column {
            name: "electrical_power_w",
            unit: "W",
            description: "instantaneous electrical power; empty as turbine_shaft_power_w",
            value: |s: &Sample| number(s.chain.map(|c| c.electrical_power_w)),
        },
        Column {
            name: "rotor_speed_rad_s",
            unit: "rad/s",
            description: "rotor speed Ω; empty as turbine_shaft_power_w",
            value: |s: &Sample| number(s.chain.map(|c| c.rotor_speed_rad_s)),
        },
        Column {
            name: "valve_flux_m3_s",
            unit: "m³/s",
            description: "flux through the relief valve Q_v (0 without one); empty as turbine_shaft_power_w",
            value: |s: &Sample| number(s.chain.map(|c| c.valve_flux_m3_s)),
        },
    ]);
    columns
}

macro_rules! spread_columns {
    ($name:literal, $unit:literal, $what:literal, $value:expr) => {
        [
            Column {
                name: concat!($name, "_std_", $unit),
                unit: $unit,
                description: concat!(
                    "standard deviation σ of ",
                    $what,
                    " (empty where the model holds it fixed)"
                ),
                value: |r: &SeaStateRow| number($value(r)),
            },
            Column {
                name: concat!($name, "_significant_", $unit),
                unit: $unit,
                description: concat!(
                    "significant value 4σ of ",
                    $what,
                    " (as Hm0 = 4√m0: the mean height, crest to trough, of the highest third)"
                ),
                value: |r: &SeaStateRow| number($value(r).map(|s: f64| 4.0 * s)),
            },
        ]
    };
}

/// Columns of `sea_states.csv` and `power_matrix.csv` (one row per model and sea state), in
/// order.
pub fn sea_state_columns() -> Vec<Column<SeaStateRow>> {
    let mut columns: Vec<Column<SeaStateRow>> = vec![
        Column {
            name: "model",
            unit: "text",
            description: "`sdof` or `mdof`",
            value: |r| Cell::Text(r.model.name()),
        },
        Column {
            name: "spectrum",
            unit: "text",
            description: "`jonswap`, `pierson_moskowitz` or `file`",
            value: |r| Cell::Text(r.shape_name),
        },
        Column {
            name: "hm0_m",
            unit: "m",
            description: "target significant wave height Hm0 = 4√m0 (the bin centre in a power matrix)",
            value: |r| Cell::Number(r.target_hm0_m),
        },
        Column {
            name: "te_s",
            unit: "s",
            description: "target energy period Te = m₋₁/m0 (empty when the case gave Tp or a file)",
            value: |r| number(r.target_te_s),
        },
        Column {
            name: "achieved_hm0_m",
            unit: "m",
            description: "Hm0 of the spectrum inside the coefficients' band, as the quadrature holds it",
            value: |r| Cell::Number(r.achieved_hm0_m),
        },
        Column {
            name: "achieved_te_s",
            unit: "s",
            description: "Te of the spectrum inside the band, as the quadrature holds it",
            value: |r| Cell::Number(r.achieved_te_s),
        },
        Column {
            name: "tp_s",
            unit: "s",
            description: "peak period Tp (from Te by the shape's own Te/Tp when Te was given)",
            value: |r| Cell::Number(r.tp_s),
        },
        Column {
            name: "heading_deg",
            unit: "deg",
            description: "heading of the waves, degrees from +x: 0, towards +x (the sea states keep it whatever `waves.heading_deg`, which turns the regular waves only)",
            value: |_| Cell::Number(crate::waves::IRREGULAR_HEADING_DEG),
        },
        Column {
            name: "gamma",
            unit: "-",
            description: "JONSWAP peak enhancement γ (1 for Pierson–Moskowitz; empty for a file)",
            value: |r| number(r.gamma),
        },
        Column {
            name: "band_energy_fraction",
            unit: "-",
            description:
                "share of the spectrum's m0 inside the coefficients' band (the rest is not seen by the device)",
            value: |r| Cell::Number(r.band_energy_fraction),
        },
        Column {
            name: "power_flux_w_m",
            unit: "W/m",
            description: "wave power flux J = ρ g ∫ S(f) c_g(f) df of the whole spectrum, per metre of crest",
            value: |r| Cell::Number(r.power_flux_w_m),
        },
        Column {
            name: "mean_power_w",
            unit: "W",
            description: "mean pneumatic power P̄ = E[p Q] (orifice: 2√(2/π) K_q σ_Q³)",
            value: |r| Cell::Number(r.response.mean_power_w),
        },
        Column {
            name: "capture_width_m",
            unit: "m",
            description: "capture width P̄ / J",
            value: |r| finite(r.capture_width_m()),
        },
        Column {
            name: "capture_width_ratio",
            unit: "-",
            description: "capture width over the reference width B",
            value: |r| finite(r.capture_width_ratio()),
        },
    ];
    columns.extend(spread_columns!("surge", "m", "surge", |r: &SeaStateRow| r.displacement_std[0]));
    columns.extend(spread_columns!("heave", "m", "heave", |r: &SeaStateRow| r.displacement_std[1]));
    columns.extend(spread_columns!("pitch", "rad", "pitch", |r: &SeaStateRow| r.displacement_std[2]));
    columns.extend(spread_columns!(
        "piston",
        "m",
        "the water column (piston)",
        |r: &SeaStateRow| r.displacement_std[3]
    ));
    columns.extend(spread_columns!(
        "stroke",
        "m",
        "the stroke −f_p·ξ/S_w (water column relative to the hull)",
        |r: &SeaStateRow| Some(r.response.stroke_std_m)
    ));
    columns.extend(spread_columns!(
        "pressure",
        "pa",
        "the chamber gauge pressure (of the linearized PTO)",
        |r: &SeaStateRow| Some(r.response.pressure_std_pa)
    ));
    columns.extend(spread_columns!(
        "flux",
        "m3_s",
        "the volume flux through the PTO",
        |r: &SeaStateRow| Some(r.response.flux_std_m3_s)
    ));
    columns.extend([
        Column {
            name: "conductance_m3_s_pa",
            unit: "m³/(s·Pa)",
            description:
                "turbine G, or the orifice's Gaussian equivalent G_eq = √(π/8)/(K_q σ_Q) (empty when nothing flows)",
            value: |r: &SeaStateRow| finite(r.response.conductance_m3_s_pa),
        },
        Column {
            name: "conductance_iterations",
            unit: "-",
            description: "evaluations of σ_Q(G) by the orifice's fixed-point iteration (0 for a linear turbine)",
            value: |r: &SeaStateRow| Cell::Count(r.response.iterations),
        },
        Column {
            name: "water_column_drag_damping_n_s_m",
            unit: "N·s/m",
            description: "equivalent linear damping √(8/π) c_w σ_u̇ of the water column's quadratic drag on the stroke velocity (Gaussian linearization; 0 without drag)",
            value: |r: &SeaStateRow| Cell::Number(r.response.drag_damping[0]),
        },
        Column {
            name: "surge_drag_damping_n_s_m",
            unit: "N·s/m",
            description: "equivalent linear damping √(8/π) c_1 σ of the hull's quadratic surge drag (0 without it or where surge is fixed)",
            value: |r: &SeaStateRow| Cell::Number(r.response.drag_damping[1]),
        },
        Column {
            name: "heave_drag_damping_n_s_m",
            unit: "N·s/m",
            description: "equivalent linear damping √(8/π) c_3 σ of the hull's quadratic heave drag (0 without it or where heave is fixed)",
            value: |r: &SeaStateRow| Cell::Number(r.response.drag_damping[2]),
        },
        Column {
            name: "pitch_drag_damping_n_m_s_rad",
            unit: "N·m·s/rad",
            description: "equivalent linear damping √(8/π) c_5 σ of the hull's quadratic pitch drag (0 without it or where pitch is fixed)",
            value: |r: &SeaStateRow| Cell::Number(r.response.drag_damping[3]),
        },
        Column {
            name: "drag_iterations",
            unit: "-",
            description: "iterations of the drags' Gaussian fixed point, each an orifice fixed point over the spectrum (0 without drag)",
            value: |r: &SeaStateRow| Cell::Count(r.response.drag_iterations),
        },
    ]);
    columns.extend(all_bound_columns!(
        SeaStateRow,
        "the one real conductance whose power summed over the band's components is largest"
    ));
    columns.extend([
        Column {
            name: "turbine_shaft_power_w",
            unit: "W",
            description: "mean turbine shaft power E[ρ Ω³ D⁵ Π(Φ)] over the Gaussian flux of the spectral solve at the rotor's constant or settled speed (a turbine of a curve; docs/PTO.md); empty for the other laws",
            value: |r: &SeaStateRow| number(r.response.power_chain.map(|c| c.shaft_power_w)),
        },
        Column {
            name: "electrical_power_w",
            unit: "W",
            description: "mean electrical power E[min(η_gen P_t, P_rated)] at constant speed (η_gen of the load P_t/P_rated with a curve), min(η_gen T_gen Ω, P_rated) at the settled speed with a speed control (a turbine of a curve with its generator): the electrical power matrix; empty as turbine_shaft_power_w",
            value: |r: &SeaStateRow| number(r.response.power_chain.map(|c| c.electrical_power_w)),
        },
        Column {
            name: "turbine_efficiency",
            unit: "-",
            description: "turbine_shaft_power_w / mean_power_w; empty as turbine_shaft_power_w",
            value: |r: &SeaStateRow| {
                number(
                    r.response
                        .power_chain
                        .and_then(|c| ratio(c.shaft_power_w, r.response.mean_power_w)),
                )
            },
        },
        Column {
            name: "rotor_speed_rad_s",
            unit: "rad/s",
            description: "the turbine rotor's speed: constant, or the one its control law settles to in the sea state (E[T_t(Q, Ω)] = T_gen(Ω) over the Gaussian flux, docs/PTO.md); empty as turbine_shaft_power_w",
            value: |r: &SeaStateRow| number(r.response.power_chain.map(|c| c.rotor_speed_rad_s)),
        },
    ]);
    columns
}

/// Columns of `annual_energy.csv` (per model: one row per scatter bin, then the total).
pub fn annual_energy_columns() -> Vec<Column<AnnualEnergyRow>> {
    vec![
        Column {
            name: "model",
            unit: "text",
            description: "`sdof` or `mdof`",
            value: |r| Cell::Text(r.model.name()),
        },
        Column {
            name: "row",
            unit: "text",
            description: "`bin` (one scatter bin) or `total` (the year)",
            value: |r| Cell::Text(r.row),
        },
        Column {
            name: "hm0_m",
            unit: "m",
            description: "Hm0 bin centre (empty for the total)",
            value: |r| number(r.hm0_m),
        },
        Column {
            name: "te_s",
            unit: "s",
            description: "Te bin centre (empty for the total)",
            value: |r| number(r.te_s),
        },
        Column {
            name: "occurrence",
            unit: "-",
            description: "share of the mean year (8766 h) the sea state occurs",
            value: |r| Cell::Number(r.occurrence),
        },
        Column {
            name: "hours_per_year",
            unit: "h",
            description: "hours per year the sea state occurs",
            value: |r| Cell::Number(r.hours_per_year),
        },
        Column {
            name: "mean_power_w",
            unit: "W",
            description: "mean pneumatic power in the bin; for the total, the mean over the year (AEP / 8766 h)",
            value: |r| Cell::Number(r.mean_power_w),
        },
        Column {
            name: "energy_kwh_per_year",
            unit: "kWh",
            description: "energy per year: P̄ × hours; for the total, the annual energy production (AEP)",
            value: |r| Cell::Number(r.energy_kwh_per_year),
        },
        Column {
            name: "mean_electrical_power_w",
            unit: "W",
            description: "mean electrical power in the bin (a turbine with its generator), for the total the mean over the year; empty for the other PTO laws",
            value: |r| number(r.mean_electrical_power_w),
        },
        Column {
            name: "electrical_energy_kwh_per_year",
            unit: "kWh",
            description: "electrical energy per year: P̄_e × hours; for the total, the electrical AEP; empty as mean_electrical_power_w",
            value: |r| number(r.electrical_energy_kwh_per_year),
        },
    ]
}

/// The columns of `radiation.csv`.
pub fn radiation_columns() -> Vec<Column<KernelRow>> {
    vec![
        Column {
            name: "model",
            unit: "text",
            description: "`sdof` (piston alone) or `mdof` (surge, heave, pitch, piston)",
            value: |r| Cell::Text(r.model.name()),
        },
        Column {
            name: "dof_i",
            unit: "text",
            description: "force DOF i of the kernel entry K_ij",
            value: |r| Cell::Text(r.dof_i.name()),
        },
        Column {
            name: "dof_j",
            unit: "text",
            description: "motion DOF j of K_ij (K_ji = K_ij)",
            value: |r| Cell::Text(r.dof_j.name()),
        },
        Column {
            name: "time_s",
            unit: "s",
            description: "time t after a unit velocity impulse",
            value: |r| Cell::Number(r.time_s),
        },
        Column {
            name: "kernel",
            unit: "kernel_unit",
            description:
                "K_ij(t) = (2/π) ∫₀^∞ B_ij(ω) cos ωt dω of the table's B with its extensions (docs/TIME_DOMAIN.md)",
            value: |r| Cell::Number(r.kernel),
        },
        Column {
            name: "fitted_kernel",
            unit: "kernel_unit",
            description: "the state space's kernel (C e^{At} B)_ij, without the passivity feedthrough D",
            value: |r| Cell::Number(r.fitted_kernel),
        },
        Column {
            name: "kernel_unit",
            unit: "text",
            description: "unit of the two kernel columns: N/m, N/rad, N (moment per metre) or N·m/rad",
            value: |r| Cell::Text(kernel_unit(r.dof_i, r.dof_j)),
        },
    ]
}
