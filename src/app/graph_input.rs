//! Wire form of a graph in requests, and its conversion to [`Graph`].
//!
//! A graph is given either explicitly (`n`, `edges`, optional `weights`,
//! `directed`) or as a proximity graph (`proximity: {positions, radius,
//! weight}`), never both.

use serde::Deserialize;

use crate::config::Config;
use crate::graph::builders::{self, ProximityWeight};
use crate::graph::Graph;
use crate::validate::{check_finite, Invalids};

pub use crate::validate::MAX_COORD;

/// Proximity weights.
#[derive(Debug, Clone, Copy, Deserialize, Default, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum WeightWire {
    /// 1 within the radius.
    #[default]
    Constant,
    /// Smooth, decaying to 0 at the radius.
    Smooth,
}

impl From<WeightWire> for ProximityWeight {
    fn from(w: WeightWire) -> Self {
        match w {
            WeightWire::Constant => Self::Constant,
            WeightWire::Smooth => Self::Smooth,
        }
    }
}

/// A proximity graph over positions.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProximityInput {
    /// Positions, n x d.
    pub positions: Vec<Vec<f64>>,
    /// Radius (m).
    pub radius: f64,
    /// Weight profile.
    #[serde(default)]
    pub weight: WeightWire,
}

/// The graph fields shared by graph requests (kept flat in each request
/// because serde cannot combine `flatten` with `deny_unknown_fields`).
#[derive(Debug, Clone, Default)]
pub struct GraphFields {
    /// Node count.
    pub n: Option<usize>,
    /// Edges.
    pub edges: Option<Vec<[usize; 2]>>,
    /// Edge weights.
    pub weights: Option<Vec<f64>>,
    /// Whether the edges are directed.
    pub directed: bool,
    /// A proximity graph instead.
    pub proximity: Option<ProximityInput>,
}

/// Validates positions: non-empty, one common dimension in 1..=3, finite and bounded.
pub fn check_positions(
    pointer: &str,
    positions: &[Vec<f64>],
    dim: Option<usize>,
) -> Result<usize, Invalids> {
    let mut errs = Invalids::default();
    let d = dim.unwrap_or_else(|| positions.first().map_or(0, Vec::len));
    if positions.is_empty() {
        errs.push(pointer, "needs at least one position");
    } else if !(1..=3).contains(&d) {
        errs.push(
            format!("{pointer}/0"),
            format!("positions must have 1 to 3 coordinates, got {d}"),
        );
    }
    for (i, p) in positions.iter().enumerate() {
        if errs.is_full() {
            break;
        }
        if p.len() != d {
            errs.push(
                format!("{pointer}/{i}"),
                format!("has {} coordinates, expected {d}", p.len()),
            );
            continue;
        }
        for (k, &x) in p.iter().enumerate() {
            check_finite(&mut errs, || format!("{pointer}/{i}/{k}"), x, MAX_COORD);
        }
    }
    errs.into_result().map(|()| d)
}

impl GraphFields {
    /// Builds the validated graph under the configured limits.
    pub fn build(self, config: &Config) -> Result<Graph, Invalids> {
        match (self.proximity, self.n, self.edges) {
            (Some(p), None, None) => {
                if self.directed {
                    return Err(Invalids::one(
                        "/directed",
                        "proximity graphs are undirected",
                    ));
                }
                if self.weights.is_some() {
                    return Err(Invalids::one(
                        "/weights",
                        "proximity graphs take their weights from `proximity.weight`",
                    ));
                }
                if p.positions.len() > config.graph.max_nodes {
                    return Err(Invalids::one(
                        "/proximity/positions",
                        format!(
                            "{} positions exceed the node limit of {}",
                            p.positions.len(),
                            config.graph.max_nodes
                        ),
                    ));
                }
                check_positions("/proximity/positions", &p.positions, None)?;
                let mut errs = Invalids::default();
                check_finite(
                    &mut errs,
                    || "/proximity/radius".into(),
                    p.radius,
                    MAX_COORD,
                );
                if p.radius <= 0.0 {
                    errs.push(
                        "/proximity/radius",
                        format!("must be positive, got {}", p.radius),
                    );
                }
                errs.into_result()?;
                builders::proximity(
                    &p.positions,
                    p.radius,
                    p.weight.into(),
                    config.graph.max_edges,
                )
                .map_err(|e| e.prefixed("/proximity"))
            }
            (Some(_), _, _) => Err(Invalids::one(
                "/proximity",
                "give either `n` and `edges` or `proximity`, not both",
            )),
            (None, Some(n), edges) => Graph::new(
                n,
                edges.unwrap_or_default(),
                self.weights,
                self.directed,
                &config.graph,
            ),
            (None, None, _) => Err(Invalids::one(
                "/n",
                "missing: give `n` and `edges`, or `proximity`",
            )),
        }
    }
}

/// An edge `[i, j]` on the wire. A custom visitor so that `[0, 1, 2]` is a
/// 422 naming the edge ("expected a pair"), where serde's fixed-size arrays
/// would report a syntax error.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EdgeWire(pub [usize; 2]);

impl<'de> Deserialize<'de> for EdgeWire {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = EdgeWire;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a pair [i, j] of node indices")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<EdgeWire, A::Error> {
                use serde::de::Error;
                let i = seq
                    .next_element()?
                    .ok_or_else(|| A::Error::invalid_length(0, &self))?;
                let j = seq
                    .next_element()?
                    .ok_or_else(|| A::Error::invalid_length(1, &self))?;
                if seq.next_element::<serde::de::IgnoredAny>()?.is_some() {
                    return Err(A::Error::invalid_length(3, &self));
                }
                Ok(EdgeWire([i, j]))
            }
        }
        d.deserialize_seq(V)
    }
}

/// Unwraps wire edges.
pub fn edges_of(e: Option<Vec<EdgeWire>>) -> Option<Vec<[usize; 2]>> {
    e.map(|v| v.into_iter().map(|EdgeWire(p)| p).collect())
}

/// A graph's size from its wire form, before it is built: nodes, an upper
/// estimate of the edges, and for proximity graphs the crowding of the
/// positions at the radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GraphSize {
    /// Nodes.
    pub n: usize,
    /// Edges (the given ones, or an upper estimate of the proximity pairs).
    pub edges: f64,
    /// Whether edges are directed.
    pub directed: bool,
}

impl GraphSize {
    /// The size of the graph these wire fields describe.
    pub fn of(
        n: Option<usize>,
        edges: Option<usize>,
        directed: bool,
        proximity: Option<&ProximityInput>,
    ) -> Self {
        match proximity {
            Some(p) => Self {
                n: p.positions.len(),
                edges: crate::graph::crowding::Crowding::of(&p.positions, p.radius).pairs,
                directed: false,
            },
            None => Self {
                n: n.unwrap_or(0),
                edges: edges.unwrap_or(0) as f64,
                directed,
            },
        }
    }
}

/// What to do about a sparse factor that fills in.
pub const SPARSE_ADVICE: &str = "graphs without local structure (random graphs, expanders) fill in almost densely: give a smaller graph, or at most the dense limit's nodes with method dense";
