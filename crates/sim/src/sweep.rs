//! Sweeps: one scenario over a grid of key values and a run of seeds, in parallel, with
//! the same result bit for bit whatever the number of workers.
//!
//! A grid axis is a key path and its values (`law.k=0.5,1,2,4`, read as
//! [`Override`]s); the grid is the cartesian product of the axes, the first axis
//! varying slowest. Every grid point runs with `seeds` seeds: its scenario's own seed,
//! then the next ones. Runs are numbered grid point by grid point, seed by seed, and
//! the results are in that order, however the workers shared them out: each run is a
//! pure function of its scenario and seed, and nothing of a run depends on another.
//!
//! ```
//! use formation_sim::scenario::bundled;
//! use formation_sim::sweep::{Axis, Sweep};
//!
//! let axes = vec!["law.mu=2,5".parse::<Axis>()?];
//! // 8.5 s: the tree's summary checkpoint is at 8 s.
//! let set = ["duration=8.5".parse()?];
//! let sweep = Sweep::new(bundled("tree13").unwrap(), &set, &axes, 2)?;
//! let runs = sweep.run(2)?;
//! assert_eq!(runs.len(), 4);
//! let table = sweep.table(&runs);
//! assert_eq!(&table.names[..3], ["grid", "seed", "law.mu"]);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use core::str::FromStr;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::scenario::{Override, OverrideError, parse_value};
use crate::session::{Exchange, Session};
use crate::table::{Column, Table};
use crate::{Runner, Scenario, SimError, Summary};

/// One axis of a grid: a key path and the values it takes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Axis {
    /// The dotted key path.
    pub path: String,
    /// The values, as written.
    pub values: Vec<String>,
}

impl FromStr for Axis {
    type Err = SweepError;

    /// `KEY.PATH=V1,V2,…` (commas inside `[…]` or quotes belong to the value).
    fn from_str(arg: &str) -> Result<Self, Self::Err> {
        let bad = |reason| SweepError::Axis {
            arg: arg.to_owned(),
            reason,
        };
        let o: Override = arg.parse().map_err(|_| bad("expected KEY.PATH=V1,V2,…"))?;
        let values = split_values(&o.value);
        if values.iter().any(String::is_empty) {
            return Err(bad("an empty value"));
        }
        Ok(Self {
            path: o.path,
            values,
        })
    }
}

/// `a,[1,2],"x,y"` → `a`, `[1,2]`, `"x,y"`.
fn split_values(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let (mut depth, mut quote, mut current) = (0i32, None::<char>, String::new());
    for c in text.chars() {
        match (c, quote) {
            (q @ ('"' | '\''), None) => quote = Some(q),
            (q, Some(open)) if q == open => quote = None,
            ('[' | '{', None) => depth += 1,
            (']' | '}', None) => depth -= 1,
            (',', None) if depth == 0 => {
                out.push(current.trim().to_owned());
                current.clear();
                continue;
            }
            _ => {}
        }
        current.push(c);
    }
    out.push(current.trim().to_owned());
    out
}

/// Why a sweep cannot be set up or run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SweepError {
    /// A grid axis that is not `KEY.PATH=V1,V2,…`.
    #[error("--grid `{arg}`: {reason}")]
    Axis {
        /// The argument.
        arg: String,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// No seeds: a sweep of no runs.
    #[error("--seeds 0: a sweep needs at least one seed")]
    NoSeeds,
    /// The scenario with an override, or at a grid point, is not valid.
    #[error("{}{error}", at_point(point))]
    Scenario {
        /// The grid point (`law.k=2, seed=1`), empty for the overrides of every run.
        point: String,
        /// Why.
        error: OverrideError,
    },
    /// The scenario of a grid point cannot be built into a runner (a rejected gain).
    #[error("{}{error}", at_point(point))]
    Rejected {
        /// The grid point.
        point: String,
        /// Why.
        error: Box<SimError>,
    },
    /// A run failed.
    #[error("run {index} (grid point {point}, seed {seed}): {error}")]
    Run {
        /// Its number.
        index: usize,
        /// Its grid point.
        point: String,
        /// Its seed.
        seed: u64,
        /// Why.
        error: Box<SimError>,
    },
}

fn at_point(point: &str) -> String {
    if point.is_empty() {
        String::new()
    } else {
        format!("grid point {point}: ")
    }
}

impl SweepError {
    /// Whether the error is the input's (exit code 2 for a command line): a bad axis,
    /// override or scenario, as opposed to a run that failed.
    pub fn is_input(&self) -> bool {
        match self {
            Self::Axis { .. } | Self::NoSeeds | Self::Scenario { .. } => true,
            Self::Rejected { error, .. } => {
                matches!(**error, SimError::Scenario(_) | SimError::Config(_))
            }
            Self::Run { .. } => false,
        }
    }
}

/// One run of a sweep and its summary.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepRun {
    /// The run's number (grid point by grid point, seed by seed).
    pub index: usize,
    /// The grid point's number (first axis slowest).
    pub grid: usize,
    /// The values of the axes there, as written.
    pub values: Vec<String>,
    /// The seed.
    pub seed: u64,
    /// What the run showed.
    pub summary: Summary,
}

/// A sweep set up: every grid point's scenario, checked.
#[derive(Debug)]
pub struct Sweep {
    paths: Vec<String>,
    points: Vec<(Vec<String>, Scenario)>,
    seeds: u64,
}

/// The grid points of `axes` (first axis slowest); one empty point without axes.
pub fn grid_points(axes: &[Axis]) -> Vec<Vec<String>> {
    let mut points = vec![Vec::new()];
    for axis in axes {
        points = points
            .into_iter()
            .flat_map(|p| {
                axis.values.iter().map(move |v| {
                    let mut q = p.clone();
                    q.push(v.clone());
                    q
                })
            })
            .collect();
    }
    points
}

impl Sweep {
    /// The sweep of the scenario `text` with `set` applied to every run, over the grid
    /// of `axes` (applied after `set`), each point with `seeds` seeds.
    ///
    /// # Errors
    /// [`SweepError::Scenario`] or [`SweepError::Rejected`] naming the grid point whose
    /// scenario is not valid, [`SweepError::NoSeeds`].
    pub fn new(
        text: &str,
        set: &[Override],
        axes: &[Axis],
        seeds: u64,
    ) -> Result<Self, SweepError> {
        if seeds == 0 {
            return Err(SweepError::NoSeeds);
        }
        // The overrides of every run first, so that their errors are not a point's.
        Scenario::from_toml_with(text, set).map_err(|error| SweepError::Scenario {
            point: String::new(),
            error,
        })?;
        let mut points = Vec::new();
        for values in grid_points(axes) {
            let mut all = set.to_vec();
            all.extend(
                axes.iter()
                    .zip(&values)
                    .map(|(a, v)| Override::new(a.path.clone(), v.clone())),
            );
            let point = describe(axes, &values);
            let scenario =
                Scenario::from_toml_with(text, &all).map_err(|error| SweepError::Scenario {
                    point: point.clone(),
                    error,
                })?;
            Runner::new(scenario.clone()).map_err(|error| SweepError::Rejected {
                point,
                error: Box::new(error),
            })?;
            points.push((values, scenario));
        }
        Ok(Self {
            paths: axes.iter().map(|a| a.path.clone()).collect(),
            points,
            seeds,
        })
    }

    /// Number of runs: grid points × seeds.
    pub fn len(&self) -> usize {
        self.points
            .len()
            .saturating_mul(usize::try_from(self.seeds).unwrap_or(usize::MAX))
    }

    /// Whether the sweep has no runs (never: there is at least one point and seed).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The scenario and seed of run `index`.
    fn run_of(&self, index: usize) -> Option<(usize, &Vec<String>, Scenario)> {
        let seeds = usize::try_from(self.seeds).ok()?;
        let grid = index / seeds;
        let (values, scenario) = self.points.get(grid)?;
        let mut s = scenario.clone();
        s.seed = scenario
            .seed
            .wrapping_add(u64::try_from(index % seeds).ok()?);
        Some((grid, values, s))
    }

    /// Runs the sweep on `workers` threads (at least 1, at most one per run), each run
    /// in-process on one thread. The runs come back in their order, the same bit for
    /// bit for any `workers`.
    ///
    /// # Errors
    /// [`SweepError::Run`] for the first run (by number) that failed.
    pub fn run(&self, workers: usize) -> Result<Vec<SweepRun>, SweepError> {
        let total = self.len();
        let workers = workers.clamp(1, total.max(1));
        let next = AtomicUsize::new(0);
        let done: Mutex<Vec<Result<SweepRun, SweepError>>> = Mutex::new(Vec::new());
        std::thread::scope(|scope| {
            for _ in 0..workers {
                scope.spawn(|| {
                    loop {
                        let index = next.fetch_add(1, Ordering::Relaxed);
                        if index >= total {
                            return;
                        }
                        let outcome = self.one(index);
                        let failed = outcome.is_err();
                        if let Ok(mut d) = done.lock() {
                            d.push(outcome);
                        }
                        if failed {
                            // Later runs are not needed: stop handing them out.
                            next.store(total, Ordering::Relaxed);
                            return;
                        }
                    }
                });
            }
        });
        let mut done = done
            .into_inner()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        done.sort_by_key(|r| match r {
            Ok(run) => run.index,
            Err(SweepError::Run { index, .. }) => *index,
            Err(_) => usize::MAX,
        });
        let runs: Vec<SweepRun> = done.into_iter().collect::<Result<_, _>>()?;
        if runs.len() != total {
            return Err(SweepError::Run {
                index: runs.len(),
                point: String::new(),
                seed: 0,
                error: Box::new(SimError::AgentThread(0)),
            });
        }
        Ok(runs)
    }

    /// Run `index`.
    fn one(&self, index: usize) -> Result<SweepRun, SweepError> {
        let Some((grid, values, scenario)) = self.run_of(index) else {
            return Err(SweepError::Run {
                index,
                point: String::new(),
                seed: 0,
                error: Box::new(SimError::AgentThread(0)),
            });
        };
        let seed = scenario.seed;
        let fail = |error| SweepError::Run {
            index,
            point: describe_paths(&self.paths, values),
            seed,
            error: Box::new(error),
        };
        let summary = Session::new(scenario)
            .and_then(|s| s.run(&Exchange::Inproc { threads: 1 }))
            .map_err(fail)?
            .summary;
        Ok(SweepRun {
            index,
            grid,
            values: values.clone(),
            seed,
            summary,
        })
    }

    /// The key paths of the axes.
    pub fn paths(&self) -> &[String] {
        &self.paths
    }

    /// The runs as a table, one row per run: `grid`, `seed`, one column per axis (floats
    /// if every value of the axis is a number, else strings), the counts `steps`,
    /// `samples`, `missed_messages`, the times `rate_time`, `disagreement_time` and
    /// `ended_time` (empty where they never happened), and for every metric `M`
    /// `M_initial`, `M_final`, `M_min`, `M_max`, `M_tail_max`.
    pub fn table(&self, runs: &[SweepRun]) -> Table {
        table(&self.paths, runs)
    }
}

/// `law.k=2, law.mu=1`, or `(none)` without axes.
fn describe(axes: &[Axis], values: &[String]) -> String {
    let paths: Vec<String> = axes.iter().map(|a| a.path.clone()).collect();
    describe_paths(&paths, values)
}

fn describe_paths(paths: &[String], values: &[String]) -> String {
    if paths.is_empty() {
        return "(none)".to_owned();
    }
    paths
        .iter()
        .zip(values)
        .map(|(p, v)| format!("{p}={v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// One number of a metric's summary.
type Field = fn(&crate::summary::MetricSummary) -> f64;

/// The table of [`Sweep::table`] for axes `paths`.
pub fn table(paths: &[String], runs: &[SweepRun]) -> Table {
    let mut t = Table::default();
    let u = |f: &dyn Fn(&SweepRun) -> u64| Column::U64(runs.iter().map(f).collect());
    t.push("grid", u(&|r| u64::try_from(r.grid).unwrap_or(u64::MAX)));
    t.push("seed", u(&|r| r.seed));
    for (k, path) in paths.iter().enumerate() {
        let texts: Vec<String> = runs
            .iter()
            .map(|r| r.values.get(k).cloned().unwrap_or_default())
            .collect();
        let numbers: Option<Vec<f64>> = texts
            .iter()
            .map(|v| match parse_value(v) {
                toml::Value::Float(x) => Some(x),
                #[allow(clippy::cast_precision_loss)]
                toml::Value::Integer(i) => Some(i as f64),
                _ => None,
            })
            .collect();
        match numbers {
            Some(x) => t.push(path.clone(), Column::F64(x)),
            None => t.push(path.clone(), Column::Str(texts)),
        }
    }
    t.push("steps", u(&|r| r.summary.counts.steps));
    t.push("samples", u(&|r| r.summary.counts.samples));
    t.push("missed_messages", u(&|r| r.summary.counts.missed_messages));
    let o = |f: &dyn Fn(&SweepRun) -> Option<f64>| Column::OptF64(runs.iter().map(f).collect());
    t.push("rate_time", o(&|r| r.summary.convergence.rate_time));
    t.push(
        "disagreement_time",
        o(&|r| r.summary.convergence.disagreement_time),
    );
    t.push(
        "ended_time",
        o(&|r| r.summary.ended.as_ref().map(|e| e.time)),
    );
    let mut names: Vec<&String> = runs.iter().flat_map(|r| r.summary.metrics.keys()).collect();
    names.sort_unstable();
    names.dedup();
    let fields: [(&str, Field); 5] = [
        ("initial", |m| m.initial),
        ("final", |m| m.last),
        ("min", |m| m.min),
        ("max", |m| m.max),
        ("tail_max", |m| m.tail_max),
    ];
    for name in names {
        for (suffix, field) in fields {
            t.push(
                format!("{name}_{suffix}"),
                Column::F64(
                    runs.iter()
                        .map(|r| r.summary.metric(name).map_or(f64::NAN, field))
                        .collect(),
                ),
            );
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_split_at_commas_outside_arrays_and_quotes() {
        let a: Axis = "agents.inertia.values=[1,2,3],[2,2,2]".parse().unwrap();
        assert_eq!(a.values, ["[1,2,3]", "[2,2,2]"]);
        let a: Axis = "name=\"a,b\",c".parse().unwrap();
        assert_eq!(a.values, ["\"a,b\"", "c"]);
        assert!("law.k".parse::<Axis>().is_err());
        assert!("law.k=1,,2".parse::<Axis>().is_err());
    }

    #[test]
    fn the_grid_is_the_product_first_axis_slowest() {
        let axes = vec![
            "a=1,2".parse::<Axis>().unwrap(),
            "b=x,y,z".parse::<Axis>().unwrap(),
        ];
        let p = grid_points(&axes);
        assert_eq!(p.len(), 6);
        assert_eq!(p[0], ["1", "x"]);
        assert_eq!(p[2], ["1", "z"]);
        assert_eq!(p[3], ["2", "x"]);
        assert_eq!(grid_points(&[]), vec![Vec::<String>::new()]);
    }
}
