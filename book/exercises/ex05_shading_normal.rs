// Exercise 5 (chapter 5, smooth shading). Write the function below, then grade it:
//
//     cargo run --release --bin exercise -- check ex05
//
// Keep the signature: the grader calls it by this name and type.

use glam::Vec3;

/// The shading normal at a point of a triangle: its three corner normals `corners` (unit
/// vectors, for corners a, b, c) blended by the point's barycentric weights `barycentric`
/// (`[w_a, w_b, w_c]`, summing to 1), as a unit vector.
///
/// - `barycentric[k]` weighs `corners[k]`.
/// - The grader's corner normals never cancel.
///
/// Hint: chapter 5, "The shading normal in code".
pub fn shading_normal(corners: [Vec3; 3], barycentric: [f32; 3]) -> Vec3 {
    todo!()
}
