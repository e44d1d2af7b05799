//! The comparison metrics (section 5 of the design notes), accumulated per
//! control period.
//!
//! The communication graph the metrics watch is the disk graph of the
//! scenario's range R: `connected` and link breaks use unit weights (a link
//! is up or down), lambda_2 uses the smooth weights of
//! [`ProximityWeight::Smooth`] (so it falls continuously as links stretch).
//! Invasiveness compares each control with the law's nominal task law
//! evaluated at the same positions (laws without a nominal report none).

use super::Scenario;
use crate::control::laws::EstimatorReport;
use crate::control::{disk_graph, norm2, sub, Controller, Law, P3};
use crate::deadline::Deadline;
use crate::graph::builders::ProximityWeight;
use crate::graph::Graph;
use crate::optimize::SolveStatus;
use crate::sim::Record;

/// Everything a comparison table shows about one run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Metrics {
    /// Smallest lambda_2 over the run.
    pub lambda2_min: f64,
    /// lambda_2 at the end.
    pub lambda2_final: f64,
    /// Communication links (disk graph of R) lost from one period to the next.
    pub link_breaks: usize,
    /// Time (s) the communication graph was disconnected.
    pub time_disconnected: f64,
    /// Smallest distance between two agents over the run (m).
    pub min_pairwise_distance: f64,
    /// Smallest distance to an obstacle's boundary (negative: inside); None without obstacles.
    pub min_obstacle_clearance: Option<f64>,
    /// Pairs entering the safety distance, plus agents entering an obstacle.
    pub collisions: usize,
    /// Integral of sum_i ||u_i - u_nom,i|| dt (m); None without a nominal law.
    pub invasiveness: Option<f64>,
    /// Integral of sum_i ||u_i||^2 dt (m^2/s).
    pub control_effort: f64,
    /// First time (s) the centroid is within the goal tolerance; None if never or no goal.
    pub time_to_goal: Option<f64>,
    /// RMS distance to the target shape up to translation at the end (m).
    pub formation_error: Option<f64>,
    /// Solver times (us) of the QP or SDP solved at each period: p50, p95, max.
    pub solver_time_us: Option<[f64; 3]>,
    /// Fraction of solves whose hard problem was infeasible (relaxed or not).
    pub infeasible_rate: Option<f64>,
    /// Mean over periods of max_i |lambda2_hat_i - lambda_2| (lambda2_ascent).
    pub estimator_error: Option<f64>,
    /// Control periods run.
    pub periods: usize,
}

/// The law's nominal task law, which invasiveness is measured against
/// (laws that filter or add to one).
pub fn nominal_of(law: &Law) -> Option<Law> {
    law.behaviour().nominal().cloned()
}

/// Per-configuration quantities (also sampled into the trajectory).
pub struct Sample {
    /// lambda_2 of the smooth proximity graph.
    pub lambda2: f64,
    /// Smallest pairwise distance (m).
    pub min_distance: f64,
}

/// Gathers the metrics period by period.
pub struct Accumulator<'a> {
    sc: &'a Scenario,
    ctrl: &'a Controller,
    nominal: Option<Controller>,
    m: Metrics,
    prev_links: Option<std::collections::HashSet<[usize; 2]>>,
    close_pairs: std::collections::HashSet<[usize; 2]>,
    inside: std::collections::HashSet<(usize, usize)>,
    solver_times: Vec<f64>,
    infeasible: usize,
    estimator_errors: Vec<f64>,
    invasiveness: f64,
    model_invasiveness: f64,
    model_filtered: bool,
}

fn dist(a: P3, b: P3) -> f64 {
    crate::control::norm(sub(a, b))
}

impl<'a> Accumulator<'a> {
    /// An accumulator for a run of `ctrl`; `nominal` measures invasiveness.
    pub fn new(sc: &'a Scenario, ctrl: &'a Controller, nominal: Option<Controller>) -> Self {
        Self {
            sc,
            ctrl,
            nominal,
            m: Metrics {
                lambda2_min: f64::INFINITY,
                min_pairwise_distance: f64::INFINITY,
                ..Metrics::default()
            },
            prev_links: None,
            close_pairs: Default::default(),
            inside: Default::default(),
            solver_times: Vec::new(),
            infeasible: 0,
            estimator_errors: Vec::new(),
            invasiveness: 0.0,
            model_invasiveness: 0.0,
            model_filtered: false,
        }
    }

    /// Every pair within max(R, D_s), found once per configuration on the
    /// grid; the link graph, the smooth-weight graph and the close pairs are
    /// all subsets of it.
    fn near(&self, x: &[P3]) -> Graph {
        disk_graph(
            x,
            self.sc.safety_distance.max(self.sc.range),
            ProximityWeight::Constant,
        )
    }

    /// lambda_2 (smooth weights) and the smallest pairwise distance at x.
    pub fn sample(&self, x: &[P3], deadline: &Deadline) -> Sample {
        self.sample_near(x, &self.near(x), deadline)
    }

    fn sample_near(&self, x: &[P3], near: &Graph, deadline: &Deadline) -> Sample {
        let r = self.sc.range;
        let (mut edges, mut weights) = (Vec::new(), Vec::new());
        for &[i, j] in near.edges() {
            let w = ProximityWeight::Smooth.weight(norm2(sub(x[i], x[j])), r);
            if w > 0.0 {
                edges.push([i, j]);
                weights.push(w);
            }
        }
        let smooth = Graph::from_parts_unchecked(x.len(), edges, weights, false);
        let lambda2 =
            crate::control::lambda2_of(&smooth, deadline).map_or(f64::NAN, |v| v.max(0.0));
        let mut min_distance = near
            .edges()
            .iter()
            .map(|&[i, j]| dist(x[i], x[j]))
            .fold(f64::INFINITY, f64::min);
        if !min_distance.is_finite() {
            // Nobody within range of anybody: the exact minimum, pair by pair.
            for (i, a) in x.iter().enumerate() {
                for b in &x[i + 1..] {
                    min_distance = min_distance.min(dist(*a, *b));
                }
            }
        }
        if !min_distance.is_finite() {
            min_distance = 0.0;
        }
        Sample {
            lambda2,
            min_distance,
        }
    }

    /// Accounts one period (or the final record) and returns its sample.
    pub fn observe(&mut self, r: &Record, deadline: &Deadline) -> Sample {
        let x = r.x;
        let sc = self.sc;
        let near = self.near(x);
        let s = self.sample_near(x, &near, deadline);
        if s.lambda2.is_finite() {
            self.m.lambda2_min = self.m.lambda2_min.min(s.lambda2);
            self.m.lambda2_final = s.lambda2;
        }
        self.m.min_pairwise_distance = self.m.min_pairwise_distance.min(s.min_distance);
        // Link breaks and connectivity on the unit disk graph.
        let within = |d: f64| {
            near.edges()
                .iter()
                .copied()
                .filter(move |&[i, j]| dist(x[i], x[j]) <= d)
        };
        let link_edges: Vec<[usize; 2]> = within(sc.range).collect();
        let links: std::collections::HashSet<[usize; 2]> = link_edges.iter().copied().collect();
        if let Some(prev) = &self.prev_links {
            self.m.link_breaks += prev.difference(&links).count();
        }
        self.prev_links = Some(links);
        let m = link_edges.len();
        let g = Graph::from_parts_unchecked(x.len(), link_edges, vec![1.0; m], false);
        // Collisions: count entries into the safety distance, not periods spent inside.
        let now: std::collections::HashSet<[usize; 2]> = within(sc.safety_distance)
            .filter(|&[i, j]| dist(x[i], x[j]) < sc.safety_distance)
            .collect();
        self.m.collisions += now.difference(&self.close_pairs).count();
        self.close_pairs = now;
        let connected = crate::graph::components::components(&g).1 <= 1;
        let mut inside = std::collections::HashSet::new();
        for (i, p) in x.iter().enumerate() {
            for (k, o) in r.obstacles.iter().enumerate() {
                let c = dist(*p, o.center) - o.radius;
                self.m.min_obstacle_clearance =
                    Some(self.m.min_obstacle_clearance.map_or(c, |m: f64| m.min(c)));
                if c < 0.0 {
                    inside.insert((i, k));
                }
            }
        }
        self.m.collisions += inside.difference(&self.inside).count();
        self.inside = inside;
        if let Some(goal) = sc.scene.goal {
            let n = x.len() as f64;
            let c = x
                .iter()
                .fold([0.0; 3], |a, p| crate::control::mean_step(a, *p, n));
            // Per-agent goals: every agent at its own; else the centroid at the goal.
            let there = match &sc.scene.goals {
                Some(gs) => x
                    .iter()
                    .zip(gs)
                    .all(|(p, g)| dist(*p, *g) <= sc.goal_tolerance),
                None => dist(c, goal) <= sc.goal_tolerance,
            };
            if self.m.time_to_goal.is_none() && there {
                self.m.time_to_goal = Some(r.t);
            }
        }
        let Some(eval) = r.eval else { return s };
        self.m.periods += 1;
        if !connected {
            self.m.time_disconnected += sc.dt;
        }
        // A unicycle or double-integrator team: the effort of what it applied.
        if let Some(d) = r.driven {
            self.m.control_effort += d.effort * sc.dt;
        }
        if let Some(u) = &eval.u {
            if r.driven.is_none() {
                self.m.control_effort += u.iter().map(|v| norm2(*v)).sum::<f64>() * sc.dt;
            }
            if let Some(nom) = &self.nominal {
                if let Ok(e) = nom.evaluate(r.points, r.state, deadline) {
                    if let Some(un) = e.u {
                        let d: f64 = u.iter().zip(&un).map(|(a, b)| dist(*a, *b)).sum();
                        self.invasiveness += d * sc.dt;
                    }
                }
            }
        }
        // A unicycle or double-integrator team's filter acts on its inputs:
        // its invasiveness is how far it moved them.
        let model_qp = r.driven.and_then(|d| {
            let f = d.filter.as_ref()?;
            self.model_invasiveness += d.moved * sc.dt;
            self.model_filtered = true;
            Some(f)
        });
        let d = &eval.diagnostics;
        let solve = model_qp
            .or(d.qp.as_ref())
            .map(|q| (q.info.solve_time, q.info.status))
            .or(d
                .sdp
                .as_ref()
                .map(|(info, _, _)| (info.solve_time, info.status)));
        if let Some((t, status)) = solve {
            self.solver_times.push(t.as_secs_f64() * 1e6);
            if matches!(
                status,
                SolveStatus::Infeasible | SolveStatus::InfeasibleRelaxed
            ) {
                self.infeasible += 1;
            }
        }
        if let Some(est) = &d.lambda2_estimates {
            let truth = self.ctrl.estimator_truth(x, deadline);
            if let Some(e) = EstimatorReport::worst_error(est, truth) {
                self.estimator_errors.push(e);
            }
        }
        s
    }

    /// The metrics at the final positions x.
    pub fn finish(mut self, x: &[P3]) -> Metrics {
        let sc = self.sc;
        if let Some(f) = &sc.scene.formation {
            let n = x.len() as f64;
            let cx = x
                .iter()
                .fold([0.0; 3], |a, p| crate::control::mean_step(a, *p, n));
            let cf = f
                .iter()
                .fold([0.0; 3], |a, p| crate::control::mean_step(a, *p, n));
            let sq: f64 = x
                .iter()
                .zip(f)
                .map(|(p, q)| dist(sub(*p, cx), sub(*q, cf)).powi(2))
                .sum();
            self.m.formation_error = Some((sq / n).sqrt());
        }
        if !self.solver_times.is_empty() {
            let mut t = self.solver_times.clone();
            t.sort_by(f64::total_cmp);
            let q = |p: f64| t[((t.len() - 1) as f64 * p).round() as usize];
            self.m.solver_time_us = Some([q(0.5), q(0.95), t[t.len() - 1]]);
            self.m.infeasible_rate = Some(self.infeasible as f64 / t.len() as f64);
        }
        if !self.estimator_errors.is_empty() {
            self.m.estimator_error = Some(
                self.estimator_errors.iter().sum::<f64>() / self.estimator_errors.len() as f64,
            );
        }
        if self.model_filtered {
            self.m.invasiveness = Some(self.model_invasiveness);
        } else if self.nominal.is_some() {
            self.m.invasiveness = Some(self.invasiveness);
        }
        if !self.m.lambda2_min.is_finite() {
            self.m.lambda2_min = 0.0;
        }
        if !self.m.min_pairwise_distance.is_finite() {
            // One agent, or nobody within range of anybody.
            self.m.min_pairwise_distance = 0.0;
        }
        self.m
    }
}
