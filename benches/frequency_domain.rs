//! Frequency-domain speed (figures: docs/PERFORMANCE.md, "Frequency domain: regular waves and
//! sea states"):
//! - one MDOF point through the general path (`frequency::solve`, an (n+1) LU per
//!   describing-function evaluation) and through the sweep's fast path (stack assembly, one
//!   Schur basis, scalar fixed point);
//! - whole regular-wave sweeps (coefficient interpolation, assembly, solve, row) of the default
//!   case and of the default case on 1000 frequencies × SDOF and MDOF, both paths, in
//!   (model, ω) points per second;
//! - a 20 × 20 JONSWAP power matrix on 200 quadrature frequencies with the orifice, both models:
//!   200 `ResponseBasis` per model built once, then 400 `sea_state::solve`;
//! - the same with the Wells turbine of cases/bbdb_prototype_wells.toml (its curve, relief valve
//!   and generator: the Gaussian linearization and the shaft and electrical powers of each sea
//!   state) at full scale.
//!
//! Everything runs on one thread. The machine is shared with other builds, so the sweeps and the
//! power matrix are also timed in the thread's own CPU time (`…_cpu_time`, from
//! /proc/thread-self/schedstat): what one core needs, whatever else is running.

use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode, Throughput};
use owc_core::assembly::ModelTemplate;
use owc_core::frequency::{self, SchurBasis};
use owc_core::pto::SpeedTable;
use owc_core::sea_state::{self, ResponseBasis};
use owc_core::spectrum::{Shape, Spectrum};
use owc_core::{sweep, Case, CoupledSystem, Model, PowerTakeOff};

fn default_case() -> Case {
    let path = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/..")).join("cases/lab_buoy.toml");
    Case::from_file(&path).expect("default case loads")
}

/// The default case on `n` frequencies spread over its table's band (no time series).
fn dense_case(n: usize) -> Case {
    let mut case = default_case();
    let (lo, hi) = case.hydrodynamics.frequency_range();
    case.omega_rad_s = (0..n).map(|k| lo + (hi - lo) * k as f64 / (n - 1) as f64).collect();
    case.time_series_omega_rad_s.clear();
    case
}

/// Number of sea-state bins per side of the power matrix, and of quadrature frequencies.
const MATRIX_SIDE: usize = 20;
const QUADRATURE_FREQUENCIES: usize = 200;

/// The power-matrix setup: per model, the 200 bases on the table's band; the 400 JONSWAP
/// spectra (γ = 3.3) of Hm0 = 0.02–0.16 m × Te = 0.9–2.2 s (the laboratory scale of the
/// default case); the quadrature (ω_k, Δω_k).
struct PowerMatrixSetup {
    case: Case,
    bases: Vec<Vec<ResponseBasis>>,
    spectra: Vec<Spectrum>,
    quadrature: Vec<(f64, f64)>,
}

fn power_matrix_setup() -> PowerMatrixSetup {
    power_matrix_setup_of(default_case(), (0.02, 0.16), (0.9, 2.2))
}

/// cases/bbdb_prototype_wells.toml (full scale, a Wells turbine of a published curve with a
/// relief valve and a generator) over Hm0 = 0.5–5.25 m × Te = 6–13.6 s; at its constant initial
/// speed (`rotor: None`) or with the case's speed control (the speed settled per sea state).
fn turbine_power_matrix_setup(constant_speed: bool) -> PowerMatrixSetup {
    let path = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/..")).join("cases/bbdb_prototype_wells.toml");
    let mut case = Case::from_file(&path).expect("the Wells case loads");
    if let (true, PowerTakeOff::Turbine { rotor, .. }) = (constant_speed, &mut case.device.power_take_off) {
        *rotor = None;
    }
    assert!(
        matches!(case.device.power_take_off, PowerTakeOff::Turbine { .. }),
        "a turbine"
    );
    power_matrix_setup_of(case, (0.5, 5.25), (6.0, 13.6))
}

/// The setup of a case's 20 × 20 matrix of JONSWAP spectra over the (Hm0, Te) ranges (m, s).
fn power_matrix_setup_of(case: Case, hm0_m: (f64, f64), te_s: (f64, f64)) -> PowerMatrixSetup {
    let (lo, hi) = case.hydrodynamics.frequency_range();
    let quadrature = sea_state::quadrature(lo, hi, QUADRATURE_FREQUENCIES);
    let bases = Model::ALL
        .iter()
        .map(|&model| {
            quadrature
                .iter()
                .map(|&(omega, _)| ResponseBasis::new(&sweep::system(&case, model, omega).expect("assembles")))
                .collect::<owc_core::Result<Vec<_>>>()
                .expect("Z invertible")
        })
        .collect();
    let side = |lo: f64, hi: f64, i: usize| lo + (hi - lo) * i as f64 / (MATRIX_SIDE - 1) as f64;
    let spectra = (0..MATRIX_SIDE)
        .flat_map(|i| (0..MATRIX_SIDE).map(move |j| (side(hm0_m.0, hm0_m.1, i), side(te_s.0, te_s.1, j))))
        .map(|(hm0, te)| Spectrum::from_energy_period(Shape::Jonswap { peak_enhancement: 3.3 }, hm0, te))
        .collect();
    PowerMatrixSetup {
        case,
        bases,
        spectra,
        quadrature,
    }
}

/// The 400 sea states × both models: the weights (the integrals of S against the nodes' hats,
/// `sea_state::spectral_weights`, once per sea state as the sweep does), then
/// `sea_state::solve_cached` with one table for the matrix (as the sweep keeps one per thread);
/// returns the sum of the mean powers (so that nothing is optimized away).
fn power_matrix(setup: &PowerMatrixSetup) -> f64 {
    let case = &setup.case;
    let mut total = 0.0;
    // One table for the matrix, as `sweep::sea_states` keeps one per thread.
    let mut table = SpeedTable::default();
    for spectrum in &setup.spectra {
        let weights = sea_state::spectral_weights(spectrum, &setup.quadrature);
        for bases in &setup.bases {
            let response = sea_state::solve_cached(
                bases,
                &weights,
                &case.device.power_take_off,
                case.environment.air_density_kg_m3,
                case.device.chamber.free_surface_area_m2,
                case.frequency_domain.describing_function_tolerance,
                case.frequency_domain.maximum_describing_function_iterations,
                Some(&mut table),
            )
            .expect("converges");
            total += response.mean_power_w;
        }
    }
    total
}

/// CPU time the calling thread has run (Linux: /proc/thread-self/schedstat, in ns; the kernel
/// updates it at least every scheduler tick, so one reading lags by less than a tick and the
/// difference of two readings has no bias). `None` where the file is missing.
fn thread_cpu_time() -> Option<Duration> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let nanoseconds: u64 = text.split_whitespace().next()?.parse().ok()?;
    Some(Duration::from_nanos(nanoseconds))
}

/// `iters` calls of `f`, timed in the thread's CPU time (for `Bencher::iter_custom`).
fn cpu_timed<O>(iters: u64, mut f: impl FnMut() -> O) -> Duration {
    let start = thread_cpu_time().expect("schedstat readable");
    for _ in 0..iters {
        black_box(f());
    }
    thread_cpu_time().expect("schedstat readable") - start
}

fn benchmarks(c: &mut Criterion) {
    let cpu_clock = thread_cpu_time().is_some();
    if !cpu_clock {
        eprintln!("/proc/thread-self/schedstat unreadable: the CPU-time benchmarks are skipped");
    }
    let case = default_case();
    let env = case.environment;
    let omega = 4.8;
    let coefficients = case.hydrodynamics.coefficients_at(omega).expect("inside the table");
    let system = CoupledSystem::assemble(&case.device, &coefficients, Model::Mdof, env.atmospheric_pressure_pa)
        .expect("MDOF DOFs present");
    let linear = PowerTakeOff::LinearTurbine {
        conductance_m3_s_pa: 2e-4,
    };
    let template = ModelTemplate::<4>::new(
        &case.device,
        &case.hydrodynamics,
        Model::Mdof,
        env.atmospheric_pressure_pa,
    )
    .expect("MDOF DOFs present");

    c.bench_function("mdof_linear_solve", |b| {
        b.iter(|| {
            frequency::solve(
                black_box(&system),
                0.05,
                &linear,
                env.air_density_kg_m3,
                &case.frequency_domain,
            )
        })
    });
    c.bench_function("mdof_orifice_describing_function", |b| {
        b.iter(|| {
            frequency::solve(
                black_box(&system),
                0.05,
                &case.device.power_take_off,
                env.air_density_kg_m3,
                &case.frequency_domain,
            )
        })
    });
    c.bench_function("mdof_orifice_fast_point", |b| {
        b.iter(|| {
            let system = template.at(black_box(omega)).expect("inside");
            let basis = SchurBasis::new(&system).expect("Z invertible");
            frequency::solve_fixed(
                &system,
                &basis,
                0.05,
                &case.device.power_take_off,
                env.air_density_kg_m3,
                &case.frequency_domain,
            )
        })
    });
    c.bench_function("default_case_sweep", |b| {
        b.iter(|| sweep::frequency_domain(black_box(&case)))
    });
    c.bench_function("default_case_sweep_reference", |b| {
        b.iter(|| sweep::frequency_domain_reference(black_box(&case)))
    });

    // Issue 20's inner loop of fit and optimize: one frequency-domain evaluation of the README's
    // default case (cases/bbdb_basin.toml: 37 periods × SDOF + MDOF, orifice, bounds and
    // validity per row), on one thread (a one-thread rayon pool: the CPU clock is that thread's).
    // Target: 1000 evaluations ≤ 1 s on one core, i.e. ≤ 1 ms each.
    let basin =
        Case::from_file(&PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/..")).join("cases/bbdb_basin.toml"))
            .expect("the README's default case loads");
    let one_thread = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a one-thread pool");
    let mut group = c.benchmark_group("case_evaluation");
    group.sampling_mode(SamplingMode::Flat);
    group.bench_function("bbdb_basin_frequency_domain_one_thread", |b| {
        one_thread.install(|| b.iter(|| sweep::frequency_domain(black_box(&basin))))
    });
    if cpu_clock {
        group.bench_function("bbdb_basin_frequency_domain_one_thread_cpu_time", |b| {
            b.iter_custom(|iters| {
                one_thread.install(|| cpu_timed(iters, || sweep::frequency_domain(black_box(&basin))))
            })
        });
    }
    group.finish();

    let dense = dense_case(1000);
    let mut group = c.benchmark_group("regular_wave_sweep_2000_points");
    // Equal iteration counts per sample: the thread's CPU clock advances by scheduler ticks, so
    // the 1–4-iteration samples of linear sampling (under a millisecond each) would read zero.
    group.sampling_mode(SamplingMode::Flat);
    group.throughput(Throughput::Elements(
        (dense.omega_rad_s.len() * dense.models.len()) as u64,
    ));
    group.bench_function("fast", |b| b.iter(|| sweep::frequency_domain(black_box(&dense))));
    group.bench_function("reference", |b| {
        b.iter(|| sweep::frequency_domain_reference(black_box(&dense)))
    });
    if cpu_clock {
        group.bench_function("fast_cpu_time", |b| {
            b.iter_custom(|iters| cpu_timed(iters, || sweep::frequency_domain(black_box(&dense))))
        });
        group.bench_function("reference_cpu_time", |b| {
            b.iter_custom(|iters| cpu_timed(iters, || sweep::frequency_domain_reference(black_box(&dense))))
        });
    }
    group.finish();

    let setup = power_matrix_setup();
    let mut group = c.benchmark_group("power_matrix");
    group.sample_size(20);
    group.bench_function("jonswap_20x20_200_frequencies_orifice_both_models", |b| {
        b.iter(|| power_matrix(black_box(&setup)))
    });
    if cpu_clock {
        group.bench_function("jonswap_20x20_200_frequencies_orifice_both_models_cpu_time", |b| {
            b.iter_custom(|iters| cpu_timed(iters, || power_matrix(black_box(&setup))))
        });
    }
    let turbine = turbine_power_matrix_setup(true);
    group.bench_function(
        "jonswap_20x20_200_frequencies_wells_turbine_constant_speed_both_models",
        |b| b.iter(|| power_matrix(black_box(&turbine))),
    );
    if cpu_clock {
        group.bench_function(
            "jonswap_20x20_200_frequencies_wells_turbine_constant_speed_both_models_cpu_time",
            |b| b.iter_custom(|iters| cpu_timed(iters, || power_matrix(black_box(&turbine)))),
        );
    }
    // The case as shipped: its power-law control settles the rotor's speed in each sea state
    // (criterion's fewest samples, 10).
    let controlled = turbine_power_matrix_setup(false);
    group.sample_size(10);
    group.bench_function(
        "jonswap_20x20_200_frequencies_wells_turbine_speed_control_both_models",
        |b| b.iter(|| power_matrix(black_box(&controlled))),
    );
    if cpu_clock {
        group.bench_function(
            "jonswap_20x20_200_frequencies_wells_turbine_speed_control_both_models_cpu_time",
            |b| b.iter_custom(|iters| cpu_timed(iters, || power_matrix(black_box(&controlled)))),
        );
    }
    group.sample_size(20);
    group.bench_function("build_2x200_bases", |b| {
        b.iter(|| {
            Model::ALL
                .iter()
                .map(|&model| {
                    setup
                        .quadrature
                        .iter()
                        .map(|&(omega, _)| {
                            ResponseBasis::new(&sweep::system(&setup.case, model, omega).expect("assembles"))
                                .expect("invertible")
                                .omega_rad_s
                        })
                        .sum::<f64>()
                })
                .sum::<f64>()
        })
    });
    // The weights of one sea state, which `power_matrix` computes 400 times.
    group.bench_function("one_sea_states_weights", |b| {
        b.iter(|| sea_state::spectral_weights(black_box(&setup.spectra[210]), &setup.quadrature))
    });
    // Building a spectrum (its normalization and Te/Tp integrals) is not part of the solve: the
    // 400 spectra are built once in the setup; this is what one costs.
    group.bench_function("one_jonswap_from_energy_period", |b| {
        b.iter(|| {
            Spectrum::from_energy_period(Shape::Jonswap { peak_enhancement: 3.3 }, black_box(0.08), 1.5).peak_period_s()
        })
    });
    group.finish();
    c.bench_function("default_case_load", |b| b.iter(default_case));
    tuning(c);
}

/// `owc fit` and `owc optimize` (docs/TUNING.md): one evaluation of the README's default case
/// through the tuning's evaluator (the TOML document edited, every case check, the coefficients
/// reused, the frequency domain of one model at the case's 37 periods), and one whole fit of the
/// default case to its seed points (cases/bbdb_basin_seed_points.csv) with `pto.area_m2` free in
/// [2e-4, 1e-2] m², as `owc fit` runs it (grid starts, leave-one-out, statistics).
fn tuning(c: &mut Criterion) {
    use owc_core::tuning::{self, EvaluationKind, Evaluator, FitOptions, FreeParameter, Points};
    let cases = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/..")).join("cases");
    let path = cases.join("bbdb_basin.toml");
    let text = std::fs::read_to_string(&path).expect("the default case");
    let periods: Vec<f64> = Case::from_file(&path)
        .expect("loads")
        .omega_rad_s
        .iter()
        .map(|w| 2.0 * std::f64::consts::PI / w)
        .collect();
    let free = || vec![FreeParameter::new(&path, "pto.area_m2", 2e-4, 1e-2).expect("free parameter")];
    let points = Points::read(&cases.join("bbdb_basin_seed_points.csv")).expect("seed points");
    let mut group = c.benchmark_group("tuning");
    group.sampling_mode(SamplingMode::Flat);
    for model in [Model::Sdof, Model::Mdof] {
        let evaluator =
            Evaluator::new(&path, &text, free(), model, EvaluationKind::Periods(periods.clone())).expect("evaluator");
        let start = evaluator.start();
        group.bench_function(format!("bbdb_basin_one_evaluation_{}_37_periods", model.name()), |b| {
            b.iter(|| evaluator.frequency_domain(black_box(&start)).expect("solves"))
        });
    }
    group.sample_size(10);
    group.bench_function("bbdb_basin_fit_seed_points_area", |b| {
        b.iter(|| {
            tuning::fit(&path, &text, &points, free(), Model::Mdof, &FitOptions::default())
                .expect("fit")
                .cost
        })
    });
    group.finish();
}

criterion_group!(benches, benchmarks);
criterion_main!(benches);
