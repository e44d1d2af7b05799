//! `goal`: the problem set's goal terms (eqs. 15–18), u_i += k (g − x_i) for
//! every agent, the leader only, the centroid (k (g − x̄) for all), or the
//! reach-distance term k (‖x_i − g‖² − d*²)(g − x_i). Needs the scene's goal.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::{nonnegative, positive, Behaviour, LawKind};
use crate::control::{task, ControlError, Controller, Eval, LawState, Scene, P3};
use crate::deadline::Deadline;
use crate::validate::Invalids;

/// Which agents the goal pulls, as requests name it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum GoalModeName {
    /// Every agent.
    #[default]
    All,
    /// Only agent `leader`.
    Leader,
    /// The centroid.
    Centroid,
    /// Every agent, to distance `distance` from the goal.
    Reach,
}

/// Which agents the goal pulls, with the mode's parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GoalMode {
    /// Only this agent is pulled to the goal: u_l += −k (x_l − g).
    Leader(usize),
    /// Every agent: u_i += −k (x_i − g).
    All,
    /// The centroid: u_i += −k (x̄ − g) for all i.
    Centroid,
    /// Reach distance d* from the goal: u_i += k (‖x_i − g‖² − d*²)(g − x_i).
    Reach(f64),
}

/// Goal seeking.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct Goal {
    /// Gain k (1/s; 1/(s m²) for `reach`).
    pub gain: f64,
    /// Which agents are pulled.
    pub mode: GoalModeName,
    /// The pulled agent of mode `leader`.
    pub leader: usize,
    /// d* (m) of mode `reach`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub distance: Option<f64>,
}

impl Default for Goal {
    fn default() -> Self {
        Self {
            gain: 1.0,
            mode: GoalModeName::All,
            leader: 0,
            distance: None,
        }
    }
}

impl Goal {
    /// The mode with its parameter (validated: `reach` has a distance).
    pub fn mode(&self) -> GoalMode {
        match self.mode {
            GoalModeName::All => GoalMode::All,
            GoalModeName::Centroid => GoalMode::Centroid,
            GoalModeName::Leader => GoalMode::Leader(self.leader),
            GoalModeName::Reach => GoalMode::Reach(self.distance.unwrap_or(0.0)),
        }
    }

    /// The goal law pulling agents as `mode` says, with gain k.
    pub fn with_mode(gain: f64, mode: GoalMode) -> Self {
        let (name, leader, distance) = match mode {
            GoalMode::All => (GoalModeName::All, 0, None),
            GoalMode::Centroid => (GoalModeName::Centroid, 0, None),
            GoalMode::Leader(l) => (GoalModeName::Leader, l, None),
            GoalMode::Reach(d) => (GoalModeName::Reach, 0, Some(d)),
        };
        Self {
            gain,
            mode: name,
            leader,
            distance,
        }
    }
}

impl LawKind for Goal {
    const KIND: &'static str = "goal";
}

impl Behaviour for Goal {
    /// O(pairs) arithmetic, no solver.
    fn local(&self) -> bool {
        true
    }

    fn validate(&self, at: &str, errs: &mut Invalids) {
        nonnegative(errs, at, "gain", self.gain);
        match (self.mode, self.distance) {
            (_, Some(d)) => positive(errs, at, "distance", d),
            (GoalModeName::Reach, None) => {
                errs.push(format!("{at}/distance"), "mode \"reach\" needs a distance")
            }
            _ => {}
        }
    }

    fn require(&self, scene: &Scene, n: usize, errs: &mut Invalids) {
        if scene.goal.is_none() {
            errs.push("/goal", "the goal law needs a goal");
        }
        if let GoalMode::Leader(k) = self.mode() {
            if k >= n {
                errs.push("/law", format!("leader {k} is not an agent in 0..{n}"));
            }
        }
    }

    fn accumulate(
        &self,
        cx: &Controller,
        x: &[P3],
        _: &LawState,
        u: &mut [P3],
        _: &mut Eval,
        _: &Deadline,
    ) -> Result<bool, ControlError> {
        let scene = cx.scene();
        let g = scene.goal.expect("checked by require");
        match &scene.goals {
            Some(each) => task::goal_each(x, |i| each[i], g, self.gain, self.mode(), u),
            None => task::goal(x, g, self.gain, self.mode(), u),
        }
        Ok(false)
    }
}
