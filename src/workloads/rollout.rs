//! Closed-loop filter programs: an antipodal swap on a circle (every agent
//! drives to the point opposite its start, so the team meets in the middle
//! and the filter's active set is rich), single integrators under box speed
//! limits in a walled workspace, each tick's program recorded as the
//! filter builds it. The warm-start benchmarks solve the same ticks cold
//! and from the previous tick's active rows.

use super::planar::{Problem, Workspace};
use crate::deadline::Deadline;
use crate::optimize::barrier_qp::{self, Key, Program};
use crate::optimize::rows::{Barrier, Row, SpeedNorm};
use crate::optimize::Settings;

/// The programs of `ticks` periods (dt = 0.033 s, the Robotarium's) of `n`
/// agents swapping across a circle of radius `radius`, with the rows active
/// at each tick's answer (the next tick's warm start).
pub fn swap(n: usize, radius: f64, ticks: usize) -> Vec<(Program<Row>, Vec<Key<Row>>)> {
    let dt = 0.033;
    let at = |k: usize, r: f64| {
        let a = std::f64::consts::TAU * k as f64 / n as f64;
        [r * a.cos(), r * a.sin()]
    };
    let mut x: Vec<[f64; 2]> = (0..n).map(|k| at(k, radius)).collect();
    let goals: Vec<[f64; 2]> = (0..n).map(|k| at(k, -radius)).collect();
    let wall = radius + 0.3;
    let mut out = Vec::with_capacity(ticks);
    let mut warm = Vec::new();
    for _ in 0..ticks {
        let nominal = x
            .iter()
            .zip(&goals)
            .map(|(p, g)| [g[0] - p[0], g[1] - p[1]])
            .collect();
        let problem = Problem {
            positions: x.clone(),
            nominal,
            safety_distance: 0.15,
            gamma: 100.0,
            barrier: Barrier::Cubic,
            u_max: Some(0.2),
            speed_norm: SpeedNorm::Box,
            workspace: Some(Workspace {
                min: [-wall, -wall],
                max: [wall, wall],
            }),
            ..Problem::default()
        };
        let rows = problem.team().rows(&Deadline::never(), true);
        let ans = barrier_qp::solve_from(
            &rows.program,
            &warm,
            &Settings::default(),
            &Deadline::never(),
        );
        let Some(u) = ans.x else { break };
        warm = ans.multipliers.iter().map(|&(l, _)| l).collect();
        for (p, v) in x.iter_mut().zip(u.chunks(2)) {
            p[0] += dt * v[0];
            p[1] += dt * v[1];
        }
        out.push((rows.program, warm.clone()));
    }
    out
}
