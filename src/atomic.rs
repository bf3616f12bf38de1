//! Writing files so that a reader never sees half a file and a failure
//! never damages what was there: a temporary file in the target's folder,
//! flushed to disk, then renamed over the target.
//!
//! Every file urdf-tool writes goes through here, so every writer behaves
//! the same: a new file gets the permissions the umask allows (as `>` in a
//! shell would give it), a replaced file keeps its mode, a symbolic link is
//! written through to the file it points at (the layout of a ROS
//! `--symlink-install` tree) and stays a link, and an interrupted run
//! (SIGINT, SIGTERM) leaves no temporary file behind. The path `-` is
//! standard output.

use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Temporary files being written, removed by [`remove_in_flight`] when the
/// process is interrupted before they are renamed.
static IN_FLIGHT: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Removes every temporary file still being written; called from the
/// interrupt handler just before the process exits, so an interrupted run
/// leaves nothing behind. A temporary file is created while the list is
/// locked, and this keeps the lock to the end: no file can appear between
/// the list being emptied and the exit.
pub fn remove_in_flight() {
    let mut files = IN_FLIGHT.lock().unwrap_or_else(|e| e.into_inner());
    for f in files.drain(..) {
        let _ = std::fs::remove_file(f);
    }
    // Held until the process exits (a writer still starting waits there).
    std::mem::forget(files);
}

/// Takes a temporary file off the list (renamed, or removed by its drop).
fn untrack(path: &Path) {
    if let Ok(mut v) = IN_FLIGHT.lock() {
        v.retain(|p| p != path);
    }
}

/// The file a write to `path` must replace: `path` itself, or, through
/// any chain of symbolic links, the file the last link names (which need
/// not exist yet).
pub fn write_target(path: &Path) -> io::Result<PathBuf> {
    let mut target = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&target) {
            Ok(meta) if meta.file_type().is_symlink() => {
                let next = std::fs::read_link(&target)?;
                target = match target.parent() {
                    Some(dir) if next.is_relative() => dir.join(next),
                    _ => next,
                };
            }
            _ => return Ok(target),
        }
    }
    Err(io::Error::other(format!(
        "{}: too many levels of symbolic links",
        path.display()
    )))
}

/// A file being written that replaces its target only on
/// [`AtomicFile::commit`]; dropped without a commit, it leaves the target
/// as it was and removes its temporary file. The path `-` is standard
/// output (written as it comes, as every Unix tool does).
pub struct AtomicFile {
    target: PathBuf,
    temporary: PathBuf,
    writer: Option<Sink>,
}

enum Sink {
    Temporary(BufWriter<tempfile::NamedTempFile>),
    Stdout(BufWriter<io::Stdout>),
}

impl AtomicFile {
    /// Starts writing `path` (through symbolic links); `-` writes standard
    /// output.
    pub fn create(path: &Path) -> io::Result<Self> {
        if path.as_os_str() == "-" {
            return Ok(Self {
                target: path.to_path_buf(),
                temporary: PathBuf::new(),
                writer: Some(Sink::Stdout(BufWriter::with_capacity(
                    1 << 16,
                    io::stdout(),
                ))),
            });
        }
        let target = write_target(path)?;
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let mut builder = tempfile::Builder::new();
        let prefix = format!(
            ".{}.",
            target
                .file_name()
                .and_then(|n| n.to_str())
                .unwrap_or("urdf-tool")
        );
        builder.prefix(&prefix).suffix(".tmp");
        #[cfg(unix)]
        {
            // tempfile creates 0600; ask for what a new file gets (the
            // kernel applies the umask), and keep a replaced file's mode.
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(&target).map_or(0o666, |m| m.permissions().mode());
            builder.permissions(std::fs::Permissions::from_mode(mode & 0o7777));
        }
        // Created and listed under the lock, so an interrupt never sees a
        // temporary file that is not yet listed.
        let (file, temporary) = {
            let mut in_flight = IN_FLIGHT.lock().unwrap_or_else(|e| e.into_inner());
            let file = builder.tempfile_in(dir)?;
            let temporary = file.path().to_path_buf();
            in_flight.push(temporary.clone());
            (file, temporary)
        };
        Ok(Self {
            target,
            temporary,
            writer: Some(Sink::Temporary(BufWriter::with_capacity(1 << 16, file))),
        })
    }

    /// Flushes, syncs to disk and renames over the target. On failure the
    /// temporary file is removed and the target left as it was.
    pub fn commit(mut self) -> io::Result<()> {
        let writer = match self.writer.take() {
            None => return Ok(()),
            Some(Sink::Stdout(mut out)) => return out.flush(),
            Some(Sink::Temporary(writer)) => writer,
        };
        let result = (|| {
            let file = writer.into_inner().map_err(|e| e.into_error())?;
            file.as_file().sync_all()?;
            if let Ok(meta) = std::fs::metadata(&self.target) {
                // Permissions given at creation are masked by the umask.
                std::fs::set_permissions(file.path(), meta.permissions())?;
            }
            file.persist(&self.target).map_err(|e| e.error)
        })();
        untrack(&self.temporary);
        result?;
        // The rename itself is durable once the folder is synced; not every
        // platform can open a folder for that, so this part is best effort.
        let dir = match self.target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        if let Ok(d) = std::fs::File::open(dir) {
            let _ = d.sync_all();
        }
        Ok(())
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match &mut self.writer {
            Some(Sink::Temporary(w)) => w.write(buf),
            Some(Sink::Stdout(w)) => w.write(buf),
            None => Err(io::Error::other("file already committed")),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match &mut self.writer {
            Some(Sink::Temporary(w)) => w.flush(),
            Some(Sink::Stdout(w)) => w.flush(),
            None => Ok(()),
        }
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if let Some(Sink::Temporary(_)) = self.writer.take() {
            // The NamedTempFile removes itself; stop tracking it.
            untrack(&self.temporary);
        }
    }
}

/// Writes `bytes` to `path` atomically (see the module documentation).
pub fn write(path: &Path, bytes: &[u8]) -> io::Result<()> {
    write_with(path, |f| f.write_all(bytes))
}

/// Like [`write()`], with the content produced by `fill` (which may fail, in
/// which case the target is untouched and the temporary file removed).
pub fn write_with(
    path: &Path,
    fill: impl FnOnce(&mut AtomicFile) -> io::Result<()>,
) -> io::Result<()> {
    let mut file = AtomicFile::create(path)?;
    fill(&mut file)?;
    file.commit()
}

/// A [`write_set`] that failed: which path, why, and how many of the
/// targets before it were already renamed (0 unless the failure came in
/// the final renames).
#[derive(Debug)]
pub struct SetError {
    /// The path that could not be written.
    pub path: PathBuf,
    /// Why.
    pub error: io::Error,
    /// Targets already in place when it failed.
    pub written: usize,
}

/// Writes every `(path, bytes)` atomically and as a set: each goes to its
/// temporary file and is synced first, and only when all are on disk are
/// they renamed over their targets, in order. A failure before that point
/// (a full disk, an unwritable folder) leaves every target as it was.
pub fn write_set(files: &[(&Path, &[u8])]) -> Result<(), SetError> {
    fn failed(path: &Path, written: usize) -> impl FnOnce(io::Error) -> SetError + '_ {
        move |error| SetError {
            path: path.to_path_buf(),
            error,
            written,
        }
    }
    let mut ready = Vec::with_capacity(files.len());
    for &(path, bytes) in files {
        let mut file = AtomicFile::create(path).map_err(failed(path, 0))?;
        file.write_all(bytes).map_err(failed(path, 0))?;
        file.flush().map_err(failed(path, 0))?;
        if let Some(Sink::Temporary(w)) = &file.writer {
            w.get_ref().as_file().sync_all().map_err(failed(path, 0))?;
        }
        ready.push((path, file));
    }
    for (written, (path, file)) in ready.into_iter().enumerate() {
        file.commit().map_err(failed(path, written))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_set_with_one_unwritable_path_writes_none() {
        let dir = tempfile::tempdir().unwrap();
        let first = dir.path().join("a.urdf");
        std::fs::write(&first, "old").unwrap();
        let missing = dir.path().join("no/such/folder/map.json");
        let err = write_set(&[(&first, b"new"), (&missing, b"{}")]).unwrap_err();
        assert_eq!(err.path, missing);
        assert_eq!(err.written, 0);
        assert_eq!(std::fs::read_to_string(&first).unwrap(), "old");
        assert_eq!(only_file(dir.path()), ["a.urdf"]);
        write_set(&[(&first, b"new"), (&dir.path().join("m.json"), b"{}")]).unwrap();
        assert_eq!(std::fs::read_to_string(&first).unwrap(), "new");
    }

    fn only_file(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn replaces_content_and_a_failing_writer_leaves_the_original() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("robot.urdf");
        std::fs::write(&path, "old").unwrap();
        write(&path, b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new");
        let err = write_with(&path, |f| {
            f.write_all(b"partial")?;
            Err(std::io::Error::other("disk full"))
        });
        assert!(err.is_err());
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new");
        // No temporary file is left behind, and an uncommitted file drops its own.
        assert_eq!(only_file(dir.path()), ["robot.urdf"]);
        let mut f = AtomicFile::create(&dir.path().join("other.csv")).unwrap();
        f.write_all(b"x").unwrap();
        drop(f);
        assert_eq!(only_file(dir.path()), ["robot.urdf"]);
        // Other tests write files of their own meanwhile: only this
        // test's folder must have left the list.
        let in_flight = IN_FLIGHT.lock().unwrap();
        assert!(
            in_flight.iter().all(|p| !p.starts_with(dir.path())),
            "{in_flight:?}"
        );
    }

    #[cfg(unix)]
    #[test]
    fn new_files_follow_the_umask_and_replaced_files_keep_their_mode() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        // What a plain create gives under this process's umask.
        let probe = dir.path().join("probe");
        std::fs::File::create(&probe).unwrap();
        let umasked = std::fs::metadata(&probe).unwrap().permissions().mode() & 0o777;
        let new = dir.path().join("new.json");
        write(&new, b"{}").unwrap();
        assert_eq!(
            std::fs::metadata(&new).unwrap().permissions().mode() & 0o777,
            umasked
        );
        let kept = dir.path().join("kept.urdf");
        std::fs::write(&kept, "old").unwrap();
        std::fs::set_permissions(&kept, std::fs::Permissions::from_mode(0o640)).unwrap();
        write(&kept, b"new").unwrap();
        assert_eq!(
            std::fs::metadata(&kept).unwrap().permissions().mode() & 0o777,
            0o640
        );
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_is_written_through_and_stays_a_link() {
        let dir = tempfile::tempdir().unwrap();
        let real_dir = dir.path().join("src/pkg/urdf");
        std::fs::create_dir_all(&real_dir).unwrap();
        let real = real_dir.join("robot.urdf");
        std::fs::write(&real, "old").unwrap();
        let install = dir.path().join("install/share/pkg/urdf");
        std::fs::create_dir_all(&install).unwrap();
        let link = install.join("robot.urdf");
        // A relative link, as colcon --symlink-install makes them absolute
        // or relative; both resolve the same way.
        std::os::unix::fs::symlink("../../../../src/pkg/urdf/robot.urdf", &link).unwrap();
        write(&link, b"new").unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read_to_string(&real).unwrap(), "new");
        assert_eq!(only_file(&install), ["robot.urdf"]);
        assert_eq!(only_file(&real_dir), ["robot.urdf"]);
    }
}
