//! The generator's efficiency curve η_gen(P_in/P_rated) (crates/owc-core/src/pto/generator.rs;
//! docs/PTO.md "Generator efficiency"). Checked: a constant curve is the constant efficiency bit
//! for bit in every table a run writes (frequency domain, sea states, time domain, with and
//! without the rotor); the chain's energy balance over a time-domain run with a curve; bad
//! curves exit 2 naming the file and the line.

use crate::common;

use common::{owc, workspace};
use owc_core::time_domain::{self, InitialState, TimeDomainInputs, TimeDomainOptions, TimeStep};
use owc_core::{plan, sweep, Case, Model, PowerTakeOff};

const SHIPPED: &str = "cases/bbdb_prototype_wells.toml";

/// The shipped wave-to-wire case, cut short: three periods, a 2 × 2 power matrix (no scatter), a
/// short regular time domain; `generator` replaces its `generator_efficiency` line and `control`
/// its control law.
fn case_text(generator: &str, power_law: bool) -> String {
    let text = std::fs::read_to_string(workspace().join(SHIPPED)).expect("case text");
    let mut text = text
        .replace(
            "generator_efficiency = 0.95       # constant η_gen (an assumed round number)",
            generator,
        )
        .replace(
            "periods_s = [5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0, 16.0]",
            "periods_s = [7.0, 10.0, 13.0]",
        )
        .replace("hm0_m = [0.5, 1.5, 2.5, 3.5, 4.5, 5.5]", "hm0_m = [1.5, 4.5]")
        .replace(
            "te_s = [6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0]",
            "te_s = [7.0, 11.0]",
        )
        // The scatter's bins are the whole matrix's.
        .replace("[scatter]\nfile = \"bbdb_prototype_scatter.csv\"", "");
    if !power_law {
        for line in [
            "control = \"power_law\"",
            "rotor_inertia_kg_m2",
            "control_coefficient_n_m_s_b",
            "control_exponent",
            "maximum_rotor_speed_rad_s",
        ] {
            text = text
                .lines()
                .filter(|l| !l.starts_with(line))
                .collect::<Vec<_>>()
                .join("\n");
        }
    }
    text.replace(
        "models = [\"sdof\", \"mdof\"]",
        "models = [\"sdof\", \"mdof\"]\n\n[time_domain]\nperiods = 20\naveraging_periods = 4\nsteps_per_period = 100",
    )
}

fn case(text: &str) -> Case {
    Case::from_toml_str(text, &workspace().join(SHIPPED)).expect("loads")
}

fn tables(case: &Case) -> Vec<plan::Table> {
    // The regular time domain beside the frequency domain and the sea states (with
    // `solve.time_domain` the case would also run its sea states in the time domain).
    let analyses = [
        plan::Analysis::FrequencyDomain,
        plan::Analysis::SeaStates,
        plan::Analysis::RegularTimeDomain,
    ];
    let results = plan::run_analyses(case, &analyses, &|| {}).expect("runs");
    plan::tables(case, &results)
}

fn write(folder: &std::path::Path, name: &str, text: &str) -> String {
    let path = folder.join(name);
    std::fs::write(&path, text).expect("written");
    path.display().to_string()
}

#[test]
fn a_constant_curve_is_the_constant_efficiency_bit_for_bit() {
    // η(x) = 0.95 at every load: P_e = min(0.95 P_in, P_rated) by the same product, and the
    // rated input P_rated/η(x*) the same quotient, so every cell of every table is the same.
    let folder = tempfile::tempdir().expect("temp");
    let curve = write(
        folder.path(),
        "flat.csv",
        "# a flat curve\nload_fraction,efficiency\n0.0,0.95\n0.3,0.95\n1.2,0.95\n",
    );
    for power_law in [false, true] {
        let constant = tables(&case(&case_text("generator_efficiency = 0.95", power_law)));
        let curved = tables(&case(&case_text(
            &format!("generator_efficiency_file = {curve:?}"),
            power_law,
        )));
        assert!(constant.iter().any(|t| t.kind == "power_matrix"));
        assert!(constant.iter().any(|t| t.kind == "time_domain"));
        assert_eq!(constant.len(), curved.len());
        for (a, b) in constant.iter().zip(&curved) {
            assert_eq!(a, b, "power_law {power_law}: {}", a.file);
        }
    }
}

/// η_gen at x by linear interpolation of the points, constant beyond them (the test's own).
fn interpolate(points: &[(f64, f64)], x: f64) -> f64 {
    if x <= points[0].0 {
        return points[0].1;
    }
    for w in points.windows(2) {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        if x <= x1 {
            return y0 + (y1 - y0) * (x - x0) / (x1 - x0);
        }
    }
    points[points.len() - 1].1
}

/// The shipped curve's (Φ, η) points.
fn turbine_efficiency_points() -> Vec<(f64, f64)> {
    let text = std::fs::read_to_string(workspace().join("cases/wells_wecsim_owc_curve.csv")).expect("curve");
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|f| f.trim().parse().expect("number")).collect();
            (v[0], v[2])
        })
        .collect()
}

/// A part-load generator curve, η 0.70 at 5 % load to 0.95 at 80 % and 0.94 at 120 % (an
/// illustration, not a published generator's): its points and the CSV written in `folder`.
fn part_load_curve(folder: &std::path::Path) -> ([(f64, f64); 5], String) {
    let points = [(0.05, 0.70), (0.25, 0.88), (0.5, 0.93), (0.8, 0.95), (1.2, 0.94)];
    let mut text = String::from("load_fraction,efficiency\n");
    for (x, e) in points {
        text.push_str(&format!("{x},{e}\n"));
    }
    (points, write(folder, "part_load.csv", &text))
}

/// The energy balance's runs: (the rotor's control, or constant speed; the wave amplitude, m).
/// On the rotor the load stays near its mean (0.16 here); at constant speed it swings over the
/// wave period from 0 through the rating.
const RUNS: [(bool, f64); 2] = [(true, 0.6), (false, 1.5)];

#[test]
fn the_chain_conserves_energy_with_a_load_dependent_efficiency() {
    // A part-load curve (η 0.70 at 5 % load to 0.95 at 80 %, 0.94 at 120 %), MDOF, T = 8 s, on
    // the shipped rotor and at constant speed ([`RUNS`]; at constant speed the rating binds at
    // the crests). At every step, independently of
    // the engine: the pneumatic power p Q is the shaft power plus the turbine's losses
    // (1 − η_t(Φ)) p Q_t plus the valve's p Q_v (η_t of the curve file, Φ = |Q_t|/(Ω D³));
    // the electrical power is min(η_gen(P_in/P_rated) P_in, P_rated). Over the window the
    // shaft power is electrical + generator losses + brake + the rotor's kinetic energy change,
    // to the trapezoidal rule's O(Δt²) (as tests/rotor.rs), the means by the trapezoidal rule.
    let folder = tempfile::tempdir().expect("temp");
    let (points, curve) = part_load_curve(folder.path());
    for (power_law, amplitude) in RUNS {
        let case = case(&case_text(&format!("generator_efficiency_file = {curve:?}"), power_law));
        let (rated, diameter): (f64, f64) = (500_000.0, 3.0);
        let turbine = turbine_efficiency_points();
        let period = 8.0;
        let system = sweep::system(&case, Model::Mdof, 2.0 * std::f64::consts::PI / period).expect("system");
        let inputs = TimeDomainInputs {
            wave_amplitude_m: amplitude,
            ..sweep::time_domain_inputs(&case)
        };
        let options = TimeDomainOptions {
            time_step: TimeStep::StepsPerPeriod(200),
            periods: 40,
            averaging_periods: 10,
            ..Default::default()
        };
        let run = time_domain::simulate(&system, &inputs, &options, &InitialState::default(), true).expect("td");
        let samples = run.samples.expect("recorded");
        let window = &samples[samples.len() - 1 - 10 * 200..];
        let (mut capped, mut part_load, mut lightest, mut heaviest) = (0, 0, f64::INFINITY, 0.0_f64);
        for s in window {
            let c = s.chain.expect("a turbine");
            let flux_turbine = s.volume_flux_m3_s - c.valve_flux_m3_s;
            let phi = flux_turbine.abs() / (c.rotor_speed_rad_s * diameter.powi(3));
            let losses = (1.0 - interpolate(&turbine, phi)) * s.pressure_pa * flux_turbine;
            let valve = s.pressure_pa * c.valve_flux_m3_s;
            let scale = s.pneumatic_power_w.abs().max(1.0);
            assert!(
                (s.pneumatic_power_w - c.shaft_power_w - losses - valve).abs() <= 1e-6 * scale,
                "t {}: p Q {} vs P_t {} + losses {losses} + valve {valve}",
                s.time_s,
                s.pneumatic_power_w,
                c.shaft_power_w
            );
            let input = c.generator_input_w;
            let efficiency = interpolate(&points, input / rated);
            let expected = (efficiency * input).min(rated);
            assert!(
                (c.electrical_power_w - expected).abs() <= 1e-9 * rated,
                "t {}: P_e {} vs {expected}",
                s.time_s,
                c.electrical_power_w
            );
            if efficiency * input >= (1.0 - 1e-9) * rated {
                capped += 1;
            } else if input < 0.5 * rated {
                part_load += 1;
            }
            lightest = lightest.min(input / rated);
            heaviest = heaviest.max(input / rated);
        }
        eprintln!(
            "power_law {power_law}, a {amplitude} m: load {lightest:.3}–{heaviest:.3}, {capped} steps at the rating, {part_load} below half load"
        );
        assert!(part_load > 0);
        assert!(power_law || capped > 0);
        // Means over the window by the trapezoidal rule.
        let trapezoid = |f: &dyn Fn(&owc_core::time_domain::Sample) -> f64| {
            let n = window.len() - 1;
            (0..n).map(|k| 0.5 * (f(&window[k]) + f(&window[k + 1]))).sum::<f64>() / n as f64
        };
        let chain = |s: &owc_core::time_domain::Sample| s.chain.expect("a turbine");
        let shaft = trapezoid(&|s| chain(s).shaft_power_w);
        let electrical = trapezoid(&|s| chain(s).electrical_power_w);
        let generator_losses = trapezoid(&|s| {
            let input = chain(s).generator_input_w;
            let efficiency = interpolate(&points, input / rated);
            input * (1.0 - efficiency) + (efficiency * input - rated).max(0.0)
        });
        let brake = trapezoid(&|s| chain(s).brake_power_w);
        let (first, last) = (chain(&window[0]), chain(&window[window.len() - 1]));
        let duration = window[window.len() - 1].time_s - window[0].time_s;
        let kinetic = (last.rotor_kinetic_energy_j - first.rotor_kinetic_energy_j) / duration;
        let residual = (shaft - electrical - generator_losses - brake - kinetic) / shaft;
        eprintln!(
            "P̄_t {shaft:.1} W = P̄_e {electrical:.1} + losses {generator_losses:.1} + brake {brake:.1} + ΔE/T {kinetic:.3}: residual {residual:.2e}; η̄_gen {:.4}",
            electrical / (electrical + generator_losses)
        );
        assert!(residual.abs() < 1e-4, "{residual}");
        let pneumatic = trapezoid(&|s| s.pneumatic_power_w);
        assert!(electrical < shaft && shaft < pneumatic);
    }
}

#[test]
fn bad_efficiency_curves_exit_2_naming_the_file_and_the_line() {
    let folder = tempfile::tempdir().expect("temp");
    let text = std::fs::read_to_string(workspace().join(SHIPPED)).expect("case");
    let mut document: toml::Table = text.parse().expect("parses");
    for (section, key) in [("hydrodynamics", "table"), ("scatter", "file"), ("pto", "curve_file")] {
        // Absolute paths: the case is written to a temporary folder.
        let name = document[section][key].as_str().expect("a name").to_string();
        document[section][key] = toml::Value::String(workspace().join("cases").join(name).display().to_string());
    }
    document["pto"]
        .as_table_mut()
        .expect("a table")
        .remove("generator_efficiency");
    let header = "load_fraction,efficiency\n";
    for (what, curve, rule) in [
        ("one point", format!("# one\n{header}0.5,0.9\n"), "line 3"),
        ("efficiency above 1", format!("{header}0.0,0.9\n0.5,1.01\n"), "line 3"),
        ("zero efficiency", format!("{header}0.0,0.0\n0.5,0.9\n"), "line 2"),
        (
            "load not increasing",
            format!("{header}0.0,0.8\n0.5,0.9\n0.5,0.92\n"),
            "line 4",
        ),
        ("negative load", format!("{header}-0.1,0.8\n0.5,0.9\n"), "line 2"),
        (
            "output falling",
            format!("{header}0.0,0.9\n0.5,0.9\n0.6,0.1\n"),
            "line 4",
        ),
        ("not a number", format!("{header}0.0,0.9\n0.5,high\n"), "line 3"),
        ("bad header", "load,eta\n0.0,0.9\n0.5,0.9\n".to_string(), "line 1"),
    ] {
        let curve_path = write(folder.path(), "curve.csv", &curve);
        let mut bad = document.clone();
        bad["pto"]
            .as_table_mut()
            .expect("a table")
            .insert("generator_efficiency_file".into(), toml::Value::String(curve_path));
        let path = folder.path().join("bad.toml");
        std::fs::write(&path, toml::to_string(&bad).expect("writes")).expect("written");
        let outcome = owc(&["check", path.to_str().expect("utf-8")]);
        assert_eq!(outcome.code, 2, "{what}: {}", outcome.stderr);
        assert!(outcome.stderr.contains("curve.csv"), "{what}: {}", outcome.stderr);
        assert!(outcome.stderr.contains(rule), "{what}: {}", outcome.stderr);
    }
    // The case's own rules: not with the constant efficiency; the curve needs the rating.
    let good = write(folder.path(), "good.csv", &format!("{header}0.0,0.9\n1.0,0.95\n"));
    for (what, edit, field) in [
        (
            "both",
            Some(("generator_efficiency", toml::Value::Float(0.9))),
            "pto.generator_efficiency",
        ),
        ("no rating", None, "pto.rated_power_w"),
    ] {
        let mut bad = document.clone();
        let pto = bad["pto"].as_table_mut().expect("a table");
        pto.insert("generator_efficiency_file".into(), toml::Value::String(good.clone()));
        match edit {
            Some((key, value)) => {
                pto.insert(key.into(), value);
            }
            None => {
                pto.remove("rated_power_w");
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

#[test]
fn irregular_rows_carry_the_chain_of_their_series() {
    // cases/bbdb_prototype_irregular.toml, its [sea_state] alone, two seeds of 400 s, with the
    // shipped wave-to-wire turbine and rotor: each seed row's chain is its record's (the series
    // after the transient: mean electrical power, mean and extremes of the speed), the mean row
    // the seeds' (means averaged, extremes over both), beside the spectral solve's numbers.
    let text = std::fs::read_to_string(workspace().join("cases/bbdb_prototype_irregular.toml")).expect("case");
    let text = text
        .replace(
            "[power_matrix]\nhm0_m = [1.5, 3.5]\nte_s = [7.0, 11.0]\nspectrum = \"jonswap\"\n",
            "",
        )
        .replace("seeds = [1, 2, 3]", "seeds = [1, 2]")
        .replace("duration_s = 1300.0", "duration_s = 400.0");
    let mut case = Case::from_toml_str(&text, &workspace().join("cases/bbdb_prototype_irregular.toml")).expect("loads");
    case.device.power_take_off = Case::from_file(&workspace().join(SHIPPED))
        .expect("loads")
        .device
        .power_take_off;
    let results = plan::run_analyses(
        &case,
        &[plan::Analysis::SeaStates, plan::Analysis::IrregularTimeDomain],
        &|| {},
    )
    .expect("runs");
    let irregular = results.irregular_time_domain.expect("irregular");
    for model in [Model::Sdof, Model::Mdof] {
        let seeds: Vec<_> = irregular
            .rows
            .iter()
            .filter(|r| r.model == model && r.row == "seed")
            .collect();
        assert_eq!(seeds.len(), 2);
        for row in &seeds {
            let chain = row.chain.expect("a turbine");
            let series = irregular
                .series
                .iter()
                .find(|s| s.model == model && Some(s.seed) == row.seed)
                .expect("series");
            let record: Vec<_> = series.samples.iter().filter(|s| s.time_s > row.transient_s).collect();
            let n = record.len() as f64;
            let electrical = record
                .iter()
                .map(|s| s.chain.expect("chain").electrical_power_w)
                .sum::<f64>()
                / n;
            let speed = record
                .iter()
                .map(|s| s.chain.expect("chain").rotor_speed_rad_s)
                .sum::<f64>()
                / n;
            let lowest = record
                .iter()
                .map(|s| s.chain.expect("chain").rotor_speed_rad_s)
                .fold(f64::INFINITY, f64::min);
            // One sample's weight of difference at most: where the record starts.
            let sample = 1.0 / n;
            assert!(
                (chain.electrical_power_w - electrical).abs() <= 2.0 * sample * electrical.abs().max(1.0) + 1e-9,
                "{model:?}: {} vs {electrical}",
                chain.electrical_power_w
            );
            assert!(
                (chain.rotor_speed_mean_rad_s - speed).abs() <= 2.0 * sample * speed,
                "{model:?}: {} vs {speed}",
                chain.rotor_speed_mean_rad_s
            );
            assert!(
                chain.rotor_speed_min_rad_s >= lowest - 1e-9
                    && chain.rotor_speed_min_rad_s <= chain.rotor_speed_mean_rad_s
            );
            assert!(row.spectral.response.power_chain.is_some());
        }
        let mean = irregular
            .rows
            .iter()
            .find(|r| r.model == model && r.row == "mean")
            .expect("mean row");
        let chain = mean.chain.expect("a turbine");
        let (a, b) = (seeds[0].chain.expect("chain"), seeds[1].chain.expect("chain"));
        assert!(
            (chain.electrical_power_w - 0.5 * (a.electrical_power_w + b.electrical_power_w)).abs()
                <= 1e-9 * chain.electrical_power_w.abs().max(1.0)
        );
        assert_eq!(
            chain.rotor_speed_max_rad_s,
            a.rotor_speed_max_rad_s.max(b.rotor_speed_max_rad_s)
        );
        assert!(chain.rotor_speed_std_rad_s >= a.rotor_speed_std_rad_s.min(b.rotor_speed_std_rad_s));
        eprintln!(
            "{model:?}: P̄_e {:.0} W (spectral {:.0}), Ω̄ {:.2} rad/s (spectral {:.2}), σ_Ω {:.2}",
            chain.electrical_power_w,
            mean.spectral.response.power_chain.expect("chain").electrical_power_w,
            chain.rotor_speed_mean_rad_s,
            mean.spectral.response.power_chain.expect("chain").rotor_speed_rad_s,
            chain.rotor_speed_std_rad_s
        );
    }
}

#[test]
fn the_generator_curve_at_the_mean_load_holds_against_irregular_runs() {
    // docs/PTO.md "Generator efficiency": on a rotor the spectral solve takes the generator's
    // efficiency at the mean load, P̄_e = min(η(x̄) x̄, 1) P_rated with x̄ = T_c(Ω*) Ω*/P_rated,
    // where the time domain averages η(x(t)) x(t) over the load's fluctuation. Measured on
    // cases/bbdb_prototype_irregular.toml (JONSWAP Hm0 2.5 m, Te 9 s, three seeds of 1200 s)
    // with the shipped wave-to-wire turbine and rotor and the part-load curve of the energy
    // balance above, the rotor started at the spectral speed:
    // - the spectral chain is that formula at its own speed (the engine's P̄_e against the
    //   test's η(x̄) x̄, to rounding);
    // - the approximation's own error on the time domain's trajectory, the Jensen gap
    //   f(x̄) − E[f(x)] of f(x) = x η(x), is within its bound: f is quadratic on each interval
    //   of the curve (f'' = 2 s_k, s_k the interval's slope) with kinks where the slope changes
    //   (f' jumps by x_k Δs_k), so |E f − f(x̄)| ≤ max s_k Var(x) + Σ x_k |Δs_k| σ_x over the
    //   intervals and kinks the load visits;
    // - the spectral P̄_e's error against the time domain moves by no more than that gap plus
    //   the curve's slope times the spectral mean load's own error from the one with the
    //   constant efficiency (the same runs with η = 0.95).
    let folder = tempfile::tempdir().expect("temp");
    let (points, curve) = part_load_curve(folder.path());
    let rated = 500_000.0;
    let (coefficient, exponent) = (0.2, 2.0); // the shipped control, T_c = a Ω^b (N m)
    let irregular_case = |generator: &str| {
        let wells = case(&case_text(generator, true));
        let mut irregular = Case::from_file(&workspace().join("cases/bbdb_prototype_irregular.toml")).expect("loads");
        irregular.device.power_take_off = wells.device.power_take_off;
        irregular
    };
    // (model) → (spectral − TD)/TD of P̄_e with the constant efficiency
    let mut constant_errors = Vec::new();
    for (generator, with_curve) in [
        ("generator_efficiency = 0.95".to_string(), false),
        (format!("generator_efficiency_file = {curve:?}"), true),
    ] {
        let case = irregular_case(&generator);
        let spectral = sweep::sea_states(&case).expect("spectral");
        for (k, model) in [Model::Sdof, Model::Mdof].into_iter().enumerate() {
            let row = spectral.sea_states.iter().find(|r| r.model == model).expect("row");
            let chain = row.response.power_chain.expect("a turbine");
            let mean_load = coefficient * chain.rotor_speed_rad_s.powf(exponent + 1.0) / rated;
            let efficiency = if with_curve {
                interpolate(&points, mean_load)
            } else {
                0.95
            };
            let formula = (efficiency * mean_load).min(1.0) * rated;
            assert!(
                (chain.electrical_power_w - formula).abs() <= 1e-9 * formula,
                "{model:?}: spectral P̄_e {} vs η(x̄) x̄ P_rated {formula}",
                chain.electrical_power_w
            );
            let mut started = case.clone();
            if let PowerTakeOff::Turbine { rotor_speed_rad_s, .. } = &mut started.device.power_take_off {
                *rotor_speed_rad_s = chain.rotor_speed_rad_s;
            }
            let results = sweep::irregular::irregular(&started, &|| {}).expect("irregular");
            let loads: Vec<(f64, f64)> = results
                .series
                .iter()
                .filter(|s| s.model == model && s.sea_state_index == 0)
                .flat_map(|s| s.samples.iter().filter(|s| s.time_s > 100.0))
                .map(|s| {
                    let c = s.chain.expect("a turbine");
                    (c.generator_input_w / rated, c.electrical_power_w / rated)
                })
                .collect();
            let n = loads.len() as f64;
            let mean_x = loads.iter().map(|l| l.0).sum::<f64>() / n;
            let variance = loads.iter().map(|l| (l.0 - mean_x).powi(2)).sum::<f64>() / n;
            let mean_f = loads.iter().map(|l| l.1).sum::<f64>() / n;
            let td_electrical = mean_f * rated;
            let error = (chain.electrical_power_w - td_electrical) / td_electrical;
            if !with_curve {
                constant_errors.push(error);
                eprintln!(
                    "{model:?}, η 0.95: spectral P̄_e {:.1} W, TD {td_electrical:.1} W: {error:+.4}",
                    chain.electrical_power_w
                );
                continue;
            }
            let (lowest, highest) = loads
                .iter()
                .fold((f64::INFINITY, 0.0_f64), |(lo, hi), l| (lo.min(l.0), hi.max(l.0)));
            assert!(
                highest * interpolate(&points, highest) < 1.0,
                "the rating binds: {highest}"
            );
            // The slopes of the intervals the load visits (constant beyond the points), the kinks inside.
            let mut knots = vec![(f64::NEG_INFINITY, 0.0)];
            for w in points.windows(2) {
                knots.push((w[0].0, (w[1].1 - w[0].1) / (w[1].0 - w[0].0)));
            }
            knots.push((points[points.len() - 1].0, 0.0));
            let mut slope_max = 0.0_f64;
            let mut kinks = 0.0;
            for (j, &(start, slope)) in knots.iter().enumerate() {
                let end = knots.get(j + 1).map_or(f64::INFINITY, |k| k.0);
                if end > lowest && start < highest {
                    slope_max = slope_max.max(slope.abs());
                }
                if j > 0 && start > lowest && start < highest {
                    kinks += start * (slope - knots[j - 1].1).abs();
                }
            }
            let f_at_mean = mean_x * interpolate(&points, mean_x);
            let gap = f_at_mean - mean_f;
            let bound = slope_max * variance + kinks * variance.sqrt();
            let load_error = (mean_load - mean_x) / mean_x;
            eprintln!(
                "{model:?}, curve: load {lowest:.4}–{highest:.4}, x̄ {mean_x:.4} (σ {:.4}); spectral x̄ {mean_load:.4} ({load_error:+.4}); \
                 Jensen gap (f(x̄) − E f)/E f {:+.2e} (bound {:.2e}); spectral P̄_e {:.1} W, TD {td_electrical:.1} W: {error:+.4} \
                 (with η 0.95: {:+.4})",
                variance.sqrt(),
                gap / mean_f,
                bound / mean_f,
                chain.electrical_power_w,
                constant_errors[k]
            );
            assert!(gap.abs() <= bound * (1.0 + 1e-9) + 1e-12, "gap {gap} bound {bound}");
            // What the curve adds to the spectral error. The control's torque does not depend on
            // the efficiency (the rating does not bind), so both runs have the same speed and load:
            // (1 + error)/(1 + constant error) = η(x̄_s)/η(x̄) · f(x̄)/E f, the curve's slope times
            // the spectral load's own error (η(x̄_s)/η(x̄) − 1 ≈ s (x̄_s − x̄)/η) and the gap.
            let slope_effect = interpolate(&points, mean_load) / interpolate(&points, mean_x) - 1.0;
            let added = (1.0 + error) / (1.0 + constant_errors[k]) - 1.0;
            assert!(
                (added - slope_effect).abs() <= bound / mean_f * (1.0 + slope_effect.abs()) + 1e-9,
                "the curve adds {added:+.4} to the spectral error; its slope effect {slope_effect:+.4}, gap bound {:.2e}",
                bound / mean_f
            );
        }
    }
}
