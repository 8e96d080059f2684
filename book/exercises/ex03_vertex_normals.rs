// Exercise 3 (chapter 3, vertex normals). Write the function below, then grade it:
//
//     cargo run --release --bin exercise -- check ex03
//
// Keep the signature: the grader calls it by this name and type.

use glam::Vec3;

/// One unit normal per vertex, the tutorial's way: for every triangle `[i, j, k]` (indices into
/// `positions`, corners counter-clockwise seen from outside), add its face's cross product
/// (b − a) × (c − a), not normalised, to the sums of its three vertices; then normalise each
/// sum. A larger face so counts more: each face counts by its area.
///
/// - The answer has one normal per position, in the same order.
/// - The grader's meshes have no vertex whose faces cancel.
///
/// Hint: chapter 3, its opening: the drawing of a vertex's fan and its weights.
pub fn vertex_normals(positions: &[Vec3], triangles: &[[u32; 3]]) -> Vec<Vec3> {
    todo!()
}
