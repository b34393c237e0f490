//! What the command-line tests share: the built `formation` binary, its output as
//! text, a scenario file in a directory, and a small ring scenario.
#![allow(dead_code, clippy::unwrap_used)] // each test binary uses a part

use std::path::Path;
use std::process::{Command, Output};

/// `formation ARGS…`, run to its end.
pub fn formation(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_formation"))
        .args(args)
        .output()
        .unwrap()
}

/// Standard output as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Writes `text` to `dir/name` and returns the path.
pub fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

/// Four rigid bodies on a ring under the adaptive optimal-norm law, for 1 s.
pub const RING4: &str = r#"name = "small"
seed = 5
duration = 1.0
step = 0.01

[agents]
kind = "rigid_body"
count = 4
inertia = { kind = "principal", values = [1.0, 1.5, 2.0] }
attitude = { kind = "uniform" }

[graph]
kind = "ring"

[law]
kind = "optimal_norm_adaptive"
mu = 5.0
alpha = 1.0
"#;

/// [`RING4`] for `duration` seconds.
pub fn ring4(duration: f64) -> String {
    RING4.replace("duration = 1.0", &format!("duration = {duration:?}"))
}
