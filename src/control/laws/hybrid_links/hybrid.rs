//! Zavlanos & Pappas (2008) hybrid connectivity control: a discrete link set
//! that grows when agents come in range and shrinks only when the graph
//! stays connected, plus potentials that hold every kept link.
//!
//! Each control step (a "round"):
//! 1. every pair within the add radius r that is not a link becomes one;
//! 2. every link longer than r asks to be deleted; the requests are ranked
//!    by length (the auction: the most stretched link bids highest), and the
//!    first whose removal does not increase the number of connected
//!    components is granted. One deletion per round, because two deletions
//!    that are each safe alone can disconnect the graph together;
//! 3. between rounds, u = u_nom - k sum_{kept links} grad psi(||x_ij||^2) with
//!    psi(d^2) = s^2 / (R^2 - d^2), s = max(d^2 - r^2, 0): zero below r, C^1,
//!    and infinite at the range R, so a kept link never breaks in continuous
//!    time.
//!
//! The link set is the law's state (sorted pairs i < j). Without a state, the
//! initial links are all pairs closer than R.

use crate::control::{axpy, disk_graph, norm2, pair, sub, Event, P3};
use crate::graph::builders::ProximityWeight;
use crate::graph::Graph;

/// Initial links: every pair closer than `range`.
pub fn initial_links(x: &[P3], range: f64) -> Vec<[usize; 2]> {
    let g = disk_graph(x, range, ProximityWeight::Constant);
    let mut links: Vec<[usize; 2]> = g
        .edges()
        .iter()
        .filter(|&&[i, j]| norm2(sub(x[i], x[j])) < range * range)
        .map(|&[i, j]| pair(i, j))
        .collect();
    links.sort_unstable();
    links
}

/// Connected components of the link graph, without link `skip`.
fn components(n: usize, links: &[[usize; 2]], skip: Option<usize>) -> usize {
    let kept: Vec<[usize; 2]> = links
        .iter()
        .enumerate()
        .filter(|&(k, _)| Some(k) != skip)
        .map(|(_, &e)| e)
        .collect();
    let m = kept.len();
    crate::graph::components::components(&Graph::from_parts_unchecked(n, kept, vec![1.0; m], false))
        .1
}

/// One round (module docs): additions, then at most one granted deletion.
pub fn update(x: &[P3], range: f64, add_radius: f64, links: &mut Vec<[usize; 2]>) -> Vec<Event> {
    let n = x.len();
    let mut events = Vec::new();
    links.retain(|&[i, j]| {
        let keep = norm2(sub(x[i], x[j])) < range * range;
        if !keep {
            events.push(Event::Lost([i, j]));
        }
        keep
    });
    let mut have: std::collections::HashSet<[usize; 2]> = links.iter().copied().collect();
    for &[i, j] in disk_graph(x, add_radius, ProximityWeight::Constant).edges() {
        let e = pair(i, j);
        if have.insert(e) {
            links.push(e);
            events.push(Event::Added(e));
        }
    }
    links.sort_unstable();
    let r2 = add_radius * add_radius;
    let mut requests: Vec<(f64, usize)> = links
        .iter()
        .enumerate()
        .map(|(k, &[i, j])| (norm2(sub(x[i], x[j])), k))
        .filter(|&(d2, _)| d2 > r2)
        .collect();
    requests.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    let before = components(n, links, None);
    let mut granted = None;
    for &(_, k) in &requests {
        if granted.is_some() {
            events.push(Event::Denied(
                links[k],
                "another deletion was granted this round",
            ));
        } else if components(n, links, Some(k)) > before {
            events.push(Event::Denied(
                links[k],
                "the deletion would disconnect the graph",
            ));
        } else {
            granted = Some(k);
            events.push(Event::Deleted(links[k]));
        }
    }
    if let Some(k) = granted {
        links.remove(k);
    }
    events
}

/// sum over links of psi (module docs).
pub fn potential(x: &[P3], range: f64, add_radius: f64, links: &[[usize; 2]]) -> f64 {
    links
        .iter()
        .map(|&[i, j]| {
            let d2 = norm2(sub(x[i], x[j]));
            let s = (d2 - add_radius * add_radius).max(0.0);
            s * s / (range * range - d2)
        })
        .sum()
}

/// u -= k grad psi for every kept link shorter than R.
pub fn velocity(
    gain: f64,
    x: &[P3],
    (range, add_radius): (f64, f64),
    links: &[[usize; 2]],
    u: &mut [P3],
) {
    let (rr, r2) = (range * range, add_radius * add_radius);
    for &[i, j] in links {
        let xij = sub(x[i], x[j]);
        let d2 = norm2(xij);
        let s = d2 - r2;
        let q = rr - d2;
        if s <= 0.0 || q <= 0.0 {
            continue;
        }
        let dpsi = (2.0 * s * q + s * s) / (q * q);
        let c = gain * 2.0 * dpsi;
        axpy(&mut u[i], -c, xij);
        axpy(&mut u[j], c, xij);
    }
}
