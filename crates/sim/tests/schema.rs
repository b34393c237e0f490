//! The scenario schema: the shipped file and reference page are the generated ones,
//! every bundled scenario validates against it, and it rejects the broken scenarios of
//! the scenario tests that a schema can judge (unknown keys and kinds, wrong types,
//! values out of range, missing keys) — as the parser does.
#![allow(clippy::expect_used, clippy::panic)] // test helpers

use formation_sim::Scenario;
use formation_sim::scenario::reference::reference_markdown;
use formation_sim::scenario::schema::scenario_schema_text;
use formation_sim::scenario::{BUNDLED, bundled};
use serde_json::Value;

fn repository_file(path: &str) -> String {
    let full = format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&full).unwrap_or_else(|e| panic!("{full}: {e}"))
}

fn validator() -> jsonschema::Validator {
    let schema: Value = serde_json::from_str(&repository_file("schema/scenario.schema.json"))
        .expect("the shipped schema is JSON");
    jsonschema::draft7::new(&schema).expect("the shipped schema is a draft-7 schema")
}

/// A scenario's TOML as the JSON value a schema validator reads.
fn as_json(text: &str) -> Value {
    let table: toml::Table = toml::from_str(text).expect("TOML");
    serde_json::to_value(table).expect("JSON")
}

/// Why `text` fails the schema (empty if it passes).
fn schema_errors(v: &jsonschema::Validator, text: &str) -> Vec<String> {
    v.iter_errors(&as_json(text))
        .map(|e| format!("{}: {e}", e.instance_path()))
        .collect()
}

#[test]
fn the_shipped_schema_is_the_one_generated_from_the_scenario_types() {
    assert!(
        repository_file("schema/scenario.schema.json") == scenario_schema_text(),
        "schema/scenario.schema.json is stale: regenerate it with \
         `formation schema > schema/scenario.schema.json`"
    );
}

#[test]
fn the_shipped_reference_page_is_the_one_generated_from_the_schema() {
    assert!(
        repository_file("docs/scenario-reference.md") == reference_markdown(),
        "docs/scenario-reference.md is stale: regenerate it with \
         `formation schema --reference > docs/scenario-reference.md`"
    );
}

#[test]
fn every_bundled_scenario_validates_against_the_schema() {
    let v = validator();
    for (name, text) in BUNDLED {
        let errors = schema_errors(&v, text);
        assert!(errors.is_empty(), "{name}: {errors:#?}");
    }
}

#[test]
fn the_schema_rejects_every_broken_case_the_parser_rejects() {
    let v = validator();
    let rigid = bundled("fig3_11_tree13_optimal_adaptive").unwrap();
    let seeking = bundled("fig4_08_unicycles2_rendezvous_seeking").unwrap();
    let split = bundled("eq4_112_split_dithers_adaptive").unwrap();
    let sensing = bundled("loc4_lines_consensus").unwrap();
    let cases: &[(&str, &str, &str, &str)] = &[
        // (base, from, to, what is wrong)
        (
            rigid,
            "alpha = 1.0",
            "alpha = 1.0\nalpah = 2.0",
            "unknown key",
        ),
        (
            rigid,
            "[graph]",
            "[refrence]\nkind = \"x\"\n\n[graph]",
            "unknown section",
        ),
        (
            rigid,
            "kind = \"rigid_body\"",
            "kind = \"blimp\"",
            "unknown kind",
        ),
        (rigid, "count = 13", "count = \"three\"", "wrong type"),
        (rigid, "count = 13", "count = 0", "no agents"),
        (rigid, "step = 0.001", "step = -0.01", "negative step"),
        (rigid, "mu = 5.0", "mu = -5.0", "negative gain"),
        (
            rigid,
            "kind = \"optimal_norm_adaptive\"",
            "kind = \"optimal_nrom\"",
            "unknown law",
        ),
        (rigid, "kind = \"tree\"", "kind = \"rign\"", "unknown graph"),
        (rigid, "branching = 3", "branching = 0", "no branches"),
        (rigid, "duration = 12.0\n", "", "missing duration"),
        (
            seeking,
            "steering = 20.0",
            "steering = -20.0",
            "negative steering",
        ),
        (seeking, "cutoff = 1.0 }", "cutoff = 0.0 }", "zero cutoff"),
        (seeking, "weight = 5.0", "weight = -5.0", "negative weight"),
        (
            split,
            "adaptation = 200.0",
            "adaptation = 0.0",
            "zero adaptation",
        ),
        (split, "dimension = 2", "dimension = 4", "four dimensions"),
        (sensing, "gamma = 5.0", "gamma = -5.0", "negative gamma"),
        (
            sensing,
            "kind = \"consensus\"",
            "kind = \"consensus\"\nbogus = 1",
            "unknown law key",
        ),
    ];
    for (base, from, to, what) in cases {
        assert!(
            base.contains(from),
            "{what}: `{from}` not in the base scenario"
        );
        let text = base.replacen(from, to, 1);
        assert!(
            Scenario::from_toml(&text).is_err(),
            "{what}: the parser accepts it"
        );
        assert!(
            !schema_errors(&v, &text).is_empty(),
            "{what}: the schema accepts it"
        );
    }
}
