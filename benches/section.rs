//! Built-in section solver speed: every radiation and diffraction problem of one frequency of the
//! default two-wall OWC (the three mesh levels of the Richardson default together, and each level
//! alone), and a 200-frequency sweep. Figures: docs/PERFORMANCE.md.

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion};
use owc_core::section::SectionModel;
use owc_core::Case;

fn section_model() -> SectionModel {
    let path = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/..")).join("cases/two_wall_owc.toml");
    let case = Case::from_file(&path).expect("the two-wall case loads");
    let longest = case.omega_rad_s.iter().copied().fold(0.0, f64::max);
    let lambda = 2.0 * std::f64::consts::PI / owc_core::waves::wavenumber(longest, 0.75, 9.81);
    let owc = owc_core::section::TwoWall {
        chamber_width_m: 0.5,
        front_draft_m: 0.2,
        front_thickness_m: 0.04,
        rear_draft_m: 0.2,
        rear_thickness_m: 0.04,
        chamber_centre_x_m: 0.0,
        freeboard_m: 0.075,
    };
    let (pieces, chamber) = owc.pieces();
    let closed: Vec<_> = pieces
        .into_iter()
        .map(|mut p| {
            p.push(p[0]);
            p
        })
        .collect();
    let section = owc_core::section::Section::new(&closed, Some(chamber), 0.75, &path, "bench").expect("valid");
    let mesh = owc_core::section::default_mesh_options(&section, lambda);
    SectionModel {
        section,
        width_m: 1.0,
        mass_kg: 16.0,
        centre_of_gravity_z_m: -0.05,
        mesh,
        water_density_kg_m3: 1000.0,
        gravity_m_s2: 9.81,
    }
}

fn benchmarks(c: &mut Criterion) {
    let model = section_model();
    // One-core figures: faer's own threading off for the single-frequency benchmarks.
    faer::set_global_parallelism(faer::Par::Seq);
    let mut group = c.benchmark_group("section");
    group.sample_size(20);
    group.bench_function("work_estimate_200_frequencies", |b| {
        b.iter(|| model.work_estimate(black_box(200)))
    });
    group.bench_function("one_frequency_default_richardson", |b| {
        b.iter(|| model.database(black_box(&[5.0])))
    });
    let levels: Vec<(&str, SectionModel)> = ["coarse_level", "fine_level", "finest_level"]
        .into_iter()
        .zip(model.mesh.levels())
        .map(|(name, options)| {
            (
                name,
                SectionModel {
                    mesh: options,
                    ..model.clone()
                },
            )
        })
        .collect();
    let prepared: Vec<_> = levels
        .iter()
        .map(|(name, level)| {
            let mesh = level.build_mesh();
            let solver = level.solver(&mesh);
            eprintln!(
                "{name}: {} panels, blocks (rows, per-frequency system size) {:?}",
                mesh.panels.len(),
                solver.block_sizes()
            );
            (*name, level, mesh, solver)
        })
        .collect();
    for (name, level, mesh, solver) in &prepared {
        group.bench_function(format!("one_frequency_{name}_{}_panels", mesh.panels.len()), |b| {
            b.iter(|| level.coefficients(solver, black_box(5.0)))
        });
        group.bench_function(format!("factorization_{name}_{}_panels", mesh.panels.len()), |b| {
            b.iter(|| level.solver(black_box(mesh)))
        });
    }
    // The measure: every problem of one frequency at the 0.5 %-converged default, all
    // three Richardson levels, once the frequency-independent factorizations exist.
    group.bench_function("one_frequency_default_all_levels", |b| {
        b.iter(|| {
            prepared
                .iter()
                .map(|(_, level, _, solver)| level.coefficients(solver, black_box(5.0)))
                .collect::<Vec<_>>()
        })
    });
    // The sweep uses both cores (rayon over frequencies; faer back to its default).
    faer::set_global_parallelism(faer::Par::rayon(0));
    group.sample_size(10);
    let sweep: Vec<f64> = (0..200).map(|i| 2.5 + 5.5 * i as f64 / 199.0).collect();
    group.bench_function("sweep_200_frequencies_parallel", |b| {
        b.iter(|| model.database(black_box(&sweep)))
    });
    group.finish();
}

criterion_group!(benches, benchmarks);
criterion_main!(benches);
