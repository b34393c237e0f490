//! Long runs: nothing proportional to a run's length is built before it starts.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers

use std::time::{Duration, Instant};

use formation_sim::runner::{RunHooks, Runner};
use formation_sim::scenario::bundled;
use formation_sim::{Scenario, SimError};

/// This process's resident memory \[KiB\] (`VmRSS`), and its peak (`VmHWM`).
fn memory() -> (u64, u64) {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    let field = |name: &str| {
        status
            .lines()
            .find_map(|l| l.strip_prefix(name))
            .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
            .unwrap()
    };
    (field("VmRSS:"), field("VmHWM:"))
}

/// The bundled scenario `name` with its `duration` replaced.
fn with_duration(name: &str, duration: &str) -> String {
    let text = bundled(name).unwrap();
    let line = text.lines().find(|l| l.starts_with("duration = ")).unwrap();
    text.replace(line, &format!("duration = {duration}"))
}

/// Stops a run after `after` steps.
struct StopAfter {
    after: u64,
    done: u64,
}

impl RunHooks for StopAfter {
    fn progress(&mut self, done: u64, _total: u64) {
        self.done = done;
    }

    fn cancelled(&mut self) -> bool {
        self.done >= self.after
    }
}

#[test]
fn a_tracking_scenario_of_1e8_seconds_validates_and_starts_in_constant_memory() {
    for name in [
        "tracking_fuel_depletion",
        "tracking_moving_mass",
        "tracking_fuel_depletion_sigma",
    ] {
        let text = with_duration(name, "1e8");
        let (_, peak_before) = memory();
        let started = Instant::now();
        // Either a typed refusal naming the duration, or a run that can start at once.
        match Scenario::from_toml(&text).map(Runner::new) {
            Err(e) => assert!(e.to_string().contains("duration"), "{name}: {e}"),
            Ok(Err(e)) => {
                assert!(matches!(e, SimError::Scenario(_)), "{name}: {e}");
                assert!(e.to_string().contains("duration"), "{name}: {e}");
            }
            Ok(Ok(runner)) => {
                assert!(runner.scenario().steps() >= 10_000_000_000, "{name}");
                let mut hooks = StopAfter {
                    after: 200,
                    done: 0,
                };
                let outcome = runner.run(&mut hooks).unwrap();
                assert!(outcome.interrupted, "{name}");
                assert!(outcome.steps < 1000, "{name}: {}", outcome.steps);
            }
        }
        assert!(
            started.elapsed() < Duration::from_secs(30),
            "{name}: {:?}",
            started.elapsed()
        );
        let (_, peak_after) = memory();
        assert!(
            peak_after.saturating_sub(peak_before) < 64 * 1024,
            "{name}: the peak memory grew by {} KiB",
            peak_after - peak_before
        );
    }
}
