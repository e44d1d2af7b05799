//! `POST /v1/simulate` (one scenario, one law: trajectory, metrics, plot) and
//! `POST /v1/compare` (one scenario, several laws: a table and plots).
//!
//! Runs stop at 90 % of the request's time budget and come back marked
//! `truncated` (with everything simulated so far), so a long run is never a
//! hang and rarely a 504.

use serde::{Deserialize, Serialize};

use super::common::FailureWire;
use super::row::Row;
use super::run_price;
use super::scenario_wire::{ending_name, law_for, MetricsWire, ScenarioWire};
use super::ServiceError;
use crate::config::Config;
use crate::control::laws::LawSpec;
use crate::control::model::State;
use crate::control::{GraphRule, Law, P3};
use crate::cost::Cost;
use crate::deadline::Deadline;
use crate::plot::{self, Panel};
use crate::scenario::{self, Outcome, Scenario};
use crate::sim::Ending;
use crate::validate::Invalids;

/// Default number of samples a trajectory is thinned to.
pub const DEFAULT_SAMPLES: usize = 200;

/// The `SimulateRequest` document.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulateRequest {
    /// The scenario.
    pub scenario: ScenarioWire,
    /// Overrides the scenario's law.
    pub law: Option<LawSpec>,
    /// Keep every k-th period (default: about 200 samples).
    pub sample_every: Option<usize>,
    /// Return an SVG of the trajectories.
    #[serde(default)]
    pub plot: bool,
}

/// The sampled trajectory on the wire.
#[derive(Debug, Clone, Serialize)]
pub struct TrajectoryWire {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// Positions (unicycles: centres), samples x n x dim.
    pub positions: Vec<Vec<Row>>,
    /// Unicycles' headings theta (rad), samples x n; null for other models.
    pub headings: Option<Vec<Vec<f64>>>,
    /// Double integrators' velocities (m/s), samples x n x dim; null for
    /// other models.
    pub velocities: Option<Vec<Vec<Row>>>,
    /// The inputs applied from each sample on, samples x n: velocities, or
    /// the model's own ([v, omega], accelerations).
    pub controls: Vec<Vec<Row>>,
    /// lambda_2 at each sample.
    pub lambda2: Vec<Option<f64>>,
    /// Smallest pairwise distance at each sample.
    pub min_distance: Vec<f64>,
}

/// One run's summary.
#[derive(Debug, Clone, Serialize)]
pub struct RunSummary {
    /// The law.
    pub law: String,
    /// How the run ended.
    pub ending: &'static str,
    /// True when the run stopped before its horizon (see `ending`).
    pub truncated: bool,
    /// The solve that ended it.
    pub failure: Option<FailureWire>,
    /// Why it failed.
    pub detail: Option<String>,
    /// Periods run.
    pub periods: usize,
    /// Metrics.
    pub metrics: MetricsWire,
}

/// The `SimulateResponse` document.
#[derive(Debug, Clone, Serialize)]
pub struct SimulateResponse {
    /// The scenario's name.
    pub name: String,
    /// The robot model.
    pub model: &'static str,
    /// 2 or 3.
    pub dim: usize,
    /// The run.
    #[serde(flatten)]
    pub run: RunSummary,
    /// The sampled trajectory.
    pub trajectory: TrajectoryWire,
    /// SVG of the trajectories (a top view in 3-D).
    pub plot: Option<String>,
    /// SVG of each agent's altitude over time (3-D teams, with `plot`).
    pub altitude_plot: Option<String>,
}

fn budget(deadline: &Deadline) -> Deadline {
    // A tenth of the time is kept for encoding the periods done.
    deadline.early(0.9)
}

fn every(sc: &Scenario, sample_every: Option<usize>) -> Result<usize, ServiceError> {
    match sample_every {
        Some(0) => Err(ServiceError::invalid("/sample_every", "must be at least 1")),
        Some(k) => Ok(k),
        None => Ok(sc.steps.div_ceil(DEFAULT_SAMPLES).max(1)),
    }
}

/// What runs of `laws` over the scenario cost, one after the other, each
/// keeping its sampled trajectory until the response is written
/// ([`run_price::runs`]). An invalid scenario costs nothing here: the run
/// reports what is wrong with it.
fn runs_cost(
    config: &Config,
    scenario: &ScenarioWire,
    laws: &[&Law],
    sample_every: Option<usize>,
) -> Result<Cost, ServiceError> {
    let Ok(sc) = scenario.clone().build(config) else {
        return Ok(Cost::default());
    };
    Ok(run_price::runs(config, &sc, laws, samples(&sc, sample_every))?.0)
}

/// Samples kept per run.
fn samples(sc: &Scenario, sample_every: Option<usize>) -> f64 {
    let every = sample_every
        .unwrap_or_else(|| sc.steps.div_ceil(DEFAULT_SAMPLES))
        .max(1);
    (sc.steps / every + 2) as f64
}

/// The law's display name: its kind, numbered when repeated.
fn names(laws: &[Law]) -> Vec<String> {
    laws.iter()
        .enumerate()
        .map(|(k, l)| {
            let same = laws[..k].iter().filter(|m| m.kind() == l.kind()).count();
            if same == 0 {
                l.kind().to_string()
            } else {
                format!("{}#{}", l.kind(), same + 1)
            }
        })
        .collect()
}

fn summary(name: String, out: &Outcome, sc: &Scenario) -> RunSummary {
    let (failure, detail) = match &out.ending {
        Ending::SolverFailed(law, status) => (Some(FailureWire { law, status }), None),
        Ending::Failed(e) => (None, Some(e.to_string())),
        Ending::Crowded(why) => (None, Some(why.clone())),
        _ => (None, None),
    };
    RunSummary {
        law: name,
        ending: ending_name(&out.ending),
        truncated: out.steps < sc.steps,
        failure,
        detail,
        periods: out.steps,
        metrics: MetricsWire::from(&out.metrics),
    }
}

fn cut(rows: Vec<Vec<P3>>, width: usize) -> Vec<Vec<Row>> {
    rows.iter().map(|r| super::row::rows(r, width)).collect()
}

fn input_width(sc: &Scenario) -> usize {
    sc.model.input_width(sc.scene.dim)
}

fn trajectory_wire(sc: &Scenario, t: scenario::Trajectory) -> TrajectoryWire {
    TrajectoryWire {
        t: t.t,
        positions: cut(t.positions, sc.scene.dim),
        headings: (sc.model.state() == State::Poses).then_some(t.headings),
        velocities: (sc.model.state() == State::PositionsAndVelocities)
            .then(|| cut(t.velocities, sc.scene.dim)),
        controls: cut(t.controls, input_width(sc)),
        lambda2: t
            .lambda2
            .into_iter()
            .map(|v| v.is_finite().then_some(v))
            .collect(),
        min_distance: t.min_distance,
    }
}

fn prefixed(e: Invalids, at: &str) -> ServiceError {
    ServiceError::Invalid(e.prefixed(at))
}

/// The simulate endpoint without HTTP.
pub fn simulate_response(
    config: &Config,
    req: SimulateRequest,
    deadline: &Deadline,
) -> Result<SimulateResponse, ServiceError> {
    simulate_with_progress(config, req, deadline, |_, _| {})
}

/// [`simulate_response`] reporting (periods done, periods in all) as it runs.
pub fn simulate_with_progress(
    config: &Config,
    req: SimulateRequest,
    deadline: &Deadline,
    mut progress: impl FnMut(usize, usize),
) -> Result<SimulateResponse, ServiceError> {
    let sc = req
        .scenario
        .build(config)
        .map_err(|e| prefixed(e, "/scenario"))?;
    // The laws as admitted: each period is held to their allowance.
    let priced = req.law.as_ref().map(|l| &l.law);
    let (_, admitted) = run_price::runs(
        config,
        &sc,
        priced.as_slice(),
        samples(&sc, req.sample_every),
    )?;
    let law = match req.law {
        Some(spec) => {
            let mut errs = Invalids::default();
            let l = law_for(config, &sc, "/law", spec, &mut errs);
            errs.into_result()?;
            l
        }
        None => None,
    };
    let every = every(&sc, req.sample_every)?;
    let total = sc.steps;
    let admits = |x: &[P3]| admitted[0].admits(config, x);
    let out = scenario::run(&sc, law.as_ref(), every, &budget(deadline), &admits, |k| {
        progress(k, total)
    })?;
    let name = law.as_ref().unwrap_or(&sc.law).kind().to_string();
    let panels = [Panel {
        title: &name,
        t: &out.trajectory.t,
        positions: &out.trajectory.positions,
    }];
    let plot = req
        .plot
        .then(|| plot::trajectories(&panels, &sc.scene.obstacles, sc.scene.goal));
    let altitude_plot = (req.plot && sc.scene.dim == 3).then(|| plot::altitudes(&panels));
    Ok(SimulateResponse {
        name: sc.name.clone(),
        model: sc.model.name(),
        dim: sc.scene.dim,
        run: summary(name, &out, &sc),
        trajectory: trajectory_wire(&sc, out.trajectory),
        plot,
        altitude_plot,
    })
}

/// The `CompareRequest` document.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompareRequest {
    /// The scenario.
    pub scenario: ScenarioWire,
    /// The laws to compare.
    pub laws: Vec<LawSpec>,
    /// Return SVG plots.
    #[serde(default)]
    pub plot: bool,
    /// Keep every k-th period.
    pub sample_every: Option<usize>,
    /// Return every run's sampled trajectory and the scene they ran in (what
    /// the dashboard plays back).
    #[serde(default)]
    pub trajectories: bool,
}

/// What a playback draws besides the robots: the fixed world of the scenario.
#[derive(Debug, Clone, Serialize)]
pub struct PlaybackSceneWire {
    /// Range R (m) of the communication graph the metrics watch; a link's
    /// weight is the smooth proximity weight exp((R^2 - d^2)^2 ln 2 / R^4) - 1.
    pub range: f64,
    /// Centre distance (m) that counts as a collision.
    pub safety_distance: f64,
    /// The robot model.
    pub model: &'static str,
    /// 2 or 3.
    pub dim: usize,
    /// Obstacles where they start.
    pub obstacles: Vec<ObstacleOut>,
    /// The goal point (with per-agent goals, their centroid).
    pub goal: Option<Vec<f64>>,
    /// One goal per agent, when the scenario gives them.
    pub goals: Option<Vec<Vec<f64>>>,
    /// The fixed edges of the task graph, when the scenario gives them.
    pub edges: Option<Vec<[usize; 2]>>,
    /// Whether those edges are directed.
    pub directed: bool,
}

/// An obstacle in a playback scene.
#[derive(Debug, Clone, Serialize)]
pub struct ObstacleOut {
    /// Centre at t = 0 (m).
    pub center: Vec<f64>,
    /// Radius (m).
    pub radius: f64,
    /// Constant velocity (m/s).
    pub velocity: Vec<f64>,
}

impl PlaybackSceneWire {
    fn of(sc: &Scenario) -> Self {
        let fixed = match &sc.scene.graph {
            GraphRule::Edges(g) => Some(g),
            _ => None,
        };
        let d = sc.scene.dim;
        Self {
            range: sc.range,
            safety_distance: sc.safety_distance,
            model: sc.model.name(),
            dim: d,
            obstacles: sc
                .scene
                .obstacles
                .iter()
                .map(|o| ObstacleOut {
                    center: o.center[..d].to_vec(),
                    radius: o.radius,
                    velocity: o.velocity[..d].to_vec(),
                })
                .collect(),
            goal: sc.scene.goal.map(|g| g[..d].to_vec()),
            goals: sc
                .scene
                .goals
                .as_ref()
                .map(|gs| gs.iter().map(|g| g[..d].to_vec()).collect()),
            edges: fixed.map(|g| g.edges().to_vec()),
            directed: fixed.is_some_and(|g| g.is_directed()),
        }
    }
}

/// The comparison's SVG plots.
#[derive(Debug, Clone, Serialize)]
pub struct PlotsWire {
    /// Trajectories side by side, one panel per law.
    pub trajectories: String,
    /// lambda_2(t) of every law on one axis.
    pub lambda2: String,
    /// Minimum pairwise distance over time.
    pub min_distance: String,
    /// Each agent's altitude over time, one panel per law (3-D teams).
    pub altitude: Option<String>,
}

/// The `CompareResponse` document.
#[derive(Debug, Clone, Serialize)]
pub struct CompareResponse {
    /// The scenario's name.
    pub name: String,
    /// One row per law, in the given order.
    pub table: Vec<RunSummary>,
    /// The plots (with `plot`).
    pub plots: Option<PlotsWire>,
    /// One sampled trajectory per law, in the table's order (with
    /// `trajectories`).
    pub trajectories: Option<Vec<TrajectoryWire>>,
    /// The scenario's world (with `trajectories`).
    pub scene: Option<PlaybackSceneWire>,
}

/// What a comparison returns besides its table.
#[derive(Debug, Clone, Copy, Default)]
pub struct Extras {
    /// The SVG plots.
    pub plot: bool,
    /// The trajectories and the scene.
    pub trajectories: bool,
}

/// Most laws in one comparison.
pub const MAX_LAWS: usize = 16;

/// Runs every law, reporting (law index, period, periods per law); also the
/// CLI's `compare`. Returns the outcomes so callers can draw more.
pub fn compare_runs(
    config: &Config,
    req: CompareRequest,
    deadline: &Deadline,
    mut progress: impl FnMut(usize, usize, usize),
) -> Result<(Scenario, Vec<String>, Vec<Outcome>, Extras), ServiceError> {
    let sc = req
        .scenario
        .build(config)
        .map_err(|e| prefixed(e, "/scenario"))?;
    let mut errs = Invalids::default();
    let priced: Vec<&Law> = req.laws.iter().take(MAX_LAWS).map(|l| &l.law).collect();
    let admitted = run_price::runs(config, &sc, &priced, samples(&sc, req.sample_every));
    if req.laws.is_empty() || req.laws.len() > MAX_LAWS {
        errs.push(
            "/laws",
            format!("needs 1 to {MAX_LAWS} laws, got {}", req.laws.len()),
        );
    }
    let laws: Vec<Law> = req
        .laws
        .into_iter()
        .enumerate()
        .filter_map(|(k, spec)| law_for(config, &sc, &format!("/laws/{k}"), spec, &mut errs))
        .collect();
    errs.into_result()?;
    let (_, admitted) = admitted?;
    let every = every(&sc, req.sample_every)?;
    let d = budget(deadline);
    let mut outs = Vec::with_capacity(laws.len());
    for (k, (law, admitted)) in laws.iter().zip(&admitted).enumerate() {
        let admits = |x: &[P3]| admitted.admits(config, x);
        outs.push(scenario::run(&sc, Some(law), every, &d, &admits, |step| {
            progress(k, step, sc.steps)
        })?);
    }
    let extras = Extras {
        plot: req.plot,
        trajectories: req.trajectories,
    };
    Ok((sc, names(&laws), outs, extras))
}

/// The three comparison figures.
pub fn compare_plots(sc: &Scenario, names: &[String], outs: &[Outcome]) -> PlotsWire {
    let panels: Vec<Panel> = names
        .iter()
        .zip(outs)
        .map(|(n, o)| Panel {
            title: n,
            t: &o.trajectory.t,
            positions: &o.trajectory.positions,
        })
        .collect();
    let lines = |f: &dyn Fn(&scenario::Trajectory) -> &Vec<f64>| -> Vec<(String, Vec<(f64, f64)>)> {
        names
            .iter()
            .zip(outs)
            .map(|(n, o)| {
                let t = &o.trajectory;
                (
                    n.clone(),
                    t.t.iter().copied().zip(f(t).iter().copied()).collect(),
                )
            })
            .collect()
    };
    PlotsWire {
        trajectories: plot::trajectories(&panels, &sc.scene.obstacles, sc.scene.goal),
        lambda2: plot::series(
            "algebraic connectivity (smooth weights)",
            "lambda_2",
            &lines(&|t| &t.lambda2),
        ),
        min_distance: plot::series(
            "minimum pairwise distance",
            "distance (m)",
            &lines(&|t| &t.min_distance),
        ),
        altitude: (sc.scene.dim == 3).then(|| plot::altitudes(&panels)),
    }
}

/// The compare endpoint without HTTP.
pub fn compare_response(
    config: &Config,
    req: CompareRequest,
    deadline: &Deadline,
    progress: &mut dyn FnMut(super::Progress),
) -> Result<CompareResponse, ServiceError> {
    let runs = req.laws.len();
    let (sc, names, outs, extras) = compare_runs(config, req, deadline, |run, period, periods| {
        progress(super::Progress {
            run,
            runs,
            period,
            periods,
        })
    })?;
    let plots = extras.plot.then(|| compare_plots(&sc, &names, &outs));
    let mut answer = compare_answer(&sc, &names, &outs, plots);
    if extras.trajectories {
        answer.scene = Some(PlaybackSceneWire::of(&sc));
        answer.trajectories = Some(
            outs.into_iter()
                .map(|o| trajectory_wire(&sc, o.trajectory))
                .collect(),
        );
    }
    Ok(answer)
}

/// The comparison response for finished runs (also the CLI's `--out`).
pub fn compare_answer(
    sc: &Scenario,
    names: &[String],
    outs: &[Outcome],
    plots: Option<PlotsWire>,
) -> CompareResponse {
    CompareResponse {
        name: sc.name.clone(),
        table: names
            .iter()
            .zip(outs)
            .map(|(n, o)| summary(n.clone(), o, sc))
            .collect(),
        plots,
        trajectories: None,
        scene: None,
    }
}

/// `POST /v1/simulate`.
pub struct Simulate;

impl super::UseCase for Simulate {
    /// Pricing builds the scenario (a random start places its agents:
    /// bounded, but milliseconds at thousands of agents), so it runs inside
    /// the budget.
    fn estimate_price(_: &Config, req: &SimulateRequest) -> Option<Cost> {
        Some(run_price::estimate_price(&req.scenario))
    }

    fn cost(config: &Config, req: &SimulateRequest) -> Result<Cost, ServiceError> {
        let law = req.law.as_ref().map(|l| &l.law);
        runs_cost(config, &req.scenario, law.as_slice(), req.sample_every)
    }

    const PATH: &'static str = "/v1/simulate";
    type Request = SimulateRequest;
    type Response = SimulateResponse;

    fn run(
        config: &Config,
        req: SimulateRequest,
        deadline: &Deadline,
    ) -> Result<SimulateResponse, ServiceError> {
        simulate_response(config, req, deadline)
    }

    const REPORTS_PROGRESS: bool = true;

    fn run_reporting(
        config: &Config,
        req: SimulateRequest,
        deadline: &Deadline,
        progress: &mut dyn FnMut(super::Progress),
    ) -> Result<SimulateResponse, ServiceError> {
        simulate_with_progress(config, req, deadline, |period, periods| {
            progress(super::Progress {
                run: 0,
                runs: 1,
                period,
                periods,
            })
        })
    }
}

/// `POST /v1/compare`.
pub struct Compare;

impl super::UseCase for Compare {
    /// Pricing builds the scenario (a random start places its agents:
    /// bounded, but milliseconds at thousands of agents), so it runs inside
    /// the budget.
    fn estimate_price(_: &Config, req: &CompareRequest) -> Option<Cost> {
        Some(run_price::estimate_price(&req.scenario))
    }

    fn cost(config: &Config, req: &CompareRequest) -> Result<Cost, ServiceError> {
        let laws: Vec<&Law> = req.laws.iter().take(MAX_LAWS).map(|l| &l.law).collect();
        runs_cost(config, &req.scenario, &laws, req.sample_every)
    }

    const PATH: &'static str = "/v1/compare";
    type Request = CompareRequest;
    type Response = CompareResponse;

    fn run(
        config: &Config,
        req: CompareRequest,
        deadline: &Deadline,
    ) -> Result<CompareResponse, ServiceError> {
        compare_response(config, req, deadline, &mut |_| {})
    }

    const REPORTS_PROGRESS: bool = true;

    fn run_reporting(
        config: &Config,
        req: CompareRequest,
        deadline: &Deadline,
        progress: &mut dyn FnMut(super::Progress),
    ) -> Result<CompareResponse, ServiceError> {
        compare_response(config, req, deadline, progress)
    }
}
