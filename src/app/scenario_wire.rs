//! Scenarios as JSON documents (the `Scenario` schema of `openapi.yaml`),
//! shared by `/v1/simulate`, `/v1/compare` and the CLI.

use serde::{Deserialize, Serialize};

use super::common::{positive, rows_of, vector};
use super::model_wire::{dimension, prepare, StateRows};
use super::obstacle_wire::ObstacleWire;
use super::row::Row;
use super::scene_wire::{
    check_law, check_model_filter, controller_parts, GraphRuleWire, SceneWire,
};
use crate::config::Config;
use crate::control::filter::Filter;
use crate::control::laws::LawSpec;
use crate::control::model::Model;
use crate::control::period::team_law;
use crate::control::{Law, P3};
use crate::scenario::{Initial, Metrics, Scenario};
use crate::sim::{DopriOptions, Ending, Integrator};
use crate::validate::{check_finite, Invalids};

/// Initial positions as scenarios spell them: points of 2 or 3 entries,
/// which set the team's dimension.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum InitialWire {
    /// These positions (or, for unicycles, poses; double integrators may
    /// add velocities, else they start at rest).
    Explicit {
        /// One row per agent (m).
        positions: Option<Vec<Row>>,
        /// Unicycles: [x, y, theta] per agent.
        poses: Option<Vec<Row>>,
        /// Double integrators: initial velocities (m/s).
        velocities: Option<Vec<Row>>,
    },
    /// Seeded uniform positions in a box.
    Random {
        /// Agents.
        n: usize,
        /// Lower corner.
        min: Vec<f64>,
        /// Upper corner.
        max: Vec<f64>,
        /// Seed (ChaCha8).
        #[serde(default)]
        seed: u64,
        /// Smallest distance between agents.
        #[serde(default)]
        min_separation: f64,
    },
    /// Four agents on a square's corners (level with its centre).
    Square {
        /// Centre.
        #[serde(default = "origin")]
        center: Vec<f64>,
        /// Side (m).
        side: f64,
    },
    /// Agents evenly spaced on a segment.
    Line {
        /// Agents.
        n: usize,
        /// First agent.
        start: Vec<f64>,
        /// Last agent.
        end: Vec<f64>,
    },
}

fn origin() -> Vec<f64> {
    vec![0.0, 0.0]
}

/// The integrator a scenario asks for.
#[derive(Debug, Clone, Copy, Deserialize, Default, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorWire {
    /// Fixed-step RK4.
    #[default]
    Rk4,
    /// Adaptive Dormand-Prince 5(4).
    DormandPrince,
}

/// The `Scenario` document.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioWire {
    /// Name.
    #[serde(default)]
    pub name: String,
    /// What it shows.
    #[serde(default)]
    pub description: String,
    /// Initial positions.
    pub initial: InitialWire,
    /// The goal: one point for the team, or one per agent.
    pub goal: Option<super::scene_wire::GoalWire>,
    /// The robot model (default single integrator).
    pub model: Option<Model>,
    /// The target shape.
    pub formation: Option<Vec<Row>>,
    /// Obstacles, optionally moving.
    #[serde(default)]
    pub obstacles: Vec<ObstacleWire>,
    /// The graph the task laws use.
    pub graph: Option<GraphRuleWire>,
    /// Speed limit (m/s).
    pub u_max: Option<f64>,
    /// The scenario's law (default consensus).
    pub law: Option<LawSpec>,
    /// A filter every law runs through (the model's own for unicycles and
    /// double integrators).
    pub filter: Option<Filter>,
    /// Simulated time (s).
    pub horizon: f64,
    /// Control period (s).
    #[serde(default = "default_dt")]
    pub dt: f64,
    /// How positions flow within a period.
    #[serde(default)]
    pub integrator: IntegratorWire,
    /// RK4 steps per period.
    #[serde(default = "one")]
    pub substeps: usize,
    /// Centre distance (m) that counts as a collision.
    #[serde(default = "default_safety")]
    pub safety_distance: f64,
    /// Distance (m) at which the centroid is at the goal.
    #[serde(default = "default_tolerance")]
    pub goal_tolerance: f64,
}

fn default_dt() -> f64 {
    0.05
}

fn one() -> usize {
    1
}

fn default_safety() -> f64 {
    0.1
}

fn default_tolerance() -> f64 {
    0.05
}

/// A corner or end point of a generated start: its width sets the
/// dimension, which every other point must share.
fn corner(errs: &mut Invalids, at: &str, v: &[f64], dim: &mut Option<usize>) -> P3 {
    let d = *dim.get_or_insert_with(|| if v.len() == 3 { 3 } else { 2 });
    vector(errs, at, v, d, &format!("the team is {d}-D"))
}

/// The generated or explicit start, its dimension, and the explicit rows
/// (poses, velocities) the model reads.
struct Start {
    initial: Initial,
    dim: usize,
    poses: Option<Vec<Row>>,
    velocities: Option<Vec<Row>>,
}

fn initial(errs: &mut Invalids, w: InitialWire, max_agents: usize) -> Start {
    let count = |errs: &mut Invalids, n: usize| {
        if n == 0 || n > max_agents {
            errs.push(
                "/initial/n",
                format!("must be in 1..={max_agents}, got {n}"),
            );
        }
    };
    let mut dim = None;
    let (initial, poses, velocities) = match w {
        InitialWire::Explicit {
            positions,
            poses,
            velocities,
        } => {
            let x = match (&positions, &poses) {
                (Some(p), None) => match dimension(errs, "/initial/positions", p) {
                    Some(d) => {
                        dim = Some(d);
                        let why = format!("the team is {d}-D");
                        rows_of(errs, "/initial/positions", p, d, &why)
                    }
                    None => Vec::new(),
                },
                (None, Some(p)) => rows_of(errs, "/initial/poses", p, 3, "[x, y, theta]")
                    .into_iter()
                    .map(|q| [q[0], q[1], 0.0])
                    .collect(),
                _ => {
                    errs.push("/initial", "give positions, or poses for unicycles");
                    Vec::new()
                }
            };
            if x.is_empty() || x.len() > max_agents {
                errs.push(
                    "/initial",
                    format!("must have 1..={max_agents} agents, got {}", x.len()),
                );
            }
            (Initial::Explicit(x), poses, velocities)
        }
        InitialWire::Random {
            n,
            min,
            max,
            seed,
            min_separation,
        } => {
            count(errs, n);
            let lo = corner(errs, "/initial/min", &min, &mut dim);
            let hi = corner(errs, "/initial/max", &max, &mut dim);
            for k in 0..min.len().min(max.len()).min(3) {
                if lo[k] > hi[k] {
                    errs.push(format!("/initial/max/{k}"), "must be at least min");
                }
            }
            check_finite(
                errs,
                || "/initial/min_separation".into(),
                min_separation,
                1e9,
            );
            if min_separation < 0.0 {
                errs.push("/initial/min_separation", "must be nonnegative");
            }
            let random = Initial::Random {
                n,
                min: lo,
                max: hi,
                dim: dim.unwrap_or(2),
                seed,
                min_separation,
            };
            (random, None, None)
        }
        InitialWire::Square { center, side } => {
            let c = corner(errs, "/initial/center", &center, &mut dim);
            positive(errs, "/initial/side", side);
            (Initial::Square { center: c, side }, None, None)
        }
        InitialWire::Line { n, start, end } => {
            count(errs, n);
            let a = corner(errs, "/initial/start", &start, &mut dim);
            let b = corner(errs, "/initial/end", &end, &mut dim);
            (
                Initial::Line {
                    n,
                    start: a,
                    end: b,
                },
                None,
                None,
            )
        }
    };
    Start {
        initial,
        dim: dim.unwrap_or(2),
        poses,
        velocities,
    }
}

impl ScenarioWire {
    /// The lists the scenario holds, counted in items: rows (positions,
    /// poses, velocities, formation, per-agent goals), obstacles and given
    /// edges. What building it costs scales with these.
    pub fn listed(&self) -> (usize, usize, usize) {
        let len = |v: &Option<Vec<Row>>| v.as_ref().map_or(0, Vec::len);
        let mut rows = len(&self.formation);
        if let InitialWire::Explicit {
            positions,
            poses,
            velocities,
        } = &self.initial
        {
            rows += len(positions) + len(poses) + len(velocities);
        }
        if let Some(super::scene_wire::GoalWire::Each(g)) = &self.goal {
            rows += g.len();
        }
        let edges = self
            .graph
            .as_ref()
            .and_then(|g| g.edges.as_ref())
            .map_or(0, Vec::len);
        (rows, self.obstacles.len(), edges)
    }

    /// Validates the scenario (pointers relative to the scenario object).
    pub fn build(self, config: &Config) -> Result<Scenario, Invalids> {
        let mut errs = Invalids::default();
        let start = initial(&mut errs, self.initial, config.max_agents);
        errs.clone().into_result()?;
        let x0: Vec<P3> = start.initial.positions()?;
        let rows = super::row::rows(&x0, start.dim);
        let unicycle = matches!(self.model, Some(Model::Unicycle(_)));
        if unicycle && start.dim == 3 {
            errs.push(
                "/model",
                "unicycles are planar; the initial positions are 3-D",
            );
        }
        // Generated unicycle starts face +x.
        let poses = start.poses.or_else(|| {
            unicycle.then(|| x0.iter().map(|p| Row::of([p[0], p[1], 0.0], 3)).collect())
        });
        let team = prepare(
            &mut errs,
            self.model.as_ref(),
            StateRows {
                positions: (!unicycle).then_some(("/initial/positions", rows.as_slice())),
                poses: poses.as_deref().map(|p| ("/initial/poses", p)),
                velocities: start
                    .velocities
                    .as_deref()
                    .map(|v| ("/initial/velocities", v)),
            },
        );
        errs.clone().into_result()?;
        positive(&mut errs, "/horizon", self.horizon);
        positive(&mut errs, "/dt", self.dt);
        positive(&mut errs, "/safety_distance", self.safety_distance);
        positive(&mut errs, "/goal_tolerance", self.goal_tolerance);
        let steps = (self.horizon / self.dt).round();
        if self.horizon.is_finite() && self.dt.is_finite() && self.horizon < self.dt {
            errs.push("/horizon", format!("must be at least dt = {}", self.dt));
        }
        // Checked after the division: 1e9 / 1e-300 overflows to infinity,
        // which is as far over the limit as a count can be (NaN only when
        // horizon or dt is already refused above).
        if !steps.is_nan() && steps > config.max_sim_steps as f64 {
            errs.push(
                "/horizon",
                format!(
                    "horizon / dt = {} periods exceed the limit of {}",
                    crate::cost::human_count(steps),
                    config.max_sim_steps
                ),
            );
        }
        if self.substeps == 0 || self.substeps > 1000 {
            errs.push("/substeps", "must be in 1..=1000");
        }
        let scene = SceneWire {
            goal: self.goal,
            formation: self.formation,
            obstacles: self.obstacles,
            graph: self.graph,
            u_max: self.u_max,
        };
        let spec = self
            .law
            .unwrap_or_else(|| LawSpec::named("consensus").expect("a law"));
        check_model_filter(&mut errs, &team.model, self.filter.as_ref(), "/filter");
        let points = team.model.points(&team.body);
        let parts = controller_parts(
            config,
            &mut errs,
            &points,
            team.dim,
            spec,
            self.filter,
            &team.model,
            scene,
        );
        errs.into_result()?;
        let parts = parts.expect("validated");
        Ok(Scenario {
            name: self.name,
            range: Scenario::communication_range(parts.controller.scene()),
            x0: team.model.centres(&team.body),
            model: team.model,
            body: team.body,
            law: parts.law,
            filter: parts.filter,
            scene: parts.controller.scene().clone(),
            dt: self.dt,
            steps: (steps as usize).max(1),
            integrator: match self.integrator {
                IntegratorWire::Rk4 => Integrator::Rk4 {
                    substeps: self.substeps,
                },
                IntegratorWire::DormandPrince => Integrator::DormandPrince(DopriOptions::default()),
            },
            safety_distance: self.safety_distance,
            goal_tolerance: self.goal_tolerance,
        })
    }
}

/// Validates a law given next to a scenario (`/v1/compare`'s `laws`, at
/// pointer `at`); the scenario's filter will wrap it as it wraps the
/// scenario's own law. A bare kind name of a law that takes a nominal task
/// law gets the scenario's own law as that nominal, so connectivity laws
/// are compared on the scenario's task.
pub fn law_for(
    config: &Config,
    sc: &Scenario,
    at: &str,
    spec: LawSpec,
    errs: &mut Invalids,
) -> Option<Law> {
    let mut local = Invalids::default();
    spec.law.validate(at, &mut local);
    let law = spec.inheriting(&sc.law);
    if local.is_empty() {
        check_law(
            config,
            &mut local,
            sc.x0.len(),
            &team_law(&sc.model, law.clone(), sc.filter.as_ref()),
            &sc.scene,
            at,
            "/scenario",
        );
    }
    let ok = local.is_empty();
    errs.0.extend(local.0);
    ok.then_some(law)
}

/// How a run ended, on the wire.
pub fn ending_name(e: &Ending) -> &'static str {
    e.name()
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// A run's metrics on the wire (finite values only).
#[derive(Debug, Clone, Serialize)]
pub struct MetricsWire {
    /// Smallest lambda_2.
    pub lambda2_min: Option<f64>,
    /// Final lambda_2.
    pub lambda2_final: Option<f64>,
    /// Links of the watched graph that broke.
    pub link_breaks: usize,
    /// Time (s) the watched graph was disconnected.
    pub time_disconnected: f64,
    /// Smallest pairwise distance (m).
    pub min_pairwise_distance: Option<f64>,
    /// Smallest clearance to an obstacle boundary (m).
    pub min_obstacle_clearance: Option<f64>,
    /// Pairs that came closer than the safety distance.
    pub collisions: usize,
    /// Mean ||u - u_nominal|| (filtered laws).
    pub invasiveness: Option<f64>,
    /// Integral of sum ||u||^2 dt.
    pub control_effort: Option<f64>,
    /// When the centroid reached the goal (s).
    pub time_to_goal: Option<f64>,
    /// Final formation error.
    pub formation_error: Option<f64>,
    /// Median solver time (us).
    pub solver_time_us_p50: Option<f64>,
    /// 95th-percentile solver time (us).
    pub solver_time_us_p95: Option<f64>,
    /// Longest solver time (us).
    pub solver_time_us_max: Option<f64>,
    /// Share of solves whose hard problem was infeasible (relaxed or not).
    pub infeasible_rate: Option<f64>,
    /// Mean over periods of the worst agent's |lambda_2 estimate - lambda_2|.
    pub estimator_error: Option<f64>,
    /// Periods run.
    pub periods: usize,
}

impl From<&Metrics> for MetricsWire {
    fn from(m: &Metrics) -> Self {
        Self {
            lambda2_min: finite(m.lambda2_min),
            lambda2_final: finite(m.lambda2_final),
            link_breaks: m.link_breaks,
            time_disconnected: m.time_disconnected,
            min_pairwise_distance: finite(m.min_pairwise_distance),
            min_obstacle_clearance: m.min_obstacle_clearance.and_then(finite),
            collisions: m.collisions,
            invasiveness: m.invasiveness.and_then(finite),
            control_effort: finite(m.control_effort),
            time_to_goal: m.time_to_goal,
            formation_error: m.formation_error.and_then(finite),
            solver_time_us_p50: m.solver_time_us.map(|t| t[0]),
            solver_time_us_p95: m.solver_time_us.map(|t| t[1]),
            solver_time_us_max: m.solver_time_us.map(|t| t[2]),
            infeasible_rate: m.infeasible_rate,
            estimator_error: m.estimator_error.and_then(finite),
            periods: m.periods,
        }
    }
}
