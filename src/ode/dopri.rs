//! Adaptive Dormand-Prince 5(4) (Hairer, Norsett & Wanner, Solving ODEs I,
//! II.5): fifth-order solution, embedded fourth-order error estimate, FSAL,
//! and the standard step-size controller with safety factor 0.9.

/// Tolerances and step bounds; defaults rtol = 1e-6, atol = 1e-9,
/// at most 100 000 steps per call.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DopriOptions {
    /// Relative error tolerance per step.
    pub rtol: f64,
    /// Absolute error tolerance per step.
    pub atol: f64,
    /// Most steps (accepted and rejected) before giving up.
    pub max_steps: usize,
}

impl Default for DopriOptions {
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol: 1e-9,
            max_steps: 100_000,
        }
    }
}

/// Accepted and rejected steps of one call.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct DopriStats {
    /// Steps accepted.
    pub accepted: usize,
    /// Steps rejected by the error estimate.
    pub rejected: usize,
}

const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// Fifth-order weights (the last row of A: FSAL).
const B5: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];
/// Embedded fourth-order weights.
const B4: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// Integrates the autonomous y' = f(y) over a time span `span`, in place.
/// Errors from f end the call; so does running out of `max_steps`
/// ([`DopriExhausted`], converted into the caller's error type).
pub fn dopri5<E: From<DopriExhausted>>(
    mut f: impl FnMut(&[f64]) -> Result<Vec<f64>, E>,
    y: &mut [f64],
    span: f64,
    opts: &DopriOptions,
) -> Result<DopriStats, E> {
    let dim = y.len();
    let mut stats = DopriStats::default();
    if span <= 0.0 || dim == 0 {
        return Ok(stats);
    }
    let scale = |a: f64, b: f64| opts.atol + opts.rtol * a.abs().max(b.abs());
    let mut k: Vec<Vec<f64>> = vec![f(y)?];
    // Initial step: Hairer's heuristic from the sizes of y and f(y).
    let d0 = rms(y.iter().map(|&v| v / scale(v, v)));
    let d1 = rms(y.iter().zip(&k[0]).map(|(&v, &d)| d / scale(v, v)));
    let mut h = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    h = h.min(span);
    let mut t = 0.0;
    while t < span {
        if stats.accepted + stats.rejected >= opts.max_steps {
            return Err(DopriExhausted(stats).into());
        }
        let last = t + h >= span;
        if last {
            h = span - t;
        }
        k.truncate(1);
        for row in &A[1..] {
            let ys: Vec<f64> = (0..dim)
                .map(|i| y[i] + h * k.iter().zip(row).map(|(kr, a)| a * kr[i]).sum::<f64>())
                .collect();
            k.push(f(&ys)?);
        }
        let y5: Vec<f64> = (0..dim)
            .map(|i| y[i] + h * (0..7).map(|r| B5[r] * k[r][i]).sum::<f64>())
            .collect();
        let err = rms((0..dim).map(|i| {
            let e = h * (0..7).map(|r| (B5[r] - B4[r]) * k[r][i]).sum::<f64>();
            e / scale(y[i], y5[i])
        }));
        if err <= 1.0 && err.is_finite() {
            t = if last { span } else { t + h };
            y.copy_from_slice(&y5);
            let fsal = k.pop().expect("seven stages");
            k[0] = fsal;
            stats.accepted += 1;
        } else {
            stats.rejected += 1;
        }
        let factor = if err.is_finite() && err > 0.0 {
            (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
        } else if err == 0.0 {
            5.0
        } else {
            0.2
        };
        h *= factor;
    }
    Ok(stats)
}

/// The step budget ran out before the span was covered.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DopriExhausted(pub DopriStats);

fn rms(it: impl Iterator<Item = f64>) -> f64 {
    let (mut s, mut n) = (0.0, 0usize);
    for v in it {
        s += v * v;
        n += 1;
    }
    (s / n.max(1) as f64).sqrt()
}
