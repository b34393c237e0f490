//! The JSON Schema of scenario files, derived from the types the scenario is read into.
//!
//! The common sections come from the type the scenario's own parser reads, each kind's
//! sections from the type its parser reads ([`crate::kinds::KindEntry::schema`]), so
//! the schema and the parser cannot disagree about a key, its type or its default. One
//! schema per kind is assembled (the common keys plus the kind's, nothing else), and
//! the file's schema is the `oneOf` of them, told apart by `agents.kind`.
//!
//! The schema is JSON Schema draft 7 (what TOML editors read: Taplo and Even Better
//! TOML take it from a first line `#:schema path/to/scenario.schema.json`). It checks
//! keys, types, enumerations and the ranges that hold whatever the rest of the file
//! says (a positive step, a probability in `[0, 1]`); what depends on other keys (one
//! entry per agent, a step short enough for the gains, a law that needs a line graph)
//! is left to [`Scenario::from_toml`](super::Scenario::from_toml).
//!
//! The repository ships the schema as `schema/scenario.schema.json` and a reference
//! page generated from it (see [`super::reference`]); `formation schema` prints both.

use schemars::generate::SchemaSettings;
use schemars::{JsonSchema, Schema};
use serde_json::{Map, Value, json};

use super::Common;
use crate::kinds::{KINDS, KindEntry};

/// The `$id`-less title of the schema.
pub const TITLE: &str = "formation scenario";

/// The JSON Schema of a scenario file (draft 7), as a JSON value.
pub fn scenario_schema() -> Value {
    let mut generator = SchemaSettings::draft07().into_generator();
    let common = object_of(Common::json_schema(&mut generator));
    let variants: Vec<Value> = KINDS
        .iter()
        .map(|entry| kind_schema(entry, &common, &mut generator))
        .collect();
    let kinds: Vec<&str> = KINDS.iter().map(|e| e.name).collect();
    let mut root_properties = properties(&common);
    root_properties.insert(
        "agents".to_owned(),
        json!({
            "description": "The agents: `kind` selects the agent kind, and with it the \
                            sections the file may have besides the common ones.",
            "type": "object",
            "properties": { "kind": { "description": "The agent kind.", "enum": kinds } },
            "required": ["kind"],
        }),
    );
    let mut required: Vec<Value> = required(&common);
    required.push(Value::from("agents"));
    let definitions = generator.take_definitions(true);
    let mut root = Schema::from(Map::from_iter([
        (
            "$schema".to_owned(),
            Value::from("http://json-schema.org/draft-07/schema#"),
        ),
        ("title".to_owned(), Value::from(TITLE)),
        (
            "description".to_owned(),
            Value::from(
                "A scenario of the formation simulator: the common sections (timing, \
                 graph, faults, sampling, summary) and the sections of its agent kind.",
            ),
        ),
        ("type".to_owned(), Value::from("object")),
        ("properties".to_owned(), Value::Object(root_properties)),
        ("required".to_owned(), Value::Array(required)),
        ("oneOf".to_owned(), Value::Array(variants)),
        ("definitions".to_owned(), Value::Object(definitions)),
    ]));
    for transform in generator.transforms_mut() {
        transform.transform(&mut root);
    }
    let mut value = root.to_value();
    tidy(&mut value);
    value
}

/// The schema as the repository ships it: pretty-printed JSON and a final newline.
pub fn scenario_schema_text() -> String {
    let mut text = serde_json::to_string_pretty(&scenario_schema()).unwrap_or_default();
    text.push('\n');
    text
}

/// The schema of one kind's files: the common keys and the kind's, and no others.
fn kind_schema(
    entry: &KindEntry,
    common: &Map<String, Value>,
    generator: &mut schemars::SchemaGenerator,
) -> Value {
    let sections = object_of((entry.schema)(generator));
    let mut props = properties(common);
    props.extend(properties(&sections));
    let mut req = required(common);
    req.extend(required(&sections));
    json!({
        "title": format!("agents of kind \"{}\"", entry.name),
        "type": "object",
        "properties": props,
        "required": req,
        "additionalProperties": false,
    })
}

fn object_of(schema: Schema) -> Map<String, Value> {
    match schema.to_value() {
        Value::Object(m) => m,
        _ => Map::new(),
    }
}

fn properties(schema: &Map<String, Value>) -> Map<String, Value> {
    schema
        .get("properties")
        .and_then(Value::as_object)
        .cloned()
        .unwrap_or_default()
}

fn required(schema: &Map<String, Value>) -> Vec<Value> {
    schema
        .get("required")
        .and_then(Value::as_array)
        .cloned()
        .unwrap_or_default()
}

/// The top-level keys of `entry`'s sections, as its schema has them.
pub fn section_keys(entry: &KindEntry) -> Vec<String> {
    let mut generator = SchemaSettings::draft07().into_generator();
    properties(&object_of((entry.schema)(&mut generator)))
        .keys()
        .cloned()
        .collect()
}

/// The top-level keys of the common sections, as their schema has them.
pub fn common_keys() -> Vec<String> {
    let mut generator = SchemaSettings::draft07().into_generator();
    properties(&object_of(Common::json_schema(&mut generator)))
        .keys()
        .cloned()
        .collect()
}

/// Makes the derived schema read as a TOML file is written: no `null` (TOML has none:
/// an optional key is one left out), and descriptions in plain Markdown rather than
/// rustdoc (no escaped brackets, no intra-doc link targets).
fn tidy(value: &mut Value) {
    match value {
        Value::Object(map) => {
            if map.get("default") == Some(&Value::Null) {
                map.remove("default");
            }
            // `double`, `uint32`, …: Rust's types, not formats a TOML editor checks
            // (integer ranges are in `minimum`).
            if map.get("format").is_some_and(Value::is_string) {
                map.remove("format");
            }
            if let Some(Value::Array(types)) = map.get_mut("type") {
                types.retain(|t| t != "null");
                if types.len() == 1 {
                    let only = types.remove(0);
                    map.insert("type".to_owned(), only);
                }
            }
            for key in ["anyOf", "oneOf"] {
                if let Some(Value::Array(options)) = map.get_mut(key) {
                    options.retain(|o| o != &json!({ "type": "null" }));
                    if options.len() == 1 {
                        let only = options.remove(0);
                        map.remove(key);
                        if let Value::Object(o) = only {
                            for (k, v) in o {
                                map.entry(k).or_insert(v);
                            }
                        }
                    }
                }
            }
            if let Some(Value::String(d)) = map.get_mut("description") {
                *d = plain_markdown(d);
            }
            for v in map.values_mut() {
                tidy(v);
            }
        }
        Value::Array(items) => items.iter_mut().for_each(tidy),
        _ => {}
    }
}

/// Rustdoc to plain Markdown: `\[`/`\]` unescaped, ``[`X`](path)`` and ``[`X`]`` links
/// reduced to `` `X` ``, line breaks of a paragraph joined.
fn plain_markdown(doc: &str) -> String {
    let mut text = doc.replace("\\[", "[").replace("\\]", "]");
    // [`X`](target) → `X`
    while let Some(start) = text.find("[`") {
        let Some(close) = text[start..].find("`]").map(|i| start + i) else {
            break;
        };
        let inner = text[(start + 1)..=close].to_owned();
        let mut end = close + 2;
        if text[end..].starts_with('(')
            && let Some(paren) = text[end..].find(')')
        {
            end += paren + 1;
        }
        text.replace_range(start..end, &inner);
    }
    text.split("\n\n")
        .map(|p| p.split_whitespace().collect::<Vec<_>>().join(" "))
        .collect::<Vec<_>>()
        .join("\n\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rustdoc_links_and_escapes_become_plain_markdown() {
        assert_eq!(
            plain_markdown("Step \\[s\\], see [`Foo::bar`](crate::Foo::bar) and [`Baz`]."),
            "Step [s], see `Foo::bar` and `Baz`."
        );
    }

    #[test]
    fn every_kind_has_one_variant_named_by_its_kind() {
        let schema = scenario_schema();
        let variants = schema["oneOf"].as_array().unwrap();
        assert_eq!(variants.len(), KINDS.len());
        for (v, e) in variants.iter().zip(KINDS) {
            assert_eq!(v["title"], format!("agents of kind \"{}\"", e.name));
        }
    }

    #[test]
    fn the_key_lists_of_the_parser_are_the_schemas_properties() {
        let mut common = common_keys();
        common.sort();
        let mut listed: Vec<String> = super::super::COMMON_KEYS
            .iter()
            .map(|k| (*k).to_owned())
            .collect();
        listed.sort();
        assert_eq!(common, listed);
        for entry in KINDS {
            let mut keys = section_keys(entry);
            keys.sort();
            let mut listed: Vec<String> = entry.keys.iter().map(|k| (*k).to_owned()).collect();
            listed.sort();
            assert_eq!(keys, listed, "{}", entry.name);
        }
    }
}
