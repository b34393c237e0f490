//! Writes a synthetic three-agent run to an MCAP recording (and optionally its plot).
//!
//! ```text
//! cargo run -p formation-sim --example write_sample_mcap -- OUT.mcap [--plot FIG.png|svg]
//! cargo run -p formation-sim --example write_sample_mcap -- OUT.mcap --until-interrupted
//! ```
//!
//! With `--until-interrupted` it keeps recording (up to a few minutes) until Ctrl-C, then
//! finishes the file and prints how many samples it wrote.

use std::error::Error;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::time::Duration;

use formation_sim::plot::{self, PlotOptions};
use formation_sim::record::{self, RecordOptions, Recorder};

#[path = "../tests/record_support/synthetic.rs"]
#[allow(dead_code, reason = "shared with the tests")]
mod synthetic;

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args_os().skip(1);
    let out: PathBuf = args
        .next()
        .ok_or("usage: write_sample_mcap OUT.mcap [--plot FIG] [--until-interrupted]")?
        .into();
    let mut plot_path = None;
    let mut until_interrupted = false;
    while let Some(arg) = args.next() {
        match arg.to_str() {
            Some("--plot") => plot_path = Some(PathBuf::from(args.next().ok_or("--plot FIG")?)),
            Some("--until-interrupted") => until_interrupted = true,
            _ => return Err(format!("unexpected argument {}", arg.to_string_lossy()).into()),
        }
    }

    let log = synthetic::synthetic_log();
    if until_interrupted {
        return record_until_interrupted(&out);
    }
    let scenario = synthetic::synthetic_scenario();
    let stats = record::write(&out, &log, &scenario, &RecordOptions::default())?;
    println!("{}: {} messages", out.display(), stats.messages);
    if let Some(path) = plot_path {
        plot::render(
            &synthetic::synthetic_plot(&log),
            &path,
            &PlotOptions::default(),
        )?;
        println!("{}", path.display());
    }
    Ok(())
}

/// Records one long synthetic run, one step every millisecond, until Ctrl-C.
fn record_until_interrupted(out: &Path) -> Result<(), Box<dyn Error>> {
    const MAX_STEPS: u32 = 200_000;
    let stop = record::interrupt_flag()?;
    let scenario = synthetic::synthetic_scenario();
    let mut recorder = Recorder::for_scenario(out, &scenario, &RecordOptions::default())?;
    let mut steps = 0;
    for i in 0..MAX_STEPS {
        if stop.load(Ordering::SeqCst) {
            break;
        }
        for k in 0..synthetic::AGENTS {
            recorder.record_agent(&synthetic::agent_sample(k, i))?;
        }
        recorder.record_network(&synthetic::network_sample(i))?;
        steps += 1;
        if steps == 10 {
            println!("recording");
            std::io::stdout().flush()?;
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    let interrupted = stop.load(Ordering::SeqCst);
    let stats = recorder.finish()?;
    println!(
        "{} after {steps} steps: {} messages",
        if interrupted {
            "interrupted"
        } else {
            "completed"
        },
        stats.messages
    );
    Ok(())
}
