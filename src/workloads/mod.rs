//! Seeded workloads shared by the benchmarks, the peer comparison
//! (`examples/peers.rs`) and tests, so every tool is timed on the same
//! instances: Laman (Henneberg) graphs, random graphs with 2n edges, and
//! Robotarium-like safe-velocity QPs. Spectral workloads are
//! [`crate::graph::builders::random_geometric`].

use rand::{Rng, SeedableRng};

pub mod fleet;
pub mod planar;
pub mod rollout;

use planar::{Obstacle, Problem};

/// Henneberg type I/II sequence: a Laman graph with 2n - 3 edges.
pub fn laman(n: usize, seed: u64) -> Vec<[usize; 2]> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut e = vec![[0, 1], [1, 2], [0, 2]];
    for w in 3..n {
        if rng.random_bool(0.5) {
            let a = rng.random_range(0..w);
            let b = (a + 1 + rng.random_range(0..w - 1)) % w;
            e.extend([[a, w], [b, w]]);
        } else {
            let [u, v] = e.swap_remove(rng.random_range(0..e.len()));
            let mut x = rng.random_range(0..w);
            while x == u || x == v {
                x = rng.random_range(0..w);
            }
            e.extend([[u, w], [v, w], [x, w]]);
        }
    }
    e
}

/// Random simple graph with 2n edges.
pub fn random_2n(n: usize, seed: u64) -> Vec<[usize; 2]> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut seen = std::collections::HashSet::new();
    while seen.len() < 2 * n {
        let (a, b) = (rng.random_range(0..n), rng.random_range(0..n));
        if a != b {
            seen.insert([a.min(b), a.max(b)]);
        }
    }
    let mut e: Vec<_> = seen.into_iter().collect();
    e.sort_unstable();
    e
}

/// n agents at density about one per 0.25 m^2 (Robotarium-like spacing),
/// nominal velocities towards random goals, 5 obstacles.
pub fn qp_instance(n: usize, seed: u64) -> Problem {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let side = (n as f64 * 0.25).sqrt();
    let mut positions: Vec<[f64; 2]> = Vec::with_capacity(n);
    while positions.len() < n {
        let p = [rng.random_range(0.0..side), rng.random_range(0.0..side)];
        if positions
            .iter()
            .rev()
            .take(64)
            .all(|q| (p[0] - q[0]).hypot(p[1] - q[1]) > 0.16)
        {
            positions.push(p);
        }
    }
    let nominal = (0..n)
        .map(|_| [rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2)])
        .collect();
    let obstacles = (0..5)
        .map(|_| Obstacle {
            center: [rng.random_range(0.0..side), rng.random_range(0.0..side)],
            radius: 0.1,
        })
        .collect();
    Problem {
        positions,
        nominal,
        obstacles,
        u_max: Some(0.2),
        ..Default::default()
    }
}
