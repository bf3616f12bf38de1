//! `texture-without-filename`: a `<texture>` that names no image.

use super::prelude::*;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::TextureWithoutFilename,
    summary: "A <texture> element has no filename: it textures nothing.",
    explanation: r#"`<texture filename="..."/>` inside a `<material>` names an image to map
onto the visual. Without `filename` the element means nothing: urdfdom (and so ROS and
Pinocchio) read the material as having no texture, while urdf-rs refuses the whole file.
urdf-tool reads it as urdfdom does and reports it, since exporters that write an empty
`<texture/>` (iCub's, Romeo's) usually meant a colour. Remove the element or name the image."#,
    example: r#"<material name="metal">
  <texture/>
  <color rgba="0.5 0.5 0.5 1"/>
</material>"#,
    check: Check::Document(check),
    fix: None,
};

fn check(ctx: &Context<'_>, out: &mut Vec<Diagnostic>) {
    ctx.doc.root().walk(&mut |material| {
        if material.name() != "material" {
            return;
        }
        for e in material.children_named("texture") {
            if e.attr("filename").is_some() {
                continue;
            }
            out.push(
                Diagnostic::new(
                    Rule::TextureWithoutFilename,
                    e.name_range(),
                    "<texture> has no `filename`: the material has no texture",
                )
                .with_help(
                    "remove the <texture/> element, or name the image with filename=\"...\"",
                ),
            );
        }
    });
}
