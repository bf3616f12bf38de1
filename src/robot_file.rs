//! Opening a robot file of either kind, the one place that knows both
//! `model` and `xacro`: a URDF is parsed as it is; a xacro file (a `.xacro`
//! name, or the xacro namespace declared and used) is expanded first, and
//! every finding on it is located in the .xacro sources a user edits.

use std::path::Path;
use std::sync::Arc;

use crate::diagnostic::{Diagnostic, Rule};
use crate::model::{BuildOptions, Document, LoadError, Model, ModelError, Unreadable};
use crate::source::Source;
use crate::xacro::{self, Expansion, XacroOptions};
use crate::xml::{self, XmlLimits};

/// How to open a robot file: what the model builder needs, and the
/// arguments of a xacro input.
#[derive(Debug, Clone, Default)]
pub struct OpenOptions {
    /// The model builder's options (package resolution and its sandbox,
    /// which also bounds every file a xacro expansion opens).
    pub build: BuildOptions,
    /// `NAME:=VALUE` arguments for a xacro input.
    pub xacro_args: Vec<(String, String)>,
    /// `--no-env`: a xacro input may not read environment variables (also
    /// refused whenever the packages have a sandbox).
    pub no_env: bool,
}

impl OpenOptions {
    /// The expansion options of a xacro input: these arguments and
    /// packages (whose sandbox bounds every file it opens), each file
    /// within `max_file_size`.
    pub fn xacro(&self, max_file_size: u64) -> XacroOptions {
        XacroOptions {
            args: self.xacro_args.clone(),
            packages: self.build.packages.clone(),
            max_file_size,
            no_env: self.no_env || self.build.packages.sandbox().is_some(),
            ..XacroOptions::default()
        }
    }
}

/// A robot file that parsed: the URDF document, and for a xacro input the
/// expansion that made it.
#[derive(Debug, Clone)]
pub struct RobotFile {
    /// The URDF document (for a xacro input: of its expansion).
    pub doc: Document,
    /// For a xacro input: the expansion that made `doc.source` (its files
    /// and its source map); diagnostics are located in the .xacro files
    /// through [`RobotFile::relocate`].
    pub xacro: Option<Arc<Expansion>>,
}

impl From<Document> for RobotFile {
    fn from(doc: Document) -> Self {
        Self { doc, xacro: None }
    }
}

impl RobotFile {
    /// Reads and parses `path`; a xacro file is expanded first with the
    /// arguments and packages of `options`, and every file it opens is
    /// bounded by the packages' sandbox. A xacro file whose expansion is no
    /// robot (no `<robot>` root, or no `<link>`: a library of macros or
    /// properties) is [`LoadError::NotARobot`].
    pub fn open(path: &Path, max_file_size: u64, options: &OpenOptions) -> Result<Self, LoadError> {
        let source = Source::read(path, max_file_size)?;
        if xacro::is_xacro(path, source.text()) {
            let (expanded, expansion) =
                match expand_text(source.clone(), &options.xacro(max_file_size)) {
                    Ok(expanded) => expanded,
                    Err(u) => return read_unexpanded(path, source, u).map(Self::from),
                };
            let not_a_robot = |why: String| LoadError::NotARobot {
                path: path.to_path_buf(),
                why,
            };
            return match parse_expansion(expanded, expansion) {
                Ok(file) if file.doc.link_count() > 0 => Ok(file),
                Ok(_) => Err(not_a_robot(NO_LINK.to_string())),
                // Parsed again, so only where parsing failed.
                Err(u) => Err(match library_reason(&u.source) {
                    Some(why) => not_a_robot(why),
                    None => LoadError::Invalid(Box::new(u)),
                }),
            };
        }
        Ok(Document::parse(source)
            .map_err(|u| LoadError::Invalid(Box::new(u)))?
            .into())
    }

    /// Expands a xacro source and parses the result; every diagnostic is
    /// located in the xacro files.
    pub fn expand(source: Source, options: &XacroOptions) -> Result<Self, Unreadable> {
        let (expanded, expansion) = expand_text(source, options)?;
        parse_expansion(expanded, expansion)
    }

    /// `d` located where a user edits it: in the .xacro sources for an
    /// expanded document, as it is otherwise.
    pub fn relocate(&self, d: Diagnostic) -> Diagnostic {
        match &self.xacro {
            Some(x) => x.relocate(d),
            None => d,
        }
    }

    /// `d` in its one-line form, located where a user edits it.
    pub fn render_short(&self, d: &Diagnostic) -> String {
        self.relocate(d.clone()).render_short(&self.doc.source)
    }
}

/// A file xacro could not expand, read as the URDF it is when it is not
/// named `.xacro` and parses as one: urdfdom reads such a file, ignoring its
/// `<xacro:...>` elements (`xacro-not-expanded` reports each), so it loads
/// with why the expansion failed as a warning. Otherwise that failure.
fn read_unexpanded(path: &Path, source: Source, failed: Unreadable) -> Result<Document, LoadError> {
    let named_xacro = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("xacro"));
    let mut doc = match Document::parse(source) {
        Ok(doc) if !named_xacro => doc,
        _ => return Err(LoadError::Invalid(Box::new(failed))),
    };
    for mut d in failed.diagnostics {
        d.severity = crate::diagnostic::Severity::Warning;
        d.message = format!(
            "{}; read as plain URDF instead, as urdfdom reads it (it ignores xacro elements)",
            d.message
        );
        doc.findings.push(d);
    }
    Ok(doc)
}

/// The xacro step: the expanded text and its source map, or why the
/// expansion failed, located in the .xacro file.
fn expand_text(
    source: Source,
    options: &XacroOptions,
) -> Result<(Source, Arc<Expansion>), Unreadable> {
    let top = source.clone();
    match xacro::expand_source(source, options) {
        Ok((expanded, expansion)) => Ok((expanded, Arc::new(expansion))),
        Err(e) => {
            let mut d = Diagnostic::new(
                Rule::XacroNotExpanded,
                e.span(),
                format!("cannot expand this xacro file: {}", e.error.message),
            )
            .with_help("fix the xacro source; `urdf-tool xacro FILE` shows the expansion");
            d.notes = e.error.notes;
            d.file = e.source;
            Err(Unreadable {
                source: top,
                diagnostics: vec![d],
            })
        }
    }
}

/// Parses an expansion, locating its diagnostics in the .xacro files.
fn parse_expansion(expanded: Source, expansion: Arc<Expansion>) -> Result<RobotFile, Unreadable> {
    match Document::parse(expanded) {
        Ok(doc) => Ok(RobotFile {
            doc,
            xacro: Some(expansion),
        }),
        Err(u) => Err(Unreadable {
            diagnostics: u
                .diagnostics
                .into_iter()
                .map(|d| expansion.relocate(d))
                .collect(),
            source: u.source,
        }),
    }
}

/// Why an expansion with a `<robot>` root but no link is no robot.
const NO_LINK: &str =
    "its expansion has no <link>: it defines macros or properties for robot files to include";

/// Why an expansion is no robot, when it is none: its root is not
/// `<robot>`, or it has no `<link>` (a xacro file that only defines macros,
/// properties or arguments is included by robots, not one itself). Text
/// that is not XML is left to the parser's diagnostics.
fn library_reason(expanded: &Source) -> Option<String> {
    let tree = xml::parse(expanded, XmlLimits::default()).ok()?;
    let root = tree.root(expanded);
    if root.name() != "robot" {
        return Some(format!(
            "its root element is <{}>, not <robot>",
            root.name()
        ));
    }
    root.children_named("link")
        .next()
        .is_none()
        .then(|| NO_LINK.to_string())
}

/// Opens `path` ([`RobotFile::open`]) and builds its model; the builder's
/// diagnostics come back located where a user edits them.
pub fn load(
    path: &Path,
    max_file_size: u64,
    options: &OpenOptions,
) -> Result<(RobotFile, Model), ModelError> {
    let file = RobotFile::open(path, max_file_size, options)?;
    match Model::build(&file.doc, &options.build) {
        Ok(model) => Ok((file, model)),
        Err(diagnostics) => Err(ModelError::Build {
            diagnostics: diagnostics.into_iter().map(|d| file.relocate(d)).collect(),
            text: file.doc.source,
        }),
    }
}

/// Opens `path` and builds what can be built of its model, as `validate`
/// does ([`Model::build_lenient`]): the model, with what reading the file
/// found and the builder's errors, located in the document (print them
/// with [`RobotFile::render_short`]). Refused only where no model can be
/// built at all (no link, no root).
pub fn load_lenient(
    path: &Path,
    max_file_size: u64,
    options: &OpenOptions,
) -> Result<(RobotFile, Model, Vec<crate::diagnostic::Diagnostic>), ModelError> {
    let file = RobotFile::open(path, max_file_size, options)?;
    let (model, errors) = Model::build_lenient(&file.doc, &options.build);
    let findings: Vec<_> = file.doc.findings.iter().cloned().chain(errors).collect();
    match model {
        Some(model) => Ok((file, model, findings)),
        None => Err(ModelError::Build {
            diagnostics: findings.into_iter().map(|d| file.relocate(d)).collect(),
            text: file.doc.source,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path
    }

    #[test]
    fn a_urdf_opens_without_an_expansion() {
        let dir = tempfile::tempdir().unwrap();
        let path = write(
            dir.path(),
            "r.urdf",
            "<robot name=\"r\"><link name=\"a\"/></robot>",
        );
        let file = RobotFile::open(&path, 1 << 20, &OpenOptions::default()).unwrap();
        assert!(file.xacro.is_none());
        assert_eq!(file.doc.link_count(), 1);
    }

    #[test]
    fn a_xacro_file_is_expanded_with_its_arguments() {
        let dir = tempfile::tempdir().unwrap();
        let path = write(
            dir.path(),
            "r.urdf.xacro",
            "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\
             <xacro:arg name=\"n\" default=\"a\"/><link name=\"$(arg n)\"/></robot>",
        );
        let options = OpenOptions {
            xacro_args: vec![("n".into(), "base".into())],
            ..OpenOptions::default()
        };
        let (file, model) = load(&path, 1 << 20, &options).unwrap();
        assert!(file.xacro.is_some());
        assert_eq!(model.links[0].name, "base");
    }

    #[test]
    fn a_build_error_on_a_xacro_input_points_into_the_xacro_file() {
        let dir = tempfile::tempdir().unwrap();
        let text = "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n\
                    <link name=\"a\"/>\n<link name=\"a\"/>\n</robot>";
        let path = write(dir.path(), "r.urdf.xacro", text);
        let Err(ModelError::Build { diagnostics, .. }) =
            load(&path, 1 << 20, &OpenOptions::default())
        else {
            panic!("a duplicate link must not build");
        };
        let file = diagnostics[0]
            .file
            .as_ref()
            .expect("located in the .xacro file");
        assert_eq!(file.path(), path);
    }

    #[test]
    fn a_urdf_whose_xacro_calls_cannot_expand_is_read_as_urdfdom_reads_it() {
        let dir = tempfile::tempdir().unwrap();
        let text = "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n\
                    <link name=\"a\"/>\n<xacro:gazebo_bits name=\"a\"/>\n</robot>";
        let urdf = write(dir.path(), "r.urdf", text);
        let file = RobotFile::open(&urdf, 1 << 20, &OpenOptions::default()).unwrap();
        assert!(file.xacro.is_none());
        assert_eq!(file.doc.link_count(), 1);
        let [warning] = &file.doc.findings[..] else {
            panic!("one finding: {:?}", file.doc.findings);
        };
        assert_eq!(warning.severity, crate::diagnostic::Severity::Warning);
        assert!(
            warning.message.contains("gazebo_bits"),
            "{}",
            warning.message
        );
        // Named .xacro, the file is meant to be expanded: the failure stands.
        let xacro = write(dir.path(), "r.urdf.xacro", text);
        assert!(matches!(
            RobotFile::open(&xacro, 1 << 20, &OpenOptions::default()),
            Err(LoadError::Invalid(_))
        ));
    }
}
