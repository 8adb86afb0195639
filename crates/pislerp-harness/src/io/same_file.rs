//! Refusing an output that is an input or another output: the file would be destroyed (an input
//! overwritten while or before it is read, or one output overwriting another).
//!
//! Two paths are the same file when their canonical paths are equal (symbolic links and `..`
//! resolved; for a file that does not exist yet, its directory's canonical path and its name), or,
//! where both exist, when they have the same device and inode (hard links).

use std::path::{Path, PathBuf};

use crate::error::CliError;

/// The canonical form of `path`: the file's own when it exists, else its directory's joined with
/// its name, else the path made absolute.
fn canonical(path: &Path) -> PathBuf {
    if let Ok(p) = path.canonicalize() {
        return p;
    }
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    match (parent.canonicalize(), path.file_name()) {
        (Ok(dir), Some(name)) => dir.join(name),
        _ => std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf()),
    }
}

#[cfg(unix)]
fn same_inode(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_inode(_: &Path, _: &Path) -> bool {
    false
}

/// `true` when `a` and `b` name the same file.
pub fn same_file(a: &Path, b: &Path) -> bool {
    canonical(a) == canonical(b) || same_inode(a, b)
}

/// Checks that no output is one of the inputs or another output. Each path comes with its role
/// as the user named it (`--input`, `--out`, `[flight] plan`, ...). The error names the output,
/// both roles and the other path.
pub fn check_distinct(inputs: &[(&str, &Path)], outputs: &[(&str, &Path)]) -> Result<(), CliError> {
    for (k, (role, out)) in outputs.iter().enumerate() {
        for (other_role, input) in inputs {
            if same_file(out, input) {
                return Err(CliError::new(format!(
                    "{}: {role} is the same file as {other_role} ({}); refusing to overwrite an input",
                    out.display(),
                    input.display()
                )));
            }
        }
        for (other_role, other) in &outputs[..k] {
            if same_file(out, other) {
                return Err(CliError::new(format!(
                    "{}: {role} is the same file as {other_role} ({}); each output needs its own file",
                    out.display(),
                    other.display()
                )));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_paths_links_and_relative_spellings_are_caught() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.csv");
        std::fs::write(&a, "x").unwrap();
        std::fs::create_dir(dir.path().join("sub")).unwrap();
        assert!(same_file(&a, &dir.path().join("sub").join("..").join("a.csv")));
        let hard = dir.path().join("hard.csv");
        std::fs::hard_link(&a, &hard).unwrap();
        assert!(same_file(&a, &hard));
        #[cfg(unix)]
        {
            let soft = dir.path().join("soft.csv");
            std::os::unix::fs::symlink(&a, &soft).unwrap();
            assert!(same_file(&soft, &a));
        }
        assert!(!same_file(&a, &dir.path().join("b.csv")));
        assert!(same_file(&dir.path().join("new.csv"), &dir.path().join("sub/../new.csv")));
    }

    #[test]
    fn the_error_names_both_roles() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.csv");
        std::fs::write(&a, "x").unwrap();
        let err = check_distinct(&[("--input", &a)], &[("--out", &a)]).unwrap_err();
        assert!(err.message.contains("--out is the same file as --input"), "{}", err.message);
        let b = dir.path().join("b.json");
        let err = check_distinct(&[], &[("--out", &b), ("--summary", &b)]).unwrap_err();
        assert!(err.message.contains("--summary is the same file as --out"), "{}", err.message);
        check_distinct(&[("--input", &a)], &[("--out", &b)]).unwrap();
    }
}
