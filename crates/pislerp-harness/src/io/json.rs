//! Summaries as JSON: written atomically, and never with a NaN (which JSON spells `null`) where a
//! number belongs.

use std::path::Path;

use serde::Serialize;

use crate::error::CliError;
use crate::io::atomic::write_atomically;

/// The first null in `value`, as a key path (`estimators.pi-slerp.rmse_deg.roll`).
fn first_null(value: &serde_json::Value, at: &str) -> Option<String> {
    let join = |k: &str| if at.is_empty() { k.to_string() } else { format!("{at}.{k}") };
    match value {
        serde_json::Value::Null => Some(if at.is_empty() { "(top)".into() } else { at.to_string() }),
        serde_json::Value::Object(m) => m.iter().find_map(|(k, v)| first_null(v, &join(k))),
        serde_json::Value::Array(a) => {
            a.iter().enumerate().find_map(|(i, v)| first_null(v, &join(&i.to_string())))
        }
        _ => None,
    }
}

/// Writes `value` as pretty JSON to `path`, atomically. A value holding a non-finite number is
/// refused, naming the key, and nothing is written: a summary holds numbers or leaves a key out.
pub fn write_json(path: &Path, value: &impl Serialize) -> Result<(), CliError> {
    let json = serde_json::to_value(value)
        .map_err(|e| CliError::new(format!("{}: cannot encode: {e}", path.display())))?;
    if let Some(key) = first_null(&json, "") {
        return Err(CliError::new(format!(
            "{}: `{key}` is not a finite number; not written (a bad input row reached the scores)",
            path.display()
        )));
    }
    write_atomically(path, |w| {
        serde_json::to_writer_pretty(&mut *w, &json).map_err(std::io::Error::other)?;
        w.write_all(b"\n")
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_nan_is_refused_naming_its_key() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.json");
        let v = serde_json::json!({"a": {"b": [1.0, f64::NAN]}});
        let e = write_json(&path, &v).unwrap_err().message;
        assert!(e.contains("`a.b.1`"), "{e}");
        assert!(!path.exists());
        write_json(&path, &serde_json::json!({"a": 1.0})).unwrap();
        assert!(path.exists());
    }
}
