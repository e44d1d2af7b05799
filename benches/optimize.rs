//! Convex-program benchmarks (issue targets, 2-core machine): the safe-velocity
//! QP with 5 obstacles at n = 10..1000 agents (targets: n = 100 in <= 2 ms,
//! n = 1000 in <= 50 ms), against the unpruned all-pairs QP (the
//! Robotarium's formulation) solved by the same clarabel in the same run;
//! the edge-weight SDP at n = 20, 60, 100 (targets: 60 in <= 0.3 s, 100 in
//! <= 1 s).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use rand::{Rng, SeedableRng};
use std::hint::black_box;
use std::time::Duration;

use connctl::deadline::Deadline;
use connctl::graph::builders;
use connctl::optimize::safe_velocity::{solve, solve_all_pairs, Obstacle, Problem};
use connctl::optimize::{edge_weights, Settings};

/// n agents at density about one per 0.25 m^2 (Robotarium-like spacing),
/// nominal velocities towards random goals, 5 obstacles.
pub fn qp_instance(n: usize, seed: u64) -> Problem {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let side = (n as f64 * 0.25).sqrt();
    let mut positions: Vec<[f64; 2]> = Vec::with_capacity(n);
    while positions.len() < n {
        let p = [rng.random_range(0.0..side), rng.random_range(0.0..side)];
        if positions
            .iter()
            .rev()
            .take(64)
            .all(|q| (p[0] - q[0]).hypot(p[1] - q[1]) > 0.16)
        {
            positions.push(p);
        }
    }
    let nominal = (0..n)
        .map(|_| [rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2)])
        .collect();
    let obstacles = (0..5)
        .map(|_| Obstacle {
            center: [rng.random_range(0.0..side), rng.random_range(0.0..side)],
            radius: 0.1,
        })
        .collect();
    Problem {
        positions,
        nominal,
        obstacles,
        u_max: Some(0.2),
        ..Default::default()
    }
}

fn safe_velocity(c: &mut Criterion) {
    let mut group = c.benchmark_group("safe_velocity_qp");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(3));
    let settings = Settings::default();
    for n in [10, 50, 100, 200, 1000] {
        let p = qp_instance(n, n as u64);
        group.bench_with_input(BenchmarkId::new("pruned", n), &p, |b, p| {
            b.iter(|| solve(black_box(p), &settings, &Deadline::never()))
        });
        if n <= 200 {
            group.bench_with_input(BenchmarkId::new("all_pairs_baseline", n), &p, |b, p| {
                b.iter(|| solve_all_pairs(black_box(p), &settings))
            });
        }
    }
    group.finish();
}

fn edge_weight_sdp(c: &mut Criterion) {
    let mut group = c.benchmark_group("edge_weight_sdp");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(5));
    for n in [20, 60, 100] {
        let (_, g) = builders::random_geometric(n, 10.0, 5);
        let p = edge_weights::Problem {
            graph: g,
            budget: 1.0,
            costs: None,
            max_weight: None,
        };
        group.bench_with_input(BenchmarkId::new("interior_point", n), &p, |b, p| {
            b.iter(|| edge_weights::solve(black_box(p), &Settings::default(), &Deadline::never()))
        });
    }
    group.finish();
}

criterion_group!(benches, safe_velocity, edge_weight_sdp);
criterion_main!(benches);
