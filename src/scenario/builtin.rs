//! The scenarios shipped in `examples/scenarios/`, compiled into the binary so
//! the dashboard and `GET /v1/scenarios` can offer them by name.
//!
//! A name is only ever a key of this table: nothing a request says is opened
//! as a path, so `../etc/passwd` is simply an unknown name.

/// One shipped scenario: its key (the file stem) and its JSON text.
#[derive(Debug, Clone, Copy)]
pub struct Builtin {
    /// The key used in URLs (`formation_obstacles`).
    pub key: &'static str,
    /// The scenario document, as in `examples/scenarios/<key>.json`.
    pub json: &'static str,
}

macro_rules! builtins {
    ($($key:literal),+ $(,)?) => {
        /// Every shipped scenario, in a stable order.
        pub const BUILTINS: &[Builtin] = &[$(Builtin {
            key: $key,
            json: include_str!(concat!("../../examples/scenarios/", $key, ".json")),
        }),+];
    };
}

builtins!(
    "formation_obstacles",
    "stress_split",
    "stress_corridor",
    "cyclic_pursuit_square",
    "cyclic_pursuit_random",
    "cyclic_pursuit_added_edge",
    "unicycle_swap",
    "drones_3d",
    "double_integrator_braking",
);

/// The shipped scenario with this key, if any.
pub fn find(key: &str) -> Option<&'static Builtin> {
    BUILTINS.iter().find(|b| b.key == key)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_file_in_the_folder_is_built_in_and_parses() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/scenarios");
        let mut files: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .filter_map(|e| {
                let p = e.unwrap().path();
                (p.extension()? == "json").then(|| p.file_stem().unwrap().to_string_lossy().into())
            })
            .collect();
        files.sort();
        let mut keys: Vec<String> = BUILTINS.iter().map(|b| b.key.to_string()).collect();
        keys.sort();
        assert_eq!(
            files, keys,
            "examples/scenarios and the built-in table differ"
        );
        for b in BUILTINS {
            let v: serde_json::Value = serde_json::from_str(b.json).unwrap();
            assert!(v["name"].is_string(), "{} has a name", b.key);
        }
    }

    #[test]
    fn names_are_keys_never_paths() {
        assert!(find("formation_obstacles").is_some());
        for bad in [
            "../formation_obstacles",
            "/etc/passwd",
            "formation_obstacles.json",
            "",
        ] {
            assert!(find(bad).is_none(), "{bad}");
        }
    }
}
