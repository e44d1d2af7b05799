//! The distributed lambda_2 / Fiedler-vector estimator of Yang et al.
//! (Automatica 2010), with PI average consensus for the averages it needs.
//!
//! Agent i holds y_i and PI-consensus estimates (z, w) of Ave(y) and Ave(y^2):
//! - dy_i/dt = -k1 z1_i - k2 (L y)_i - k3 (z2_i - 1) y_i,
//! - dz_i/dt = gamma (alpha_i - z_i) - kP (L z)_i + kI (L w)_i,
//!   dw_i/dt = -kI (L z)_i, with alpha = y for (z1, w1) and y^2 for (z2, w2)
//!   (Freeman, Yang & Lynch 2006; every term uses neighbours only).
//!
//! At equilibrium z1 = Ave(y) = 0, z2 = Ave(y^2), and k2 L y = k3 (1 - Ave(y^2)) y:
//! y is a Fiedler vector and lambda_2 = (k3 / k2)(1 - Ave(y^2)), so agent i's
//! estimate is (k3 / k2)(1 - z2_i). The equilibrium is the stable one when
//! k1 > k2 lambda_2, k3 > k2 lambda_2 and lambda_2 is simple (Yang et al.,
//! Theorem 2); the default gains hold for lambda_2 < 10.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::graph::Graph;

/// Gains (1/s): defaults k1 = 10, k2 = 1, k3 = 20, gamma = 25, kP = 50, kI = 200.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// Weight of the mean-removal term (k1).
    pub k1: f64,
    /// Weight of the Laplacian term (k2).
    pub k2: f64,
    /// Weight of the normalisation term (k3).
    pub k3: f64,
    /// PI-consensus input gain gamma.
    pub gamma: f64,
    /// PI-consensus proportional gain kP.
    pub kp: f64,
    /// PI-consensus integral gain kI.
    pub ki: f64,
}

impl Default for Gains {
    /// The law's documented defaults, declared once in [`super::Lambda2Ascent`].
    fn default() -> Self {
        super::Lambda2Ascent::default().gains()
    }
}

/// The estimator's variables, one entry per agent each: the law's section
/// of the step's `state` (its own wire form, as a law's parameters are).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EstimatorState {
    /// The Fiedler-vector estimate, one entry per agent.
    pub y: Vec<f64>,
    /// PI estimate of Ave(y).
    pub z1: Vec<f64>,
    /// Integral state of the Ave(y) consensus.
    pub w1: Vec<f64>,
    /// PI estimate of Ave(y^2).
    pub z2: Vec<f64>,
    /// Integral state of the Ave(y^2) consensus.
    pub w2: Vec<f64>,
}

/// Number of state variables per agent.
pub const PER_AGENT: usize = 5;

impl EstimatorState {
    /// The documented initial state: y_i a fixed pseudo-random value in
    /// [-1, 1] (a hash of i, so every agent can pick its own without
    /// coordination and a Fiedler component is present almost surely),
    /// z1_i = y_i, z2_i = y_i^2 (an agent's first guess of an average is its
    /// own value), w = 0.
    pub fn initial(n: usize) -> Self {
        let y: Vec<f64> = (0..n as u64)
            .map(|i| {
                let mut z = i.wrapping_add(0x9E37_79B9_7F4A_7C15);
                z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
                z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
                z ^= z >> 31;
                (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
            })
            .collect();
        Self {
            z1: y.clone(),
            z2: y.iter().map(|v| v * v).collect(),
            w1: vec![0.0; n],
            w2: vec![0.0; n],
            y,
        }
    }

    /// The number of agents.
    pub fn n(&self) -> usize {
        self.y.len()
    }

    /// Flattened as [y, z1, w1, z2, w2].
    pub fn to_vec(&self) -> Vec<f64> {
        [&self.y, &self.z1, &self.w1, &self.z2, &self.w2]
            .into_iter()
            .flat_map(|v| v.iter().copied())
            .collect()
    }

    /// The state from [`EstimatorState::to_vec`]'s layout.
    pub fn from_slice(s: &[f64]) -> Self {
        let n = s.len() / PER_AGENT;
        let part = |k: usize| s[k * n..(k + 1) * n].to_vec();
        Self {
            y: part(0),
            z1: part(1),
            w1: part(2),
            z2: part(3),
            w2: part(4),
        }
    }

    /// Agent i's lambda_2 estimate (k3 / k2)(1 - z2_i).
    pub fn lambda2_estimates(&self, g: &Gains) -> Vec<f64> {
        self.z2.iter().map(|z| g.k3 / g.k2 * (1.0 - z)).collect()
    }
}

fn laplacian_times(graph: &Graph, v: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; v.len()];
    crate::graph::matrices::laplacian_apply(graph, v, &mut out);
    out
}

/// Time derivative of the estimator on the (weighted, undirected) graph.
pub fn derivative(graph: &Graph, gains: &Gains, s: &EstimatorState) -> EstimatorState {
    let ly = laplacian_times(graph, &s.y);
    let y2: Vec<f64> = s.y.iter().map(|v| v * v).collect();
    let pi = |alpha: &[f64], z: &[f64], w: &[f64]| {
        let (lz, lw) = (laplacian_times(graph, z), laplacian_times(graph, w));
        let dz: Vec<f64> = (0..z.len())
            .map(|i| gains.gamma * (alpha[i] - z[i]) - gains.kp * lz[i] + gains.ki * lw[i])
            .collect();
        let dw: Vec<f64> = lz.iter().map(|v| -gains.ki * v).collect();
        (dz, dw)
    };
    let (dz1, dw1) = pi(&s.y, &s.z1, &s.w1);
    let (dz2, dw2) = pi(&y2, &s.z2, &s.w2);
    let dy = (0..s.n())
        .map(|i| -gains.k1 * s.z1[i] - gains.k2 * ly[i] - gains.k3 * (s.z2[i] - 1.0) * s.y[i])
        .collect();
    EstimatorState {
        y: dy,
        z1: dz1,
        w1: dw1,
        z2: dz2,
        w2: dw2,
    }
}

/// A bound on the estimator's fastest rate (1/s), for choosing a stable
/// explicit step: Gershgorin on the linear part plus the cubic term.
pub fn stiffness(graph: &Graph, gains: &Gains, s: &EstimatorState) -> f64 {
    let dmax = 2.0
        * crate::graph::matrices::degrees(graph)
            .iter()
            .fold(0.0, |a: f64, &b| a.max(b));
    let zmax = s.z2.iter().fold(0.0, |a: f64, z| a.max((z - 1.0).abs()));
    let ymax = s.y.iter().fold(0.0, |a: f64, y| a.max(y.abs()));
    gains.gamma * (1.0 + 2.0 * ymax)
        + (gains.kp + gains.ki + gains.k2) * dmax
        + gains.k1
        + gains.k3 * (zmax + ymax * ymax)
}
