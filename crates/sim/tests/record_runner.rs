//! A bundled scenario run through the runner, recorded as it goes: the recording reads
//! back equal to the run's log, and its figure is drawn.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test helpers may fail loudly"
)]

use formation_sim::plot::{self, PlotOptions};
use formation_sim::record::{self, AgentChannel, RecordError, RecordOptions, Recorder};
use formation_sim::runner::RunHooks;
use formation_sim::sample::{AgentSample, NetworkSample};
use formation_sim::{Runner, Scenario, scenario};

/// Streams every sampling instant into a recorder, keeping the first error.
struct RecordHooks {
    recorder: Recorder,
    error: Option<RecordError>,
}

impl RunHooks for RecordHooks {
    fn sample(&mut self, agents: &[AgentSample], network: &NetworkSample) {
        if self.error.is_none()
            && let Err(e) = self.recorder.record_instant(agents, network)
        {
            self.error = Some(e);
        }
    }
}

/// The 13-agent tree scenario, shortened to `duration` seconds.
fn tree13(duration: f64) -> Scenario {
    let mut s =
        Scenario::from_toml(scenario::bundled("fig3_11_tree13_optimal_adaptive").unwrap()).unwrap();
    s.duration = duration;
    s
}

fn record_run(scenario: Scenario, path: &std::path::Path) -> formation_sim::Run {
    let runner = Runner::new(scenario).unwrap();
    let n = runner.scenario().agent_count();
    let estimates = runner.agent_config(0).unwrap().estimates.len();
    let agents: Vec<_> = (0..n)
        .map(|k| AgentChannel::numbered(k, estimates))
        .collect();
    let recorder = Recorder::create(path, &agents, &RecordOptions::default()).unwrap();
    let mut hooks = RecordHooks {
        recorder,
        error: None,
    };
    let run = runner.run(&mut hooks).unwrap();
    assert!(hooks.error.is_none(), "{:?}", hooks.error);
    hooks.recorder.finish().unwrap();
    run
}

#[test]
fn given_the_tree_scenario_when_recorded_through_the_hooks_then_the_recording_is_the_log() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("tree13.mcap");
    let run = record_run(tree13(0.5), &path);
    assert_eq!(run.log.agents.len(), 13);
    let back = record::read(&path).unwrap();
    assert_eq!(back.agents, run.log.agents);
    assert_eq!(back.network, run.log.network);

    let figure = dir.path().join("tree13.png");
    plot::render(&back, &figure, &PlotOptions::default()).unwrap();
    assert!(std::fs::metadata(&figure).unwrap().len() > 10_000);
}

#[test]
#[ignore = "writes the 13-agent tree figure for a person to look at: FORMATION_FIGURE_DIR=dir"]
fn write_tree13_figure_for_inspection() {
    let dir = std::path::PathBuf::from(std::env::var_os("FORMATION_FIGURE_DIR").unwrap());
    let run = record_run(tree13(12.0), &dir.join("tree13.mcap"));
    let options = PlotOptions {
        title: Some("13 agents, tree, optimal-norm adaptive law".to_owned()),
        ..PlotOptions::default()
    };
    plot::render(&run.log, dir.join("tree13.png"), &options).unwrap();
    plot::render(&run.log, dir.join("tree13.svg"), &options).unwrap();
}
