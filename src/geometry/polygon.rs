//! Polygons made triangles: ear clipping in the polygon's own plane, so that concave faces
//! (an OBJ's, say) come out inside their outline and keep their winding.

use glam::{Vec2, Vec3};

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
