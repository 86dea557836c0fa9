//! Build time of the radiation memory model (kernel, A∞, state-space fits, passivity) for the
//! shipped tables, and the cost of one convolution step. Figures: docs/PERFORMANCE.md.

use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::DVector;
use owc_core::hydro::table::read_table;
use owc_core::radiation::{ConvolutionMemory, RadiationModel, RadiationSettings};
use owc_core::Dof;

fn table(name: &str) -> owc_core::HydroDatabase {
    let path = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .join("cases")
        .join(name);
    read_table(&path, 0.1).expect("shipped table loads")
}

fn benchmarks(c: &mut Criterion) {
    let settings = RadiationSettings::default();
    let mut group = c.benchmark_group("radiation");
    group.sample_size(10);
    for (name, file, dofs) in [
        ("build_lab_buoy_sdof", "lab_buoy_hydro.csv", &[Dof::Piston][..]),
        (
            "build_bbdb_prototype_sdof",
            "bbdb_prototype_hydro.csv",
            &[Dof::Piston][..],
        ),
        ("build_bbdb_prototype_mdof", "bbdb_prototype_hydro.csv", &Dof::ALL[..]),
    ] {
        let database = table(file);
        group.bench_function(name, |b| {
            b.iter(|| RadiationModel::build(black_box(&database), Path::new(file), dofs, &settings).expect("builds"))
        });
    }
    let model = RadiationModel::build(
        &table("bbdb_prototype_hydro.csv"),
        Path::new("bbdb"),
        &Dof::ALL,
        &settings,
    )
    .expect("builds");
    let kernel = model.kernel_at_time_step(0.1).expect("samples");
    let mut memory = ConvolutionMemory::new(&kernel);
    let velocity = DVector::from_element(4, 0.1);
    for _ in 0..kernel.values.len() {
        memory.push(&velocity);
    }
    let mut out = DVector::zeros(4);
    group.bench_function("convolution_step_bbdb_mdof_dt0.1s", |b| {
        b.iter(|| {
            memory.history_force(&mut out);
            black_box(&out);
        })
    });
    group.finish();
}

criterion_group!(benches, benchmarks);
criterion_main!(benches);
