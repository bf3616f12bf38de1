//! What `urdf-tool.toml` may say, as serde reads it: every table and key,
//! unknown ones refused, each value with its span so errors are located.
//!
//! Checks only types; values are checked, and made into a
//! [`Config`](super::Config), in `file`.

use std::collections::BTreeMap;

use serde::Deserialize;
use toml::Spanned;

/// A list of strings, each with its span.
pub(super) type List = Spanned<Vec<Spanned<String>>>;

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub(super) struct RawConfig {
    pub(super) exclude: Option<List>,
    pub(super) lint: Option<RawLint>,
    pub(super) packages: Option<RawPackages>,
    pub(super) round_trip: Option<RawRoundTrip>,
    pub(super) xacro: Option<RawXacro>,
}

/// `[lint]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub(super) struct RawLint {
    pub(super) select: Option<List>,
    pub(super) extend_select: Option<List>,
    pub(super) ignore: Option<List>,
    pub(super) fail_on: Option<Spanned<String>>,
    pub(super) severity: Option<BTreeMap<Spanned<String>, Spanned<String>>>,
    pub(super) per_file_ignores: Option<BTreeMap<Spanned<String>, List>>,
}

/// `[packages]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub(super) struct RawPackages {
    pub(super) paths: Option<List>,
}

/// `[round-trip]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub(super) struct RawRoundTrip {
    pub(super) enabled: Option<Spanned<bool>>,
    pub(super) samples: Option<Spanned<usize>>,
    pub(super) seed: Option<Spanned<u64>>,
    pub(super) pos_tol: Option<Spanned<f64>>,
    pub(super) rot_tol: Option<Spanned<f64>>,
    pub(super) max_restarts: Option<Spanned<usize>>,
    pub(super) min_success: Option<Spanned<f64>>,
}

/// Xacro arguments: name -> a string, number or boolean (checked in `file`).
pub(super) type RawArgs = BTreeMap<Spanned<String>, Spanned<toml::Value>>;

/// `[xacro]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub(super) struct RawXacro {
    pub(super) args: Option<RawArgs>,
    pub(super) per_file_args: Option<BTreeMap<Spanned<String>, Spanned<RawArgs>>>,
}
