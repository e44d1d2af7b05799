//! What the service offers by name: the shipped scenarios and the laws with
//! their defaults (`GET /v1/scenarios`, `GET /v1/scenarios/{key}`,
//! `GET /v1/laws`). The dashboard builds its pickers from these, so a law or a
//! scenario added to the code appears there without touching the page.

use serde::Serialize;

use crate::control::laws::{Law, KINDS};
use crate::scenario::builtin::{self, BUILTINS};

/// One entry of the scenario list.
#[derive(Debug, Clone, Serialize)]
pub struct ScenarioEntry {
    /// The key to fetch it by.
    pub key: &'static str,
    /// Its title.
    pub name: String,
    /// What it shows.
    pub description: String,
}

/// `GET /v1/scenarios`.
#[derive(Debug, Clone, Serialize)]
pub struct ScenarioList {
    /// Every shipped scenario.
    pub scenarios: Vec<ScenarioEntry>,
}

/// The shipped scenarios with their titles.
pub fn scenarios() -> ScenarioList {
    let text = |v: &serde_json::Value, k: &str| v[k].as_str().unwrap_or_default().to_string();
    ScenarioList {
        scenarios: BUILTINS
            .iter()
            .map(|b| {
                // The table's own test parses every entry.
                let v: serde_json::Value = serde_json::from_str(b.json).unwrap_or_default();
                ScenarioEntry {
                    key: b.key,
                    name: text(&v, "name"),
                    description: text(&v, "description"),
                }
            })
            .collect(),
    }
}

/// The scenario document with this key, or why there is none.
pub fn scenario(key: &str) -> Result<&'static str, String> {
    builtin::find(key).map(|b| b.json).ok_or_else(|| {
        let keys: Vec<&str> = BUILTINS.iter().map(|b| b.key).collect();
        format!(
            "no built-in scenario is named `{}`; the scenarios are {}",
            key.escape_debug(),
            keys.join(", ")
        )
    })
}

/// One entry of the law list.
#[derive(Debug, Clone, Serialize)]
pub struct LawEntry {
    /// The law's `kind`.
    pub kind: &'static str,
    /// The law with every parameter at its default, as a request spells it
    /// (a parameter without a default, such as `sum`'s `terms`, is empty).
    pub defaults: serde_json::Value,
}

/// `GET /v1/laws`.
#[derive(Debug, Clone, Serialize)]
pub struct LawList {
    /// Every law.
    pub laws: Vec<LawEntry>,
}

/// Every law with its defaults.
pub fn laws() -> LawList {
    LawList {
        laws: KINDS
            .iter()
            .filter_map(|&kind| {
                let law = Law::default_of(kind)?;
                Some(LawEntry {
                    kind,
                    defaults: serde_json::to_value(&law).ok()?,
                })
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_law_is_listed_and_its_defaults_parse_back_to_the_default() {
        let list = laws();
        assert_eq!(list.laws.len(), KINDS.len());
        for e in &list.laws {
            assert_eq!(e.defaults["kind"], e.kind);
            let back: Law = serde_json::from_value(e.defaults.clone()).unwrap();
            assert_eq!(Some(back), Law::default_of(e.kind), "{}", e.kind);
        }
    }

    #[test]
    fn unknown_scenario_names_the_known_ones() {
        let e = scenario("../stress_split").unwrap_err();
        assert!(
            e.contains("`../stress_split`") && e.contains("stress_split,"),
            "{e}"
        );
        assert!(scenario("stress_split").unwrap().contains("\"name\""));
    }
}
