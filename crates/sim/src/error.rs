//! Errors of the simulator: scenario problems (each naming its key path, value and what
//! was expected, on one line) and run-time failures.

use core::fmt;

use toml::de::{DeTable, DeValue};

use crate::transport::TransportError;

/// One problem in a scenario: where, what was there, what was expected.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    /// Dotted key path, e.g. `agents.inertia.values[2]`.
    pub path: String,
    /// The value found.
    pub value: String,
    /// What was expected there.
    pub expected: String,
    /// The known key or name nearest to a misspelled one, if one is near enough.
    pub suggestion: Option<String>,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: {}, expected {}",
            self.path, self.value, self.expected
        )?;
        did_you_mean(f, self.suggestion.as_deref())
    }
}

/// ` (did you mean `x`?)`, or nothing.
fn did_you_mean(f: &mut fmt::Formatter<'_>, suggestion: Option<&str>) -> fmt::Result {
    match suggestion {
        Some(s) => write!(f, " (did you mean `{s}`?)"),
        None => Ok(()),
    }
}

/// A scenario that cannot be used.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ScenarioError {
    /// Not valid TOML, or a value of the wrong type or an unknown key (from the parser).
    Parse {
        /// Dotted key path of the offending entry (empty at the top level).
        path: String,
        /// 1-based line.
        line: usize,
        /// The parser's message (it names the value and the expected type or keys).
        message: String,
        /// For an unknown key or name, the known one nearest to it (if near enough).
        suggestion: Option<String>,
    },
    /// Parsed, but values break the rules: every problem found.
    Invalid(Vec<Problem>),
    /// The core crate rejected a gain (its `try_new`), or a needed gain is missing.
    Rejected {
        /// Dotted key path, e.g. `law.mu`.
        path: String,
        /// The core's reason (it names the gain and its value).
        reason: String,
    },
    /// A law or agent kind this build cannot run.
    Unsupported {
        /// Dotted key path, e.g. `law.kind`.
        path: String,
        /// The kind named.
        value: String,
        /// Why.
        reason: String,
        /// The known kind nearest to the one named (if near enough).
        suggestion: Option<String>,
    },
}

impl std::error::Error for ScenarioError {}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Parse {
                path,
                line,
                message,
                suggestion,
            } => {
                let at = if path.is_empty() {
                    String::from("(top level)")
                } else {
                    path.clone()
                };
                write!(f, "{at}: {message} (line {line})")?;
                did_you_mean(f, suggestion.as_deref())
            }
            Self::Invalid(problems) => {
                for (k, p) in problems.iter().enumerate() {
                    if k > 0 {
                        f.write_str("; ")?;
                    }
                    write!(f, "{p}")?;
                }
                Ok(())
            }
            Self::Rejected { path, reason } => write!(f, "{path}: {reason}"),
            Self::Unsupported {
                path,
                value,
                reason,
                suggestion,
            } => {
                write!(f, "{path}: \"{value}\", {reason}")?;
                did_you_mean(f, suggestion.as_deref())
            }
        }
    }
}

impl ScenarioError {
    /// One problem as an error.
    pub fn invalid(path: &str, value: impl fmt::Display, expected: impl Into<String>) -> Self {
        Self::Invalid(vec![Problem {
            path: path.to_owned(),
            value: value.to_string(),
            expected: expected.into(),
            suggestion: None,
        }])
    }

    /// The first suggestion of the error ("did you mean …?"), if it has one.
    pub fn suggestion(&self) -> Option<&str> {
        match self {
            Self::Parse { suggestion, .. } | Self::Unsupported { suggestion, .. } => {
                suggestion.as_deref()
            }
            Self::Invalid(problems) => problems.iter().find_map(|p| p.suggestion.as_deref()),
            Self::Rejected { .. } => None,
        }
    }

    /// Converts a `toml` error, locating the key path of its span in `text`.
    pub fn from_toml(text: &str, e: &toml::de::Error) -> Self {
        let offset = e.span().map_or(0, |s| s.start);
        let line = text
            .get(..offset)
            .map_or(1, |p| p.matches('\n').count() + 1);
        let message = e.message().trim().replace('\n', " ");
        let (path, line) = match DeTable::parse(text) {
            Ok(t) => {
                let path = path_at(t.get_ref(), offset);
                // Tagged enums buffer their table, so the parser's span covers the whole
                // table: find the entry the message names inside it.
                match refine(t.get_ref(), &path, &message, text) {
                    Some((p, at)) => (
                        p,
                        text.get(..at).map_or(line, |x| x.matches('\n').count() + 1),
                    ),
                    None => (path, line),
                }
            }
            Err(_) => (String::new(), line),
        };
        let suggestion = crate::scenario::suggest::from_message(&message);
        Self::Parse {
            path,
            line,
            message,
            suggestion,
        }
    }
}

/// The dotted path of the deepest key or value whose span holds `offset`.
fn path_at(table: &DeTable<'_>, offset: usize) -> String {
    let mut path = String::new();
    walk_table(table, offset, &mut path);
    path
}

fn walk_table(table: &DeTable<'_>, offset: usize, path: &mut String) -> bool {
    for (key, value) in table {
        let on_key = key.span().contains(&offset);
        let in_value = value.span().contains(&offset)
            || (value.span().start == offset && value.span().is_empty());
        if on_key || in_value {
            if !path.is_empty() {
                path.push('.');
            }
            path.push_str(key.get_ref());
            if in_value {
                walk_value(value.get_ref(), offset, path);
            }
            return true;
        }
    }
    // Sub-tables whose header span does not cover the offset (e.g. `[law]` entries).
    for (key, value) in table {
        if let DeValue::Table(t) = value.get_ref() {
            let mut sub = path.clone();
            if !sub.is_empty() {
                sub.push('.');
            }
            sub.push_str(key.get_ref());
            if walk_table(t, offset, &mut sub) {
                *path = sub;
                return true;
            }
        }
    }
    false
}

/// Inside the table at `path`, the first entry (document order) that `message` is
/// about: the key of an ``unknown field `k` ``, or the value of an `invalid type/value`.
fn refine(root: &DeTable<'_>, path: &str, message: &str, text: &str) -> Option<(String, usize)> {
    let mut table = root;
    if !path.is_empty() {
        for part in path.split('.') {
            match table.get(part).map(toml::Spanned::get_ref) {
                Some(DeValue::Table(t)) => table = t,
                _ => return None,
            }
        }
    }
    let (key, token) = if let Some(rest) = message.strip_prefix("unknown field `") {
        (rest.split('`').next().map(str::to_owned), None)
    } else {
        let rest = message
            .strip_prefix("invalid type: ")
            .or_else(|| message.strip_prefix("invalid value: "))?;
        let value = rest.split(", expected").next()?;
        let token = if let Some(s) = value.strip_prefix("string ") {
            s.trim_matches('"').to_owned()
        } else {
            value
                .split_once(' ')
                .map(|(_, v)| v.trim_matches('`').to_owned())?
        };
        (None, Some(token))
    };
    let mut found = None;
    let mut entries: Vec<(String, usize, usize, Option<&DeValue<'_>>)> = Vec::new();
    collect(table, path, &mut entries);
    for (p, key_at, value_span_start, value) in entries {
        let hit = match (&key, &token, value) {
            (Some(k), _, _) => p.rsplit('.').next() == Some(k.as_str()),
            (_, Some(t), Some(DeValue::String(s))) => s.as_ref() == t.as_str(),
            (_, Some(t), Some(DeValue::Integer(_) | DeValue::Float(_) | DeValue::Boolean(_))) => {
                let src = text.get(value_span_start..).unwrap_or("");
                let end = src
                    .find([',', ' ', ']', '}', '\n', '\r', '#'])
                    .unwrap_or(src.len());
                let raw = src.get(..end).unwrap_or("");
                raw == t
                    || raw.replace('_', "").parse::<f64>().ok() == t.parse::<f64>().ok()
                        && t.parse::<f64>().is_ok()
            }
            _ => false,
        };
        if hit {
            found = Some((
                p,
                if key.is_some() {
                    key_at
                } else {
                    value_span_start
                },
            ));
            break;
        }
    }
    found
}

/// Every entry below `table` as `(path, key offset, value offset, leaf value)`.
fn collect<'a>(
    table: &'a DeTable<'_>,
    path: &str,
    out: &mut Vec<(String, usize, usize, Option<&'a DeValue<'a>>)>,
) {
    let mut items: Vec<_> = table.iter().collect();
    items.sort_by_key(|(k, _)| k.span().start);
    for (k, v) in items {
        let p = if path.is_empty() {
            k.get_ref().to_string()
        } else {
            format!("{path}.{}", k.get_ref())
        };
        collect_value(v, &p, k.span().start, out);
    }
}

fn collect_value<'a>(
    v: &'a toml::Spanned<DeValue<'_>>,
    p: &str,
    key_at: usize,
    out: &mut Vec<(String, usize, usize, Option<&'a DeValue<'a>>)>,
) {
    match v.get_ref() {
        DeValue::Table(t) => {
            out.push((p.to_owned(), key_at, v.span().start, None));
            collect(t, p, out);
        }
        DeValue::Array(a) => {
            out.push((p.to_owned(), key_at, v.span().start, None));
            for (i, item) in a.iter().enumerate() {
                collect_value(item, &format!("{p}[{i}]"), item.span().start, out);
            }
        }
        leaf => out.push((p.to_owned(), key_at, v.span().start, Some(leaf))),
    }
}

fn walk_value(value: &DeValue<'_>, offset: usize, path: &mut String) {
    match value {
        DeValue::Table(t) => {
            walk_table(t, offset, path);
        }
        DeValue::Array(a) => {
            for (k, item) in a.iter().enumerate() {
                if item.span().contains(&offset) {
                    path.push('[');
                    path.push_str(&k.to_string());
                    path.push(']');
                    walk_value(item.get_ref(), offset, path);
                    return;
                }
            }
        }
        _ => {}
    }
}

/// A run that could not be set up or carried out.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// The scenario is unusable.
    #[error("{0}")]
    Scenario(#[from] ScenarioError),
    /// An agent's configuration is inconsistent.
    #[error("{0}")]
    Config(String),
    /// The transport failed.
    #[error(transparent)]
    Transport(#[from] TransportError),
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// An agent's state stopped being finite: the run diverged (step too large for the
    /// gains, or an unstable law); reported instead of a summary full of NaN.
    #[error(
        "agent {agent}: the state is no longer finite at t = {} s (the run diverged; try a smaller step)",
        crate::number::rounded(*.time, 6)
    )]
    Diverged {
        /// The agent.
        agent: u32,
        /// Simulation time of the non-finite state \[s\].
        time: f64,
    },
    /// An agent thread panicked.
    #[error("agent thread {0} panicked")]
    AgentThread(u32),
    /// Every agent of the run failed (none started, or none ran to its end): there is
    /// no run to report.
    #[error("{} failed: {reason}", every_agent(*.agents))]
    AgentsFailed {
        /// Number of agents.
        agents: u32,
        /// How the first of them failed (its exit status and its last line of error
        /// output).
        reason: String,
    },
    /// A feature this build does not have.
    #[error("{0}")]
    Unavailable(String),
    /// The recording failed.
    #[error(transparent)]
    Record(#[from] crate::record::RecordError),
}

/// `the only agent` or `all 3 agents`.
fn every_agent(n: u32) -> String {
    if n == 1 {
        "the only agent".to_owned()
    } else {
        format!("all {n} agents")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failures_are_worded_for_their_number() {
        let one = SimError::AgentsFailed {
            agents: 1,
            reason: "exit 1".to_owned(),
        };
        assert_eq!(one.to_string(), "the only agent failed: exit 1");
        let time = SimError::Diverged {
            agent: 0,
            time: 1.630_000_000_000_000_1,
        };
        assert!(time.to_string().contains("t = 1.63 s"), "{time}");
    }

    #[test]
    fn path_of_nested_value() {
        let text = "a = 1\n[b]\nc = { d = [1, 2, \"x\"] }\n";
        let t = DeTable::parse(text).unwrap();
        let off = text.find("\"x\"").unwrap();
        assert_eq!(path_at(t.get_ref(), off), "b.c.d[2]");
    }
}
