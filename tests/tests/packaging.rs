//! What a published crate and the Python distribution need, checked from the manifests:
//! every publishable crate has its README (with a Rust example), description, keywords,
//! categories, license, repository, documentation and docs.rs features that exist; every
//! file its source includes lies inside the crate (so the packaged crate builds); the
//! firmware example of `formation-so3` uses `core` only; the Python distribution is
//! `formation-control`, built for the stable ABI of its oldest Python.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::fs;
use std::path::{Component, Path, PathBuf};

use toml::Value;

const PUBLISHED: [&str; 6] = ["so3", "law", "consensus", "extremum", "wire", "sim"];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn manifest(dir: &Path) -> Value {
    let text = fs::read_to_string(dir.join("Cargo.toml")).unwrap();
    toml::from_str(&text).unwrap()
}

fn is_workspace(v: Option<&Value>) -> bool {
    v.and_then(|v| v.get("workspace"))
        .and_then(Value::as_bool)
        .unwrap_or(false)
}

#[test]
fn every_publishable_crate_has_the_metadata_of_a_package() {
    let root = root();
    let workspace = manifest(&root);
    let wp = &workspace["workspace"]["package"];
    for key in [
        "license",
        "repository",
        "version",
        "edition",
        "rust-version",
    ] {
        assert!(wp.get(key).is_some(), "workspace.package.{key}");
    }
    for c in PUBLISHED {
        let dir = root.join("crates").join(c);
        let m = manifest(&dir);
        let p = &m["package"];
        let name = p["name"].as_str().unwrap();
        assert!(p.get("publish").is_none(), "{name}: publish");
        let description = p["description"].as_str().unwrap_or_default();
        assert!(description.len() > 20, "{name}: description");
        for key in ["license", "repository", "version", "edition"] {
            assert!(is_workspace(p.get(key)), "{name}: {key}.workspace");
        }
        assert_eq!(p["readme"].as_str(), Some("README.md"), "{name}: readme");
        let readme = fs::read_to_string(dir.join("README.md")).unwrap();
        assert!(
            readme.starts_with(&format!("# {name}\n")),
            "{name}: README title"
        );
        assert!(readme.contains("```rust"), "{name}: README example");
        assert!(readme.contains("cargo "), "{name}: README install line");
        let docs = p["documentation"].as_str().unwrap();
        assert!(docs.ends_with(&format!("/{name}")), "{name}: documentation");
        let keywords = p["keywords"].as_array().unwrap();
        assert!((1..=5).contains(&keywords.len()), "{name}: 1 to 5 keywords");
        for k in keywords {
            let k = k.as_str().unwrap();
            assert!(
                k.len() <= 20
                    && k.starts_with(|c: char| c.is_ascii_alphabetic())
                    && k.chars()
                        .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '+')),
                "{name}: keyword {k:?}"
            );
        }
        let categories = p["categories"].as_array().unwrap();
        assert!((1..=5).contains(&categories.len()), "{name}: categories");
        // docs.rs builds the features that exist
        let docsrs = &p["metadata"]["docs"]["rs"];
        let features = m.get("features").and_then(Value::as_table);
        for f in docsrs
            .get("features")
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
        {
            let f = f.as_str().unwrap();
            assert!(
                features.is_some_and(|t| t.contains_key(f)),
                "{name}: docs.rs feature {f:?} does not exist"
            );
        }
        assert!(
            docsrs.get("features").is_some() || docsrs.get("all-features").is_some(),
            "{name}: [package.metadata.docs.rs]"
        );
    }
    let py = manifest(&root.join("crates/py"));
    assert_eq!(py["package"]["publish"].as_bool(), Some(false), "py");
}

/// The paths of `include_str!`/`include_bytes!` in `text`.
fn includes(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for mac in ["include_str!(\"", "include_bytes!(\""] {
        let mut rest = text;
        while let Some(i) = rest.find(mac) {
            rest = &rest[i + mac.len()..];
            if let Some(end) = rest.find('"') {
                out.push(rest[..end].to_owned());
            }
        }
    }
    out
}

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// `path` with `.` and `..` resolved by name (no symbolic link followed).
fn lexical(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::ParentDir => {
                out.pop();
            }
            Component::CurDir => {}
            other => out.push(other),
        }
    }
    out
}

#[test]
fn every_included_file_lies_inside_its_crate() {
    let root = root();
    for c in PUBLISHED {
        let dir = root.join("crates").join(c);
        let mut files = Vec::new();
        sources(&dir.join("src"), &mut files);
        for f in files {
            let text = fs::read_to_string(&f).unwrap();
            for inc in includes(&text) {
                let target = lexical(&f.parent().unwrap().join(&inc));
                assert!(
                    target.starts_with(&dir),
                    "{}: includes {inc}, outside crates/{c} (a packaged crate would not build)",
                    f.display()
                );
                assert!(target.exists(), "{}: includes {inc}, missing", f.display());
            }
        }
    }
}

#[test]
fn the_firmware_example_uses_core_only() {
    let dir = root().join("crates/so3/examples");
    assert!(dir.join("plain_f64.rs").exists());
    let text = fs::read_to_string(dir.join("firmware_f32.rs")).unwrap();
    let start = text.find("mod firmware {").unwrap();
    let body = &text[start..text[start..].find("\n}\n").unwrap() + start];
    for banned in [
        "std::", "Vec<", "Vec::", "Box", "String", "format!", "vec!", "unwrap", "expect", "panic!",
        "f64",
    ] {
        assert!(
            !body.contains(banned),
            "the firmware module uses {banned:?}"
        );
    }
    assert!(body.contains("[Broadcast; AGENTS]") && body.contains("f32"));
}

#[test]
fn the_python_distribution_is_formation_control_on_the_stable_abi() {
    let dir = root().join("crates/py");
    let py: Value =
        toml::from_str(&fs::read_to_string(dir.join("pyproject.toml")).unwrap()).unwrap();
    assert_eq!(py["project"]["name"].as_str(), Some("formation-control"));
    assert_eq!(
        py["tool"]["maturin"]["module-name"].as_str(),
        Some("formation._formation")
    );
    let features = py["tool"]["maturin"]["features"].as_array().unwrap();
    assert!(features.iter().any(|f| f.as_str() == Some("abi3")));
    // the stable ABI of the oldest Python the distribution claims
    let oldest = py["project"]["requires-python"]
        .as_str()
        .unwrap()
        .trim_start_matches(">=")
        .replace('.', "");
    let cargo = manifest(&dir);
    let abi3: Vec<&str> = cargo["features"]["abi3"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(Value::as_str)
        .collect();
    assert_eq!(abi3, [format!("pyo3/abi3-py{oldest}").as_str()]);
}
