//! Output folders: every command creates the folder its outputs go into, with any missing parents
//! (as `mkdir -p` would), so `--out results/2026/stream.csv` works without preparing
//! `results/2026` first. A folder that cannot be created (a path through a regular file, no
//! permission) is one error line naming the option, the folder and the system's reason.

use std::path::Path;

use crate::error::CliError;

/// Creates the directory `dir` (an output directory, such as `pislerp run --out`) and its missing
/// parents; `option` names the command-line option that gave it (`--out`).
pub fn create_output_dir(dir: &Path, option: &str) -> Result<(), CliError> {
    if dir.as_os_str().is_empty() {
        return Ok(());
    }
    std::fs::create_dir_all(dir).map_err(|e| {
        CliError::new(format!("{}: {option}: cannot create the output folder: {e}", dir.display()))
    })
}

/// Creates the folder an output file `path` goes into (its parent) and the folder's missing
/// parents; `option` names the command-line option that gave the file (`--out`, `--summary`). A
/// bare file name (the current directory) needs nothing.
pub fn create_parent_dir(path: &Path, option: &str) -> Result<(), CliError> {
    let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) else { return Ok(()) };
    std::fs::create_dir_all(dir).map_err(|e| {
        CliError::new(format!(
            "{}: {option}: cannot create its folder {}: {e}",
            path.display(),
            dir.display()
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn missing_parents_are_created_and_existing_ones_kept() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("a/b/c/out.csv");
        create_parent_dir(&file, "--out").unwrap();
        assert!(dir.path().join("a/b/c").is_dir());
        assert!(!file.exists(), "only the folder is created, not the file");
        create_parent_dir(&file, "--out").unwrap();
        create_output_dir(&dir.path().join("d/e"), "--out").unwrap();
        assert!(dir.path().join("d/e").is_dir());
    }

    #[test]
    fn a_bare_file_name_needs_no_folder() {
        create_parent_dir(Path::new("out.csv"), "--out").unwrap();
        create_output_dir(Path::new(""), "--out").unwrap();
    }

    #[test]
    fn a_folder_under_a_regular_file_is_one_error_line_naming_option_and_folder() {
        let dir = tempfile::tempdir().unwrap();
        let blocker = dir.path().join("plain.txt");
        std::fs::write(&blocker, "not a folder").unwrap();
        let file = blocker.join("sub/out.csv");
        let e = create_parent_dir(&file, "--summary").unwrap_err().message;
        assert!(e.contains("--summary: cannot create its folder"), "{e}");
        assert!(e.contains(&blocker.join("sub").display().to_string()), "{e}");
        assert!(!e.contains('\n'), "{e}");
        let e = create_output_dir(&blocker.join("sub"), "--out").unwrap_err().message;
        assert!(e.contains("--out: cannot create the output folder"), "{e}");
    }
}
