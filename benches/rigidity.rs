//! Rigidity benchmarks (issue targets, 2-core machine): the pebble game on
//! Laman (Henneberg) graphs and random graphs with about 2n edges at
//! n = 10^3..10^5 (targets: 10^3 in <= 20 ms, 10^5 in <= 10 s); generic
//! numeric rank at n = 200 and 1000 (target 1000 in <= 0.3 s), SVD against
//! incremental Gram-Schmidt, with the pebble game as the in-run baseline.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use rand::{Rng, SeedableRng};
use std::hint::black_box;
use std::time::Duration;

use connctl::rigidity::augment::{rigidity_row, RowBasis};
use connctl::rigidity::matrix::{generic_positions, numeric_rank, rigidity_matrix};
use connctl::rigidity::pebble::PebbleGame;

/// Henneberg type I/II sequence: a Laman graph with 2n - 3 edges.
fn laman(n: usize, seed: u64) -> Vec<[usize; 2]> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut e = vec![[0, 1], [1, 2], [0, 2]];
    for w in 3..n {
        if rng.random_bool(0.5) {
            let a = rng.random_range(0..w);
            let b = (a + 1 + rng.random_range(0..w - 1)) % w;
            e.extend([[a, w], [b, w]]);
        } else {
            let [u, v] = e.swap_remove(rng.random_range(0..e.len()));
            let mut x = rng.random_range(0..w);
            while x == u || x == v {
                x = rng.random_range(0..w);
            }
            e.extend([[u, w], [v, w], [x, w]]);
        }
    }
    e
}

/// Random simple graph with 2n edges.
fn random(n: usize, seed: u64) -> Vec<[usize; 2]> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut seen = std::collections::HashSet::new();
    while seen.len() < 2 * n {
        let (a, b) = (rng.random_range(0..n), rng.random_range(0..n));
        if a != b {
            seen.insert([a.min(b), a.max(b)]);
        }
    }
    let mut e: Vec<_> = seen.into_iter().collect();
    e.sort_unstable();
    e
}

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
        group.bench_with_input(BenchmarkId::new("gram_schmidt", n), &e, |b, e| {
            b.iter(|| {
                let mut basis = RowBasis::new(2 * n);
                for &edge in black_box(e) {
                    basis.try_add(&rigidity_row(&p, edge));
                }
                basis.rank()
            })
        });
        group.bench_with_input(BenchmarkId::new("pebble_game_baseline", n), &e, |b, e| {
            b.iter(|| play(n, black_box(e)))
        });
    }
    group.finish();
}

criterion_group!(benches, pebble, generic_rank);
criterion_main!(benches);
