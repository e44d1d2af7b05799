//! Request parsing, validation and conversion of every endpoint, on
//! arbitrary bytes: the first byte picks the endpoint, the rest is the body.
//! Any answer is fine except a panic, a hang past the deadline, or a 500.
//!
//! cargo fuzz run requests --sanitizer none fuzz/corpus/requests
#![no_main]

use std::time::Duration;

use connctl::app::{endpoints, handle, ServiceError};
use connctl::config::Config;
use connctl::deadline::Deadline;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&which, body)) = data.split_first() else {
        return;
    };
    let all = endpoints();
    let endpoint = all[which as usize % all.len()].path;
    let config = Config {
        max_agents: 64,
        sdp_max_nodes: 24,
        max_sim_steps: 500,
        ..Config::default()
    };
    let deadline = Deadline::after(Duration::from_millis(200));
    if let Some(Err(e)) = handle(endpoint, body, &config, &deadline) {
        assert!(!matches!(e, ServiceError::Internal(_)), "{endpoint}: {e}");
    }
});
