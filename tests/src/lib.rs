//! Cross-crate claims of the thesis: see the integration tests in this folder.

/// The examples of the repository's README, compiled and run as doc tests (here, in a
/// crate that is not published, so that no published crate reads a file outside it).
#[cfg(doctest)]
#[doc = include_str!("../../README.md")]
pub struct RepositoryReadmeDoctests;
