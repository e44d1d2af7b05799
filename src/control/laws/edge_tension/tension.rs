//! Ji & Egerstedt (2007) edge tension: rendezvous (or formation) that never
//! loses a link.
//!
//! Links join with hysteresis: a pair becomes a link when ||x_ij|| <= Delta - eps
//! and stays one. Each link carries the tension potential
//! V_ij = ||x_ij||^2 / (Delta - ||x_ij||), which blows up as the link
//! stretches to Delta, and u = -k grad V:
//! u_i = -k sum_{j in N_i} (2 Delta - ||x_ij||) / (Delta - ||x_ij||)^2 x_ij.
//! The formation variant uses the error e_ij = x_ij - d_ij (d_ij = f_i - f_j
//! of the target shape) and Delta_ij = Delta - ||d_ij||; then
//! ||x_ij|| <= ||e_ij|| + ||d_ij|| < Delta keeps the link in range.
//!
//! The paper's guarantee is for continuous time; a sampled step can
//! overshoot Delta. Such a link is dropped and reported as [`Event::Lost`].

use super::EdgeTension;
use crate::control::{axpy, disk_graph, norm2, pair, sub, Event, P3};
use crate::graph::builders::ProximityWeight;

/// e_ij and Delta_ij for one link (offsets: the target shape, if any).
fn error(p: &EdgeTension, x: &[P3], f: Option<&[P3]>, [i, j]: [usize; 2]) -> (P3, f64) {
    let xij = sub(x[i], x[j]);
    match f {
        Some(f) => {
            let d = sub(f[i], f[j]);
            (sub(xij, d), p.delta - norm2(d).sqrt())
        }
        None => (xij, p.delta),
    }
}

/// Adds every pair within Delta - eps (Delta_ij - eps with offsets) and drops
/// links stretched to their range; `links` stays sorted.
pub fn update(
    p: &EdgeTension,
    x: &[P3],
    f: Option<&[P3]>,
    links: &mut Vec<[usize; 2]>,
) -> Vec<Event> {
    let mut events = Vec::new();
    links.retain(|&e| {
        let (err, range) = error(p, x, f, e);
        let keep = norm2(err).sqrt() < range;
        if !keep {
            events.push(Event::Lost(e));
        }
        keep
    });
    // Candidates: with offsets the largest join radius is Delta + max ||d||.
    let reach = match f {
        Some(f) => {
            let span = f
                .iter()
                .flat_map(|a| f.iter().map(move |b| norm2(sub(*a, *b))))
                .fold(0.0, f64::max)
                .sqrt();
            p.delta + span
        }
        None => p.delta - p.epsilon,
    };
    let near = disk_graph(x, reach, ProximityWeight::Constant);
    let mut have: std::collections::HashSet<[usize; 2]> = links.iter().copied().collect();
    for &[i, j] in near.edges() {
        let e = pair(i, j);
        if have.contains(&e) {
            continue;
        }
        let (err, range) = error(p, x, f, e);
        if range > p.epsilon && norm2(err).sqrt() <= range - p.epsilon {
            have.insert(e);
            links.push(e);
            events.push(Event::Added(e));
        }
    }
    links.sort_unstable();
    events
}

/// Sum of the link potentials (m^2 / m = m): the function u descends.
pub fn potential(p: &EdgeTension, x: &[P3], f: Option<&[P3]>, links: &[[usize; 2]]) -> f64 {
    links
        .iter()
        .map(|&e| {
            let (err, range) = error(p, x, f, e);
            let d = norm2(err).sqrt();
            norm2(err) / (range - d)
        })
        .sum()
}

/// u += -k grad V (module docs). Links at or past their range are skipped:
/// `update` drops them first.
pub fn velocity(p: &EdgeTension, x: &[P3], f: Option<&[P3]>, links: &[[usize; 2]], u: &mut [P3]) {
    for &e in links {
        let (err, range) = error(p, x, f, e);
        let d = norm2(err).sqrt();
        if d >= range {
            continue;
        }
        let c = p.gain * (2.0 * range - d) / (range - d).powi(2);
        axpy(&mut u[e[0]], -c, err);
        axpy(&mut u[e[1]], c, err);
    }
}
