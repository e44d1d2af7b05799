//! The global solve budget: CPU-bound work runs on blocking threads, at most
//! `solve_workers` at once, with at most `max_pending` requests admitted
//! (running or queued). Past that, requests get an immediate 503 with
//! `Retry-After` instead of queueing without bound.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Instant;

use tokio::sync::Semaphore;

use super::error::ApiError;
use crate::deadline::Deadline;

/// The global solve budget: how many solves run at once and how many may wait.
#[derive(Debug)]
pub struct SolveBudget {
    slots: Arc<Semaphore>,
    pending: AtomicUsize,
    max_pending: usize,
}

/// Releases one admission when the request is done, whatever happened.
struct Admitted<'a>(&'a AtomicUsize);

impl Drop for Admitted<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::AcqRel);
    }
}

impl SolveBudget {
    /// A budget of `workers` concurrent solves and `max_pending` admitted requests.
    pub fn new(workers: usize, max_pending: usize) -> Self {
        Self {
            slots: Arc::new(Semaphore::new(workers)),
            pending: AtomicUsize::new(0),
            max_pending: max_pending.max(workers),
        }
    }

    /// Requests currently admitted (running or waiting).
    pub fn pending(&self) -> usize {
        self.pending.load(Ordering::Acquire)
    }

    /// Runs `work` on a blocking thread within `budget`. The closure gets the
    /// request's [`Deadline`] and must poll it in long loops; if it still
    /// overruns, the request answers 504 and the result is discarded.
    pub async fn run<T, F>(&self, budget: std::time::Duration, work: F) -> Result<T, ApiError>
    where
        T: Send + 'static,
        F: FnOnce(Deadline) -> Result<T, ApiError> + Send + 'static,
    {
        let admitted = self.pending.fetch_add(1, Ordering::AcqRel) + 1;
        let _guard = Admitted(&self.pending);
        if admitted > self.max_pending {
            return Err(ApiError::Overloaded);
        }
        let start = Instant::now();
        let end = tokio::time::Instant::from_std(start + budget);
        let permit = tokio::time::timeout_at(end, self.slots.clone().acquire_owned())
            .await
            .map_err(|_| ApiError::Overloaded)?
            .map_err(|_| ApiError::Internal("solve budget closed".into()))?;
        let deadline = Deadline::after(budget.saturating_sub(start.elapsed()));
        let handle = tokio::task::spawn_blocking(move || {
            let _permit = permit;
            work(deadline)
        });
        // A little grace past the deadline lets a cooperative solver report
        // its own timeout (with its partial status) before we give up on it.
        let grace = end + std::time::Duration::from_millis(250);
        match tokio::time::timeout_at(grace, handle).await {
            Ok(Ok(result)) => result,
            Ok(Err(join)) => Err(ApiError::Internal(format!("solver task failed: {join}"))),
            Err(_) => Err(ApiError::Timeout(budget.as_millis())),
        }
    }
}
