//! Fleets for the decentralized filter at scale: n agents on a jittered
//! lattice in the plane or in space, alternate layers heading into each
//! other, so about half the lattice's pairs bind (the shape of
//! `tests/http/fleet.rs`, seeded).

use rand::{Rng, SeedableRng};

use crate::optimize::decentralized::Mode;
use crate::optimize::rows::{Barrier, SpeedNorm};
use crate::optimize::team::Team;

/// Lattice spacing (m); with [`team`]'s gains only the axis neighbours lie
/// inside the pruning radius.
pub const SPACING: f64 = 0.35;

/// The first `n` points of a jittered `dim`-dimensional lattice as a
/// decentralized team: D_s = 0.2 m, gamma = 4, linear barrier, u_max = 0.3
/// m/s (Euclidean).
pub fn team(n: usize, dim: usize, seed: u64) -> Team {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let side = (n as f64).powf(1.0 / dim as f64).ceil().max(1.0) as usize;
    let mut positions = Vec::with_capacity(n);
    let mut nominal = Vec::with_capacity(n);
    for k in 0..n {
        let mut x = [0.0; 3];
        let mut u = [0.0; 3];
        for (a, xa) in x.iter_mut().enumerate().take(dim) {
            let c = k / side.pow(a as u32) % side;
            *xa = SPACING * c as f64 + rng.random_range(-0.01..0.01);
        }
        let first = k % side;
        u[0] = if first % 2 == 0 { 0.25 } else { -0.25 };
        u[1] = rng.random_range(-0.025..0.025);
        positions.push(x);
        nominal.push(u);
    }
    Team {
        dim,
        radii: vec![0.1; n],
        positions,
        nominal,
        gamma: 4.0,
        barrier: Barrier::Linear,
        obstacles: Vec::new(),
        workspace: None,
        wall_gain_factor: 1.0,
        vertical_scale: 1.0,
        u_max: Some(0.3),
        speed_norm: SpeedNorm::Euclidean,
        speed_polygon: None,
        speed_bound: None,
        warm: Vec::new(),
        keep_edges: Vec::new(),
        range: None,
        min_lambda2: None,
        mode: Mode::Decentralized,
    }
}
