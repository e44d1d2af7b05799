//! What runs of laws over a scenario cost, and the price every period is
//! held to while they run.
//!
//! A run is admitted by the price of its first period, with headroom: a
//! team that gathers (a rendezvous, one goal for all) crowds its pair rows,
//! task graph and metrics far past what its start was priced at. Each
//! period is priced again at the positions it starts from, by the same
//! functions, in O(n + pairs), the order of the period itself; the run
//! ends (`crowded`, with why) before a period over its allowance.

use super::period_price::step_price;
use super::scenario_wire::ScenarioWire;
use super::ServiceError;
use crate::config::Config;
use crate::control::laws::CostScene;
use crate::control::model::State;
use crate::control::{GraphRule, Law, P3};
use crate::cost::{human_bytes, human_count, Cost};
use crate::graph::crowding::Crowding;
use crate::scenario::Scenario;

/// What building a scenario to price it holds beside its lists: the team
/// (at most the agent limit) and the placement grid.
const ESTIMATE_BASE_BYTES: f64 = 8.0 * 1024.0 * 1024.0;

/// Bytes per listed item while a scenario is built to be priced: the copy
/// of the wire lists and the scene built from them, each item a small
/// vector or two with its allocation (measured by the conformance suite:
/// 100k obstacles held 12.2 MiB against the 8 MiB the base alone priced).
const ESTIMATE_ITEM_BYTES: f64 = 256.0;

/// What building `scenario` to price it holds.
pub fn estimate_price(scenario: &ScenarioWire) -> Cost {
    let (rows, obstacles, edges) = scenario.listed();
    Cost::memory(ESTIMATE_BASE_BYTES + ESTIMATE_ITEM_BYTES * (rows + obstacles + edges) as f64)
}

/// Bytes per agent pair the metrics keep: the near graph's edge and weight,
/// the link and close-pair hash sets, the smooth-weight graph.
const METRIC_PAIR_BYTES: f64 = 160.0;

/// How many times its first period's price a period may cost, within the
/// request's limits: room for a team to close ranks (a lattice at spacing
/// d gathered to d / 2 has about four times the pairs within a radius).
pub const GATHERING_HEADROOM: f64 = 4.0;

/// The least allowance, as a fraction of each request limit: a small team
/// may gather completely (a rendezvous of 190 agents holds every pair in
/// 8 MiB, a 64th of the default 512 MiB). It is reserved from the memory
/// budget while the run waits and runs, so it stays small.
pub const GATHERING_FLOOR: f64 = 1.0 / 64.0;

/// One law's periods over a scenario: their price at any positions.
struct PeriodPrice<'a> {
    law: Law,
    graph: &'a GraphRule,
    scene: CostScene,
    /// The metrics hold every pair within this distance each period.
    near: f64,
}

impl<'a> PeriodPrice<'a> {
    fn new(sc: &'a Scenario, law: &Law) -> Self {
        Self {
            // A model's own filter solves the same rows at the points as the
            // wrapped single-integrator filter: it is priced as that.
            law: law.clone().filtered(sc.filter.as_ref()),
            graph: &sc.scene.graph,
            scene: CostScene {
                dim: sc.scene.dim,
                range: match sc.scene.graph {
                    GraphRule::Radius(r) => Some(r),
                    _ => None,
                },
                u_max: sc.scene.u_max,
                obstacles: sc.scene.obstacles.len(),
            },
            near: sc.safety_distance.max(sc.range),
        }
    }

    fn edges(&self, x: &[P3]) -> f64 {
        match self.graph {
            GraphRule::Edges(g) => g.m() as f64,
            GraphRule::Radius(r) => Crowding::of(x, *r).pairs,
            GraphRule::Complete => Crowding::all(x.len()).pairs,
        }
    }

    /// The metrics' pairs at `x`.
    fn near_pairs(&self, x: &[P3]) -> f64 {
        Crowding::of(x, self.near).pairs
    }

    fn metrics(near_pairs: f64) -> Cost {
        Cost::memory(METRIC_PAIR_BYTES * near_pairs)
    }

    fn at(&self, config: &Config, x: &[P3]) -> Cost {
        step_price(config, x, &self.law, &self.scene, self.edges(x))
            .and(Self::metrics(self.near_pairs(x)))
    }
}

/// A law's run as admitted: what its periods cost and the most one may.
pub struct Admitted<'a> {
    price: PeriodPrice<'a>,
    allowance: Cost,
}

impl Admitted<'_> {
    /// Whether a period starting at `x` fits the run's allowance.
    pub fn admits(&self, config: &Config, x: &[P3]) -> Result<(), String> {
        let c = self.price.at(config, x);
        if c.bytes <= self.allowance.bytes && c.step_seconds <= self.allowance.step_seconds {
            return Ok(());
        }
        Err(format!(
            "the team gathered: a period at its positions needs about {} of memory \
             ({} agent pairs within {} m for the metrics), past the {} this run was \
             admitted for; give a smaller safety distance or communication radius, \
             fewer agents, or goals that keep the team apart",
            human_bytes(c.bytes),
            human_count(self.price.near_pairs(x)),
            self.price.near,
            human_bytes(self.allowance.bytes),
        ))
    }
}

/// The most a period may cost: `first` with the gathering headroom (at
/// least the floor), within what the limits leave beside `kept`, and never
/// less than `first`.
fn allowance(config: &Config, first: Cost, kept: Cost) -> Cost {
    let limits = config.cost_limits();
    let within = |x: f64, limit: f64, room: f64| {
        x.max(
            (GATHERING_HEADROOM * x)
                .max(GATHERING_FLOOR * limit)
                .min(room),
        )
    };
    Cost {
        bytes: within(
            first.bytes,
            limits.request_bytes,
            limits.request_bytes - kept.bytes,
        ),
        step_seconds: within(first.step_seconds, limits.step_seconds, limits.step_seconds),
    }
}

/// Prices runs of `laws` (the scenario's own when empty) over `sc`, one
/// after the other, each keeping its trajectory (`samples` per run) until
/// the response is written: the total the request holds, and each run's
/// allowance, in order.
pub fn runs<'a>(
    config: &Config,
    sc: &'a Scenario,
    laws: &[&Law],
    samples: f64,
) -> Result<(Cost, Vec<Admitted<'a>>), ServiceError> {
    let n = sc.x0.len() as f64;
    // Positions and controls per sample, plus lambda_2 and the distance;
    // a unicycle's heading and a double integrator's velocity besides.
    let state = match sc.model.state() {
        State::Positions => 0.0,
        State::Poses => 1.0,
        State::PositionsAndVelocities => sc.scene.dim as f64,
    };
    let trajectory = crate::cost::json_numbers(samples * ((4.0 + state) * n + 3.0));
    let mut total = Cost::default();
    let mut kept = Cost::default();
    let mut admitted = Vec::new();
    for law in laws
        .iter()
        .copied()
        .chain(laws.is_empty().then_some(&sc.law))
    {
        let price = PeriodPrice::new(sc, law);
        // Each run's trajectory stays until the response is written.
        kept = kept.and(trajectory);
        let x = &sc.x0;
        let step = super::period_price::admit_step(
            config,
            "/scenario/initial",
            x,
            &price.law,
            &price.scene,
            price.edges(x),
        )?;
        let near = price.near_pairs(x);
        let metrics = super::admit(
            config,
            PeriodPrice::metrics(near),
            "/scenario/safety_distance",
            format!(
                "the metrics track {} agent pairs within {} m of each other",
                human_count(near),
                price.near
            ),
            "give a safety distance (and communication range) of the order of the agents' spacing",
        )?;
        // The first period's price, as `PeriodPrice::at` reads it.
        let allowance = allowance(config, step.and(metrics), kept);
        total = total.then(allowance.and(kept));
        admitted.push(Admitted { price, allowance });
    }
    super::admit(
        config,
        total,
        "/sample_every",
        format!(
            "{} samples of {} agents per run",
            human_count(samples),
            sc.x0.len()
        ),
        "sample less often (a larger sample_every), or simulate fewer agents or a shorter horizon",
    )?;
    Ok((total, admitted))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_allowance_is_the_headroom_within_the_limits_never_below_the_first_period() {
        let config = Config::default();
        let limit = config.cost_limits().request_bytes;
        let mib = |m: f64| Cost::memory(m * 1024.0 * 1024.0);
        let tiny = allowance(&config, mib(0.01), mib(1.0));
        assert_eq!(tiny.bytes, GATHERING_FLOOR * limit);
        let small = allowance(&config, Cost::memory(limit / 10.0), mib(1.0));
        assert_eq!(small.bytes, GATHERING_HEADROOM * limit / 10.0);
        // Near the limit the room left beside what is kept caps it.
        let big = allowance(
            &config,
            Cost::memory(0.5 * limit),
            Cost::memory(0.25 * limit),
        );
        assert_eq!(big.bytes, 0.75 * limit);
        // Past it, the first period's price stands (admission refuses it).
        let over = allowance(
            &config,
            Cost::memory(0.8 * limit),
            Cost::memory(0.5 * limit),
        );
        assert_eq!(over.bytes, 0.8 * limit);
    }
}
