//! Files written from a workspace: the hull as STL (binary or ASCII, metres),
//! the sampled points as CSV, each written atomically.
//!
//! Through [`crate::atomic`]: a file appears complete or not at all, and a
//! failed or interrupted write leaves any earlier file untouched and no
//! temporary file behind.

use std::fmt::Write as _;
use std::io::{self, Write};
use std::path::Path;

use super::hull::{Hull, Point};
use crate::atomic::AtomicFile;

/// Why a hull has no STL.
#[derive(Debug, Clone, thiserror::Error)]
#[error("the workspace is a {what} (dimension {dimension}): it has no surface to write as STL")]
pub struct NoSurface {
    /// The hull's dimension (0 or 1).
    pub dimension: u8,
    /// What the hull is: "single point" or "segment".
    pub what: &'static str,
}

fn surface(hull: &Hull) -> Result<(), NoSurface> {
    match hull.dimension {
        0 => Err(NoSurface {
            dimension: 0,
            what: "single point",
        }),
        1 => Err(NoSurface {
            dimension: 1,
            what: "segment",
        }),
        _ => Ok(()),
    }
}

fn triangle(hull: &Hull, t: &[u32; 3]) -> ([Point; 3], Point) {
    let v = t.map(|i| hull.vertices[i as usize]);
    let n = (v[1] - v[0]).cross(&(v[2] - v[0]));
    let norm = n.norm();
    (v, if norm > 0.0 { n / norm } else { n })
}

/// Binary STL of the hull: 80-byte header, triangle count, then per
/// triangle the unit normal (from the winding) and three vertices as
/// little-endian f32, m.
pub fn stl_binary(hull: &Hull) -> Result<Vec<u8>, NoSurface> {
    surface(hull)?;
    let mut out = Vec::with_capacity(84 + 50 * hull.triangles.len());
    let mut header = [b' '; 80];
    let title = b"urdf-tool workspace convex hull, metres";
    header[..title.len()].copy_from_slice(title);
    out.extend_from_slice(&header);
    out.extend_from_slice(&(hull.triangles.len() as u32).to_le_bytes());
    for t in &hull.triangles {
        let (v, n) = triangle(hull, t);
        for p in std::iter::once(&n).chain(&v) {
            for k in 0..3 {
                out.extend_from_slice(&(p[k] as f32).to_le_bytes());
            }
        }
        out.extend_from_slice(&0u16.to_le_bytes());
    }
    Ok(out)
}

/// ASCII STL of the hull, coordinates in m with full f64 precision.
pub fn stl_ascii(hull: &Hull) -> Result<String, NoSurface> {
    surface(hull)?;
    let mut s = String::from("solid workspace_hull\n");
    for t in &hull.triangles {
        let (v, n) = triangle(hull, t);
        let _ = writeln!(s, "  facet normal {} {} {}", n.x, n.y, n.z);
        s.push_str("    outer loop\n");
        for p in &v {
            let _ = writeln!(s, "      vertex {} {} {}", p.x, p.y, p.z);
        }
        s.push_str("    endloop\n  endfacet\n");
    }
    s.push_str("endsolid workspace_hull\n");
    Ok(s)
}

/// The sampled points as CSV, `sample,x_m,y_m,z_m`, streamed block by block.
pub struct PointsCsv {
    file: AtomicFile,
    line: String,
}

impl PointsCsv {
    /// Starts `path` (written atomically on [`PointsCsv::commit`]) with the
    /// header `sample,x_m,y_m,z_m`.
    pub fn create(path: &Path) -> io::Result<Self> {
        let mut file = AtomicFile::create(path)?;
        file.write_all(b"sample,x_m,y_m,z_m\n")?;
        Ok(Self {
            file,
            line: String::with_capacity(96),
        })
    }

    /// Appends the positions of samples `first`, `first + 1`, ...
    pub fn write(&mut self, first: u64, points: &[Point]) -> io::Result<()> {
        for (i, p) in points.iter().enumerate() {
            self.line.clear();
            let _ = writeln!(self.line, "{},{},{},{}", first + i as u64, p.x, p.y, p.z);
            self.file.write_all(self.line.as_bytes())?;
        }
        Ok(())
    }

    /// Finishes the file: renames it into place.
    pub fn commit(self) -> io::Result<()> {
        self.file.commit()
    }
}
