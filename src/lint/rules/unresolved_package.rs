//! `unresolved-package`: a `package://` URI whose package is not found.

use super::geometry_diagnostics;
use super::prelude::*;
use crate::packages::MeshResolution;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::UnresolvedPackage,
    summary: "A package://NAME/ mesh URI names a ROS package that is not on the search path.",
    explanation: r#"`package://NAME/path` is resolved through the root folder of ROS package NAME,
found as ROS 2, ROS 1 and Pinocchio find it, in this order:

1. ROS 2: `PREFIX/share/NAME` where `PREFIX/share/ament_index/resource_index/packages/NAME`
   exists, for the `--package-path` folders that are install prefixes, then
   `AMENT_PREFIX_PATH`, then the prefixes above the URDF.
2. ROS 1: the folder whose `package.xml` says `<name>NAME</name>`, under the
   `--package-path` folders and `ROS_PACKAGE_PATH` (recursively), then the package that
   encloses the URDF (the first folder above it with a `package.xml`).
3. Pinocchio: a folder named NAME in a `--package-path` folder, a `ROS_PACKAGE_PATH` entry
   or `PREFIX/share`, then above the URDF or beside a folder above it, up to the
   repository root.

The finding says where it looked. Pass the folder that holds the package (or the install
prefix) with `--package-path`, or check the package name in the URI."#,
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
            MeshResolution::UnresolvedPackage { name, searched } => Some((
                Rule::UnresolvedPackage,
                format!("{kind} mesh of link '{link}': package '{name}' was not found"),
                format!("{searched}; pass --package-path with the folder holding '{name}'"),
            )),
            _ => None,
        },
    );
}
