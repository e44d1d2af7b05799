//! Spectral benchmarks (issue targets, on a 2-core machine):
//! dense full eigendecomposition of random geometric graph Laplacians at
//! n = 100..2000 (target: n = 1000 in <= 0.2 s), with nalgebra's symmetric
//! eigensolver on the same matrices as the in-run baseline; sparse lambda_2 at
//! n = 10^3..10^5 (target: 10^5 in <= 1 s), with the dense path at the sizes
//! both can do as its baseline; and a 20-node spectrum request end to end
//! (parse, validate, solve, serialise; target well under 1 ms).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::hint::black_box;
use std::time::Duration;

use connctl::app::graph::{spectrum_response, SpectrumRequest};
use connctl::config::Config;
use connctl::deadline::Deadline;
use connctl::graph::{builders, matrices};
use connctl::spectral::{dense, sparse};

fn dense_eigen(c: &mut Criterion) {
    let mut group = c.benchmark_group("dense_eigendecomposition");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(4));
    for n in [100, 500, 1000, 2000] {
        let (_, g) = builders::random_geometric(n, 10.0, 1);
        group.bench_with_input(BenchmarkId::new("faer", n), &g, |b, g| {
            b.iter(|| dense::spectrum(black_box(g), true, &Deadline::never()).unwrap())
        });
        group.bench_with_input(
            BenchmarkId::new("faer_values_plus_fiedler", n),
            &g,
            |b, g| b.iter(|| dense::spectrum(black_box(g), false, &Deadline::never()).unwrap()),
        );
        if n <= 1000 {
            let l = matrices::laplacian(&g);
            let m = nalgebra::DMatrix::from_fn(l.nrows(), l.ncols(), |i, j| l[(i, j)]);
            group.bench_with_input(BenchmarkId::new("nalgebra_baseline", n), &m, |b, m| {
                b.iter(|| nalgebra::SymmetricEigen::new(black_box(m.clone())))
            });
        }
    }
    group.finish();
}

fn sparse_lambda2(c: &mut Criterion) {
    let mut group = c.benchmark_group("sparse_lambda2");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(5));
    for n in [1_000, 10_000, 100_000] {
        let (_, g) = builders::random_geometric(n, 10.0, 2);
        group.bench_with_input(BenchmarkId::new("shift_invert_lanczos", n), &g, |b, g| {
            b.iter(|| sparse::lanczos_fiedler(black_box(g), &Deadline::never()).unwrap())
        });
        if n <= 1_000 {
            group.bench_with_input(BenchmarkId::new("dense_baseline", n), &g, |b, g| {
                b.iter(|| dense::spectrum(black_box(g), true, &Deadline::never()).unwrap())
            });
        }
    }
    group.finish();
}

fn small_request(c: &mut Criterion) {
    let (_, g) = builders::random_geometric(20, 6.0, 3);
    let body = serde_json::json!({"n": g.n(), "edges": g.edges()}).to_string();
    let config = Config::default();
    c.bench_function("spectrum_request_n20_end_to_end", |b| {
        b.iter(|| {
            let req: SpectrumRequest =
                connctl::app::decode::parse(black_box(body.as_bytes())).unwrap();
            let res = spectrum_response(&config, req, &Deadline::never()).unwrap();
            serde_json::to_vec(&res).unwrap()
        })
    });
}

criterion_group!(benches, dense_eigen, sparse_lambda2, small_request);
criterion_main!(benches);
