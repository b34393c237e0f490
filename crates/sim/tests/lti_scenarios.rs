//! The bundled robust-consensus scenario as users run it: the gain designed from the
//! polytope when the scenario is read takes the network to consensus at every vertex
//! and at interior points, with `V` (5.11) never increasing; an infeasible polytope is
//! refused with the infeasibility result, never run.
#![allow(clippy::unwrap_used, clippy::panic)] // test helpers

use formation_sim::scenario::bundled;
use formation_sim::session::{Exchange, Session};
use formation_sim::{Scenario, ScenarioError, Summary};

const NAME: &str = "lti_robust_consensus6";

fn run(text: &str) -> Summary {
    let scenario = Scenario::from_toml(text).unwrap();
    let result = Session::new(scenario)
        .unwrap()
        .run(&Exchange::Inproc { threads: 1 })
        .unwrap();
    assert_eq!(result.outcome.counts.missed, 0);
    result.summary
}

#[test]
fn the_gain_designed_at_start_up_is_reported_with_its_certificate() {
    let s = Scenario::from_toml(bundled(NAME).unwrap()).unwrap();
    let law = s.kind().law_name();
    assert!(law.contains("(5.20)") && law.contains("k₂ ="), "{law}");
}

#[test]
fn the_designed_gain_reaches_consensus_at_every_vertex_and_inside_the_polytope() {
    // GIVEN the bundled scenario, WHEN its agents are put at each of the four vertices
    // and at two interior points (the nonlinearity on), THEN the disagreement falls by
    // six orders and V (5.11) never increases.
    let text = bundled(NAME).unwrap();
    let models = [
        "{ kind = \"vertex\", index = 0 }",
        "{ kind = \"vertex\", index = 1 }",
        "{ kind = \"vertex\", index = 2 }",
        "{ kind = \"vertex\", index = 3 }",
        "{ kind = \"weights\", rho = [0.1, 0.5, 0.3, 0.1] }",
        "{ kind = \"random\" }",
    ];
    for model in models {
        let summary = run(&text.replace("{ kind = \"random\" }", model));
        let d = summary.metric("disagreement").unwrap();
        assert!(
            d.last < 1e-6 * d.initial,
            "{model}: {} → {}",
            d.initial,
            d.last
        );
        let v = summary.metric("lyapunov").unwrap();
        assert!(
            v.max_increase <= 1e-6 * v.initial,
            "{model}: V rose by {}",
            v.max_increase
        );
        assert!(summary.convergence.disagreement_time.is_some(), "{model}");
    }
}

#[test]
fn an_infeasible_polytope_is_refused_with_the_infeasibility_result() {
    // A stable mode B cannot reach, with a nonlinearity too strong for any P.
    let text = bundled(NAME).unwrap();
    let start = text.find("[polytope]").unwrap();
    let end = text.find("[graph]").unwrap();
    let infeasible = "[polytope]\nvertices = [[[-0.1, 0.0, 0.0], [0.0, 1.0, 0.0], \
        [0.0, 0.0, -1.0]]]\nb = [[0.0], [1.0], [0.0]]\n\n[polytope.nonlinearity]\n\
        b1 = [[1.0], [0.0], [0.0]]\nlipschitz = 5.0\n\n";
    let text = format!("{}{infeasible}{}", &text[..start], &text[end..]);
    let e = Scenario::from_toml(&text).unwrap_err();
    let ScenarioError::Invalid(problems) = &e else {
        panic!("{e}")
    };
    assert_eq!(problems[0].path, "law.kind", "{e}");
    assert!(e.to_string().contains("infeasible"), "{e}");
}

#[test]
fn a_vertex_no_gain_can_stabilize_is_named() {
    let text = bundled(NAME).unwrap().replace(
        "[[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.1, -1.0, -0.5]]",
        "[[0.5, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, -0.5]]",
    );
    let e = Scenario::from_toml(&text).unwrap_err();
    assert!(e.to_string().contains("polytope.vertices[1]"), "{e}");
    assert!(e.to_string().contains("not stabilizable"), "{e}");
}
