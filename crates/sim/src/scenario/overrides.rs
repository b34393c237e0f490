//! Overrides of a scenario's keys by dotted path (`law.k=2`, `duration=10`, `seed=3`,
//! `agents.inertia.values[1]=1.5`), applied to the parsed TOML before the scenario is
//! built, as `formation run --set` and the grids of a sweep use them.
//!
//! A path is keys joined by `.`; an array element is `key[i]` (or a segment `i`). A
//! value is read as a TOML value (`2`, `0.5`, `true`, `"ring"`, `[1.0, 1.2, 1.5]`); text
//! that is no TOML value is taken as a string (`law.kind=consensus`).
//!
//! A key the file has keeps its type: an integer may replace a float (it becomes that
//! float), anything else of another type is refused ([`OverrideError::WrongType`]). A
//! key the file leaves out (to its default) is added, and the scenario's own parser
//! decides whether it exists: a key it does not know is refused
//! ([`OverrideError::NotFound`], with the nearest known key). The overridden scenario
//! is then validated as any other.
//!
//! ```
//! use formation_sim::scenario::{Override, Scenario, bundled};
//!
//! let text = bundled("tree13").unwrap();
//! let set = ["duration=20".parse::<Override>()?, "seed=7".parse()?];
//! let s = Scenario::from_toml_with(text, &set)?;
//! assert_eq!((s.duration, s.seed), (20.0, 7));
//!
//! let bad = Scenario::from_toml_with(text, &["duraton=1".parse::<Override>()?]).unwrap_err();
//! assert_eq!(bad.to_string(), "--set duraton: no such key in the scenario (did you mean `duration`?)");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use core::fmt;
use core::fmt::Write as _;
use core::str::FromStr;

use toml::{Table, Value};

use super::Scenario;
use crate::error::ScenarioError;

/// One override: a dotted key path and the value's text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Override {
    /// The dotted key path, e.g. `law.k` or `agents.inertia.values[1]`.
    pub path: String,
    /// The value as written (a TOML value, or a bare string).
    pub value: String,
}

impl Override {
    /// An override of `path` by the value text `value`.
    pub fn new(path: impl Into<String>, value: impl Into<String>) -> Self {
        Self {
            path: path.into(),
            value: value.into(),
        }
    }
}

impl FromStr for Override {
    type Err = OverrideError;

    /// `KEY.PATH=VALUE` (split at the first `=`; spaces around both are dropped).
    fn from_str(arg: &str) -> Result<Self, Self::Err> {
        let Some((path, value)) = arg.split_once('=') else {
            return Err(OverrideError::Syntax {
                arg: arg.to_owned(),
                reason: "expected KEY.PATH=VALUE",
            });
        };
        let (path, value) = (path.trim(), value.trim());
        parse_path(path).map_err(|reason| OverrideError::Syntax {
            arg: arg.to_owned(),
            reason,
        })?;
        Ok(Self::new(path, value))
    }
}

impl fmt::Display for Override {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}={}", self.path, self.value)
    }
}

/// Why an override cannot be applied.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum OverrideError {
    /// Not of the form `KEY.PATH=VALUE`, or a path that is no dotted key path.
    Syntax {
        /// The argument as given.
        arg: String,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// No such key in the scenario (for its agent kind).
    NotFound {
        /// The path as given.
        path: String,
        /// The known key nearest to it, as a full path, if one is near enough.
        suggestion: Option<String>,
    },
    /// The key holds a value of another type.
    WrongType {
        /// The path.
        path: String,
        /// The value given.
        value: String,
        /// The type the key holds (`a float`, `a table`, …).
        expected: &'static str,
        /// The type of the value given.
        found: &'static str,
    },
    /// An array index past the end of the array.
    Index {
        /// The path up to and with the index.
        path: String,
        /// The array's length.
        len: usize,
    },
    /// The scenario is not valid TOML, or not valid with the overrides.
    Scenario(ScenarioError),
}

impl std::error::Error for OverrideError {}

impl fmt::Display for OverrideError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Syntax { arg, reason } => write!(f, "--set `{arg}`: {reason}"),
            Self::NotFound { path, suggestion } => {
                write!(f, "--set {path}: no such key in the scenario")?;
                match suggestion {
                    Some(s) => write!(f, " (did you mean `{s}`?)"),
                    None => Ok(()),
                }
            }
            Self::WrongType {
                path,
                value,
                expected,
                found,
            } => write!(
                f,
                "--set {path}: `{value}` is {found}, the key holds {expected}"
            ),
            Self::Index { path, len } => {
                write!(f, "--set {path}: no such element (the array has {len})")
            }
            Self::Scenario(e) => write!(f, "{e}"),
        }
    }
}

impl From<ScenarioError> for OverrideError {
    fn from(e: ScenarioError) -> Self {
        Self::Scenario(e)
    }
}

impl OverrideError {
    /// The suggestion of the error ("did you mean …?"), if it has one.
    pub fn suggestion(&self) -> Option<&str> {
        match self {
            Self::NotFound { suggestion, .. } => suggestion.as_deref(),
            Self::Scenario(e) => e.suggestion(),
            _ => None,
        }
    }
}

/// One segment of a key path.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Segment {
    Key(String),
    Index(usize),
}

/// `a.b[2].c` or `a.b.2.c` as segments.
fn parse_path(path: &str) -> Result<Vec<Segment>, &'static str> {
    if path.is_empty() {
        return Err("an empty key path");
    }
    let mut out = Vec::new();
    for part in path.split('.') {
        let (key, mut rest) = part.split_once('[').unwrap_or((part, ""));
        if key.is_empty() && rest.is_empty() {
            return Err("an empty key in the path");
        }
        if !key.is_empty() {
            if key.bytes().all(|b| b.is_ascii_digit()) {
                out.push(Segment::Index(
                    key.parse().map_err(|_| "an index too large")?,
                ));
            } else if key
                .bytes()
                .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-')
            {
                out.push(Segment::Key(key.to_owned()));
            } else {
                return Err("a key of letters, digits, `_` and `-`");
            }
        }
        while !rest.is_empty() {
            let (index, after) = rest.split_once(']').ok_or("an unclosed `[`")?;
            out.push(Segment::Index(
                index.parse().map_err(|_| "an index `[i]` of digits")?,
            ));
            rest = after.strip_prefix('[').unwrap_or(after);
            if !after.is_empty() && !after.starts_with('[') {
                return Err("`.` between a `]` and the next key");
            }
        }
    }
    Ok(out)
}

/// The value of `text`: a TOML value, else the text as a string.
pub fn parse_value(text: &str) -> Value {
    toml::from_str::<Table>(&format!("v = {text}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| Value::String(text.to_owned()))
}

/// `a float`, `a table`, … for messages.
fn type_name(v: &Value) -> &'static str {
    match v {
        Value::String(_) => "a string",
        Value::Integer(_) => "an integer",
        Value::Float(_) => "a float",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a date-time",
        Value::Array(_) => "an array",
        Value::Table(_) => "a table",
    }
}

/// `value` fitted to the type of `old`, the value the key holds.
fn fitted(path: &str, raw: &str, old: &Value, value: Value) -> Result<Value, OverrideError> {
    match (old, value) {
        (Value::Float(_), Value::Integer(i)) => {
            #[allow(clippy::cast_precision_loss)] // as TOML reads an integer into a float
            Ok(Value::Float(i as f64))
        }
        // A string key takes the text as written (`name=42` is the name "42").
        (Value::String(_), _) => Ok(Value::String(raw.to_owned())),
        (old, new) if core::mem::discriminant(old) == core::mem::discriminant(&new) => Ok(new),
        (old, new) => Err(OverrideError::WrongType {
            path: path.to_owned(),
            value: raw.to_owned(),
            expected: type_name(old),
            found: type_name(&new),
        }),
    }
}

/// Sets `o` in `root`. Returns whether the key was added (the file had none there, or
/// not the table that holds it).
///
/// # Errors
/// [`OverrideError`] naming the path: a syntax error, a value of another type than the
/// key's, a segment through a value that is no table or array, an index past the end.
pub fn apply(root: &mut Table, o: &Override) -> Result<bool, OverrideError> {
    let segments = parse_path(&o.path).map_err(|reason| OverrideError::Syntax {
        arg: o.to_string(),
        reason,
    })?;
    let value = parse_value(&o.value);
    let mut node = Value::Table(core::mem::take(root));
    let result = set_in(&mut node, &segments, &mut String::new(), o, value);
    if let Value::Table(t) = node {
        *root = t;
    }
    result
}

/// Sets the value at `segments` below `node`; `walked` is the path of `node`.
fn set_in(
    node: &mut Value,
    segments: &[Segment],
    walked: &mut String,
    o: &Override,
    value: Value,
) -> Result<bool, OverrideError> {
    let Some((segment, rest)) = segments.split_first() else {
        let new = fitted(&o.path, &o.value, node, value)?;
        *node = new;
        return Ok(false);
    };
    let below = |node: &Value, walked: &str, found| OverrideError::WrongType {
        path: if walked.is_empty() {
            o.path.clone()
        } else {
            walked.to_owned()
        },
        value: o.value.clone(),
        expected: type_name(node),
        found,
    };
    match (segment, node) {
        (Segment::Key(k), Value::Table(t)) => {
            if !walked.is_empty() {
                walked.push('.');
            }
            walked.push_str(k);
            if let Some(child) = t.get_mut(k) {
                return set_in(child, rest, walked, o, value);
            }
            // Left to its default (or misspelled: the scenario's parser tells).
            let mut fresh = value;
            for s in rest.iter().rev() {
                match s {
                    Segment::Key(k) => fresh = Value::Table(Table::from_iter([(k.clone(), fresh)])),
                    Segment::Index(_) => {
                        return Err(OverrideError::NotFound {
                            path: o.path.clone(),
                            suggestion: None,
                        });
                    }
                }
            }
            t.insert(k.clone(), fresh);
            Ok(true)
        }
        (Segment::Index(i), Value::Array(a)) => {
            let _ = write!(walked, "[{i}]");
            let len = a.len();
            match a.get_mut(*i) {
                Some(child) => set_in(child, rest, walked, o, value),
                None => Err(OverrideError::Index {
                    path: walked.clone(),
                    len,
                }),
            }
        }
        (Segment::Key(_), node) => Err(below(node, walked, "a key path below it")),
        (Segment::Index(_), node) => Err(below(node, walked, "an array index")),
    }
}

/// The text of `overrides` applied to the scenario `text` (TOML again; `text` itself
/// when there are none), and the paths of the keys that were added.
///
/// # Errors
/// [`OverrideError::Scenario`] if `text` is not TOML, else as [`apply`].
pub fn apply_to_text(
    text: &str,
    overrides: &[Override],
) -> Result<(String, Vec<String>), OverrideError> {
    if overrides.is_empty() {
        return Ok((text.to_owned(), Vec::new()));
    }
    let mut table: Table = toml::from_str(text).map_err(|e| ScenarioError::from_toml(text, &e))?;
    let mut added = Vec::new();
    for o in overrides {
        if apply(&mut table, o)? {
            added.push(o.path.clone());
        }
    }
    let out = toml::to_string(&table)
        .map_err(|e| ScenarioError::invalid("(overrides)", e, "a scenario that TOML can write"))?;
    Ok((out, added))
}

/// An error of the overridden scenario that is about a key an override added: that key
/// is unknown (`NotFound`, with the parser's suggestion as a full path).
fn added_key_error(e: &ScenarioError, added: &[String]) -> Option<OverrideError> {
    let (parent, word, suggestion) = match e {
        ScenarioError::Parse {
            path,
            message,
            suggestion,
            ..
        } => {
            let word = message.strip_prefix("unknown field `")?.split('`').next()?;
            // The parser's path is the table, or (refined) the unknown entry itself.
            let parent = match path.rsplit_once('.') {
                Some((table, last)) if last == word => table.to_owned(),
                None if path == word => String::new(),
                _ => path.clone(),
            };
            (parent, word.to_owned(), suggestion.clone())
        }
        ScenarioError::Invalid(problems) => {
            let p = problems.iter().find(|p| p.value == "unknown key")?;
            let (parent, word) = p.path.rsplit_once('.').unwrap_or(("", p.path.as_str()));
            (parent.to_owned(), word.to_owned(), p.suggestion.clone())
        }
        _ => return None,
    };
    let full = |w: &str| {
        if parent.is_empty() {
            w.to_owned()
        } else {
            format!("{parent}.{w}")
        }
    };
    let unknown = full(&word);
    let path = added
        .iter()
        .find(|a| **a == unknown || a.starts_with(&format!("{unknown}.")))?;
    Some(OverrideError::NotFound {
        path: path.clone(),
        suggestion: suggestion.map(|s| full(&s)),
    })
}

impl Scenario {
    /// [`Scenario::from_toml`] of `text` with `overrides` applied first, in order.
    ///
    /// # Errors
    /// [`OverrideError`] naming the path of a bad override (an unknown key with the
    /// nearest known one, a value of the wrong type), or
    /// [`OverrideError::Scenario`] if the overridden scenario is not valid.
    pub fn from_toml_with(text: &str, overrides: &[Override]) -> Result<Self, OverrideError> {
        let (text, added) = apply_to_text(text, overrides)?;
        Self::from_toml(&text)
            .map_err(|e| added_key_error(&e, &added).unwrap_or(OverrideError::Scenario(e)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> Table {
        toml::from_str(text).unwrap()
    }

    #[test]
    fn paths_parse_with_indices_either_way() {
        assert_eq!(
            parse_path("a.b[2].c").unwrap(),
            parse_path("a.b.2.c").unwrap()
        );
        assert_eq!(
            parse_path("m[0][1]").unwrap(),
            vec![
                Segment::Key("m".into()),
                Segment::Index(0),
                Segment::Index(1)
            ]
        );
        assert!(parse_path("a..b").is_err());
        assert!(parse_path("a[x]").is_err());
        assert!(parse_path("a[1]b").is_err());
        assert!("novalue".parse::<Override>().is_err());
    }

    #[test]
    fn existing_keys_keep_their_type() {
        let mut t = table("d = 1.0\nn = 3\nname = \"x\"\n[law]\nk = 2.0\nv = [1.0, 2.0]\n");
        apply(&mut t, &"law.k=4".parse().unwrap()).unwrap();
        assert_eq!(t["law"]["k"], Value::Float(4.0));
        apply(&mut t, &"law.v[1]=5.5".parse().unwrap()).unwrap();
        assert_eq!(t["law"]["v"][1], Value::Float(5.5));
        apply(&mut t, &"name=42".parse().unwrap()).unwrap();
        assert_eq!(t["name"], Value::String("42".into()));
        let e = apply(&mut t, &"n=0.5".parse().unwrap()).unwrap_err();
        assert!(
            matches!(e, OverrideError::WrongType { ref path, .. } if path == "n"),
            "{e}"
        );
        let e = apply(&mut t, &"law=1".parse().unwrap()).unwrap_err();
        assert!(matches!(e, OverrideError::WrongType { .. }), "{e}");
        let e = apply(&mut t, &"law.v[2]=1".parse().unwrap()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "--set law.v[2]: no such element (the array has 2)"
        );
        let e = apply(&mut t, &"d.x=1".parse().unwrap()).unwrap_err();
        assert!(
            matches!(e, OverrideError::WrongType { ref path, .. } if path == "d"),
            "{e}"
        );
    }

    #[test]
    fn absent_keys_are_added_with_their_tables() {
        let mut t = table("[law]\nk = 2.0\n");
        assert!(apply(&mut t, &"faults.loss=0.1".parse().unwrap()).unwrap());
        assert_eq!(t["faults"]["loss"], Value::Float(0.1));
        assert!(!apply(&mut t, &"law.k=1".parse().unwrap()).unwrap());
        assert!(apply(&mut t, &"law.kind=consensus".parse().unwrap()).unwrap());
        assert_eq!(t["law"]["kind"], Value::String("consensus".into()));
    }
}
