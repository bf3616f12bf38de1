//! The mesh loaders (STL, OBJ, COLLADA): errors, never a panic or a huge allocation.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use urdf_tool::mesh::TriMesh;

fuzz_target!(|data: &[u8]| {
    let Some((&kind, bytes)) = data.split_first() else { return };
    let name = match kind % 3 {
        0 => "fuzz.stl",
        1 => "fuzz.obj",
        _ => "fuzz.dae",
    };
    if let Ok(mesh) = TriMesh::from_bytes(bytes, Path::new(name)) {
        let _ = mesh.is_closed();
        let _ = mesh.signed_volume(&nalgebra::Vector3::repeat(1.0));
    }
});
