//! Every law's defining property, checked by simulating it.

use connctl::control::ascent;
use connctl::control::filter::Filter;
use connctl::control::laws::{
    ConnectivityPotential as Potential, Consensus, CyclicPursuit, EdgeTension,
    FormationDisplacement, FormationDistance, Goal, HybridLinks, Lambda2Ascent as Ascent,
    Lambda2Barrier, Lambda2Max as KimMesbahi, ObstacleRepulsion as Repulsion, TangentCone,
};
use connctl::control::{
    disk_graph, Controller, Event, GoalMode, GraphRule, Law, LawState, PotentialVariant, Scene, P3,
};
use connctl::deadline::Deadline;
use connctl::graph::builders::ProximityWeight;
use connctl::graph::{Graph, GraphLimits};
use connctl::optimize::rows::Barrier;
use connctl::sim::{admit_every_period, simulate, Ending, Integrator, Record, SimOptions};
use rand::{Rng, SeedableRng};

mod common;
mod planar;
use common::geom::{centroid, diameter, dist};
use planar::obstacle;

fn random_points(n: usize, side: f64, seed: u64) -> Vec<P3> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| [rng.random::<f64>() * side, rng.random::<f64>() * side, 0.0])
        .collect()
}

/// Runs a law and returns every sampled configuration (start of each period and the end).
fn run(
    law: Law,
    scene: Scene,
    x0: &[P3],
    dt: f64,
    steps: usize,
    check: impl FnMut(&Record),
) -> (Vec<Vec<P3>>, Ending) {
    run_with(
        Integrator::Rk4 { substeps: 1 },
        law,
        scene,
        x0,
        dt,
        steps,
        check,
    )
}

fn run_with(
    integrator: Integrator,
    law: Law,
    scene: Scene,
    x0: &[P3],
    dt: f64,
    steps: usize,
    mut check: impl FnMut(&Record),
) -> (Vec<Vec<P3>>, Ending) {
    let ctrl = Controller::new(law, scene, x0.len()).expect("valid law");
    let mut xs = Vec::new();
    let opts = SimOptions {
        dt,
        steps,
        integrator,
    };
    let out = simulate(
        &ctrl,
        x0,
        LawState::default(),
        &opts,
        &Deadline::never(),
        &admit_every_period,
        |r| {
            xs.push(r.x.to_vec());
            check(r);
            true
        },
    );
    (xs, out.ending)
}

fn smooth_lambda2(x: &[P3], range: f64) -> f64 {
    let g = disk_graph(x, range, ProximityWeight::Smooth);
    connctl::spectral::fiedler(&g, &Deadline::never())
        .unwrap()
        .lambda2
}

fn digraph(n: usize, edges: &[[usize; 2]]) -> Graph {
    Graph::new(n, edges.to_vec(), None, true, &GraphLimits::default()).unwrap()
}

#[test]
fn cyclic_pursuit_keeps_the_centroid_and_rendezvous_there() {
    let x0 = random_points(6, 4.0, 1);
    let c0 = centroid(&x0);
    let (xs, end) = run(
        Law::CyclicPursuit(CyclicPursuit::default()),
        Scene::default(),
        &x0,
        0.05,
        400,
        |_| {},
    );
    assert_eq!(end, Ending::Completed);
    for x in &xs {
        let c = centroid(x);
        assert!(dist(c, c0) < 1e-12, "centroid moved to {c:?} from {c0:?}");
    }
    let last = xs.last().unwrap();
    // Rate 1 - cos(2 pi / 6) = 0.5 over 20 s: e^-10 of the initial spread.
    assert!(
        diameter(last) < 1e-3 * diameter(&x0),
        "diameter {}",
        diameter(last)
    );
    assert!(last.iter().all(|p| dist(*p, c0) < 1e-3));
}

#[test]
fn a_square_stays_a_square_under_cyclic_pursuit() {
    let x0 = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
    ];
    let (xs, _) = run(
        Law::CyclicPursuit(CyclicPursuit::default()),
        Scene::default(),
        &x0,
        0.05,
        100,
        |_| {},
    );
    for x in &xs {
        let s = dist(x[0], x[1]);
        for k in 0..4 {
            assert!(
                (dist(x[k], x[(k + 1) % 4]) - s).abs() < 1e-9 * (1.0 + s),
                "sides differ"
            );
        }
        let (d1, d2) = (dist(x[0], x[2]), dist(x[1], x[3]));
        assert!((d1 - d2).abs() < 1e-9 && (d1 - s * 2f64.sqrt()).abs() < 1e-9);
    }
    // Sides shrink at the real part of 1 - i: e^{-t}.
    let t: f64 = 5.0;
    let s = dist(xs[100][0], xs[100][1]);
    // RK4 with h = 0.05: global error O(h^4), about 1e-6 relative here.
    assert!((s / (-t).exp() - 1.0).abs() < 1e-5, "side {s}");
}

#[test]
fn adding_the_edge_1_3_makes_pursuit_converge_faster() {
    let x0 = vec![
        [0.0, 0.0, 0.0],
        [3.0, 0.5, 0.0],
        [2.5, 2.0, 0.0],
        [-0.5, 2.5, 0.0],
    ];
    let cycle = digraph(4, &[[0, 1], [1, 2], [2, 3], [3, 0]]);
    let added = digraph(4, &[[0, 1], [1, 2], [2, 3], [3, 0], [0, 2]]);
    let scene = |g: Graph| Scene {
        graph: GraphRule::Edges(g),
        ..Scene::default()
    };
    let spread = |g: Graph| {
        let (xs, _) = run(
            Law::Consensus(Consensus::default()),
            scene(g),
            &x0,
            0.05,
            100,
            |_| {},
        );
        diameter(xs.last().unwrap())
    };
    let (slow, fast) = (spread(cycle), spread(added));
    // Rates 1 and 1.5 (the problem set): at t = 5 the ratio is about e^{-2.5}.
    assert!(fast < 0.2 * slow, "with (1,3): {fast}, without: {slow}");
}

#[test]
fn undirected_consensus_keeps_the_average() {
    let x0 = random_points(8, 3.0, 2);
    let c0 = centroid(&x0);
    let scene = Scene {
        graph: GraphRule::Edges(connctl::graph::builders::path(8)),
        ..Scene::default()
    };
    let (xs, _) = run(
        Law::Consensus(Consensus::default()),
        scene,
        &x0,
        0.05,
        1200,
        |_| {},
    );
    let last = xs.last().unwrap();
    assert!(dist(centroid(last), c0) < 1e-12);
    assert!(diameter(last) < 1e-3 * diameter(&x0));
}

#[test]
fn displacement_formation_converges_to_the_shape_up_to_translation() {
    let f: Vec<P3> = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.5, 1.5, 0.0],
    ];
    let x0 = random_points(5, 5.0, 3);
    let scene = Scene {
        graph: GraphRule::Edges(connctl::graph::builders::cycle(5)),
        formation: Some(f.clone()),
        ..Scene::default()
    };
    let (xs, _) = run(
        Law::FormationDisplacement(FormationDisplacement::default()),
        scene,
        &x0,
        0.05,
        600,
        |_| {},
    );
    let last = xs.last().unwrap();
    let offset = [last[0][0] - f[0][0], last[0][1] - f[0][1]];
    for (p, q) in last.iter().zip(&f) {
        assert!(dist(*p, [q[0] + offset[0], q[1] + offset[1], 0.0]) < 1e-4);
    }
    // The centroid is invariant (the law is a Laplacian flow of x - f).
    assert!(dist(centroid(last), centroid(&x0)) < 1e-9);
}

#[test]
fn distance_formation_on_a_rigid_graph_reaches_the_distances() {
    // A triangulated square: rigid (2n - 3 = 5 edges, Laman).
    let f: Vec<P3> = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
    ];
    let g = Graph::new(
        4,
        vec![[0, 1], [1, 2], [2, 3], [3, 0], [0, 2]],
        None,
        false,
        &GraphLimits::default(),
    )
    .unwrap();
    let x0 = vec![
        [0.1, -0.2, 0.0],
        [1.3, 0.1, 0.0],
        [0.8, 1.2, 0.0],
        [-0.2, 0.9, 0.0],
    ];
    let scene = Scene {
        graph: GraphRule::Edges(g.clone()),
        formation: Some(f.clone()),
        ..Scene::default()
    };
    let (xs, _) = run(
        Law::FormationDistance(FormationDistance::default()),
        scene,
        &x0,
        0.02,
        1500,
        |_| {},
    );
    let last = xs.last().unwrap();
    for &[i, j] in g.edges() {
        assert!((dist(last[i], last[j]) - dist(f[i], f[j])).abs() < 1e-4);
    }
}

#[test]
fn distance_formation_on_a_flexible_graph_warns_and_names_the_edges() {
    let f: Vec<P3> = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
    ];
    let scene = Scene {
        graph: GraphRule::Edges(connctl::graph::builders::cycle(4)),
        formation: Some(f),
        ..Scene::default()
    };
    let ctrl = Controller::new(
        Law::FormationDistance(FormationDistance::default()),
        scene,
        4,
    )
    .unwrap();
    let x = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.1, 0.0],
        [1.1, 1.0, 0.0],
        [0.0, 0.9, 0.0],
    ];
    let step = ctrl
        .step(&x, LawState::default(), 0.05, &Deadline::never())
        .unwrap();
    let d = &step.eval.diagnostics;
    assert_eq!(d.warnings.len(), 1, "{:?}", d.warnings);
    // The shorter diagonal, 1-3 (1.28 m against 1.49 m for 0-2, which the
    // lexicographic order would offer first).
    assert_eq!(d.suggested_edges, vec![[1, 3]]);
    let mut edges = connctl::graph::builders::cycle(4).edges().to_vec();
    edges.extend(&d.suggested_edges);
    assert!(connctl::rigidity::analyze(4, 2, &edges, None).rigid);
}

#[test]
fn goal_terms_reach_their_targets() {
    let g = [3.0, -1.0, 0.0];
    let x0 = random_points(4, 2.0, 4);
    let scene = Scene {
        goal: Some(g),
        ..Scene::default()
    };
    let goal = |mode| Law::Goal(Goal::with_mode(1.0, mode));
    let (xs, _) = run(goal(GoalMode::All), scene.clone(), &x0, 0.05, 300, |_| {});
    assert!(xs.last().unwrap().iter().all(|p| dist(*p, g) < 1e-5));
    let (xs, _) = run(
        goal(GoalMode::Centroid),
        scene.clone(),
        &x0,
        0.05,
        300,
        |_| {},
    );
    let last = xs.last().unwrap();
    assert!(dist(centroid(last), g) < 1e-5);
    // The centroid law translates the team rigidly.
    assert!((dist(last[0], last[1]) - dist(x0[0], x0[1])).abs() < 1e-9);
    // Rate 2 k d*^2 near the circle: k = 4 gives 2.
    let reach = Law::Goal(Goal::with_mode(4.0, GoalMode::Reach(0.5)));
    let (xs, _) = run(reach, scene.clone(), &x0, 0.01, 1000, |_| {});
    assert!(xs
        .last()
        .unwrap()
        .iter()
        .all(|p| (dist(*p, g) - 0.5).abs() < 1e-4));
    let (xs, _) = run(goal(GoalMode::Leader(2)), scene, &x0, 0.05, 300, |_| {});
    let last = xs.last().unwrap();
    assert!(dist(last[2], g) < 1e-5);
    assert_eq!(
        last[0], x0[0],
        "followers without a formation term stay put"
    );
}

#[test]
fn obstacle_repulsion_pushes_agents_out_of_its_reach() {
    let o = obstacle([0.0, 0.0], 0.3);
    let scene = Scene {
        obstacles: vec![o],
        ..Scene::default()
    };
    let law = Law::ObstacleRepulsion(Repulsion::default());
    let x0 = vec![[0.35, 0.0, 0.0], [0.0, -0.5, 0.0], [2.0, 2.0, 0.0]];
    let (xs, _) = run(law, scene, &x0, 0.01, 200, |_| {});
    let last = xs.last().unwrap();
    for p in &last[..2] {
        assert!(dist(*p, o.center) >= o.radius + 0.5 - 0.02, "{p:?}");
    }
    assert_eq!(last[2], x0[2], "an agent out of reach is not pushed");
}

#[test]
fn tangent_cone_avoidance_never_enters_the_obstacle() {
    let o = obstacle([2.0, 0.05], 0.5);
    let scene = Scene {
        goal: Some([4.0, 0.0, 0.0]),
        obstacles: vec![o],
        ..Scene::default()
    };
    let law = Law::TangentCone(TangentCone {
        nominal: Box::new(Law::Goal(Goal::default())),
        band: 0.2,
    });
    let x0 = vec![[0.0, 0.0, 0.0], [0.0, 0.2, 0.0], [0.0, -0.3, 0.0]];
    let mut closest = f64::INFINITY;
    let (xs, _) = run(law, scene, &x0, 0.01, 1000, |r| {
        for p in r.x {
            closest = closest.min(dist(*p, o.center));
        }
    });
    assert!(
        closest >= o.radius - 1e-6,
        "came within {closest} of the centre"
    );
    // Inside the band the distance never decreases: agents slide along the
    // circle at the depth where they entered it.
    assert!(
        closest < o.radius + 0.2 + 0.01,
        "the test should reach the band"
    );
    // Agents slide around the obstacle and still get past it.
    assert!(xs.last().unwrap().iter().all(|p| p[0] > 2.0));
}

/// A nominal law that tears the team apart: a formation far larger than the range.
fn tearing_scene(range: f64) -> (Vec<P3>, Scene) {
    let x0 = vec![
        [0.0, 0.0, 0.0],
        [0.6, 0.0, 0.0],
        [1.2, 0.0, 0.0],
        [1.8, 0.0, 0.0],
        [2.4, 0.0, 0.0],
    ];
    let f: Vec<P3> = (0..5).map(|i| [3.0 * i as f64, 0.0, 0.0]).collect();
    let scene = Scene {
        graph: GraphRule::Radius(range),
        formation: Some(f),
        u_max: Some(1.0),
        ..Scene::default()
    };
    (x0, scene)
}

fn tearing_nominal() -> Box<Law> {
    Box::new(Law::FormationDisplacement(FormationDisplacement {
        gain: 0.5,
    }))
}

#[test]
fn the_naive_nominal_disconnects_the_team() {
    let (x0, mut scene) = tearing_scene(1.0);
    scene.graph = GraphRule::Edges(connctl::graph::builders::path(5));
    let (xs, _) = run(*tearing_nominal(), scene, &x0, 0.05, 200, |_| {});
    assert_eq!(smooth_lambda2(xs.last().unwrap(), 1.0), 0.0);
}

#[test]
fn lambda2_barrier_keeps_lambda2_above_its_threshold() {
    let (x0, scene) = tearing_scene(1.0);
    let eps = 0.05;
    let law = Law::Lambda2Barrier(Lambda2Barrier {
        nominal: tearing_nominal(),
        filter: Filter {
            min_lambda2: Some(eps),
            barrier: Barrier::Linear,
            gamma: 5.0,
            ..Filter::default()
        },
    });
    let mut lowest = f64::INFINITY;
    // dt = 0.01: the barrier holds in continuous time; at 0.05 RK4 drifts 10 %
    // below it where the QP's active set switches.
    let (xs, end) = run(law, scene, &x0, 0.01, 1000, |r| {
        lowest = lowest.min(smooth_lambda2(r.x, 1.0));
        let qp = r.eval.and_then(|e| e.diagnostics.qp.as_ref());
        if let Some(qp) = qp {
            assert_eq!(qp.info.status.name(), "solved");
        }
    });
    assert_eq!(end, Ending::Completed);
    assert!(lowest >= eps * 0.98, "lambda_2 fell to {lowest}");
    // And the nominal still made progress: the team spread out.
    assert!(diameter(xs.last().unwrap()) > diameter(&x0) + 0.5);
}

#[test]
fn edge_tension_never_loses_an_edge_that_started_within_delta_minus_eps() {
    let x0 = random_points(10, 1.6, 5);
    let law = EdgeTension::default();
    let near = disk_graph(&x0, law.delta - law.epsilon, ProximityWeight::Constant);
    let initial = near.edges().to_vec();
    assert!(!initial.is_empty());
    let mut worst: f64 = 0.0;
    // The tension field is stiff near Delta: the adaptive integrator keeps
    // the continuous-time guarantee that a fixed step would overshoot.
    let dopri = Integrator::DormandPrince(Default::default());
    let (_, end) = run_with(
        dopri,
        Law::EdgeTension(law),
        Scene::default(),
        &x0,
        0.05,
        60,
        |r| {
            for &[i, j] in &initial {
                worst = worst.max(dist(r.x[i], r.x[j]));
            }
            assert!(!r.events.iter().any(|e| matches!(e, Event::Lost(_))));
        },
    );
    assert_eq!(end, Ending::Completed);
    assert!(worst < law.delta, "an initial link stretched to {worst}");
}

#[test]
fn hybrid_links_never_disconnect_and_their_events_are_consistent() {
    let (_, scene) = tearing_scene(1.0);
    // Close enough that the initial links include shortcuts to delete.
    let x0: Vec<P3> = (0..5).map(|i| [0.3 * i as f64, 0.0, 0.0]).collect();
    let law = Law::HybridLinks(HybridLinks {
        range: Some(1.0),
        nominal: Some(tearing_nominal()),
        ..HybridLinks::default()
    });
    let mut previous: Option<Vec<[usize; 2]>> = None;
    let mut deletions = 0;
    let (xs, end) = run(law, scene, &x0, 0.02, 400, |r| {
        let links = r.state.links.clone().unwrap();
        let g = Graph::new(5, links.clone(), None, false, &GraphLimits::default()).unwrap();
        assert_eq!(
            connctl::graph::components::components(&g).1,
            1,
            "disconnected at step {}",
            r.step
        );
        for &[i, j] in &links {
            assert!(dist(r.x[i], r.x[j]) < 1.0);
        }
        let deleted: Vec<_> = r
            .events
            .iter()
            .filter(|e| matches!(e, Event::Deleted(_)))
            .collect();
        assert!(deleted.len() <= 1, "one deletion per round");
        deletions += deleted.len();
        if let Some(prev) = &previous {
            for e in r.events {
                match e {
                    Event::Added(l) => assert!(!prev.contains(l) && links.contains(l)),
                    Event::Deleted(l) => assert!(prev.contains(l) && !links.contains(l)),
                    Event::Denied(l, _) => assert!(links.contains(l)),
                    Event::Lost(l) => panic!("lost {l:?}"),
                }
            }
        }
        previous = Some(links);
    });
    assert_eq!(end, Ending::Completed);
    // The team stretched into a chain and the shortcut links were deleted.
    assert!(deletions > 0);
    assert!(diameter(xs.last().unwrap()) > 3.0);
}

#[test]
fn connectivity_potential_holds_the_team_together() {
    for variant in [PotentialVariant::Determinant, PotentialVariant::Lambda2] {
        let (x0, scene) = tearing_scene(1.0);
        let law = Law::ConnectivityPotential(Potential {
            variant,
            gain: 0.05,
            range: Some(1.0),
            nominal: Some(tearing_nominal()),
        });
        let mut lowest = f64::INFINITY;
        let (_, end) = run(law, scene, &x0, 0.01, 600, |r| {
            lowest = lowest.min(smooth_lambda2(r.x, 1.0));
            assert!(r.eval.is_none_or(|e| e.diagnostics.warnings.is_empty()));
        });
        assert_eq!(end, Ending::Completed);
        assert!(lowest > 1e-4, "{variant:?}: lambda_2 fell to {lowest}");
    }
}

#[test]
fn the_estimator_converges_to_lambda2_on_a_static_team() {
    let x = random_points(8, 1.2, 6);
    let law = Ascent {
        range: Some(1.0),
        gain: 0.0,
        ..Ascent::default()
    };
    let sigma = law.sigma(1.0);
    let g = ascent::gaussian_graph(&x, 1.0, sigma);
    let truth = connctl::spectral::fiedler(&g, &Deadline::never()).unwrap();
    assert!(
        truth.lambda2 > 0.05 && truth.lambda2 < 5.0,
        "pick a connected team"
    );
    let ctrl = Controller::new(Law::Lambda2Ascent(law.clone()), Scene::default(), 8).unwrap();
    let mut state = LawState::default();
    for _ in 0..1700 {
        let step = ctrl.step(&x, state, 0.05, &Deadline::never()).unwrap();
        state = step.state;
    }
    let est = state.estimator.unwrap();
    for l in est.lambda2_estimates(&law.gains()) {
        assert!(
            (l - truth.lambda2).abs() < 0.01 * truth.lambda2,
            "estimate {l} vs {}",
            truth.lambda2
        );
    }
    // y is a Fiedler vector: parallel to the true one.
    let norm = est.y.iter().map(|v| v * v).sum::<f64>().sqrt();
    let cos: f64 = est
        .y
        .iter()
        .zip(&truth.vector)
        .map(|(a, b)| a * b)
        .sum::<f64>()
        / norm;
    assert!(cos.abs() > 0.999, "cos = {cos}");
}

#[test]
fn lambda2_ascent_keeps_the_team_connected_against_the_nominal() {
    // The estimate must track lambda_2 while the team moves: motion slow
    // against the estimator (0.2 m/s, the Robotarium's speed) is the
    // regime the method is built for.
    let (x0, mut scene) = tearing_scene(1.0);
    scene.u_max = Some(0.2);
    let law = Law::Lambda2Ascent(Ascent {
        range: Some(1.0),
        gain: 0.2,
        epsilon: 0.02,
        nominal: Some(Box::new(Law::FormationDisplacement(
            FormationDisplacement { gain: 0.1 },
        ))),
        ..Ascent::default()
    });
    let ctrl = Controller::new(law, scene, 5).unwrap();
    // From its initial state the estimator needs about k2 (lambda_3 - lambda_2)
    // ^-1 ln(100) = 80 s on this weak chain to reach 1 %: run it first with the
    // team held in place, as a deployment would before moving.
    let mut state = LawState::default();
    for _ in 0..1700 {
        state = ctrl
            .step(&x0, state, 0.05, &Deadline::never())
            .unwrap()
            .state;
    }
    let sigma = 1.0 / 3.0;
    let truth = |x: &[P3]| {
        let g = ascent::gaussian_graph(x, 1.0, sigma);
        connctl::spectral::fiedler(&g, &Deadline::never())
            .unwrap()
            .lambda2
    };
    let warm = state
        .estimator
        .clone()
        .unwrap()
        .lambda2_estimates(&Ascent::default().gains());
    assert!(
        warm.iter()
            .all(|e| (e - truth(&x0)).abs() < 0.01 * truth(&x0)),
        "{warm:?}"
    );
    let opts = SimOptions {
        dt: 0.01,
        steps: 2000,
        integrator: Integrator::Rk4 { substeps: 1 },
    };
    let mut lowest = f64::INFINITY;
    let mut xs = Vec::new();
    let out = simulate(
        &ctrl,
        &x0,
        state,
        &opts,
        &Deadline::never(),
        &admit_every_period,
        |r| {
            lowest = lowest.min(truth(r.x));
            xs.push(r.x.to_vec());
            true
        },
    );
    assert_eq!(out.ending, Ending::Completed);
    assert!(lowest > 0.01, "lambda_2 fell to {lowest}");
    // Connected throughout while the same nominal alone disconnects the
    // team (the_naive_nominal_disconnects_the_team); the agents still move.
    assert!(xs.last().unwrap() != &x0);
}

#[test]
fn kim_mesbahi_raises_lambda2_and_keeps_separation() {
    let x0 = random_points(6, 1.5, 7);
    let law = Law::Lambda2Max(KimMesbahi {
        range: Some(1.2),
        ..KimMesbahi::default()
    });
    let start = smooth_lambda2(&x0, 1.2);
    let mut closest = f64::INFINITY;
    let (xs, end) = run(law, Scene::default(), &x0, 0.1, 30, |r| {
        let sdp = r.eval.and_then(|e| e.diagnostics.sdp.as_ref());
        if let Some((info, _, _)) = sdp {
            assert_eq!(info.status.name(), "solved");
        }
        for (i, a) in r.x.iter().enumerate() {
            for b in &r.x[i + 1..] {
                closest = closest.min(dist(*a, *b));
            }
        }
    });
    assert_eq!(end, Ending::Completed);
    let initial_closest = x0
        .iter()
        .enumerate()
        .flat_map(|(i, a)| x0[i + 1..].iter().map(move |b| dist(*a, *b)))
        .fold(f64::INFINITY, f64::min);
    assert!(
        closest >= 0.15_f64.min(initial_closest) - 1e-6,
        "separation {closest}"
    );
    let end_l2 = smooth_lambda2(xs.last().unwrap(), 1.2);
    assert!(end_l2 > start + 0.5, "lambda_2 {start} -> {end_l2}");
}

#[test]
fn the_same_input_gives_the_same_run_bit_for_bit() {
    let (x0, scene) = tearing_scene(1.0);
    let law = Law::Lambda2Ascent(Ascent {
        range: Some(1.0),
        nominal: Some(tearing_nominal()),
        ..Ascent::default()
    });
    let a = run(law.clone(), scene.clone(), &x0, 0.02, 50, |_| {}).0;
    let b = run(law, scene, &x0, 0.02, 50, |_| {}).0;
    let bits = |v: &Vec<Vec<P3>>| -> Vec<u64> {
        v.iter().flatten().flatten().map(|x| x.to_bits()).collect()
    };
    assert_eq!(bits(&a), bits(&b));
}

/// Admission prices each law at its own range when it has one: a
/// lambda2_max with range 1 m in a scene without a radius costs its SDP at
/// that range (and a larger range, a denser graph, costs more), not nothing.
#[test]
fn each_law_is_priced_at_its_own_range() {
    use connctl::config::Config;
    use connctl::control::kim_mesbahi;
    use connctl::control::laws::CostScene;
    let x = random_points(40, 4.0, 7);
    let config = Config::default();
    let scene = CostScene {
        dim: 2,
        range: None,
        u_max: None,
        obstacles: 0,
    };
    let priced = |r: f64| {
        let law = Law::Lambda2Max(KimMesbahi {
            range: Some(r),
            ..KimMesbahi::default()
        });
        law.cost(&x, &scene, &config)
    };
    assert_eq!(priced(1.0), kim_mesbahi::cost(&x, 2, 1.0));
    assert!(priced(1.0).bytes > 0.0 && priced(1.0).step_seconds > 0.0);
    assert!(priced(3.0).bytes > priced(1.0).bytes);
    // Without a range of its own the law takes the scene's.
    let law = Law::Lambda2Max(KimMesbahi::default());
    let with_radius = CostScene {
        range: Some(3.0),
        ..scene
    };
    assert_eq!(law.cost(&x, &with_radius, &config), priced(3.0));
}
