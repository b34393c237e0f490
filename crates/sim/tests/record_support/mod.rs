//! Test support shared by the recording and plot tests.
pub mod synthetic;
