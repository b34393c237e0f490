//! `formation design`: a polytope in, the gain with its certificate out (printed and as
//! a `[law]` table a scenario takes), or the infeasibility result with exit code 3.
#![allow(clippy::unwrap_used, clippy::panic)] // test helpers

use std::path::Path;
use std::process::{Command, Output};

fn formation(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_formation"))
        .args(args)
        .output()
        .unwrap()
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

/// The `feasp` example of the MATLAB documentation as a polytope with `B = I`: three
/// stable vertices with a common Lyapunov function.
const FEASP: &str = r#"
[polytope]
vertices = [
    [[-1.0, 2.0], [1.0, -3.0]],
    [[-0.8, 1.5], [1.3, -2.7]],
    [[-1.4, 0.9], [0.7, -2.0]],
]
b = [[1.0, 0.0], [0.0, 1.0]]

[network]
agents = 5
graph = { kind = "ring" }
"#;

#[test]
fn a_feasible_polytope_gives_a_gain_a_scenario_accepts() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "feasp.toml", FEASP);
    let out = dir.path().join("gain.toml");
    let o = formation(&["design", &file, "--out", out.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        stdout.contains("law gain") && stdout.contains("decay"),
        "{stdout}"
    );
    let written = std::fs::read_to_string(&out).unwrap();
    let table: toml::Table = toml::from_str(&written).unwrap();
    assert!(table["certificate"]["max_abscissa"].as_float().unwrap() < 0.0);
    // The written [law] table runs in a scenario of the kind `lti`.
    let law_end = written.find("[certificate]").unwrap();
    let scenario = format!(
        "name = \"designed\"\nduration = 20.0\nstep = 0.01\n\n[agents]\nkind = \"lti\"\n\
         count = 5\nstate = {{ kind = \"uniform_box\", min = [-1.0, -1.0], max = [1.0, 1.0] }}\n\
         model = {{ kind = \"vertex\", index = 2 }}\n\n{}\n[graph]\nkind = \"ring\"\n\n{}",
        &FEASP[..FEASP.find("[network]").unwrap()],
        &written[..law_end]
    );
    let file = write(dir.path(), "designed.toml", &scenario);
    let summary = dir.path().join("summary.json");
    let o = formation(&["run", &file, "--summary", summary.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(summary).unwrap()).unwrap();
    let d = &s["metrics"]["disagreement"];
    assert!(
        d["final"].as_f64().unwrap() < 1e-6 * d["initial"].as_f64().unwrap(),
        "{d}"
    );
}

#[test]
fn a_perturbed_unstable_vertex_gives_the_infeasibility_result_and_exit_code_3() {
    // GIVEN the feasp vertices with B = (0, 1): WHEN A₃ is perturbed to have an unstable
    // mode B cannot move, THEN the model is refused as not stabilizable (exit 2); WHEN
    // a stable mode B cannot move carries a nonlinearity too strong for any P, THEN the
    // LMIs are certified infeasible (exit 3) and no gain is written.
    let dir = tempfile::tempdir().unwrap();
    let unstable = FEASP
        .replace("[[-1.4, 0.9], [0.7, -2.0]]", "[[0.4, 0.0], [0.7, -2.0]]")
        .replace("b = [[1.0, 0.0], [0.0, 1.0]]", "b = [[0.0], [1.0]]");
    let o = formation(&["design", &write(dir.path(), "u.toml", &unstable)]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("not stabilizable"));
    let infeasible = "[polytope]\nvertices = [[[-0.1, 0.0], [0.0, 1.0]]]\nb = [[0.0], [1.0]]\n\
        [polytope.nonlinearity]\nb1 = [[1.0], [0.0]]\nlipschitz = 5.0\n\n\
        [network]\nlambda2 = 1.0\n";
    let out = dir.path().join("none.toml");
    let o = formation(&[
        "design",
        &write(dir.path(), "i.toml", infeasible),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("infeasible"));
    assert!(!out.exists(), "no gain is written");
}

#[test]
fn the_hinf_method_reports_gamma_above_the_exact_norm() {
    let dir = tempfile::tempdir().unwrap();
    let text = "[polytope]\nvertices = [[[0.0, 1.0], [-1.0, -0.5]], [[0.0, 1.0], [-2.0, -0.5]]]\n\
        b = [[0.0], [1.0]]\nd = [[0.0], [1.0]]\nc = [[1.0, 0.0]]\n\n\
        [network]\nlambda2 = 1.0\nlambda_max = 4.0\n";
    let out = dir.path().join("hinf.toml");
    let o = formation(&[
        "design",
        &write(dir.path(), "h.toml", text),
        "--method",
        "hinf",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table: toml::Table = toml::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let c = &table["certificate"];
    let (gamma, exact) = (
        c["gamma"].as_float().unwrap(),
        c["exact_norm"].as_float().unwrap(),
    );
    assert!(
        gamma >= exact && exact > 0.0,
        "γ = {gamma}, exact = {exact}"
    );
}

#[test]
fn a_bad_design_file_names_its_key() {
    let dir = tempfile::tempdir().unwrap();
    let text = FEASP.replace("[[-0.8, 1.5], [1.3, -2.7]]", "[[-0.8, 1.5]]");
    let o = formation(&["design", &write(dir.path(), "b.toml", &text)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("polytope.vertices[1]"));
}
