//! Every HTTP test in one binary (one build and link instead of seven),
//! sharing one support module: a real server on a loopback port, a client,
//! and validation of every response against `openapi.yaml`.

#[path = "../common/mod.rs"]
mod common;

mod admission;
mod auth;
mod control;
mod errors;
mod events;
mod fleet;
mod graph;
mod law_combinations;
mod ops;
mod optimize;
mod rigidity;
mod simulate;
mod speed_polygon;
mod ui;
mod values;
