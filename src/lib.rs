//! Root package of the owc workspace: it only carries the end-to-end tests in `tests/` and the benchmarks in `benches/`.
