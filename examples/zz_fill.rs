use connctl::graph::{Graph, GraphLimits};
use rand::{Rng, SeedableRng};
fn main() {
    let args: Vec<usize> = std::env::args().skip(1).map(|a| a.parse().unwrap()).collect();
    let (n, m) = (args[0], args[1]);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let mut set = std::collections::HashSet::new();
    for i in 0..n - 1 { set.insert([i, i + 1]); }
    while set.len() < m { let (i, j) = (rng.random_range(0..n), rng.random_range(0..n)); if i != j { set.insert([i.min(j), i.max(j)]); } }
    let g = Graph::new(n, set.into_iter().collect(), None, false, &GraphLimits::UNLIMITED).unwrap();
    let a = connctl::graph::matrices::laplacian_sparse(&g, 1.0);
    let t = std::time::Instant::now();
    let mut perm = vec![0usize; n]; let mut perm_inv = vec![0usize; n];
    let mut mem = faer::dyn_stack::MemBuffer::new(faer::sparse::linalg::amd::order_scratch::<usize>(n, a.compute_nnz()));
    faer::sparse::linalg::amd::order(&mut perm, &mut perm_inv, a.symbolic(), Default::default(), faer::dyn_stack::MemStack::new(&mut mem)).unwrap();
    println!("amd {:?}", t.elapsed());
    let t = std::time::Instant::now();
    let z = connctl::spectral::sparse::factor_nonzeros(&g);
    println!("symbolic {:?} {:?}", t.elapsed(), z);
}
