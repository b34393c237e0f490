//! Cross-crate claims of the thesis: see the integration tests in this folder.
