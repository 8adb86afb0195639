//! Helpers shared by the end-to-end tests of the `pislerp` command.
#![allow(dead_code)]

use std::process::{Command, Output};

/// The `pislerp` binary of this build.
pub fn pislerp() -> Command {
    Command::new(env!("CARGO_BIN_EXE_pislerp"))
}

/// Asserts a failed run that printed exactly one error line (`pislerp: error: ...`) and returns it.
pub fn one_error_line(o: &Output) -> String {
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(err.lines().count(), 1, "one line expected: {err}");
    assert!(err.starts_with("pislerp: error: "), "{err}");
    err
}

/// A path in the repository, from its root.
pub fn repo(path: &str) -> String {
    format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"))
}
