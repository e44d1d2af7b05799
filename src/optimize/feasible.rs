//! The feasible edge weights W = {0 <= w <= cap, c^T w = B (or <= B with
//! costs)} of the large-scale lambda_2 methods: the Euclidean projection
//! onto W and the maximum of a linear function over it.

/// The feasible set W of an edge-weight problem.
pub(crate) struct Feasible<'a> {
    pub costs: Option<&'a [f64]>,
    pub budget: f64,
    pub cap: f64,
}

impl<'a> Feasible<'a> {
    pub fn of(p: &'a super::edge_weights::Problem) -> Self {
        Self {
            costs: p.costs.as_deref(),
            budget: p.budget,
            cap: p.max_weight.unwrap_or(f64::INFINITY),
        }
    }

    /// The uniform weights over `m` edges, projected onto W: the start of
    /// the large-scale methods and the answer of a solve out of time.
    pub fn uniform(&self, m: usize) -> Vec<f64> {
        let mut w = vec![0.0; m];
        let mut nu = f64::NAN;
        self.project(&vec![self.budget / m.max(1) as f64; m], &mut nu, &mut w);
        w
    }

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

    /// max g^T w over W (fractional knapsack by ratio g/c).
    pub fn linear_max(&self, g: &[f64]) -> f64 {
        let mut order: Vec<usize> = (0..g.len()).collect();
        order.sort_by(|&a, &b| (g[b] / self.c(b)).total_cmp(&(g[a] / self.c(a))));
        let (mut left, mut total) = (self.budget, 0.0);
        for k in order {
            if left <= 0.0 || g[k] <= 0.0 {
                break;
            }
            let take = self.cap.min(left / self.c(k));
            total += take * g[k];
            left -= take * self.c(k);
        }
        total
    }
}
