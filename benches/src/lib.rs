//! Criterion benchmarks: see the bench targets of this crate.
