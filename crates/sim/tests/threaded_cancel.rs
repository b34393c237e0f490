//! A threaded run stops between steps when cancelled: every agent thread stops after
//! the same step, and the log is the sequential run's stopped there.
#![allow(clippy::unwrap_used, clippy::panic)] // test helpers

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use formation_sim::runner::{Fanout, LogCollector, RunHooks};
use formation_sim::{Runner, Scenario};

/// 4 agents on a ring for 10⁶ steps: far longer than any test waits.
const LONG: &str = include_str!("data/long_ring4.toml");

/// Cancels the sequential run once `after` steps are done.
struct StopAfter {
    after: u64,
    stop: bool,
}

impl RunHooks for StopAfter {
    fn progress(&mut self, done: u64, _total: u64) {
        self.stop |= done >= self.after;
    }

    fn cancelled(&mut self) -> bool {
        self.stop
    }
}

fn runner() -> Runner {
    Runner::new(Scenario::from_toml(LONG).unwrap()).unwrap()
}

#[test]
fn cancelled_before_the_start_the_threads_stop_together_after_one_step() {
    // GIVEN a cancel flag already set
    let cancel = AtomicBool::new(true);
    // WHEN the run starts on 3 threads
    let mut log = LogCollector::new(4);
    let run = runner().run_threaded_until(3, &cancel, &mut log).unwrap();
    // THEN the threads agree on the first step they all reached, and stop there
    assert!(run.interrupted);
    assert_eq!(run.steps, 1);
    assert_eq!(log.log.agents.len(), 4);
    // the sample of step 1 and the final one, for every agent and the network
    assert!(log.log.agents.iter().all(|a| a.len() == 2));
    assert_eq!(log.log.network.len(), 2);
    assert_eq!(run.instants, 2);
}

#[test]
fn cancelled_mid_run_the_threaded_log_is_the_sequential_one_stopped_at_the_same_step() {
    let r = runner();
    let total = r.scenario().steps();
    // GIVEN a threaded run that is cancelled from another thread while it runs
    let cancel = AtomicBool::new(false);
    let (run, log) = std::thread::scope(|scope| {
        let handle = scope.spawn(|| {
            let mut log = LogCollector::new(4);
            let run = r.run_threaded_until(2, &cancel, &mut log);
            (run, log.log)
        });
        std::thread::sleep(Duration::from_millis(300));
        cancel.store(true, Ordering::SeqCst);
        handle.join().unwrap()
    });
    let run = run.unwrap();
    // THEN it stopped between steps, well before its end
    assert!(run.interrupted);
    assert!(run.steps >= 1 && run.steps < total, "{} steps", run.steps);
    let n = log.network.len();
    assert!(log.agents.iter().all(|a| a.len() == n));
    // AND its log is the sequential run's stopped after the same step, bit for bit
    let mut stop = StopAfter {
        after: run.steps,
        stop: false,
    };
    let mut sequential_log = LogCollector::new(4);
    let sequential = r
        .run(&mut Fanout(vec![&mut stop, &mut sequential_log]))
        .unwrap();
    assert!(sequential.interrupted);
    assert_eq!(sequential.steps, run.steps);
    assert_eq!(sequential, run, "outcomes differ");
    assert!(sequential_log.log == log, "logs differ");
}
