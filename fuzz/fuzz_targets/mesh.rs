//! The mesh loaders: errors, never a panic or a huge allocation.
//!
//! COLLADA is fuzzed with `MESH_FUZZ_COLLADA=1`: mesh-loader 0.1.13 panics
//! on some COLLADA files (index out of bounds in collada/instance.rs, found
//! by this target, kept in fixtures/regressions/). urdf-tool contains that
//! panic with catch_unwind, which cannot work under the fuzzer's
//! panic=abort, so by default the target sticks to STL and OBJ.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use urdf_tool::mesh::TriMesh;

fuzz_target!(|data: &[u8]| {
    let Some((&kind, bytes)) = data.split_first() else { return };
    let formats: &[&str] = if std::env::var_os("MESH_FUZZ_COLLADA").is_some() {
        &["fuzz.stl", "fuzz.obj", "fuzz.dae"]
    } else {
        &["fuzz.stl", "fuzz.obj"]
    };
    let name = formats[kind as usize % formats.len()];
    if let Ok(mesh) = TriMesh::from_bytes(bytes, Path::new(name)) {
        let _ = mesh.is_closed();
        let _ = mesh.signed_volume(&nalgebra::Vector3::repeat(1.0));
    }
});
