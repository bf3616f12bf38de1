//! fix: its output re-parses, and no safe fix is left undone.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use urdf_tool::fix::{FixRun, fix};
use urdf_tool::model::Document;
use urdf_tool::source::Source;

fuzz_target!(|data: &[u8]| {
    let Ok(source) = Source::from_bytes(Path::new("fuzz.urdf"), data.to_vec()) else { return };
    let run = FixRun { unsafe_fixes: true, ..FixRun::default() };
    let Ok(outcome) = fix(&source, &run) else { return };
    if outcome.applied.is_empty() {
        return;
    }
    let again = Document::parse(Source::new(Path::new("fuzz.urdf"), outcome.fixed.clone()));
    assert!(again.is_ok(), "fix produced a file that does not parse");
    let twice = fix(&Source::new(Path::new("fuzz.urdf"), outcome.fixed.clone()), &run).expect("re-fix");
    assert!(
        twice.applied.is_empty() || outcome.passes >= 8,
        "fixing the fixed file changed it again: {:?}",
        twice.applied
    );
});
