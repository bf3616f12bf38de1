//! The URDF loader: bytes -> source -> document -> model, never a panic.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use urdf_tool::model::{BuildOptions, Document, Model};
use urdf_tool::source::Source;

fuzz_target!(|data: &[u8]| {
    let Ok(source) = Source::from_bytes(Path::new("fuzz.urdf"), data.to_vec()) else { return };
    match Document::parse(source) {
        Ok(doc) => {
            let _ = Model::build(&doc, &BuildOptions::default());
        }
        Err(u) => {
            for d in &u.diagnostics {
                assert!(d.span.start <= data.len());
            }
        }
    }
});
