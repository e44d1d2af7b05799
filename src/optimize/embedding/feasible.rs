//! The feasible weights W = {0 <= w <= cap, c^T w = B (or <= B with
//! costs)} and the Euclidean projection onto it.

/// The feasible set W and its Euclidean projection.
pub(super) struct Feasible<'a> {
    pub costs: Option<&'a [f64]>,
    pub budget: f64,
    pub cap: f64,
}

impl Feasible<'_> {
    fn c(&self, k: usize) -> f64 {
        self.costs.map_or(1.0, |c| c[k])
    }

    /// proj_W(y) into `out`: w = clamp(y - nu c, 0, cap) with the budget's
    /// multiplier nu found by safeguarded Newton steps on the piecewise
    /// linear spending (exact once the active set settles), from `guess`.
    pub fn project(&self, y: &[f64], guess: &mut f64, out: &mut [f64]) {
        // Spending at nu, and its slope -sum of c^2 over the unclamped edges.
        let fill = |nu: f64, out: &mut [f64]| -> (f64, f64) {
            let (mut spent, mut slope) = (0.0, 0.0);
            for (k, o) in out.iter_mut().enumerate() {
                let (c, v) = (self.c(k), y[k] - nu * self.c(k));
                *o = v.clamp(0.0, self.cap);
                spent += *o * c;
                if v > 0.0 && v < self.cap {
                    slope -= c * c;
                }
            }
            (spent, slope)
        };
        if self.costs.is_some() && fill(0.0, out).0 <= self.budget {
            *guess = 0.0;
            return;
        }
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (k, &v) in y.iter().enumerate() {
            lo = lo.min((v - self.cap.min(self.budget / self.c(k))) / self.c(k));
            hi = hi.max(v / self.c(k));
        }
        let mut nu = if guess.is_finite() && *guess > lo && *guess < hi {
            *guess
        } else {
            0.5 * (lo + hi)
        };
        for _ in 0..64 {
            let (spent, slope) = fill(nu, out);
            let excess = spent - self.budget;
            if excess.abs() <= 1e-11 * self.budget {
                break;
            }
            if excess > 0.0 {
                lo = nu;
            } else {
                hi = nu;
            }
            let newton = if slope < 0.0 {
                nu - excess / slope
            } else {
                f64::NAN
            };
            nu = if newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            if hi - lo <= 1e-16 * hi.abs().max(lo.abs()) {
                break;
            }
        }
        *guess = nu;
        fill(nu, out);
    }

    /// An upper bound on ||w||^2 over W (max w_k times the total weight),
    /// which scales the first smoothing.
    pub fn max_norm2(&self, m: usize) -> f64 {
        // Greedy on the cheapest edges at the cap is an upper bound when costs differ.
        let cmin = (0..m).map(|k| self.c(k)).fold(f64::INFINITY, f64::min);
        let per = self.cap.min(self.budget / cmin);
        per * (self.budget / cmin).min(per * m as f64)
    }
}
