//! A public, seeded benchmark of safe connected teams: scenario families
//! ([`family`]) for three robot models at sizes 8 to 1024, each case a pure
//! function of (family, robot, n, seed, deadlock rule), run through the
//! same scenario core as `/v1/simulate` and scored by [`episode`]; the
//! tables with confidence intervals are [`table`]'s.
//!
//! Every case runs the goal law (each agent to its own goal) through the
//! centralized safety filter of its model, with the filter's deadlock rule
//! off or on ([`crate::control::deadlock`]); the connectivity family's
//! filter also keeps lambda_2 of the smooth proximity graph above half its
//! value at the start. The peer row runs the same cases through the
//! Robotarium's certificate instead ([`certificate`]).

pub mod certificate;
pub mod episode;
pub mod family;
pub mod table;

use crate::control::deadlock::Deadlock;
use crate::control::filter::Filter;
use crate::control::laws::Goal;
use crate::control::model::double_integrator::{DoubleIntegrator, Form, PerAgent};
use crate::control::model::unicycle::{Unicycle, Wheel};
use crate::control::model::{Body, Model};
use crate::control::{GraphRule, Obstacle, Scene, P3};
use crate::deadline::Deadline;
use crate::graph::builders::ProximityWeight;
use crate::scenario::Scenario;
use crate::sim::Integrator;

pub use certificate::Certificate;
pub use episode::{Episode, Stall};
pub use family::{Family, Layout};

/// The robot a case drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Robot {
    /// Single integrators at 0.5 m/s, 0.2 m apart.
    SingleIntegrator,
    /// The Robotarium's GRITS bots: unicycles with its wheel limits
    /// (0.2 m/s), projection distance 0.05 m, its 0.15 m certificate and
    /// its 0.135 m collision check between centres.
    Unicycle,
    /// Double integrators (1 m/s^2, 0.5 m/s) under the braking-distance
    /// barrier, 0.2 m apart.
    DoubleIntegrator,
}

impl Robot {
    /// Every robot, in table order.
    pub const ALL: [Robot; 3] = [
        Robot::SingleIntegrator,
        Robot::Unicycle,
        Robot::DoubleIntegrator,
    ];

    /// The robot's name in tables and on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            Self::SingleIntegrator => "single_integrator",
            Self::Unicycle => "unicycle",
            Self::DoubleIntegrator => "double_integrator",
        }
    }

    /// The robot a name names.
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|r| r.name() == s)
    }

    /// The filter's pair distance D (m).
    fn filter_distance(&self) -> f64 {
        match self {
            Self::Unicycle => 0.15,
            _ => 0.2,
        }
    }

    /// The pair distance the safety score checks between centres (m).
    fn check_distance(&self) -> f64 {
        match self {
            Self::Unicycle => 0.135,
            _ => 0.2,
        }
    }

    /// Top speed (m/s).
    pub fn speed(&self) -> f64 {
        match self {
            Self::Unicycle => 0.2,
            _ => 0.5,
        }
    }

    fn dt(&self) -> f64 {
        match self {
            Self::Unicycle => 0.033,
            _ => 0.05,
        }
    }

    fn goal_tolerance(&self) -> f64 {
        match self {
            Self::Unicycle => 0.08,
            _ => 0.05,
        }
    }

    fn model(&self) -> Model {
        match self {
            Self::SingleIntegrator => Model::default(),
            Self::Unicycle => Unicycle {
                projection_distance: 0.05,
                v_max: None,
                omega_max: None,
                wheel: Some(Wheel {
                    radius: 0.016,
                    base_length: 0.11,
                    max_speed: 12.5,
                }),
            }
            .into(),
            Self::DoubleIntegrator => DoubleIntegrator {
                a_max: PerAgent::One(1.0),
                velocity_gain: None,
                v_max: Some(0.5),
                barrier: Form::Braking,
                poles: None,
                gamma: Some(5.0),
            }
            .into(),
        }
    }

    /// The goal law's gain (1/s): a double integrator's tracking layer
    /// follows a gentler pull without overshooting its goal.
    fn gain(&self) -> f64 {
        match self {
            Self::DoubleIntegrator => 0.5,
            _ => 1.0,
        }
    }
}

/// One benchmark case: everything a run depends on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Case {
    /// The family.
    pub family: Family,
    /// The robot.
    pub robot: Robot,
    /// Agents.
    pub n: usize,
    /// The family's seed.
    pub seed: u64,
    /// The filter's deadlock rule on (its default keep-right rule).
    pub deadlock: bool,
    /// The certificate that keeps the team safe.
    pub certificate: Certificate,
}

/// Starts and goals are this many filter distances apart.
const SPACING: f64 = 2.5;
/// The communication range, in spacings.
const RANGE: f64 = 2.0;

impl Case {
    /// The case's spacing between agents (m).
    pub fn spacing(&self) -> f64 {
        SPACING * self.robot.filter_distance()
    }

    /// The layout, or why the family cannot lay this team out.
    pub fn layout(&self) -> Result<Layout, String> {
        family::layout(
            &self.family,
            self.n,
            self.spacing(),
            self.robot.filter_distance(),
            self.seed,
        )
        .ok_or_else(|| {
            format!(
                "{} cannot place {} agents at seed {}",
                self.family.name(),
                self.n,
                self.seed
            )
        })
    }

    /// The horizon (s): twice the longest straight path at top speed, plus
    /// 10 s, plus, where agents file through a passage, the time a team
    /// takes through it in single file per agent of width.
    pub fn horizon(&self, layout: &Layout) -> f64 {
        let v = self.robot.speed();
        let queue = match layout.passage {
            Some(w) if self.family.queues() => {
                let s = self.spacing();
                2.0 * self.n as f64 * s * s / (w * v)
            }
            _ => 0.0,
        };
        2.0 * layout.longest_path() / v + 10.0 + queue
    }

    /// The scenario this case runs, and its lambda_2 bound (connectivity
    /// family).
    pub fn scenario(&self) -> Result<(Scenario, Vec<P3>, Option<f64>), String> {
        if self.robot == Robot::Unicycle && self.family.dim() == 3 {
            return Err("unicycles are planar: no sphere family".into());
        }
        let connect = self.family == Family::Connectivity;
        let peer = self.certificate == Certificate::Robotarium;
        if peer && self.robot == Robot::DoubleIntegrator {
            return Err(
                "the Robotarium's certificate is for single integrators and unicycles".into(),
            );
        }
        if peer && self.deadlock {
            return Err("the Robotarium's certificate has no deadlock rule".into());
        }
        if peer && self.family.dim() == 3 {
            return Err("the Robotarium's octagon is a planar speed limit".into());
        }
        if connect && self.robot == Robot::DoubleIntegrator {
            return Err(
                "the lambda_2 row is on velocities, which a double integrator's filter does not hold"
                    .into(),
            );
        }
        let lay = self.layout()?;
        let range = RANGE * self.spacing();
        let min_lambda2 = connect
            .then(|| lambda2(&lay.starts, range).map(|l| l / 2.0))
            .flatten();
        if connect && min_lambda2.is_none_or(|l| l <= 0.0) {
            return Err("the connectivity family's start is not connected".into());
        }
        let model = self.robot.model();
        let body = match self.robot {
            // Each unicycle starts facing its goal.
            Robot::Unicycle => Body {
                x: lay
                    .starts
                    .iter()
                    .zip(&lay.goals)
                    .map(|(s, g)| [s[0], s[1], (g[1] - s[1]).atan2(g[0] - s[0])])
                    .collect(),
                v: Vec::new(),
            },
            Robot::DoubleIntegrator => Body {
                x: lay.starts.clone(),
                v: vec![[0.0; 3]; self.n],
            },
            Robot::SingleIntegrator => Body {
                x: lay.starts.clone(),
                v: Vec::new(),
            },
        };
        let n = self.n as f64;
        let centroid = lay
            .goals
            .iter()
            .fold([0.0; 3], |a, p| crate::control::mean_step(a, *p, n));
        let scene = Scene {
            dim: self.family.dim(),
            graph: GraphRule::Radius(range),
            goal: Some(centroid),
            goals: Some(lay.goals.clone()),
            formation: None,
            obstacles: lay
                .obstacles
                .iter()
                .map(|o| Obstacle {
                    center: o.center,
                    radius: o.radius,
                    velocity: [0.0; 3],
                })
                .collect(),
            // The peer's octagon is its speed limit.
            u_max: (self.robot != Robot::Unicycle && !peer).then_some(self.robot.speed()),
        };
        // The connectivity family's filter is `lambda2_barrier`'s: a
        // linear barrier at gamma 5 (the cubic collision default lets a
        // lambda_2 margin close too fast for a sampled loop).
        let defaults = match min_lambda2 {
            Some(_) => crate::control::laws::Lambda2Barrier::default().filter,
            None => Filter::default(),
        };
        let filter = Filter {
            safety_distance: self.robot.filter_distance(),
            min_lambda2,
            deadlock: self.deadlock.then_some(Deadlock::KeepRight {
                gain: 0.5,
                reach: 3.0,
            }),
            ..defaults
        };
        let goal: crate::control::Law = Goal {
            gain: self.robot.gain(),
            ..Goal::default()
        }
        .into();
        // The peer filters the law's velocities at the points (a unicycle's
        // projection points, D + 2l apart) before the mapping, as rps does.
        let (law, filter) = match self.certificate {
            Certificate::Connctl => (goal, Some(filter)),
            Certificate::Robotarium => {
                let widen = match &model {
                    Model::Unicycle(u) => 2.0 * u.projection_distance,
                    _ => 0.0,
                };
                let rps = certificate::robotarium(
                    self.robot.filter_distance() + widen,
                    self.robot.speed(),
                );
                (goal.filtered(Some(&rps)), None)
            }
        };
        let dt = self.robot.dt();
        let horizon = self.horizon(&lay);
        let sc = Scenario {
            name: format!(
                "{}/{}/{}/{}",
                self.family.name(),
                self.robot.name(),
                self.n,
                self.seed
            ),
            x0: model.centres(&body),
            model,
            body,
            scene,
            law,
            filter,
            dt,
            steps: (horizon / dt).ceil() as usize,
            integrator: Integrator::Rk4 { substeps: 1 },
            range,
            safety_distance: self.robot.check_distance(),
            goal_tolerance: self.robot.goal_tolerance(),
        };
        Ok((sc, lay.goals, min_lambda2))
    }

    /// Runs the case and scores it.
    pub fn run(&self, deadline: &Deadline) -> Result<Episode, String> {
        let (sc, goals, min_lambda2) = self.scenario()?;
        episode::score(&sc, goals, self.robot.speed(), min_lambda2, deadline)
    }
}

/// lambda_2 of the smooth proximity graph of `x` at `range`.
fn lambda2(x: &[P3], range: f64) -> Option<f64> {
    let pts: Vec<Vec<f64>> = x.iter().map(|p| p.to_vec()).collect();
    let g =
        crate::graph::builders::proximity(&pts, range, ProximityWeight::Smooth, usize::MAX).ok()?;
    crate::control::lambda2_of(&g, &Deadline::never()).ok()
}
