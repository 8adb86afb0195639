//! Atomic outputs: a temporary file next to the target, renamed into place when complete.
//!
//! Only a regular file (or a path that does not exist yet) is replaced so. A target that is a
//! symbolic link, a device or a named pipe (`/dev/null`, `/dev/stdout`, a FIFO another program
//! reads) is written in place, through the link: a rename would put a regular file where the link
//! or the device was (run as root with `--out /dev/null`, it replaced the system's `/dev/null`).
//!
//! The temporary file of `dir/name.ext` is `dir/.name.ext.tmp<PID>.ext` (the extension repeated
//! so that writers choosing the format by extension, as the PNG encoder does, see the right one).
//! A process killed while writing leaves it behind; the next write of the same output, and
//! [`clean_leftover_temps`] over an output directory, remove every such file whose process is no
//! longer running.

use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::error::CliError;

/// One file an output set consists of: its name in the output directory and its size, as
/// recorded by the summary written last.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct OutputFile {
    /// File name, relative to the summary's directory.
    pub name: String,
    /// Size in bytes.
    pub bytes: u64,
}

impl OutputFile {
    /// The entry of `dir/name` as it is on disk now.
    pub fn of(dir: &Path, name: &str) -> Result<Self, CliError> {
        let path = dir.join(name);
        let meta = fs::metadata(&path)
            .map_err(|e| CliError::new(format!("{}: cannot read back: {e}", path.display())))?;
        Ok(Self { name: name.to_string(), bytes: meta.len() })
    }
}

/// The temporary file of `path` for this process.
fn temp_path(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "out".into());
    let pid = std::process::id();
    match path.extension() {
        Some(ext) => path.with_file_name(format!(".{name}.tmp{pid}.{}", ext.to_string_lossy())),
        None => path.with_file_name(format!(".{name}.tmp{pid}")),
    }
}

/// The process id of a temporary file's name, when it is one: `.<target>.tmp<PID>[.<ext>]`, for
/// the target `target` (any target when `None`).
fn temp_owner(file_name: &str, target: Option<&str>) -> Option<u32> {
    let rest = file_name.strip_prefix('.')?;
    let rest = match target {
        Some(t) => rest.strip_prefix(t)?.strip_prefix(".tmp")?,
        None => &rest[rest.rfind(".tmp")? + 4..],
    };
    let digits = rest.split('.').next()?;
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let ext = &rest[digits.len()..];
    if !(ext.is_empty() || (ext.len() > 1 && !ext[1..].contains('.'))) {
        return None;
    }
    digits.parse().ok()
}

/// `true` unless the process `pid` is known to be running (on Linux, through `/proc`; elsewhere
/// every other process's temporary file counts as left over).
fn is_left_over(pid: u32) -> bool {
    if pid == std::process::id() {
        return false;
    }
    let proc = Path::new("/proc");
    !(proc.is_dir() && proc.join(pid.to_string()).exists())
}

fn remove_temps(dir: &Path, target: Option<&str>) {
    let dir = if dir.as_os_str().is_empty() { Path::new(".") } else { dir };
    let Ok(entries) = fs::read_dir(dir) else { return };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(name) = name.to_str() else { continue };
        if temp_owner(name, target).is_some_and(is_left_over) {
            // Best effort: a file another process removed meanwhile is just as good.
            let _ = fs::remove_file(entry.path());
        }
    }
}

/// Removes every temporary file in `dir` that an interrupted run left behind.
pub fn clean_leftover_temps(dir: &Path) {
    remove_temps(dir, None);
}

/// Whether `path` is written in place rather than replaced: it exists and is a symbolic link or
/// anything but a regular file or a directory (a device, a named pipe, a socket). A directory is
/// left to the rename, which refuses it with an error.
fn written_in_place(path: &Path) -> bool {
    fs::symlink_metadata(path).is_ok_and(|m| {
        let t = m.file_type();
        t.is_symlink() || !(t.is_file() || t.is_dir())
    })
}

/// Replaces `path` by what `fill` writes to the temporary path it is given (any writer: a
/// buffered file, an image encoder), then renames it into place. On any error the temporary file
/// is removed and `path` is untouched. Leftover temporary files of `path` are removed first. A
/// symbolic link or a special file (`/dev/null`, a FIFO) is given to `fill` itself: written in
/// place, not atomically (the module's docs).
pub fn replace_atomically<T>(
    path: &Path,
    fill: impl FnOnce(&Path) -> Result<T, CliError>,
) -> Result<T, CliError> {
    if written_in_place(path) {
        return fill(path);
    }
    let target = path.file_name().map(|n| n.to_string_lossy().into_owned());
    if let Some(t) = &target {
        remove_temps(path.parent().unwrap_or(Path::new(".")), Some(t));
    }
    let tmp = temp_path(path);
    let result = fill(&tmp).and_then(|value| {
        fs::rename(&tmp, path)
            .map(|()| value)
            .map_err(|e| CliError::new(format!("{}: cannot write: {e}", path.display())))
    });
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// Writes `path` by calling `fill` on a buffered temp file next to it, then renaming it into
/// place ([`replace_atomically`]).
pub fn write_atomically(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), CliError> {
    replace_atomically(path, |tmp| {
        let fail = |e: std::io::Error| CliError::new(format!("{}: cannot write: {e}", path.display()));
        let file = fs::File::create(tmp).map_err(fail)?;
        let mut w = BufWriter::with_capacity(1 << 20, file);
        fill(&mut w).map_err(fail)?;
        w.flush().map_err(fail)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temp_names_are_recognised_and_nothing_else() {
        assert_eq!(temp_owner(".summary.json.tmp123.json", Some("summary.json")), Some(123));
        assert_eq!(temp_owner(".summary.json.tmp123.json", None), Some(123));
        assert_eq!(temp_owner(".estimates_a.csv.tmp9.csv", Some("estimates_a.csv")), Some(9));
        assert_eq!(temp_owner(".out.tmp77", Some("out")), Some(77));
        assert_eq!(temp_owner(".out.tmp77", None), Some(77));
        assert_eq!(temp_owner("summary.json", None), None);
        assert_eq!(temp_owner(".summary.json.tmp.json", None), None);
        assert_eq!(temp_owner(".a.csv.tmp12.csv", Some("b.csv")), None);
        assert_eq!(temp_owner(".bashrc", None), None);
        assert_eq!(temp_owner(".x.tmp12.a.b", None), None);
    }

    #[test]
    fn a_failed_write_leaves_the_target_and_no_temp() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.csv");
        fs::write(&path, "old").unwrap();
        let r = write_atomically(&path, |w| {
            w.write_all(b"new")?;
            Err(std::io::Error::other("disk full"))
        });
        assert!(r.unwrap_err().message.contains("disk full"));
        assert_eq!(fs::read_to_string(&path).unwrap(), "old");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[cfg(unix)]
    #[test]
    fn a_symbolic_link_is_written_through_and_kept() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("a.csv");
        let link = dir.path().join("link.csv");
        fs::write(&file, "old").unwrap();
        std::os::unix::fs::symlink(&file, &link).unwrap();
        write_atomically(&link, |w| w.write_all(b"new")).unwrap();
        assert!(fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
        assert_eq!(fs::read_to_string(&file).unwrap(), "new");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 2, "no temporary file left");
    }

    /// A named pipe stands for a device such as `/dev/null` (which a failing test must not
    /// replace): the reader gets the bytes and the pipe is still a pipe.
    #[cfg(target_os = "linux")]
    #[test]
    fn a_named_pipe_is_written_in_place_and_stays_a_pipe() {
        use std::os::unix::fs::FileTypeExt;
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("out.csv");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if !made.is_ok_and(|s| s.success()) {
            eprintln!("mkfifo unavailable: test skipped");
            return;
        }
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || fs::read_to_string(fifo).unwrap())
        };
        write_atomically(&fifo, |w| w.write_all(b"t_s,qw\n0,1\n")).unwrap();
        // (Checked before the join: a pipe replaced by a file leaves the reader waiting.)
        assert!(fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo(), "replaced by a file");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1, "no temporary file left");
        assert_eq!(reader.join().unwrap(), "t_s,qw\n0,1\n");
    }

    #[test]
    fn leftovers_of_dead_processes_are_removed_by_the_next_write() {
        let dir = tempfile::tempdir().unwrap();
        // PID 0 is never a user process.
        let leftover = dir.path().join(".a.csv.tmp0.csv");
        let other = dir.path().join(".b.csv.tmp0.csv");
        fs::write(&leftover, "half").unwrap();
        fs::write(&other, "half").unwrap();
        write_atomically(&dir.path().join("a.csv"), |w| w.write_all(b"new")).unwrap();
        assert!(!leftover.exists());
        assert!(other.exists(), "only the target's leftovers go on a single write");
        clean_leftover_temps(dir.path());
        assert!(!other.exists());
        assert_eq!(fs::read_to_string(dir.path().join("a.csv")).unwrap(), "new");
    }
}
