//! `mesh-not-found`: a mesh file that is not where the URI says.

use super::geometry_diagnostics;
use super::prelude::*;
use crate::packages::MeshResolution;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::MeshNotFound,
    summary: "A mesh URI resolves to a path where no file exists.",
    explanation: r#"Relative mesh paths are taken from the URDF's folder, `file://` URIs as
absolute paths, and `package://NAME/` from the package root (`--package-path`,
`ROS_PACKAGE_PATH`, `AMENT_PREFIX_PATH`). A missing file means the robot renders without
that part and, for collision meshes, collides with nothing there."#,
    example: r#"<mesh filename="meshes/forearm.STL"/>   <!-- the file is meshes/forearm.stl -->"#,
    check: Check::Model(check),
    fix: None,
};

fn check(ctx: &Context<'_>, model: &Model, out: &mut Vec<Diagnostic>) {
    geometry_diagnostics(
        ctx,
        model,
        out,
        |link, kind, _, resolution, _| match resolution {
            MeshResolution::NotFound(path) => Some((
                Rule::MeshNotFound,
                format!(
                    "{kind} mesh of link '{link}': no file at {}",
                    path.display()
                ),
                "check the file name (case matters) and the package root".to_string(),
            )),
            _ => None,
        },
    );
}
