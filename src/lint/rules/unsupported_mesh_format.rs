//! `unsupported-mesh-format`: a mesh urdf-tool cannot read.

use super::geometry_diagnostics;
use super::prelude::*;
use crate::mesh;
use crate::packages::MeshResolution;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::UnsupportedMeshFormat,
    summary: "A mesh is not STL, OBJ or COLLADA (or not a file URI), or cannot be parsed.",
    explanation: r#"urdf-tool reads STL (binary and ASCII), Wavefront OBJ and COLLADA `.dae`
meshes, upper-case extensions included. Other formats (`.3ds`, `.ply`, `.glb`) and remote URIs
(`http://`, `model://`) are skipped by its mesh checks, collision model and inertia fixes; a
file that does not parse as its format is reported with the parser's message. Convert the mesh
(e.g. with meshlab or trimesh) if those checks matter."#,
    example: r#"<mesh filename="meshes/base.ply"/>"#,
    check: Check::Model(check),
    fix: None,
};

fn check(ctx: &Context<'_>, model: &Model, out: &mut Vec<Diagnostic>) {
    geometry_diagnostics(
        ctx,
        model,
        out,
        |link, kind, uri, resolution, meshes| {
            match resolution {
        MeshResolution::UnsupportedUri(_) => Some((
            Rule::UnsupportedMeshFormat,
            format!("{kind} mesh of link '{link}': `{uri}` is not a local file URI"),
            "use a relative path, file:// or package:// URI".to_string(),
        )),
        MeshResolution::Found(_) if !mesh::is_supported(uri) => Some((
            Rule::UnsupportedMeshFormat,
            format!("{kind} mesh of link '{link}': `{uri}` is not STL, OBJ or COLLADA"),
            "convert it to STL, OBJ or DAE for urdf-tool's mesh checks".to_string(),
        )),
        MeshResolution::Found(path) => match meshes.get(path) {
            Some(Err(e)) => Some((
                Rule::UnsupportedMeshFormat,
                format!("{kind} mesh of link '{link}': {e}"),
                "re-export the mesh; the file is damaged or not in the format its extension says".to_string(),
            )),
            _ => None,
        },
        _ => None,
    }
        },
    );
}
