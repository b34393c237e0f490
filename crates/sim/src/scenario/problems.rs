//! Collecting the problems of a scenario, each with its key path, the value found and
//! what was expected.

use crate::error::{Problem, ScenarioError};

/// Collects validation problems.
#[derive(Debug, Default)]
pub struct Problems(pub Vec<Problem>);

impl Problems {
    /// Records one problem.
    pub fn push(
        &mut self,
        path: &str,
        value: impl core::fmt::Display,
        expected: impl Into<String>,
    ) {
        self.0.push(Problem {
            path: path.to_owned(),
            value: value.to_string(),
            expected: expected.into(),
            suggestion: None,
        });
    }

    /// Records one problem about a misspelled key or name: `written` is what the file
    /// has, `known` what it may have; the nearest known one is suggested.
    pub fn unknown<'a>(
        &mut self,
        path: &str,
        value: impl core::fmt::Display,
        expected: impl Into<String>,
        written: &str,
        known: impl IntoIterator<Item = &'a str>,
    ) {
        self.0.push(Problem {
            path: path.to_owned(),
            value: value.to_string(),
            expected: expected.into(),
            suggestion: super::suggest::closest(written, known).map(str::to_owned),
        });
    }

    /// `x` must be finite and positive.
    pub fn positive(&mut self, path: &str, x: f64, expected: &str) {
        if !(x.is_finite() && x > 0.0) {
            self.push(path, x, expected);
        }
    }

    /// `x` must be finite and non-negative.
    pub fn non_negative(&mut self, path: &str, x: f64, expected: &str) {
        if !(x.is_finite() && x >= 0.0) {
            self.push(path, x, expected);
        }
    }

    /// `x` must be finite.
    pub fn finite(&mut self, path: &str, x: f64, expected: &str) {
        if !x.is_finite() {
            self.push(path, x, expected);
        }
    }

    /// Three positive principal moments of inertia.
    pub fn principal(&mut self, path: &str, p: &[f64; 3]) {
        if !p.iter().all(|x| x.is_finite() && *x > 0.0) {
            self.push(
                path,
                format!("{p:?}"),
                "three positive principal moments of inertia in kg·m²",
            );
        }
    }

    /// Three finite numbers.
    pub fn finite3(&mut self, path: &str, p: &[f64; 3]) {
        if !p.iter().all(|x| x.is_finite()) {
            self.push(path, format!("{p:?}"), "three finite numbers");
        }
    }

    /// One entry per agent.
    pub fn count(&mut self, path: &str, got: usize, n: u32) {
        if got != n as usize {
            self.push(
                path,
                format!("{got} entries"),
                format!("one entry per agent ({n})"),
            );
        }
    }

    /// Moves the problems of `other` in.
    ///
    /// # Errors
    /// `other` itself if it is not a list of invalid values (a TOML syntax error).
    pub fn absorb(&mut self, other: ScenarioError) -> Result<(), ScenarioError> {
        match other {
            ScenarioError::Invalid(p) => {
                self.0.extend(p);
                Ok(())
            }
            e => Err(e),
        }
    }

    /// Whether no problem was found.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// `Ok` if no problem was found.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] with every problem.
    pub fn finish(self) -> Result<(), ScenarioError> {
        if self.0.is_empty() {
            Ok(())
        } else {
            Err(ScenarioError::Invalid(self.0))
        }
    }
}
