//! Vectors on the unit sphere of centred n x r embeddings Y (row-major):
//! edge lengths, L(w) Y, tangent projection, and L-BFGS pairs.

/// Limited-memory BFGS pairs on the sphere, transported by projection.
#[derive(Default)]
pub(super) struct Lbfgs {
    pairs: std::collections::VecDeque<(Vec<f64>, Vec<f64>, f64)>,
}

const LBFGS_MEMORY: usize = 8;

impl Lbfgs {
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }

    pub fn clear(&mut self) {
        self.pairs.clear();
    }

    /// A descent direction in the tangent space at y (two-loop recursion).
    pub fn direction(&self, grad: &[f64], y: &[f64]) -> Vec<f64> {
        let mut d: Vec<f64> = grad.iter().map(|x| -x).collect();
        let mut alphas = Vec::with_capacity(self.pairs.len());
        for (s, yv, rho) in self.pairs.iter().rev() {
            let a = rho * dot(s, &d);
            d.iter_mut().zip(yv).for_each(|(di, yi)| *di -= a * yi);
            alphas.push(a);
        }
        let scale = match self.pairs.back() {
            Some((s, yv, _)) => dot(s, yv) / dot(yv, yv),
            // A first step of length 0.01 on the unit sphere.
            None => 0.01 / dot(grad, grad).sqrt().max(1e-300),
        };
        d.iter_mut().for_each(|x| *x *= scale);
        for ((s, yv, rho), a) in self.pairs.iter().zip(alphas.iter().rev()) {
            let b = rho * dot(yv, &d);
            d.iter_mut().zip(s).for_each(|(di, si)| *di += (a - b) * si);
        }
        tangent(&mut d, y);
        d
    }

    /// Records the step from `old` to `new` with their gradients, all
    /// carried to the tangent space at `new`; skips pairs without curvature.
    pub fn push(&mut self, new: &[f64], old: &[f64], grad_new: &[f64], grad_old: &[f64]) {
        let mut s: Vec<f64> = new.iter().zip(old).map(|(a, b)| a - b).collect();
        tangent(&mut s, new);
        let mut g_old = grad_old.to_vec();
        tangent(&mut g_old, new);
        let yv: Vec<f64> = grad_new.iter().zip(&g_old).map(|(a, b)| a - b).collect();
        let sy = dot(&s, &yv);
        if sy > 1e-12 * dot(&s, &s).sqrt() * dot(&yv, &yv).sqrt() {
            self.pairs.push_back((s, yv, 1.0 / sy));
            if self.pairs.len() > LBFGS_MEMORY {
                self.pairs.pop_front();
            }
        }
    }
}

/// Four independent partial sums, so the compiler can vectorise: the
/// L-BFGS recursion is dot products over n r entries.
pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    acc.iter().sum::<f64>() + tail
}

/// Removes from v its component along the unit vector y (the sphere's normal).
pub(super) fn tangent(v: &mut [f64], y: &[f64]) {
    let a = dot(v, y);
    v.iter_mut().zip(y).for_each(|(vi, yi)| *vi -= a * yi);
}

/// g_e = ||y_i - y_j||^2 for Y stored row-major (n x r).
pub(super) fn lengths(edges: &[[usize; 2]], y: &[f64], r: usize, out: &mut [f64]) {
    for (o, &[i, j]) in out.iter_mut().zip(edges) {
        *o = (0..r).map(|c| (y[i * r + c] - y[j * r + c]).powi(2)).sum();
    }
}

/// out = L(w) Y.
pub(super) fn laplacian_times(
    edges: &[[usize; 2]],
    w: &[f64],
    y: &[f64],
    r: usize,
    out: &mut [f64],
) {
    out.iter_mut().for_each(|x| *x = 0.0);
    for (&[i, j], &we) in edges.iter().zip(w) {
        if we == 0.0 {
            continue;
        }
        for c in 0..r {
            let d = we * (y[i * r + c] - y[j * r + c]);
            out[i * r + c] += d;
            out[j * r + c] -= d;
        }
    }
}

pub(super) fn normalize(y: &mut [f64]) {
    let norm = dot(y, y).sqrt();
    y.iter_mut().for_each(|x| *x /= norm);
}

/// Columns orthogonal to 1, unit Frobenius norm.
pub(super) fn center_normalize(y: &mut [f64], n: usize, r: usize) {
    for c in 0..r {
        let mean = (0..n).map(|i| y[i * r + c]).sum::<f64>() / n as f64;
        (0..n).for_each(|i| y[i * r + c] -= mean);
    }
    let norm = y.iter().map(|x| x * x).sum::<f64>().sqrt();
    y.iter_mut().for_each(|x| *x /= norm);
}
