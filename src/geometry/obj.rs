//! Wavefront OBJ files: geometry read here (so every error names its line, and concave
//! polygons are triangulated correctly by ear clipping, `polygon.rs`), materials through tobj.
//! A large file is read and parsed in pieces side by side, then joined in order.

use crate::error::{Error, Result};
use crate::geometry::mesh::Mesh;
use crate::geometry::polygon::triangulate;
use glam::Vec3;
use rayon::prelude::*;
use std::path::Path;

/// A loaded OBJ file.
#[derive(Debug)]
pub struct ObjFile {
    /// The triangulated mesh, with the first material's diffuse colour (`Kd`) as its colour
    /// when a readable .mtl gives one.
    pub mesh: Mesh,
    /// Things the user should know that did not stop the load (a missing .mtl).
    pub warnings: Vec<String>,
}

/// Reads and triangulates an OBJ file. Every error names the file and, where there is one,
/// the line.
pub fn load_obj(path: &Path) -> Result<ObjFile> {
    crate::ray_path!();
    let name = path.display().to_string();
    let bytes = read_file(path).map_err(|e| Error::new(format!("{name}: cannot read: {e}")))?;
    // `contains` looks with memchr, fast on a large file; only a binary one needs the place.
    if bytes.contains(&0) {
        let at = bytes.iter().position(|&b| b == 0).unwrap_or_default();
        return Err(Error::new(format!(
            "{name}: not a text OBJ file (binary data at byte {at})"
        )));
    }
    let text = String::from_utf8(bytes).map_err(|e| {
        Error::new(format!(
            "{name}: not a text OBJ file (invalid UTF-8 at byte {})",
            e.utf8_error().valid_up_to()
        ))
    })?;
    let (mut mesh, libraries) = parse_obj(&name, &text)?;
    mesh.name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or(name);
    let (mut diffuse, mut warnings) = (None, Vec::new());
    for lib in libraries {
        let mtl = path.parent().unwrap_or(Path::new(".")).join(&lib);
        match tobj::load_mtl(&mtl) {
            Ok((materials, _)) => {
                diffuse = diffuse.or(materials.iter().find_map(|m| m.diffuse.map(Vec3::from)));
            }
            Err(e) => warnings.push(format!(
                "{}: material library '{lib}' could not be read ({e}); using the default material",
                path.display()
            )),
        }
    }
    mesh.color = diffuse;
    Ok(ObjFile { mesh, warnings })
}

/// The bytes of the file at `path`. A regular file is read in pieces side by side: reading a
/// large OBJ is copying and page faults, which share out across cores like the parse.
fn read_file(path: &Path) -> std::io::Result<Vec<u8>> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileExt;
        let file = std::fs::File::open(path)?;
        let meta = file.metadata()?;
        if meta.is_file() {
            let mut bytes = vec![0u8; meta.len() as usize];
            bytes
                .par_chunks_mut(PIECE_BYTES)
                .enumerate()
                .try_for_each(|(k, piece)| file.read_exact_at(piece, (k * PIECE_BYTES) as u64))?;
            return Ok(bytes);
        }
    }
    std::fs::read(path)
}

/// Parses OBJ text: `v` and `f` records (any `v/vt/vn` form, negative indices, polygons),
/// ignoring the rest. Returns the mesh and the material libraries it names.
pub fn parse_obj(name: &str, text: &str) -> Result<(Mesh, Vec<String>)> {
    crate::ray_path!();
    parse_obj_in_pieces(name, text, PIECE_BYTES)
}

/// The text `parse_obj` gives each thread at a time, in bytes (whole lines).
const PIECE_BYTES: usize = 1 << 20;

/// `parse_obj` with the text cut into pieces of about `piece_bytes` (whole lines), parsed side
/// by side and joined in order: the mesh, and the first error of the file, do not depend on it.
pub fn parse_obj_in_pieces(
    name: &str,
    text: &str,
    piece_bytes: usize,
) -> Result<(Mesh, Vec<String>)> {
    crate::ray_path!();
    // Windows tools often start a UTF-8 file with a byte-order mark; it is not part of the
    // first record.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let err = |at: usize, what: String| {
        let line = 1 + newlines_in(&text.as_bytes()[..at]);
        Error::new(format!("{name}: line {line}: {what}"))
    };
    let pieces: Vec<Piece> = line_pieces(text, piece_bytes.max(1))
        .par_iter()
        .map(|&(start, piece)| Piece::parse(start, piece))
        .collect();
    let mut positions: Vec<Vec3> =
        Vec::with_capacity(pieces.iter().map(|p| p.positions.len()).sum());
    let mut triangles: Vec<[u32; 3]> = Vec::new();
    let mut libraries = Vec::new();
    // Faces are checked against the final vertex count (forward references are legal).
    let mut face_at: Vec<usize> = Vec::new();
    for piece in &pieces {
        let base = positions.len() as i64;
        positions.extend_from_slice(&piece.positions);
        libraries.extend(piece.libraries.iter().cloned());
        let mut polygon = Vec::new();
        for face in &piece.faces {
            let so_far = base + face.vertices_before as i64;
            polygon.clear();
            for &index in &piece.indices[face.indices.clone()] {
                // Relative: -1 is the most recent vertex.
                let resolved = if index > 0 { index - 1 } else { so_far + index };
                if resolved < 0 || resolved >= u32::MAX as i64 {
                    return Err(err(
                        face.at,
                        format!("face index {index} is out of range ({so_far} vertices so far)"),
                    ));
                }
                polygon.push(resolved as u32);
            }
            match (face.complete, polygon.len()) {
                (false, _) => {}
                (true, 3) => {
                    face_at.push(face.at);
                    triangles.push([polygon[0], polygon[1], polygon[2]]);
                }
                (true, _) => {
                    for t in triangulate(&polygon, &positions[..so_far as usize]) {
                        face_at.push(face.at);
                        triangles.push(t);
                    }
                }
            }
        }
        if let Some((at, what)) = &piece.error {
            return Err(err(*at, what.clone()));
        }
    }
    for (t, &at) in triangles.iter().zip(&face_at) {
        if let Some(&bad) = t.iter().find(|&&v| v as usize >= positions.len()) {
            return Err(err(
                at,
                format!(
                    "face index {} is out of range ({} vertices)",
                    bad + 1,
                    positions.len()
                ),
            ));
        }
    }
    if positions.is_empty() && triangles.is_empty() {
        return Err(Error::new(format!(
            "{name}: no vertices and no faces (empty, or only comments)"
        )));
    }
    if triangles.is_empty() {
        return Err(Error::new(format!(
            "{name}: {} vertices but no faces",
            positions.len()
        )));
    }
    let mesh = Mesh::new(name, positions, triangles)?;
    if mesh.triangles.is_empty() {
        return Err(Error::new(format!("{name}: every face has zero area")));
    }
    Ok((mesh, libraries))
}

/// Newlines in `bytes`.
fn newlines_in(bytes: &[u8]) -> usize {
    bytes.iter().filter(|&&b| b == b'\n').count()
}

/// `text` cut after a newline every `size` bytes or so: `(where each piece starts, the piece)`.
fn line_pieces(text: &str, size: usize) -> Vec<(usize, &str)> {
    let mut pieces = Vec::new();
    let mut start = 0;
    while start < text.len() {
        let end = match text.as_bytes()[(start + size).min(text.len())..]
            .iter()
            .position(|&b| b == b'\n')
        {
            Some(k) => (start + size).min(text.len()) + k + 1,
            None => text.len(),
        };
        pieces.push((start, &text[start..end]));
        start = end;
    }
    pieces
}

/// One face as a piece reads it: its indices as written, resolved once the vertices before the
/// piece are counted.
struct Face {
    /// Where its line starts in the text (for the line number of an error).
    at: usize,
    /// Its indices in `Piece::indices`.
    indices: std::ops::Range<usize>,
    /// Vertices defined before it in its piece.
    vertices_before: u32,
    /// `false` for the indices read before an error on its line: checked, not kept.
    complete: bool,
}

/// What one piece of the text defines, and the first error in it.
#[derive(Default)]
struct Piece {
    positions: Vec<Vec3>,
    indices: Vec<i64>,
    faces: Vec<Face>,
    libraries: Vec<String>,
    /// Where the line of the first error starts, and what is wrong.
    error: Option<(usize, String)>,
}

impl Piece {
    /// Reads the `v`, `f` and `mtllib` records of `text`, which starts at byte `start`, up to
    /// its first error.
    fn parse(start: usize, text: &str) -> Piece {
        let mut piece = Piece::default();
        let mut at = start;
        for raw in text.split('\n') {
            let line_at = at;
            at += raw.len() + 1;
            if let Err(what) = piece.record(line_at, raw) {
                piece.error = Some((line_at, what));
                break;
            }
        }
        piece
    }

    /// Reads one line (starting at byte `at`).
    fn record(&mut self, at: usize, raw: &str) -> std::result::Result<(), String> {
        // Most lines of a large file are `vn` and `vt` records, which are not read: without a
        // '#' in it, the first word is the record's, and such lines need no more reading.
        let first = raw.split_whitespace().next().unwrap_or("");
        if !matches!(first, "v" | "f" | "mtllib") && !first.contains('#') {
            return Ok(());
        }
        let content = match raw.find('#') {
            Some(k) => &raw[..k],
            None => raw,
        };
        let mut tokens = content.split_whitespace();
        match tokens.next() {
            Some("v") => {
                let mut coords = [""; 3];
                let mut count = 0;
                for token in tokens.by_ref().take(3) {
                    coords[count] = token;
                    count += 1;
                }
                if count < 3 {
                    return Err(format!("a vertex needs 3 coordinates, found {count}"));
                }
                let mut p = [0.0f32; 3];
                for (k, s) in coords.iter().enumerate() {
                    let x: f32 = s
                        .parse()
                        .map_err(|_| format!("vertex coordinate '{s}' is not a number"))?;
                    if !x.is_finite() {
                        return Err(format!("vertex coordinate '{s}' is not finite"));
                    }
                    p[k] = x;
                }
                self.positions.push(Vec3::from(p));
            }
            Some("f") => {
                let (first, vertices_before) = (self.indices.len(), self.positions.len() as u32);
                let read = self.face_indices(tokens);
                self.faces.push(Face {
                    at,
                    indices: first..self.indices.len(),
                    vertices_before,
                    complete: read.is_ok(),
                });
                read?;
            }
            Some("mtllib") => self.libraries.extend(tokens.map(str::to_string)),
            _ => {}
        }
        Ok(())
    }

    /// A face's indices, into `indices`; an index that is no number, or 0, or fewer than three
    /// of them, is an error.
    fn face_indices<'a>(
        &mut self,
        tokens: impl Iterator<Item = &'a str>,
    ) -> std::result::Result<(), String> {
        let first = self.indices.len();
        for token in tokens {
            let head = token.split('/').next().unwrap_or("");
            let index: i64 = head
                .parse()
                .map_err(|_| format!("face index '{token}' is not a number"))?;
            if index == 0 {
                return Err("face index 0 is invalid (OBJ indices start at 1)".into());
            }
            self.indices.push(index);
        }
        let n = self.indices.len() - first;
        if n < 3 {
            return Err(format!("a face needs at least 3 vertices, found {n}"));
        }
        Ok(())
    }
}

/// `mesh` as Wavefront OBJ text: its vertices, one normal per triangle corner (`corners`, the
/// shading normals; the unit face normal where `None`, as flat shading has them), and its
/// triangles as `f v//vn`, counting from 1. `parse_obj` reads it back to the same triangles.
pub fn to_obj_text(mesh: &Mesh, corners: Option<&[[Vec3; 3]]>) -> String {
    crate::ray_path!();
    use std::fmt::Write as _;
    let mut out = format!(
        "# {}: {} vertices, {} triangles, written by smoothray\n",
        mesh.name,
        mesh.positions.len(),
        mesh.triangles.len()
    );
    for p in &mesh.positions {
        let _ = writeln!(out, "v {} {} {}", p.x, p.y, p.z);
    }
    for t in 0..mesh.triangles.len() {
        let normals = match corners {
            Some(c) => c[t],
            None => {
                let [a, b, c] = mesh.corners(t);
                [crate::geometry::normals::face_normal(a, b, c).normalize_or(Vec3::Y); 3]
            }
        };
        for n in normals {
            let _ = writeln!(out, "vn {} {} {}", n.x, n.y, n.z);
        }
    }
    for (t, tri) in mesh.triangles.iter().enumerate() {
        let [a, b, c] = tri.map(|v| v + 1);
        let n = 3 * t + 1;
        let _ = writeln!(out, "f {a}//{n} {b}//{} {c}//{}", n + 1, n + 2);
    }
    out
}
