//! Files written from a workspace: the hull as STL (binary or ASCII, metres),
//! the sampled points as CSV, each written atomically.
//!
//! A file appears complete or not at all: it is written to a temporary file
//! in the same folder, flushed to disk, then renamed over the target. A
//! failed or interrupted write leaves any earlier file untouched.

use std::fmt::Write as _;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use super::hull::{Hull, Point};

/// Why a hull has no STL.
#[derive(Debug, Clone, thiserror::Error)]
#[error("the workspace is a {what} (dimension {dimension}): it has no surface to write as STL")]
pub struct NoSurface {
    pub dimension: u8,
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

/// A file being written that replaces `path` only on [`AtomicFile::commit`].
pub struct AtomicFile {
    path: PathBuf,
    temporary: PathBuf,
    file: Option<BufWriter<File>>,
}

impl AtomicFile {
    pub fn create(path: &Path) -> io::Result<Self> {
        let name = path
            .file_name()
            .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "not a file name"))?;
        let mut temporary_name = std::ffi::OsString::from(".");
        temporary_name.push(name);
        temporary_name.push(format!(".{}.tmp", std::process::id()));
        let temporary = path.with_file_name(temporary_name);
        let file = File::create(&temporary)?;
        Ok(Self {
            path: path.to_path_buf(),
            temporary,
            file: Some(BufWriter::with_capacity(1 << 16, file)),
        })
    }

    /// Flushes, syncs to disk and renames over the target. On failure the
    /// temporary file is removed and the target left as it was.
    pub fn commit(mut self) -> io::Result<()> {
        let Some(writer) = self.file.take() else {
            return Ok(());
        };
        let finish = || -> io::Result<()> {
            let file = writer.into_inner().map_err(|e| e.into_error())?;
            file.sync_all()?;
            drop(file);
            std::fs::rename(&self.temporary, &self.path)
        };
        if let Err(e) = finish() {
            let _ = std::fs::remove_file(&self.temporary);
            return Err(e);
        }
        // The rename itself is durable once the folder is synced; not every
        // platform can open a folder for that, so this part is best effort.
        if let Some(dir) = self.path.parent() {
            let dir = if dir.as_os_str().is_empty() {
                Path::new(".")
            } else {
                dir
            };
            if let Ok(d) = File::open(dir) {
                let _ = d.sync_all();
            }
        }
        Ok(())
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match &mut self.file {
            Some(f) => f.write(buf),
            None => Err(io::Error::other("file already committed")),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match &mut self.file {
            Some(f) => f.flush(),
            None => Ok(()),
        }
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.file.take().is_some() {
            let _ = std::fs::remove_file(&self.temporary);
        }
    }
}

/// Writes `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut f = AtomicFile::create(path)?;
    f.write_all(bytes)?;
    f.commit()
}

/// The sampled points as CSV, `sample,x_m,y_m,z_m`, streamed block by block.
pub struct PointsCsv {
    file: AtomicFile,
    line: String,
}

impl PointsCsv {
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

    pub fn commit(self) -> io::Result<()> {
        self.file.commit()
    }
}
