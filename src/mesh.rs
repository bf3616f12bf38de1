//! Triangle meshes read from STL, OBJ and COLLADA files (through the
//! `mesh-loader` crate), with the few measures the checks need: bounding box,
//! closedness and enclosed volume.
//!
//! Owns mesh loading and its failure modes (unreadable, unparsable, empty,
//! non-finite vertices, indices out of range); never panics on a bad file.
//! It knows nothing of URDF frames: callers apply origins and scales.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::Vector3;
use rayon::prelude::*;

/// Mesh formats we read, by file extension (any case).
pub const SUPPORTED_EXTENSIONS: &[&str] = &["stl", "obj", "dae"];

/// Whether `path` ends in one of [`SUPPORTED_EXTENSIONS`] (any case).
pub fn is_supported(path: &str) -> bool {
    Path::new(path)
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| {
            SUPPORTED_EXTENSIONS
                .iter()
                .any(|s| s.eq_ignore_ascii_case(e))
        })
}

/// Why a mesh file gives no usable mesh.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    /// The file could not be read, or its parser failed (the reason).
    #[error("cannot read or parse the mesh: {0}")]
    Unreadable(String),
    /// The file holds no triangles.
    #[error("the mesh has no triangles")]
    Empty,
    /// A vertex coordinate is NaN or infinite.
    #[error("the mesh has non-finite vertex coordinates")]
    NonFinite,
    /// A triangle's vertex index (first) is not below the vertex count
    /// (second).
    #[error("a triangle refers to vertex {0}, beyond the {1} vertices")]
    BadIndex(u32, usize),
    /// The file's size (first) is above [`MAX_MESH_FILE_SIZE`] (second),
    /// bytes.
    #[error("the file is {0} bytes, above the mesh size limit of {1} bytes")]
    TooLarge(u64, u64),
    /// A COLLADA `count="N"` (first) that cannot fit in the file's size
    /// (second, bytes); refused before parsing.
    #[error(
        "the file declares {0} array elements in {1} bytes of text: refusing to allocate for it"
    )]
    ImplausibleCount(u64, usize),
    /// A binary STL's declared triangle count (first) needs more bytes than
    /// the file has (second).
    #[error(
        "binary STL declares {0} triangles, which need {needed} bytes, but the file has {1} bytes (truncated or damaged)", needed = 84 + 50 * u128::from(*.0)
    )]
    TruncatedStl(u32, usize),
}

/// Whether `path` names an STL file (by extension, any case).
fn is_stl(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("stl"))
}

/// The bytes of an STL file as its parser should see them. A binary STL is
/// told from an ASCII one by the size rule `84 + 50 n` (n the triangle count
/// at bytes 80..84), not by its first bytes: binary files whose 80-byte
/// header begins with `solid` are common (SolidWorks writes them), and the
/// parser would read them as ASCII. Such a header is blanked in a copy. A
/// binary file too short for the count it declares is refused; bytes after
/// the last triangle are dropped.
fn stl_bytes(bytes: &[u8]) -> Result<std::borrow::Cow<'_, [u8]>, MeshError> {
    use std::borrow::Cow;
    let declared = bytes
        .get(80..84)
        .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]));
    let starts_solid = bytes.trim_ascii_start().starts_with(b"solid");
    match declared {
        Some(n) if 84 + 50 * u128::from(n) == bytes.len() as u128 => {
            if starts_solid {
                let mut copy = bytes.to_vec();
                copy[..80].fill(b' ');
                Ok(Cow::Owned(copy))
            } else {
                Ok(Cow::Borrowed(bytes))
            }
        }
        _ if starts_solid => Ok(Cow::Borrowed(bytes)),
        Some(n) if 84 + 50 * u128::from(n) > bytes.len() as u128 => {
            Err(MeshError::TruncatedStl(n, bytes.len()))
        }
        // Bytes past the last triangle are ignored, as Assimp ignores them.
        Some(n) => Ok(Cow::Borrowed(&bytes[..84 + 50 * n as usize])),
        None => Err(MeshError::Unreadable(format!(
            "{} bytes is too short for an STL file (a binary STL has at least 84)",
            bytes.len()
        ))),
    }
}

thread_local! {
    static PARSING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Whether this thread is inside the mesh parser: a panic hook uses it to
/// stay quiet about a parser panic that [`TriMesh::from_bytes`] turns into
/// an error.
pub fn parsing_mesh() -> bool {
    PARSING.with(|p| p.get())
}

/// Mesh files above this size are refused (256 MiB).
pub const MAX_MESH_FILE_SIZE: u64 = 256 * 1024 * 1024;

/// COLLADA arrays declare their length (`count="N"`) and parsers allocate
/// for it up front; a count that cannot fit in the file is refused before
/// any parser sees it.
fn check_declared_counts(bytes: &[u8]) -> Result<(), MeshError> {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return Ok(()); // binary formats size their buffers from the data
    };
    if !text.trim_start().starts_with('<') {
        return Ok(());
    }
    let mut rest = text;
    while let Some(i) = rest.find("count=") {
        rest = &rest[i + 6..];
        let digits: String = rest
            .trim_start_matches(['"', '\''])
            .chars()
            .take_while(|c| c.is_ascii_digit())
            .collect();
        // Every declared element needs at least one byte of text; so does
        // every element a parser would multiply it into (strides <= 16).
        match digits.parse::<u64>() {
            Ok(n) if n.saturating_mul(2) <= bytes.len() as u64 => {}
            Ok(n) => return Err(MeshError::ImplausibleCount(n, bytes.len())),
            Err(_) if digits.is_empty() => {}
            Err(_) => return Err(MeshError::ImplausibleCount(u64::MAX, bytes.len())),
        }
    }
    Ok(())
}

/// A triangle soup in the mesh file's own units and frame.
#[derive(Debug, Clone)]
pub struct TriMesh {
    /// Vertex positions, in the file's own units and frame (no URDF scale).
    pub vertices: Vec<Vector3<f64>>,
    /// Triangles as indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
}

impl TriMesh {
    /// Reads every mesh of the file into one.
    pub fn load(path: &Path) -> Result<Self, MeshError> {
        let size = std::fs::metadata(path)
            .map_err(|e| MeshError::Unreadable(e.to_string()))?
            .len();
        if size > MAX_MESH_FILE_SIZE {
            return Err(MeshError::TooLarge(size, MAX_MESH_FILE_SIZE));
        }
        let bytes = std::fs::read(path).map_err(|e| MeshError::Unreadable(e.to_string()))?;
        Self::from_bytes(&bytes, path)
    }

    /// Parses the bytes of a mesh file; `path` chooses the format by its
    /// extension (the size limit is [`TriMesh::load`]'s, not applied here).
    pub fn from_bytes(bytes: &[u8], path: &Path) -> Result<Self, MeshError> {
        let bytes = if is_stl(path) {
            stl_bytes(bytes)?
        } else {
            std::borrow::Cow::Borrowed(bytes)
        };
        let bytes = &bytes[..];
        check_declared_counts(bytes)?;
        let loader = mesh_loader::Loader::default().merge_meshes(true);
        // mesh-loader returns errors for the inputs we have seen; a panic on
        // some other malformed input must still not take the tool down.
        PARSING.with(|p| p.set(true));
        let parsed = std::panic::catch_unwind(|| loader.load_from_slice(bytes, path));
        PARSING.with(|p| p.set(false));
        let scene = parsed
            .map_err(|_| {
                MeshError::Unreadable("the mesh parser (mesh-loader) failed on this file".into())
            })?
            .map_err(|e| MeshError::Unreadable(e.to_string()))?;
        let mut vertices = Vec::new();
        let mut triangles = Vec::new();
        for mesh in &scene.meshes {
            let base = vertices.len() as u32;
            for v in &mesh.vertices {
                let v = Vector3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2]));
                if !(v.x.is_finite() && v.y.is_finite() && v.z.is_finite()) {
                    return Err(MeshError::NonFinite);
                }
                vertices.push(v);
            }
            for f in &mesh.faces {
                for &i in f {
                    if i as usize >= mesh.vertices.len() {
                        return Err(MeshError::BadIndex(i, mesh.vertices.len()));
                    }
                }
                triangles.push([base + f[0], base + f[1], base + f[2]]);
            }
        }
        if triangles.is_empty() {
            return Err(MeshError::Empty);
        }
        Ok(Self {
            vertices,
            triangles,
        })
    }

    /// Axis-aligned bounding box (min, max) after scaling by `scale`.
    pub fn bounds(&self, scale: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for v in &self.vertices {
            let p = v.component_mul(scale);
            lo = lo.inf(&p);
            hi = hi.sup(&p);
        }
        (lo, hi)
    }

    /// Whether every edge is shared by exactly two triangles that traverse
    /// it in opposite directions (a closed, consistently wound surface).
    /// Vertices at identical positions are merged first, since STL files
    /// repeat each vertex per triangle.
    pub fn is_closed(&self) -> bool {
        let ids = self.welded_ids();
        // Sorted directed edges, not a hash map: SipHash over every edge
        // was most of `validate`'s time on mesh-heavy robots.
        let edge = |p: u32, q: u32| (u64::from(p) << 32) | u64::from(q);
        let mut edges: Vec<u64> = Vec::with_capacity(3 * self.triangles.len());
        for t in &self.triangles {
            let [a, b, c] = t.map(|i| ids[i as usize]);
            if a == b || b == c || a == c {
                continue;
            }
            edges.extend([edge(a, b), edge(b, c), edge(c, a)]);
        }
        edges.sort_unstable();
        // Each directed edge once, and its reverse there too.
        !edges.is_empty()
            && edges.windows(2).all(|w| w[0] != w[1])
            && edges
                .iter()
                .all(|&e| edges.binary_search(&e.rotate_left(32)).is_ok())
    }

    /// Enclosed volume of a closed mesh after scaling (divergence theorem;
    /// positive for outward-facing triangles), in the mesh units cubed.
    pub fn signed_volume(&self, scale: &Vector3<f64>) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.vertices[i as usize].component_mul(scale));
                a.dot(&b.cross(&c)) / 6.0
            })
            .sum()
    }

    /// One id per distinct vertex position (bit for bit), by sorting.
    fn welded_ids(&self) -> Vec<u32> {
        let mut keyed: Vec<([u64; 3], u32)> = self
            .vertices
            .iter()
            .zip(0..)
            .map(|(v, i)| ([v.x.to_bits(), v.y.to_bits(), v.z.to_bits()], i))
            .collect();
        keyed.sort_unstable();
        let mut ids = vec![0; keyed.len()];
        let mut id = 0;
        for (k, &(key, i)) in keyed.iter().enumerate() {
            if k > 0 && keyed[k - 1].0 != key {
                id += 1;
            }
            ids[i as usize] = id;
        }
        ids
    }
}

/// Meshes loaded once per file, shared by all the checks of a run.
#[derive(Debug, Default)]
pub struct MeshCache {
    meshes: HashMap<PathBuf, Result<Arc<TriMesh>, MeshError>>,
}

impl MeshCache {
    /// Loads the distinct supported files among `paths`, in parallel.
    pub fn load<'a>(paths: impl IntoIterator<Item = &'a Path>) -> Self {
        let unique: HashSet<&Path> = paths
            .into_iter()
            .filter(|p| p.to_str().is_some_and(is_supported))
            .collect();
        let mut unique: Vec<&Path> = unique.into_iter().collect();
        unique.sort();
        let meshes = unique
            .par_iter()
            .map(|p| (p.to_path_buf(), TriMesh::load(p).map(Arc::new)))
            .collect();
        Self { meshes }
    }

    /// What loading `path` gave; None when it was not among the loaded
    /// paths (or has no supported extension).
    pub fn get(&self, path: &Path) -> Option<&Result<Arc<TriMesh>, MeshError>> {
        self.meshes.get(path)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub(crate) fn cube_stl() -> String {
        // A unit cube from 12 outward-facing triangles.
        let v = |x: f64, y: f64, z: f64| format!("vertex {x} {y} {z}");
        let quads = [
            [(0., 0., 0.), (0., 1., 0.), (1., 1., 0.), (1., 0., 0.)],
            [(0., 0., 1.), (1., 0., 1.), (1., 1., 1.), (0., 1., 1.)],
            [(0., 0., 0.), (1., 0., 0.), (1., 0., 1.), (0., 0., 1.)],
            [(0., 1., 0.), (0., 1., 1.), (1., 1., 1.), (1., 1., 0.)],
            [(0., 0., 0.), (0., 0., 1.), (0., 1., 1.), (0., 1., 0.)],
            [(1., 0., 0.), (1., 1., 0.), (1., 1., 1.), (1., 0., 1.)],
        ];
        let mut s = String::from("solid cube\n");
        for q in quads {
            for t in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]] {
                s.push_str("facet normal 0 0 0\nouter loop\n");
                for (x, y, z) in t {
                    s.push_str(&v(x, y, z));
                    s.push('\n');
                }
                s.push_str("endloop\nendfacet\n");
            }
        }
        s.push_str("endsolid cube\n");
        s
    }

    #[test]
    fn cube_is_closed_with_unit_volume() {
        let m = TriMesh::from_bytes(cube_stl().as_bytes(), Path::new("c.stl")).unwrap();
        assert!(m.is_closed());
        let v = m.signed_volume(&Vector3::new(2.0, 1.0, 1.0));
        assert!((v - 2.0).abs() < 1e-12, "{v}");
        let (lo, hi) = m.bounds(&Vector3::repeat(0.001));
        assert!((hi - lo - Vector3::repeat(0.001)).norm() < 1e-12);
        let mut open = m.clone();
        open.triangles.pop();
        assert!(!open.is_closed());
        // Every edge shared by two triangles, but one wound the wrong way.
        let mut flipped = m.clone();
        flipped.triangles[0].swap(1, 2);
        assert!(!flipped.is_closed());
        // A triangle given twice: its edges are traversed twice one way.
        let mut doubled = m.clone();
        doubled.triangles.push(m.triangles[0]);
        assert!(!doubled.is_closed());
    }

    #[test]
    fn collada_counts_beyond_the_file_are_refused_before_parsing() {
        let dae = r#"<?xml version="1.0"?><COLLADA><library_geometries><geometry><mesh>
            <source id="p"><float_array id="pa" count="4000000000">0 0 0</float_array></source>
            </mesh></geometry></library_geometries></COLLADA>"#;
        assert!(matches!(
            TriMesh::from_bytes(dae.as_bytes(), Path::new("huge.dae")),
            Err(MeshError::ImplausibleCount(4_000_000_000, _))
        ));
    }

    #[test]
    fn garbage_is_an_error_not_a_panic() {
        for bytes in [
            &b"solid x\nfacet normal 0 0 0\nouter loop\nvertex 1 2"[..],
            b"\x00\x01garbage",
            b"",
        ] {
            assert!(TriMesh::from_bytes(bytes, Path::new("g.stl")).is_err());
        }
    }

    /// The ASCII cube as a binary STL with the given 80-byte header.
    fn binary_cube(header: &[u8]) -> Vec<u8> {
        let ascii = TriMesh::from_bytes(cube_stl().as_bytes(), Path::new("c.stl")).unwrap();
        let mut out = header.to_vec();
        out.resize(80, b' ');
        out.extend((ascii.triangles.len() as u32).to_le_bytes());
        for t in &ascii.triangles {
            out.extend([0u8; 12]);
            for &i in t {
                for c in ascii.vertices[i as usize].iter() {
                    out.extend((*c as f32).to_le_bytes());
                }
            }
            out.extend([0u8; 2]);
        }
        out
    }

    #[test]
    fn binary_stl_is_told_by_its_size_even_with_a_solid_header() {
        for header in [&b"solid exported by SolidWorks"[..], b"binary", b"  solid"] {
            let bytes = binary_cube(header);
            assert_eq!(bytes.len(), 84 + 50 * 12);
            let m = TriMesh::from_bytes(&bytes, Path::new("c.STL"))
                .unwrap_or_else(|e| panic!("{:?}: {e}", String::from_utf8_lossy(header)));
            assert_eq!(m.triangles.len(), 12);
            assert!((m.signed_volume(&Vector3::repeat(1.0)) - 1.0).abs() < 1e-6);
        }
    }

    #[test]
    fn binary_stl_shorter_than_its_declared_count_is_broken() {
        let mut bytes = binary_cube(b"binary");
        bytes[80..84].copy_from_slice(&(i32::MAX as u32).to_le_bytes());
        bytes.truncate(184);
        let e = TriMesh::from_bytes(&bytes, Path::new("c.stl")).unwrap_err();
        assert_eq!(e, MeshError::TruncatedStl(i32::MAX as u32, 184));
        assert!(e.to_string().contains("107374182434 bytes"), "{e}");
        // A few bytes past the last triangle are tolerated.
        let mut padded = binary_cube(b"binary");
        padded.extend([0u8; 3]);
        assert!(TriMesh::from_bytes(&padded, Path::new("c.stl")).is_ok());
    }
}
