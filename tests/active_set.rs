//! The dual active set held to the definition of optimality and to
//! clarabel: on random programs (weighted, 2 to 60 columns, sparse rows of
//! the filters' shapes), degenerate ones (repeated, parallel and
//! over-determined rows through one point) and infeasible ones, its answer
//! satisfies the KKT conditions, checked here from the rows, and agrees
//! with clarabel's; warm starts that are right, wrong or stale change the
//! work, never the answer.

use connctl::deadline::Deadline;
use connctl::optimize::active_set::{self, Outcome};
use connctl::optimize::barrier_qp::{self as qp, Constraint, Program};
use connctl::optimize::{Settings, SolveStatus, Solver};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn rows(p: &Program<usize>) -> Vec<&Constraint<usize>> {
    p.barriers.iter().chain(&p.limits).collect()
}

fn solve(
    w: &[f64],
    t: &[f64],
    rows: &[&Constraint<usize>],
    warm: &[usize],
    cap: f64,
    deadline: &Deadline,
) -> Outcome {
    let view: Vec<active_set::Row> = rows
        .iter()
        .map(|r| active_set::Row { a: &r.a, b: r.b })
        .collect();
    active_set::solve(w, t, &view, warm, cap, deadline)
}

/// The active set on `p` from `warm`, with the filters' cap and no deadline.
fn outcome(p: &Program<usize>, warm: &[usize]) -> Outcome {
    solve(
        &p.weights,
        &p.target,
        &rows(p),
        warm,
        cap(p),
        &Deadline::never(),
    )
}

/// The cap the filters give the active set.
fn cap(p: &Program<usize>) -> f64 {
    qp::active_set_flops(p.target.len(), rows(p).iter().map(|r| r.a.len()).sum())
}

/// A random program: `cols` columns in blocks of `d` (agents), pair rows
/// between random agents, single-agent rows, box limits on some columns.
fn random(rng: &mut ChaCha8Rng, agents: usize, d: usize) -> Program<usize> {
    let cols = agents * d;
    let mut p = Program::new((0..cols).map(|_| rng.random_range(-2.0..2.0)).collect());
    p.weights = (0..cols).map(|_| rng.random_range(0.2..5.0)).collect();
    let mut label = 0;
    let mut push = |p: &mut Program<usize>, a: Vec<(usize, f64)>, b: f64, limit: bool| {
        let row = Constraint { label, a, b };
        label += 1;
        if limit {
            p.limits.push(row);
        } else {
            p.barriers.push(row);
        }
    };
    for _ in 0..rng.random_range(0..3 * agents + 2) {
        let i = rng.random_range(0..agents);
        let j = rng.random_range(0..agents);
        let mut a = Vec::new();
        for k in 0..d {
            let v: f64 = rng.random_range(-1.0..1.0);
            a.push((i * d + k, v));
            if j != i {
                a.push((j * d + k, -v));
            }
        }
        push(&mut p, a, rng.random_range(-0.5..1.0), false);
    }
    for c in 0..cols {
        if rng.random_bool(0.3) {
            let u = rng.random_range(0.5..2.0);
            push(&mut p, vec![(c, 1.0)], u, true);
            push(&mut p, vec![(c, -1.0)], u, true);
        }
    }
    p
}

/// The KKT residuals of (x, lambda) for `p`: stationarity, primal
/// feasibility, dual feasibility and complementarity, each scaled.
fn kkt(p: &Program<usize>, x: &[f64], lambda: &[(usize, f64)]) -> [f64; 4] {
    let all = rows(p);
    let mut grad: Vec<f64> = x
        .iter()
        .zip(&p.target)
        .zip(&p.weights)
        .map(|((x, t), w)| w * (x - t))
        .collect();
    for &(j, l) in lambda {
        for &(c, v) in &all[j].a {
            grad[c] += l * v;
        }
    }
    let slack = |j: usize| all[j].b - all[j].a.iter().map(|&(c, v)| v * x[c]).sum::<f64>();
    let scale = 1.0 + p.target.iter().fold(0.0f64, |m, t| m.max(t.abs()));
    [
        grad.iter().fold(0.0f64, |m, g| m.max(g.abs())) / scale,
        (0..all.len()).fold(0.0f64, |m, j| m.max(-slack(j))) / scale,
        lambda.iter().fold(0.0f64, |m, &(_, l)| m.max(-l)),
        // Near-infeasible programs have multipliers of 1e5: complementarity
        // is measured against the largest, as interior-point codes do.
        lambda
            .iter()
            .fold(0.0f64, |m, &(j, l)| m.max((l * slack(j)).abs()))
            / (scale * (1.0 + lambda.iter().fold(0.0f64, |m, l| m.max(l.1)))),
    ]
}

fn optimal(p: &Program<usize>, warm: &[usize]) -> (Vec<f64>, Vec<(usize, f64)>, u32) {
    match outcome(p, warm) {
        Outcome::Optimal {
            x,
            multipliers,
            iterations,
        } => (x, multipliers, iterations),
        other => panic!("{other:?}"),
    }
}

fn reference(p: &Program<usize>) -> qp::Answer<usize> {
    qp::solve_by_clarabel(p, &Settings::default(), &Deadline::never())
}

fn assert_kkt(p: &Program<usize>, x: &[f64], lambda: &[(usize, f64)]) {
    let r = kkt(p, x, lambda);
    assert!(r.iter().all(|&v| v < 1e-9), "KKT residuals {r:?}");
}

#[test]
fn random_programs_meet_kkt_and_agree_with_clarabel() {
    let mut rng = ChaCha8Rng::seed_from_u64(32);
    let (mut solved, mut infeasible) = (0, 0);
    for trial in 0..600 {
        let d = [1, 2, 3][trial % 3];
        let agents = rng.random_range(1..=20);
        let p = random(&mut rng, agents, d);
        let clar = reference(&p);
        match outcome(&p, &[]) {
            Outcome::Optimal { x, multipliers, .. } => {
                assert_kkt(&p, &x, &multipliers);
                assert_eq!(clar.info.status, SolveStatus::Solved, "trial {trial}");
                let y = clar.x.unwrap();
                // clarabel stops at 1e-8 in its residuals, which on a
                // degenerate program leaves x a little off; the exact
                // answer is never worse.
                let obj = |z: &[f64]| -> f64 {
                    z.iter()
                        .zip(&p.target)
                        .zip(&p.weights)
                        .map(|((z, t), w)| w * (z - t).powi(2))
                        .sum()
                };
                assert!(obj(&x) <= obj(&y) + 1e-8 * (1.0 + obj(&y)), "trial {trial}");
                for (a, b) in x.iter().zip(&y) {
                    assert!(
                        (a - b).abs() < 1e-3 * (1.0 + b.abs()),
                        "trial {trial}: {a} vs {b}"
                    );
                }
                solved += 1;
            }
            Outcome::Infeasible { .. } => {
                assert_eq!(
                    clar.info.status,
                    SolveStatus::InfeasibleRelaxed,
                    "trial {trial}: clarabel finds it feasible"
                );
                infeasible += 1;
            }
            Outcome::Stopped { .. } => panic!("trial {trial}: stopped with no cap"),
        }
    }
    assert!(
        solved > 400 && infeasible > 10,
        "{solved} solved, {infeasible} infeasible"
    );
}

/// A degenerate program: in R^d, k > d rows through one point x0 (some
/// repeated, some positive or negative combinations of others), a target
/// beyond them, and a few rows elsewhere.
fn degenerate(rng: &mut ChaCha8Rng, d: usize) -> Program<usize> {
    let x0: Vec<f64> = (0..d).map(|_| rng.random_range(-1.0..1.0)).collect();
    let mut p: Program<usize> = Program::new((0..d).map(|_| rng.random_range(-3.0..3.0)).collect());
    p.weights = (0..d).map(|_| rng.random_range(0.5..2.0)).collect();
    let mut through: Vec<Vec<f64>> = Vec::new();
    for _ in 0..rng.random_range(d + 1..3 * d + 3) {
        let a: Vec<f64> = match rng.random_range(0..4) {
            // a combination of two rows already there, signs random
            0 if through.len() >= 2 => {
                let (i, j) = (
                    rng.random_range(0..through.len()),
                    rng.random_range(0..through.len()),
                );
                let (s, t) = (rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
                through[i]
                    .iter()
                    .zip(&through[j])
                    .map(|(a, b)| s * a + t * b)
                    .collect()
            }
            1 if !through.is_empty() => through[rng.random_range(0..through.len())].clone(),
            _ => (0..d).map(|_| rng.random_range(-1.0..1.0)).collect(),
        };
        through.push(a);
    }
    for (k, a) in through.iter().enumerate() {
        p.barriers.push(Constraint {
            label: k,
            a: a.iter().copied().enumerate().collect(),
            b: a.iter().zip(&x0).map(|(a, x)| a * x).sum(),
        });
    }
    for k in 0..rng.random_range(0..4) {
        let a: Vec<f64> = (0..d).map(|_| rng.random_range(-1.0..1.0)).collect();
        p.limits.push(Constraint {
            label: 100 + k,
            a: a.into_iter().enumerate().collect(),
            b: rng.random_range(0.5..2.0),
        });
    }
    p
}

#[test]
fn degenerate_vertices_meet_kkt_and_agree_with_clarabel() {
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    let mut solved = 0;
    for trial in 0..1500 {
        let p = degenerate(&mut rng, 2 + trial % 2);
        let clar = reference(&p);
        let Outcome::Optimal { x, multipliers, .. } = outcome(&p, &[]) else {
            // Rows through x0 always hold there: only the limits can make
            // it infeasible, and clarabel agrees.
            assert_ne!(clar.info.status, SolveStatus::Solved, "trial {trial}");
            continue;
        };
        assert_kkt(&p, &x, &multipliers);
        let y = clar.x.unwrap();
        for (a, b) in x.iter().zip(&y) {
            assert!(
                (a - b).abs() < 1e-3 * (1.0 + b.abs()),
                "trial {trial}: {a} vs {b}"
            );
        }
        // The same from every row taken as warm start.
        let all: Vec<usize> = (0..rows(&p).len()).collect();
        let (z, lambda, _) = optimal(&p, &all);
        assert_kkt(&p, &z, &lambda);
        solved += 1;
    }
    assert!(solved > 1000, "{solved}");
}

#[test]
fn degenerate_rows_through_one_point_are_held_by_a_basis() {
    // In the plane, five rows through (1, 1) (two of them repeated, one a
    // multiple of another), the target (3, 3) beyond all of them: the
    // answer is (1, 1), with at most two rows in the working set.
    let mut p: Program<usize> = Program::new(vec![3.0, 3.0]);
    let rows_ = [
        ([1.0, 0.0], 1.0),
        ([0.0, 1.0], 1.0),
        ([1.0, 1.0], 2.0),
        ([1.0, 1.0], 2.0),
        ([2.0, 2.0], 4.0),
        ([1.0, 2.0], 3.0),
    ];
    for (k, (a, b)) in rows_.iter().enumerate() {
        p.barriers.push(Constraint {
            label: k,
            a: vec![(0, a[0]), (1, a[1])],
            b: *b,
        });
    }
    let (x, lambda, _) = optimal(&p, &[]);
    assert!(
        (x[0] - 1.0).abs() < 1e-12 && (x[1] - 1.0).abs() < 1e-12,
        "{x:?}"
    );
    assert!(lambda.len() <= 2, "{lambda:?}");
    assert_kkt(&p, &x, &lambda);
    // Every warm start, however redundant, gives the same point.
    for warm in [vec![2, 3, 4], vec![0, 1, 2, 3, 4, 5], vec![5, 5, 9, 100]] {
        let (y, lambda, _) = optimal(&p, &warm);
        assert!(
            (y[0] - 1.0).abs() < 1e-12 && (y[1] - 1.0).abs() < 1e-12,
            "{warm:?}: {y:?}"
        );
        assert_kkt(&p, &y, &lambda);
    }
}

#[test]
fn contradictory_rows_are_infeasible_and_zero_rows_are_judged_by_their_side() {
    let row = |a: Vec<(usize, f64)>, b: f64| Constraint { label: 0, a, b };
    // x <= -1 and x >= 1.
    let mut p: Program<usize> = Program::new(vec![0.0]);
    p.barriers = vec![row(vec![(0, 1.0)], -1.0), row(vec![(0, -1.0)], -1.0)];
    assert!(matches!(outcome(&p, &[]), Outcome::Infeasible { .. }));
    // A triangle's three half planes turned outwards, in 2-D: x + y <= -1,
    // -x <= -1, -y <= -1 (a dependent row in a two-row basis).
    let mut p: Program<usize> = Program::new(vec![0.0, 0.0]);
    p.barriers = vec![
        row(vec![(0, 1.0), (1, 1.0)], -1.0),
        row(vec![(0, -1.0)], -1.0),
        row(vec![(1, -1.0)], -1.0),
    ];
    assert!(matches!(outcome(&p, &[]), Outcome::Infeasible { .. }));
    // 0 <= -1 is infeasible; 0 <= 1 holds and binds nothing.
    let mut p: Program<usize> = Program::new(vec![2.0]);
    p.barriers = vec![row(vec![], -1.0)];
    assert!(matches!(outcome(&p, &[]), Outcome::Infeasible { .. }));
    p.barriers = vec![row(vec![], 1.0), row(vec![(0, 1.0)], 1.0)];
    let (x, lambda, _) = optimal(&p, &[0, 1]);
    assert_eq!(x, vec![1.0]);
    assert_eq!(lambda.len(), 1);
}

#[test]
fn warm_starts_right_wrong_and_stale_change_the_work_not_the_answer() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let (mut cold_work, mut warm_work, mut compared) = (0, 0, 0);
    for _ in 0..200 {
        let p = random(&mut rng, 15, 2);
        let Outcome::Optimal {
            x,
            multipliers,
            iterations,
        } = outcome(&p, &[])
        else {
            continue;
        };
        let m = rows(&p).len();
        let right: Vec<usize> = multipliers.iter().map(|&(j, _)| j).collect();
        let wrong: Vec<usize> = (0..m).filter(|j| !right.contains(j)).collect();
        let mixed: Vec<usize> = (0..m).filter(|j| j % 2 == 0).chain([m, m + 7]).collect();
        for warm in [&right, &wrong, &mixed] {
            let (y, lambda, _) = optimal(&p, warm);
            assert_kkt(&p, &y, &lambda);
            for (a, b) in x.iter().zip(&y) {
                assert!((a - b).abs() < 1e-9 * (1.0 + b.abs()));
            }
        }
        // The right set needs no row added or removed.
        assert_eq!(optimal(&p, &right).2, 0);
        // Stale: the last answer's set on the program one tick later (the
        // targets and sides moved a little).
        let mut next = p.clone();
        for t in &mut next.target {
            *t += rng.random_range(-0.02..0.02);
        }
        for r in next.barriers.iter_mut() {
            r.b += rng.random_range(-0.01..0.01);
        }
        let Outcome::Optimal {
            iterations: cold, ..
        } = outcome(&next, &[])
        else {
            continue;
        };
        let (y, lambda, warm) = optimal(&next, &right);
        assert_kkt(&next, &y, &lambda);
        cold_work += cold;
        warm_work += warm;
        compared += 1;
        let _ = iterations;
    }
    assert!(compared > 100, "{compared}");
    // A stale start from the last tick saves most of the cold start's work.
    assert!(
        warm_work * 3 < cold_work,
        "warm {warm_work} against cold {cold_work}"
    );
}

#[test]
fn the_cap_and_the_deadline_stop_a_solve_and_say_so() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let p = loop {
        let p = random(&mut rng, 20, 2);
        let (_, l, it) = optimal(&p, &[]);
        if it > 5 && !l.is_empty() {
            break p;
        }
    };
    assert!(matches!(
        solve(
            &p.weights,
            &p.target,
            &rows(&p),
            &[],
            10.0,
            &Deadline::never()
        ),
        Outcome::Stopped { .. }
    ));
    let past = Deadline::after(std::time::Duration::ZERO);
    assert!(matches!(
        solve(&p.weights, &p.target, &rows(&p), &[], cap(&p), &past),
        Outcome::Stopped { .. }
    ));
}

#[test]
fn the_filter_program_says_which_method_answered() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let p = random(&mut rng, 10, 2);
    let a = qp::solve(&p, &Settings::default(), &Deadline::never());
    let c = reference(&p);
    assert_eq!(a.info.solver, Solver::ActiveSet);
    assert_eq!(c.info.solver, Solver::Clarabel);
    let (x, y) = (a.x.unwrap(), c.x.unwrap());
    for (a, b) in x.iter().zip(&y) {
        assert!((a - b).abs() < 1e-6);
    }
    // A ball is a cone: clarabel answers.
    let mut b = p.clone();
    b.balls.push(qp::Ball {
        label: 999,
        first: 0,
        len: 2,
        radius: 0.5,
    });
    assert_eq!(
        qp::solve(&b, &Settings::default(), &Deadline::never())
            .info
            .solver,
        Solver::Clarabel
    );
    // The active set's multipliers are clarabel's.
    for (l, v) in &a.multipliers {
        let w = c
            .multipliers
            .iter()
            .find(|(k, _)| k == l)
            .map_or(0.0, |x| x.1);
        assert!(
            (v - w).abs() < 1e-5 * (1.0 + v.abs()),
            "row {l:?}: {v} vs {w}"
        );
    }
}

/// KKT residuals of a filter's answer, its multipliers given by key.
fn kkt_keyed<L: Copy + Eq + std::hash::Hash>(
    p: &Program<L>,
    x: &[f64],
    multipliers: &[((L, u32), f64)],
) -> [f64; 4] {
    let keys = qp::keys(p);
    let lambda: Vec<(usize, f64)> = multipliers
        .iter()
        .map(|(k, l)| {
            (
                keys.iter()
                    .position(|j| j == k)
                    .expect("a key of the program"),
                *l,
            )
        })
        .collect();
    let relabel = |r: &Constraint<L>| Constraint {
        label: 0usize,
        a: r.a.clone(),
        b: r.b,
    };
    let q = Program {
        weights: p.weights.clone(),
        target: p.target.clone(),
        barriers: p.barriers.iter().map(relabel).collect(),
        limits: p.limits.iter().map(relabel).collect(),
        balls: Vec::new(),
    };
    kkt(&q, x, &lambda)
}

#[test]
fn every_models_linear_filter_is_answered_by_the_active_set_as_by_clarabel() {
    use connctl::optimize::rows::{Row, SpeedNorm};
    use connctl::optimize::unicycle::{Unicycle, Wheels};
    use connctl::workloads::qp_instance;
    let never = Deadline::never();
    let settings = Settings::default();
    let mut programs: Vec<(String, Program<Row>)> = Vec::new();
    for seed in 0..8u64 {
        let n = [10, 30, 60][seed as usize % 3];
        let mut team = qp_instance(n, seed).team();
        team.speed_norm = SpeedNorm::Box;
        programs.push((format!("2-D box n = {n}"), team.rows(&never, true).program));
        let mut space = team.clone();
        space.dim = 3;
        for (i, x) in space.positions.iter_mut().enumerate() {
            x[2] = 0.05 * (i % 5) as f64;
            space.nominal[i][2] = 0.1 * ((i % 3) as f64 - 1.0);
        }
        if n <= 30 {
            programs.push((format!("3-D box n = {n}"), space.rows(&never, true).program));
        }
        let poses: Vec<[f64; 3]> = team
            .positions
            .iter()
            .enumerate()
            .map(|(i, x)| [x[0], x[1], 0.9 * i as f64])
            .collect();
        let vw: Vec<[f64; 2]> = (0..n).map(|i| [0.2, 2.0 - 0.1 * i as f64]).collect();
        let uni = Unicycle {
            wheels: Some(Wheels::ROBOTARIUM),
            ..Unicycle::default()
        };
        let (_, rows) = uni.program(&team, &poses, &vw, &never);
        programs.push((format!("unicycle n = {n}"), rows.program));
    }
    for (name, p) in &programs {
        let cols = p.target.len();
        let c = qp::solve_by_clarabel(p, &settings, &never);
        assert_eq!(c.info.status, SolveStatus::Solved, "{name}");
        let y = c.x.unwrap();
        // Cold, the active set takes the small programs; warm (from
        // clarabel's own multipliers), every one up to 160 columns.
        let cold = qp::solve(p, &settings, &never);
        let small = cols <= qp::ACTIVE_SET_COLD_MAX_COLS;
        let expect = if small {
            Solver::ActiveSet
        } else {
            Solver::Clarabel
        };
        assert_eq!(cold.info.solver, expect, "{name}");
        let w: Vec<_> = c.multipliers.iter().map(|m| m.0).collect();
        let warm = qp::solve_from(p, &w, &settings, &never);
        assert_eq!(warm.info.solver, Solver::ActiveSet, "{name}");
        for a in [cold, warm]
            .into_iter()
            .filter(|a| a.info.solver == Solver::ActiveSet)
        {
            let x = a.x.unwrap();
            let r = kkt_keyed(p, &x, &a.multipliers);
            assert!(r.iter().all(|&v| v < 1e-9), "{name}: KKT {r:?}");
            for (u, v) in x.iter().zip(&y) {
                assert!((u - v).abs() < 1e-4 * (1.0 + v.abs()), "{name}: {u} vs {v}");
            }
        }
    }
    // A double integrator's acceleration limit is a cone: clarabel answers.
    use connctl::optimize::double_integrator::{DoubleIntegrators, SecondOrder};
    let team = qp_instance(10, 1).team();
    let di = DoubleIntegrators {
        velocities: team.nominal.clone(),
        team,
        a_max: vec![1.0; 10],
        v_max: Some(0.3),
        form: SecondOrder::Braking,
    };
    assert_eq!(di.solve(&settings, &never).info.solver, Solver::Clarabel);
}

/// One `control/step` of a 40-agent crowd under a box speed limit.
fn crowd_step(state: Option<&serde_json::Value>) -> serde_json::Value {
    let p = connctl::workloads::qp_instance(40, 9);
    let mut body = serde_json::json!({
        "law": {"kind": "goal", "gain": 1.0},
        "positions": p.positions,
        "goal": [10.0, 10.0],
        "u_max": 0.2,
        "filter": {"speed_norm": "box"},
        "obstacles": p.obstacles.iter().map(|o| serde_json::json!({"center": o.center, "radius": o.radius})).collect::<Vec<_>>(),
    });
    if let Some(s) = state {
        body["state"] = s.clone();
    }
    connctl::app::handle(
        "/v1/control/step",
        body.to_string().as_bytes(),
        &connctl::config::Config::default(),
        &Deadline::never(),
    )
    .unwrap()
    .expect("a 200")
}

/// The largest entry-wise difference of two answers' control rows.
fn largest_difference(a: &serde_json::Value, b: &serde_json::Value) -> f64 {
    let rows =
        |v: &serde_json::Value| -> Vec<Vec<f64>> { serde_json::from_value(v.clone()).unwrap() };
    let (a, b) = (rows(a), rows(b));
    assert_eq!(a.len(), b.len());
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .fold(0.0, |m, (u, v)| m.max((u - v).abs()))
}

#[test]
fn a_steps_state_carries_the_active_rows_and_the_next_step_starts_from_them() {
    // 80 columns: cold, clarabel answers; warm from the state, the active set.
    let first = crowd_step(None);
    assert_eq!(first["diagnostics"]["qp"]["method"], "clarabel");
    let names = first["state"]["filter"]
        .as_array()
        .expect("the active rows");
    assert!(!names.is_empty());
    let again = crowd_step(Some(&first["state"]));
    assert_eq!(
        again["diagnostics"]["qp"]["method"], "active_set",
        "{}",
        again["diagnostics"]["qp"]
    );
    let d = largest_difference(&first["controls"], &again["controls"]);
    assert!(d < 1e-4, "{d}");
    // From the active set's own rows, the same program needs no row added
    // or removed, and gives the same answer to rounding.
    let third = crowd_step(Some(&again["state"]));
    assert_eq!(third["diagnostics"]["qp"]["iterations"], 0);
    assert_eq!(third["state"]["filter"], again["state"]["filter"]);
    let d = largest_difference(&again["controls"], &third["controls"]);
    assert!(d < 1e-12, "{d}");
}
