//! The benchmark's families, scores and deadlock rule on runs whose answer
//! is known: layouts checked against their own promises, a planted
//! collision, a planted deadlock, a lone agent's closed-form arrival.

use connctl::benchmark::episode::{score, SAFETY_TOLERANCE};
use connctl::benchmark::family::layout;
use connctl::benchmark::{Case, Family, Robot};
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
