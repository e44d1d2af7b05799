//! Ends a clarabel solve before an iteration its time limit no longer fits.
//!
//! clarabel reads its `time_limit` between iterations, so an iteration
//! begun just before the limit runs to its end. One iteration of a large
//! program is a KKT factorisation that cannot poll; on a loaded machine it
//! takes seconds, and the work outlives the request's answer (a 560-agent
//! crowd QP left 0.33 CPU-s running a second after its 504 with every core
//! busy). The pacer learns the longest iteration from the solve itself, on
//! this machine under its present load, and stops before one that would
//! end past the limit. Such a solve ends as clarabel's own limit ends it:
//! [`super::SolveStatus::MaxTime`].

use std::time::{Duration, Instant};

use clarabel::solver::{DefaultSolver, IPSolver};

/// The pacing of one solve: its end and the longest iteration seen.
#[derive(Debug, Clone, Copy)]
struct Pacer {
    end: Instant,
    last: Instant,
    longest: Duration,
}

impl Pacer {
    /// A solve starting at `start` that must end by `end`.
    fn new(start: Instant, end: Instant) -> Self {
        Self {
            end,
            last: start,
            longest: Duration::ZERO,
        }
    }

    /// Called between iterations at `now`: whether to stop. The first call
    /// comes after clarabel's initial point, one factorisation and solve,
    /// so even the first iteration is judged by a measured one.
    fn stop_at(&mut self, now: Instant) -> bool {
        self.longest = self.longest.max(now.saturating_duration_since(self.last));
        self.last = now;
        now.checked_add(self.longest).is_none_or(|t| t > self.end)
    }
}

/// Solves, stopping before an iteration that would end after `end`
/// (`None`: no limit, clarabel's own checks only).
pub(crate) fn solve(solver: &mut DefaultSolver<f64>, end: Option<Instant>) {
    if let Some(end) = end {
        let mut pacer = Pacer::new(Instant::now(), end);
        solver.set_termination_callback(move |_| pacer.stop_at(Instant::now()));
    }
    solver.solve();
}

/// `limit` seconds after `began` (clarabel's `time_limit` is infinite when
/// unset).
pub(crate) fn end_of(began: Instant, limit: f64) -> Option<Instant> {
    (limit.is_finite() && limit >= 0.0)
        .then(|| began.checked_add(Duration::from_secs_f64(limit)))
        .flatten()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ms(t: u64) -> Duration {
        Duration::from_millis(t)
    }

    #[test]
    fn stops_before_the_iteration_that_would_overrun() {
        let t0 = Instant::now();
        let mut p = Pacer::new(t0, t0 + ms(1000));
        // Iterations of 300 ms: after the third (at 900 ms) a fourth would
        // end at 1200 ms.
        assert!(!p.stop_at(t0 + ms(300)));
        assert!(!p.stop_at(t0 + ms(600)));
        assert!(p.stop_at(t0 + ms(900)));
    }

    #[test]
    fn judges_by_the_longest_iteration_not_the_last() {
        let t0 = Instant::now();
        let mut p = Pacer::new(t0, t0 + ms(1000));
        assert!(!p.stop_at(t0 + ms(400)));
        // A fast iteration (50 ms) does not make the next 400 ms one fit.
        assert!(p.stop_at(t0 + ms(650)));
    }

    #[test]
    fn an_iteration_that_ends_exactly_at_the_limit_may_start() {
        let t0 = Instant::now();
        let mut p = Pacer::new(t0, t0 + ms(1000));
        assert!(!p.stop_at(t0 + ms(500)));
        assert!(p.stop_at(t0 + ms(501)));
    }

    #[test]
    fn a_solve_past_its_end_stops_before_its_first_iteration_as_max_time() {
        use crate::optimize::tests::small_qp;
        use crate::optimize::{Settings, SolveStatus};
        let mut free = small_qp(&Settings::default());
        solve(&mut free, None);
        assert_eq!(
            SolveStatus::from_clarabel(free.solution.status),
            SolveStatus::Solved
        );
        assert!((free.solution.x[0] - 1.0).abs() < 1e-6);

        let mut late = small_qp(&Settings::default());
        solve(&mut late, Some(Instant::now()));
        assert_eq!(late.solution.iterations, 0);
        assert_eq!(
            SolveStatus::from_clarabel(late.solution.status),
            SolveStatus::MaxTime
        );
    }

    #[test]
    fn no_limit_no_end() {
        let t0 = Instant::now();
        assert_eq!(end_of(t0, f64::INFINITY), None);
        assert_eq!(end_of(t0, 2.5), Some(t0 + ms(2500)));
    }
}
