//! A bundled scenario run through the runner, recorded as it goes: the recording reads
//! back equal to the run's log, and its figure is drawn.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test helpers may fail loudly"
)]

use formation_sim::plot::{self, PlotBuffer, PlotOptions};
use formation_sim::record::{self, RecordOptions, Recorder};
use formation_sim::runner::{Fanout, LogCollector};
use formation_sim::sample::RunLog;
use formation_sim::{Runner, Scenario, scenario};

/// The 13-agent tree scenario, shortened to `duration` seconds.
fn tree13(duration: f64) -> Scenario {
    let mut s =
        Scenario::from_toml(scenario::bundled("fig3_11_tree13_optimal_adaptive").unwrap()).unwrap();
    s.duration = duration;
    s
}

/// Runs `runner` with a recorder to `path` and a figure's buffer among its hooks; the
/// log collected alongside, and the buffer.
fn record_run(runner: &Runner, path: &std::path::Path) -> (RunLog, PlotBuffer) {
    let n = runner.scenario().agent_count() as usize;
    let mut recorder =
        Recorder::for_scenario(path, runner.scenario(), &RecordOptions::default()).unwrap();
    let mut collector = LogCollector::new(n);
    let mut buffer = PlotBuffer::new(runner.layout());
    let outcome = runner
        .run(&mut Fanout(vec![
            &mut recorder,
            &mut collector,
            &mut buffer,
        ]))
        .unwrap();
    assert!(recorder.error().is_none(), "{:?}", recorder.error());
    let stats = recorder.finish().unwrap();
    assert_eq!(stats.network, outcome.instants);
    assert_eq!(stats.events, outcome.events);
    (collector.log, buffer)
}

#[test]
fn given_the_tree_scenario_when_recorded_through_the_hooks_then_the_recording_is_the_log() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("tree13.mcap");
    let runner = Runner::new(tree13(0.5)).unwrap();
    let (log, buffer) = record_run(&runner, &path);
    assert_eq!(log.agents.len(), 13);
    let back = record::read(&path).unwrap();
    assert_eq!(back, log);
    assert_eq!(log, runner.collect().unwrap().log);

    // The figure, from the buffer kept during the run and from the recording alike.
    let figure = dir.path().join("tree13.png");
    plot::render(&buffer, &figure, &PlotOptions::default()).unwrap();
    assert!(std::fs::metadata(&figure).unwrap().len() > 10_000);
    let again = dir.path().join("again.png");
    let from_file = PlotBuffer::from_log(runner.layout(), &back);
    plot::render(&from_file, &again, &PlotOptions::default()).unwrap();
    assert_eq!(
        std::fs::read(&figure).unwrap(),
        std::fs::read(&again).unwrap()
    );
}

#[test]
#[ignore = "writes the 13-agent tree figure for a person to look at: FORMATION_FIGURE_DIR=dir"]
fn write_tree13_figure_for_inspection() {
    let dir = std::path::PathBuf::from(std::env::var_os("FORMATION_FIGURE_DIR").unwrap());
    let runner = Runner::new(tree13(12.0)).unwrap();
    let (_, buffer) = record_run(&runner, &dir.join("tree13.mcap"));
    let options = PlotOptions {
        title: Some("13 agents, tree, optimal-norm adaptive law".to_owned()),
        ..PlotOptions::default()
    };
    plot::render(&buffer, dir.join("tree13.png"), &options).unwrap();
    plot::render(&buffer, dir.join("tree13.svg"), &options).unwrap();
}
