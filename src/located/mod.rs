//! Input files other than the URDF (scenes, waypoints, joint limits, ACMs,
//! templates, measurements), read with their positions.
//!
//! Owns parsing JSON,
//! YAML and TOML from a [`Source`] with the parser's error placed at
//! `file:line:column`, tables of named numbers (CSV, JSON lines, and the
//! JSON documents our commands write: [`read_records`]), and the SHA-256
//! that reproducibility blocks print.
//! What the files mean is the readers' business (`collision::scene`,
//! `plan::input`, ...).

mod records;

use std::path::Path;

use serde::de::DeserializeOwned;
use sha2::{Digest, Sha256};

use crate::diagnostic::LocatedError;
use crate::source::Source;

pub use records::{Record, read_records};

/// Reads `path` as UTF-8 text; `-` reads standard input.
pub fn read(path: &Path) -> Result<Source, LocatedError> {
    let bytes = if path.as_os_str() == "-" {
        let mut b = Vec::new();
        std::io::Read::read_to_end(&mut std::io::stdin(), &mut b)
            .map_err(|e| LocatedError::file(path, format!("cannot read standard input: {e}")))?;
        b
    } else {
        std::fs::read(path).map_err(|e| LocatedError::file(path, format!("cannot read: {e}")))?
    };
    Source::from_bytes(path, bytes).map_err(|e| LocatedError::file(path, e.to_string()))
}

/// The text formats input files come in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// JSON (serde_json).
    Json,
    /// YAML (also the fallback for text without a known extension that does
    /// not start with `{` or `[`).
    Yaml,
    /// TOML.
    Toml,
}

impl Format {
    /// By extension (`.json`, `.yaml`/`.yml`, `.toml`), else JSON when the
    /// text starts with `{` or `[`, else YAML (a superset of JSON's common
    /// forms, and what ROS configuration files are).
    pub fn of(source: &Source) -> Format {
        let ext = source
            .path()
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("json") => Format::Json,
            Some("toml") => Format::Toml,
            Some("yaml" | "yml") => Format::Yaml,
            _ if source.text().trim_start().starts_with(['{', '[']) => Format::Json,
            _ => Format::Yaml,
        }
    }
}

/// Parses `source` as [`Format::of`] says, into `T`; a parse or type error
/// is placed where the parser found it.
pub fn parse<T: DeserializeOwned>(source: &Source) -> Result<T, LocatedError> {
    parse_as(source, Format::of(source))
}

/// Parses `source` as `format`, into `T`.
pub fn parse_as<T: DeserializeOwned>(source: &Source, format: Format) -> Result<T, LocatedError> {
    let text = source.text();
    match format {
        Format::Json => serde_json::from_str(text).map_err(|e| {
            LocatedError::at_line(
                source,
                e.line().max(1),
                e.column().max(1),
                strip_position(&e.to_string()),
            )
        }),
        Format::Yaml => serde_norway::from_str(text).map_err(|e| {
            let (line, column) = e.location().map_or((1, 1), |l| (l.line(), l.column()));
            LocatedError::at_line(source, line, column, strip_position(&e.to_string()))
        }),
        Format::Toml => toml::from_str(text).map_err(|e| {
            let offset = e.span().map_or(0, |s| s.start);
            LocatedError::at(source, offset, e.message().trim_end())
        }),
    }
}

/// A parser's message without the ` at line L column C` it appends (the
/// position is printed in front instead), and with a long quoted value
/// (serde quotes a whole document read as one string) cut short.
fn strip_position(message: &str) -> String {
    let message = match message.rfind(" at line ") {
        Some(i) => &message[..i],
        None => message,
    };
    const QUOTED: usize = 60;
    match (message.find('"'), message.rfind('"')) {
        (Some(open), Some(close)) if close > open + 1 + QUOTED => {
            let inner = &message[open + 1..close];
            let cut = inner
                .char_indices()
                .nth(QUOTED)
                .map_or(inner.len(), |(i, _)| i);
            format!(
                "{}\"{}...\"{}",
                &message[..open],
                &inner[..cut],
                &message[close + 1..]
            )
        }
        _ => message.to_string(),
    }
}

/// Lowercase hexadecimal SHA-256 of `bytes`.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use std::fmt::Write;
    Sha256::digest(bytes)
        .iter()
        .fold(String::with_capacity(64), |mut s, b| {
            let _ = write!(s, "{b:02x}");
            s
        })
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_long_quoted_value_in_a_parser_message_is_cut_short() {
        let long = "x".repeat(500);
        let m = super::strip_position(&format!(
            "invalid type: string \"{long}\", expected struct RawScene at line 1 column 1"
        ));
        assert_eq!(
            m,
            format!(
                "invalid type: string \"{}...\", expected struct RawScene",
                "x".repeat(60)
            )
        );
        assert_eq!(
            super::strip_position("unknown field `a` at line 2 column 3"),
            "unknown field `a`"
        );
    }

    use super::*;

    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Thing {
        size: [f64; 3],
    }

    fn source(name: &str, text: &str) -> Source {
        Source::new(Path::new(name), text.to_string())
    }

    #[test]
    fn errors_of_each_format_are_placed_where_the_parser_found_them() {
        let e = parse::<Thing>(&source("a.json", "{\n  \"size\": [1, 2]\n}")).unwrap_err();
        assert_eq!(e.place(), "a.json:2:16");
        assert!(e.message.contains("expected an array of length 3"), "{e}");
        assert!(!e.message.contains(" at line "), "{e}");
        let e = parse::<Thing>(&source("a.yaml", "size: [1, 2, 3]\ncolour: red\n")).unwrap_err();
        assert_eq!(e.place(), "a.yaml:2:1");
        assert!(e.message.contains("unknown field `colour`"), "{e}");
        let e = parse::<Thing>(&source("a.toml", "size = [1, 2, 3]\nsize = 2\n")).unwrap_err();
        assert!(e.place().starts_with("a.toml:2:"), "{e}");
        assert_eq!(
            e.to_string(),
            format!("{}: error: {}", e.place(), e.message)
        );
        // No extension: JSON by its first character, else YAML.
        assert_eq!(Format::of(&source("x", " {")), Format::Json);
        assert_eq!(Format::of(&source("x", "a: 1")), Format::Yaml);
    }

    #[test]
    fn sha256_of_the_empty_string() {
        assert_eq!(
            sha256_hex(b""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"
        );
    }
}
