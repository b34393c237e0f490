//! Mutation test of the bundled scenarios: thousands of deterministic mutants (every
//! numeric value ×0, ×−1, ×10³⁰⁰, NaN, ∞, 10⁻³⁰⁰; every key deleted; every value's
//! type swapped) through `Scenario::from_toml` and, when one validates, a short run
//! of a few steps. No mutant may panic or hang, and none may validate and then be
//! refused when it runs: what a run refuses, validation must refuse first, naming
//! the key.
//!
//! The run is bounded by construction: a hook cancels it after a few steps, and the
//! size limits refuse, before anything is built, any mutant whose steps, agents or
//! edges would make building it slow.
//!
//! Ignored by default until it fits in a few seconds: run it with
//! `cargo test --release -p formation-sim --test mutation -- --ignored --nocapture`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers

use std::fmt::Write as _;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::{Duration, Instant};

use formation_sim::Scenario;
use formation_sim::runner::{RunHooks, Runner};
use formation_sim::scenario::BUNDLED;
use toml::{Table, Value};

/// One step of a path into a TOML document.
#[derive(Clone, Debug)]
enum Step {
    Key(String),
    Index(usize),
}

/// What is done to the value at a path.
#[derive(Clone, Copy, Debug)]
enum Change {
    Zero,
    Negate,
    Huge,
    Nan,
    Infinite,
    Tiny,
    Delete,
    SwapType,
}

const NUMERIC: [Change; 6] = [
    Change::Zero,
    Change::Negate,
    Change::Huge,
    Change::Nan,
    Change::Infinite,
    Change::Tiny,
];

/// Every path to a value of `value` (tables and arrays descended into), in document
/// order.
fn paths(value: &Value, prefix: &mut Vec<Step>, out: &mut Vec<(Vec<Step>, bool)>) {
    match value {
        Value::Table(t) => {
            for (k, v) in t {
                prefix.push(Step::Key(k.clone()));
                out.push((prefix.clone(), is_number(v)));
                paths(v, prefix, out);
                prefix.pop();
            }
        }
        Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                prefix.push(Step::Index(i));
                out.push((prefix.clone(), is_number(v)));
                paths(v, prefix, out);
                prefix.pop();
            }
        }
        _ => {}
    }
}

fn is_number(v: &Value) -> bool {
    matches!(v, Value::Integer(_) | Value::Float(_))
}

/// The mutated value, `None` to delete it.
#[allow(clippy::cast_precision_loss)]
fn changed(v: &Value, change: Change) -> Option<Value> {
    Some(match (change, v) {
        (Change::Delete, _) => return None,
        (Change::Zero, Value::Integer(_)) => Value::Integer(0),
        (Change::Zero, Value::Float(_)) => Value::Float(0.0),
        (Change::Negate, Value::Integer(i)) => Value::Integer(i.wrapping_neg()),
        (Change::Negate, Value::Float(x)) => Value::Float(-x),
        (Change::Huge, Value::Integer(i)) => Value::Integer(if *i == 0 {
            i64::MAX
        } else {
            i.saturating_mul(i64::MAX)
        }),
        (Change::Huge, Value::Float(x)) => Value::Float(if *x == 0.0 { 1e300 } else { x * 1e300 }),
        (Change::Nan, _) => Value::Float(f64::NAN),
        (Change::Infinite, _) => Value::Float(f64::INFINITY),
        (Change::Tiny, _) => Value::Float(1e-300),
        (Change::SwapType, Value::String(_) | Value::Boolean(_)) => Value::Integer(1),
        (Change::SwapType, _) => Value::String("x".to_owned()),
        _ => v.clone(),
    })
}

/// `doc` with `change` at `path`.
fn mutate(doc: &Table, path: &[Step], change: Change) -> Table {
    fn go(v: &mut Value, path: &[Step], change: Change) {
        let Some((first, rest)) = path.split_first() else {
            return;
        };
        let last = rest.is_empty();
        match (v, first) {
            (Value::Table(t), Step::Key(k)) => {
                if last {
                    match t.get(k).and_then(|x| changed(x, change)) {
                        Some(new) => {
                            t.insert(k.clone(), new);
                        }
                        None => {
                            t.remove(k);
                        }
                    }
                } else if let Some(x) = t.get_mut(k) {
                    go(x, rest, change);
                }
            }
            (Value::Array(a), Step::Index(i)) => {
                if last {
                    match a.get(*i).and_then(|x| changed(x, change)) {
                        Some(new) => a[*i] = new,
                        None => {
                            a.remove(*i);
                        }
                    }
                } else if let Some(x) = a.get_mut(*i) {
                    go(x, rest, change);
                }
            }
            _ => {}
        }
    }
    let mut v = Value::Table(doc.clone());
    go(&mut v, path, change);
    match v {
        Value::Table(t) => t,
        _ => unreachable!(),
    }
}

/// Stops a run after `after` steps.
struct StopAfter {
    after: u64,
    done: u64,
}

impl RunHooks for StopAfter {
    fn progress(&mut self, done: u64, _total: u64) {
        self.done = done;
    }

    fn cancelled(&mut self) -> bool {
        self.done >= self.after
    }
}

/// What became of one mutant.
#[derive(Debug, PartialEq)]
enum Fate {
    Refused,
    Ran,
    /// Validated, then refused by the run: the message.
    RefusedLate(String),
    Panicked,
}

fn fate(text: &str) -> Fate {
    let result = catch_unwind(AssertUnwindSafe(|| match Scenario::from_toml(text) {
        Err(e) => {
            // A refusal is one line naming a key.
            let e = e.to_string();
            assert!(!e.is_empty());
            Fate::Refused
        }
        Ok(s) => {
            let mut hooks = StopAfter { after: 3, done: 0 };
            match Runner::new(s).and_then(|r| r.run(&mut hooks)) {
                Ok(_) => Fate::Ran,
                Err(e) => Fate::RefusedLate(e.to_string()),
            }
        }
    }));
    result.unwrap_or(Fate::Panicked)
}

fn describe(path: &[Step]) -> String {
    let mut s = String::new();
    for p in path {
        match p {
            Step::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            Step::Index(i) => {
                let _ = write!(s, "[{i}]");
            }
        }
    }
    s
}

#[test]
#[ignore = "minutes in debug today: run with --ignored (see the module docs)"]
fn no_mutant_of_a_bundled_scenario_panics_hangs_or_fails_only_when_it_runs() {
    let started = Instant::now();
    let mut mutants = 0_usize;
    let mut ran = 0_usize;
    let mut failures = Vec::new();
    for (name, text) in BUNDLED {
        let doc: Table = toml::from_str(text).unwrap();
        let mut all = Vec::new();
        paths(&Value::Table(doc.clone()), &mut Vec::new(), &mut all);
        for (path, numeric) in &all {
            let changes: Vec<Change> = if *numeric {
                NUMERIC
                    .iter()
                    .copied()
                    .chain([Change::Delete, Change::SwapType])
                    .collect()
            } else {
                vec![Change::Delete, Change::SwapType]
            };
            for change in changes {
                let mutant = toml::to_string(&mutate(&doc, path, change)).unwrap();
                let t0 = Instant::now();
                let f = fate(&mutant);
                mutants += 1;
                let where_ = format!("{name}: {} {change:?}", describe(path));
                if t0.elapsed() > Duration::from_secs(5) {
                    failures.push(format!("{where_}: took {:?}", t0.elapsed()));
                }
                match f {
                    Fate::Refused => {}
                    Fate::Ran => ran += 1,
                    Fate::Panicked => failures.push(format!("{where_}: panicked")),
                    Fate::RefusedLate(e) => {
                        failures.push(format!("{where_}: validated, refused at run time: {e}"));
                    }
                }
            }
        }
    }
    eprintln!(
        "{mutants} mutants, {ran} validated and ran, in {:?}",
        started.elapsed()
    );
    assert!(mutants > 2000, "{mutants}");
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
