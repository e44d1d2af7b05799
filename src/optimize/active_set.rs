//! An exact dual active-set method for the filters' linear programs:
//! min sum_c w_c (x_c - t_c)^2 / 2 subject to rows a_i^T x <= b_i, with
//! w > 0 (a least-distance problem in the metric W).
//!
//! Its dual is a bound-constrained QP in the multipliers: with
//! M = A W^-1 A^T, maximise g(lambda) = -lambda^T M lambda / 2 +
//! lambda^T (A t - b) over lambda >= 0, and x = t - W^-1 A^T lambda. The
//! method (the family of Goldfarb & Idnani 1983 and DAQP, Arnström et al.
//! 2022) keeps a working set S of rows held with equality and walks the
//! dual:
//! - at the maximiser of g over lambda_S (all lambda_S >= 0), the primal x is
//!   computed; the most violated row i is added (its dual gradient is its
//!   violation, so g rises); none violated means x, lambda satisfy the KKT
//!   conditions exactly but for rounding: optimal;
//! - towards the new maximiser, the ratio test stops at the first
//!   multiplier that reaches 0, and that row leaves S;
//! - a row dependent on S (M_SS would be singular) moves lambda along the
//!   null direction (x unchanged, g rising by the violation) until a row of
//!   S leaves; when no row can leave, the violated row is a nonnegative-free
//!   combination of rows held at equality: a Farkas certificate that the
//!   program is infeasible.
//!
//! g never falls, so no working set repeats but on degenerate ties; a cap
//! on the work (counted in flops, declared by the caller) and the deadline
//! end a solve that does not finish, with a status that says so.
//!
//! A warm start is a list of rows believed active (the last tick's): they
//! seed S, rows with negative multipliers leave it first, and the walk goes
//! on as from a cold start, so a stale or foreign list costs iterations,
//! never correctness. M_SS is kept as a Cholesky factor, updated in O(|S|^2)
//! per added or removed row.

use crate::deadline::Deadline;

/// One row `sum a_k x_k <= b`, borrowed from the caller's program.
#[derive(Debug, Clone, Copy)]
pub struct Row<'a> {
    /// Sparse coefficients (column, value).
    pub a: &'a [(usize, f64)],
    /// Right-hand side.
    pub b: f64,
}

/// Squared sine below which a row counts as dependent on the working set
/// (rows are scaled to unit W^-1 norm, so M's diagonal is 1).
/// Nearer dependence would make M_SS too ill-conditioned for x to hold
/// S's rows to FEASIBLE.
const DEPENDENT: f64 = 1e-7;
/// Violation, in the unit-norm row's units, that counts as held.
const FEASIBLE: f64 = 1e-10;

/// How a solve ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The optimum, with the working set's multipliers (row index into the
    /// rows given, multiplier of the row as given, > 0 or 0).
    Optimal {
        /// The inputs.
        x: Vec<f64>,
        /// Rows held with equality by the method and their multipliers.
        multipliers: Vec<(usize, f64)>,
        /// Rows added or removed.
        iterations: u32,
    },
    /// A violated row is a nonnegative combination of rows held with
    /// equality: no x meets every row.
    Infeasible {
        /// Rows added or removed.
        iterations: u32,
    },
    /// The work cap or the deadline came first.
    Stopped {
        /// Rows added or removed.
        iterations: u32,
    },
}

/// A row scaled to unit W^-1 norm, with its scale (row = scaled / scale).
struct Unit {
    a: Vec<(usize, f64)>,
    b: f64,
    scale: f64,
}

/// The Cholesky factor of M_SS, row by row (row r holds r + 1 entries).
#[derive(Default)]
struct Factor {
    rows: Vec<Vec<f64>>,
}

impl Factor {
    fn len(&self) -> usize {
        self.rows.len()
    }

    /// L y = r.
    fn forward(&self, r: &[f64]) -> Vec<f64> {
        let mut y = r.to_vec();
        for (i, row) in self.rows.iter().enumerate() {
            let s: f64 = row[..i].iter().zip(&y[..i]).map(|(l, y)| l * y).sum();
            y[i] = (y[i] - s) / row[i];
        }
        y
    }

    /// L^T z = y.
    fn backward(&self, mut y: Vec<f64>) -> Vec<f64> {
        for i in (0..self.len()).rev() {
            y[i] /= self.rows[i][i];
            let yi = y[i];
            for (k, l) in self.rows[i][..i].iter().enumerate() {
                y[k] -= l * yi;
            }
        }
        y
    }

    /// M_SS^-1 r.
    fn solve(&self, r: &[f64]) -> Vec<f64> {
        self.backward(self.forward(r))
    }

    /// Appends the row whose coupling to S is `m` (and 1 on the diagonal),
    /// or hands back L^-1 m when it depends on S.
    fn append(&mut self, m: &[f64]) -> Result<(), Vec<f64>> {
        let l = self.forward(m);
        let d2 = 1.0 - l.iter().map(|v| v * v).sum::<f64>();
        if d2 <= DEPENDENT {
            return Err(l);
        }
        let mut row = l;
        row.push(d2.sqrt());
        self.rows.push(row);
        Ok(())
    }

    /// Drops row and column `p`: the rows below lose their column p, and
    /// the trailing block absorbs it as a rank-one update.
    fn remove(&mut self, p: usize) {
        self.rows.remove(p);
        let mut x: Vec<f64> = self.rows[p..].iter_mut().map(|r| r.remove(p)).collect();
        for k in 0..x.len() {
            let (head, tail) = self.rows[p..].split_at_mut(k + 1);
            let lkk = head[k][p + k];
            let r = lkk.hypot(x[k]);
            let (c, s) = (r / lkk, x[k] / lkk);
            head[k][p + k] = r;
            for (j, row) in tail.iter_mut().enumerate() {
                let i = k + 1 + j;
                row[p + k] = (row[p + k] + s * x[i]) / c;
                x[i] = c * x[i] - s * row[p + k];
            }
        }
    }
}

/// The solver's state over one program.
struct Walk<'a> {
    w: &'a [f64],
    t: &'a [f64],
    rows: Vec<Unit>,
    set: Vec<usize>,
    lambda: Vec<f64>,
    factor: Factor,
    scratch: Vec<f64>,
    flops: f64,
    iterations: u32,
}

impl Walk<'_> {
    /// M_Si for row i against the working set.
    fn coupling(&mut self, i: usize) -> Vec<f64> {
        for &(c, v) in &self.rows[i].a {
            self.scratch[c] += v / self.w[c];
        }
        let m: Vec<f64> = self
            .set
            .iter()
            .map(|&j| {
                self.rows[j]
                    .a
                    .iter()
                    .map(|&(c, v)| v * self.scratch[c])
                    .sum()
            })
            .collect();
        for &(c, _) in &self.rows[i].a {
            self.scratch[c] = 0.0;
        }
        self.flops += (self.rows[i].a.len() * (1 + self.set.len())) as f64;
        m
    }

    fn add(&mut self, i: usize, lambda: f64) -> Result<(), Vec<f64>> {
        let m = self.coupling(i);
        self.flops += (self.set.len() * self.set.len()) as f64;
        self.factor.append(&m)?;
        self.set.push(i);
        self.lambda.push(lambda);
        self.iterations += 1;
        Ok(())
    }

    fn remove(&mut self, p: usize) {
        self.set.remove(p);
        self.lambda.remove(p);
        self.factor.remove(p);
        self.flops += 2.0 * (self.set.len() * self.set.len()) as f64;
        self.iterations += 1;
    }

    /// The maximiser of g over lambda_S: M_SS lambda = A_S t - b_S.
    fn target(&mut self) -> Vec<f64> {
        let r: Vec<f64> = self
            .set
            .iter()
            .map(|&j| {
                let u = &self.rows[j];
                u.a.iter().map(|&(c, v)| v * self.t[c]).sum::<f64>() - u.b
            })
            .collect();
        self.flops += 2.0 * (self.set.len() * self.set.len()) as f64;
        self.factor.solve(&r)
    }

    /// Walks lambda towards the maximiser over S, dropping each row whose
    /// multiplier reaches 0 first, until the full step is taken.
    fn settle(&mut self) {
        loop {
            let goal = self.target();
            let mut step = 1.0;
            let mut blocking = None;
            for (p, (&now, &to)) in self.lambda.iter().zip(&goal).enumerate() {
                if to < 0.0 {
                    let s = now / (now - to);
                    if s < step {
                        step = s;
                        blocking = Some(p);
                    }
                }
            }
            for (l, to) in self.lambda.iter_mut().zip(&goal) {
                *l += step * (to - *l);
            }
            match blocking {
                None => return,
                Some(p) => self.remove(p),
            }
        }
    }

    /// x = t - W^-1 A_S^T lambda_S.
    fn primal(&mut self) -> Vec<f64> {
        let mut x = self.t.to_vec();
        for (&j, &l) in self.set.iter().zip(&self.lambda) {
            for &(c, v) in &self.rows[j].a {
                x[c] -= l * v / self.w[c];
            }
            self.flops += self.rows[j].a.len() as f64;
        }
        x
    }

    /// The most violated row outside S at x, if any is.
    fn most_violated(&mut self, x: &[f64]) -> Option<(usize, f64)> {
        let mut worst: Option<(usize, f64)> = None;
        for (i, u) in self.rows.iter().enumerate() {
            let v = u.a.iter().map(|&(c, a)| a * x[c]).sum::<f64>() - u.b;
            self.flops += u.a.len() as f64;
            if v > FEASIBLE * (1.0 + u.b.abs())
                && worst.is_none_or(|(_, w)| v > w)
                && !self.set.contains(&i)
            {
                worst = Some((i, v));
            }
        }
        worst
    }

    /// One step of iterative refinement of lambda_S against the residual
    /// of S's rows at x (M_SS's conditioning leaves rounding there), and
    /// the x it gives; rows whose multiplier would turn negative keep it.
    fn refine(&mut self, x: Vec<f64>) -> Vec<f64> {
        let r: Vec<f64> = self
            .set
            .iter()
            .map(|&j| {
                let u = &self.rows[j];
                u.a.iter().map(|&(c, a)| a * x[c]).sum::<f64>() - u.b
            })
            .collect();
        let d = self.factor.solve(&r);
        if self.lambda.iter().zip(&d).any(|(l, d)| l + d < 0.0) {
            return x;
        }
        for (l, d) in self.lambda.iter_mut().zip(&d) {
            *l += d;
        }
        self.primal()
    }

    /// Whether x holds S's rows with equality (to FEASIBLE) and every
    /// multiplier is nonnegative: with no row violated, that is KKT.
    fn holds_its_set(&self, x: &[f64]) -> bool {
        self.set.iter().zip(&self.lambda).all(|(&j, &l)| {
            let u = &self.rows[j];
            let v = u.a.iter().map(|&(c, a)| a * x[c]).sum::<f64>() - u.b;
            l >= 0.0 && (l == 0.0 || v.abs() <= FEASIBLE * (1.0 + u.b.abs()))
        })
    }

    /// Brings row i into S. A row dependent on S first moves lambda along
    /// the null direction (lambda_i up, lambda_S down by M_SS^-1 M_Si) until
    /// a row of S reaches 0 and leaves; Err when none can (infeasible).
    fn bring_in(&mut self, i: usize) -> Result<(), ()> {
        let mut lambda_i = 0.0;
        loop {
            let l = match self.add(i, lambda_i) {
                Ok(()) => return Ok(()),
                Err(l) => l,
            };
            let p = self.factor.backward(l);
            let mut step = f64::INFINITY;
            let mut blocking = None;
            for (k, (&pk, &lk)) in p.iter().zip(&self.lambda).enumerate() {
                if pk > 1e-12 && lk / pk < step {
                    step = lk / pk;
                    blocking = Some(k);
                }
            }
            let Some(k) = blocking else {
                return Err(());
            };
            for (l, pk) in self.lambda.iter_mut().zip(&p) {
                *l = (*l - step * pk).max(0.0);
            }
            lambda_i += step;
            self.remove(k);
        }
    }
}

/// Solves min sum w (x - t)^2 / 2 subject to `rows`, starting from the
/// working set `warm` (indices into `rows`; invalid, repeated or dependent
/// entries are skipped), within `max_flops` and the deadline.
pub fn solve(
    w: &[f64],
    t: &[f64],
    rows: &[Row<'_>],
    warm: &[usize],
    max_flops: f64,
    deadline: &Deadline,
) -> Outcome {
    let mut units = Vec::with_capacity(rows.len());
    for r in rows {
        let norm = r.a.iter().map(|&(c, v)| v * v / w[c]).sum::<f64>().sqrt();
        if norm > 0.0 && norm.is_finite() {
            units.push(Unit {
                a: r.a.iter().map(|&(c, v)| (c, v / norm)).collect(),
                b: r.b / norm,
                scale: norm,
            });
        } else if r.b < -FEASIBLE {
            // 0 <= b fails whatever x is.
            return Outcome::Infeasible { iterations: 0 };
        } else {
            // No coupling to x: never violated, never added.
            units.push(Unit {
                a: Vec::new(),
                b: r.b.max(0.0),
                scale: 1.0,
            });
        }
    }
    let mut walk = Walk {
        w,
        t,
        rows: units,
        set: Vec::new(),
        lambda: Vec::new(),
        factor: Factor::default(),
        scratch: vec![0.0; t.len()],
        flops: 0.0,
        iterations: 0,
    };
    for &i in warm {
        if i < walk.rows.len() && !walk.rows[i].a.is_empty() && !walk.set.contains(&i) {
            // A dependent warm row is simply not taken.
            let _ = walk.add(i, 0.0);
        }
    }
    // Seeding is not a step of the walk: a right warm start takes none.
    walk.iterations = 0;
    // From the warm set's maximiser, rows with negative multipliers leave
    // (worst first) until the rest are nonnegative: a feasible dual start.
    loop {
        let goal = walk.target();
        match goal
            .iter()
            .enumerate()
            .filter(|(_, l)| **l < 0.0)
            .min_by(|a, b| a.1.total_cmp(b.1))
        {
            Some((p, _)) => walk.remove(p),
            None => {
                walk.lambda = goal;
                break;
            }
        }
    }
    let stopped = |walk: &Walk| walk.flops > max_flops || deadline.expired();
    loop {
        if stopped(&walk) {
            return Outcome::Stopped {
                iterations: walk.iterations,
            };
        }
        let x = walk.primal();
        let Some((i, _)) = walk.most_violated(&x) else {
            let x = walk.refine(x);
            if !walk.holds_its_set(&x) {
                // Rounding broke the equalities the walk stands on: say
                // so rather than answer inexactly.
                return Outcome::Stopped {
                    iterations: walk.iterations,
                };
            }
            let multipliers = walk
                .set
                .iter()
                .zip(&walk.lambda)
                .map(|(&j, &l)| (j, l / walk.rows[j].scale))
                .collect();
            return Outcome::Optimal {
                x,
                multipliers,
                iterations: walk.iterations,
            };
        };
        if walk.bring_in(i).is_err() {
            return Outcome::Infeasible {
                iterations: walk.iterations,
            };
        }
        walk.settle();
    }
}
