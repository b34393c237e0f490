//! The lines a run and a validation print: numbers rounded to a few significant
//! digits, counts with their noun in the right number, plain words.

use formation_sim::number::{count, rounded};
use formation_sim::{Runner, Scenario, Summary};

/// Significant digits of a time \[s\] (a sample time such as `1.63`, kept whole).
const TIME_DIGITS: usize = 6;
/// Significant digits of a metric, a tolerance or a speed.
const DIGITS: usize = 4;

/// `validate`'s line: `SOURCE: ok — 4 rigid_body agents, 4 edges, law (3.67)+(3.73),
/// 100 steps of 0.01 s`.
pub(super) fn validated(source: &str, runner: &Runner) -> String {
    let s = runner.scenario();
    format!(
        "{source}: ok — {} {}, {}, law {}, {} of {} s",
        s.agent_count(),
        noun(s.agent_count(), &format!("{} agent", s.kind().name())),
        count(
            u64::try_from(runner.graph().edge_count()).unwrap_or(u64::MAX),
            "edge"
        ),
        runner.law_name(),
        count(s.steps(), "step"),
        rounded(s.step, TIME_DIGITS)
    )
}

/// `noun` (already with its qualifiers) in the number of `n`, without the number.
fn noun(n: u32, noun: &str) -> String {
    if n == 1 {
        noun.to_owned()
    } else {
        format!("{noun}s")
    }
}

/// The line of a finished run on standard error: steps, agents, time taken, speed.
pub(super) fn timing(s: &Scenario, steps: u64, seconds: f64) -> String {
    #[allow(clippy::cast_precision_loss)]
    let rate = (steps * u64::from(s.agent_count())) as f64 / seconds.max(1e-9);
    format!(
        "{}: {} × {} in {} s ({} agent-steps/s)",
        s.name,
        count(steps, "step"),
        count(s.agent_count(), "agent"),
        rounded(seconds, 3),
        rounded(rate, 3)
    )
}

/// One line: the kind's disagreement and rate error (where it has them; its first
/// metric otherwise), first and last, when the rate error settled (or that it never
/// did), and the end condition that ended the run (a capture) with its time.
pub(super) fn summary_line(s: &Scenario, sum: &Summary) -> String {
    let layout = s.kind().layout();
    let named = |name: &str| {
        let i = layout.metric(name)?;
        let m = sum.metric(name)?;
        Some((layout.metrics.get(i)?.title.clone(), m))
    };
    let mut parts = Vec::new();
    let mut names = vec!["disagreement", "rate_error"];
    if names.iter().all(|n| layout.metric(n).is_none())
        && let Some(first) = layout.metrics.first()
    {
        names = vec![first.name.as_str()];
    }
    for name in names {
        if let Some((title, m)) = named(name) {
            parts.push(format!(
                "{title} {} → {}",
                rounded(m.initial, DIGITS),
                rounded(m.last, DIGITS)
            ));
        }
    }
    if layout.metric("rate_error").is_some() {
        let tolerance = rounded(sum.convergence.rate_tolerance, DIGITS);
        parts.push(sum.convergence.rate_time.map_or_else(
            || format!("never settled (rate ≤ {tolerance})"),
            |t| {
                format!(
                    "settled (rate ≤ {tolerance}) at {} s",
                    rounded(t, TIME_DIGITS)
                )
            },
        ));
    }
    if let Some(e) = &sum.ended {
        parts.push(format!("{} at {} s", e.kind, rounded(e.time, TIME_DIGITS)));
    }
    format!("{}: {}", s.name, parts.join(", "))
}

#[cfg(test)]
mod tests {
    use super::noun;

    #[test]
    fn nouns_agree_with_their_number() {
        assert_eq!(noun(1, "rigid_body agent"), "rigid_body agent");
        assert_eq!(noun(3, "rigid_body agent"), "rigid_body agents");
    }
}
