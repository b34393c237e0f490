//! 10⁷ steps of the bundled 13-agent tree (`tree13`, the adaptive optimal-norm law
//! (3.67)+(3.73)): no drift off SO(3), bounded estimates, constant memory.
//!
//! Ignored by default (about a minute in release); run it with
//! `cargo test --release -p formation-sim --test ten_million_steps -- --ignored --nocapture`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers

use formation_sim::Scenario;
use formation_sim::runner::{RunHooks, Runner};
use formation_sim::sample::{AgentSample, NetworkSample};
use formation_sim::scenario::bundled;

const STEPS: u64 = 10_000_000;

/// This process's resident memory \[KiB\] (`VmRSS`).
fn resident() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap()
}

/// Watches every sample: the largest `| ‖q‖ − 1 |`, the largest estimate word, and
/// the resident memory once the run has settled and at its end.
#[derive(Default)]
struct Watch {
    drift: f64,
    estimate: f64,
    rate: f64,
    instants: u64,
    settled: Option<u64>,
    done: u64,
}

impl RunHooks for Watch {
    fn instant(&mut self, agents: &[AgentSample], _network: &NetworkSample) {
        self.instants += 1;
        for s in agents {
            let norm = s.state[..4].iter().map(|x| x * x).sum::<f64>().sqrt();
            let drift = (norm - 1.0).abs();
            self.drift = self.drift.max(if drift.is_finite() {
                drift
            } else {
                f64::INFINITY
            });
            for e in &s.estimates {
                self.estimate = self.estimate.max(if e.is_finite() {
                    e.abs()
                } else {
                    f64::INFINITY
                });
            }
            for w in &s.state[4..7] {
                self.rate = self.rate.max(if w.is_finite() {
                    w.abs()
                } else {
                    f64::INFINITY
                });
            }
        }
    }

    fn progress(&mut self, done: u64, _total: u64) {
        self.done = done;
        if done == STEPS / 100 {
            self.settled = Some(resident());
        }
    }
}

#[test]
#[ignore = "10⁷ steps: run in release (see the module docs)"]
fn ten_million_steps_of_tree13_stay_on_so3_with_bounded_estimates_in_constant_memory() {
    let mut scenario = Scenario::from_toml(bundled("tree13").unwrap()).unwrap();
    #[allow(clippy::cast_precision_loss)]
    {
        scenario.duration = STEPS as f64 * scenario.step;
    }
    assert_eq!(scenario.steps(), STEPS);
    let runner = Runner::new(scenario).unwrap();
    let mut watch = Watch::default();
    let started = std::time::Instant::now();
    let outcome = runner.run(&mut watch).unwrap();
    let end = resident();
    let settled = watch.settled.unwrap();
    eprintln!(
        "{} steps in {:?}: max | |q| - 1 | = {:e}, max |estimate| = {}, max |Ω| = {}, \
         resident {settled} KiB after 1 % and {end} KiB at the end",
        outcome.steps,
        started.elapsed(),
        watch.drift,
        watch.estimate,
        watch.rate,
    );
    assert_eq!(outcome.steps, STEPS);
    assert!(!outcome.interrupted);
    assert_eq!(outcome.counts.rejected, 0);
    assert_eq!(watch.instants, STEPS / 10 + 1);
    // The integrator is geometric (Runge–Kutta–Munthe-Kaas): no drift off SO(3)
    // beyond rounding, even after 10⁷ steps.
    assert!(watch.drift < 1e-9, "drift {:e}", watch.drift);
    // Ĵ stays bounded (its projection keeps it positive definite, and it settles).
    assert!(watch.estimate < 100.0, "estimate {}", watch.estimate);
    assert!(watch.rate < 10.0, "rate {}", watch.rate);
    // Nothing grows with the run: at most 4 MiB more than after 1 % of it.
    assert!(
        end.saturating_sub(settled) < 4 * 1024,
        "resident memory grew from {settled} KiB to {end} KiB"
    );
}
