//! The global solve budget: CPU-bound work runs on blocking threads, at most
//! `solve_workers` at once, with at most `max_pending` requests admitted
//! (running or queued), and with the estimated memory of everything admitted
//! within `memory_budget`. Past that, requests wait up to half their time
//! budget and then get a 503 with `Retry-After` instead of queueing without
//! bound or starting with no time left.
//!
//! [`InFlight`] names the requests running now, so a shutdown that gives up
//! on them can say which.

use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use tokio::sync::Semaphore;

use super::error::ApiError;
use crate::cost::Cost;
use crate::deadline::Deadline;

/// How long past its deadline a cooperative solver may take to report its
/// own timeout (with its partial status) before the request answers 504.
pub const GRACE: Duration = Duration::from_millis(250);

/// The global solve budget: how many solves run at once, how many may wait,
/// and how much estimated memory they may hold together.
#[derive(Debug)]
pub struct SolveBudget {
    slots: Arc<Semaphore>,
    workers: usize,
    memory: Arc<Semaphore>,
    memory_mib: u32,
    pending: AtomicUsize,
    max_pending: usize,
}

/// A request's share of the memory budget, released when dropped.
#[derive(Debug)]
pub struct Held {
    _memory: tokio::sync::OwnedSemaphorePermit,
}

/// Releases one admission when the request is done, whatever happened.
struct Admitted<'a>(&'a AtomicUsize);

impl Drop for Admitted<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::AcqRel);
    }
}

impl SolveBudget {
    /// A budget of `workers` concurrent solves, `max_pending` admitted
    /// requests and `memory_bytes` of estimated memory.
    pub fn new(workers: usize, max_pending: usize, memory_bytes: u64) -> Self {
        let memory_mib = (memory_bytes >> 20).clamp(1, u32::MAX as u64) as u32;
        Self {
            slots: Arc::new(Semaphore::new(workers)),
            workers,
            memory: Arc::new(Semaphore::new(memory_mib as usize)),
            memory_mib,
            pending: AtomicUsize::new(0),
            max_pending: max_pending.max(workers),
        }
    }

    /// Requests currently admitted (running or waiting).
    pub fn pending(&self) -> usize {
        self.pending.load(Ordering::Acquire)
    }

    /// Workers running a solve now: a solve's worker is released only when
    /// its blocking work returns, so this reads 0 only once nothing runs.
    pub fn busy_workers(&self) -> usize {
        self.workers.saturating_sub(self.slots.available_permits())
    }

    /// MiB of estimated memory not taken by admitted requests.
    pub fn memory_free_mib(&self) -> usize {
        self.memory.available_permits()
    }

    /// Runs `work` on a blocking thread within `budget`, holding `cost`'s
    /// memory in the memory budget. The closure gets the request's
    /// [`Deadline`] and must poll it in long loops; if it still overruns by
    /// more than [`GRACE`], the request answers 504 and the result is discarded.
    ///
    /// The memory stays taken in the budget after the work is done, as long
    /// as the caller keeps the returned [`Held`]: an answer being sent still
    /// occupies the memory that was counted for it.
    pub async fn run<T, F>(
        &self,
        budget: Duration,
        cost: Cost,
        work: F,
    ) -> Result<(T, Held), ApiError>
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
        // A request waits for memory and a worker at most half its budget:
        // one admitted with a sliver of time left would only overrun it.
        let wait_end = tokio::time::Instant::from_std(start + budget / 2);
        // Admission bounds one request's estimate by the per-request limit,
        // which the configuration keeps within the whole budget.
        let mib = cost.mebibytes().min(self.memory_mib);
        let memory = tokio::time::timeout_at(wait_end, self.memory.clone().acquire_many_owned(mib))
            .await
            .map_err(|_| ApiError::Overloaded)?
            .map_err(|_| ApiError::Internal("memory budget closed".into()))?;
        let permit = tokio::time::timeout_at(wait_end, self.slots.clone().acquire_owned())
            .await
            .map_err(|_| ApiError::Overloaded)?
            .map_err(|_| ApiError::Internal("solve budget closed".into()))?;
        let deadline = Deadline::after(budget.saturating_sub(start.elapsed()));
        let handle = tokio::task::spawn_blocking(move || {
            let _worker = permit;
            work(deadline).map(|out| (out, Held { _memory: memory }))
        });
        match tokio::time::timeout_at(end + GRACE, handle).await {
            Ok(Ok(result)) => result,
            Ok(Err(join)) => Err(ApiError::Internal(format!("solver task failed: {join}"))),
            Err(_) => Err(ApiError::Timeout(budget.as_millis())),
        }
    }
}

/// The requests running now, by path and start time.
#[derive(Debug, Default)]
pub struct InFlight {
    next: AtomicU64,
    running: Mutex<HashMap<u64, (&'static str, Instant)>>,
}

/// Removes its request from [`InFlight`] when dropped.
pub struct Entered<'a> {
    registry: &'a InFlight,
    id: u64,
}

impl Drop for Entered<'_> {
    fn drop(&mut self) {
        if let Ok(mut m) = self.registry.running.lock() {
            m.remove(&self.id);
        }
    }
}

impl InFlight {
    /// Registers a request at `path` until the returned guard drops.
    pub fn enter(&self, path: &'static str) -> Entered<'_> {
        let id = self.next.fetch_add(1, Ordering::Relaxed);
        if let Ok(mut m) = self.running.lock() {
            m.insert(id, (path, Instant::now()));
        }
        Entered { registry: self, id }
    }

    /// How many requests are running.
    pub fn count(&self) -> usize {
        self.running.lock().map_or(0, |m| m.len())
    }

    /// The running requests as `path (running N ms)`, oldest first.
    pub fn describe(&self) -> Vec<String> {
        let Ok(m) = self.running.lock() else {
            return Vec::new();
        };
        let mut v: Vec<_> = m.values().copied().collect();
        v.sort_by_key(|&(_, t)| t);
        v.into_iter()
            .map(|(p, t)| format!("{p} (running {} ms)", t.elapsed().as_millis()))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::AtomicUsize;

    /// Work that counts how many copies of it run at once.
    fn work(
        running: Arc<AtomicUsize>,
        most: Arc<AtomicUsize>,
    ) -> impl FnOnce(Deadline) -> Result<(), ApiError> + Send + 'static {
        move |_| {
            let now = running.fetch_add(1, Ordering::SeqCst) + 1;
            most.fetch_max(now, Ordering::SeqCst);
            std::thread::sleep(Duration::from_millis(150));
            running.fetch_sub(1, Ordering::SeqCst);
            Ok(())
        }
    }

    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn two_requests_that_do_not_fit_together_run_one_after_the_other() {
        // Four workers, but 100 MiB: two 60 MiB requests cannot overlap,
        // two 40 MiB ones can.
        let budget = Arc::new(SolveBudget::new(4, 16, 100 << 20));
        for (mib, expected) in [(60.0, 1), (40.0, 2)] {
            let (running, most) = (Arc::new(AtomicUsize::new(0)), Arc::new(AtomicUsize::new(0)));
            let cost = Cost::memory(mib * MIB);
            let runs: Vec<_> = (0..2)
                .map(|_| {
                    let (b, w) = (budget.clone(), work(running.clone(), most.clone()));
                    tokio::spawn(async move { b.run(Duration::from_secs(5), cost, w).await })
                })
                .collect();
            for r in runs {
                r.await.expect("task").expect("both answered");
            }
            assert_eq!(most.load(Ordering::SeqCst), expected, "{mib} MiB each");
        }
        assert_eq!(budget.memory_free_mib(), 100);
    }

    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn a_request_that_cannot_get_memory_in_half_its_budget_is_a_503() {
        let budget = Arc::new(SolveBudget::new(2, 16, 100 << 20));
        let (running, most) = (Arc::new(AtomicUsize::new(0)), Arc::new(AtomicUsize::new(0)));
        let hold = {
            let (b, w) = (budget.clone(), work(running.clone(), most.clone()));
            tokio::spawn(async move {
                b.run(Duration::from_secs(5), Cost::memory(90.0 * MIB), w)
                    .await
            })
        };
        tokio::time::sleep(Duration::from_millis(30)).await;
        let late = budget
            .run(Duration::from_millis(100), Cost::memory(20.0 * MIB), |_| {
                Ok(())
            })
            .await;
        assert!(matches!(late, Err(ApiError::Overloaded)), "{late:?}");
        hold.await.unwrap().unwrap();
    }

    const MIB: f64 = (1u64 << 20) as f64;
}
