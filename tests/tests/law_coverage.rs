//! Every per-agent law of the law crates is in the no-panic link proof (`ci/nopanic`)
//! and the `no_std` link check (`ci/nostd`), and every synchronization law of the core
//! is in its dispatch (`SyncLawKind::ALL`), which the Python package binds class by
//! class (the Python test `test_every_core_synchronization_law_has_a_python_class`).
//!
//! The laws are found in the sources: each type that implements `AgentLaw`
//! (`impl … AgentLaw<T> for Name`, or through the attitude macros `impl_agent_law!`,
//! `impl_adaptive_law!`, `impl_known_law!`). A new law that is left out of one of the
//! checks fails here.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

use formation_so3::sync::SyncLawKind;

/// Generic adapters, not laws: they wrap a law (and are proven through it).
const ADAPTERS: &[&str] = &["WithAttitude"];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default()
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<_> = entries.filter_map(Result::ok).map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

fn identifier(s: &str) -> &str {
    let end = s
        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(s.len());
    s.get(..end).unwrap_or("")
}

/// The law types declared in `text`.
fn laws_in(text: &str) -> BTreeSet<String> {
    let mut laws = BTreeSet::new();
    for line in text.lines() {
        let line = line.trim();
        if line.starts_with("//") {
            continue;
        }
        if let Some(i) = line.find("AgentLaw<T> for ") {
            let name = identifier(line.get(i + "AgentLaw<T> for ".len()..).unwrap_or(""));
            if !name.is_empty() && !name.starts_with('$') {
                laws.insert(name.to_owned());
            }
        }
        for mac in [
            "impl_agent_law!(",
            "impl_adaptive_law!(",
            "impl_known_law!(",
        ] {
            if let Some(i) = line.find(mac) {
                let args = line.get(i + mac.len()..).unwrap_or("");
                let args = args.split(')').next().unwrap_or("");
                for a in args.split(',') {
                    let a = a.trim();
                    if !a.is_empty() && !a.starts_with('$') {
                        laws.insert(identifier(a).to_owned());
                    }
                }
            }
        }
    }
    laws.retain(|l| !ADAPTERS.contains(&l.as_str()));
    laws
}

/// Laws of the crate under `crates/<name>/src`.
fn laws_of(name: &str) -> BTreeSet<String> {
    let mut files = Vec::new();
    rust_files(&root().join("crates").join(name).join("src"), &mut files);
    files
        .iter()
        .filter_map(|f| fs::read_to_string(f).ok())
        .flat_map(|t| laws_in(&t))
        .collect()
}

/// All the Rust text under `dir`.
fn text_under(dir: &str) -> String {
    let mut files = Vec::new();
    rust_files(&root().join(dir), &mut files);
    files
        .iter()
        .filter_map(|f| fs::read_to_string(f).ok())
        .collect::<Vec<_>>()
        .join("\n")
}

fn mentions(text: &str, word: &str) -> bool {
    text.match_indices(word).any(|(i, _)| {
        let before = text.get(..i).and_then(|s| s.chars().next_back());
        let after = text.get(i + word.len()..).and_then(|s| s.chars().next());
        let boundary = |c: Option<char>| c.is_none_or(|c| !(c.is_alphanumeric() || c == '_'));
        boundary(before) && boundary(after)
    })
}

const LAW_CRATES: &[&str] = &["so3", "consensus", "extremum"];

#[test]
fn the_scan_finds_the_known_laws() {
    let so3 = laws_of("so3");
    for law in [
        "TraceKnownInertia",
        "HalfAngleAdaptive",
        "TrackingLaw",
        "SyncLaw",
    ] {
        assert!(so3.contains(law), "{law} not found among {so3:?}");
    }
    assert!(laws_of("consensus").contains("LinearConsensus"));
    assert!(laws_of("extremum").contains("HeadingConsensus"));
    assert!(laws_in("impl_adaptive_law!(A, B);\n// impl_known_law!(C)").len() == 2);
}

#[test]
fn every_law_is_in_the_no_panic_proof_and_the_no_std_link_check() {
    let nopanic = text_under("ci/nopanic/src");
    let nostd = text_under("ci/nostd/src");
    let mut missing = Vec::new();
    for krate in LAW_CRATES {
        for law in laws_of(krate) {
            if !mentions(&nopanic, &law) {
                missing.push(format!("{krate}::{law} is not in ci/nopanic"));
            }
            if !mentions(&nostd, &law) {
                missing.push(format!("{krate}::{law} is not in ci/nostd"));
            }
        }
    }
    assert!(missing.is_empty(), "{missing:#?}");
}

#[test]
fn every_synchronization_law_is_in_the_dispatch_python_binds() {
    let kinds: BTreeSet<&str> = SyncLawKind::ALL.iter().map(|k| k.type_name()).collect();
    let mut sync = Vec::new();
    rust_files(&root().join("crates/so3/src/sync"), &mut sync);
    let found: BTreeSet<String> = sync
        .iter()
        .filter_map(|f| fs::read_to_string(f).ok())
        .flat_map(|t| laws_in(&t))
        .filter(|l| l != "SyncLaw")
        .collect();
    let found: BTreeSet<&str> = found.iter().map(String::as_str).collect();
    assert_eq!(
        found, kinds,
        "laws of formation_so3::sync against SyncLawKind::ALL"
    );
    let python = fs::read_to_string(root().join("crates/py/src/attitude.rs")).unwrap_or_default();
    assert!(
        python.contains("SyncLawKind::ALL"),
        "the Python bindings list their laws from SyncLawKind::ALL"
    );
    let tracking = fs::read_to_string(root().join("crates/py/src/tracking.rs")).unwrap_or_default();
    assert!(
        mentions(&tracking, "TrackingGains"),
        "Python binds the tracking law"
    );
}
