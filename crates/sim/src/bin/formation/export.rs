//! `formation export`: a recording's time series as CSV files or one Parquet file.

use std::path::{Path, PathBuf};

use formation_sim::export::{agents_table, events_table, joined_table, network_table};
use formation_sim::record::{RecordErrorKind, read_recording};

use super::{Failure, fail};

/// The arguments of `formation export`.
#[derive(clap::Args)]
#[command(group(clap::ArgGroup::new("to").required(true).multiple(true).args(["csv", "parquet"])))]
pub(super) struct ExportArgs {
    /// The recording (`formation run --record`).
    recording: PathBuf,
    /// A directory (created if missing) for `agents.csv` (one row per agent sample),
    /// `network.csv` (one row per network sample) and `events.csv`.
    #[arg(long, value_name = "DIR")]
    csv: Option<PathBuf>,
    /// One Parquet file: a row per agent sample, its words and the network metrics of
    /// its instant (`network.M`).
    #[arg(long, value_name = "FILE.parquet")]
    parquet: Option<PathBuf>,
}

pub(super) fn export(args: &ExportArgs) -> Result<(), Failure> {
    let input = args.recording.as_path();
    if !input.is_file() {
        return Err(fail(2, format!("{}: no such file", input.display())));
    }
    // Outputs checked before the recording is read.
    let parquet = match &args.parquet {
        Some(p) => Some(super::sweep::reserve_all(
            &input.display().to_string(),
            &[("--parquet", Some(p.as_path()))],
        )?),
        None => None,
    };
    if let Some(dir) = &args.csv
        && dir.exists()
        && !dir.is_dir()
    {
        return Err(fail(
            2,
            format!("--csv {}: exists and is not a directory", dir.display()),
        ));
    }
    let rec = read_recording(input).map_err(|e| {
        let code = if matches!(
            e.kind,
            RecordErrorKind::Mcap(_) | RecordErrorKind::NotFinished
        ) {
            2
        } else {
            1
        };
        fail(code, e.to_string())
    })?;
    if let Some(dir) = &args.csv {
        std::fs::create_dir_all(dir)
            .map_err(|e| fail(1, format!("--csv {}: {e}", dir.display())))?;
        let tables = [
            ("agents.csv", agents_table(&rec)),
            ("network.csv", network_table(&rec)),
            ("events.csv", events_table(&rec)),
        ];
        for (name, table) in &tables {
            write_csv(&dir.join(name), table)?;
        }
    }
    if let Some(Some(out)) = parquet.as_ref().and_then(|v| v.first()) {
        let table = joined_table(&rec);
        table
            .write_parquet(out.partial())
            .map_err(|e| fail(1, format!("--parquet {e}")))?;
        out.commit().map_err(|e| fail(1, e.to_string()))?;
        eprintln!("{}: {} rows", out.path().display(), table.rows());
    }
    Ok(())
}

fn write_csv(path: &Path, table: &formation_sim::table::Table) -> Result<(), Failure> {
    table
        .write_csv(path)
        .map_err(|e| fail(1, format!("--csv {e}")))?;
    eprintln!("{}: {} rows", path.display(), table.rows());
    Ok(())
}
