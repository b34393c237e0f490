//! Validation that refuses what cannot apply, each on one line naming its key: a
//! misspelled key in any section (with the nearest known key), a gain the chosen law
//! does not have, a line-graph law on another graph, and a step too long for the
//! fastest rate of the linearised closed loop (with the largest step that would do).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers

use formation_sim::Scenario;
use formation_sim::scenario::{BUNDLED, RK4_BOUND, bundled};

fn refused(text: &str) -> String {
    match Scenario::from_toml(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => {
            let e = e.to_string();
            assert!(!e.contains('\n'), "not one line: {e}");
            e
        }
    }
}

fn accepted(text: &str) {
    if let Err(e) = Scenario::from_toml(text) {
        panic!("refused: {e}\n{text}");
    }
}

/// `key` misspelled by one edit: its first two characters swapped, or (where that
/// changes nothing) its last one doubled.
fn misspelled(key: &str) -> String {
    let c: Vec<char> = key.chars().collect();
    if c.len() >= 3 && c[0] != c[1] {
        let mut s: String = [c[1], c[0]].iter().collect();
        s.extend(&c[2..]);
        s
    } else {
        format!("{key}{}", c.last().copied().unwrap_or('x'))
    }
}

/// Every table of `value` (nested, and in arrays), as a path of keys and indices.
#[derive(Clone, Debug)]
enum Step {
    Key(String),
    Index(usize),
}

fn tables(value: &toml::Value, at: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    match value {
        toml::Value::Table(t) => {
            out.push(at.clone());
            for (k, v) in t {
                at.push(Step::Key(k.clone()));
                tables(v, at, out);
                at.pop();
            }
        }
        toml::Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                at.push(Step::Index(i));
                tables(v, at, out);
                at.pop();
            }
        }
        _ => {}
    }
}

fn table_at<'a>(root: &'a mut toml::Value, path: &[Step]) -> &'a mut toml::Table {
    let mut v = root;
    for s in path {
        v = match s {
            Step::Key(k) => v.as_table_mut().unwrap().get_mut(k).unwrap(),
            Step::Index(i) => v.as_array_mut().unwrap().get_mut(*i).unwrap(),
        };
    }
    v.as_table_mut().unwrap()
}

#[test]
fn a_misspelled_key_in_any_section_of_any_bundled_scenario_gets_the_nearest_key() {
    let mut checked = 0;
    for (name, text) in BUNDLED {
        let root: toml::Value = toml::Value::Table(toml::from_str(text).unwrap());
        let mut all = Vec::new();
        tables(&root, &mut Vec::new(), &mut all);
        for path in all {
            let mut doc = root.clone();
            let keys: Vec<String> = table_at(&mut doc, &path).keys().cloned().collect();
            for key in keys {
                let mut doc = root.clone();
                let table = table_at(&mut doc, &path);
                let wrong = misspelled(&key);
                if table.contains_key(&wrong) {
                    continue;
                }
                let value = table.remove(&key).unwrap();
                table.insert(wrong.clone(), value);
                let text = toml::to_string(&doc).unwrap();
                let e = refused(&text);
                assert!(
                    e.contains(&format!("`{wrong}`")) || e.contains(&wrong),
                    "{name}: {wrong}: {e}"
                );
                assert!(
                    e.contains(&format!("(did you mean `{key}`?)")),
                    "{name}: {path:?} {wrong} for {key}: {e}"
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 500, "{checked}");
}

#[test]
fn a_misspelled_kind_is_an_unknown_key_not_a_missing_one() {
    let text = bundled("fig3_11_tree13_optimal_adaptive").unwrap();
    let e = refused(&text.replace("kind = \"tree\"", "knid = \"tree\""));
    assert!(
        e.starts_with("graph.knid: unknown key, expected one of")
            && e.ends_with("(did you mean `kind`?)"),
        "{e}"
    );
    let e = refused(&text.replace("kind = \"rigid_body\"", "kidn = \"rigid_body\""));
    assert!(
        e.starts_with("agents.kidn: unknown key") && e.contains("did you mean `kind`"),
        "{e}"
    );
}

const LAWS: &str = "fig3_11_tree13_optimal_adaptive";

#[test]
fn a_gain_the_law_does_not_have_is_refused_naming_the_key() {
    let base = bundled(LAWS).unwrap();
    let law = |kind: &str, extra: &str| {
        base.replace(
            "kind = \"optimal_norm_adaptive\"",
            &format!("kind = \"{kind}\"\n{extra}"),
        )
        .replace("adaptation = 1.0\n", "")
        .replace("estimate = { kind = \"identity\" }\n", "")
    };
    for (kind, extra, key) in [
        ("optimal_norm_adaptive", "delta = 5.0", "law.delta"),
        ("optimal_norm", "delta = 5.0", "law.delta"),
        ("trace_adaptive", "epsilon = 0.1", "law.epsilon"),
        (
            "optimal_norm_robust_adaptive",
            "delta = 5.0\nepsilon = 0.1",
            "law.epsilon",
        ),
        (
            "trace_robust_adaptive",
            "delta = 5.0\nepsilon = 0.1\nboundary_layer = 0.01",
            "law.boundary_layer",
        ),
        ("optimal_norm", "sigma = 0.1", "law.sigma"),
        ("trace", "adaptation = 2.0", "law.adaptation"),
        (
            "optimal_norm",
            "estimate = { kind = \"true\" }",
            "law.estimate",
        ),
        ("trace_adaptive", "antipodal = \"axis\"", "law.antipodal"),
    ] {
        let text = law(kind, extra);
        let e = refused(&text);
        assert!(e.starts_with(&format!("{key}: ")), "{kind} + {extra}: {e}");
        assert!(
            e.contains(&format!("law \"{kind}\"")) && e.contains("has no"),
            "{e}"
        );
    }
    // The same keys on laws that have them are accepted (the robust laws need Δ).
    for (kind, extra) in [
        (
            "optimal_norm_robust_adaptive",
            "delta = 5.0\nboundary_layer = 0.01\nsigma = 0.1",
        ),
        (
            "optimal_norm_robust",
            "delta = 5.0\nepsilon = 0.1\nantipodal = \"axis\"",
        ),
        (
            "trace_robust_adaptive",
            "delta = 5.0\nepsilon = 0.1\nadaptation = 2.0",
        ),
    ] {
        let text = law(kind, extra);
        let text = if kind == "optimal_norm_robust" {
            text.replace("kind = \"tree\"\nbranching = 3", "kind = \"line\"")
        } else {
            text
        };
        accepted(&text);
    }
}

#[test]
fn the_line_graph_law_is_refused_on_another_graph() {
    let base = bundled("fig3_14a_line6_robust_smooth").unwrap();
    for graph in ["kind = \"ring\"", "kind = \"star\"", "kind = \"complete\""] {
        let e = refused(&base.replace("kind = \"line\"", graph));
        assert!(e.starts_with("graph: "), "{e}");
        assert!(e.contains("a line graph") && e.contains("(3.82)"), "{e}");
    }
    // A path given by its edges, in any order of the agents, is a line.
    accepted(&base.replace(
        "kind = \"line\"",
        "kind = \"edges\"\nedges = [[3, 1], [1, 0], [0, 5], [5, 2], [2, 4]]",
    ));
    // A switch to another graph is refused at its own key path.
    let e = refused(&format!(
        "{base}\n[[topology]]\ntime = 5.0\ngraph = {{ kind = \"star\" }}\n"
    ));
    assert!(e.starts_with("topology[0].graph: "), "{e}");
    // The other laws run on any connected graph.
    accepted(
        &base
            .replace("kind = \"line\"", "kind = \"ring\"")
            .replace(
                "kind = \"optimal_norm_robust\"",
                "kind = \"optimal_norm_robust_adaptive\"",
            )
            .replace("epsilon = 1.0\n", ""),
    );
}

/// The largest step a refusal names (`a step ≤ X s`).
fn largest_step(message: &str) -> f64 {
    let rest = message.split("a step ≤ ").nth(1).unwrap();
    rest.split(' ').next().unwrap().parse().unwrap()
}

#[test]
fn a_step_too_long_for_the_gains_is_refused_with_the_largest_step_that_does() {
    let base = bundled(LAWS).unwrap();
    // μ/λ_min(J) = 5000/0.5 = 10⁴ 1/s: the step must be ≤ 2.78e-4 s.
    let text = base.replace("mu = 5.0", "mu = 5000.0");
    let e = refused(&text);
    assert!(e.starts_with("step: 0.001, expected a step ≤ "), "{e}");
    assert!(
        e.contains("μ/λ_min(J) = 5000/0.5") && e.contains("`law.mu`"),
        "{e}"
    );
    let h = largest_step(&e);
    assert!(
        h <= RK4_BOUND / 1e4 * (1.0 + 1e-9) && h > 0.99 * RK4_BOUND / 1e4,
        "{h}"
    );
    accepted(&text.replace("step = 0.001", &format!("step = {h}")));
    // The coupling: 2α λ_max(L) for the trace laws (α = 1000 on the star of 13,
    // λ_max = 13: 26000 1/s).
    let star = bundled("fig3_10b_star13_optimal_adaptive").unwrap();
    let e = refused(
        &star
            .replace(
                "kind = \"optimal_norm_adaptive\"",
                "kind = \"trace_adaptive\"",
            )
            .replace("alpha = 1.0", "alpha = 1000.0"),
    );
    assert!(
        e.contains("2 α λ_max(L)") && e.contains("`law.alpha`"),
        "{e}"
    );
    assert!(
        e.contains("λ_max(L) = 13") && e.contains("= 26000 1/s"),
        "{e}"
    );
}

#[test]
fn a_step_too_long_for_linear_consensus_names_the_gain() {
    let base = bundled("consensus_ring6_single_integrators").unwrap();
    let text = base.replace("kind = \"ring\"", "kind = \"complete\"");
    let gain_line = text
        .lines()
        .find(|l| l.starts_with("gain"))
        .expect("a gain line")
        .to_owned();
    // k λ_max(L) = 100 × 6 = 600 1/s.
    let text = text.replace(&gain_line, "gain = 100.0");
    let step_line = text
        .lines()
        .find(|l| l.starts_with("step"))
        .unwrap()
        .to_owned();
    let e = refused(&text.replace(&step_line, "step = 0.01"));
    assert!(
        e.starts_with("step: 0.01, expected a step ≤ 0.00463 s"),
        "{e}"
    );
    assert!(e.contains("k λ_max(L)") && e.contains("`law.gain`"), "{e}");
    accepted(&text.replace(&step_line, "step = 0.004"));
}

#[test]
fn every_bundled_scenario_still_validates() {
    for (name, text) in BUNDLED {
        if let Err(e) = Scenario::from_toml(text) {
            panic!("{name}: {e}");
        }
    }
}
