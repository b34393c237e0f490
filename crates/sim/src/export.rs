//! A recording's time series as tables: what `formation export` writes.
//!
//! - [`agents_table`]: one row per agent sample: `agent`, `name`, `time`, then the
//!   kind's words as `state.W`, `command.W` and `estimates.W` (NaN where a word was
//!   not finite).
//! - [`network_table`]: one row per network sample: `time` and one column per metric.
//! - [`events_table`]: one row per event: `time`, `agent`, `kind`, `detail`.
//! - [`joined_table`]: the agents table with the network metrics of the same instant
//!   as `network.M` (empty where the network has no sample at that time): one table for
//!   one Parquet file.

use std::collections::HashMap;

use crate::record::Recording;
use crate::sample::AgentSample;
use crate::table::{Column, Table};

/// One group of an agent sample's words.
type Words = fn(&AgentSample) -> &[f64];

/// One row per agent sample, agent by agent, each in time order.
pub fn agents_table(rec: &Recording) -> Table {
    let samples: Vec<&AgentSample> = rec.log.agents.iter().flatten().collect();
    let layout = &rec.layout.layout;
    let mut t = Table::default();
    t.push(
        "agent",
        Column::U64(samples.iter().map(|s| u64::from(s.agent)).collect()),
    );
    t.push(
        "name",
        Column::Str(
            samples
                .iter()
                .map(|s| {
                    usize::try_from(s.agent)
                        .ok()
                        .and_then(|k| rec.layout.agents.get(k))
                        .cloned()
                        .unwrap_or_default()
                })
                .collect(),
        ),
    );
    t.push(
        "time",
        Column::F64(samples.iter().map(|s| s.time).collect()),
    );
    let groups: [(&str, &[String], Words); 3] = [
        ("state", &layout.state, |s| &s.state),
        ("command", &layout.command, |s| &s.command),
        ("estimates", &layout.estimates, |s| &s.estimates),
    ];
    for (group, names, words) in groups {
        for (i, name) in names.iter().enumerate() {
            t.push(
                format!("{group}.{name}"),
                Column::F64(
                    samples
                        .iter()
                        .map(|s| words(s).get(i).copied().unwrap_or(f64::NAN))
                        .collect(),
                ),
            );
        }
    }
    t
}

/// One row per network sample.
pub fn network_table(rec: &Recording) -> Table {
    let net = &rec.log.network;
    let mut t = Table::default();
    t.push("time", Column::F64(net.iter().map(|n| n.time).collect()));
    for (i, name) in rec.layout.layout.metric_names().into_iter().enumerate() {
        t.push(
            name,
            Column::F64(
                net.iter()
                    .map(|n| n.values.get(i).copied().unwrap_or(f64::NAN))
                    .collect(),
            ),
        );
    }
    t
}

/// One row per event.
pub fn events_table(rec: &Recording) -> Table {
    let ev = &rec.log.events;
    let mut t = Table::default();
    t.push("time", Column::F64(ev.iter().map(|e| e.time).collect()));
    t.push(
        "agent",
        Column::U64(ev.iter().map(|e| u64::from(e.agent)).collect()),
    );
    t.push(
        "kind",
        Column::Str(ev.iter().map(|e| e.kind.clone()).collect()),
    );
    t.push(
        "detail",
        Column::Str(ev.iter().map(|e| e.detail.clone()).collect()),
    );
    t
}

/// The agents table with the network metrics of each row's instant (`network.M`).
pub fn joined_table(rec: &Recording) -> Table {
    let mut t = agents_table(rec);
    let at: HashMap<u64, usize> = rec
        .log
        .network
        .iter()
        .enumerate()
        .map(|(i, n)| (n.time.to_bits(), i))
        .collect();
    let rows: Vec<Option<usize>> = rec
        .log
        .agents
        .iter()
        .flatten()
        .map(|s| at.get(&s.time.to_bits()).copied())
        .collect();
    for (i, name) in rec.layout.layout.metric_names().into_iter().enumerate() {
        t.push(
            format!("network.{name}"),
            Column::OptF64(
                rows.iter()
                    .map(|r| {
                        r.and_then(|r| rec.log.network.get(r))
                            .and_then(|n| n.values.get(i).copied())
                    })
                    .collect(),
            ),
        );
    }
    t
}
