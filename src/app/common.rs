//! The small vocabulary every use case speaks: positive and finite values,
//! per-agent rows and vectors at their pointers, a failed solve. It imports
//! no use case, so use cases stay siblings.

use schemars::JsonSchema;
use serde::Serialize;

use super::graph_input::MAX_COORD;
use super::row::Entries;
use crate::optimize::team::P3;
use crate::validate::{check_finite, Invalids};

pub(crate) use crate::validate::positive;

pub(crate) fn optional_positive(errs: &mut Invalids, at: &str, v: Option<f64>) {
    if let Some(x) = v {
        positive(errs, at, x);
    }
}

/// Checks rows of one width (pointers `{at}/{i}`); returns them padded to 3.
pub(crate) fn rows_of<R: Entries>(
    errs: &mut Invalids,
    at: &str,
    rows: &[R],
    width: usize,
    why: &str,
) -> Vec<P3> {
    rows.iter()
        .enumerate()
        .map(|(i, r)| {
            checked(
                errs,
                &|| format!("{at}/{i}"),
                r.entries(),
                r.count(),
                width,
                why,
            )
        })
        .collect()
}

/// One vector of `width` entries at `at` (a centre, a velocity, a corner).
pub(crate) fn vector(errs: &mut Invalids, at: &str, v: &[f64], width: usize, why: &str) -> P3 {
    checked(errs, &|| at.to_string(), v, v.len(), width, why)
}

/// The point of a row of `count` entries (`v` the first ones) at the
/// pointer `at` makes, which is built only for an error.
fn checked(
    errs: &mut Invalids,
    at: &dyn Fn() -> String,
    v: &[f64],
    count: usize,
    width: usize,
    why: &str,
) -> P3 {
    if count != width {
        errs.push(
            at(),
            format!("has {count} entries, expected {width} ({why})"),
        );
    }
    let mut p = [0.0; 3];
    for (k, &x) in v.iter().take(3).enumerate() {
        if !x.is_finite() || x.abs() > MAX_COORD {
            check_finite(errs, || format!("{}/{k}", at()), x, MAX_COORD);
        }
        p[k] = x;
    }
    p
}

/// The solve that produced no control.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct FailureWire {
    /// The law that ran it.
    pub law: &'static str,
    /// Its solver status.
    pub status: &'static str,
}
