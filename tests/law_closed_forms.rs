//! One closed-form step per law, at non-default parameters, against the
//! formulas of `shared/design/laws.md` written out here (never the code's own
//! helpers): each test would fail if a gain, a margin, a band or a sign in
//! the law's implementation moved.

use connctl::control::filter::Filter;
use connctl::control::laws::{
    ConnectivityPotential, Consensus, CyclicPursuit, EdgeTension, FormationDisplacement,
    FormationDistance, Goal, HybridLinks, Lambda2Barrier, Lambda2Max, ObstacleRepulsion, Sum,
    TangentCone,
};
use connctl::control::{
    Controller, Event, Falloff, GoalMode, GraphRule, Law, LawState, PotentialVariant, Scene,
};
use connctl::deadline::Deadline;
use connctl::graph::{Graph, GraphLimits};
use connctl::optimize::rows::Barrier;
use nalgebra::{DMatrix, SymmetricEigen};

mod planar;
use planar::{lift, obstacle, p3, planar, P2};

const TOL: f64 = 1e-9;

fn controls(law: impl Into<Law>, scene: Scene, x: &[P2]) -> Vec<P2> {
    step(law, scene, x, LawState::default()).0
}

fn step(
    law: impl Into<Law>,
    scene: Scene,
    x: &[P2],
    state: LawState,
) -> (Vec<P2>, Vec<Event>, LawState) {
    let ctrl = Controller::new(law.into(), scene, x.len()).expect("a valid law");
    let s = ctrl
        .step(&lift(x), state, 0.05, &Deadline::never())
        .expect("a step");
    (planar(&s.eval.u.expect("controls")), s.events, s.state)
}

fn close(a: &[P2], b: &[P2], tol: f64) {
    assert_eq!(a.len(), b.len());
    for (i, (p, q)) in a.iter().zip(b).enumerate() {
        for k in 0..2 {
            assert!(
                (p[k] - q[k]).abs() <= tol * (1.0 + q[k].abs()),
                "agent {i}: {p:?} vs {q:?}"
            );
        }
    }
}

fn sub(a: P2, b: P2) -> P2 {
    [a[0] - b[0], a[1] - b[1]]
}

fn norm(a: P2) -> f64 {
    a[0].hypot(a[1])
}

fn edges_scene(n: usize, edges: &[[usize; 2]], weights: Option<Vec<f64>>, directed: bool) -> Scene {
    let g = Graph::new(
        n,
        edges.to_vec(),
        weights,
        directed,
        &GraphLimits::UNLIMITED,
    )
    .unwrap();
    Scene {
        graph: GraphRule::Edges(g),
        ..Scene::default()
    }
}

fn x5() -> Vec<P2> {
    vec![[0.0, 0.0], [1.0, 0.2], [1.7, 1.1], [0.4, 1.5], [-0.6, 0.8]]
}

#[test]
fn consensus_is_minus_k_l_x() {
    let (x, k) = (x5(), 0.7);
    let edges = [[0, 1], [1, 2], [2, 3], [3, 4], [4, 0], [1, 3]];
    let w = vec![1.0, 2.0, 0.5, 1.5, 1.0, 3.0];
    let n = x.len();
    // L = B^T W B from the incidence matrix, built here.
    let mut b = DMatrix::zeros(edges.len(), n);
    for (e, &[i, j]) in edges.iter().enumerate() {
        b[(e, i)] = 1.0;
        b[(e, j)] = -1.0;
    }
    let l = b.transpose() * DMatrix::from_diagonal(&nalgebra::DVector::from_vec(w.clone())) * b;
    let expect: Vec<P2> = (0..n)
        .map(|i| {
            let mut u = [0.0; 2];
            for j in 0..n {
                u[0] -= k * l[(i, j)] * x[j][0];
                u[1] -= k * l[(i, j)] * x[j][1];
            }
            u
        })
        .collect();
    let got = controls(
        Consensus { gain: k },
        edges_scene(n, &edges, Some(w), false),
        &x,
    );
    close(&got, &expect, TOL);
}

#[test]
fn cyclic_pursuit_chases_the_next_agent() {
    let (x, k) = (x5(), 1.3);
    let n = x.len();
    let expect: Vec<P2> = (0..n)
        .map(|i| {
            let d = sub(x[(i + 1) % n], x[i]);
            [k * d[0], k * d[1]]
        })
        .collect();
    close(
        &controls(CyclicPursuit { gain: k }, Scene::default(), &x),
        &expect,
        TOL,
    );
}

#[test]
fn displacement_formation_is_the_error_laplacian() {
    let (x, k) = (x5(), 0.4);
    let f: Vec<P2> = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [-0.5, 0.5]];
    let edges = [[0, 1], [1, 2], [2, 3], [3, 4], [0, 3]];
    let mut expect = vec![[0.0; 2]; 5];
    for &[i, j] in &edges {
        let e = sub(sub(x[i], x[j]), sub(f[i], f[j]));
        for c in 0..2 {
            expect[i][c] -= k * e[c];
            expect[j][c] += k * e[c];
        }
    }
    let mut scene = edges_scene(5, &edges, None, false);
    scene.formation = Some(lift(&f));
    close(
        &controls(FormationDisplacement { gain: k }, scene, &x),
        &expect,
        TOL,
    );
}

#[test]
fn distance_formation_is_the_squared_distance_error() {
    let (x, k) = (x5(), 0.3);
    let f: Vec<P2> = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [-0.5, 0.5]];
    let edges = [[0, 1], [1, 2], [2, 3], [3, 4], [0, 3], [0, 2], [1, 3]];
    let mut expect = vec![[0.0; 2]; 5];
    for &[i, j] in &edges {
        let xij = sub(x[i], x[j]);
        let e = norm(xij).powi(2) - norm(sub(f[i], f[j])).powi(2);
        for c in 0..2 {
            expect[i][c] -= k * e * xij[c];
            expect[j][c] += k * e * xij[c];
        }
    }
    let mut scene = edges_scene(5, &edges, None, false);
    scene.formation = Some(lift(&f));
    close(
        &controls(FormationDistance { gain: k }, scene, &x),
        &expect,
        TOL,
    );
}

#[test]
fn goal_terms_in_every_mode_and_their_saturation() {
    let (x, g) = (x5(), [2.0, -1.0]);
    let scene = Scene {
        goal: Some(p3(g)),
        ..Scene::default()
    };
    let k = 0.6;
    let all: Vec<P2> = x
        .iter()
        .map(|&p| [k * (g[0] - p[0]), k * (g[1] - p[1])])
        .collect();
    close(
        &controls(Goal::with_mode(k, GoalMode::All), scene.clone(), &x),
        &all,
        TOL,
    );
    let mut leader = vec![[0.0; 2]; 5];
    leader[2] = all[2];
    close(
        &controls(Goal::with_mode(k, GoalMode::Leader(2)), scene.clone(), &x),
        &leader,
        TOL,
    );
    let c = [
        x.iter().map(|p| p[0]).sum::<f64>() / 5.0,
        x.iter().map(|p| p[1]).sum::<f64>() / 5.0,
    ];
    let centroid = vec![[k * (g[0] - c[0]), k * (g[1] - c[1])]; 5];
    close(
        &controls(Goal::with_mode(k, GoalMode::Centroid), scene.clone(), &x),
        &centroid,
        TOL,
    );
    let (k2, d) = (2.0, 0.5);
    let reach: Vec<P2> = x
        .iter()
        .map(|&p| {
            let e = norm(sub(p, g)).powi(2) - d * d;
            [k2 * e * (g[0] - p[0]), k2 * e * (g[1] - p[1])]
        })
        .collect();
    close(
        &controls(Goal::with_mode(k2, GoalMode::Reach(d)), scene.clone(), &x),
        &reach,
        TOL,
    );
    // The speed limit scales each agent's control into it, keeping its direction.
    let u_max = 0.35;
    let limited: Vec<P2> = all
        .iter()
        .map(|&u| {
            let s = (u_max / norm(u)).min(1.0);
            [u[0] * s, u[1] * s]
        })
        .collect();
    let scene = Scene {
        u_max: Some(u_max),
        ..scene
    };
    let got = controls(Goal::with_mode(k, GoalMode::All), scene, &x);
    close(&got, &limited, 1e-12);
    assert!(got.iter().all(|&u| norm(u) <= u_max));
}

#[test]
fn repulsion_acts_within_its_influence_with_either_falloff() {
    let o = obstacle([0.0, 0.0], 0.4);
    let scene = Scene {
        obstacles: vec![o],
        ..Scene::default()
    };
    let (k, reach) = (0.8, 0.3);
    // Inside the reach (0.4 + 0.3), just outside, and far.
    let x: Vec<P2> = vec![[0.5, 0.2], [0.0, -0.69], [0.0, 0.71], [3.0, 3.0]];
    for falloff in [Falloff::Inverse, Falloff::InverseSquare] {
        let expect: Vec<P2> = x
            .iter()
            .map(|&p| {
                let r = norm(p);
                if r > o.radius + reach {
                    return [0.0, 0.0];
                }
                let denom = match falloff {
                    Falloff::Inverse => r,
                    Falloff::InverseSquare => r * r,
                };
                [k * p[0] / denom, k * p[1] / denom]
            })
            .collect();
        assert!(expect[1] != [0.0, 0.0] && expect[2] == [0.0, 0.0]);
        let law = ObstacleRepulsion {
            gain: k,
            influence: reach,
            falloff,
        };
        close(&controls(law, scene.clone(), &x), &expect, TOL);
    }
}

#[test]
fn tangent_cone_removes_the_inward_part_only_inside_its_band() {
    let o = obstacle([0.0, 0.0], 0.5);
    let g = [-5.0, 0.3];
    let scene = Scene {
        goal: Some(p3(g)),
        obstacles: vec![o],
        ..Scene::default()
    };
    let band = 0.25;
    // Inside the band (0.5 .. 0.75), just outside it, and inside but moving away.
    let x: Vec<P2> = vec![[0.7, 0.1], [0.0, 0.76], [-0.6, 0.0]];
    let k = 0.9;
    let expect: Vec<P2> = x
        .iter()
        .map(|&p| {
            let u = [k * (g[0] - p[0]), k * (g[1] - p[1])];
            let r = norm(p);
            let n = [p[0] / r, p[1] / r];
            let radial = u[0] * n[0] + u[1] * n[1];
            if r <= o.radius + band && radial < 0.0 {
                [u[0] - radial * n[0], u[1] - radial * n[1]]
            } else {
                u
            }
        })
        .collect();
    let law = TangentCone {
        nominal: Box::new(Goal::with_mode(k, GoalMode::All).into()),
        band,
    };
    let got = controls(law, scene, &x);
    close(&got, &expect, TOL);
    // The projected agent keeps no inward component.
    assert!((got[0][0] * x[0][0] + got[0][1] * x[0][1]).abs() < 1e-12);
}

/// Only an inward control is projected (and counted): one exactly tangent
/// to the boundary, radial part 0, is left alone, as is an outward one.
#[test]
fn tangent_cone_counts_only_inward_controls() {
    use connctl::control::task::tangent_cone;
    let o = obstacle([0.0, 0.0], 1.0);
    let x = lift(&[[1.05, 0.0], [0.0, 1.1], [-1.02, 0.0]]);
    let mut u = lift(&[[0.0, 0.3], [0.2, 0.5], [0.4, -0.1]]);
    let before = u.clone();
    let count = tangent_cone(&x, &[o], 0.2, &mut u);
    // Agent 0 moves along the boundary, agent 1 away; agent 2 inward.
    assert_eq!(count, 1);
    assert_eq!(u[0], before[0]);
    assert_eq!(u[1], before[1]);
    assert_eq!(u[2], [0.0, -0.1, 0.0]);
}

/// The smooth proximity weight of laws.md: exp((R^2 - d^2)^2 / sigma) - 1,
/// sigma = R^4 / ln 2, zero beyond R.
fn smooth(d2: f64, r: f64) -> f64 {
    let r2 = r * r;
    if d2 >= r2 {
        return 0.0;
    }
    let sigma = r2 * r2 / std::f64::consts::LN_2;
    ((r2 - d2).powi(2) / sigma).exp() - 1.0
}

fn laplacian(n: usize, w: impl Fn(usize, usize) -> f64) -> DMatrix<f64> {
    let mut l = DMatrix::zeros(n, n);
    for i in 0..n {
        for j in i + 1..n {
            let a = w(i, j);
            l[(i, j)] -= a;
            l[(j, i)] -= a;
            l[(i, i)] += a;
            l[(j, j)] += a;
        }
    }
    l
}

fn eigenvalues(l: DMatrix<f64>) -> Vec<f64> {
    let mut v: Vec<f64> = SymmetricEigen::new(l).eigenvalues.iter().copied().collect();
    v.sort_by(f64::total_cmp);
    v
}

fn smooth_lambda2(x: &[P2], r: f64) -> f64 {
    eigenvalues(laplacian(x.len(), |i, j| {
        smooth(norm(sub(x[i], x[j])).powi(2), r)
    }))[1]
}

/// Central differences of a scalar function of positions.
fn grad(f: &dyn Fn(&[P2]) -> f64, x: &[P2], h: f64) -> Vec<P2> {
    let mut out = vec![[0.0; 2]; x.len()];
    for i in 0..x.len() {
        for c in 0..2 {
            let (mut a, mut b) = (x.to_vec(), x.to_vec());
            a[i][c] += h;
            b[i][c] -= h;
            out[i][c] = (f(&a) - f(&b)) / (2.0 * h);
        }
    }
    out
}

#[test]
fn edge_tension_is_minus_k_grad_of_the_tension_potential() {
    let x: Vec<P2> = vec![[0.0, 0.0], [0.6, 0.1], [1.1, 0.5], [0.3, 0.7]];
    let (delta, k) = (1.2, 0.4);
    let law = EdgeTension {
        delta,
        epsilon: 0.15,
        gain: k,
        formation: false,
    };
    let (u, _, state) = step(law, Scene::default(), &x, LawState::default());
    let links = state.links.clone().unwrap();
    // Initial links: every pair within delta - epsilon.
    for i in 0..4 {
        for j in i + 1..4 {
            assert_eq!(
                links.contains(&[i, j]),
                norm(sub(x[i], x[j])) <= delta - 0.15
            );
        }
    }
    // V = sum over links of d^2 / (delta - d) (Ji & Egerstedt).
    let v = |y: &[P2]| {
        links
            .iter()
            .map(|&[i, j]| {
                let d = norm(sub(y[i], y[j]));
                d * d / (delta - d)
            })
            .sum::<f64>()
    };
    let expect: Vec<P2> = grad(&v, &x, 1e-6)
        .iter()
        .map(|g| [-k * g[0], -k * g[1]])
        .collect();
    close(&u, &expect, 1e-6);
}

#[test]
fn hybrid_links_potential_gradient_and_link_events() {
    let (r, add, k) = (1.0, 0.7, 1.7);
    // A chain 0-1-2 and a stretched closing link 0-2 (longer than the add
    // radius, within range): its deletion keeps the graph connected.
    let x: Vec<P2> = vec![[0.0, 0.0], [0.55, 0.45], [0.9, 0.0]];
    let law = HybridLinks {
        range: Some(r),
        add_radius: Some(add),
        gain: k,
        nominal: None,
    };
    let state = LawState {
        links: Some(vec![[0, 1], [0, 2]]),
        estimator: None,
        filter: None,
    };
    let (u, events, after) = step(law.clone(), Scene::default(), &x, state);
    // Pair 1-2 is within the add radius and not a link: added. Link 0-2 is
    // longer than r and its removal keeps 0-1-2 connected: deleted.
    assert!(events.contains(&Event::Added([1, 2])), "{events:?}");
    assert!(events.contains(&Event::Deleted([0, 2])), "{events:?}");
    let links = after.links.clone().unwrap();
    assert_eq!(links, vec![[0, 1], [1, 2]]);
    // psi = s^2 / (R^2 - d^2), s = max(d^2 - r^2, 0), on the kept links.
    let v = |y: &[P2]| {
        links
            .iter()
            .map(|&[i, j]| {
                let d2 = norm(sub(y[i], y[j])).powi(2);
                let s = (d2 - add * add).max(0.0);
                s * s / (r * r - d2)
            })
            .sum::<f64>()
    };
    let expect: Vec<P2> = grad(&v, &x, 1e-6)
        .iter()
        .map(|g| [-k * g[0], -k * g[1]])
        .collect();
    close(&u, &expect, 1e-6);
    assert!(
        u.iter().any(|p| norm(*p) > 1e-3),
        "the 0-1 link is stretched: a pull"
    );
    // A deletion that would disconnect is denied: 0-2 is the only link to 2.
    let (_, events, after) = step(
        law,
        Scene::default(),
        &[[0.0, 0.0], [0.3, 0.0], [-0.85, 0.0]],
        LawState {
            links: Some(vec![[0, 1], [0, 2]]),
            estimator: None,
            filter: None,
        },
    );
    assert!(
        events.iter().any(|e| matches!(e, Event::Denied([0, 2], _))),
        "{events:?}"
    );
    assert!(after.links.unwrap().contains(&[0, 2]));
}

#[test]
fn connectivity_potential_is_minus_k_grad_phi_plus_the_nominal() {
    let x: Vec<P2> = vec![[0.0, 0.0], [0.5, 0.2], [0.9, 0.6], [0.3, 0.8]];
    let (r, k, kg, g) = (1.2, 0.07, 0.3, [1.0, 1.0]);
    let scene = Scene {
        goal: Some(p3(g)),
        ..Scene::default()
    };
    let n = x.len();
    for variant in [PotentialVariant::Determinant, PotentialVariant::Lambda2] {
        // phi = 1 / det(P^T L P) = 1 / (product of the nonzero eigenvalues),
        // or 1 / lambda_2, on the smooth weights.
        let phi = |y: &[P2]| {
            let ev = eigenvalues(laplacian(n, |i, j| {
                smooth(norm(sub(y[i], y[j])).powi(2), r)
            }));
            match variant {
                PotentialVariant::Determinant => 1.0 / ev[1..].iter().product::<f64>(),
                PotentialVariant::Lambda2 => 1.0 / ev[1],
            }
        };
        let gp = grad(&phi, &x, 1e-6);
        let expect: Vec<P2> = x
            .iter()
            .zip(&gp)
            .map(|(p, d)| [kg * (g[0] - p[0]) - k * d[0], kg * (g[1] - p[1]) - k * d[1]])
            .collect();
        let law = ConnectivityPotential {
            variant,
            gain: k,
            range: Some(r),
            nominal: Some(Box::new(Goal::with_mode(kg, GoalMode::All).into())),
        };
        close(&controls(law, scene.clone(), &x), &expect, 1e-5);
    }
}

#[test]
fn kim_mesbahi_step_is_dx_over_tau_within_the_trust_region() {
    let x: Vec<P2> = vec![[0.0, 0.0], [0.6, 0.0], [1.2, 0.1], [0.6, 0.7], [1.5, 0.8]];
    let (r, rho, tau) = (1.0, 0.04, 0.8);
    let law = Lambda2Max {
        range: Some(r),
        trust_region: rho,
        min_separation: 0.1,
        tau,
        ..Lambda2Max::default()
    };
    let ctrl = Controller::new(law.into(), Scene::default(), x.len()).unwrap();
    let s = ctrl
        .step(&lift(&x), LawState::default(), 0.05, &Deadline::never())
        .unwrap();
    let u = planar(&s.eval.u.unwrap());
    let (info, t, _) = s.eval.diagnostics.sdp.unwrap();
    assert_eq!(info.status.name(), "solved");
    let dx: Vec<P2> = u.iter().map(|v| [v[0] * tau, v[1] * tau]).collect();
    assert!(dx.iter().all(|d| norm(*d) <= rho * (1.0 + 1e-6)), "{dx:?}");
    // The trust region binds for someone: lambda_2 has no interior maximum.
    assert!(dx.iter().any(|d| norm(*d) > 0.9 * rho));
    // t is lambda_2 of the linearised Laplacian at dx:
    // a_ij + 2 a'(d^2) x_ij^T (dx_i - dx_j), a' by central differences.
    let lin = laplacian(x.len(), |i, j| {
        let xij = sub(x[i], x[j]);
        let d2 = norm(xij).powi(2);
        let h = 1e-7;
        let da = (smooth(d2 + h, r) - smooth(d2 - h, r)) / (2.0 * h);
        let dij = sub(dx[i], dx[j]);
        smooth(d2, r) + 2.0 * da * (xij[0] * dij[0] + xij[1] * dij[1])
    });
    let lambda2_lin = eigenvalues(lin)[1];
    let t = t.unwrap();
    assert!(
        (t - lambda2_lin).abs() < 1e-8 * (1.0 + t.abs()),
        "t = {t}, lambda_2(L_lin) = {lambda2_lin}"
    );
    // And the step raises lambda_2 of the true Laplacian.
    let moved: Vec<P2> = x
        .iter()
        .zip(&dx)
        .map(|(p, d)| [p[0] + d[0], p[1] + d[1]])
        .collect();
    assert!(smooth_lambda2(&moved, r) > smooth_lambda2(&x, r));
}

#[test]
fn lambda2_barrier_passes_the_nominal_when_inactive_and_is_tight_when_active() {
    let (r, eps, gamma) = (1.0, 0.02, 3.0);
    let law = |kg: f64| Lambda2Barrier {
        nominal: Box::new(Goal::with_mode(kg, GoalMode::Leader(0)).into()),
        filter: Filter {
            min_lambda2: Some(eps),
            gamma,
            barrier: Barrier::Linear,
            range: Some(r),
            safety_distance: 0.05,
            ..Filter::default()
        },
    };
    // Two agents, so that only the lambda_2 row can bind (the pair row
    // holds while they separate).
    let x: Vec<P2> = vec![[0.0, 0.0], [0.8, 0.0]];
    let scene = |g: P2| Scene {
        goal: Some(p3(g)),
        ..Scene::default()
    };
    // A gentle pull that keeps lambda_2 well above eps: u = u_nom.
    let gentle = controls(law(0.01), scene([-1.0, 0.0]), &x);
    close(&gentle, &[[-0.01, 0.0], [0.0, 0.0]], 1e-6);
    // A hard pull of the leader away from the chain: the row
    // grad lambda_2 . u >= -gamma (lambda_2 - eps) binds.
    let hard = controls(law(5.0), scene([-10.0, 0.0]), &x);
    let l2 = smooth_lambda2(&x, r);
    let g = grad(&|y: &[P2]| smooth_lambda2(y, r), &x, 1e-6);
    let lhs: f64 = g
        .iter()
        .zip(&hard)
        .map(|(a, b)| a[0] * b[0] + a[1] * b[1])
        .sum();
    let rhs = -gamma * (l2 - eps);
    assert!((lhs - rhs).abs() < 1e-4 * rhs.abs(), "row {lhs} vs {rhs}");
    // KKT with the one active row: u - u_nom = mu grad lambda_2, mu >= 0.
    let nominal = [[-50.0, 0.0], [0.0, 0.0]];
    let d: Vec<P2> = hard
        .iter()
        .zip(&nominal)
        .map(|(u, v)| sub(*u, *v))
        .collect();
    let gg: f64 = g.iter().map(|a| a[0] * a[0] + a[1] * a[1]).sum();
    let mu = d
        .iter()
        .zip(&g)
        .map(|(a, b)| a[0] * b[0] + a[1] * b[1])
        .sum::<f64>()
        / gg;
    assert!(mu > 0.0);
    let scaled: Vec<P2> = g.iter().map(|a| [mu * a[0], mu * a[1]]).collect();
    close(&d, &scaled, 1e-4);
}

#[test]
fn sum_adds_its_terms() {
    // The closed forms of both terms, written here, not the terms' own code:
    // 0.5 (x_{i+1} - x_i) + 0.25 (g - x_i).
    let (x, g) = (x5(), [1.0, 2.0]);
    let scene = Scene {
        goal: Some(p3(g)),
        ..Scene::default()
    };
    let n = x.len();
    let sum = Sum {
        terms: vec![
            CyclicPursuit { gain: 0.5 }.into(),
            Goal::with_mode(0.25, GoalMode::All).into(),
        ],
    };
    let expect: Vec<P2> = (0..n)
        .map(|i| {
            let (p, q) = (x[i], x[(i + 1) % n]);
            [
                0.5 * (q[0] - p[0]) + 0.25 * (g[0] - p[0]),
                0.5 * (q[1] - p[1]) + 0.25 * (g[1] - p[1]),
            ]
        })
        .collect();
    close(&controls(sum, scene, &x), &expect, TOL);
}

#[test]
fn lambda2_ascent_is_the_csch2_weighted_supergradient_of_the_estimate() {
    use connctl::control::estimator::EstimatorState;
    use connctl::control::laws::Lambda2Ascent;
    let x: Vec<P2> = vec![[0.0, 0.0], [0.5, 0.1], [0.9, 0.5], [0.2, 0.6]];
    let (r, sigma, eps, k, k2, k3) = (0.8, 0.3, 0.05, 0.15, 2.0, 4.0);
    let y = vec![0.6, -0.2, -0.7, 0.3];
    let z2 = vec![0.8, 0.75, 0.9, 0.7];
    let n = x.len();
    let state = LawState {
        links: None,
        estimator: Some(EstimatorState {
            y: y.clone(),
            z1: vec![0.01; n],
            w1: vec![0.0; n],
            z2: z2.clone(),
            w2: vec![0.0; n],
        }),
        filter: None,
    };
    let law = Lambda2Ascent {
        range: Some(r),
        sigma: Some(sigma),
        epsilon: eps,
        gain: k,
        k2,
        k3,
        ..Lambda2Ascent::default()
    };
    let (u, _, _) = step(law, Scene::default(), &x, state);
    // Agent i: lambda2_hat_i = (k3/k2)(1 - z2_i), v = y / sqrt(n z2_i), and
    // u_i = k csch^2(lambda2_hat_i - eps) sum_j (d a_ij / d x_i) (v_i - v_j)^2
    // with a_ij = exp(-d^2 / (2 sigma^2)) within the range.
    let expect: Vec<P2> = (0..n)
        .map(|i| {
            let l2 = k3 / k2 * (1.0 - z2[i]);
            let csch2 = 1.0 / ((l2 - eps).sinh().powi(2));
            let mut ui = [0.0; 2];
            for j in (0..n).filter(|&j| j != i) {
                let xij = sub(x[i], x[j]);
                let d = norm(xij);
                if d > r {
                    continue;
                }
                let a = (-d * d / (2.0 * sigma * sigma)).exp();
                let dv2 = (y[i] - y[j]).powi(2) / (n as f64 * z2[i]);
                for c in 0..2 {
                    ui[c] += k * csch2 * (-a * xij[c] / (sigma * sigma)) * dv2;
                }
            }
            ui
        })
        .collect();
    assert!(expect.iter().any(|v| norm(*v) > 1e-3));
    close(&u, &expect, 1e-12);
}

#[test]
fn kim_mesbahi_keeps_the_linearised_separation_from_first_principles() {
    // A tight cluster: lambda_2 ascent pulls the agents together, and the
    // linearised separation d^2 + 2 x_ij^T (dx_i - dx_j) >= s^2 stops it.
    let x: Vec<P2> = vec![[0.0, 0.0], [0.25, 0.12], [0.5, 0.0], [0.25, -0.3]];
    let (r, rho, tau, s) = (1.0, 0.05, 0.5, 0.26);
    let law = Lambda2Max {
        range: Some(r),
        trust_region: rho,
        min_separation: s,
        tau,
        ..Lambda2Max::default()
    };
    let ctrl = Controller::new(law.into(), Scene::default(), x.len()).unwrap();
    let st = ctrl
        .step(&lift(&x), LawState::default(), 0.05, &Deadline::never())
        .unwrap();
    let u = planar(&st.eval.u.unwrap());
    let dx: Vec<P2> = u.iter().map(|v| [v[0] * tau, v[1] * tau]).collect();
    let mut tightest = f64::INFINITY;
    for i in 0..x.len() {
        for j in i + 1..x.len() {
            let xij = sub(x[i], x[j]);
            let dij = sub(dx[i], dx[j]);
            let lin = norm(xij).powi(2) + 2.0 * (xij[0] * dij[0] + xij[1] * dij[1]);
            assert!(lin >= s * s - 1e-6, "pair {i}-{j}: {lin} < {}", s * s);
            tightest = tightest.min(lin - s * s);
        }
    }
    assert!(
        tightest < 1e-4,
        "the separation row binds for some pair: {tightest}"
    );
}
