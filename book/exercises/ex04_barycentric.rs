// Exercise 4 (chapter 4, u/v against barycentrics). Write the function below, then grade it:
//
//     cargo run --release --bin exercise -- check ex04
//
// Keep the signature: the grader calls it by this name and type.

use glam::Vec3;

/// The barycentric weights `[w_a, w_b, w_c]` of a point `p` in the plane of the triangle
/// `a`, `b`, `c`: the numbers that rebuild it, p = w_a a + w_b b + w_c c, with
/// w_a + w_b + w_c = 1.
///
/// - Each weight belongs to its corner: at p = a the answer is [1, 0, 0].
/// - Outside the triangle a weight is negative; keep it so (don't clamp).
/// - The grader's triangles all have an area.
///
/// Hint: chapter 4, "The two methods in code": the weight of a corner is the area of the sub-triangle
/// opposite it, over the whole triangle's. The tutorial's u/v projection is not this.
pub fn barycentric(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> [f32; 3] {
    todo!()
}
