//! Wavefront OBJ files: geometry read here (so every error names its line, and concave
//! polygons are triangulated correctly by ear clipping), materials through tobj.

use crate::error::{Error, Result};
use crate::geometry::mesh::Mesh;
use glam::{Vec2, Vec3};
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
    let bytes = std::fs::read(path).map_err(|e| Error::new(format!("{name}: cannot read: {e}")))?;
    if let Some(at) = bytes.iter().position(|&b| b == 0) {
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

/// Parses OBJ text: `v` and `f` records (any `v/vt/vn` form, negative indices, polygons),
/// ignoring the rest. Returns the mesh and the material libraries it names.
pub fn parse_obj(name: &str, text: &str) -> Result<(Mesh, Vec<String>)> {
    crate::ray_path!();
    let mut positions: Vec<Vec3> = Vec::new();
    let mut triangles: Vec<[u32; 3]> = Vec::new();
    let mut libraries = Vec::new();
    // Faces are checked against the final vertex count (forward references are legal).
    let mut face_lines: Vec<(usize, [u32; 3])> = Vec::new();
    let err = |line: usize, what: String| Error::new(format!("{name}: line {line}: {what}"));
    // Windows tools often start a UTF-8 file with a byte-order mark; it is not part of the
    // first record.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        let content = raw.split('#').next().unwrap_or("").trim();
        let mut tokens = content.split_whitespace();
        match tokens.next() {
            Some("v") => {
                let coords: Vec<&str> = tokens.collect();
                if coords.len() < 3 {
                    return Err(err(
                        line_no,
                        format!("a vertex needs 3 coordinates, found {}", coords.len()),
                    ));
                }
                let mut p = [0.0f32; 3];
                for (k, s) in coords[..3].iter().enumerate() {
                    let x: f32 = s.parse().map_err(|_| {
                        err(line_no, format!("vertex coordinate '{s}' is not a number"))
                    })?;
                    if !x.is_finite() {
                        return Err(err(
                            line_no,
                            format!("vertex coordinate '{s}' is not finite"),
                        ));
                    }
                    p[k] = x;
                }
                positions.push(Vec3::from(p));
            }
            Some("f") => {
                let mut polygon = Vec::new();
                for token in tokens {
                    let first = token.split('/').next().unwrap_or("");
                    let index: i64 = first.parse().map_err(|_| {
                        err(line_no, format!("face index '{token}' is not a number"))
                    })?;
                    let resolved = match index {
                        0 => {
                            return Err(err(
                                line_no,
                                "face index 0 is invalid (OBJ indices start at 1)".into(),
                            ))
                        }
                        i if i > 0 => i - 1,
                        // Relative: -1 is the most recent vertex.
                        i => positions.len() as i64 + i,
                    };
                    if resolved < 0 || resolved >= u32::MAX as i64 {
                        return Err(err(
                            line_no,
                            format!(
                                "face index {index} is out of range ({} vertices so far)",
                                positions.len()
                            ),
                        ));
                    }
                    polygon.push(resolved as u32);
                }
                if polygon.len() < 3 {
                    return Err(err(
                        line_no,
                        format!("a face needs at least 3 vertices, found {}", polygon.len()),
                    ));
                }
                for t in triangulate(&polygon, &positions) {
                    face_lines.push((line_no, t));
                }
            }
            Some("mtllib") => libraries.extend(tokens.map(str::to_string)),
            _ => {}
        }
    }
    for (line_no, t) in face_lines {
        if let Some(&bad) = t.iter().find(|&&v| v as usize >= positions.len()) {
            return Err(err(
                line_no,
                format!(
                    "face index {} is out of range ({} vertices)",
                    bad + 1,
                    positions.len()
                ),
            ));
        }
        triangles.push(t);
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

/// Splits a polygon into triangles by ear clipping in its own plane, so concave polygons come
/// out right. Indices that are not yet defined (forward references) fall back to a fan.
pub fn triangulate(polygon: &[u32], positions: &[Vec3]) -> Vec<[u32; 3]> {
    crate::ray_path!();
    let n = polygon.len();
    let fan = || {
        (1..n - 1)
            .map(|k| [polygon[0], polygon[k], polygon[k + 1]])
            .collect()
    };
    if n == 3 || polygon.iter().any(|&v| v as usize >= positions.len()) {
        return fan();
    }
    // Project onto the plane of the Newell normal, dropping its largest axis.
    let p: Vec<Vec3> = polygon.iter().map(|&v| positions[v as usize]).collect();
    let mut normal = Vec3::ZERO;
    for i in 0..n {
        let (a, b) = (p[i], p[(i + 1) % n]);
        normal += Vec3::new(
            (a.y - b.y) * (a.z + b.z),
            (a.z - b.z) * (a.x + b.x),
            (a.x - b.x) * (a.y + b.y),
        );
    }
    let drop = normal.abs().max_position();
    let (ax, ay) = ((drop + 1) % 3, (drop + 2) % 3);
    let flat: Vec<Vec2> = p.iter().map(|q| Vec2::new(q[ax], q[ay])).collect();
    // Make the projected polygon counter-clockwise.
    let sign = if normal[drop] >= 0.0 { 1.0 } else { -1.0 };
    let cross = |o: Vec2, a: Vec2, b: Vec2| sign * (a - o).perp_dot(b - o);
    let mut remaining: Vec<usize> = (0..n).collect();
    let mut out = Vec::with_capacity(n - 2);
    while remaining.len() > 3 {
        let m = remaining.len();
        let ear = (0..m).find(|&k| {
            let (i0, i1, i2) = (
                remaining[(k + m - 1) % m],
                remaining[k],
                remaining[(k + 1) % m],
            );
            let (a, b, c) = (flat[i0], flat[i1], flat[i2]);
            if cross(a, b, c) <= 0.0 {
                return false; // A reflex (or flat) corner is no ear.
            }
            // No other vertex may lie inside the candidate ear.
            remaining.iter().all(|&j| {
                j == i0 || j == i1 || j == i2 || {
                    let q = flat[j];
                    !(cross(a, b, q) >= 0.0 && cross(b, c, q) >= 0.0 && cross(c, a, q) >= 0.0)
                }
            })
        });
        // A self-intersecting polygon may have no ear: clip the first corner anyway.
        let k = ear.unwrap_or(0);
        let (i0, i1, i2) = (
            remaining[(k + m - 1) % m],
            remaining[k],
            remaining[(k + 1) % m],
        );
        out.push([polygon[i0], polygon[i1], polygon[i2]]);
        remaining.remove(k);
    }
    out.push([
        polygon[remaining[0]],
        polygon[remaining[1]],
        polygon[remaining[2]],
    ]);
    out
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
