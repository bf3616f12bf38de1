//! The one table of rule codes, names and default severities.
//!
//! Every diagnostic the tool emits, from the loader or from a lint rule,
//! names one of these. Codes are stable: a code is never reused for another
//! defect. The explanation and the check of each rule live in
//! `lint/rules/<name>.rs`. It lives beside [`Diagnostic`](super::Diagnostic)
//! because the loader (`model`) and the rules (`lint`) both emit these codes.

use std::fmt;

/// How serious a finding is, least to most (the order `fail-on` compares).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// Worth knowing; not a defect.
    Info,
    /// Probably a defect.
    Warning,
    /// A defect.
    Error,
}

impl Severity {
    /// The lowercase name: `info`, `warning` or `error`.
    pub fn as_str(self) -> &'static str {
        match self {
            Severity::Info => "info",
            Severity::Warning => "warning",
            Severity::Error => "error",
        }
    }
}

impl fmt::Display for Severity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

macro_rules! rules {
    ($($variant:ident = $code:literal, $name:literal, $severity:ident;)*) => {
        /// A rule, by its stable code.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub enum Rule {
            $(#[doc = concat!("`", $code, "` `", $name, "`.")] $variant,)*
        }

        impl Rule {
            /// Every rule, in code order.
            pub const ALL: &'static [Rule] = &[$(Rule::$variant,)*];

            /// The stable code, e.g. `U101`.
            pub fn code(self) -> &'static str {
                match self {
                    $(Rule::$variant => $code,)*
                }
            }

            /// The kebab-case name describing the defect, e.g. `missing-inertial`.
            pub fn name(self) -> &'static str {
                match self {
                    $(Rule::$variant => $name,)*
                }
            }

            /// The severity its findings get unless the configuration overrides it.
            pub fn default_severity(self) -> Severity {
                match self {
                    $(Rule::$variant => Severity::$severity,)*
                }
            }
        }
    };
}

rules! {
    XmlSyntax = "U001", "xml-syntax", Error;
    MalformedValue = "U002", "malformed-value", Error;
    UnknownJointType = "U003", "unknown-joint-type", Error;
    NonFiniteValue = "U004", "non-finite-value", Error;
    UndefinedLink = "U005", "undefined-link", Error;
    DuplicateName = "U006", "duplicate-name", Error;
    MultipleRoots = "U007", "multiple-roots", Error;
    MultipleParents = "U008", "multiple-parents", Error;
    FloatingOrPlanarJoint = "U009", "floating-or-planar-joint", Warning;
    XacroNotExpanded = "U010", "xacro-not-expanded", Error;
    MissingElement = "U011", "missing-element", Error;
    TextureWithoutFilename = "U012", "texture-without-filename", Info;
    InvalidUrdfVersion = "U013", "invalid-urdf-version", Error;
    DuplicateMaterial = "U014", "duplicate-material", Error;
    WhitespaceInNumber = "U015", "whitespace-in-number", Error;
    MissingInertial = "U101", "missing-inertial", Error;
    NonPositiveMass = "U102", "non-positive-mass", Error;
    InertiaNotPositiveDefinite = "U103", "inertia-not-positive-definite", Error;
    InertiaTriangleInequality = "U104", "inertia-triangle-inequality", Error;
    TinyInertia = "U105", "tiny-inertia", Warning;
    InertiaImplausible = "U106", "inertia-implausible", Warning;
    MissingJointLimit = "U201", "missing-joint-limit", Error;
    JointLimitInverted = "U202", "joint-limit-inverted", Error;
    NonPositiveEffort = "U203", "non-positive-effort", Error;
    NonPositiveVelocity = "U204", "non-positive-velocity", Warning;
    ZeroJointAxis = "U205", "zero-joint-axis", Error;
    NonUnitJointAxis = "U206", "non-unit-joint-axis", Warning;
    ZeroConfigurationOutsideLimits = "U207", "zero-configuration-outside-limits", Warning;
    ContinuousJointWithLimits = "U208", "continuous-joint-with-limits", Info;
    EmptyJointRange = "U209", "empty-joint-range", Warning;
    ImplausibleJointRange = "U210", "implausible-joint-range", Warning;
    MimicUnknownJoint = "U301", "mimic-unknown-joint", Error;
    MimicZeroMultiplier = "U302", "mimic-zero-multiplier", Error;
    MimicCycle = "U303", "mimic-cycle", Error;
    MimicRangeInconsistent = "U304", "mimic-range-inconsistent", Warning;
    MeshNotFound = "U401", "mesh-not-found", Error;
    UnresolvedPackage = "U402", "unresolved-package", Error;
    UnsupportedMeshFormat = "U403", "unsupported-mesh-format", Warning;
    MeshScaleSuspicious = "U404", "mesh-scale-suspicious", Warning;
    MissingCollision = "U405", "missing-collision", Warning;
    MeshOutsideRoot = "U406", "mesh-outside-root", Warning;
    MalformedPackageUri = "U407", "malformed-package-uri", Warning;
    IkRoundTrip = "U501", "ik-round-trip", Error;
    UnusedSuppression = "U901", "unused-suppression", Info;
}

impl Rule {
    /// Looks a rule up by code (`U101`, case-insensitive) or name.
    pub fn from_code_or_name(s: &str) -> Option<Rule> {
        Rule::ALL
            .iter()
            .copied()
            .find(|r| r.code().eq_ignore_ascii_case(s) || r.name() == s)
    }
}

impl fmt::Display for Rule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}", self.code(), self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn codes_and_names_are_unique() {
        let codes: HashSet<_> = Rule::ALL.iter().map(|r| r.code()).collect();
        let names: HashSet<_> = Rule::ALL.iter().map(|r| r.name()).collect();
        assert_eq!(codes.len(), Rule::ALL.len());
        assert_eq!(names.len(), Rule::ALL.len());
        for r in Rule::ALL {
            assert_eq!(Rule::from_code_or_name(r.code()), Some(*r));
            assert_eq!(Rule::from_code_or_name(r.name()), Some(*r));
        }
    }
}
