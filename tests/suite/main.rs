//! The whole test suite as one crate: one link instead of ten, so `cargo test` builds in
//! minutes on two cores. Each module is one part of the project, named for it.

mod acceleration;
mod adaptive;
mod book;
mod cli;
mod curved;
mod exact;
mod exercise_cli;
mod exercise_hints;
mod exercises;
mod geometry;
mod golden;
mod heap;
mod lessons;
mod obj;
mod pins;
mod ray_path;
mod ray_path_marks;
mod reflective;
mod smooth;
mod speed_accuracy;
mod stability;
mod structure;
mod workflow;

/// A 4 × 4 grid of vertices `vertex(i, j)` cut into 3 × 3 quads, two triangles each, wound
/// as `(a, b, c), (a, c, d)` around each quad's corners a = (i, j), b = (i + 1, j), c, d.
pub fn grid_mesh(
    name: &str,
    vertex: impl Fn(u32, u32) -> glam::Vec3,
) -> smoothray::geometry::mesh::Mesh {
    let mut positions = Vec::new();
    for i in 0..4 {
        for j in 0..4 {
            positions.push(vertex(i, j));
        }
    }
    let mut triangles = Vec::new();
    for i in 0..3u32 {
        for j in 0..3u32 {
            let (a, b, c, d) = (
                i * 4 + j,
                (i + 1) * 4 + j,
                (i + 1) * 4 + j + 1,
                i * 4 + j + 1,
            );
            triangles.extend([[a, b, c], [a, c, d]]);
        }
    }
    smoothray::geometry::mesh::Mesh::new(name, positions, triangles).unwrap()
}
