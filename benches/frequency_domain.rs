//! Frequency-domain speed: one coupled MDOF solve, one orifice describing-function solve, and the
//! whole default sweep (35 frequencies × SDOF and MDOF). Figures: docs/PERFORMANCE.md.

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion};
use owc_core::{frequency, sweep, Case, CoupledSystem, Model, PowerTakeOff};

fn default_case() -> Case {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("cases/lab_buoy.toml");
    Case::from_file(&path).expect("default case loads")
}

fn benchmarks(c: &mut Criterion) {
    let case = default_case();
    let env = case.environment;
    let omega = 4.8;
    let coefficients = case.hydrodynamics.coefficients_at(omega).expect("inside the table");
    let system = CoupledSystem::assemble(&case.device, &coefficients, Model::Mdof, env.atmospheric_pressure_pa)
        .expect("MDOF DOFs present");
    let linear = PowerTakeOff::LinearTurbine {
        conductance_m3_s_pa: 2e-4,
    };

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
    c.bench_function("default_case_sweep", |b| {
        b.iter(|| sweep::frequency_domain(black_box(&case)))
    });
    c.bench_function("default_case_load", |b| b.iter(default_case));
}

criterion_group!(benches, benchmarks);
criterion_main!(benches);
