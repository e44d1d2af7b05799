//! connctl: multi-robot connectivity control as a service.
//!
//! # Module map
//! Numerics (no HTTP types anywhere in them):
//! - [`validate`]: the validation error every numerics input returns, with JSON pointers;
//! - [`deadline`]: cooperative time budgets polled by iterative solvers;
//! - [`cost`]: what a request will cost (memory, longest uninterruptible
//!   step), estimated before it is built, and the limits it is admitted by;
//! - [`graph`]: the validated [`graph::Graph`], its builders and matrices, and
//!   combinatorial connectivity;
//! - [`spectral`]: dense (LAPACK) and sparse (shift-invert Lanczos) Laplacian
//!   spectra, Fiedler vectors, lambda_2 gradients;
//! - [`rigidity`]: rigidity matrices, the pebble game, augmentation;
//! - [`optimize`]: convex programs on clarabel (safe-velocity QP, lambda_2 SDPs);
//! - [`control`]: the control laws behind `/v1/control/step`, one [`control::Law`] type;
//! - [`ode`]: the RK4 and Dormand-Prince steppers below the laws and the simulator;
//! - [`sim`]: simulation of a team under a law, period by period;
//! - [`scenario`]: scenarios, runs and the comparison metrics;
//! - [`plot`]: SVG figures of runs (plotters);
//! - `workloads` (feature `workloads`): seeded benchmark instances shared
//!   with the peer comparison, outside the library's API.
//!
//! Service:
//! - [`config`]: limits and budgets with documented defaults;
//! - [`app`]: one use case per endpoint (wire types, validation, pricing and
//!   the run), without HTTP: the server, the CLI, benches and examples call it;
//! - [`strict`]: the serde adapter that reads structs from JSON objects only;
//! - [`api`]: the axum adapter: routing, admission by the solve budget,
//!   errors as RFC 9457 problems, middleware, and [`api::serve`];
//! - [`cli`]: the `connctl` command line (serve, and one-shot JSON commands).
//!
//! Data flow: JSON body -> `app` wire type (serde through [`strict`], unknown
//! fields rejected) -> its price, admitted by the solve budget -> validated
//! numerics input (`graph::Graph`) -> numerics on a blocking thread within the
//! request's deadline -> wire response (finite numbers only).

#![warn(missing_docs)]

pub mod api;
pub mod app;
pub mod benchmark;
pub mod cli;
pub mod config;
pub mod control;
pub mod cost;
pub mod deadline;
pub mod graph;
pub mod ode;
pub mod optimize;
pub mod plot;
pub mod rigidity;
pub mod scenario;
pub mod sim;
pub mod spectral;
pub mod strict;
pub mod validate;
#[cfg(any(test, feature = "workloads"))]
pub mod workloads;
