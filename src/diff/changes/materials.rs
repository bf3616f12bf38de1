//! A visual's material as compared: the colour and texture it resolves to,
//! its own or the named top-level `<material>`'s.

use super::Value;

/// A visual's resolved colour (rgba) and texture file.
pub(super) type Material = (Option<[f64; 4]>, Option<String>);

/// What a visual's `<material>` resolves to against the robot's top-level
/// `materials`; None when it has neither colour nor texture.
pub(super) fn resolve(
    materials: &[urdf_rs::Material],
    material: &Option<urdf_rs::Material>,
) -> Option<Material> {
    material
        .as_ref()
        .map(|m| {
            let named = materials
                .iter()
                .find(|d| d.name == m.name && !m.name.is_empty());
            let color = m
                .color
                .as_ref()
                .or(named.and_then(|d| d.color.as_ref()))
                .map(|c| c.rgba.0);
            let texture = m
                .texture
                .as_ref()
                .or(named.and_then(|d| d.texture.as_ref()))
                .map(|t| t.filename.clone());
            (color, texture)
        })
        .filter(|(color, texture)| color.is_some() || texture.is_some())
}

/// A resolved material as shown in a change: `rgba r g b a, texture file`.
pub(super) fn describe(material: &Option<Material>) -> Value {
    match material {
        None => Value::Absent,
        Some((color, texture)) => {
            let mut parts = Vec::new();
            if let Some(c) = color {
                parts.push(format!("rgba {}", Value::Numbers(c.to_vec(), "")));
            }
            if let Some(t) = texture {
                parts.push(format!("texture {t}"));
            }
            Value::Text(parts.join(", "))
        }
    }
}
