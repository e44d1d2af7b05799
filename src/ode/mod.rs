//! ODE steppers below both the control laws (the estimator's substeps) and
//! the simulator: fixed-step classical RK4 and adaptive Dormand–Prince 5(4).

mod dopri;

pub use dopri::{dopri5, DopriExhausted, DopriOptions, DopriStats};

/// One classical Runge-Kutta step of y' = f(y), in place.
pub fn rk4_step<E>(
    mut f: impl FnMut(&[f64]) -> Result<Vec<f64>, E>,
    y: &mut [f64],
    h: f64,
) -> Result<(), E> {
    let at = |y: &[f64], k: &[f64], c: f64| -> Vec<f64> {
        y.iter().zip(k).map(|(a, b)| a + c * b).collect()
    };
    let k1 = f(y)?;
    let k2 = f(&at(y, &k1, h / 2.0))?;
    let k3 = f(&at(y, &k2, h / 2.0))?;
    let k4 = f(&at(y, &k3, h))?;
    for i in 0..y.len() {
        y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    Ok(())
}
