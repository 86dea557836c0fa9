//! The turbine's rotor and speed control (crates/owc-core/src/pto/rotor.rs; docs/PTO.md "Rotor
//! and control"): the time domain integrates I dΩ/dt = T_t − T_gen with the chamber; the
//! frequency and spectral solves run the rotor at the speed where the mean torques balance.
//! Checked: the rotor settles to that speed, and a huge inertia (no speed fluctuation) makes the
//! time domain the describing function's answer; the rotor's energy balance; the second order of
//! the trapezoidal rule; the spectral answer against irregular runs; bad fields exit 2.

use crate::common;

use common::{owc, workspace};
use owc_core::pto::{PneumaticLaw, PowerChain, Rotor};
use owc_core::time_domain::{self, InitialState, TimeDomainInputs, TimeDomainOptions, TimeDomainRun, TimeStep};
use owc_core::{frequency, sweep, Case, FrequencyDomainOptions, Model, PowerTakeOff};

fn shipped() -> Case {
    Case::from_file(&workspace().join("cases/bbdb_prototype_wells.toml")).expect("loads")
}

/// The case's PTO with the rotor's initial speed Ω0 (rad/s) and, if given, its inertia.
fn with_rotor(pto: PowerTakeOff, initial_speed_rad_s: f64, inertia_kg_m2: Option<f64>) -> PowerTakeOff {
    let PowerTakeOff::Turbine {
        kind,
        curve,
        rotor_diameter_m,
        relief_valve,
        generator,
        rotor,
        ..
    } = pto
    else {
        panic!("a turbine")
    };
    let rotor = rotor.map(|r| Rotor {
        inertia_kg_m2: inertia_kg_m2.unwrap_or(r.inertia_kg_m2),
        ..r
    });
    PowerTakeOff::Turbine {
        kind,
        curve,
        rotor_diameter_m,
        rotor_speed_rad_s: initial_speed_rad_s,
        relief_valve,
        generator,
        rotor,
    }
}

/// The frequency domain's chain (settled speed) at period T (s), amplitude a (m).
fn frequency_domain(case: &Case, model: Model, period_s: f64, amplitude_m: f64) -> (f64, PowerChain) {
    let rho = case.environment.air_density_kg_m3;
    let system = sweep::system(case, model, 2.0 * std::f64::consts::PI / period_s).expect("system");
    let pto = case.device.power_take_off;
    let fd = frequency::solve(&system, amplitude_m, &pto, rho, &FrequencyDomainOptions::default()).expect("fd");
    let chain = pto
        .law(rho)
        .harmonic_power_chain(fd.volume_flux_m3_s.norm())
        .expect("a turbine");
    (fd.mean_power_w, chain)
}

fn time_domain(
    case: &Case,
    model: Model,
    period_s: f64,
    amplitude_m: f64,
    pto: PowerTakeOff,
    options: &TimeDomainOptions,
    record: bool,
) -> TimeDomainRun {
    let system = sweep::system(case, model, 2.0 * std::f64::consts::PI / period_s).expect("system");
    let inputs = TimeDomainInputs {
        wave_amplitude_m: amplitude_m,
        power_take_off: pto,
        ..sweep::time_domain_inputs(case)
    };
    time_domain::simulate(&system, &inputs, options, &InitialState::default(), record).expect("td")
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b) / b
}

/// The describing function's own error against the time domain at constant speed on this case
/// (tests/pto.rs asserts it below 1 %; measured ≤ 0.1 %, docs/PTO.md).
const DESCRIBING_FUNCTION_ERROR: f64 = 0.01;

#[test]
fn the_rotor_settles_to_the_speed_of_the_mean_torque_balance() {
    // Started 20 % below the frequency domain's settled speed Ω*, the rotor of the shipped case
    // (I = 5000 kg m²) reaches it: the time constant I / (dT_gen/dΩ − dT̄_t/dΩ) ≈ I/(2aΩ*)
    // is a few periods. The frequency domain neglects the speed's fluctuation over the wave
    // period; its first-order effect on the mean torque is bounded by the relative range
    // (Ω_max − Ω_min)/Ω̄ the run measures, on top of the describing function's own error.
    // With a huge inertia (10⁴ × I, started at Ω*) there is no fluctuation left, and the time
    // domain's speed and powers are the frequency domain's within that error alone.
    let case = shipped();
    let options = TimeDomainOptions {
        time_step: TimeStep::StepsPerPeriod(200),
        periods: 80,
        ..Default::default()
    };
    for (model, period, amplitude) in [
        (Model::Mdof, 8.0, 1.0),
        (Model::Mdof, 11.0, 1.0),
        (Model::Sdof, 12.0, 1.5),
    ] {
        let (fd_power, fd) = frequency_domain(&case, model, period, amplitude);
        let speed = fd.rotor_speed_rad_s;
        let pto = case.device.power_take_off;
        let td = time_domain(
            &case,
            model,
            period,
            amplitude,
            with_rotor(pto, 0.8 * speed, None),
            &options,
            false,
        );
        let chain = td.chain.expect("a turbine");
        let fluctuation = (chain.rotor_speed_max_rad_s - chain.rotor_speed_min_rad_s) / chain.rotor_speed_mean_rad_s;
        let tolerance = DESCRIBING_FUNCTION_ERROR + fluctuation;
        let errors = [
            relative(speed, chain.rotor_speed_mean_rad_s),
            relative(fd_power, td.mean_power_w),
            relative(fd.shaft_power_w, chain.shaft_power_w),
            relative(fd.electrical_power_w, chain.electrical_power_w),
        ];
        eprintln!(
            "{model:?} T {period} s a {amplitude} m: Ω* {speed:.3} rad/s, TD Ω̄ {:.3} (σ {:.4}, range {fluctuation:.4}); (FD − TD)/TD: Ω {:+.4}, P̄ {:+.4}, P̄_t {:+.4}, P̄_e {:+.4}",
            chain.rotor_speed_mean_rad_s, chain.rotor_speed_std_rad_s, errors[0], errors[1], errors[2], errors[3]
        );
        for error in errors {
            assert!(
                error.abs() <= tolerance,
                "{model:?} T {period}: {errors:?} vs {tolerance}"
            );
        }
        let huge = time_domain(
            &case,
            model,
            period,
            amplitude,
            with_rotor(pto, speed, Some(5e7)),
            &options,
            false,
        );
        let still = huge.chain.expect("a turbine");
        let range = (still.rotor_speed_max_rad_s - still.rotor_speed_min_rad_s) / still.rotor_speed_mean_rad_s;
        assert!(range < 1e-3, "{range}");
        let errors = [
            relative(speed, still.rotor_speed_mean_rad_s),
            relative(fd_power, huge.mean_power_w),
            relative(fd.shaft_power_w, still.shaft_power_w),
        ];
        eprintln!(
            "  huge inertia: range {range:.2e}; (FD − TD)/TD: Ω {:+.5}, P̄ {:+.5}, P̄_t {:+.5}",
            errors[0], errors[1], errors[2]
        );
        for error in errors {
            assert!(error.abs() <= DESCRIBING_FUNCTION_ERROR + range, "{errors:?}");
        }
    }
}

#[test]
fn the_settled_speed_with_a_larger_control_coefficient_is_the_time_domains() {
    // With a = 0.5 N m s² the mean torque balance has an unstable (stalled) root below the
    // stable one, and standstill below that (docs/PTO.md, "Which balance"). The frequency
    // domain's settled speed is the first balance the rotor meets from its initial speed
    // Ω0 = 85 rad/s; the time domain started there (not near Ω*) must reach the same speed,
    // within the describing function's error plus the speed's range over the window.
    let mut case = shipped();
    if let PowerTakeOff::Turbine { rotor: Some(r), .. } = &mut case.device.power_take_off {
        r.coefficient_n_m_s_b = 0.5;
    }
    let options = TimeDomainOptions {
        time_step: TimeStep::StepsPerPeriod(200),
        periods: 120,
        ..Default::default()
    };
    for (model, period, amplitude) in [(Model::Mdof, 8.0, 1.0), (Model::Sdof, 12.0, 1.5)] {
        let (_, fd) = frequency_domain(&case, model, period, amplitude);
        let pto = case.device.power_take_off;
        let td = time_domain(&case, model, period, amplitude, pto, &options, false);
        let chain = td.chain.expect("a turbine");
        let fluctuation = (chain.rotor_speed_max_rad_s - chain.rotor_speed_min_rad_s) / chain.rotor_speed_mean_rad_s;
        let error = relative(fd.rotor_speed_rad_s, chain.rotor_speed_mean_rad_s);
        eprintln!(
            "a 0.5: {model:?} T {period} s a {amplitude} m: Ω* {:.3} rad/s, TD from 85 rad/s Ω̄ {:.3} (range {fluctuation:.4}): {error:+.4}",
            fd.rotor_speed_rad_s, chain.rotor_speed_mean_rad_s
        );
        assert!(fd.rotor_speed_rad_s < 80.0, "the balance is below the initial speed");
        assert!(error.abs() <= DESCRIBING_FUNCTION_ERROR + fluctuation, "{error}");
    }
}

#[test]
fn the_describing_function_with_a_rotor_converges_at_tolerance_1e_14() {
    // The fixed point G = G_eq(|Q̂(G)|) with a rotor evaluates the settled speed Ω*(|Q̂|) inside
    // every residual. Ω* used to be found to 1e-12 in ln Ω, so the residual carried noise of
    // that size and the iteration could not reach |φ| ≤ 1e-14 (SDOF, T = 6 s: 200 evaluations,
    // then "not converged" with a NaN residual); Ω* is now found to rounding. Both paths (the
    // general (n+1)-LU one and the sweep's Schur basis) at every period of the case, both
    // models: converged, and the returned G a fixed point to 1e-14 plus the residual's own
    // rounding (a few ulps of its terms).
    let mut case = shipped();
    case.frequency_domain.describing_function_tolerance = 1e-14;
    let rho = case.environment.air_density_kg_m3;
    let pto = case.device.power_take_off;
    let law = pto.law(rho);
    let amplitude = 0.5 * case.wave_height_m;
    let options = case.frequency_domain;
    for (model, omega) in sweep::tasks(&case) {
        let period = 2.0 * std::f64::consts::PI / omega;
        let system = sweep::system(&case, model, omega).expect("system");
        let fd = frequency::solve(&system, amplitude, &pto, rho, &options)
            .unwrap_or_else(|e| panic!("{model:?} T {period} s: {e}"));
        let g = fd.conductance_m3_s_pa;
        let residual = law.harmonic_residual(g, fd.volume_flux_m3_s.norm());
        assert!(
            residual.abs() <= 1e-14 + 1e-15,
            "{model:?} T {period} s: φ = {residual:e}"
        );
    }
    let fast = sweep::frequency_domain(&case).expect("the sweep converges at 1e-14");
    let reference = sweep::frequency_domain_reference(&case).expect("the general path converges at 1e-14");
    assert_eq!(fast.len(), reference.len());
}

#[test]
fn the_rotor_conserves_energy_to_the_integrators_accuracy() {
    // Over the window: P̄_t = P̄_gen + P̄_brake + Δ(½IΩ²)/T. The trapezoidal rule makes
    // ½I(Ω²_n+1 − Ω²_n) = Δt ¼(N_n + N_n+1)(Ω_n + Ω_n+1) exactly; the window's trapezoidal
    // mean of N Ω differs from that by −¼ Σ ΔN ΔΩ = O(Δt²): the residual falls about fourfold
    // per halved step (the rectangle rule's mean would leave an O(Δt) end term). The
    // turbine takes at most its best efficiency of the pneumatic power.
    let case = shipped();
    let (_, fd) = frequency_domain(&case, Model::Mdof, 8.0, 1.0);
    let pto = with_rotor(case.device.power_take_off, fd.rotor_speed_rad_s, None);
    let residual = |steps: usize| {
        let options = TimeDomainOptions {
            time_step: TimeStep::StepsPerPeriod(steps),
            periods: 40,
            ..Default::default()
        };
        let run = time_domain(&case, Model::Mdof, 8.0, 1.0, pto, &options, false);
        let c = run.chain.expect("a turbine");
        assert!(c.shaft_power_w <= 0.65 * run.mean_power_w, "{c:?}");
        (c.shaft_power_w
            - c.generator_input_w
            - c.brake_power_w
            - c.net_power_trapezoid_correction_w
            - c.rotor_kinetic_energy_change_j / c.window_s)
            / c.shaft_power_w
    };
    let (coarse, fine) = (residual(100), residual(200));
    eprintln!("rotor energy residual: {coarse:.3e} (100 steps/period), {fine:.3e} (200)");
    assert!(fine.abs() < 1e-4, "{fine}");
    assert!(fine.abs() < 1e-12 || coarse.abs() / fine.abs() > 3.0, "{coarse} {fine}");
}

#[test]
fn the_rotor_integration_is_second_order() {
    // Ω at t = 12 T from a start 20 % off its settled speed, at Δt = T/100, T/200, T/400: the
    // differences of successive levels fall by 2^p, p the order (Newmark, the chamber's and the
    // rotor's trapezoidal rules: 2).
    let case = shipped();
    let (_, fd) = frequency_domain(&case, Model::Mdof, 8.0, 1.0);
    let pto = with_rotor(case.device.power_take_off, 0.8 * fd.rotor_speed_rad_s, None);
    let speed_at_end = |steps: usize| {
        let options = TimeDomainOptions {
            time_step: TimeStep::StepsPerPeriod(steps),
            periods: 12,
            averaging_periods: 1,
            ..Default::default()
        };
        let run = time_domain(&case, Model::Mdof, 8.0, 1.0, pto, &options, true);
        let last = run.samples.expect("recorded").last().copied().expect("samples");
        last.chain.expect("a turbine").rotor_speed_rad_s
    };
    let levels = [speed_at_end(100), speed_at_end(200), speed_at_end(400)];
    let order = ((levels[0] - levels[1]) / (levels[1] - levels[2])).abs().log2();
    eprintln!("Ω(12 T): {levels:?}, order {order:.3}");
    assert!((1.7..2.4).contains(&order), "{order}");
}

#[test]
fn the_rotor_trajectory_at_the_default_tolerance_is_the_tight_solves() {
    // The step solves the chamber and the rotor by one Newton on the pair (s, Ω), the rotor's
    // correction applied to first order (pto/rotor.rs `rotor_step`). Its answer must be the
    // converged one: against the same run solved to a scaled correction of 1e-13 (every
    // correction then far below the first-order finish's error), the speed over the whole
    // trajectory differs by less than a thousandth of the integrator's own error, which the
    // difference between Δt = T/200 and T/400 estimates (three quarters of it, order 2). A
    // solver error of the size of the rotor's first guess (≈ Δt² Ω̈, 1e-6 of Ω here) fails.
    let case = shipped();
    let (_, fd) = frequency_domain(&case, Model::Mdof, 8.0, 1.0);
    let pto = with_rotor(case.device.power_take_off, 0.8 * fd.rotor_speed_rad_s, None);
    let speeds = |steps: usize, tolerance: f64| {
        let options = TimeDomainOptions {
            time_step: TimeStep::StepsPerPeriod(steps),
            periods: 12,
            averaging_periods: 1,
            newton_tolerance: tolerance,
            ..Default::default()
        };
        let run = time_domain(&case, Model::Mdof, 8.0, 1.0, pto, &options, true);
        run.samples
            .expect("recorded")
            .iter()
            .map(|s| s.chain.expect("a turbine").rotor_speed_rad_s)
            .collect::<Vec<f64>>()
    };
    let default = TimeDomainOptions::default().newton_tolerance;
    let (coarse, fine, tight) = (speeds(200, default), speeds(400, default), speeds(200, 1e-13));
    assert_eq!(coarse.len(), tight.len());
    let solver = coarse
        .iter()
        .zip(&tight)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let integrator = (coarse.last().expect("samples") - fine.last().expect("samples")).abs();
    eprintln!("Ω trajectory: solver error {solver:.3e} rad/s, integrator error {integrator:.3e} rad/s (12 T)");
    assert!(
        integrator > 0.0 && solver < 1e-3 * integrator,
        "{solver:e} vs {integrator:e}"
    );
}

#[test]
fn time_domain_csv_gives_the_generators_mean_efficiency() {
    // time_domain.csv's `generator_efficiency` = P̄_e / P̄_in, as irregular_time_domain.csv's.
    // The shipped generator has a constant η_gen = 0.95 and its control caps the input at
    // P_rated/η_gen, so on the rotor P_e = η_gen T_c Ω at every step and the ratio of the means
    // is η_gen to rounding, at every period, whether the input reaches the cap or not.
    let mut case = shipped();
    case.omega_rad_s = vec![2.0 * std::f64::consts::PI / 8.0, 2.0 * std::f64::consts::PI / 12.0];
    let options = TimeDomainOptions {
        time_step: TimeStep::StepsPerPeriod(100),
        periods: 20,
        ..Default::default()
    };
    let results = sweep::time_domain(&case, &options, &|| ()).expect("runs");
    let columns = owc_core::time_domain_columns();
    let column = columns
        .iter()
        .find(|c| c.name == "generator_efficiency")
        .expect("time_domain.csv has generator_efficiency");
    assert!(!results.rows.is_empty());
    for row in &results.rows {
        let owc_core::Cell::Number(efficiency) = (column.value)(row) else {
            panic!("a number on a turbine's row")
        };
        assert!((efficiency - 0.95).abs() < 1e-12, "{efficiency}");
    }
}

#[test]
fn the_spectral_speed_and_power_hold_against_irregular_runs() {
    // cases/bbdb_prototype_irregular.toml (JONSWAP Hm0 2.5 m, Te 9 s, three seeds of 1200 s,
    // state-space memory) with the shipped wave-to-wire turbine, its rotor started at the
    // spectral solve's settled speed. The spectral model assumes a Gaussian flux at a constant
    // speed; measured errors in docs/PTO.md. Asserted: the mean speed within the Gaussian
    // linearization's error on the pneumatic power (≈ 5 %, docs/PTO.md) plus twice the speed's
    // relative standard deviation the run measures (the fluctuation the model neglects).
    let mut case = Case::from_file(&workspace().join("cases/bbdb_prototype_irregular.toml")).expect("loads");
    case.device.power_take_off = shipped().device.power_take_off;
    let spectral = sweep::sea_states(&case).expect("spectral");
    for model in [Model::Sdof, Model::Mdof] {
        let row = spectral.sea_states.iter().find(|r| r.model == model).expect("row");
        let chain = row.response.power_chain.expect("a turbine");
        let mut started = case.clone();
        started.device.power_take_off = with_rotor(case.device.power_take_off, chain.rotor_speed_rad_s, None);
        let results = sweep::irregular::irregular(&started, &|| {}).expect("irregular");
        let (mut speeds, mut electrical, mut pneumatic, mut spreads) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for series in results
            .series
            .iter()
            .filter(|s| s.model == model && s.sea_state_index == 0)
        {
            let record: Vec<_> = series.samples.iter().filter(|s| s.time_s > 100.0).collect();
            let n = record.len() as f64;
            let mean = |f: &dyn Fn(&owc_core::time_domain::Sample) -> f64| record.iter().map(|s| f(s)).sum::<f64>() / n;
            let speed = mean(&|s| s.chain.expect("a turbine").rotor_speed_rad_s);
            let square = mean(&|s| s.chain.expect("a turbine").rotor_speed_rad_s.powi(2));
            speeds.push(speed);
            spreads.push((square - speed * speed).max(0.0).sqrt() / speed);
            electrical.push(mean(&|s| s.chain.expect("a turbine").electrical_power_w));
            pneumatic.push(mean(&|s| s.pneumatic_power_w));
        }
        let average = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        let (speed, spread) = (average(&speeds), average(&spreads));
        let errors = [
            relative(chain.rotor_speed_rad_s, speed),
            relative(row.response.mean_power_w, average(&pneumatic)),
            relative(chain.electrical_power_w, average(&electrical)),
        ];
        eprintln!(
            "{model:?} Hm0 2.5 m Te 9 s, {} seeds: Ω* {:.3}, TD Ω̄ {speed:.3} (σ/Ω̄ {spread:.4}); (spectral − TD)/TD: Ω {:+.4}, P̄ {:+.4}, P̄_e {:+.4}",
            speeds.len(),
            chain.rotor_speed_rad_s,
            errors[0],
            errors[1],
            errors[2]
        );
        assert!(speeds.len() >= 3);
        assert!(errors[0].abs() <= 0.05 + 2.0 * spread, "{errors:?} σ/Ω̄ {spread}");
    }
}

#[test]
fn bad_rotor_fields_exit_2_naming_the_file_and_the_field() {
    let text = std::fs::read_to_string(workspace().join("cases/bbdb_prototype_wells.toml")).expect("case");
    let mut document: toml::Table = text.parse().expect("parses");
    for key in ["table", "file"] {
        for section in ["hydrodynamics", "scatter"] {
            if let Some(toml::Value::String(name)) = document.get(section).and_then(|s| s.get(key)).cloned() {
                document[section][key] =
                    toml::Value::String(workspace().join("cases").join(name).display().to_string());
            }
        }
    }
    let curve = workspace()
        .join("cases/wells_curve_illustrative.csv")
        .display()
        .to_string();
    document["pto"]["curve_file"] = toml::Value::String(curve);
    let folder = tempfile::tempdir().expect("temp");
    for (what, edit, field) in [
        ("no inertia", ("rotor_inertia_kg_m2", None), "pto.rotor_inertia_kg_m2"),
        (
            "negative inertia",
            ("rotor_inertia_kg_m2", Some(toml::Value::Float(-1.0))),
            "pto.rotor_inertia_kg_m2",
        ),
        (
            "no coefficient",
            ("control_coefficient_n_m_s_b", None),
            "pto.control_coefficient_n_m_s_b",
        ),
        (
            "exponent 5",
            ("control_exponent", Some(toml::Value::Float(5.0))),
            "pto.control_exponent",
        ),
        (
            "slow limit",
            ("maximum_rotor_speed_rad_s", Some(toml::Value::Float(30.0))),
            "pto.maximum_rotor_speed_rad_s",
        ),
        (
            "unknown control",
            ("control", Some(toml::Value::String("torque".into()))),
            "pto.control",
        ),
        (
            "rotor at constant speed",
            ("control", Some(toml::Value::String("constant_speed".into()))),
            "pto.rotor_inertia_kg_m2",
        ),
    ] {
        let mut bad = document.clone();
        let pto = bad["pto"].as_table_mut().expect("a table");
        match edit.1 {
            None => {
                pto.remove(edit.0);
            }
            Some(value) => {
                pto.insert(edit.0.into(), value);
            }
        }
        let path = folder.path().join("bad.toml");
        std::fs::write(&path, toml::to_string(&bad).expect("writes")).expect("written");
        let outcome = owc(&["check", path.to_str().expect("utf-8")]);
        assert_eq!(outcome.code, 2, "{what}: {}", outcome.stderr);
        assert!(outcome.stderr.contains("bad.toml"), "{what}: {}", outcome.stderr);
        assert!(outcome.stderr.contains(field), "{what}: {}", outcome.stderr);
    }
}

/// The spectral solve of many sea states with a table kept across them
/// (`sea_state::solve_cached`: Newton on the conductance and the settled speed together,
/// crates/owc-core/src/pto/spectral_rotor.rs) against the generic fixed point (`sea_state::solve`)
/// on a 6 × 6 matrix of JONSWAP sea states of the shipped case, both models, with its speed
/// control (Ω0 = 85 rad/s, walking down), with the rotor started where it stalls (Ω0 = 2 rad/s:
/// no torque, the speed at the search's floor) and below the balances (Ω0 = 6 rad/s, walking up).
/// Checked: every answer is a root of the law's own residual φ(G) = ln(G E[Qp]/E[Q²]) at the
/// plain settled speed to the fixed point's tolerance (what both paths promise); the two paths'
/// G, powers and speeds agree to what two roots within that tolerance can differ by (|Δ ln G| ≤
/// 2 tol/φ′, φ′ = d φ/d ln G ≥ 0.3 here, with room: 1e-8); the result does not depend on what
/// the table held before (forward and reverse order with fresh tables: bit for bit); and the
/// joint Newton takes fewer residual passes than the generic iteration (it is the fast path).
#[test]
fn the_spectral_joint_newton_is_the_fixed_points_root_whatever_the_table_held() {
    use owc_core::pto::SpeedTable;
    use owc_core::sea_state::{self, ResponseBasis};
    use owc_core::spectrum::{Shape, Spectrum};
    let shipped = shipped();
    for initial_speed in [None, Some(2.0), Some(6.0)] {
        let mut case = shipped.clone();
        if let Some(speed) = initial_speed {
            case.device.power_take_off = with_rotor(case.device.power_take_off, speed, None);
        }
        let (lo, hi) = case.hydrodynamics.frequency_range();
        let quadrature = sea_state::quadrature(lo, hi, 120);
        let bases: Vec<Vec<ResponseBasis>> = Model::ALL
            .iter()
            .map(|&model| {
                quadrature
                    .iter()
                    .map(|&(omega, _)| {
                        ResponseBasis::new(&sweep::system(&case, model, omega).expect("assembles")).expect("basis")
                    })
                    .collect()
            })
            .collect();
        let states: Vec<Vec<f64>> = (0..6)
            .flat_map(|i| (0..6).map(move |j| (0.5 + 0.95 * i as f64, 6.0 + 1.52 * j as f64)))
            .map(|(hm0, te)| {
                let spectrum = Spectrum::from_energy_period(Shape::Jonswap { peak_enhancement: 3.3 }, hm0, te);
                sea_state::spectral_weights(&spectrum, &quadrature)
            })
            .collect();
        let pto = case.device.power_take_off;
        let rho = case.environment.air_density_kg_m3;
        let area = case.device.chamber.free_surface_area_m2;
        let tolerance = case.frequency_domain.describing_function_tolerance;
        let maximum = case.frequency_domain.maximum_describing_function_iterations;
        let law = pto.law(rho);
        let solve_all = |order: &mut dyn Iterator<Item = usize>| {
            let mut table = SpeedTable::default();
            let mut out = vec![Vec::new(); states.len()];
            for s in order {
                for b in &bases {
                    let r =
                        sea_state::solve_cached(b, &states[s], &pto, rho, area, tolerance, maximum, Some(&mut table))
                            .expect("solves");
                    out[s].push(r);
                }
            }
            out
        };
        let forward = solve_all(&mut (0..states.len()));
        let reverse = solve_all(&mut (0..states.len()).rev());
        assert_eq!(
            forward, reverse,
            "Ω0 {initial_speed:?}: the table's history changed a result"
        );
        let (mut joint_iterations, mut generic_iterations) = (0, 0);
        let (mut slowest, mut fastest) = (f64::INFINITY, 0.0f64);
        for (s, weights) in states.iter().enumerate() {
            for (m, b) in bases.iter().enumerate() {
                let fast = &forward[s][m];
                let plain = sea_state::solve(b, weights, &pto, rho, area, tolerance, maximum).expect("solves");
                joint_iterations += fast.iterations;
                generic_iterations += plain.iterations;
                let residual = law.gaussian_residual(fast.conductance_m3_s_pa, fast.flux_std_m3_s);
                // (σ_Q of the statistics is the fixed point's to a few ulps.)
                assert!(
                    residual.abs() <= tolerance * (1.0 + 1e-3),
                    "Ω0 {initial_speed:?} state {s} model {m}: residual {residual:e}"
                );
                let (fast_chain, plain_chain) = (fast.power_chain.expect("chain"), plain.power_chain.expect("chain"));
                slowest = slowest.min(fast_chain.rotor_speed_rad_s);
                fastest = fastest.max(fast_chain.rotor_speed_rad_s);
                for (name, x, y) in [
                    ("G", fast.conductance_m3_s_pa, plain.conductance_m3_s_pa),
                    ("P̄", fast.mean_power_w, plain.mean_power_w),
                    ("shaft", fast_chain.shaft_power_w, plain_chain.shaft_power_w),
                    (
                        "electrical",
                        fast_chain.electrical_power_w,
                        plain_chain.electrical_power_w,
                    ),
                    ("speed", fast_chain.rotor_speed_rad_s, plain_chain.rotor_speed_rad_s),
                ] {
                    assert!(
                        x == y || relative(x, y).abs() <= 1e-8,
                        "Ω0 {initial_speed:?} state {s} model {m}: {name} {x} vs {y}"
                    );
                }
            }
        }
        // The three starts do what they are for: the rotor turning in every sea state (2.7–110
        // rad/s from 85), a stalled rotor at the floor 1e-6 Ω0, a walk
        // up from 6 rad/s.
        match initial_speed {
            Some(2.0) => assert!(slowest <= 2e-6 * (1.0 + 1e-9), "Ω0 2: slowest {slowest}"),
            Some(_) => assert!(fastest > 6.0, "Ω0 6: fastest {fastest}"),
            None => assert!(slowest > 1.0, "Ω0 85: {slowest}–{fastest}"),
        }
        assert!(
            2 * joint_iterations <= generic_iterations,
            "Ω0 {initial_speed:?}: {joint_iterations} joint vs {generic_iterations} generic residuals"
        );
    }
}
