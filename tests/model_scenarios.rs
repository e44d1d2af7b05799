//! The shipped scenarios of each robot model keep what they promise: the
//! unicycle swap, the 3-D drone formation and the double integrators braking
//! before a moving obstacle.

use connctl::scenario::Outcome;
use connctl::sim::Ending;

#[path = "../examples/support/mod.rs"]
mod support;

fn dist(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt()
}

fn min_pair(out: &Outcome) -> f64 {
    out.trajectory
        .positions
        .iter()
        .flat_map(|x| {
            (0..x.len()).flat_map(move |i| (i + 1..x.len()).map(move |j| dist(&x[i], &x[j])))
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn the_unicycle_swap_crosses_without_contact_within_the_wheels_and_the_arena() {
    let sc = support::load("unicycle_swap");
    let out = support::go(&sc, None);
    assert_eq!(out.ending, Ending::Completed);
    // Bodies 0.15 m apart centre to centre (the filter's D_s), to O(dt).
    assert!(min_pair(&out) >= 0.15 - 2e-3, "{}", min_pair(&out));
    assert_eq!(out.metrics.collisions, 0);
    assert!(
        out.metrics.time_to_goal.is_some(),
        "every robot reaches its antipode"
    );
    for u in out.trajectory.controls.iter().flatten() {
        // GRITS-bot wheels: |v| + (L/2)|omega| <= r omega_w = 0.2 m/s.
        assert!(u[0].abs() + 0.055 * u[1].abs() <= 0.2 + 1e-9, "{u:?}");
    }
    for p in out.trajectory.positions.iter().flatten() {
        assert!(
            p[0].abs() <= 1.6 && p[1].abs() <= 1.0,
            "{p:?} left the arena"
        );
    }
}

#[test]
fn the_drones_fly_in_space_apart_out_of_the_spheres_and_connected() {
    let sc = support::load("drones_3d");
    assert_eq!(sc.scene.dim, 3);
    let out = support::go(&sc, None);
    assert_eq!(out.ending, Ending::Completed);
    assert!(min_pair(&out) >= 0.3 - 2e-3, "{}", min_pair(&out));
    let clear = out.metrics.min_obstacle_clearance.unwrap();
    assert!(clear >= 0.15 - 2e-3, "{clear}");
    // The lambda_2 barrier's graph is the metrics' graph (range 1.8 m).
    assert!(
        out.metrics.lambda2_min >= 0.2 - 1e-3,
        "{}",
        out.metrics.lambda2_min
    );
    assert!(out.metrics.time_to_goal.is_some());
    let z0: Vec<f64> = sc.x0.iter().map(|p| p[2]).collect();
    let climbed = out
        .trajectory
        .positions
        .iter()
        .flatten()
        .zip(z0.iter().cycle())
        .any(|(p, z)| (p[2] - z).abs() > 0.1);
    assert!(climbed, "the formation changes altitude on the way");
}

#[test]
fn the_double_integrators_brake_back_off_and_then_reach_their_goals() {
    let sc = support::load("double_integrator_braking");
    let out = support::go(&sc, None);
    assert_eq!(out.ending, Ending::Completed);
    let clear = out.metrics.min_obstacle_clearance.unwrap();
    assert!(clear >= 0.15 - 2e-3, "{clear}");
    assert!(min_pair(&out) >= 0.3 - 2e-3);
    for a in out.trajectory.controls.iter().flatten() {
        assert!(a[0].hypot(a[1]) <= 1.0 + 1e-9, "{a:?}");
    }
    // The middle robot, dead ahead of the obstacle, backs off before it passes.
    let xs: Vec<f64> = out.trajectory.positions.iter().map(|x| x[1][0]).collect();
    assert!(
        xs.windows(2).any(|w| w[1] < w[0] - 1e-4),
        "it moves backwards at some point"
    );
    assert!(out.metrics.time_to_goal.is_some(), "all three arrive");
}
