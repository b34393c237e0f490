//! Sweeps over gain grids and seeds, `--set` overrides and `formation export`: the same
//! table whatever the number of workers, CSV and Parquet with the expected columns,
//! overrides that change the run (and a bad path named, with a suggestion), and one
//! exported row per sample.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers

mod cli_support;
use cli_support::{formation, ring4, stderr, write};

use parquet::file::reader::{FileReader, SerializedFileReader};
use std::process::Command;

use formation_sim::scenario::{Override, OverrideError, Scenario};
use formation_sim::sweep::{Axis, Sweep};

fn grid() -> Vec<Axis> {
    vec![
        "law.mu=1,2,5,10".parse().unwrap(),
        "law.alpha=0.5,1,2,4".parse().unwrap(),
    ]
}

#[test]
fn a_grid_sweep_gives_the_same_table_on_one_and_two_workers() {
    let sweep = Sweep::new(&small(), &[], &grid(), 3).unwrap();
    assert_eq!(sweep.len(), 48);
    let one = sweep.run(1).unwrap();
    let two = sweep.run(2).unwrap();
    assert_eq!(one, two);
    let (a, b) = (sweep.table(&one), sweep.table(&two));
    assert_eq!(a.to_csv().unwrap(), b.to_csv().unwrap());
    // Rows by grid point, then seed; the first axis varies slowest.
    for (i, r) in one.iter().enumerate() {
        assert_eq!((r.index, r.grid, r.seed), (i, i / 3, 5 + (i % 3) as u64));
    }
    assert_eq!(one[3].values, ["1", "1"]);
    assert_eq!(one[12].values, ["2", "0.5"]);
    // The gains reached the runs: two grid points of the same seed differ.
    let final_of = |k: usize| one[k].summary.metric("disagreement").unwrap().last;
    assert_ne!(final_of(0).to_bits(), final_of(45).to_bits());
}

#[test]
fn sweep_csv_and_parquet_are_identical_for_any_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "small.toml", &small());
    let mut csvs = Vec::new();
    let mut parquets = Vec::new();
    for threads in ["1", "2"] {
        let csv = dir.path().join(format!("t{threads}.csv"));
        let pq = dir.path().join(format!("t{threads}.parquet"));
        let o = Command::new(env!("CARGO_BIN_EXE_formation"))
            .args(["sweep", &path, "--seeds", "3", "--threads", threads])
            .args(["--grid", "law.mu=1,2,5,10", "--grid", "law.alpha=0.5,1,2,4"])
            .arg("--csv")
            .arg(&csv)
            .arg("--parquet")
            .arg(&pq)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
        let out = String::from_utf8_lossy(&o.stdout).into_owned();
        assert_eq!(out.lines().count(), 1 + 48 + 1, "{out}");
        csvs.push(std::fs::read_to_string(&csv).unwrap());
        parquets.push(std::fs::read(&pq).unwrap());
    }
    assert_eq!(csvs[0], csvs[1]);
    assert_eq!(parquets[0], parquets[1]);
    let csv = &csvs[0];
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for column in [
        "grid",
        "seed",
        "law.mu",
        "law.alpha",
        "steps",
        "rate_time",
        "disagreement_time",
        "disagreement_initial",
        "disagreement_final",
        "disagreement_tail_max",
    ] {
        assert!(header.contains(&column), "{column} not in {header:?}");
    }
    assert_eq!(&header[..4], ["grid", "seed", "law.mu", "law.alpha"]);
    assert_eq!(csv.lines().count(), 1 + 48);
    let row: Vec<&str> = csv.lines().nth(14).unwrap().split(',').collect();
    assert_eq!(&row[..4], ["4", "6", "2.0", "0.5"]);
    assert_eq!(row.len(), header.len());
    assert_eq!(&parquets[0][..4], b"PAR1");
    // The Parquet file reads back: 48 rows, the CSV's columns.
    let reader =
        SerializedFileReader::new(std::fs::File::open(dir.path().join("t1.parquet")).unwrap())
            .unwrap();
    let meta = reader.metadata().file_metadata();
    assert_eq!(meta.num_rows(), 48);
    let names: Vec<&str> = meta
        .schema_descr()
        .columns()
        .iter()
        .map(|c| c.name())
        .collect();
    assert_eq!(names, header);
}

#[test]
fn a_bad_grid_point_is_named_before_any_run() {
    let e = Sweep::new(&small(), &[], &["law.mu=1,-2".parse().unwrap()], 2).unwrap_err();
    assert!(e.is_input());
    let msg = e.to_string();
    assert!(
        msg.contains("grid point law.mu=-2") && msg.contains("law.mu"),
        "{msg}"
    );
    let e = Sweep::new(&small(), &[], &["law.muu=1,2".parse().unwrap()], 2).unwrap_err();
    assert!(e.to_string().contains("did you mean `law.mu`"), "{e}");
}

#[test]
fn overrides_set_existing_and_default_keys_and_name_bad_paths() {
    let s = Scenario::from_toml_with(
        &small(),
        &[
            "duration=0.2".parse().unwrap(),
            "seed=9".parse().unwrap(),
            "law.mu=2".parse().unwrap(),
            "agents.inertia.values[1]=1.25".parse().unwrap(),
        ],
    )
    .unwrap();
    assert_eq!((s.duration, s.seed), (0.2, 9));
    assert!(s.text().contains("mu = 2.0"), "{}", s.text());
    assert!(s.text().contains("1.25"), "{}", s.text());
    // A key the file leaves to its default.
    let s = Scenario::from_toml_with(&small(), &["summary.rate_tolerance=0.5".parse().unwrap()]);
    assert!(s.is_ok(), "{s:?}");
    for (arg, path, suggestion) in [
        ("law.muu=2", "law.muu", Some("law.mu")),
        ("durration=2", "durration", Some("duration")),
        (
            "agents.inertai.values=[1,1,1]",
            "agents.inertai.values",
            Some("agents.inertia"),
        ),
    ] {
        let e =
            Scenario::from_toml_with(&small(), &[arg.parse::<Override>().unwrap()]).unwrap_err();
        match &e {
            OverrideError::NotFound {
                path: p,
                suggestion: s,
            } => {
                assert_eq!(p, path, "{e}");
                assert_eq!(s.as_deref(), suggestion, "{e}");
            }
            other => panic!("{arg}: {other}"),
        }
    }
    let e = Scenario::from_toml_with(&small(), &["law.mu=fast".parse().unwrap()]).unwrap_err();
    assert!(
        matches!(e, OverrideError::WrongType { ref path, .. } if path == "law.mu"),
        "{e}"
    );
    let e = Scenario::from_toml_with(&small(), &["agents.inertia.values[3]=1".parse().unwrap()])
        .unwrap_err();
    assert!(matches!(e, OverrideError::Index { len: 3, .. }), "{e}");
}

#[test]
fn set_on_the_command_line_changes_the_run_and_a_bad_path_is_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "small.toml", &small());
    let summary = |extra: &[&str], name: &str| {
        let out = dir.path().join(name);
        let o = Command::new(env!("CARGO_BIN_EXE_formation"))
            .arg("run")
            .arg(&path)
            .args(extra)
            .arg("--summary")
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        v
    };
    let plain = summary(&[], "a.json");
    let set = summary(&["--set", "duration=0.2", "--set", "law.mu=1"], "b.json");
    assert_eq!(plain["duration"], 0.4);
    assert_eq!(set["duration"], 0.2);
    assert_ne!(plain["counts"]["steps"], set["counts"]["steps"]);
    let seeded = summary(&["--set", "seed=11"], "c.json");
    assert_eq!(seeded["seed"], 11);
    for cmd in ["run", "validate", "sweep"] {
        let o = formation(&[cmd, &path, "--set", "law.muu=3"]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{cmd}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{cmd}: {err}");
        assert!(err.contains("law.muu"), "{cmd}: {err}");
        assert!(err.contains("did you mean `law.mu`"), "{cmd}: {err}");
    }
    let o = formation(&["validate", &path, "--set", "law.mu"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = formation(&["validate", &path, "--set", "law.mu=abc"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("law.mu"), "{}", stderr(&o));
    // No output file is left behind by a refused sweep.
    let csv = dir.path().join("never.csv");
    let o = Command::new(env!("CARGO_BIN_EXE_formation"))
        .args(["sweep", &path, "--grid", "law.muu=1,2", "--csv"])
        .arg(&csv)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(!csv.exists());
    let leftovers = std::fs::read_dir(dir.path())
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .contains("partial")
        })
        .count();
    assert_eq!(leftovers, 0);
}

#[test]
fn export_gives_one_row_per_sample() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "small.toml", &small());
    let rec = dir.path().join("run.mcap");
    let o = Command::new(env!("CARGO_BIN_EXE_formation"))
        .arg("run")
        .arg(&path)
        .arg("--record")
        .arg(&rec)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let recording = formation_sim::record::read_recording(&rec).unwrap();
    let agent_samples: usize = recording.log.agents.iter().map(Vec::len).sum();
    let network_samples = recording.log.network.len();
    assert!(agent_samples > 4 && network_samples > 1);

    let out = dir.path().join("tables");
    let pq = dir.path().join("run.parquet");
    let o = Command::new(env!("CARGO_BIN_EXE_formation"))
        .arg("export")
        .arg(&rec)
        .arg("--csv")
        .arg(&out)
        .arg("--parquet")
        .arg(&pq)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let agents = std::fs::read_to_string(out.join("agents.csv")).unwrap();
    assert_eq!(agents.lines().count(), 1 + agent_samples);
    let header: Vec<&str> = agents.lines().next().unwrap().split(',').collect();
    assert_eq!(&header[..3], ["agent", "name", "time"]);
    for w in &recording.layout.layout.state {
        assert!(
            header.contains(&format!("state.{w}").as_str()),
            "{header:?}"
        );
    }
    let network = std::fs::read_to_string(out.join("network.csv")).unwrap();
    assert_eq!(network.lines().count(), 1 + network_samples);
    assert!(network.starts_with("time,"));
    // The first agent row holds the recorded numbers, bit for bit.
    let first: Vec<&str> = agents.lines().nth(1).unwrap().split(',').collect();
    let s0 = &recording.log.agents[0][0];
    assert_eq!(
        first[2].parse::<f64>().unwrap().to_bits(),
        s0.time.to_bits()
    );
    assert_eq!(
        first[3].parse::<f64>().unwrap().to_bits(),
        s0.state[0].to_bits()
    );

    let reader = SerializedFileReader::new(std::fs::File::open(&pq).unwrap()).unwrap();
    let meta = reader.metadata().file_metadata();
    assert_eq!(meta.num_rows(), i64::try_from(agent_samples).unwrap());
    assert!(
        meta.schema_descr()
            .columns()
            .iter()
            .any(|c| c.name() == "network.disagreement")
    );

    // Exactly one of --csv and --parquet is needed; a missing recording is exit 2.
    assert_eq!(
        formation(&["export", rec.to_str().unwrap()]).status.code(),
        Some(2)
    );
    let missing = dir.path().join("missing.mcap");
    let o = formation(&[
        "export",
        missing.to_str().unwrap(),
        "--parquet",
        pq.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

/// The small ring of the sweeps, for 0.4 s.
fn small() -> String {
    ring4(0.4)
}
