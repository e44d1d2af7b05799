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
//! - [`spectral`]: dense and sparse Laplacian spectra, Fiedler vectors,
//!   lambda_2 gradients;
//! - [`rigidity`]: rigidity matrices, the pebble game, augmentation;
//! - [`optimize`]: convex programs on clarabel (safe-velocity QP, lambda_2 SDPs);
//! - [`control`]: the control laws behind `/v1/control/step`, one [`control::Law`] type;
//! - [`sim`]: RK4 and Dormand-Prince simulation of a team under a law;
//! - [`scenario`]: scenarios, runs and the comparison metrics;
//! - [`plot`]: SVG figures of runs (plotters);
//! - `workloads` (feature `workloads`): seeded benchmark instances shared
//!   with the peer comparison, outside the library's API.
//!
//! Service:
//! - [`config`]: limits and budgets with documented defaults;
//! - [`api`]: the axum application: wire types, handlers, errors as RFC 9457
//!   problems, middleware, and [`api::serve`];
//! - [`cli`]: the `connctl` command line (serve, and one-shot JSON commands).
//!
//! Data flow: JSON body -> `api` wire type (serde, unknown fields rejected)
//! -> validated numerics input (`graph::Graph`) -> numerics on a blocking
//! thread under the solve budget -> wire response (finite numbers only).

#![warn(missing_docs)]

pub mod api;
pub mod app;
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
