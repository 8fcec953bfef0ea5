//! Workspace-level integration tests of ocp (see `tests/tests/`), and the shared test data:
//! the Hock–Schittkowski collection ([`hs`]).
#![warn(missing_docs)]

pub mod hs;
