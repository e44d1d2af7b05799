//! The benchmark's families, scores and deadlock rule on runs whose answer
//! is known: layouts checked against their own promises, a planted
//! collision, a planted deadlock, a lone agent's closed-form arrival.

use connctl::benchmark::episode::{score, SAFETY_TOLERANCE};
use connctl::benchmark::family::layout;
use connctl::benchmark::{Case, Certificate, Family, Robot};
use connctl::control::deadlock::Deadlock;
use connctl::control::P3;
use connctl::deadline::Deadline;

fn dist(a: P3, b: P3) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

fn closest(p: &[P3]) -> f64 {
    let mut m = f64::INFINITY;
    for (i, a) in p.iter().enumerate() {
        for b in &p[i + 1..] {
            m = m.min(dist(*a, *b));
        }
    }
    m
}

#[test]
fn every_family_lays_its_team_out_apart_clear_and_reproducibly() {
    let (s, width) = (0.5, 0.2);
    for family in Family::ALL {
        for n in [2, 8, 33, 200] {
            for seed in 0..3 {
                let lay = layout(&family, n, s, width, seed).expect("placed");
                let name = format!("{} n={n} seed={seed}", family.name());
                assert_eq!((lay.starts.len(), lay.goals.len()), (n, n), "{name}");
                assert!(
                    closest(&lay.starts) >= s,
                    "{name}: starts {}",
                    closest(&lay.starts)
                );
                assert!(
                    closest(&lay.goals) >= s,
                    "{name}: goals {}",
                    closest(&lay.goals)
                );
                for p in lay.starts.iter().chain(&lay.goals) {
                    for o in &lay.obstacles {
                        let clear = dist(*p, o.center) - o.radius;
                        assert!(clear >= width, "{name}: {p:?} is {clear} from an obstacle");
                    }
                    if family.dim() == 2 {
                        assert_eq!(p[2], 0.0, "{name}");
                    }
                }
                assert_eq!(
                    layout(&family, n, s, width, seed),
                    Some(lay.clone()),
                    "{name}"
                );
                assert_ne!(layout(&family, n, s, width, seed + 10), Some(lay), "{name}");
            }
        }
    }
}

#[test]
fn antipodal_goals_are_the_starts_through_the_centre_and_the_field_has_its_density() {
    let lay = layout(&Family::Antipodal { dim: 3 }, 50, 0.5, 0.2, 1).unwrap();
    for (p, g) in lay.starts.iter().zip(&lay.goals) {
        assert!((0..3).all(|k| (p[k] + g[k]).abs() < 1e-12));
    }
    // Obstacles of radius 2 w covering 10 % of the square (by their count).
    let lay = layout(&Family::ObstacleField { density: 0.1 }, 400, 0.5, 0.2, 2).unwrap();
    let side = (4.0f64 * 400.0).sqrt() * 0.5 * 1.1f64.sqrt();
    let covered = lay.obstacles.len() as f64 * std::f64::consts::PI * 0.4 * 0.4;
    assert!(
        (covered / (side * side) - 0.1).abs() < 0.005,
        "{}",
        covered / (side * side)
    );
}

fn case(family: Family, robot: Robot, n: usize) -> Case {
    Case {
        family,
        robot,
        n,
        seed: 0,
        deadlock: false,
        certificate: Certificate::Connctl,
    }
}

#[test]
fn the_safety_score_catches_a_planted_collision() {
    let c = case(Family::Antipodal { dim: 2 }, Robot::SingleIntegrator, 8);
    let (mut sc, goals, _) = c.scenario().unwrap();
    let filtered = score(&sc, goals.clone(), 0.5, None, &Deadline::never()).unwrap();
    assert!(
        filtered.safe && filtered.pair_margin >= -SAFETY_TOLERANCE,
        "{filtered:?}"
    );
    // Without the filter, eight agents meet at the centre.
    sc.filter = None;
    let planted = score(&sc, goals, 0.5, None, &Deadline::never()).unwrap();
    assert!(!planted.safe && planted.pair_margin < -0.1, "{planted:?}");
}

/// Two robots exactly head on, 2 m apart, swapping (unicycles facing
/// each other).
fn head_on(robot: Robot, rule: Option<Deadlock>) -> connctl::benchmark::Episode {
    let c = case(Family::Crossing, robot, 2);
    let (mut sc, _, _) = c.scenario().unwrap();
    let (a, b) = ([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
    sc.x0 = vec![a, b];
    sc.body.x = match robot {
        Robot::Unicycle => vec![a, [1.0, 0.0, std::f64::consts::PI]],
        _ => vec![a, b],
    };
    sc.scene.goals = Some(vec![b, a]);
    sc.scene.goal = Some([0.0; 3]);
    sc.steps = (30.0 / sc.dt) as usize;
    if let Some(f) = &mut sc.filter {
        f.deadlock = rule;
    }
    score(&sc, vec![b, a], robot.speed(), None, &Deadline::never()).unwrap()
}

#[test]
fn a_head_on_pair_deadlocks_without_the_rule_and_passes_with_it() {
    let rule = Deadlock::KeepRight {
        gain: 0.5,
        reach: 3.0,
    };
    let stuck = head_on(Robot::SingleIntegrator, None);
    assert!(stuck.safe, "{stuck:?}");
    assert!(stuck.deadlocked && !stuck.reached, "{stuck:?}");
    // They close the 1.8 m between their discs at up to 0.5 m/s each, the
    // cubic barrier slowing them to under 1 cm/s (2 % of top speed) near
    // the 0.2 m distance; 2 s still after that is the detection.
    let at = stuck.deadlock_time.unwrap();
    assert!((3.8..=7.0).contains(&at), "{at}");
    let passed = head_on(Robot::SingleIntegrator, Some(rule));
    assert!(
        passed.safe && passed.reached && !passed.deadlocked,
        "{passed:?}"
    );
    // A model with its own filter turns the law's velocities before its
    // mapping. (The unicycle pair stands still for over 2 s and may then
    // slip past on rounding: it deadlocked, and reached later. A double
    // integrator pair under the braking barrier does not stand still: it
    // rocks in front of the other, relaxed, which no stillness rule sees.)
    let stuck = head_on(Robot::Unicycle, None);
    assert!(stuck.deadlocked, "{stuck:?}");
    let passed = head_on(Robot::Unicycle, Some(rule));
    assert!(
        passed.safe && passed.reached && !passed.deadlocked,
        "{passed:?}"
    );
    assert!(passed.time_to_goal < stuck.time_to_goal.or(Some(f64::INFINITY)));
}

#[test]
fn a_lone_agent_arrives_when_the_saturated_goal_law_says() {
    // Two agents 20 m apart, each 2 m from its own goal: at 0.5 m/s until
    // 0.5 m out (t = 3 s), then e^-t, so within 0.05 m at 3 + ln 10 s;
    // effort 0.25 * 3 + 0.25 / 2 = 0.875 per agent.
    let c = case(Family::Crossing, Robot::SingleIntegrator, 2);
    let (mut sc, _, _) = c.scenario().unwrap();
    let starts = vec![[0.0, 0.0, 0.0], [0.0, 20.0, 0.0]];
    let goals: Vec<P3> = starts
        .iter()
        .map(|p: &P3| [p[0] + 2.0, p[1], 0.0])
        .collect();
    sc.x0 = starts.clone();
    sc.body.x = starts;
    sc.scene.goals = Some(goals.clone());
    sc.scene.goal = Some([1.0, 10.0, 0.0]);
    sc.steps = 400;
    let e = score(&sc, goals, 0.5, None, &Deadline::never()).unwrap();
    let t = e.time_to_goal.expect("reached");
    let exact = 3.0 + 10f64.ln();
    assert!(
        t >= exact - 1e-9 && t <= exact + sc.dt + 1e-9,
        "{t} against {exact}"
    );
    assert!(e.reached && e.safe && !e.deadlocked, "{e:?}");
    assert!((e.effort - 2.0 * 0.875).abs() < 0.02, "{}", e.effort);
    assert_eq!(e.steps, 400);
}

#[test]
fn a_connectivity_case_reports_whether_lambda2_stayed_above_its_bound() {
    let c = case(Family::Connectivity, Robot::Unicycle, 8);
    let (_, _, bound) = c.scenario().unwrap();
    let bound = bound.expect("a bound");
    let e = c.run(&Deadline::never()).unwrap();
    let kept = e.lambda2_kept.expect("reported");
    assert_eq!(kept, e.lambda2_min >= bound - 1e-6, "{e:?}");
    // The goals pull the halves 3 block lengths apart: kept together, the
    // team cannot reach them.
    assert!(!e.reached, "{e:?}");
    // Other families report none.
    let e = case(Family::Crossing, Robot::Unicycle, 4)
        .run(&Deadline::never())
        .unwrap();
    assert_eq!(e.lambda2_kept, None);
}

#[test]
fn families_a_robot_cannot_run_say_why() {
    let e = case(Family::Antipodal { dim: 3 }, Robot::Unicycle, 8)
        .scenario()
        .unwrap_err();
    assert!(e.contains("planar"), "{e}");
    let e = case(Family::Connectivity, Robot::DoubleIntegrator, 8)
        .scenario()
        .unwrap_err();
    assert!(e.contains("double integrator"), "{e}");
}

fn peer(family: Family, robot: Robot, n: usize) -> Case {
    Case {
        certificate: Certificate::Robotarium,
        ..case(family, robot, n)
    }
}

/// Each agent's velocity over the first period of `sc`.
fn first_velocities(sc: &connctl::scenario::Scenario) -> Vec<P3> {
    let mut at: Vec<Vec<P3>> = Vec::new();
    let mut one = sc.clone();
    one.steps = 1;
    connctl::scenario::run_watched(
        &one,
        None,
        1,
        &Deadline::never(),
        &connctl::sim::admit_every_period,
        |r| at.push(r.x.to_vec()),
    )
    .unwrap();
    let (a, b) = (&at[0], at.last().unwrap());
    a.iter()
        .zip(b)
        .map(|(p, q)| std::array::from_fn(|k| (q[k] - p[k]) / sc.dt))
        .collect()
}

#[test]
fn the_peers_speed_limit_is_the_robotariums_octagon_row_for_row() {
    // Three agents 20 m apart, each 5 m from its goal along +x, along the
    // diagonal and along +y: no pair row binds, so each moves at its
    // octagon's limit in its heading, m along +x (rps writes that facet
    // at m) and m cos(pi/8) along the others, where connctl's disc gives
    // m in every heading.
    let m = Robot::SingleIntegrator.speed();
    let starts: Vec<P3> = vec![[0.0, 0.0, 0.0], [20.0, 0.0, 0.0], [0.0, 20.0, 0.0]];
    let s = 5.0 / 2f64.sqrt();
    let heading = [[5.0, 0.0], [s, s], [0.0, 5.0]];
    let goals: Vec<P3> = starts
        .iter()
        .zip(heading)
        .map(|(p, h)| [p[0] + h[0], p[1] + h[1], 0.0])
        .collect();
    let speeds = |c: Case| {
        let (mut sc, _, _) = c.scenario().unwrap();
        sc.x0 = starts.clone();
        sc.body.x = starts.clone();
        sc.scene.goals = Some(goals.clone());
        first_velocities(&sc)
            .iter()
            .map(|v| v[0].hypot(v[1]))
            .collect::<Vec<_>>()
    };
    let c8 = m * (std::f64::consts::PI / 8.0).cos();
    // cvxopt's 1e-2 stopping rule, given to clarabel, leaves the answer
    // within about 1 % of the facet.
    let rps = speeds(peer(Family::Crossing, Robot::SingleIntegrator, 3));
    for (v, want) in rps.iter().zip([m, c8, c8]) {
        assert!((v - want).abs() < 0.01 * m, "{rps:?} against {want}");
    }
    let ours = speeds(case(Family::Crossing, Robot::SingleIntegrator, 3));
    for v in &ours {
        assert!((v - m).abs() < 1e-6, "{ours:?}");
    }
}

#[test]
fn the_peer_commands_zeros_where_its_program_is_not_solved() {
    use connctl::benchmark::certificate::robotarium;
    use connctl::control::filter::Fallback;
    use connctl::control::Scene;
    // Two agents 0.1 mm apart: no velocities within the octagon separate
    // them at the rate the cubic barrier asks (gamma |h|^3 = 6.4e-3 against
    // at most 2e-4), so the hard program is infeasible.
    let x: Vec<P3> = vec![[0.0, 0.0, 0.0], [1e-4, 0.0, 0.0]];
    let u: Vec<P3> = vec![[0.3, 0.1, 0.0], [-0.3, 0.1, 0.0]];
    let scene = Scene::default();
    let rps = robotarium(0.2, 0.5);
    let out = rps.apply(&scene, &x, &u, None, &[], &Deadline::never());
    assert_eq!(out.info.status.name(), "infeasible_relaxed");
    assert_eq!(out.controls, Some(vec![[0.0; 3]; 2]));
    // connctl's fallback answers the relaxed program: the agents part.
    let relaxed = connctl::control::filter::Filter {
        fallback: Fallback::Relaxed,
        ..rps.clone()
    };
    let out = relaxed.apply(&scene, &x, &u, None, &[], &Deadline::never());
    assert_eq!(out.info.status.name(), "infeasible_relaxed");
    let c = out.controls.unwrap();
    assert!(c[1][0] - c[0][0] > 0.1, "{c:?}");
    // Where the program is solved, the peer's answer is its solution.
    let apart: Vec<P3> = vec![[0.0, 0.0, 0.0], [5.0, 0.0, 0.0]];
    let out = rps.apply(&scene, &apart, &u, None, &[], &Deadline::never());
    assert_eq!(out.info.status.name(), "solved");
    let c = out.controls.unwrap();
    assert!(
        (c[0][0] - 0.3).abs() < 5e-3 && (c[1][1] - 0.1).abs() < 5e-3,
        "{c:?}"
    );
}

#[test]
fn a_model_that_filters_its_own_inputs_stops_too_when_its_fallback_says_so() {
    use connctl::control::filter::Fallback;
    // Two unicycles face to face whose projection points nearly meet:
    // connctl's own filter, whose program is infeasible here, with the
    // Robotarium's fallback: both poses stay where they are.
    let c = case(Family::Crossing, Robot::Unicycle, 2);
    let (mut sc, _, _) = c.scenario().unwrap();
    sc.body.x = vec![[0.0, 0.0, 0.0], [0.1 + 1e-4, 0.0, std::f64::consts::PI]];
    sc.x0 = sc.model.centres(&sc.body);
    sc.scene.goals = Some(vec![[2.0, 0.0, 0.0], [-2.0, 0.0, 0.0]]);
    let f = sc.filter.as_mut().unwrap();
    f.fallback = Fallback::Stop;
    let v = first_velocities(&sc);
    assert_eq!(v, vec![[0.0; 3]; 2]);
    sc.filter.as_mut().unwrap().fallback = Fallback::Relaxed;
    let v = first_velocities(&sc);
    assert!(v.iter().any(|v| v[0].hypot(v[1]) > 1e-3), "{v:?}");
}

#[test]
fn the_peers_unicycles_keep_their_projection_points_d_plus_2l_apart() {
    // rps filters the projection points at D + 2l (0.15 + 2 x 0.05 m), so
    // the centres, l from them, keep D: crossing flows at the periods'
    // starts, where the rows are written.
    let (sc, _, _) = peer(Family::Crossing, Robot::Unicycle, 8)
        .scenario()
        .unwrap();
    let mut closest = f64::INFINITY;
    connctl::scenario::run_watched(
        &sc,
        None,
        1,
        &Deadline::never(),
        &connctl::sim::admit_every_period,
        |r| {
            for (i, p) in r.points.iter().enumerate() {
                for q in &r.points[..i] {
                    closest = closest.min((p[0] - q[0]).hypot(p[1] - q[1]));
                }
            }
        },
    )
    .unwrap();
    assert!(closest >= 0.25 - 1e-3, "{closest}");
}

#[test]
fn the_peer_runs_where_the_robotarium_has_a_certificate_and_says_why_not_elsewhere() {
    let no = |c: Case| c.scenario().unwrap_err();
    assert!(no(peer(Family::Crossing, Robot::DoubleIntegrator, 8)).contains("single integrators"));
    assert!(no(peer(
        Family::Antipodal { dim: 3 },
        Robot::SingleIntegrator,
        8
    ))
    .contains("planar"));
    let ruled = Case {
        deadlock: true,
        ..peer(Family::Crossing, Robot::SingleIntegrator, 8)
    };
    assert!(no(ruled).contains("deadlock rule"));
    // In the connectivity family it is scored against connctl's bound,
    // without the lambda_2 row it does not have.
    let c = peer(Family::Connectivity, Robot::SingleIntegrator, 8);
    let (sc, _, bound) = c.scenario().unwrap();
    assert!(bound.is_some() && sc.filter.is_none());
}

#[test]
fn sixteen_unicycles_swap_places_without_a_deadlock_rule() {
    // The filter tracks the law's velocities mapped but not clamped: a far
    // nominal keeps its length along a binding row and the team slides
    // past itself. Clamped first, the same seeds stood still (0 of 30
    // reached at n = 16, docs/benchmark.md).
    for seed in [0, 1] {
        let c = Case {
            seed,
            ..case(Family::Antipodal { dim: 2 }, Robot::Unicycle, 16)
        };
        let e = c.run(&Deadline::never()).unwrap();
        assert!(e.safe && e.reached && !e.deadlocked, "{e:?}");
    }
}
