//! How configuration spells paths: absolute without resolving symbolic
//! links, and relative to the working folder in messages.

use std::path::{Path, PathBuf};

/// `path` made absolute against the working folder (no symbolic link is
/// resolved, so a path stays as the user sees it).
pub(super) fn absolute(path: &Path) -> PathBuf {
    let p = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    // `a/./b` and `a/../b` as the user means them.
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            std::path::Component::CurDir => {}
            std::path::Component::ParentDir => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}

/// `path` relative to the working folder when it lies below it, so
/// messages print `robots/urdf-tool.toml:3:1` rather than an absolute path.
pub(super) fn display_path(path: &Path) -> PathBuf {
    let Ok(cwd) = std::env::current_dir() else {
        return path.to_path_buf();
    };
    match path.strip_prefix(&cwd) {
        Ok(rel) if !rel.as_os_str().is_empty() => rel.to_path_buf(),
        _ => path.to_path_buf(),
    }
}
