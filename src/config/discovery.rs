//! Which `urdf-tool.toml` governs a file: the nearest one from the file's
//! folder up to the repository root (the first folder holding `.git`), one
//! named file, or none; each folder and file looked at once per run.
//!
//! Does not parse a file (that is [`Config::read`]) nor merge settings
//! (that is `resolve`).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use super::file::Config;
use super::paths::{absolute, display_path};
use crate::diagnostic::LocatedError;

/// The configuration file's name.
pub const FILE_NAME: &str = "urdf-tool.toml";

/// Which configuration applies.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub enum Choice {
    /// The nearest `urdf-tool.toml` from each input's folder up to the
    /// repository root.
    #[default]
    Discover,
    /// This file, for every input (`--config FILE`).
    File(PathBuf),
    /// None (`--isolated`).
    Isolated,
}

/// Finds and parses configuration files, each folder and file once.
#[derive(Debug, Default)]
pub struct Configs {
    choice: Choice,
    /// Folder -> the configuration that governs it (discovery).
    by_folder: Mutex<HashMap<PathBuf, Option<Arc<Config>>>>,
    /// The named file, parsed once.
    named: Mutex<Option<Arc<Config>>>,
}

impl Configs {
    /// Finds configurations as `choice` says; nothing is read until asked for.
    pub fn new(choice: Choice) -> Self {
        Self {
            choice,
            ..Self::default()
        }
    }

    /// The configuration that governs the input file `path`, if any.
    pub fn for_file(&self, path: &Path) -> Result<Option<Arc<Config>>, LocatedError> {
        let folder = absolute(path)
            .parent()
            .map_or_else(|| PathBuf::from("/"), Path::to_path_buf);
        self.for_folder(&folder)
    }

    /// The configuration that governs the files of `folder`.
    pub fn for_folder(&self, folder: &Path) -> Result<Option<Arc<Config>>, LocatedError> {
        match &self.choice {
            Choice::Isolated => Ok(None),
            Choice::File(file) => {
                let mut named = self.named.lock().unwrap_or_else(|e| e.into_inner());
                if let Some(c) = named.as_ref() {
                    return Ok(Some(c.clone()));
                }
                let c = Arc::new(Config::read(file)?);
                *named = Some(c.clone());
                Ok(Some(c))
            }
            Choice::Discover => self.discover(&absolute(folder)),
        }
    }

    fn discover(&self, folder: &Path) -> Result<Option<Arc<Config>>, LocatedError> {
        if let Some(found) = self.cached(folder) {
            return Ok(found);
        }
        // Walk up, remembering the folders passed, so each is looked at once.
        let mut passed = Vec::new();
        let mut dir = Some(folder);
        let mut found = None;
        while let Some(d) = dir {
            if let Some(cached) = self.cached(d) {
                found = cached;
                break;
            }
            passed.push(d.to_path_buf());
            let candidate = d.join(FILE_NAME);
            if candidate.is_file() {
                found = Some(Arc::new(Config::read(&display_path(&candidate))?));
                break;
            }
            if d.join(".git").exists() {
                break;
            }
            dir = d.parent();
        }
        let mut map = self.by_folder.lock().unwrap_or_else(|e| e.into_inner());
        for d in passed {
            map.insert(d, found.clone());
        }
        Ok(found)
    }

    fn cached(&self, folder: &Path) -> Option<Option<Arc<Config>>> {
        self.by_folder
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .get(folder)
            .cloned()
    }
}
