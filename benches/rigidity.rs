//! Rigidity benchmarks (issue targets, 2-core machine): the pebble game on
//! Laman (Henneberg) graphs and random graphs with about 2n edges at
//! n = 10^3..10^5 (targets: 10^3 in <= 20 ms, 10^5 in <= 10 s); generic
//! rank at n = 200 and 1000 (target 1000 in <= 0.3 s): the dense SVD rank
//! against exact sparse elimination over F_p (2-D and 3-D), with the pebble
//! game as the in-run baseline.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::hint::black_box;
use std::time::Duration;

use connctl::rigidity::matrix::{generic_positions, numeric_rank, rigidity_matrix};
use connctl::rigidity::modular::generic_rank as rank_mod_p;
use connctl::rigidity::pebble::PebbleGame;
use connctl::workloads::{laman, random_2n as random};

fn play(n: usize, e: &[[usize; 2]]) -> usize {
    let mut g = PebbleGame::new(n);
    for &[u, v] in e {
        g.add(u, v);
    }
    g.rank()
}

fn pebble(c: &mut Criterion) {
    let mut group = c.benchmark_group("pebble_game");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(5));
    for n in [1_000, 10_000, 100_000] {
        for (kind, e) in [("laman", laman(n, 1)), ("random_2n", random(n, 2))] {
            group.bench_with_input(BenchmarkId::new(kind, n), &e, |b, e| {
                b.iter(|| play(n, black_box(e)))
            });
        }
    }
    group.finish();
}

fn generic_rank(c: &mut Criterion) {
    let mut group = c.benchmark_group("generic_rank");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(8));
    for n in [200, 1000] {
        let e = laman(n, 3);
        let p = generic_positions(n, 2, 4);
        group.bench_with_input(BenchmarkId::new("svd", n), &e, |b, e| {
            b.iter(|| numeric_rank(&rigidity_matrix(&p, black_box(e))))
        });
        group.bench_with_input(BenchmarkId::new("mod_p_2d", n), &e, |b, e| {
            b.iter(|| rank_mod_p(n, 2, black_box(e)))
        });
        // 3-D: a random graph with 3n edges (rank 3n - 6 generically when rigid).
        let e3: Vec<[usize; 2]> = random(n, 5)
            .into_iter()
            .chain(random(n, 6))
            .take(3 * n)
            .collect();
        group.bench_with_input(BenchmarkId::new("mod_p_3d", n), &e3, |b, e| {
            b.iter(|| rank_mod_p(n, 3, black_box(e)))
        });
        group.bench_with_input(BenchmarkId::new("pebble_game_baseline", n), &e, |b, e| {
            b.iter(|| play(n, black_box(e)))
        });
    }
    group.finish();
}

criterion_group!(benches, pebble, generic_rank);
criterion_main!(benches);
