//! `formation sweep`: one scenario over many seeds, run in parallel on the machine's
//! cores, tabulated by seed.

use std::io::Write;
use std::sync::atomic::Ordering;
use std::time::Instant;

use formation_sim::SimError;
use formation_sim::session::{Exchange, Session};

use super::{Failure, load, prepare};

/// One seed's outcome in a sweep.
struct Outcome {
    seed: u64,
    initial: f64,
    last: f64,
    rate_time: Option<f64>,
    dis_time: Option<f64>,
}

pub(super) fn sweep(source: &str, seeds: u64, threads: Option<usize>) -> Result<(), Failure> {
    let base = load(source)?;
    // Check the law once on the scenario's own seed (bad gains fail here, exit 2).
    prepare(source, base.clone())?;
    let workers = threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, std::num::NonZero::get))
        .clamp(1, usize::try_from(seeds.max(1)).unwrap_or(1));
    let next = std::sync::atomic::AtomicU64::new(0);
    let started = Instant::now();
    let mut outcomes: Vec<Outcome> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..workers)
            .map(|_| {
                scope.spawn(|| -> Result<Vec<Outcome>, SimError> {
                    let mut out = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        if i >= seeds {
                            return Ok(out);
                        }
                        let mut s = base.clone();
                        s.seed = base.seed.wrapping_add(i);
                        let seed = s.seed;
                        let sum = Session::new(s)?
                            .run(&Exchange::Inproc { threads: 1 })?
                            .summary;
                        let d = sum.metric("disagreement").copied();
                        out.push(Outcome {
                            seed,
                            initial: d.map_or(0.0, |m| m.initial),
                            last: d.map_or(0.0, |m| m.last),
                            rate_time: sum.convergence.rate_time,
                            dis_time: sum.convergence.disagreement_time,
                        });
                    }
                })
            })
            .collect();
        let mut all = Vec::new();
        for h in handles {
            match h.join() {
                Ok(r) => all.extend(r?),
                Err(_) => return Err(SimError::AgentThread(0)),
            }
        }
        Ok(all)
    })?;
    outcomes.sort_by_key(|o| o.seed);
    eprintln!(
        "{} runs on {workers} threads in {:.3} s",
        outcomes.len(),
        started.elapsed().as_secs_f64()
    );
    out!(
        "{:>20}  {:>14}  {:>14}  {:>12}  {:>12}",
        "seed",
        "Ψ(0)",
        "Ψ(end)",
        "t_rate [s]",
        "t_Ψ [s]"
    );
    let fmt_t = |t: Option<f64>| t.map_or_else(|| "never".to_owned(), |t| format!("{t:.3}"));
    for o in &outcomes {
        out!(
            "{:>20}  {:>14.6e}  {:>14.6e}  {:>12}  {:>12}",
            o.seed,
            o.initial,
            o.last,
            fmt_t(o.rate_time),
            fmt_t(o.dis_time)
        );
    }
    let settled: Vec<f64> = outcomes.iter().filter_map(|o| o.rate_time).collect();
    #[allow(clippy::cast_precision_loss)]
    let n = settled.len() as f64;
    let mean = settled.iter().sum::<f64>() / n.max(1.0);
    let max = settled.iter().copied().fold(0.0, f64::max);
    let worst = outcomes.iter().map(|o| o.last).fold(0.0, f64::max);
    out!(
        "converged (rate): {}/{}   t_rate mean {:.3} s, max {:.3} s   worst final Ψ {:.3e}",
        settled.len(),
        outcomes.len(),
        mean,
        max,
        worst
    );
    Ok(())
}
