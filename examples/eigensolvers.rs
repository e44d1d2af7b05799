//! faer's and LAPACK's symmetric eigensolvers on the same Laplacians, in one
//! run, per size: what `spectral::dense` dispatches on. Prints a table (best
//! of several runs, milliseconds).
//!
//! `cargo run --release --example eigensolvers -- [n ...]`

use std::time::Instant;

use connctl::graph::builders::random_geometric;
use connctl::graph::matrices;
use connctl::spectral::lapack;
use faer::Side;

fn best(reps: usize, mut f: impl FnMut()) -> f64 {
    (0..reps)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() * 1e3
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let sizes = if sizes.is_empty() {
        vec![100, 200, 500, 1000, 1500, 2000]
    } else {
        sizes
    };
    println!(
        "LAPACK threads: up to CONNCTL_LAPACK_THREADS (default all cores) from n = 400; faer {:?}",
        faer::get_global_parallelism()
    );
    println!("n\tfaer_vectors\tlapack_dsyevd\tfaer_values\tlapack_values_plus_vector");
    for n in sizes {
        let (_, g) = random_geometric(n, 10.0, 7);
        let l = matrices::laplacian(&g);
        let reps = if n <= 500 { 9 } else { 3 };
        let fv = best(reps, || {
            l.self_adjoint_eigen(Side::Lower).unwrap();
        });
        let lv = best(reps, || {
            lapack::eigh(&l).unwrap();
        });
        let fw = best(reps, || {
            l.self_adjoint_eigenvalues(Side::Lower).unwrap();
        });
        let lw = best(reps, || {
            lapack::values_and_one_vector(&l, 1).unwrap();
        });
        println!("{n}\t{fv:.2}\t{lv:.2}\t{fw:.2}\t{lw:.2}");
    }
}
