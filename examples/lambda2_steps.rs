//! The Kim & Mesbahi step (`lambda2_max`) by its two programs, in process:
//! the certified subspace relaxation against the full interior-point SDP
//! (the reference), on connected teams of 10 to 200 agents at about six
//! neighbours each within R = 1 m, over consecutive periods of a closed loop
//! (each period moves the team by the subspace step). Prints a markdown
//! table for BENCHMARKS.md; with a directory argument it also writes
//! `lambda2_max_50.json`, a `control/step` body for one of the 50-agent
//! teams, for the HTTP row of `api/load.sh`.
//!
//! `cargo run --release --example lambda2_steps [DIR]`

use std::time::Instant;

use rand::{Rng, SeedableRng};
use serde_json::json;

use connctl::control::kim_mesbahi::{solve_by, StepSdp};
use connctl::control::laws::Lambda2Max;
use connctl::control::P3;
use connctl::deadline::Deadline;
use connctl::optimize::lambda2_subspace::{Method, Strategy};

const TEAMS: u64 = 4;
const PERIODS: usize = 5;

/// A connected team of n in a square at about six neighbours within 1 m, at
/// least 0.2 m apart.
fn team(n: usize, seed: u64) -> Vec<P3> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let side = (n as f64 * std::f64::consts::PI / 6.0).sqrt();
    let law = Lambda2Max::default();
    loop {
        let mut x: Vec<P3> = Vec::new();
        while x.len() < n {
            let p = [
                rng.random_range(0.0..side),
                rng.random_range(0.0..side),
                0.0,
            ];
            if x.iter().all(|q| (p[0] - q[0]).hypot(p[1] - q[1]) > 0.2) {
                x.push(p);
            }
        }
        // Connected: the step's own lambda_2 is positive.
        let probe = solve_by(&law, &x, 2, 1.0, Strategy::Subspace, &Deadline::never());
        if probe.lambda2_linearized.is_some_and(|t| t > 1e-4) {
            return x;
        }
    }
}

fn timed(law: &Lambda2Max, x: &[P3], s: Strategy) -> (StepSdp, f64) {
    let t = Instant::now();
    let out = solve_by(law, x, 2, 1.0, s, &Deadline::never());
    (out, t.elapsed().as_secs_f64() * 1e3)
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn ms(x: f64) -> String {
    if x >= 100.0 {
        format!("{x:.0} ms")
    } else {
        format!("{x:.2} ms")
    }
}

fn main() {
    let dir = std::env::args().nth(1);
    let law = Lambda2Max::default();
    println!("| n | teams x periods | full SDP, median (max) | subspace, median (max) | median speed-up | rounds, median (max) | largest order | fell back | subspace - full objective |");
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    for n in [10, 20, 50, 100, 200] {
        let (mut full_ms, mut sub_ms, mut rounds) = (Vec::new(), Vec::new(), Vec::new());
        let (mut order_max, mut fell_back, mut cases) = (0, 0, 0);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for seed in 0..TEAMS {
            let mut x = team(n, 1000 * n as u64 + seed);
            if n == 50 && seed == 0 {
                if let Some(d) = &dir {
                    let body = json!({"positions": x.iter().map(|p| [p[0], p[1]]).collect::<Vec<_>>(),
                                      "law": "lambda2_max", "graph": {"communication_radius": 1.0}});
                    std::fs::write(format!("{d}/lambda2_max_50.json"), body.to_string())
                        .expect("a writable directory");
                }
            }
            // The full SDP takes seconds at n = 200: there it runs once per team.
            let full_periods = if n >= 200 { 1 } else { PERIODS };
            for period in 0..PERIODS {
                cases += 1;
                let full = (period < full_periods).then(|| timed(&law, &x, Strategy::Full));
                let (sub, t) = timed(&law, &x, Strategy::Subspace);
                sub_ms.push(t);
                match sub.method {
                    Method::Subspace { order, rounds: r } => {
                        rounds.push(r as f64);
                        order_max = order_max.max(order);
                    }
                    Method::InteriorPoint => fell_back += 1,
                }
                if let Some((f, tf)) = full {
                    full_ms.push(tf);
                    let d = sub.info.objective - f.info.objective;
                    lo = lo.min(d);
                    hi = hi.max(d);
                }
                let dx = sub.dx.expect("the subspace step solves");
                for (xi, d) in x.iter_mut().zip(&dx) {
                    xi[0] += d[0];
                    xi[1] += d[1];
                }
            }
        }
        let (fm, fx) = (median(&mut full_ms), full_ms[full_ms.len() - 1]);
        let (sm, sx) = (median(&mut sub_ms), sub_ms[sub_ms.len() - 1]);
        let (rm, rx) = if rounds.is_empty() {
            (f64::NAN, f64::NAN)
        } else {
            (median(&mut rounds), rounds[rounds.len() - 1])
        };
        println!(
            "| {n} | {TEAMS} x {PERIODS} | {} ({}) | {} ({}) | {:.1} | {rm} ({rx}) | {order_max} | {fell_back} of {cases} | {lo:.1e} to {hi:.1e} |",
            ms(fm), ms(fx), ms(sm), ms(sx), fm / sm
        );
    }
}
