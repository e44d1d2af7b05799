//! lambda_2 programs solved on a subspace (a cutting-plane, or spectral
//! bundle, method) and certified against the full program.
//!
//! The full constraint lambda_2(L(x)) >= t is an order n - 1 PSD block
//! ([`super::laplacian_sdp`]) whose interior-point cost grows like n^4 and
//! more. For r orthonormal columns V orthogonal to 1, V^T (L(x) - tI) V PSD
//! is implied by the full block, so the program with the small block instead
//! is a relaxation: its optimum bounds the full optimum from above. At its
//! maximiser x, lambda_2(L(x)) itself (one dense eigendecomposition) makes
//! (x, lambda_2) feasible for the full program: a lower bound. When the two
//! agree to the solver's tolerance, x solves the full program, certified.
//! Otherwise the eigenvectors of L(x) below the relaxed t are exactly the
//! directions V missed (each one is a violated cut); they join V and the
//! small program is solved again.
//!
//! Maximising lambda_2 pushes the low eigenvalues together, so the optimal
//! eigenspace is a handful of vectors: V starts as the lowest eigenvectors
//! at x = 0 that the step could bring down to lambda_2, and the rounds add
//! the rest. They converge linearly, as the eigenvectors rotate under the
//! step: on connected teams of 20 to 200 agents the median is 5 to 11
//! rounds at order 11 to 24 (`examples/lambda2_steps.rs`), still 3 to 12
//! times faster than the full program. If V grows past [`MAX_ORDER`] or the
//! rounds run out, the full interior-point program (the reference) answers
//! instead.

use std::time::Instant;

use clarabel::solver::SupportedConeT;
use faer::Mat;

use super::csc::Triplets;
use super::laplacian_sdp::{self, scale, svec_index};
use super::{RunInfo, Settings, SolveStatus};
use crate::deadline::Deadline;

/// Cuts added per round at most (the lowest violated eigenvectors).
const CUTS_PER_ROUND: usize = 6;
/// The largest subspace tried before the full program answers.
pub const MAX_ORDER: usize = 32;
/// Rounds tried before the full program answers.
const MAX_ROUNDS: usize = 16;

/// A lambda_2 program: maximise t - sum_k mu_k x_k^2 / 2 subject to the
/// rows `a`, `b`, `cones` (s = b - A x in the cones) and
/// lambda_2(L(x)) >= t, where L(x) has edge weights `fixed` plus the
/// `variable` terms (column, edge, coefficient) and t is column `tvar`.
#[derive(Clone, Copy)]
pub struct Lambda2Program<'a> {
    /// Rows other than the lambda_2 block, over `tvar + 1` columns.
    pub a: &'a Triplets,
    /// Their right-hand side.
    pub b: &'a [f64],
    /// Their cones.
    pub cones: &'a [SupportedConeT<f64>],
    /// Node count of L.
    pub n: usize,
    /// The column of t (the last one).
    pub tvar: usize,
    /// Weight terms x_col * coefficient on an edge.
    pub variable: &'a [(usize, [usize; 2], f64)],
    /// Constant edge weights.
    pub fixed: &'a [([usize; 2], f64)],
    /// Proximal weights (column, mu).
    pub quadratic: &'a [(usize, f64)],
    /// An outer bound of the feasible set, which picks the start.
    pub reach: &'a dyn Reach,
}

/// A convex set containing the feasible x, through its support function.
pub trait Reach {
    /// max g^T x over the set, for g over the program's columns.
    fn support(&self, g: &[f64]) -> f64;
}

/// Which program to solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Strategy {
    /// The subspace relaxation, certified, with the full program as fallback.
    Subspace,
    /// The full interior-point program (the reference).
    Full,
}

/// Which program gave the answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// The subspace relaxation, certified: its order and rounds.
    Subspace {
        /// Columns of V at the end.
        order: usize,
        /// Small programs solved.
        rounds: usize,
    },
    /// The full interior-point program.
    InteriorPoint,
}

impl Method {
    /// The API's name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Subspace { .. } => "subspace",
            Self::InteriorPoint => "interior_point",
        }
    }
}

/// The answer and how it was found.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// How it ended. For the subspace method the objective is the full
    /// program's value at x and the dual objective the relaxation's bound.
    pub info: RunInfo,
    /// The maximiser, with x[tvar] = lambda_2(L(x)) on the subspace path.
    pub x: Vec<f64>,
    /// Which program answered.
    pub method: Method,
}

/// Solves the program by `strategy`; the full block is laid out along the
/// order `pos` (see [`laplacian_sdp::push_block`]).
pub fn maximize(
    p: &Lambda2Program,
    pos: &[usize],
    strategy: Strategy,
    settings: &Settings,
    deadline: &Deadline,
) -> Outcome {
    if strategy == Strategy::Full {
        return full(p, pos, settings, deadline);
    }
    match subspace(p, settings, deadline) {
        Ok(out) => out,
        Err(spent) => {
            let mut out = full(p, pos, settings, deadline);
            out.info.iterations += spent.iterations;
            out.info.solve_time += spent.solve_time;
            out
        }
    }
}

/// The full program (the reference). Its t is lambda_2 to the solver's
/// feasibility tolerance; the answer reports the exact lambda_2 at its x
/// instead (one eigendecomposition), as the subspace path does, so the two
/// are scored alike.
fn full(p: &Lambda2Program, pos: &[usize], settings: &Settings, deadline: &Deadline) -> Outcome {
    let (mut a, mut b, mut cones) = (p.a.clone(), p.b.to_vec(), p.cones.to_vec());
    laplacian_sdp::push_block(&mut a, &mut b, &mut cones, pos, p.variable, p.fixed, p.tvar);
    let (mut info, mut x) = laplacian_sdp::maximize_t_regularized(
        a,
        &b,
        &cones,
        p.tvar,
        p.quadratic,
        settings,
        deadline,
    );
    if info.status.has_solution() && x.len() == p.tvar + 1 {
        if let Some((w, _)) = spectrum(p, &x) {
            x[p.tvar] = w[0];
            info.objective = w[0] - proximal(p, &x);
        }
    }
    Outcome {
        info,
        x,
        method: Method::InteriorPoint,
    }
}

/// sum_k mu_k x_k^2 / 2.
fn proximal(p: &Lambda2Program, x: &[f64]) -> f64 {
    p.quadratic
        .iter()
        .map(|&(k, mu)| 0.5 * mu * x[k] * x[k])
        .sum()
}

/// L(x) with 1 1^T shifted above the spectrum, so its lowest n - 1
/// eigenpairs are those of L on the complement of 1.
fn shifted_laplacian(p: &Lambda2Program, x: &[f64]) -> Mat<f64> {
    let n = p.n;
    let mut l = Mat::<f64>::zeros(n, n);
    let mut add = |[i, j]: [usize; 2], w: f64| {
        l[(i, i)] += w;
        l[(j, j)] += w;
        l[(i, j)] -= w;
        l[(j, i)] -= w;
    };
    for &(e, w) in p.fixed {
        add(e, w);
    }
    for &(col, e, s) in p.variable {
        add(e, s * x[col]);
    }
    // Gershgorin: every eigenvalue of L is at most the largest absolute row sum.
    let bound = (0..n)
        .map(|i| (0..n).map(|j| l[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let shift = (2.0 * bound + 1.0) / n as f64;
    for j in 0..n {
        for i in 0..n {
            l[(i, j)] += shift;
        }
    }
    l
}

/// The eigenpairs of L(x) on the complement of 1 (ascending; vectors
/// column-major, n per vector).
fn spectrum(p: &Lambda2Program, x: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
    let (mut w, mut v) = crate::spectral::lapack::eigh(&shifted_laplacian(p, x)).ok()?;
    w.truncate(p.n - 1);
    v.truncate(p.n * (p.n - 1));
    w.iter().chain(&v).all(|z| z.is_finite()).then_some((w, v))
}

/// Orthonormal columns (n each, column-major), orthogonal to 1.
struct Basis {
    n: usize,
    cols: Vec<f64>,
}

impl Basis {
    fn order(&self) -> usize {
        self.cols.len() / self.n
    }

    /// Adds `v` orthogonalised against 1 and the basis (twice, for
    /// rounding); false if nothing new is left of it.
    fn push(&mut self, v: &[f64]) -> bool {
        let n = self.n;
        let mut w = v.to_vec();
        for _ in 0..2 {
            let mean = w.iter().sum::<f64>() / n as f64;
            w.iter_mut().for_each(|z| *z -= mean);
            for q in self.cols.chunks_exact(n) {
                let d: f64 = q.iter().zip(&w).map(|(a, b)| a * b).sum();
                w.iter_mut().zip(q).for_each(|(z, a)| *z -= d * a);
            }
        }
        let norm = w.iter().map(|z| z * z).sum::<f64>().sqrt();
        if norm < 1e-8 {
            return false;
        }
        self.cols.extend(w.iter().map(|z| z / norm));
        true
    }

    /// Row i of V.
    fn row(&self, i: usize) -> impl Iterator<Item = f64> + '_ {
        self.cols.chunks_exact(self.n).map(move |q| q[i])
    }
}

/// Appends svec(V^T (L(x) - tI) V) >= 0 and its cone.
fn push_reduced_block(
    p: &Lambda2Program,
    basis: &Basis,
    a: &mut Triplets,
    b: &mut Vec<f64>,
    cones: &mut Vec<SupportedConeT<f64>>,
) {
    let r = basis.order();
    let len = r * (r + 1) / 2;
    let base = a.rows();
    a.set_rows(base + len);
    let start = b.len();
    b.resize(start + len, 0.0);
    // svec(u u^T) for u = V^T (e_i - e_j).
    let outer = |[i, j]: [usize; 2], out: &mut Vec<f64>| {
        let u: Vec<f64> = basis.row(i).zip(basis.row(j)).map(|(x, y)| x - y).collect();
        out.clear();
        out.resize(len, 0.0);
        for c in 0..r {
            for rr in 0..=c {
                out[svec_index(rr, c)] = u[rr] * u[c] * scale(rr, c);
            }
        }
    };
    let mut uu = Vec::with_capacity(len);
    for &(e, w) in p.fixed {
        outer(e, &mut uu);
        b[start..]
            .iter_mut()
            .zip(&uu)
            .for_each(|(z, x)| *z += w * x);
    }
    // One dense row block per column, summed over the column's edges.
    let mut slot: Vec<Option<usize>> = vec![None; p.tvar + 1];
    let mut acc: Vec<(usize, Vec<f64>)> = Vec::new();
    for &(col, e, s) in p.variable {
        outer(e, &mut uu);
        let k = *slot[col].get_or_insert_with(|| {
            acc.push((col, vec![0.0; len]));
            acc.len() - 1
        });
        acc[k].1.iter_mut().zip(&uu).for_each(|(z, x)| *z -= s * x);
    }
    for (col, rows) in acc {
        for (k, v) in rows.into_iter().enumerate() {
            a.push(base + k, col, v);
        }
    }
    for l in 0..r {
        a.push(base + svec_index(l, l), p.tvar, 1.0);
    }
    cones.push(SupportedConeT::PSDTriangleConeT(r));
}

/// The eigenvectors at x = 0 that can become active: to first order
/// lambda_k moves by at most the support of its gradient
/// d(v_k^T L v_k)/dx, so one whose largest fall leaves it above lambda_2's
/// largest rise never binds (up to second-order terms, which the rounds
/// catch). At most [`MAX_ORDER`] of them, and at least two.
fn start(p: &Lambda2Program, w: &[f64], v: &[f64]) -> Vec<usize> {
    let ceiling = w[0] + reach(p, &v[..p.n], 1.0);
    (0..w.len())
        .take_while(|&k| k < 2 || w[k] - reach(p, &v[k * p.n..(k + 1) * p.n], -1.0) <= ceiling)
        .take(MAX_ORDER.min(p.n - 1))
        .collect()
}

/// The support of +-d(q^T L(x) q)/dx over the reach.
fn reach(p: &Lambda2Program, q: &[f64], sign: f64) -> f64 {
    let mut g = vec![0.0; p.tvar + 1];
    for &(col, [i, j], s) in p.variable {
        g[col] += sign * s * (q[i] - q[j]).powi(2);
    }
    p.reach.support(&g)
}

/// clarabel's settings for the small programs. Measured on teams of 10 to
/// 200 agents (`examples/lambda2_steps.rs`): without equilibration they
/// take fewer iterations, and iterative refinement's extra solves were a
/// third of the time; halves the time at n = 50. A less accurate small
/// solve cannot pass as an answer: the lower bound comes from an
/// independent eigendecomposition, so it shows as a wider gap.
fn small_program_settings(settings: &Settings) -> clarabel::solver::DefaultSettings<f64> {
    clarabel::solver::DefaultSettings {
        equilibrate_enable: false,
        iterative_refinement_enable: false,
        ..settings.clarabel()
    }
}

/// The relaxation loop; Err carries the work spent when it gives up.
fn subspace(
    p: &Lambda2Program,
    settings: &Settings,
    deadline: &Deadline,
) -> Result<Outcome, RunInfo> {
    let began = Instant::now();
    let mut spent = RunInfo::not_started();
    if p.n < 3 {
        return Err(spent);
    }
    let zero = vec![0.0; p.tvar + 1];
    let Some((w0, v0)) = spectrum(p, &zero) else {
        return Err(spent);
    };
    let mut basis = Basis {
        n: p.n,
        cols: Vec::new(),
    };
    for k in start(p, &w0, &v0) {
        basis.push(&v0[k * p.n..(k + 1) * p.n]);
    }
    for round in 1..=MAX_ROUNDS {
        let (mut a, mut b, mut cones) = (p.a.clone(), p.b.to_vec(), p.cones.to_vec());
        push_reduced_block(p, &basis, &mut a, &mut b, &mut cones);
        let (info, mut x) = laplacian_sdp::maximize_t_by(
            a,
            &b,
            &cones,
            p.tvar,
            p.quadratic,
            small_program_settings(settings),
            deadline,
        );
        spent.iterations += info.iterations;
        spent.solve_time = began.elapsed();
        if info.status != SolveStatus::Solved || x.iter().any(|z| !z.is_finite()) {
            return Err(spent);
        }
        let Some((w, vecs)) = spectrum(p, &x) else {
            return Err(spent);
        };
        let t_relaxed = x[p.tvar];
        let upper = info.objective.max(info.objective_dual);
        let lower = w[0] - proximal(p, &x);
        let tol = settings.eps_abs + settings.eps_rel * lower.abs().max(1.0);
        if upper - lower <= tol {
            x[p.tvar] = w[0];
            return Ok(Outcome {
                info: RunInfo {
                    status: SolveStatus::Solved,
                    iterations: spent.iterations,
                    solve_time: began.elapsed(),
                    objective: lower,
                    objective_dual: upper,
                    solver: super::Solver::Clarabel,
                },
                x,
                method: Method::Subspace {
                    order: basis.order(),
                    rounds: round,
                },
            });
        }
        let mut added = 0;
        for (k, v) in vecs.chunks_exact(p.n).enumerate() {
            // Eigenvalues a little above t join too: the next iterate is likely to push them below.
            if added == CUTS_PER_ROUND || w[k] >= t_relaxed + (t_relaxed - w[0]) {
                break;
            }
            if basis.order() == MAX_ORDER.min(p.n - 1) {
                return Err(spent);
            }
            added += usize::from(basis.push(v));
        }
        if added == 0 || deadline.expired() {
            return Err(spent);
        }
    }
    Err(spent)
}
