//! Time-domain speed: one regular-wave run of the MDOF with orifice and isentropic chamber
//! (Newton-converged steps per second), and the whole default sweep in parallel.
//! Figures: docs/PERFORMANCE.md.

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use owc_core::time_domain::{self, ChamberLaw, InitialState, TimeDomainOptions, TimeStep};
use owc_core::{sweep, Case, Model};

fn default_case() -> Case {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("cases/lab_buoy.toml");
    Case::from_file(&path).expect("default case loads")
}

fn benchmarks(c: &mut Criterion) {
    let case = default_case();
    let inputs = sweep::time_domain_inputs(&case);
    let options = TimeDomainOptions {
        time_step: TimeStep::StepsPerPeriod(200),
        periods: 80,
        chamber_law: ChamberLaw::Isentropic,
        ..Default::default()
    };
    let steps = 200 * 80;
    let mut group = c.benchmark_group("time_domain");
    group.throughput(Throughput::Elements(steps));
    for (name, omega) in [
        ("mdof_orifice_isentropic_run_T1.30s", 4.833),
        ("mdof_orifice_isentropic_run_T0.90s", 6.981),
    ] {
        let system = sweep::system(&case, Model::Mdof, omega).expect("system");
        group.bench_function(name, |b| {
            b.iter(|| time_domain::simulate(black_box(&system), &inputs, &options, &InitialState::default(), false))
        });
    }
    let linear = TimeDomainOptions {
        chamber_law: ChamberLaw::Linearized,
        ..options
    };
    let system = sweep::system(&case, Model::Mdof, 4.833).expect("system");
    group.bench_function("mdof_orifice_linearized_run_T1.30s", |b| {
        b.iter(|| time_domain::simulate(black_box(&system), &inputs, &linear, &InitialState::default(), false))
    });
    group.finish();

    let mut sweep_group = c.benchmark_group("time_domain_sweep");
    sweep_group.sample_size(10);
    let case_options = case.time_domain.expect("the default case asks for the time domain");
    sweep_group.throughput(Throughput::Elements(
        (case.models.len() * case.omega_rad_s.len()) as u64 * steps,
    ));
    sweep_group.bench_function("default_case_parallel", |b| {
        b.iter(|| sweep::time_domain(black_box(&case), &case_options, &|| {}))
    });
    sweep_group.finish();
}

criterion_group!(benches, benchmarks);
criterion_main!(benches);
