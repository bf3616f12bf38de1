//! Reading files as they are at a git revision, by running the `git`
//! binary (no git library: three plumbing commands do the job, and every
//! machine that has a repository has git).
//!
//! Owns finding the repository of a path, resolving a revision to a commit,
//! and reading many blobs in one `git cat-file --batch` process. It knows
//! nothing about URDF.

use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Component, Path, PathBuf};
use std::process::{Command, Stdio};

/// Why git could not give us what we asked for.
#[derive(Debug, thiserror::Error)]
pub enum GitError {
    /// The git binary could not be started.
    #[error("cannot run git ({0}); `git:REV:PATH` and --git need the git binary on PATH")]
    NotRunnable(#[source] std::io::Error),
    /// The folder is not in a git working tree.
    #[error("{dir} is not inside a git repository ({message})")]
    NotARepository {
        /// The folder asked about.
        dir: PathBuf,
        /// git's first line of stderr.
        message: String,
    },
    /// The revision does not resolve to a commit.
    #[error("`{rev}` is not a revision of the repository at {repo} ({message})")]
    UnknownRevision {
        /// The revision as given.
        rev: String,
        /// The repository's top folder.
        repo: PathBuf,
        /// git's first line of stderr.
        message: String,
    },
    /// The path lies outside the repository's working tree.
    #[error("{path} is outside the repository at {repo}")]
    OutsideRepository {
        /// The path as given.
        path: PathBuf,
        /// The repository's top folder.
        repo: PathBuf,
    },
    /// Any other git command failed.
    #[error("`{command}` failed: {message}")]
    Failed {
        /// The command line run.
        command: String,
        /// git's first line of stderr.
        message: String,
    },
}

/// A git repository's working tree.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Repo {
    /// The top folder of the working tree (as git prints it: canonical).
    pub toplevel: PathBuf,
}

/// What `git cat-file` found at `COMMIT:PATH`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Blob {
    /// The file's bytes at that commit.
    Content(Vec<u8>),
    /// No file there (missing, or a folder).
    Missing,
    /// The path leaves the repository through a symbolic link: the file is
    /// not versioned.
    OutsideTree,
    /// The commit has the file but its content is not in the object store:
    /// why (a blob a partial clone did not fetch, a Git LFS pointer).
    NotInStore(&'static str),
}

/// What git stores in place of a file kept by Git LFS starts so.
const LFS_POINTER: &[u8] = b"version https://git-lfs.github.com/spec/v1\n";

/// A git command run in `dir` that never fetches: a partial clone's missing
/// blob is answered as missing, not fetched from its remote.
fn git(dir: &Path) -> Command {
    let mut command = Command::new("git");
    command.arg("-C").arg(dir).env("GIT_NO_LAZY_FETCH", "1");
    command
}

fn run(dir: &Path, args: &[&str]) -> Result<std::process::Output, GitError> {
    git(dir)
        .args(args)
        .stdin(Stdio::null())
        .output()
        .map_err(GitError::NotRunnable)
}

fn first_line(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes)
        .lines()
        .find(|l| !l.trim().is_empty())
        .unwrap_or("no message")
        .trim()
        .to_string()
}

/// `path` made absolute against the current folder, `.` and `..` removed
/// lexically.
fn absolute(path: &Path) -> PathBuf {
    let abs = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir()
            .map(|d| d.join(path))
            .unwrap_or_else(|_| path.to_path_buf())
    };
    crate::packages::normalize(&abs)
}

/// The real path of `path`: its deepest existing ancestor canonicalised,
/// the rest appended (a file deleted from the working tree still maps).
fn real_path(path: &Path) -> PathBuf {
    let abs = absolute(path);
    let mut rest = Vec::new();
    let mut base = abs.as_path();
    loop {
        if let Ok(real) = base.canonicalize() {
            return rest.iter().rev().fold(real, |p, c| p.join(c));
        }
        match (base.parent(), base.file_name()) {
            (Some(parent), Some(name)) => {
                rest.push(name.to_os_string());
                base = parent;
            }
            _ => return abs,
        }
    }
}

impl Repo {
    /// The repository whose working tree holds `path` (a file or folder,
    /// which need not exist).
    pub fn discover(path: &Path) -> Result<Self, GitError> {
        let real = real_path(path);
        let mut dir = real.as_path();
        while !dir.is_dir() {
            dir = dir.parent().unwrap_or(Path::new("/"));
        }
        let out = run(dir, &["rev-parse", "--show-toplevel"])?;
        if !out.status.success() {
            return Err(GitError::NotARepository {
                dir: dir.to_path_buf(),
                message: first_line(&out.stderr),
            });
        }
        let top = String::from_utf8_lossy(&out.stdout).trim().to_string();
        Ok(Self {
            toplevel: PathBuf::from(top),
        })
    }

    /// The full commit id of `rev`.
    pub fn commit(&self, rev: &str) -> Result<String, GitError> {
        let spec = format!("{rev}^{{commit}}");
        let out = run(&self.toplevel, &["rev-parse", "--verify", "--quiet", &spec])?;
        let id = String::from_utf8_lossy(&out.stdout).trim().to_string();
        if !out.status.success() || id.is_empty() {
            return Err(GitError::UnknownRevision {
                rev: rev.to_string(),
                repo: self.toplevel.clone(),
                message: if out.stderr.is_empty() {
                    "git rev-parse found no such commit".to_string()
                } else {
                    first_line(&out.stderr)
                },
            });
        }
        Ok(id)
    }

    /// `path` (relative to the current folder or absolute) relative to the
    /// top of the working tree, with `/` separators, as git names files.
    pub fn path_in_repo(&self, path: &Path) -> Result<String, GitError> {
        let real = real_path(path);
        let outside = || GitError::OutsideRepository {
            path: path.to_path_buf(),
            repo: self.toplevel.clone(),
        };
        let rel = real.strip_prefix(&self.toplevel).map_err(|_| outside())?;
        let mut parts = Vec::new();
        for c in rel.components() {
            match c {
                Component::Normal(s) => parts.push(s.to_str().ok_or_else(outside)?.to_string()),
                _ => return Err(outside()),
            }
        }
        Ok(parts.join("/"))
    }

    /// Every file of `commit` as (path relative to the top, size in bytes;
    /// None when its content is not in the object store).
    pub fn list(&self, commit: &str) -> Result<Vec<(String, Option<u64>)>, GitError> {
        let out = run(&self.toplevel, &["ls-tree", "-r", "-l", "-z", commit])?;
        if !out.status.success() {
            return Err(GitError::Failed {
                command: format!("git ls-tree -r -l {commit}"),
                message: first_line(&out.stderr),
            });
        }
        // "<mode> <type> <object> <size>\t<path>\0"
        Ok(out
            .stdout
            .split(|&b| b == 0)
            .filter_map(|entry| {
                let entry = std::str::from_utf8(entry).ok()?;
                let (meta, path) = entry.split_once('\t')?;
                let fields: Vec<&str> = meta.split_whitespace().collect();
                match fields.as_slice() {
                    // git prints the size of a blob it does not have as `BAD`.
                    [_, "blob", _, size] => Some((path.to_string(), size.parse().ok())),
                    _ => None,
                }
            })
            .collect())
    }

    /// Reads the files `paths` (relative to the top, `/` separators) at
    /// `commit`, in one `git cat-file --batch` process. Files above
    /// `max_size` bytes are an error. Nothing is fetched: a file whose
    /// content is missing from the object store, or is a Git LFS pointer,
    /// is [`Blob::NotInStore`].
    pub fn read(
        &self,
        commit: &str,
        paths: &[String],
        max_size: u64,
    ) -> Result<Vec<Blob>, GitError> {
        let command = "git cat-file --batch --follow-symlinks";
        let failed = |message: String| GitError::Failed {
            command: command.to_string(),
            message,
        };
        if paths.is_empty() {
            return Ok(Vec::new());
        }
        if let Some(p) = paths.iter().find(|p| p.contains('\n')) {
            return Err(failed(format!("a file name holds a line break: {p:?}")));
        }
        let mut child = git(&self.toplevel)
            .args(["cat-file", "--batch", "--follow-symlinks"])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(GitError::NotRunnable)?;
        let requests: String = paths.iter().map(|p| format!("{commit}:{p}\n")).collect();
        let mut stdin = child
            .stdin
            .take()
            .ok_or_else(|| failed("no stdin".into()))?;
        // Written from a thread: git answers as it reads, and a full pipe
        // either way would otherwise stall both processes.
        let writer = std::thread::spawn(move || stdin.write_all(requests.as_bytes()));
        let stdout = child
            .stdout
            .take()
            .ok_or_else(|| failed("no stdout".into()))?;
        let mut reader = BufReader::new(stdout);
        let mut blobs = Vec::with_capacity(paths.len());
        let mut header = String::new();
        for path in paths {
            header.clear();
            reader
                .read_line(&mut header)
                .map_err(|e| failed(e.to_string()))?;
            let line = header.trim_end_matches('\n');
            let fields: Vec<&str> = line.split(' ').collect();
            let unexpected = || failed(format!("unexpected answer `{line}`"));
            let size = |field: Option<&&str>| -> Result<u64, GitError> {
                field.and_then(|s| s.parse().ok()).ok_or_else(unexpected)
            };
            let blob = if line.ends_with(" missing") || line.ends_with(" ambiguous") {
                Blob::Missing
            } else {
                match fields.as_slice() {
                    // The link target follows; the file is outside the tree.
                    ["symlink", n] => {
                        skip(&mut reader, size(Some(n))?).map_err(|e| failed(e.to_string()))?;
                        Blob::OutsideTree
                    }
                    ["dangling" | "loop" | "notdir", n] => {
                        skip(&mut reader, size(Some(n))?).map_err(|e| failed(e.to_string()))?;
                        Blob::Missing
                    }
                    [_, "blob", n] => {
                        let n = size(Some(n))?;
                        if n > max_size {
                            let _ = child.kill();
                            return Err(failed(format!(
                                "{path} at {commit} is {n} bytes, above the limit of {max_size} bytes (raise it with --max-file-size)"
                            )));
                        }
                        let mut bytes = vec![0u8; n as usize + 1];
                        reader
                            .read_exact(&mut bytes)
                            .map_err(|e| failed(e.to_string()))?;
                        bytes.pop();
                        if bytes.starts_with(LFS_POINTER) {
                            Blob::NotInStore("a Git LFS pointer")
                        } else {
                            Blob::Content(bytes)
                        }
                    }
                    // A folder or a submodule: not a file.
                    [_, _, n] => {
                        skip(&mut reader, size(Some(n))?).map_err(|e| failed(e.to_string()))?;
                        Blob::Missing
                    }
                    _ => {
                        let _ = child.kill();
                        return Err(unexpected());
                    }
                }
            };
            blobs.push(blob);
        }
        let _ = writer.join();
        let output = child
            .wait_with_output()
            .map_err(|e| failed(e.to_string()))?;
        if !output.status.success() {
            return Err(failed(first_line(&output.stderr)));
        }
        self.not_in_store(commit, paths, &mut blobs)?;
        Ok(blobs)
    }

    /// Turns the missing `blobs` whose path the commit's tree has into
    /// [`Blob::NotInStore`] (`ls-tree` reads trees only).
    fn not_in_store(
        &self,
        commit: &str,
        paths: &[String],
        blobs: &mut [Blob],
    ) -> Result<(), GitError> {
        let missing: Vec<&str> = paths
            .iter()
            .zip(blobs.iter())
            .filter(|(_, b)| **b == Blob::Missing)
            .map(|(p, _)| p.as_str())
            .collect();
        let mut in_tree = std::collections::HashSet::new();
        // A bounded command line per call.
        for chunk in missing.chunks(1000) {
            let mut args = vec!["--literal-pathspecs", "ls-tree", "-z", commit, "--"];
            args.extend(chunk);
            let out = run(&self.toplevel, &args)?;
            if !out.status.success() {
                return Err(GitError::Failed {
                    command: format!("git ls-tree {commit}"),
                    message: first_line(&out.stderr),
                });
            }
            // "<mode> <type> <object>\t<path>\0"
            for entry in out.stdout.split(|&b| b == 0) {
                if let Ok(entry) = std::str::from_utf8(entry)
                    && let Some((meta, path)) = entry.split_once('\t')
                    && let [mode, "blob", _] = meta.split(' ').collect::<Vec<_>>()[..]
                    // A symbolic link that leads nowhere is missing.
                    && mode != "120000"
                {
                    in_tree.insert(path.to_string());
                }
            }
        }
        for (path, blob) in paths.iter().zip(blobs.iter_mut()) {
            if *blob == Blob::Missing && in_tree.contains(path) {
                *blob = Blob::NotInStore("a blob this clone has not fetched");
            }
        }
        Ok(())
    }
}

/// Reads past `n` bytes and the newline after them.
fn skip(reader: &mut impl Read, n: u64) -> std::io::Result<()> {
    std::io::copy(&mut reader.take(n + 1), &mut std::io::sink()).map(|_| ())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn git(dir: &Path, args: &[&str]) {
        let out = Command::new("git")
            .arg("-C")
            .arg(dir)
            .args(["-c", "user.name=t", "-c", "user.email=t@example.com"])
            .args(args)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }

    #[test]
    fn reads_blobs_at_a_commit_and_says_what_is_missing() {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path();
        git(root, &["init", "-q"]);
        std::fs::create_dir_all(root.join("a")).unwrap();
        std::fs::write(root.join("a/x.txt"), "old\n").unwrap();
        std::fs::write(root.join("big.bin"), vec![7u8; 70_000]).unwrap();
        #[cfg(unix)]
        std::os::unix::fs::symlink("/etc", root.join("outside")).unwrap();
        git(root, &["add", "."]);
        git(root, &["commit", "-qm", "one"]);
        std::fs::write(root.join("a/x.txt"), "new\n").unwrap();

        let repo = Repo::discover(&root.join("a/x.txt")).unwrap();
        let commit = repo.commit("HEAD").unwrap();
        assert_eq!(commit.len(), 40);
        assert_eq!(repo.path_in_repo(&root.join("a/x.txt")).unwrap(), "a/x.txt");
        assert_eq!(
            repo.path_in_repo(&root.join("a/../gone/y.txt")).unwrap(),
            "gone/y.txt"
        );
        let paths: Vec<String> = ["a/x.txt", "nope.txt", "a", "big.bin", "outside/hosts"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let blobs = repo.read(&commit, &paths, u64::MAX).unwrap();
        assert_eq!(blobs[0], Blob::Content(b"old\n".to_vec()));
        assert_eq!(blobs[1], Blob::Missing);
        assert_eq!(blobs[2], Blob::Missing);
        assert_eq!(blobs[3], Blob::Content(vec![7u8; 70_000]));
        #[cfg(unix)]
        assert_eq!(blobs[4], Blob::OutsideTree);
        let listed = repo.list(&commit).unwrap();
        assert!(
            listed.contains(&("a/x.txt".to_string(), Some(4))),
            "{listed:?}"
        );
        assert!(listed.contains(&("big.bin".to_string(), Some(70_000))));
        assert!(matches!(
            repo.commit("no-such-branch"),
            Err(GitError::UnknownRevision { .. })
        ));
        assert!(repo.read(&commit, &paths[3..4], 100).is_err());

        // Content the object store does not have: a blob gone from it (as
        // in a partial clone) and a Git LFS pointer.
        std::fs::write(root.join("gone.stl"), "solid gone\n").unwrap();
        std::fs::write(
            root.join("lfs.stl"),
            "version https://git-lfs.github.com/spec/v1\noid sha256:4d7a\nsize 12345\n",
        )
        .unwrap();
        git(root, &["add", "gone.stl", "lfs.stl"]);
        git(root, &["commit", "-qm", "two"]);
        let commit = repo.commit("HEAD").unwrap();
        let out = Command::new("git")
            .arg("-C")
            .arg(root)
            .args(["rev-parse", "HEAD:gone.stl"])
            .output()
            .unwrap();
        let oid = String::from_utf8(out.stdout).unwrap().trim().to_string();
        std::fs::remove_file(root.join(".git/objects").join(&oid[..2]).join(&oid[2..])).unwrap();
        let paths: Vec<String> = ["gone.stl", "lfs.stl", "nope.stl"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        assert_eq!(
            repo.read(&commit, &paths, u64::MAX).unwrap(),
            vec![
                Blob::NotInStore("a blob this clone has not fetched"),
                Blob::NotInStore("a Git LFS pointer"),
                Blob::Missing
            ]
        );
        assert!(
            repo.list(&commit)
                .unwrap()
                .contains(&("gone.stl".to_string(), None))
        );
        let elsewhere = tempfile::tempdir().unwrap();
        assert!(matches!(
            Repo::discover(elsewhere.path()),
            Err(GitError::NotARepository { .. })
        ));
    }
}
