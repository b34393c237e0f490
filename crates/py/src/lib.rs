//! Python bindings of formation (the `formation` package).
