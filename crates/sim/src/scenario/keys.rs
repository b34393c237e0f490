//! Unknown keys, in every section, before anything is read: each with its key path,
//! the keys that section has and the nearest of them ("did you mean …?").
//!
//! The keys a table may have are the properties of its JSON Schema ([`super::schema`],
//! derived from the very types the parsers read), united over the alternatives of a
//! tagged table (`kind = …`), so a key that no alternative has is caught here with a
//! suggestion, even where the parser would only say that `kind` is missing (`kindd`). A
//! key that another alternative has is left to the parser, whose message names the
//! alternative's keys.

use std::collections::BTreeSet;
use std::sync::OnceLock;

use serde_json::Value;

use super::Problems;
use crate::kinds::KINDS;

/// The scenario schema, made once.
fn schema() -> &'static Value {
    static SCHEMA: OnceLock<Value> = OnceLock::new();
    SCHEMA.get_or_init(super::schema::scenario_schema)
}

/// Adds every key of `table` that its section does not have to `v`; `kind` is the
/// agent kind the file names (`None`: unknown, every kind's keys are allowed).
pub(super) fn unknown_keys(table: &toml::Table, kind: Option<&str>, v: &mut Problems) {
    let root = schema();
    let nodes: Vec<&Value> = match kind.and_then(|k| KINDS.iter().position(|e| e.name == k)) {
        Some(i) => root
            .get("oneOf")
            .and_then(|o| o.get(i))
            .into_iter()
            .collect(),
        None => vec![root],
    };
    let suffix = kind.map(|k| format!(" for agents of kind \"{k}\""));
    walk(table, &nodes, "", suffix.as_deref(), v);
}

fn walk(table: &toml::Table, nodes: &[&Value], path: &str, suffix: Option<&str>, v: &mut Problems) {
    let Some(known) = known_keys(nodes) else {
        return;
    };
    // A `kind` that names none of the table's alternatives (another kind's law, say) is
    // the parser's to report, by its name: the keys of such a table are not judged.
    if let Some(toml::Value::String(kind)) = table.get("kind") {
        let names = kind_names(nodes);
        if !names.is_empty() && !names.contains(kind.as_str()) {
            return;
        }
    }
    for (key, value) in table {
        let at = if path.is_empty() {
            key.clone()
        } else {
            format!("{path}.{key}")
        };
        if !known.contains(key.as_str()) {
            let list: Vec<&str> = known.iter().copied().collect();
            v.unknown(
                &at,
                "unknown key",
                format!(
                    "one of {}{}",
                    list.join(", "),
                    if path.is_empty() {
                        suffix.unwrap_or("")
                    } else {
                        ""
                    }
                ),
                key,
                list.iter().copied(),
            );
            continue;
        }
        let children = property(nodes, key);
        descend(value, &children, &at, v);
    }
}

fn descend(value: &toml::Value, nodes: &[&Value], path: &str, v: &mut Problems) {
    match value {
        toml::Value::Table(t) => walk(t, nodes, path, None, v),
        toml::Value::Array(items) => {
            let inner: Vec<&Value> = nodes
                .iter()
                .copied()
                .flat_map(alternatives)
                .filter_map(|n| n.get("items"))
                .flat_map(alternatives)
                .collect();
            for (k, item) in items.iter().enumerate() {
                descend(item, &inner, &format!("{path}[{k}]"), v);
            }
        }
        _ => {}
    }
}

/// `node` and every alternative below it (references resolved, `oneOf`, `anyOf` and
/// `allOf` opened).
fn alternatives(node: &Value) -> Vec<&Value> {
    let mut out = Vec::new();
    let mut stack = vec![node];
    let mut depth = 0;
    while let Some(n) = stack.pop() {
        depth += 1;
        if depth > 256 {
            break;
        }
        if let Some(target) = n.get("$ref").and_then(Value::as_str).and_then(resolve) {
            stack.push(target);
        }
        for key in ["oneOf", "anyOf", "allOf"] {
            if let Some(Value::Array(options)) = n.get(key) {
                stack.extend(options.iter());
            }
        }
        out.push(n);
    }
    out
}

/// The definition `#/definitions/Name` of the schema.
fn resolve(reference: &str) -> Option<&'static Value> {
    let name = reference.strip_prefix("#/definitions/")?;
    schema().get("definitions")?.get(name)
}

/// The keys the tables described by `nodes` may have, `None` if any key may be there
/// (a map, or nothing known about the table).
fn known_keys<'a>(nodes: &[&'a Value]) -> Option<BTreeSet<&'a str>> {
    let mut keys = BTreeSet::new();
    let mut closed = false;
    for n in nodes.iter().copied().flat_map(alternatives) {
        if let Some(Value::Object(props)) = n.get("properties") {
            keys.extend(props.keys().map(String::as_str));
            closed = true;
        }
        if n.get("additionalProperties").is_some_and(Value::is_object) {
            return None;
        }
    }
    closed.then_some(keys)
}

/// The schemas of the property `key` over `nodes` and their alternatives.
fn property<'a>(nodes: &[&'a Value], key: &str) -> Vec<&'a Value> {
    nodes
        .iter()
        .copied()
        .flat_map(alternatives)
        .filter_map(|n| n.get("properties")?.get(key))
        .collect()
}

/// The values `kind` may take in the tables described by `nodes` (`const` or `enum`
/// of the property), empty if none is given.
fn kind_names<'a>(nodes: &[&'a Value]) -> BTreeSet<&'a str> {
    property(nodes, "kind")
        .into_iter()
        .flat_map(alternatives)
        .flat_map(|n| {
            let one = n.get("const").and_then(Value::as_str);
            let many = n
                .get("enum")
                .and_then(Value::as_array)
                .into_iter()
                .flatten()
                .filter_map(Value::as_str);
            one.into_iter().chain(many)
        })
        .collect()
}
