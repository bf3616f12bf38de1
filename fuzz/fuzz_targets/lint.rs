//! Every lint rule over whatever models arbitrary bytes build.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use urdf_tool::lint::{self, Context, FixOptions, LintOptions};
use urdf_tool::mesh::MeshCache;
use urdf_tool::model::{BuildOptions, Document, Model};
use urdf_tool::source::Source;

fuzz_target!(|data: &[u8]| {
    let Ok(source) = Source::from_bytes(Path::new("fuzz.urdf"), data.to_vec()) else { return };
    let Ok(doc) = Document::parse(source) else { return };
    let (model, errors) = match Model::build(&doc, &BuildOptions::default()) {
        Ok(m) => (Some(m), Vec::new()),
        Err(e) => (None, e),
    };
    let meshes = MeshCache::default();
    let fix = FixOptions::default();
    let ctx = Context { doc: &doc, model: model.as_ref(), meshes: &meshes, fix: &fix };
    for d in lint::check(&ctx, &errors, &LintOptions::default()) {
        assert!(d.span.end <= data.len());
    }
    if let Some(model) = &model {
        if let Ok(chain) = urdf_tool::kinematics::Chain::select(model, None, None) {
            let _ = chain.forward(&chain.midpoint());
        }
    }
});
