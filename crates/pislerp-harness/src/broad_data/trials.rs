//! A BROAD data directory: its trial files (`*.mat`, sorted by name) and, when present, BROAD's
//! `trials.json` as groups of trials.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::CliError;

/// The `.mat` files of `dir`, sorted by name.
pub fn trial_files(dir: &Path) -> Result<Vec<PathBuf>, CliError> {
    let entries = std::fs::read_dir(dir)
        .map_err(|e| CliError::new(format!("{}: cannot read directory: {e}", dir.display())))?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "mat"))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(CliError::new(format!("{}: no .mat trial in this directory", dir.display())));
    }
    Ok(files)
}

/// Groups (in `trials.json` order) -> their trials, empty without `trials.json`.
pub type Groups = Vec<(String, Vec<String>)>;

/// BROAD's `trials.json` in `dir` as groups and their trials (empty when there is none).
pub fn read_groups(dir: &Path) -> Result<Groups, CliError> {
    let path = dir.join("trials.json");
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok(Vec::new());
    };
    let t: TrialsJson = serde_json::from_str(&text)
        .map_err(|e| CliError::new(format!("{}: not BROAD's trials.json: {e}", path.display())))?;
    Ok(t.groups
        .into_iter()
        .map(|g| {
            let members =
                t.trials.iter().filter(|(_, i)| i.groups.contains(&g.name)).map(|(n, _)| n.clone()).collect();
            (g.name, members)
        })
        .collect())
}

/// BROAD's `trials.json`: groups, and the groups of each trial.
#[derive(Debug, Deserialize)]
struct TrialsJson {
    groups: Vec<GroupInfo>,
    trials: BTreeMap<String, TrialInfo>,
}

#[derive(Debug, Deserialize)]
struct GroupInfo {
    name: String,
}

#[derive(Debug, Deserialize)]
struct TrialInfo {
    groups: Vec<String>,
}
