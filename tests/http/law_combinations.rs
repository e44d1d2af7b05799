//! Every law alone and in threes on every shipped scenario, as a user ticks
//! them on the dashboard: `POST /v1/compare` runs them, or answers a 422
//! whose every error points at a field of the request the user sent and
//! says what it needs.

use std::collections::BTreeSet;

use crate::common::{assert_valid, Server};
use serde_json::{json, Value};

/// The laws' kinds, as `GET /v1/laws` lists them.
async fn kinds(s: &Server) -> Vec<String> {
    let r = s.get("/v1/laws").await;
    assert_eq!(r.status, 200, "{}", r.text);
    r.json["laws"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["kind"].as_str().unwrap().to_string())
        .collect()
}

/// The groups a scenario is compared with: each law alone, then the laws in
/// threes (the list rotated by the scenario's index, so the nine scenarios
/// see different triples and every law is in one triple of each).
fn groups(kinds: &[String], rotation: usize) -> Vec<Vec<String>> {
    let mut out: Vec<Vec<String>> = kinds.iter().map(|k| vec![k.clone()]).collect();
    let n = kinds.len();
    let rotated: Vec<String> = (0..n).map(|i| kinds[(i + rotation) % n].clone()).collect();
    out.extend(rotated.chunks(3).map(|c| c.to_vec()));
    out
}

/// Why a 422 is one a user can act on: it is a problem document, and every
/// error names a field under the request's `scenario` or `laws` and says
/// what is wrong in words (no bare "null").
fn actionable(problem: &Value, laws: usize) -> Result<(), String> {
    let errors = problem["errors"].as_array().ok_or("no errors listed")?;
    if errors.is_empty() {
        return Err("an empty error list".into());
    }
    for e in errors {
        let pointer = e["pointer"].as_str().ok_or("an error without a pointer")?;
        let detail = e["detail"].as_str().ok_or("an error without a detail")?;
        let at_law = pointer
            .strip_prefix("/laws/")
            .and_then(|rest| rest.split('/').next())
            .and_then(|k| k.parse::<usize>().ok())
            .is_some_and(|k| k < laws);
        if !(at_law || pointer.starts_with("/scenario/")) {
            return Err(format!("{pointer} is not a field of the request"));
        }
        if detail.trim().len() < 12 || detail.trim() == "null" {
            return Err(format!("{pointer}: {detail:?} says too little"));
        }
    }
    Ok(())
}

/// What one scenario's groups gave.
#[derive(Default)]
struct Tally {
    ran: usize,
    refused: usize,
    failures: Vec<String>,
    ran_alone: BTreeSet<String>,
}

async fn compare_groups(s: &Server, kinds: &[String], scenarios: &[(usize, String)]) -> Tally {
    let mut t = Tally::default();
    for (index, key) in scenarios {
        let scenario = s.get(&format!("/v1/scenarios/{key}")).await.json;
        for laws in groups(kinds, *index) {
            let body = json!({"scenario": scenario, "laws": laws});
            let r = s.post("/v1/compare", &body).await;
            match r.status {
                200 => {
                    assert_valid("CompareResponse", &r.json);
                    let table = r.json["table"].as_array().unwrap();
                    let names: Vec<&str> = table
                        .iter()
                        .map(|row| row["law"].as_str().unwrap())
                        .collect();
                    if names != laws.iter().map(String::as_str).collect::<Vec<_>>() {
                        t.failures
                            .push(format!("{key} {laws:?}: the table lists {names:?}"));
                    }
                    if let [one] = laws.as_slice() {
                        t.ran_alone.insert(one.clone());
                    }
                    t.ran += 1;
                }
                422 => {
                    if let Err(why) = actionable(&r.json, laws.len()) {
                        t.failures
                            .push(format!("{key} {laws:?}: {why}: {}", r.text));
                    }
                    t.refused += 1;
                }
                status => t
                    .failures
                    .push(format!("{key} {laws:?}: status {status}: {}", r.text)),
            }
        }
    }
    t
}

#[tokio::test]
async fn every_law_alone_and_in_threes_runs_or_says_what_it_needs_on_every_shipped_scenario() {
    let s = Server::start().await;
    let kinds = kinds(&s).await;
    let listed = s.get("/v1/scenarios").await;
    let keys: Vec<(usize, String)> = listed.json["scenarios"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
        .map(|(k, sc)| (k, sc["key"].as_str().unwrap().to_string()))
        .collect();
    assert!(keys.len() >= 9, "{keys:?}");
    // Two at a time: the default server runs one solve per core.
    let (even, odd): (Vec<_>, Vec<_>) = keys.iter().cloned().partition(|(k, _)| k % 2 == 0);
    let (a, b) = tokio::join!(
        compare_groups(&s, &kinds, &even),
        compare_groups(&s, &kinds, &odd)
    );
    let failures: Vec<String> = a.failures.into_iter().chain(b.failures).collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // Not a suite that passes by refusing: every law runs alone on some
    // shipped scenario, but `sum`, whose bare name has no terms to add.
    let ran_alone: BTreeSet<String> = a.ran_alone.union(&b.ran_alone).cloned().collect();
    let never: Vec<&String> = kinds
        .iter()
        .filter(|k| *k != "sum" && !ran_alone.contains(*k))
        .collect();
    assert!(never.is_empty(), "never ran alone: {never:?}");
    eprintln!(
        "{} ran, {} refused with the field to set",
        a.ran + b.ran,
        a.refused + b.refused
    );
}
