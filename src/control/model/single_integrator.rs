//! `single_integrator`: dp/dt = u in 2-D or 3-D, the default model. The
//! law's velocities are the inputs, so the safety filter wraps the law
//! (`docs/dynamics.md` §2.1) and nothing is mapped.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::{Body, Dynamics, ModelKind, Safe, State};
use crate::control::{axpy, P3};
use crate::deadline::Deadline;
use crate::optimize::team::Team;
use crate::optimize::Settings;
use crate::validate::Invalids;

/// A single integrator: no parameters.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SingleIntegrator {}

impl ModelKind for SingleIntegrator {
    const KIND: &'static str = "single_integrator";
}

impl Dynamics for SingleIntegrator {
    fn validate(&self, _: &mut Invalids, _: &str, _: usize) {}

    fn state(&self) -> State {
        State::Positions
    }

    fn filter_wraps_law(&self) -> bool {
        true
    }

    fn inputs(&self, _: &Body, u: &[P3]) -> Vec<P3> {
        u.to_vec()
    }

    fn filter(
        &self,
        team: Team,
        _: &Body,
        _: &[P3],
        settings: &Settings,
        deadline: &Deadline,
    ) -> Safe {
        Safe::of_inputs(team.solve(settings, deadline))
    }

    /// p += u dt.
    fn advance(&self, body: &mut Body, inputs: &[P3], dt: f64) {
        for (p, &u) in body.x.iter_mut().zip(inputs) {
            axpy(p, dt, u);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn held_velocities_move_each_agent_by_u_dt() {
        // dp/dt = u with u held: p(t + dt) = p(t) + u dt, exactly.
        let mut body = Body {
            x: vec![[1.0, 2.0, 0.0], [-0.5, 0.25, 3.0]],
            v: Vec::new(),
        };
        let u = [[0.5, -1.0, 0.0], [2.0, 0.0, -4.0]];
        SingleIntegrator {}.advance(&mut body, &u, 0.2);
        let want = [[1.1, 1.8, 0.0], [-0.1, 0.25, 2.2]];
        for (p, w) in body.x.iter().zip(want) {
            for k in 0..3 {
                assert!((p[k] - w[k]).abs() < 1e-15, "{p:?} against {w:?}");
            }
        }
    }
}
