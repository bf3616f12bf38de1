//! The one table of rules, in code order.

use super::RuleSpec;
use super::rules::*;
use crate::diagnostic::Rule;

/// Every rule's spec, in code order.
pub static REGISTRY: &[&RuleSpec] = &[
    &xml_syntax::SPEC,
    &malformed_value::SPEC,
    &unknown_joint_type::SPEC,
    &non_finite_value::SPEC,
    &undefined_link::SPEC,
    &duplicate_name::SPEC,
    &multiple_roots::SPEC,
    &multiple_parents::SPEC,
    &floating_or_planar_joint::SPEC,
    &xacro_not_expanded::SPEC,
    &missing_element::SPEC,
    &texture_without_filename::SPEC,
    &invalid_urdf_version::SPEC,
    &duplicate_material::SPEC,
    &whitespace_in_number::SPEC,
    &missing_inertial::SPEC,
    &non_positive_mass::SPEC,
    &inertia_not_positive_definite::SPEC,
    &inertia_triangle_inequality::SPEC,
    &tiny_inertia::SPEC,
    &inertia_implausible::SPEC,
    &missing_joint_limit::SPEC,
    &joint_limit_inverted::SPEC,
    &non_positive_effort::SPEC,
    &non_positive_velocity::SPEC,
    &zero_joint_axis::SPEC,
    &non_unit_joint_axis::SPEC,
    &zero_configuration_outside_limits::SPEC,
    &continuous_joint_with_limits::SPEC,
    &empty_joint_range::SPEC,
    &implausible_joint_range::SPEC,
    &mimic_unknown_joint::SPEC,
    &mimic_zero_multiplier::SPEC,
    &mimic_cycle::SPEC,
    &mimic_range_inconsistent::SPEC,
    &mesh_not_found::SPEC,
    &unresolved_package::SPEC,
    &unsupported_mesh_format::SPEC,
    &mesh_scale_suspicious::SPEC,
    &missing_collision::SPEC,
    &mesh_outside_root::SPEC,
    &malformed_package_uri::SPEC,
    &ik_round_trip::SPEC,
    &unused_suppression::SPEC,
];

/// The spec of `rule`.
pub fn spec(rule: Rule) -> &'static RuleSpec {
    REGISTRY
        .iter()
        .copied()
        .find(|s| s.rule == rule)
        .unwrap_or(REGISTRY[0])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_rule_has_exactly_one_spec_in_code_order() {
        let rules: Vec<Rule> = REGISTRY.iter().map(|s| s.rule).collect();
        assert_eq!(rules, Rule::ALL);
        for s in REGISTRY {
            assert!(!s.summary.is_empty() && !s.explanation.is_empty() && !s.example.is_empty());
        }
    }
}
