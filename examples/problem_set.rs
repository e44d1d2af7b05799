//! The problem set's graph questions, answered by connctl's numerics:
//! `cargo run --release --example problem_set`.
//!
//! - incidence and Laplacian of Fig. 1, and its spectrum;
//! - rigidity, and the edge to add;
//! - cyclic pursuit's spectrum, with and without the added edge (1, 3).

use connctl::deadline::Deadline;
use connctl::graph::{builders, matrices, Graph, GraphLimits};
use connctl::rigidity::{analyze, augment};
use connctl::spectral::{spectrum, SpectrumOptions};

fn print_matrix(name: &str, m: &[Vec<f64>]) {
    println!("{name} =");
    for row in m {
        let cells: Vec<String> = row.iter().map(|x| format!("{x:>3}")).collect();
        println!("  [{}]", cells.join(" "));
    }
}

fn print_spectrum(label: &str, g: &Graph) {
    let s = spectrum(g, &SpectrumOptions::default(), &Deadline::never())
        .expect("small graphs always solve");
    let values: Vec<String> = s
        .eigenvalues
        .iter()
        .zip(&s.eigenvalues_imag)
        .map(|(re, im)| {
            // Rounding leaves the exact zero eigenvalue at about -1e-16.
            let snap = |x: f64| if x.abs() < 1e-12 { 0.0 } else { x };
            let (re, im) = (snap(*re), snap(*im));
            if im.abs() < 1e-12 {
                format!("{re:.4}")
            } else {
                format!("{re:.4}{im:+.4}i")
            }
        })
        .collect();
    println!("{label}: [{}]", values.join(", "));
    if let Some(rate) = s.convergence_rate {
        println!("  convergence rate (smallest nonzero real part): {rate:.4}");
    }
    if let Some(b) = s.balanced {
        println!(
            "  balanced: {b}, rooted out-branching: {}",
            s.roots.clone().flatten().is_some()
        );
    }
}

fn main() {
    // Fig. 1: edges 12, 23, 34, 24, 45, 15 (1-based), oriented as in the solutions.
    let edges = vec![[0, 1], [1, 2], [2, 3], [1, 3], [3, 4], [0, 4]];
    let g =
        Graph::new(5, edges.clone(), None, false, &GraphLimits::default()).expect("valid graph");
    print_matrix(
        "H (incidence)",
        &matrices::to_rows(&matrices::incidence(&g)),
    );
    print_matrix("L = H^T H", &matrices::to_rows(&matrices::laplacian(&g)));
    print_spectrum("spectrum of L", &g);

    let r = analyze(5, 2, &edges, None);
    println!(
        "rigidity: rank {} of {} needed: {}",
        r.rank,
        r.max_rank,
        if r.rigid { "rigid" } else { "not rigid" }
    );
    for extra in [[0, 3], [1, 4]] {
        let mut e = edges.clone();
        e.push(extra);
        let r = analyze(5, 2, &e, None);
        println!(
            "  adding ({}, {}): rank {} -> rigid: {}",
            extra[0] + 1,
            extra[1] + 1,
            r.rank,
            r.rigid
        );
    }
    let a = augment::augment(5, 2, &edges, &augment::Candidates::default());
    println!("  fewest edges to add (0-based): {:?}", a.added);

    print_spectrum("cyclic pursuit", &builders::directed_cycle(4));
    let with13 = Graph::new(
        4,
        vec![[0, 1], [1, 2], [2, 3], [3, 0], [0, 2]],
        None,
        true,
        &GraphLimits::default(),
    )
    .expect("valid digraph");
    print_spectrum("cyclic pursuit + edge (1, 3)", &with13);
}
