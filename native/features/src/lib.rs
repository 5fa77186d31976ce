//! No code: this crate only names, for Cargo's feature resolution, the
//! features that the Prolog library and the Python package both need of
//! their shared dependencies (see its Cargo.toml).
