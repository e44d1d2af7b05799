//! The problem set's Fig. 9: a formation driving to a goal around obstacles
//! (`cargo run --release --example formation_obstacles [OUT_DIR]`).

mod support;

use connctl::plot::{trajectories, Panel};

fn main() {
    let sc = support::load("formation_obstacles");
    let out = support::go(&sc, None);
    let m = &out.metrics;
    println!(
        "time to goal {:?} s, smallest obstacle clearance {:?} m, final formation error {:?} m",
        m.time_to_goal, m.min_obstacle_clearance, m.formation_error
    );
    let panel = Panel {
        title: "formation with obstacle avoidance",
        t: &out.trajectory.t,
        positions: &out.trajectory.positions,
    };
    support::save(
        "fig9_formation_obstacles.svg",
        &trajectories(&[panel], &sc.scene.obstacles, sc.scene.goal),
    );
}
