//! The safe-velocity QP: constraints hold, pruning is exact, infeasibility is honest.

use connctl::deadline::Deadline;
use connctl::optimize::rows::{Barrier, Row, SpeedNorm};
use connctl::optimize::{Settings, SolveStatus};
use connctl::workloads::planar::{
    max_violation, pruning_radius, solve, Obstacle, Problem, Workspace,
};
use rand::{Rng, SeedableRng};

fn random_problem(n: usize, seed: u64, norm: SpeedNorm) -> Problem {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let side = (n as f64).sqrt() * 0.4;
    let mut positions: Vec<[f64; 2]> = Vec::new();
    while positions.len() < n {
        let p = [rng.random_range(0.0..side), rng.random_range(0.0..side)];
        if positions
            .iter()
            .all(|q| (p[0] - q[0]).hypot(p[1] - q[1]) > 0.2)
        {
            positions.push(p);
        }
    }
    // Nominal velocities towards the centre: agents push into each other.
    let c = side / 2.0;
    let nominal = positions
        .iter()
        .map(|p| [(c - p[0]) * 2.0, (c - p[1]) * 2.0])
        .collect();
    Problem {
        positions,
        nominal,
        safety_distance: 0.15,
        gamma: 100.0,
        barrier: Barrier::Cubic,
        obstacles: vec![Obstacle {
            center: [c, c],
            radius: 0.05,
        }],
        u_max: Some(0.2),
        speed_norm: norm,
        workspace: Some(Workspace {
            min: [-0.5, -0.5],
            max: [side + 0.5, side + 0.5],
        }),
        ..Default::default()
    }
}

fn all_rows(p: &Problem) -> Problem {
    Problem {
        u_max: None,
        ..p.clone()
    }
}

#[test]
fn every_constraint_holds_and_speeds_are_bounded() {
    for (seed, norm) in [
        (1, SpeedNorm::Euclidean),
        (2, SpeedNorm::Box),
        (3, SpeedNorm::Euclidean),
    ] {
        let p = random_problem(30, seed, norm);
        let out = solve(&p, &Settings::default(), &Deadline::never());
        assert_eq!(out.info.status, SolveStatus::Solved, "seed {seed}");
        let u = out.controls.unwrap();
        assert!(max_violation(&all_rows(&p), &u) <= 1e-6, "seed {seed}");
        for ui in &u {
            let s = match norm {
                SpeedNorm::Euclidean => ui[0].hypot(ui[1]),
                SpeedNorm::Box => ui[0].abs().max(ui[1].abs()),
            };
            assert!(s <= 0.2 + 1e-6);
        }
        assert!(
            !out.active.is_empty(),
            "agents pushed together must meet some constraint"
        );
    }
}

#[test]
fn pruned_qp_has_the_all_pairs_optimum() {
    for seed in 0..6 {
        let p = random_problem(25, 10 + seed, SpeedNorm::Euclidean);
        let pruned = solve(&p, &Settings::default(), &Deadline::never());
        let unpruned = connctl::workloads::planar::solve_all_pairs(&p, &Settings::default());
        let (a, b) = (pruned.controls.unwrap(), unpruned.controls.unwrap());
        let diff = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x[0] - y[0]).abs().max((x[1] - y[1]).abs()))
            .fold(0.0, f64::max);
        assert!(diff < 1e-5, "seed {seed}: controls differ by {diff}");
        assert!(pruned.pairs_considered < unpruned.pairs_considered);
    }
}

#[test]
fn unconstrained_agents_keep_their_nominal_velocity() {
    let p = Problem {
        positions: vec![[0.0, 0.0], [5.0, 0.0]],
        nominal: vec![[0.1, 0.0], [0.0, 0.1]],
        u_max: Some(0.2),
        ..Default::default()
    };
    let out = solve(&p, &Settings::default(), &Deadline::never());
    let u = out.controls.unwrap();
    assert!((u[0][0] - 0.1).abs() < 1e-7 && (u[1][1] - 0.1).abs() < 1e-7);
    assert!(out.objective.unwrap() < 1e-12);
}

#[test]
fn head_on_pair_is_slowed_symmetrically() {
    // Closed form: linear barrier, agents 0.5 apart, D = 0.15, gamma = 1: the
    // pair row is 2 d (u_1 - u_0) >= ... i.e. closing speed <= gamma h / (2 d).
    let d: f64 = 0.5;
    let p = Problem {
        positions: vec![[0.0, 0.0], [d, 0.0]],
        nominal: vec![[1.0, 0.0], [-1.0, 0.0]],
        gamma: 1.0,
        barrier: Barrier::Linear,
        ..Default::default()
    };
    let out = solve(&p, &Settings::default(), &Deadline::never());
    let u = out.controls.unwrap();
    let closing = u[0][0] - u[1][0];
    let allowed = (d * d - 0.15 * 0.15) / (2.0 * d);
    assert!((closing - allowed).abs() < 1e-7, "{closing} vs {allowed}");
    assert!((u[0][0] + u[1][0]).abs() < 1e-8, "symmetric");
    assert_eq!(out.active, vec![Row::Pair(0, 1)]);
}

#[test]
fn agents_closer_than_the_safety_distance_get_an_honest_relaxation() {
    let p = Problem {
        // The barrier asks for a separation rate of 0.008 m/s; the speed limit allows 0.002.
        positions: vec![[0.0, 0.0], [0.05, 0.0]],
        nominal: vec![[0.0, 0.0], [0.0, 0.0]],
        u_max: Some(0.001),
        ..Default::default()
    };
    let out = solve(&p, &Settings::default(), &Deadline::never());
    assert_eq!(out.info.status, SolveStatus::InfeasibleRelaxed);
    let u = out.controls.unwrap();
    // They separate as fast as allowed, and the slack is the remaining violation.
    assert!(u[0][0] < 0.0 && u[1][0] > 0.0);
    let (row, slack) = out.slacks[0];
    assert_eq!(row, Row::Pair(0, 1));
    let x = -0.05;
    let lhs = -2.0 * x * (u[0][0] - u[1][0]);
    let rhs = 100.0 * (0.05f64 * 0.05 - 0.15 * 0.15).powi(3);
    assert!(
        (lhs - rhs - slack).abs() < 1e-6 * (1.0 + slack),
        "slack {slack} vs violation {}",
        lhs - rhs
    );
}

#[test]
fn agent_inside_an_obstacle_is_relaxed_not_zeroed() {
    let p = Problem {
        positions: vec![[0.0, 0.0]],
        nominal: vec![[0.1, 0.0]],
        obstacles: vec![Obstacle {
            center: [0.02, 0.0],
            radius: 0.1,
        }],
        // The barrier asks for u_x <= -0.069 m/s; the speed limit allows 0.05.
        u_max: Some(0.05),
        ..Default::default()
    };
    let out = solve(&p, &Settings::default(), &Deadline::never());
    assert_eq!(out.info.status, SolveStatus::InfeasibleRelaxed);
    let u = out.controls.unwrap();
    assert!(u[0][0] < 0.0, "it backs out of the obstacle: {u:?}");
    assert!(matches!(
        out.slacks[0].0,
        Row::Obstacle {
            agent: 0,
            obstacle: 0
        }
    ));
}

#[test]
fn kept_edges_and_lambda2_barrier_hold() {
    let p = Problem {
        positions: vec![[0.0, 0.0], [0.8, 0.0], [1.6, 0.0]],
        nominal: vec![[-1.0, 0.0], [0.0, 0.0], [1.0, 0.0]],
        u_max: Some(1.0),
        keep_edges: vec![[0, 1], [1, 2]],
        range: Some(1.0),
        min_lambda2: Some(0.05),
        barrier: Barrier::Linear,
        gamma: 1.0,
        ..Default::default()
    };
    let out = solve(&p, &Settings::default(), &Deadline::never());
    assert_eq!(out.info.status, SolveStatus::Solved);
    let u = out.controls.unwrap();
    assert!(max_violation(&p, &u) <= 1e-7);
    assert!(out.lambda2.unwrap() > 0.05);
    assert!(
        u[0][0] > -1.0 && u[2][0] < 1.0,
        "nominal spreading is slowed: {u:?}"
    );
}

#[test]
fn pruning_radius_is_where_the_row_stops_binding() {
    let p = Problem {
        u_max: Some(0.2),
        ..Default::default()
    };
    let r = pruning_radius(&p, 0.2);
    let f = |d: f64| 100.0 * (d * d - 0.0225f64).powi(3) - 2.0 * d * 0.4;
    assert!(f(r) >= 0.0 && f(r * (1.0 - 1e-9)) < 1e-12);
}

#[test]
fn the_box_norms_pruning_radius_is_at_its_diagonal_speed() {
    // |u_i|_inf <= u_max lets an agent move at sqrt(2) u_max along a
    // diagonal, so two agents close at up to 2 sqrt(2) u_max.
    let p = Problem {
        u_max: Some(0.2),
        speed_norm: SpeedNorm::Box,
        ..Default::default()
    };
    let r = pruning_radius(&p, 0.2);
    let v = 2.0 * 2f64.sqrt() * 0.2;
    let f = |d: f64| 100.0 * (d * d - 0.0225f64).powi(3) - 2.0 * d * v;
    assert!(f(r) >= 0.0 && f(r * (1.0 - 1e-9)) < 1e-12, "{r}");
}

#[test]
fn the_duality_gap_certifies_each_optimum() {
    for (seed, norm) in [
        (21, SpeedNorm::Euclidean),
        (22, SpeedNorm::Box),
        (23, SpeedNorm::Euclidean),
    ] {
        let p = random_problem(40, seed, norm);
        let out = solve(&p, &Settings::default(), &Deadline::never());
        assert_eq!(out.info.status, SolveStatus::Solved, "seed {seed}");
        // clarabel minimises ½||u||² - u_nom·u = ½||u - u_nom||² - ½||u_nom||².
        let half_nominal: f64 = p
            .nominal
            .iter()
            .map(|v| v[0] * v[0] + v[1] * v[1])
            .sum::<f64>()
            / 2.0;
        let primal = out.objective.unwrap() / 2.0 - half_nominal;
        let scale = 1.0 + primal.abs();
        assert!(
            (primal - out.info.objective).abs() <= 1e-7 * scale,
            "seed {seed}: the reported objective is not the controls' cost"
        );
        // Weak duality: a zero gap certifies that no feasible control does better.
        let gap = (out.info.objective - out.info.objective_dual).abs();
        assert!(gap <= 1e-6 * scale, "seed {seed}: duality gap {gap}");
    }
}

#[test]
fn the_linear_barriers_cutoff_is_its_closed_form_at_every_gain() {
    // gamma (d^2 - d0^2) = 2 d v has the root d = (v + sqrt(v^2 + gamma^2 d0^2)) / gamma,
    // v = 2 u_max: from a centimetre to a million kilometres.
    use connctl::optimize::rows::cutoff;
    let (d0, u): (f64, f64) = (0.15, 0.5);
    for gamma in [1e-9f64, 1e-3, 1.0, 100.0, 1e4] {
        let v = 2.0 * u;
        let exact = (v + (v * v + gamma * gamma * d0 * d0).sqrt()) / gamma;
        let r = cutoff(d0, gamma, Barrier::Linear, u, SpeedNorm::Euclidean);
        assert!(
            (r - exact).abs() <= 1e-12 * exact,
            "gamma {gamma}: {r} vs {exact}"
        );
    }
}
