// Exercise 9 (chapter 9, stability). Write the function below, then grade it:
//
//     cargo run --release --bin exercise -- check ex09
//
// Keep the signature: the grader calls it by this name and type.

use glam::Vec3;

/// Where the ray `origin + t · direction` meets the triangle `a`, `b`, `c`: `Some((t,
/// [w_a, w_b, w_c]))` with t > 0 and the hit's barycentric weights (each ≥ 0, summing to 1),
/// or `None`.
///
/// - The triangle is two-sided: it is hit from either side.
/// - A ray aimed exactly at an edge two triangles share must hit at least one of them: the
///   grader shoots such rays through a sheet of triangles and counts the ones that slip
///   through (chapter 9's leaks).
///
/// Hint: chapter 9, "Why the classic test leaks" and "The watertight test": it moves to the
/// ray's frame first.
pub fn ray_triangle(origin: Vec3, direction: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Option<(f32, [f32; 3])> {
    todo!()
}
