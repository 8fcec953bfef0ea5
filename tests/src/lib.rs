//! Workspace-level integration tests of ocp (see `tests/tests/`).
