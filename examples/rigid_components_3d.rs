//! Timing of 3-D rigid components (`rigidity::implied`) on trilaterations
//! (rigid) and sparse random frameworks (flexible, many components).
//!
//! `cargo run --release --example rigid_components_3d`

use std::time::Instant;

use rand::{Rng, SeedableRng};

use connctl::rigidity::analyze;

fn main() {
    for n in [100, 300, 1000] {
        // Trilateration: each new vertex on four earlier ones.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(n as u64);
        let mut tri: Vec<[usize; 2]> = vec![[0, 1], [0, 2], [1, 2], [0, 3], [1, 3], [2, 3]];
        for v in 4..n {
            let mut picked: Vec<usize> = Vec::new();
            while picked.len() < 3 {
                let u = rng.random_range(0..v);
                if !picked.contains(&u) {
                    picked.push(u);
                }
            }
            tri.extend(picked.iter().map(|&u| [u, v]));
        }
        let mut sparse: Vec<[usize; 2]> = Vec::new();
        while sparse.len() < 2 * n {
            let (a, b) = (rng.random_range(0..n), rng.random_range(0..n));
            let e = [a.min(b), a.max(b)];
            if a != b && !sparse.contains(&e) {
                sparse.push(e);
            }
        }
        for (name, e) in [("trilateration", &tri), ("random, m = 2n", &sparse)] {
            let t = Instant::now();
            let r = analyze(n, 3, e, None);
            println!(
                "n = {n}, {name}: rank {} of {}, {} components in {:.1} ms",
                r.rank,
                r.max_rank,
                r.rigid_components
                    .as_ref()
                    .map_or("no".into(), |c| c.len().to_string()),
                t.elapsed().as_secs_f64() * 1e3
            );
        }
    }
}
