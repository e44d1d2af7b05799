//! Cooperative time budgets for long computations.
//!
//! Iterative numerics poll a [`Deadline`] between iterations and stop with a
//! structured "out of time" result, so a request that timed out does not
//! leave work running on a blocking thread.

use std::time::{Duration, Instant};

/// A point in time after which work should stop; `None` never expires.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Deadline(Option<Instant>);

impl Deadline {
    /// No deadline.
    pub fn never() -> Self {
        Self(None)
    }

    /// A deadline `budget` from now.
    pub fn after(budget: Duration) -> Self {
        Self(Instant::now().checked_add(budget))
    }

    /// True once the deadline has passed.
    pub fn expired(&self) -> bool {
        self.0.is_some_and(|t| Instant::now() >= t)
    }

    /// True when a step estimated at `seconds` fits in the time left: a
    /// kernel that cannot poll checks this before it starts, so it never
    /// runs far past the deadline.
    pub fn allows(&self, seconds: f64) -> bool {
        self.remaining().is_none_or(|r| r.as_secs_f64() >= seconds)
    }

    /// A deadline at `fraction` of the time left: what a computation gets
    /// when the caller must still encode a partial answer after it stops.
    pub fn early(&self, fraction: f64) -> Self {
        match self.remaining() {
            Some(r) => Self::after(r.mul_f64(fraction.clamp(0.0, 1.0))),
            None => Self::never(),
        }
    }

    /// Time left (None: unbounded), for solvers that take a time limit.
    pub fn remaining(&self) -> Option<Duration> {
        self.0.map(|t| t.saturating_duration_since(Instant::now()))
    }
}
