//! Convex-program benchmarks (issue targets, 2-core machine): the safe-velocity
//! QP with 5 obstacles at n = 10..1000 agents (targets: n = 100 in <= 2 ms,
//! n = 1000 in <= 50 ms), against the unpruned all-pairs QP (the
//! Robotarium's formulation) solved by the same clarabel in the same run;
//! the edge-weight SDP at n = 20, 60, 100 (targets: 60 in <= 0.3 s, 100 in
//! <= 1 s); the dual embedding at n = 100, 300, 1000 (target: 1000 within
//! 1e-3 relative, certified, in <= 2 s), with the interior point at n = 100
//! as the in-run baseline.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::hint::black_box;
use std::time::Duration;

use connctl::deadline::Deadline;
use connctl::graph::builders;
use connctl::optimize::{edge_weights, Settings};
use connctl::workloads::planar::{solve, solve_all_pairs};
use connctl::workloads::qp_instance;

/// Every robot model's filter on the same 100-agent crowd as the planar QP
/// (issue target: each within 2x the single-integrator QP), and the
/// decentralized filter at n = 1000 against the centralized one (target:
/// at most 1/5 of its time), and at n = 10^5.
fn robot_model_filters(c: &mut Criterion) {
    use connctl::optimize::decentralized::Mode;
    use connctl::optimize::double_integrator::{DoubleIntegrators, SecondOrder};
    use connctl::optimize::unicycle::{Unicycle, Wheels};
    let mut group = c.benchmark_group("robot_model_filters");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(3));
    let settings = Settings::default();
    let never = Deadline::never();
    let p = qp_instance(100, 100);
    let team = p.team();
    group.bench_function("single_integrator_2d/100", |b| {
        b.iter(|| black_box(&team).solve(&settings, &never))
    });
    let mut space = team.clone();
    space.dim = 3;
    for (i, x) in space.positions.iter_mut().enumerate() {
        x[2] = 0.05 * (i % 7) as f64;
    }
    group.bench_function("single_integrator_3d/100", |b| {
        b.iter(|| black_box(&space).solve(&settings, &never))
    });
    let poses: Vec<[f64; 3]> = team
        .positions
        .iter()
        .enumerate()
        .map(|(i, x)| [x[0], x[1], 0.7 * i as f64])
        .collect();
    let vw: Vec<[f64; 2]> = (0..100).map(|i| [0.15, 1.0 - 0.02 * i as f64]).collect();
    let uni = Unicycle {
        wheels: Some(Wheels::ROBOTARIUM),
        ..Unicycle::default()
    };
    group.bench_function("unicycle/100", |b| {
        b.iter(|| uni.solve(black_box(&team), &poses, &vw, &settings, &never))
    });
    let mut accel = team.clone();
    accel.gamma = 5.0;
    accel.barrier = connctl::optimize::rows::Barrier::Linear;
    let di = DoubleIntegrators {
        velocities: team.nominal.clone(),
        team: accel,
        a_max: vec![1.0; 100],
        v_max: Some(0.3),
        form: SecondOrder::Braking,
    };
    group.bench_function("double_integrator/100", |b| {
        b.iter(|| black_box(&di).solve(&settings, &never))
    });
    let big = qp_instance(1000, 1000).team();
    let mut split = big.clone();
    split.mode = Mode::Decentralized;
    group.bench_function("centralized/1000", |b| {
        b.iter(|| black_box(&big).solve(&settings, &never))
    });
    group.bench_function("decentralized/1000", |b| {
        b.iter(|| black_box(&split).solve(&settings, &never))
    });
    // Issue 32's fleet: 10^5 agents on a jittered lattice, planar and in
    // space, the whole filter (pairs on the grid, one program per agent).
    for dim in [2, 3] {
        let fleet = connctl::workloads::fleet::team(100_000, dim, 7);
        group.bench_function(format!("decentralized_fleet_{dim}d/100000"), |b| {
            b.iter(|| black_box(&fleet).solve(&settings, &never))
        });
    }
    group.finish();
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

/// Issue 32's closed loop: 300 ticks of an antipodal swap (N = 20 on a
/// 1 m circle, the Robotarium's size; N = 50 on 2.5 m), box speed limits,
/// each tick's program solved by clarabel cold, the active set cold, and
/// the active set warm from the previous tick's active rows (targets: the
/// warm tick >= 5x faster than clarabel's, <= 0.1 ms at N = 50). Times are
/// per 300 ticks; the iterations per tick are printed once.
fn warm_filter(c: &mut Criterion) {
    use connctl::optimize::barrier_qp::{solve_by_active_set, solve_by_clarabel};
    use connctl::workloads::rollout::swap;
    let mut group = c.benchmark_group("warm_filter_300_ticks");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(5));
    let settings = Settings::default();
    let never = Deadline::never();
    for (n, radius) in [(20, 1.0), (50, 2.5)] {
        let ticks = swap(n, radius, 300);
        let warm = |t: usize| if t == 0 { &[][..] } else { &ticks[t - 1].1[..] };
        let (mut cold_it, mut warm_it, mut clar_it, mut worst) = (0u32, 0u32, 0u32, 0.0f64);
        for (t, (p, _)) in ticks.iter().enumerate() {
            let a = solve_by_active_set(p, &[], &never).expect("solved");
            let b = solve_by_active_set(p, warm(t), &never).expect("solved");
            let r = solve_by_clarabel(p, &settings, &never);
            cold_it += a.info.iterations;
            warm_it += b.info.iterations;
            clar_it += r.info.iterations;
            for (x, y) in b.x.unwrap().iter().zip(&r.x.unwrap()) {
                worst = worst.max((x - y).abs());
            }
        }
        let k = ticks.len() as f64;
        eprintln!(
            "warm_filter n = {n}: {} ticks; iterations per tick: clarabel {:.1}, active set cold {:.1}, warm {:.2}; max |warm - clarabel| {worst:.1e}",
            ticks.len(),
            clar_it as f64 / k,
            cold_it as f64 / k,
            warm_it as f64 / k
        );
        group.bench_function(BenchmarkId::new("clarabel_cold", n), |b| {
            b.iter(|| {
                for (p, _) in &ticks {
                    black_box(solve_by_clarabel(p, &settings, &never));
                }
            })
        });
        group.bench_function(BenchmarkId::new("active_set_cold", n), |b| {
            b.iter(|| {
                for (p, _) in &ticks {
                    black_box(solve_by_active_set(p, &[], &never));
                }
            })
        });
        group.bench_function(BenchmarkId::new("active_set_warm", n), |b| {
            b.iter(|| {
                for (t, (p, _)) in ticks.iter().enumerate() {
                    black_box(solve_by_active_set(p, warm(t), &never));
                }
            })
        });
    }
    group.finish();
}

/// The seeded random geometric graph (mean degree 10) with unit budget.
fn unit_budget_rgg(n: usize) -> edge_weights::Problem {
    let (_, graph) = builders::random_geometric(n, 10.0, 5);
    edge_weights::Problem {
        graph,
        budget: 1.0,
        costs: None,
        max_weight: None,
    }
}

fn edge_weight_sdp(c: &mut Criterion) {
    let mut group = c.benchmark_group("edge_weight_sdp");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(5));
    for n in [20, 60, 100] {
        let p = unit_budget_rgg(n);
        group.bench_with_input(BenchmarkId::new("interior_point", n), &p, |b, p| {
            b.iter(|| edge_weights::solve(black_box(p), &Settings::default(), &Deadline::never()))
        });
    }
    group.finish();
}

fn edge_weight_large(c: &mut Criterion) {
    use connctl::optimize::embedding;
    let mut group = c.benchmark_group("edge_weight_large");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(10));
    for n in [100, 300, 1000] {
        let p = unit_budget_rgg(n);
        group.bench_with_input(BenchmarkId::new("dual_embedding", n), &p, |b, p| {
            b.iter(|| embedding::solve(black_box(p), &Default::default(), &Deadline::never()))
        });
        if n == 100 {
            group.bench_with_input(
                BenchmarkId::new("interior_point_baseline", n),
                &p,
                |b, p| {
                    b.iter(|| {
                        edge_weights::solve(black_box(p), &Settings::default(), &Deadline::never())
                    })
                },
            );
        }
    }
    group.finish();
}

criterion_group!(
    benches,
    safe_velocity,
    robot_model_filters,
    edge_weight_sdp,
    edge_weight_large,
    warm_filter
);
criterion_main!(benches);
