//! `mesh-outside-root`: a mesh URI that leaves the package or the repository.

use std::path::{Path, PathBuf};

use super::geometry_diagnostics;
use super::prelude::*;
use crate::packages::MeshResolution;
use crate::packages::normalize;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::MeshOutsideRoot,
    summary: "A mesh URI climbs out of its package or repository, or is an absolute file:// path.",
    explanation: r#"A robot description should carry its meshes: relative paths that stay inside
the repository (the nearest folder above the URDF holding `.git` or `package.xml`, else the
URDF's own folder) or `package://` URIs that stay inside their package. `../../..` paths and
absolute `file://` URIs work on one machine only, and in CI they can make a tool read files a
pull request should not reach. With `--sandbox DIR` such meshes are not read at all."#,
    example: r#"<mesh filename="../../../../home/alice/cad/base.stl"/>"#,
    check: Check::Model(check),
    fix: None,
};

/// The folder a relative mesh path must stay in.
fn repository_root(urdf_dir: &Path) -> PathBuf {
    let mut dir = Some(urdf_dir);
    while let Some(d) = dir {
        if d.join(".git").exists() || d.join("package.xml").is_file() {
            return d.to_path_buf();
        }
        dir = d.parent();
    }
    urdf_dir.to_path_buf()
}

fn check(ctx: &Context<'_>, model: &Model, out: &mut Vec<Diagnostic>) {
    let urdf_dir = model
        .path
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    let urdf_dir = normalize(&std::path::absolute(&urdf_dir).unwrap_or(urdf_dir));
    let root = repository_root(&urdf_dir);
    geometry_diagnostics(ctx, model, out, |link, kind, uri, resolution, _| {
        let what = format!("{kind} mesh of link '{link}'");
        if let MeshResolution::OutsideSandbox(path) = resolution {
            return Some((
                Rule::MeshOutsideRoot,
                format!("{what}: {} is outside --sandbox and was not read", path.display()),
                "keep meshes inside the repository and refer to them by relative or package:// URIs".into(),
            ));
        }
        if uri.starts_with("file://") {
            return Some((
                Rule::MeshOutsideRoot,
                format!("{what}: `{uri}` is an absolute path on one machine"),
                "refer to the mesh by a path relative to the URDF or a package:// URI".into(),
            ));
        }
        if let Some(rest) = uri.strip_prefix("package://") {
            let rel = rest.split_once('/').map_or("", |(_, r)| r);
            return normalize(Path::new(rel)).starts_with("..").then(|| {
                (
                    Rule::MeshOutsideRoot,
                    format!("{what}: `{uri}` climbs out of its package"),
                    "keep the mesh inside the package it names".into(),
                )
            });
        }
        if uri.contains("://") {
            return None;
        }
        let target = normalize(&urdf_dir.join(uri));
        (!target.starts_with(&root)).then(|| {
            (
                Rule::MeshOutsideRoot,
                format!("{what}: `{uri}` leads out of the repository (the folder above the URDF holding .git or package.xml)"),
                "keep meshes inside the repository and refer to them by relative or package:// URIs".into(),
            )
        })
    });
}
