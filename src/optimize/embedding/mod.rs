//! Large-scale lambda_2-maximising edge weights by the dual embedding
//! (Göring, Helmberg & Wappler 2008; Sun, Boyd, Xiao & Diaconis 2006):
//! low-rank descent on the smoothed dual, with certified bounds.
//!
//! The primal is max over w in W of lambda_2(L(w)), W = {0 <= w <= cap,
//! c^T w = B (or <= B with costs)}. For any X PSD with X 1 = 0, tr X = 1,
//! lambda_2(L(w)) <= <L(w), X> = g(X)^T w with g_e(X) = ||y_i - y_j||^2 for
//! X = Y Y^T, so h(X) = max over W of g(X)^T w bounds the optimum from above,
//! and strong duality makes min h = the optimum. We minimise the smoothed
//! h_mu(X) = max over W of g^T w - mu/2 ||w||^2 (convex in X) over
//! X = Y Y^T, Y in R^{n x r} on the unit sphere, orthogonal to 1 (Burer–
//! Monteiro: with r above the rank of an optimal X, its second-order
//! stationary points are global). Its maximiser w_mu(Y) = proj_W(g / mu) is
//! the primal iterate; by minimax it maximises lambda_2 - mu/2 ||w||^2 at
//! the saddle point, so it is within mu/2 ||w||^2 of optimal. mu shrinks
//! fourfold whenever that slack exceeds a tenth of the certified gap.
//!
//! Both bounds are certified at every check: the lower one is lambda_2 of
//! the returned weights (sparse Lanczos), the upper one is h(Y Y^T), exact
//! for any Y. Each descent step costs O(m r). Two details matter in
//! practice: the random start is low-pass filtered (the optimal Y spans the
//! lowest Laplacian modes), and the lower bound also tries w at 4 mu and
//! 16 mu for the same Y, because w_mu(Y) is 1/mu-sensitive to errors in Y
//! while the upper bound wants mu small. A stall (no descent even along the
//! gradient, four times in a row with mu shrinking) ends as
//! `SolvedInaccurate` with its bracket.

use rand::{Rng, SeedableRng};

mod sphere;

use sphere::{center_normalize, dot, laplacian_times, lengths, normalize, tangent, Lbfgs};

use super::feasible::Feasible;
use super::{edge_weights, supergradient, SolveStatus};
use crate::deadline::Deadline;
use crate::graph::Graph;
use crate::spectral::{self, SpectralError};

/// Options of [`solve`], with defaults for n in the thousands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Stop when (upper - lower) <= rel_tol * upper. Default 1e-3.
    pub rel_tol: f64,
    /// Columns of Y. Default 24: 16 took twice the steps and 32 cost more
    /// per step on random geometric graphs with n = 1000.
    pub rank: usize,
    /// Descent steps in all. Default 20000.
    pub max_iter: usize,
    /// Descent steps between certified checks (a sparse lambda_2 solve per
    /// candidate, four candidates). Default 100.
    pub check_every: usize,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            rel_tol: 1e-3,
            rank: 24,
            max_iter: 20_000,
            check_every: 100,
        }
    }
}

/// Descends the smoothed dual over low-rank embeddings; returns the certified bracket.
pub fn solve(
    p: &edge_weights::Problem,
    opts: &Options,
    deadline: &Deadline,
) -> Result<supergradient::Outcome, SpectralError> {
    let g = &p.graph;
    let (n, m, r) = (g.n(), g.m(), opts.rank.min(g.n() - 1).max(1));
    let edges = g.edges();
    let set = Feasible::of(p);
    // The uniform weights (projected onto W) are feasible and certified
    // first, before any descent work: a solve that runs out of time still
    // answers them, with their lambda_2 as the lower bound, never zeros.
    let mut certified = Certified::new(m);
    certified.offer(g, &[&set.uniform(m)], deadline)?;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0x5eed);
    let mut y: Vec<f64> = (0..n * r).map(|_| rng.random::<f64>() - 0.5).collect();
    center_normalize(&mut y, n, r);
    // The filter only shortens the descent: it gets a quarter of the time.
    smooth_start(edges, &set, &mut y, n, r, &deadline.early(0.25));
    let mut at = Point::new(m, n * r);
    at.eval(edges, &set, &y, r, f64::INFINITY);
    let mut upper = at.upper(&set);
    // First smoothing: the slack mu/2 ||w||^2 is half the bound at the start.
    let mut mu = 0.5 * upper / set.max_norm2(m);
    at.eval(edges, &set, &y, r, mu);
    let mut trial = Point::new(m, n * r);
    let mut ty = vec![0.0; n * r];
    let mut memory = Lbfgs::default();
    // Ergodic average of the primal iterates of the current smoothing stage:
    // single iterates w_mu(Y) are 1/mu-sensitive to Y, their average is not.
    let (mut avg, mut avg_count) = (vec![0.0; m], 0usize);
    let (mut iterations, mut stalls) = (0, 0);
    let status = 'descent: loop {
        if iterations >= opts.max_iter {
            break SolveStatus::MaxIterations;
        }
        if deadline.expired() {
            break SolveStatus::MaxTime;
        }
        iterations += 1;
        let d = memory.direction(&at.grad, &y);
        let slope = dot(&at.grad, &d);
        let mut t = 1.0;
        let accepted = loop {
            // Each trial is O(m r) and a line search may halve t thirty
            // times: on millions of edges that alone outlasts a deadline.
            if deadline.expired() {
                break 'descent SolveStatus::MaxTime;
            }
            ty.iter_mut()
                .zip(y.iter().zip(&d))
                .for_each(|(o, (a, b))| *o = a + t * b);
            // The direction is orthogonal to 1 (L(w) 1 = 0), so only the
            // norm needs restoring; the centring is renewed at each check.
            normalize(&mut ty);
            trial.value_at(edges, &set, &ty, r, mu);
            if trial.value <= at.value + 1e-4 * t * slope {
                trial.gradient(edges, &ty, r);
                break true;
            }
            // Near the minimiser h_mu changes below its rounding while the
            // gradient still points the way: accept on the approximate Wolfe
            // conditions (Hager & Zhang 2005), which test slopes, not values.
            if trial.value <= at.value + 1e-12 * at.value.abs() {
                trial.gradient(edges, &ty, r);
                let s = dot(&trial.grad, &d);
                if (0.9 * slope..=-0.8 * slope).contains(&s) {
                    break true;
                }
            }
            t *= 0.5;
            if t < 1e-10 {
                break false;
            }
        };
        let stalled = !accepted;
        if stalled {
            if !memory.is_empty() {
                memory.clear();
                continue;
            }
            // No descent along the gradient itself: h_mu is minimised to
            // rounding, so only a smaller mu can close the gap.
            stalls += 1;
        } else {
            stalls = 0;
            memory.push(&ty, &y, &trial.grad, &at.grad);
            std::mem::swap(&mut y, &mut ty);
            std::mem::swap(&mut at, &mut trial);
            avg.iter_mut().zip(&at.w).for_each(|(a, b)| *a += b);
            avg_count += 1;
        }
        if stalled || iterations % opts.check_every == 0 {
            center_normalize(&mut y, n, r);
            at.eval(edges, &set, &y, r, mu);
            upper = upper.min(at.upper(&set));
            let mean: Vec<f64> = avg.iter().map(|a| a / avg_count.max(1) as f64).collect();
            // w_mu(Y) is 1/mu-sensitive to Y: a coarser smoothing of the
            // same Y often certifies more while the small mu serves the bound.
            let coarse: Vec<Vec<f64>> = [4.0, 16.0]
                .iter()
                .map(|k| at.weights_at(&set, k * mu))
                .collect();
            match certified.offer(g, &[&at.w, &mean, &coarse[0], &coarse[1]], deadline) {
                Err(SpectralError::TimedOut) => break SolveStatus::MaxTime,
                r => r?,
            }
            if upper - certified.lower <= opts.rel_tol * upper {
                break SolveStatus::Solved;
            }
            if stalls >= MAX_STALLS {
                break SolveStatus::SolvedInaccurate;
            }
            // Shrink the smoothing once its slack at the iterate no longer
            // dominates the gap; restart the average and the curvature pairs.
            if stalled || 0.5 * mu * dot(&at.w, &at.w) > 0.1 * (upper - certified.lower) {
                mu *= 0.25;
                at.eval(edges, &set, &y, r, mu);
                memory.clear();
                avg.iter_mut().for_each(|a| *a = 0.0);
                avg_count = 0;
            }
        }
    };
    if status != SolveStatus::MaxTime && iterations < opts.check_every {
        // Stopped before any check: certify the last iterate too.
        certified.offer(g, &[&at.w], deadline)?;
    }
    Ok(supergradient::Outcome {
        status,
        weights: certified.best,
        lower_bound: certified.lower,
        upper_bound: upper,
        iterations,
    })
}

/// Steps of the low-pass filter applied to the random start.
const START_STEPS: usize = 50;

/// Damps the high-frequency part of a random start: the optimal Y spans
/// the lowest Laplacian modes, and O(m r) filter steps Y <- (I - L/g) Y
/// (g a Gershgorin bound on L of the uniform feasible weights) remove what
/// would cost the descent thousands of its own steps.
fn smooth_start(
    edges: &[[usize; 2]],
    set: &Feasible,
    y: &mut [f64],
    n: usize,
    r: usize,
    deadline: &Deadline,
) {
    let m = edges.len();
    let mut w = vec![0.0; m];
    let mut guess = f64::NAN;
    set.project(&vec![set.budget; m], &mut guess, &mut w);
    let mut degree = vec![0.0; n];
    for (&[i, j], &we) in edges.iter().zip(&w) {
        degree[i] += we;
        degree[j] += we;
    }
    let bound = 2.0 * degree.iter().cloned().fold(0.0, f64::max);
    if bound <= 0.0 {
        return;
    }
    let mut ly = vec![0.0; y.len()];
    for _ in 0..START_STEPS {
        // A step is O(m r): on a complete graph of 2000 nodes the 50 of
        // them take seconds. A start filtered less is still a start.
        if deadline.expired() {
            break;
        }
        laplacian_times(edges, &w, y, r, &mut ly);
        y.iter_mut().zip(&ly).for_each(|(a, b)| *a -= b / bound);
        normalize(y);
    }
    center_normalize(y, n, r);
}

/// Consecutive stalls (each followed by a smaller mu) before giving up.
const MAX_STALLS: usize = 4;

/// The candidate weights of highest lambda_2 so far: the certified lower bound.
struct Certified {
    lower: f64,
    best: Vec<f64>,
    /// The longest one candidate's lambda_2 has taken. Building its
    /// Laplacian and factor cannot poll (on K2000 that is most of a second),
    /// so a candidate starts only while this much time is left: the rate of
    /// this machine under its present load, learned from the work itself.
    slowest: f64,
}

impl Certified {
    fn new(m: usize) -> Self {
        Self {
            lower: 0.0,
            best: vec![0.0; m],
            slowest: 0.0,
        }
    }

    fn offer(
        &mut self,
        g: &Graph,
        candidates: &[&[f64]],
        deadline: &Deadline,
    ) -> Result<(), SpectralError> {
        for &cand in candidates {
            if !deadline.allows(self.slowest) {
                return Err(SpectralError::TimedOut);
            }
            let t0 = std::time::Instant::now();
            // A candidate the eigensolver cannot certify is no candidate;
            // only running out of time ends the solve.
            let l2 = match lambda2_of(g, cand, deadline) {
                Ok(l2) => l2,
                Err(SpectralError::TimedOut) => return Err(SpectralError::TimedOut),
                Err(_) => continue,
            };
            self.slowest = self.slowest.max(t0.elapsed().as_secs_f64());
            if l2 > self.lower {
                self.lower = l2;
                self.best.copy_from_slice(cand);
            }
        }
        Ok(())
    }
}

/// lambda_2 of L(w): the edges of positive weight only, so no weight
/// spans hundreds of orders of magnitude (zero weights removed, not floored).
/// The edges are `g`'s, so distinct and in range: no second validation of
/// millions of them per candidate.
fn lambda2_of(g: &Graph, w: &[f64], deadline: &Deadline) -> Result<f64, SpectralError> {
    let (edges, weights): (Vec<[usize; 2]>, Vec<f64>) = g
        .edges()
        .iter()
        .zip(w)
        .filter(|(_, &x)| x > 0.0 && x.is_finite())
        .map(|(&e, &x)| (e, x))
        .unzip();
    let gw = Graph::from_parts_unchecked(g.n(), edges, weights, false);
    spectral::lambda2(&gw, deadline)
}

/// h_mu and its Riemannian gradient at one Y, with w = w_mu(Y).
struct Point {
    lengths: Vec<f64>,
    w: Vec<f64>,
    scaled: Vec<f64>,
    /// The projection's last multiplier, its next starting guess.
    nu: f64,
    value: f64,
    grad: Vec<f64>,
}

impl Point {
    fn new(m: usize, nr: usize) -> Self {
        Self {
            lengths: vec![0.0; m],
            w: vec![0.0; m],
            scaled: vec![0.0; m],
            nu: f64::NAN,
            value: 0.0,
            grad: vec![0.0; nr],
        }
    }

    /// Value and gradient at Y (mu = infinity computes the lengths only).
    fn eval(&mut self, edges: &[[usize; 2]], set: &Feasible, y: &[f64], r: usize, mu: f64) {
        self.value_at(edges, set, y, r, mu);
        if mu.is_finite() {
            self.gradient(edges, y, r);
        }
    }

    /// h_mu at Y, and w_mu(Y).
    fn value_at(&mut self, edges: &[[usize; 2]], set: &Feasible, y: &[f64], r: usize, mu: f64) {
        lengths(edges, y, r, &mut self.lengths);
        if mu.is_infinite() {
            return;
        }
        self.scaled
            .iter_mut()
            .zip(&self.lengths)
            .for_each(|(s, x)| *s = x / mu);
        set.project(&self.scaled, &mut self.nu, &mut self.w);
        self.value = self
            .lengths
            .iter()
            .zip(&self.w)
            .map(|(a, b)| a * b - 0.5 * mu * b * b)
            .sum();
    }

    /// The gradient at the Y of the last [`Point::value_at`].
    fn gradient(&mut self, edges: &[[usize; 2]], y: &[f64], r: usize) {
        // Danskin: the gradient of h_mu(Y Y^T) in Y is 2 L(w) Y.
        laplacian_times(edges, &self.w, y, r, &mut self.grad);
        self.grad.iter_mut().for_each(|x| *x *= 2.0);
        tangent(&mut self.grad, y);
    }

    /// w_mu'(Y) for another smoothing mu' of the same lengths.
    fn weights_at(&self, set: &Feasible, mu: f64) -> Vec<f64> {
        let scaled: Vec<f64> = self.lengths.iter().map(|x| x / mu).collect();
        let mut w = vec![0.0; scaled.len()];
        let mut guess = self.nu;
        set.project(&scaled, &mut guess, &mut w);
        w
    }

    /// The certified upper bound h(Y Y^T).
    fn upper(&self, set: &Feasible) -> f64 {
        set.linear_max(&self.lengths)
    }
}
