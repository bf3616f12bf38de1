//! `unresolved-package`: a `package://` URI whose package is not found.

use super::geometry_diagnostics;
use super::prelude::*;
use crate::model::MeshResolution;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::UnresolvedPackage,
    summary: "A package://NAME/ mesh URI names a ROS package that is not on the search path.",
    explanation: r#"`package://NAME/path` is resolved through the root folder of ROS package NAME
(the folder whose `package.xml` has `<name>NAME</name>`). urdf-tool looks in each
`--package-path DIR` (DIR itself or the folders in it), then `ROS_PACKAGE_PATH`, then
`AMENT_PREFIX_PATH/share/NAME`. Pass the folder that holds the package with `--package-path`."#,
    example: r#"<mesh filename="package://ur_description/meshes/ur5e/collision/base.stl"/>"#,
    check: Check::Model(check),
    fix: None,
};

fn check(ctx: &Context<'_>, model: &Model, out: &mut Vec<Diagnostic>) {
    geometry_diagnostics(
        ctx,
        model,
        out,
        |link, kind, _, resolution, _| match resolution {
            MeshResolution::UnresolvedPackage(name) => Some((
                Rule::UnresolvedPackage,
                format!("{kind} mesh of link '{link}': package '{name}' was not found"),
                format!(
                    "pass --package-path with the folder holding '{name}' (or set ROS_PACKAGE_PATH)"
                ),
            )),
            _ => None,
        },
    );
}
