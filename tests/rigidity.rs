//! Rigidity: the problem set, classical examples, and properties.

use connctl::rigidity::augment::{augment, Candidates};
use connctl::rigidity::matrix::{generic_positions, numeric_rank, rigidity_matrix};
use connctl::rigidity::modular::generic_rank;
use connctl::rigidity::{analyze, max_rank, pebble::PebbleGame, Method};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use rand::{Rng, SeedableRng};

/// Edges 12, 23, 34, 24, 45, 15 of the problem set, 0-based.
const FIG1: [[usize; 2]; 6] = [[0, 1], [1, 2], [2, 3], [1, 3], [3, 4], [0, 4]];

fn complete(n: usize) -> Vec<[usize; 2]> {
    (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| [i, j]))
        .collect()
}

#[test]
fn problem_set_graph_has_rank_6_and_14_or_25_make_it_rigid() {
    let r = analyze(5, 2, &FIG1, None);
    assert_eq!((r.rank, r.max_rank, r.rigid), (6, 7, false));
    assert_eq!(r.method, Method::PebbleGame);
    assert!(r.independent);
    for extra in [[0, 3], [1, 4]] {
        let mut e = FIG1.to_vec();
        e.push(extra);
        let r = analyze(5, 2, &e, None);
        assert_eq!(
            (r.rank, r.rigid, r.minimally_rigid),
            (7, true, true),
            "adding {extra:?}"
        );
        // The numeric answer agrees.
        assert_eq!(generic_rank(5, 2, &e), 7);
    }
    assert_eq!(generic_rank(5, 2, &FIG1), 6);
    let a = augment(5, 2, &FIG1, &Candidates::default());
    assert_eq!(a.added.len(), 1);
    assert!(a.complete);
    let mut e = FIG1.to_vec();
    e.extend(&a.added);
    assert!(analyze(5, 2, &e, None).rigid);
}

#[test]
fn k4_plus_pendant_has_2n_minus_3_edges_but_is_not_rigid() {
    let mut e = complete(4);
    e.push([3, 4]);
    assert_eq!(e.len(), 2 * 5 - 3);
    let r = analyze(5, 2, &e, None);
    assert_eq!((r.rank, r.rigid, r.independent), (6, false, false));
    assert_eq!(r.redundant_edges.len(), 1);
    assert_eq!(r.rigid_components, Some(vec![vec![0, 1, 2, 3], vec![3, 4]]));
}

#[test]
fn k33_is_minimally_rigid_in_the_plane() {
    let e: Vec<[usize; 2]> = (0..3).flat_map(|i| (3..6).map(move |j| [i, j])).collect();
    let r = analyze(6, 2, &e, None);
    assert!(r.rigid && r.minimally_rigid && r.independent);
    assert_eq!(r.rigid_components, Some(vec![(0..6).collect()]));
}

#[test]
fn double_banana_counts_right_but_is_flexible_in_3d() {
    // Poles 0 and 1 (not joined); each banana is K5 minus the pole edge.
    let mut e = Vec::new();
    for group in [[2, 3, 4], [5, 6, 7]] {
        let verts = [0, 1, group[0], group[1], group[2]];
        for a in 0..5 {
            for b in a + 1..5 {
                if (verts[a], verts[b]) != (0, 1) {
                    e.push([verts[a], verts[b]]);
                }
            }
        }
    }
    assert_eq!(e.len(), 3 * 8 - 6);
    let r = analyze(8, 3, &e, None);
    assert_eq!(r.method, Method::GenericRankModP);
    assert_eq!((r.rank, r.max_rank, r.rigid), (17, 18, false));
    assert_eq!(generic_rank(8, 3, &e), 17);
    // The pole edge is implied by either banana, so it cannot help; one
    // edge across the bananas does.
    let mut with_pole = e.clone();
    with_pole.push([0, 1]);
    assert_eq!(analyze(8, 3, &with_pole, None).rank, 17);
    // Its rigid components are the two bananas, sharing the poles.
    assert_eq!(
        r.rigid_components,
        Some(vec![vec![0, 1, 2, 3, 4], vec![0, 1, 5, 6, 7]])
    );
    let a = augment(8, 3, &e, &Candidates::default());
    assert!(a.complete);
    assert_eq!(a.added.len(), 1);
    assert!(
        a.added[0][0] >= 2 && a.added[0][1] >= 2,
        "{:?} joins the bananas",
        a.added
    );
}

/// Random Henneberg sequence in the plane: type I adds a vertex on two
/// old ones; type II splits an edge (u, v) through a new vertex joined to
/// u, v and a third vertex.
fn henneberg_2d(n: usize, seed: u64) -> Vec<[usize; 2]> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut e = vec![[0, 1], [1, 2], [0, 2]];
    for w in 3..n {
        if rng.random_bool(0.5) {
            let a = rng.random_range(0..w);
            let mut b = rng.random_range(0..w - 1);
            if b >= a {
                b += 1;
            }
            e.push([a, w]);
            e.push([b, w]);
        } else {
            let k = rng.random_range(0..e.len());
            let [u, v] = e.swap_remove(k);
            let mut x = rng.random_range(0..w);
            while x == u || x == v {
                x = rng.random_range(0..w);
            }
            e.extend([[u, w], [v, w], [x, w]]);
        }
    }
    e
}

#[test]
fn henneberg_constructions_are_minimally_rigid() {
    for seed in 0..20 {
        let n = 4 + (seed as usize % 30);
        let e = henneberg_2d(n, seed);
        let r = analyze(n, 2, &e, None);
        assert!(r.minimally_rigid, "seed {seed}");
        assert_eq!(
            numeric_rank(&rigidity_matrix(&generic_positions(n, 2, seed), &e)),
            2 * n - 3
        );
    }
    // Type I in 3-D: each new vertex on three old ones.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut e = complete(4);
    for w in 4..20 {
        let mut picks: Vec<usize> = (0..w).collect();
        for k in 0..3 {
            let j = rng.random_range(k..w);
            picks.swap(k, j);
            e.push([picks[k], w]);
        }
    }
    let r = analyze(20, 3, &e, None);
    assert!(r.minimally_rigid);
}

#[test]
fn small_frameworks_use_the_complete_graph_rank() {
    assert_eq!(max_rank(1, 2), 0);
    assert_eq!(max_rank(2, 2), 1);
    assert_eq!(max_rank(3, 2), 3);
    assert_eq!(max_rank(2, 3), 1);
    assert_eq!(max_rank(3, 3), 3);
    assert_eq!(max_rank(4, 3), 6);
    assert_eq!(max_rank(5, 3), 9);
    assert!(analyze(1, 2, &[], None).rigid);
    assert!(analyze(2, 3, &[[0, 1]], None).rigid);
    assert!(analyze(3, 3, &complete(3), None).minimally_rigid);
    assert!(!analyze(3, 3, &[[0, 1], [1, 2]], None).rigid);
}

#[test]
fn collinear_triangle_is_generically_but_not_infinitesimally_rigid() {
    let tri = complete(3);
    let line = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![2.0, 0.0]];
    let r = analyze(3, 2, &tri, Some(&line));
    assert!(r.rigid);
    let at = r.at_positions.unwrap();
    assert!(!at.infinitesimally_rigid);
    assert_eq!(at.rank, 2);
    assert!(at.rigidity_eigenvalue < 1e-20);
    let general = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![0.3, 0.8]];
    let at = analyze(3, 2, &tri, Some(&general)).at_positions.unwrap();
    assert!(at.infinitesimally_rigid && at.rigidity_eigenvalue > 1e-3);
}

#[test]
fn rigid_components_of_a_bowtie_and_the_fig1_graph() {
    let bowtie = [[0, 1], [1, 2], [0, 2], [2, 3], [3, 4], [2, 4]];
    let r = analyze(5, 2, &bowtie, None);
    assert!(!r.rigid);
    assert_eq!(r.rigid_components, Some(vec![vec![0, 1, 2], vec![2, 3, 4]]));
    let r = analyze(5, 2, &FIG1, None);
    assert_eq!(
        r.rigid_components,
        Some(vec![vec![0, 1], vec![0, 4], vec![1, 2, 3], vec![3, 4]])
    );
}

#[test]
fn augmentation_respects_candidates_and_reports_unreachable() {
    // Only [0, 2] offered: that alone completes the problem-set graph.
    let only = [[0, 2]];
    let a = augment(
        5,
        2,
        &FIG1,
        &Candidates {
            edges: Some(&only),
            ..Default::default()
        },
    );
    assert!(a.complete);
    // A candidate already present, or none useful: rigidity is unreachable, deficit 1.
    let useless = [[0, 1]];
    let a = augment(
        5,
        2,
        &FIG1,
        &Candidates {
            edges: Some(&useless),
            ..Default::default()
        },
    );
    assert!(!a.complete && a.added.is_empty());
    assert_eq!((a.rank_after, a.deficit), (6, 1));
    // With positions and a range, the shortest independent pair wins.
    let p = vec![
        vec![0.0, 0.0],
        vec![1.0, 0.0],
        vec![2.0, 0.5],
        vec![1.0, 1.0],
        vec![0.0, 1.2],
    ];
    let a = augment(
        5,
        2,
        &FIG1,
        &Candidates {
            positions: Some(&p),
            max_length: Some(1.5),
            ..Default::default()
        },
    );
    assert_eq!(a.added, vec![[0, 3]]);
    let a = augment(
        5,
        2,
        &FIG1,
        &Candidates {
            positions: Some(&p),
            max_length: Some(1.0),
            ..Default::default()
        },
    );
    assert!(!a.complete);
}

#[test]
fn rigidity_matrix_is_half_the_jacobian_of_squared_lengths_and_kills_trivial_motions() {
    let p = generic_positions(6, 2, 3);
    let e = complete(6);
    let r = rigidity_matrix(&p, &e);
    let h = 1e-6;
    for (k, &[i, j]) in e.iter().enumerate() {
        for c in 0..12 {
            let len2 = |q: &[Vec<f64>]| {
                q[i].iter()
                    .zip(&q[j])
                    .map(|(a, b)| (a - b).powi(2))
                    .sum::<f64>()
                    / 2.0
            };
            let (mut up, mut dn) = (p.clone(), p.clone());
            up[c / 2][c % 2] += h;
            dn[c / 2][c % 2] -= h;
            let fd = (len2(&up) - len2(&dn)) / (2.0 * h);
            assert!((fd - r[(k, c)]).abs() < 1e-8);
        }
    }
    // Translations in x and y and the rotation (-y, x) are in the kernel.
    let motions: [Vec<f64>; 3] = [
        (0..12).map(|c| f64::from(u8::from(c % 2 == 0))).collect(),
        (0..12).map(|c| f64::from(u8::from(c % 2 == 1))).collect(),
        (0..12)
            .map(|c| {
                if c % 2 == 0 {
                    -p[c / 2][1]
                } else {
                    p[c / 2][0]
                }
            })
            .collect(),
    ];
    for m in motions {
        for k in 0..e.len() {
            let rv: f64 = (0..12).map(|c| r[(k, c)] * m[c]).sum();
            assert!(rv.abs() < 1e-14);
        }
    }
}

fn arb_graph(max_n: usize) -> impl Strategy<Value = (usize, Vec<[usize; 2]>)> {
    (2usize..=max_n).prop_flat_map(|n| {
        let pairs = complete(n);
        let k = pairs.len();
        (Just(n), proptest::sample::subsequence(pairs, 0..=k))
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, rng_seed: RngSeed::Fixed(20261216), ..ProptestConfig::default() })]

    #[test]
    fn pebble_game_rank_equals_generic_rank_mod_p((n, e) in arb_graph(9)) {
        let r = analyze(n, 2, &e, None);
        prop_assert_eq!(r.rank, generic_rank(n, 2, &e));
        prop_assert!(r.rank <= r.max_rank);
        prop_assert_eq!(r.rank + r.redundant_edges.len(), e.len());
    }

    #[test]
    fn generic_rank_3d_never_exceeds_max_rank_and_its_basis_is_independent((n, e) in arb_graph(8)) {
        let r = analyze(n, 3, &e, None);
        prop_assert!(r.rank <= r.max_rank);
        prop_assert_eq!(r.rank, generic_rank(n, 3, &e));
        // Without the redundant edges what is left is independent, of the same rank.
        let basis: Vec<[usize; 2]> = e.iter().copied().filter(|x| !r.redundant_edges.contains(x)).collect();
        let b = analyze(n, 3, &basis, None);
        prop_assert!(b.independent);
        prop_assert_eq!(b.rank, r.rank);
        prop_assert_eq!(b.rank, basis.len());
    }

    /// Two independent routes to the generic rank: exact elimination over
    /// F_p, and the SVD rank at random real positions.
    #[test]
    fn rank_mod_p_equals_svd_rank_at_random_real_positions(
        (n, e) in arb_graph(8), d in 2usize..=3, seed in 0u64..1000,
    ) {
        let svd = numeric_rank(&rigidity_matrix(&generic_positions(n, d, seed), &e));
        prop_assert_eq!(generic_rank(n, d, &e), svd);
    }

    #[test]
    fn augmentation_is_rigid_and_minimum((n, e) in arb_graph(6)) {
        let a = augment(n, 2, &e, &Candidates::default());
        prop_assert!(a.complete, "every graph completes with all non-edges available");
        let mut full = e.clone();
        full.extend(&a.added);
        prop_assert!(analyze(n, 2, &full, None).rigid);
        // No smaller set works: brute force over subsets of non-edges of size |added| - 1.
        let k = a.added.len();
        if k > 0 {
            let non: Vec<[usize; 2]> = complete(n).into_iter().filter(|x| !e.contains(x)).collect();
            let mut any = false;
            for mask in 0u32..(1 << non.len()) {
                if mask.count_ones() as usize != k - 1 { continue; }
                let mut g = PebbleGame::new(n);
                let mut rank = 0;
                for &[u, v] in e.iter().chain(non.iter().enumerate().filter(|(b, _)| mask >> b & 1 == 1).map(|(_, x)| x)) {
                    rank += usize::from(g.add(u, v));
                }
                any |= rank == max_rank(n, 2);
            }
            prop_assert!(!any, "a set of {} edges suffices", k - 1);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, rng_seed: RngSeed::Fixed(20261216), ..ProptestConfig::default() })]

    /// The rigid component of edge uv is {u, v} and every x whose distances
    /// to u and to v are both implied (adding ux or vx keeps the rank).
    #[test]
    fn rigid_components_match_the_span_definition((n, e) in arb_graph(8)) {
        let comps = analyze(n, 2, &e, None).rigid_components.expect("2-D");
        let rank = generic_rank(n, 2, &e);
        let implied = |a: usize, b: usize| {
            let mut f = e.clone();
            f.push([a, b]);
            generic_rank(n, 2, &f) == rank
        };
        for &[u, v] in &e {
            let want: Vec<usize> = (0..n)
                .filter(|&x| x == u || x == v || (implied(u, x) && implied(v, x)))
                .collect();
            let holding: Vec<&Vec<usize>> =
                comps.iter().filter(|c| c.contains(&u) && c.contains(&v)).collect();
            prop_assert_eq!(holding.len(), 1, "edge {:?} in one component", [u, v]);
            prop_assert_eq!(holding[0], &want);
        }
    }
}

#[test]
fn two_tetrahedra_on_a_hinge_are_two_components_sharing_the_hinge() {
    let tet = |v: [usize; 4]| -> Vec<[usize; 2]> {
        let mut e = Vec::new();
        for a in 0..4 {
            for b in a + 1..4 {
                e.push([v[a].min(v[b]), v[a].max(v[b])]);
            }
        }
        e
    };
    let mut hinge = tet([0, 1, 2, 3]);
    hinge.extend(tet([0, 1, 4, 5]).into_iter().filter(|&x| x != [0, 1]));
    let r = analyze(6, 3, &hinge, None);
    assert!(!r.rigid);
    assert_eq!(
        r.rigid_components,
        Some(vec![vec![0, 1, 2, 3], vec![0, 1, 4, 5]])
    );
    // Sharing a triangle instead pins the bodies: one component.
    let mut face = tet([0, 1, 2, 3]);
    let other: Vec<[usize; 2]> = tet([0, 1, 2, 4])
        .into_iter()
        .filter(|x| !face.contains(x))
        .collect();
    face.extend(other);
    let r = analyze(5, 3, &face, None);
    assert!(r.minimally_rigid);
    assert_eq!(r.rigid_components, Some(vec![vec![0, 1, 2, 3, 4]]));
    // An isolated vertex is a component by itself, and so is a lone edge.
    let r = analyze(7, 3, &[face.clone(), vec![[5, 6]]].concat(), None);
    assert_eq!(
        r.rigid_components,
        Some(vec![vec![0, 1, 2, 3, 4], vec![5, 6]])
    );
    let r = analyze(6, 3, &face, None);
    assert_eq!(r.rigid_components, Some(vec![vec![0, 1, 2, 3, 4], vec![5]]));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: RngSeed::Fixed(20261216), ..ProptestConfig::default() })]

    /// From 3-D on, the components are exactly the maximal vertex sets whose
    /// every pair is implied, each pair tested by the rank of the framework
    /// with that pair added (elimination, not the kernel), the maximal sets
    /// found by brute force over all subsets.
    #[test]
    fn rigid_components_in_3d_and_4d_are_the_maximal_implied_cliques(
        (n, e) in arb_graph(7), d in 3usize..=4,
    ) {
        let comps = analyze(n, d, &e, None).rigid_components.expect("small enough");
        let rank = generic_rank(n, d, &e);
        let implied_pair = |a: usize, b: usize| {
            let mut f = e.clone();
            if !f.contains(&[a, b]) {
                f.push([a, b]);
            }
            generic_rank(n, d, &f) == rank
        };
        let implied: Vec<Vec<bool>> = (0..n)
            .map(|a| (0..n).map(|b| a == b || implied_pair(a.min(b), a.max(b))).collect())
            .collect();
        let clique = |mask: u32| {
            (0..n).all(|a| (0..n).all(|b| a == b || mask >> a & 1 == 0 || mask >> b & 1 == 0 || implied[a][b]))
        };
        let mut want: Vec<Vec<usize>> = (1u32..(1 << n))
            .filter(|&m| clique(m) && (0..n).all(|v| m >> v & 1 == 1 || !clique(m | 1 << v)))
            .map(|m| (0..n).filter(|&v| m >> v & 1 == 1).collect())
            .collect();
        want.sort();
        prop_assert_eq!(comps, want);
    }
}

/// At sizes where the game re-bases its rigid clusters, its rank and its
/// redundant edges (in input order) equal exact elimination over F_p.
#[test]
fn pebble_game_agrees_with_elimination_on_large_graphs() {
    use connctl::deadline::Deadline;
    use connctl::rigidity::modular::generic_basis;
    use connctl::workloads::{laman, random_2n};
    for (n, e) in [(2000, random_2n(2000, 11)), (2000, laman(2000, 12))] {
        let r = analyze(n, 2, &e, None);
        let (basis, redundant) = generic_basis(n, 2, &e, &Deadline::never()).unwrap();
        assert_eq!(r.rank, basis.rank());
        assert_eq!(r.redundant_edges, redundant);
    }
}

/// On the line, rigid means connected: the rank is n minus the components,
/// the redundant edges are the ones closing a cycle, and the components are
/// the connected ones; the numeric rank at random points agrees.
#[test]
fn on_the_line_rigid_means_connected() {
    // Two components: a 4-cycle 0-1-2-3 (one cycle-closing edge) and 4-5.
    let e = [[0, 1], [1, 2], [2, 3], [3, 0], [4, 5]];
    let r = analyze(6, 1, &e, None);
    assert_eq!((r.rank, r.max_rank, r.rigid), (4, 5, false));
    assert_eq!(r.method, Method::Components);
    assert_eq!(r.redundant_edges, vec![[3, 0]]);
    assert_eq!(r.rigid_components, Some(vec![vec![0, 1, 2, 3], vec![4, 5]]));
    let numeric = numeric_rank(&rigidity_matrix(&generic_positions(6, 1, 9), &e));
    assert_eq!(numeric, 4);
    let mut joined = e.to_vec();
    joined.push([2, 5]);
    let r = analyze(6, 1, &joined, None);
    assert!(r.rigid && !r.minimally_rigid && r.rank == 5);
    let path: Vec<[usize; 2]> = (1..7).map(|i| [i - 1, i]).collect();
    assert!(analyze(7, 1, &path, None).minimally_rigid);
}

/// A d-dimensional Henneberg (trilateration) construction: K_{d+1}, then each
/// new vertex joined to d earlier ones. Minimally rigid in dimension d, with
/// dn - d(d+1)/2 edges; one edge fewer is flexible.
fn trilateration(n: usize, d: usize, seed: u64) -> Vec<[usize; 2]> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut e = complete(d + 1);
    for v in d + 1..n {
        let mut earlier: Vec<usize> = (0..v).collect();
        for k in 0..d {
            let pick = rng.random_range(k..v);
            earlier.swap(k, pick);
        }
        e.extend(earlier[..d].iter().map(|&u| [u, v]));
    }
    e
}

#[test]
fn trilaterations_are_minimally_rigid_in_every_dimension() {
    for d in [4, 5, 7] {
        let n = 3 * d;
        let e = trilateration(n, d, d as u64);
        assert_eq!(e.len(), max_rank(n, d));
        let r = analyze(n, d, &e, None);
        assert!(r.minimally_rigid, "d = {d}");
        assert_eq!(r.method, Method::GenericRankModP);
        assert_eq!(r.rigid_components, Some(vec![(0..n).collect()]), "d = {d}");
        let r = analyze(n, d, &e[..e.len() - 1], None);
        assert_eq!(r.rank, max_rank(n, d) - 1, "d = {d}");
        // K_{d+2} has one edge more than its rank: exactly one is redundant.
        let r = analyze(d + 2, d, &complete(d + 2), None);
        assert!(r.rigid && r.redundant_edges.len() == 1, "d = {d}");
    }
}

/// The F_p rank against an independent method, the SVD rank at random real
/// positions, on random graphs in 4-D and 5-D.
#[test]
fn generic_rank_in_higher_dimensions_agrees_with_the_svd() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(77);
    for case in 0..12 {
        let d = 4 + case % 2;
        let n = rng.random_range(d + 1..3 * d);
        let all = complete(n);
        let m = rng.random_range(n..all.len());
        let e: Vec<[usize; 2]> = all
            .into_iter()
            .filter(|_| rng.random_bool(m as f64 / (n * (n - 1) / 2) as f64))
            .collect();
        let numeric = numeric_rank(&rigidity_matrix(&generic_positions(n, d, case as u64), &e));
        assert_eq!(
            generic_rank(n, d, &e),
            numeric,
            "case {case}: n = {n}, d = {d}"
        );
        assert_eq!(analyze(n, d, &e, None).rank, numeric);
    }
}
