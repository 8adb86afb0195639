//! Reading a text input (TOML configs, flight plans, grids) within its size limit, and TOML
//! errors as one line naming the file.

use std::path::Path;

use crate::error::CliError;
use crate::io::limits::{MAX_TEXT_INPUT_BYTES, check_input_file};

/// Reads a UTF-8 text file of at most [`MAX_TEXT_INPUT_BYTES`], naming the file in errors.
pub fn read_text(path: &Path) -> Result<String, CliError> {
    check_input_file(path, MAX_TEXT_INPUT_BYTES)?;
    std::fs::read_to_string(path).map_err(|e| CliError::new(format!("{}: cannot read: {e}", path.display())))
}

/// Reads a TOML file, naming the file in errors (toml's messages give line and key).
pub fn read_toml<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, CliError> {
    let text = read_text(path)?;
    toml::from_str(&text)
        .map_err(|e| CliError::new(format!("{}: {}", path.display(), one_line(&e.to_string()))))
}

/// toml's multi-line diagnostics folded into one line, without the quoted source lines and
/// their markers (`3 | kind = "nope"`, `|   ^^^^`): the position is already in the first line.
pub fn one_line(message: &str) -> String {
    let is_source = |l: &str| {
        l.starts_with('|')
            || l.split_once(" |").is_some_and(|(n, _)| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
    };
    message.lines().map(str::trim).filter(|l| !l.is_empty() && !is_source(l)).collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toml_diagnostics_fold_into_the_position_and_the_reason() {
        let e = toml::from_str::<toml::Table>("a = 1\nb = = 2\n").unwrap_err().to_string();
        let line = one_line(&e);
        assert!(line.starts_with("TOML parse error at line 2"), "{line}");
        assert!(!line.contains(" | ") && !line.contains('^') && !line.contains('\n'), "{line}");
    }
}
