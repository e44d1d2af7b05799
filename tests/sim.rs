//! The integrators against closed forms: the harmonic oscillator
//! y'' = -y (exact solution cos t, -sin t), y' = -y, and the integral of a
//! narrow Gaussian pulse that only a rejected step can resolve.

use connctl::sim::{dopri5, rk4_step, DopriExhausted, DopriOptions};
use std::convert::Infallible;

fn oscillator(y: &[f64]) -> Result<Vec<f64>, Infallible> {
    Ok(vec![y[1], -y[0]])
}

fn rk4_error(steps: usize) -> f64 {
    let t = 2.0;
    let h = t / steps as f64;
    let mut y = vec![1.0, 0.0];
    for _ in 0..steps {
        let Ok(()) = rk4_step(oscillator, &mut y, h);
    }
    (y[0] - t.cos()).hypot(y[1] + t.sin())
}

#[test]
fn rk4_is_fourth_order() {
    let (coarse, fine) = (rk4_error(20), rk4_error(40));
    let order = (coarse / fine).log2();
    assert!((order - 4.0).abs() < 0.1, "observed order {order}");
}

#[derive(Debug)]
struct Exhausted;

impl From<DopriExhausted> for Exhausted {
    fn from(_: DopriExhausted) -> Self {
        Exhausted
    }
}

#[test]
fn dormand_prince_meets_its_tolerance_and_adapts() {
    for rtol in [1e-4, 1e-8] {
        let opts = DopriOptions {
            rtol,
            atol: rtol * 1e-3,
            ..DopriOptions::default()
        };
        let mut y = vec![1.0, 0.0];
        let t = 10.0;
        let stats = dopri5(
            |y: &[f64]| Ok::<_, Exhausted>(vec![y[1], -y[0]]),
            &mut y,
            t,
            &opts,
        )
        .unwrap();
        let err = (y[0] - t.cos()).hypot(y[1] + t.sin());
        // Global error grows with the number of steps; 100x the local tolerance is generous.
        assert!(err < 100.0 * rtol, "rtol {rtol}: error {err}");
        assert!(stats.accepted > 0);
        if rtol < 1e-6 {
            assert!(
                stats.accepted > 50,
                "tight tolerances need more steps: {stats:?}"
            );
        }
    }
}

#[test]
fn dormand_prince_reports_an_exhausted_step_budget() {
    let opts = DopriOptions {
        max_steps: 3,
        ..DopriOptions::default()
    };
    let mut y = vec![1.0];
    let out = dopri5(
        |y: &[f64]| Ok::<_, Exhausted>(vec![-1e4 * y[0]]),
        &mut y,
        10.0,
        &opts,
    );
    assert!(out.is_err());
}

#[test]
fn dormand_prince_decays_exponentially() {
    let mut y = vec![1.0];
    dopri5(
        |y: &[f64]| Ok::<_, Exhausted>(vec![-y[0]]),
        &mut y,
        3.0,
        &DopriOptions::default(),
    )
    .unwrap();
    assert!((y[0] - (-3.0f64).exp()).abs() < 1e-7);
}

#[test]
fn dormand_prince_rejects_the_step_that_lands_on_a_pulse() {
    // y = (t, x) with x' = A exp(-((t - 1) / w)^2): flat until t ~ 1, where the
    // steps have grown fivefold per step, so the first stage to land on the
    // pulse makes a step whose error estimate fails and must be redone
    // smaller. The integral over [0, 2] is A w sqrt(pi) erf(1 / w), and
    // erf(1 / w) = 1 to double precision at w = 0.1.
    let (a, w) = (10.0, 0.1);
    let opts = DopriOptions {
        rtol: 1e-9,
        atol: 1e-12,
        ..DopriOptions::default()
    };
    let mut y = vec![0.0, 0.0];
    let stats = dopri5(
        |y: &[f64]| Ok::<_, Exhausted>(vec![1.0, a * (-((y[0] - 1.0) / w).powi(2)).exp()]),
        &mut y,
        2.0,
        &opts,
    )
    .unwrap();
    let exact = a * w * std::f64::consts::PI.sqrt();
    assert!((y[0] - 2.0).abs() < 1e-12, "{y:?}");
    assert!(
        (y[1] - exact).abs() < 1e-6 * exact,
        "{} against {exact}: {stats:?}",
        y[1]
    );
    assert!(stats.rejected > 0, "{stats:?}");
}
