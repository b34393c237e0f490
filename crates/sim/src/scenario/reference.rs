//! The scenario reference page, generated from the scenario schema ([`super::schema`]):
//! every key of every section, with its type, default, unit, the equations it feeds and
//! its description, one table for the common sections and one per agent kind.
//!
//! The repository ships the page as `docs/scenario-reference.md`; a test holds it equal
//! to [`reference_markdown`], and `formation schema --reference` prints it.

use std::fmt::Write as _;

use serde_json::{Map, Value};

use super::schema::{TITLE, scenario_schema};

/// One row of a table: a key path and what the schema says of it.
struct Row {
    key: String,
    kind: String,
    default: String,
    description: String,
}

/// The reference page (Markdown).
pub fn reference_markdown() -> String {
    let schema = scenario_schema();
    let empty = Map::new();
    let definitions = schema
        .get("definitions")
        .and_then(Value::as_object)
        .unwrap_or(&empty);
    let walker = Walker { definitions };
    let mut out = String::new();
    let _ = write!(
        out,
        "# Scenario reference\n\n\
         <!-- Generated from the {TITLE} schema by `formation schema --reference`; \
         edit the rustdoc of the scenario types, not this page. -->\n\n\
         A scenario is a TOML file: the common sections below, and the sections of its agent \
         kind (`agents.kind`). Every table refuses keys it does not know. The same facts are in \
         the JSON Schema `schema/scenario.schema.json` (`formation schema` prints it): put\n\n\
         ```toml\n#:schema ../schema/scenario.schema.json\n```\n\n\
         as the first line of a scenario (the path relative to the file) and Taplo or Even Better \
         TOML complete and check its keys as you type. `formation validate FILE` checks what a \
         schema cannot: one entry per agent, gains the laws accept, a step short enough for the \
         closed loop's fastest rate, laws whose theorem needs a particular graph.\n\n\
         Units are in brackets; *Equations* are the thesis's equations the key feeds. A key \
         written `graph{{tree}}.branching` is the key `branching` of `graph` when \
         `graph.kind = \"tree\"`; `faults.kill[]` is an entry of the array of tables \
         `[[faults.kill]]`.\n\n"
    );
    let variants = schema
        .get("oneOf")
        .and_then(Value::as_array)
        .cloned()
        .unwrap_or_default();
    let common: Vec<String> = schema
        .get("properties")
        .and_then(Value::as_object)
        .map(|p| p.keys().filter(|k| *k != "agents").cloned().collect())
        .unwrap_or_default();
    out.push_str("## Common sections\n\nEvery scenario, whatever its agents.\n\n");
    if let Some(first) = variants.first() {
        let mut rows = Vec::new();
        for key in &common {
            if let Some(s) = first.pointer(&format!("/properties/{key}")) {
                walker.rows(s, key, required_in(first, key), &mut rows);
            }
        }
        table(&mut out, &rows);
    }
    for variant in &variants {
        let title = variant.get("title").and_then(Value::as_str).unwrap_or("");
        let name = title
            .strip_prefix("agents of kind \"")
            .and_then(|t| t.strip_suffix('"'))
            .unwrap_or(title);
        let _ = write!(out, "## Kind `{name}`\n\n");
        let mut rows = Vec::new();
        if let Some(props) = variant.get("properties").and_then(Value::as_object) {
            for (key, s) in props {
                if !common.contains(key) {
                    walker.rows(s, key, required_in(variant, key), &mut rows);
                }
            }
        }
        table(&mut out, &rows);
    }
    out
}

fn required_in(schema: &Value, key: &str) -> bool {
    schema
        .get("required")
        .and_then(Value::as_array)
        .is_some_and(|r| r.iter().any(|k| k == key))
}

fn table(out: &mut String, rows: &[Row]) {
    out.push_str("| Key | Type | Default | Unit | Equations | Description |\n");
    out.push_str("|---|---|---|---|---|---|\n");
    for r in rows {
        let _ = writeln!(
            out,
            "| `{}` | {} | {} | {} | {} | {} |",
            r.key,
            r.kind,
            r.default,
            unit_of(&r.description),
            equations_of(&r.description),
            cell(&r.description),
        );
    }
    out.push('\n');
}

/// Text fit for one table cell.
fn cell(text: &str) -> String {
    text.replace('|', "\\|").replace('\n', " ")
}

struct Walker<'a> {
    definitions: &'a Map<String, Value>,
}

impl Walker<'_> {
    /// The schema `s` with its `$ref` (and an `allOf` of one `$ref`) resolved, and the
    /// description found on the way (the outer one wins).
    fn resolve<'s>(&'s self, s: &'s Value) -> (&'s Value, Option<&'s str>) {
        let (s, description, _) = self.resolve_named(s);
        (s, description)
    }

    /// As [`Self::resolve`], with the name of the definition reached (if any).
    fn resolve_named<'s>(&'s self, s: &'s Value) -> (&'s Value, Option<&'s str>, Option<&'s str>) {
        let mut description = s.get("description").and_then(Value::as_str);
        let mut reached = None;
        let mut s = s;
        for _ in 0..8 {
            let target = s
                .get("$ref")
                .or_else(|| {
                    s.get("allOf")
                        .and_then(Value::as_array)
                        .filter(|a| a.len() == 1)
                        .and_then(|a| a.first())
                        .and_then(|a| a.get("$ref"))
                })
                .and_then(Value::as_str);
            let Some(name) = target.and_then(|r| r.strip_prefix("#/definitions/")) else {
                break;
            };
            let Some(next) = self.definitions.get(name) else {
                break;
            };
            s = next;
            reached = Some(name);
            if description.is_none() {
                description = s.get("description").and_then(Value::as_str);
            }
        }
        (s, description, reached)
    }

    /// The rows of the key `path` of schema `s` and of everything below it.
    fn rows(&self, s: &Value, path: &str, required: bool, out: &mut Vec<Row>) {
        self.rows_in(s, path, required, out, &mut Vec::new());
    }

    /// [`Self::rows`], with the definitions being expanded (a recursive type, such as a
    /// sum of fields, is described once, not unrolled).
    fn rows_in<'s>(
        &'s self,
        s: &'s Value,
        path: &str,
        required: bool,
        out: &mut Vec<Row>,
        open: &mut Vec<&'s str>,
    ) {
        // A field's default sits beside its `$ref`, before the type's own.
        let outer_default = s.get("default");
        let (s, description, reached) = self.resolve_named(s);
        if let Some(name) = reached {
            if open.contains(&name) {
                out.push(Row {
                    key: path.to_owned(),
                    kind: "table, as above (recursive)".to_owned(),
                    default: String::new(),
                    description: description.unwrap_or("").to_owned(),
                });
                return;
            }
            open.push(name);
        }
        self.rows_resolved(s, outer_default, description, path, required, out, open);
        if reached.is_some() {
            open.pop();
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn rows_resolved<'s>(
        &'s self,
        s: &'s Value,
        outer_default: Option<&Value>,
        description: Option<&str>,
        path: &str,
        required: bool,
        out: &mut Vec<Row>,
        open: &mut Vec<&'s str>,
    ) {
        let description = description.unwrap_or("").to_owned();
        let default = match outer_default.or_else(|| s.get("default")) {
            Some(d) => format!("`{}`", toml_value(d)),
            None if required => "required".to_owned(),
            None => "—".to_owned(),
        };
        if let Some(variants) = tagged_variants(s) {
            let names: Vec<String> = variants.iter().map(|(n, _)| format!("`\"{n}\"`")).collect();
            out.push(Row {
                key: path.to_owned(),
                kind: format!("table, `kind` = {}", names.join(" \\| ")),
                default,
                description,
            });
            for (name, v) in variants {
                let vdesc = v.get("description").and_then(Value::as_str).unwrap_or("");
                out.push(Row {
                    key: format!("{path}.kind = \"{name}\""),
                    kind: "variant".to_owned(),
                    default: String::new(),
                    description: vdesc.to_owned(),
                });
                self.properties(v, &format!("{path}{{{name}}}"), out, Some("kind"), open);
            }
            return;
        }
        let kind = self.type_of(s, 0);
        let is_table = s.get("properties").is_some();
        out.push(Row {
            key: path.to_owned(),
            kind,
            default,
            description,
        });
        if is_table {
            self.properties(s, path, out, None, open);
        } else if let Some(items) = s.get("items").filter(|i| i.is_object()) {
            let (item, _, reached) = self.resolve_named(items);
            if let Some(name) = reached
                && open.contains(&name)
            {
                out.push(Row {
                    key: format!("{path}[]"),
                    kind: "table, as above (recursive)".to_owned(),
                    default: String::new(),
                    description: String::new(),
                });
                return;
            }
            if item.get("properties").is_some() || tagged_variants(item).is_some() {
                if let Some(name) = reached {
                    open.push(name);
                }
                if let Some(variants) = tagged_variants(item) {
                    for (name, v) in variants {
                        let vdesc = v.get("description").and_then(Value::as_str).unwrap_or("");
                        out.push(Row {
                            key: format!("{path}[].kind = \"{name}\""),
                            kind: "variant".to_owned(),
                            default: String::new(),
                            description: vdesc.to_owned(),
                        });
                        self.properties(v, &format!("{path}[]{{{name}}}"), out, Some("kind"), open);
                    }
                } else {
                    self.properties(item, &format!("{path}[]"), out, None, open);
                }
                if reached.is_some() {
                    open.pop();
                }
            }
        }
    }

    fn properties<'s>(
        &'s self,
        s: &'s Value,
        path: &str,
        out: &mut Vec<Row>,
        skip: Option<&str>,
        open: &mut Vec<&'s str>,
    ) {
        let Some(props) = s.get("properties").and_then(Value::as_object) else {
            return;
        };
        for (key, p) in props {
            if Some(key.as_str()) == skip {
                continue;
            }
            self.rows_in(p, &format!("{path}.{key}"), required_in(s, key), out, open);
        }
    }

    /// The type of `s` in words.
    fn type_of(&self, s: &Value, depth: usize) -> String {
        if depth > 3 {
            return "…".to_owned();
        }
        if let Some(values) = s.get("enum").and_then(Value::as_array) {
            return values
                .iter()
                .map(|v| format!("`{}`", toml_value(v)))
                .collect::<Vec<_>>()
                .join(" \\| ");
        }
        if let Some(c) = s.get("const") {
            return format!("`{}`", toml_value(c));
        }
        for key in ["oneOf", "anyOf"] {
            if let Some(options) = s.get(key).and_then(Value::as_array) {
                return options
                    .iter()
                    .map(|o| self.type_of(self.resolve(o).0, depth + 1))
                    .collect::<Vec<_>>()
                    .join(" or ");
            }
        }
        let base = match s.get("type") {
            Some(Value::String(t)) => t.clone(),
            Some(Value::Array(ts)) => ts
                .iter()
                .filter_map(Value::as_str)
                .collect::<Vec<_>>()
                .join(" or "),
            _ => String::from("any"),
        };
        let mut text = match base.as_str() {
            "number" => "float".to_owned(),
            "object" => "table".to_owned(),
            "array" => {
                let items = s.get("items").map_or_else(
                    || "any".to_owned(),
                    |i| match i {
                        Value::Array(tuple) => tuple.first().map_or("any".to_owned(), |t| {
                            self.type_of(self.resolve(t).0, depth + 1)
                        }),
                        i => self.type_of(self.resolve(i).0, depth + 1),
                    },
                );
                let len = match (s.get("minItems"), s.get("maxItems")) {
                    (Some(a), Some(b)) if a == b => format!("{a} × "),
                    _ => String::new(),
                };
                format!("array of {len}{items}")
            }
            t => t.to_owned(),
        };
        let mut bounds = Vec::new();
        if let Some(m) = s.get("minimum") {
            bounds.push(format!("≥ {m}"));
        }
        if let Some(m) = s.get("exclusiveMinimum") {
            bounds.push(format!("> {m}"));
        }
        if let Some(m) = s.get("maximum") {
            bounds.push(format!("≤ {m}"));
        }
        if let Some(m) = s.get("exclusiveMaximum") {
            bounds.push(format!("< {m}"));
        }
        if !bounds.is_empty() && base != "array" {
            text = format!("{text} {}", bounds.join(", "));
        }
        text
    }
}

/// The variants `(name, schema)` of an internally tagged table (`kind = "…"`).
fn tagged_variants(s: &Value) -> Option<Vec<(String, &Value)>> {
    let options = s.get("oneOf").and_then(Value::as_array)?;
    let mut out = Vec::new();
    for o in options {
        let name = o
            .pointer("/properties/kind/const")
            .or_else(|| {
                o.pointer("/properties/kind/enum")
                    .and_then(Value::as_array)
                    .filter(|e| e.len() == 1)
                    .and_then(|e| e.first())
            })
            .and_then(Value::as_str)?;
        out.push((name.to_owned(), o));
    }
    Some(out)
}

/// A JSON value as it is written in TOML.
fn toml_value(v: &Value) -> String {
    match v {
        Value::String(s) => format!("\"{s}\""),
        Value::Array(items) => format!(
            "[{}]",
            items.iter().map(toml_value).collect::<Vec<_>>().join(", ")
        ),
        Value::Object(m) => format!(
            "{{ {} }}",
            m.iter()
                .filter(|(_, v)| !v.is_null())
                .map(|(k, v)| format!("{k} = {}", toml_value(v)))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        Value::Null => String::new(),
        Value::Number(n) => n.to_string(),
        Value::Bool(b) => b.to_string(),
    }
}

/// The unit of a description: its first bracketed unit outside code (`[rad/s]`).
fn unit_of(description: &str) -> String {
    let mut in_code = false;
    for (i, c) in description.char_indices() {
        match c {
            '`' => in_code = !in_code,
            '[' if !in_code => {
                if let Some(len) = description[i + 1..].find(']') {
                    let unit = &description[i + 1..i + 1 + len];
                    let plausible = !unit.is_empty()
                        && unit.len() <= 16
                        && !unit.contains(',')
                        && !unit.contains('`')
                        && !unit.starts_with(|c: char| {
                            c.is_ascii_digit() && unit.len() > 1 && unit.contains(' ')
                        });
                    if plausible {
                        return unit.to_owned();
                    }
                }
            }
            _ => {}
        }
    }
    String::new()
}

/// The thesis equations a description cites: every `(c.n)`.
fn equations_of(description: &str) -> String {
    let mut found: Vec<String> = Vec::new();
    let bytes = description.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'(' {
            let rest = &description[i + 1..];
            let end = rest.find(')').unwrap_or(0);
            let inner = &rest[..end];
            if let Some((chapter, number)) = inner.split_once('.')
                && !chapter.is_empty()
                && chapter.chars().all(|c| c.is_ascii_digit())
                && !number.is_empty()
                && number.chars().all(|c| c.is_ascii_digit())
            {
                let eq = format!("({inner})");
                if !found.contains(&eq) {
                    found.push(eq);
                }
            }
        }
        i += 1;
    }
    found.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_and_equations_are_read_off_descriptions() {
        assert_eq!(unit_of("Gain `k ≥ 0` [1/s] of (4.83)"), "1/s");
        assert_eq!(unit_of("Probability in `[0, 1]`"), "");
        assert_eq!(unit_of("Moments [kg·m²]"), "kg·m²");
        assert_eq!(
            equations_of("(3.24) + (3.25), not (a.b) nor (3)"),
            "(3.24), (3.25)"
        );
    }

    #[test]
    fn every_kind_has_a_section() {
        let page = reference_markdown();
        for entry in crate::kinds::KINDS {
            assert!(page.contains(&format!("## Kind `{}`", entry.name)));
        }
        assert!(page.contains("| `step` |"));
    }
}
