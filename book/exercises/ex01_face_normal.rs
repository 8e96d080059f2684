// Exercise 1 (chapter 1, the cross product). Write the function below, then grade it:
//
//     cargo run --release --bin exercise -- check ex01
//
// Keep the signature: the grader calls it by this name and type.

use glam::Vec3;

/// The unit normal of the triangle with corners `a`, `b`, `c`.
///
/// - It points to the side from which a, b, c are seen counter-clockwise (the tracer's front
///   faces are counter-clockwise), and has length 1.
/// - A triangle with no area (its corners on one line) has no side: give `Vec3::ZERO`, never
///   NaN.
///
/// Hint: chapter 1, its opening (the drawing of the winding and Listing 1.1): the normal is the cross product of two edges leaving one
/// corner, and the order of the product decides the side.
pub fn face_normal(a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    todo!()
}
