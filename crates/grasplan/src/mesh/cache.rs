//! The decomposition cache: convex parts stored on disk, keyed by what produced them.
//!
//! **Key.** BLAKE3 of: [`FORMAT_VERSION`], the mesh file's bytes, the scale (its f64 bits)
//! and every [`DecompositionSettings`] field. A change to any of them gives a new key, so an
//! entry is never stale; old entries are simply left unused.
//!
//! **File.** `DIR/STEM-KEY16.parts`, `STEM` the mesh file's name without its extension and
//! `KEY16` the first 16 hex digits of the key. Binary, little-endian:
//!
//! ```text
//! magic     "grasplan-parts\n"  (15 bytes)
//! version   u32                 FORMAT_VERSION
//! key       [u8; 32]            the full key (a mismatch is treated as a miss)
//! convex    u8                  1 if the mesh was convex
//! error     7 × f64, u32        the VolumeError fields, then 1.0 if there is none (a mesh
//!                               that is not closed; the fields are then NaN) or 0.0, grid last
//! parts     u32, then per part: u32 vertex count, 3 × f64 per vertex
//! checksum  [u8; 32]            BLAKE3 of everything before it
//! ```
//!
//! Written to a temporary file in the same directory and renamed, so a reader never sees a
//! half-written entry. A file that is truncated, has a wrong checksum, a wrong version or a
//! wrong key is reported as unusable (the caller recomputes); it is never an error.

use std::path::{Path, PathBuf};

use super::{DecompositionSettings, VolumeError};
use crate::geometry::Point3;

/// The version of the cache format and of everything that makes the parts (bump it when the
/// decomposition changes, so old entries stop matching).
pub const FORMAT_VERSION: u32 = 1;

const MAGIC: &[u8] = b"grasplan-parts\n";

/// The name of the cache directory beside a scene file.
pub const DIR_NAME: &str = ".grasplan-cache";

/// A cache key.
pub type Key = [u8; 32];

/// What a cache entry holds.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// Each part's hull vertices.
    pub parts: Vec<Vec<Point3>>,
    /// Whether the mesh was convex.
    pub convex: bool,
    /// The volume error computed with the parts (`None` for a mesh that is not closed).
    pub volume_error: Option<VolumeError>,
}

/// The key of a mesh file's decomposition.
pub fn key(mesh_bytes: &[u8], scale: f64, s: &DecompositionSettings) -> Key {
    let mut h = blake3::Hasher::new();
    h.update(MAGIC);
    h.update(&FORMAT_VERSION.to_le_bytes());
    h.update(&(mesh_bytes.len() as u64).to_le_bytes());
    h.update(mesh_bytes);
    h.update(&scale.to_bits().to_le_bytes());
    h.update(&s.resolution.to_le_bytes());
    h.update(&s.concavity.to_bits().to_le_bytes());
    h.update(&s.max_parts.to_le_bytes());
    h.update(&(s.max_hull_vertices as u64).to_le_bytes());
    h.update(&s.volume_grid.to_le_bytes());
    *h.finalize().as_bytes()
}

/// The entry's file for the mesh `mesh_path` under `dir`.
pub fn entry_path(dir: &Path, mesh_path: &Path, key: &Key) -> PathBuf {
    let stem = mesh_path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("mesh");
    let hex: String = key[..8].iter().map(|b| format!("{b:02x}")).collect();
    dir.join(format!("{stem}-{hex}.parts"))
}

fn encode(key: &Key, e: &Entry) -> Vec<u8> {
    let mut out = Vec::new();
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(key);
    out.push(u8::from(e.convex));
    let none = VolumeError {
        mesh_volume: f64::NAN,
        union_volume: f64::NAN,
        covered_fraction: f64::NAN,
        excess_fraction: f64::NAN,
        error: f64::NAN,
        grid: 0,
        grid_volume_check: f64::NAN,
    };
    let v = e.volume_error.as_ref().unwrap_or(&none);
    for x in [
        v.mesh_volume,
        v.union_volume,
        v.covered_fraction,
        v.excess_fraction,
        v.error,
        v.grid_volume_check,
        if e.volume_error.is_none() { 1.0 } else { 0.0 },
    ] {
        out.extend_from_slice(&x.to_le_bytes());
    }
    out.extend_from_slice(&v.grid.to_le_bytes());
    out.extend_from_slice(&(e.parts.len() as u32).to_le_bytes());
    for p in &e.parts {
        out.extend_from_slice(&(p.len() as u32).to_le_bytes());
        for q in p {
            for x in [q.x, q.y, q.z] {
                out.extend_from_slice(&x.to_le_bytes());
            }
        }
    }
    let sum = blake3::hash(&out);
    out.extend_from_slice(sum.as_bytes());
    out
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let end = end.ok_or_else(|| "truncated".to_string())?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn u32(&mut self) -> Result<u32, String> {
        let b = self.take(4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
    fn f64(&mut self) -> Result<f64, String> {
        let b = self.take(8)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        Ok(f64::from_le_bytes(a))
    }
}

fn decode(bytes: &[u8], key: &Key) -> Result<Entry, String> {
    if bytes.len() < MAGIC.len() + 32 || &bytes[..MAGIC.len()] != MAGIC {
        return Err("not a grasplan parts file".into());
    }
    let (body, sum) = bytes.split_at(bytes.len() - 32);
    if blake3::hash(body).as_bytes() != sum {
        return Err("checksum mismatch (corrupt or truncated)".into());
    }
    let mut r = Reader {
        bytes: body,
        at: MAGIC.len(),
    };
    let version = r.u32()?;
    if version != FORMAT_VERSION {
        return Err(format!(
            "format version {version}, expected {FORMAT_VERSION}"
        ));
    }
    if r.take(32)? != key {
        return Err("key mismatch".into());
    }
    let convex = r.take(1)?[0] == 1;
    let mut f = [0.0; 7];
    for x in &mut f {
        *x = r.f64()?;
    }
    let grid = r.u32()?;
    let n_parts = r.u32()? as usize;
    let mut parts = Vec::new();
    for _ in 0..n_parts {
        let n = r.u32()? as usize;
        // Bound the allocation by what the file can hold.
        if n > (body.len() - r.at) / 24 {
            return Err("truncated".into());
        }
        let mut pts = Vec::with_capacity(n);
        for _ in 0..n {
            pts.push(Point3::new(r.f64()?, r.f64()?, r.f64()?));
        }
        parts.push(pts);
    }
    if r.at != body.len() {
        return Err("trailing bytes".into());
    }
    if parts.is_empty() {
        return Err("no part".into());
    }
    Ok(Entry {
        parts,
        convex,
        volume_error: (f[6] == 0.0).then_some(VolumeError {
            mesh_volume: f[0],
            union_volume: f[1],
            covered_fraction: f[2],
            excess_fraction: f[3],
            error: f[4],
            grid_volume_check: f[5],
            grid,
        }),
    })
}

/// Reads the entry at `file`: `Ok(None)` if there is none, `Err(why)` if it exists but is
/// unusable (corrupt, another version or key).
pub fn read(file: &Path, key: &Key) -> Result<Option<Entry>, String> {
    if !file.is_file() {
        return Ok(None);
    }
    match std::fs::read(file) {
        Ok(bytes) => decode(&bytes, key).map(Some),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(e.to_string()),
    }
}

/// Writes the entry to `file` atomically ([`crate::atomic_file::write`]), creating its
/// directory if needed.
pub fn write(file: &Path, key: &Key, entry: &Entry) -> std::io::Result<()> {
    if let Some(dir) = file.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    crate::atomic_file::write(file, &encode(key, entry))
}
