// Exercise 6 (chapter 6, the reflective material). Write the function below, then grade it:
//
//     cargo run --release --bin exercise -- check ex06
//
// Keep the signature: the grader calls it by this name and type.

use glam::Vec3;

/// The direction a ray travelling along `direction` (a unit vector, towards the surface)
/// leaves a mirror with unit normal `normal`: the part of the direction along the normal
/// changes sign, the part along the surface stays.
///
/// - The answer is a unit vector, on the side of the surface the ray came from.
///
/// Hint: chapter 6, "Reflections into the surface" and its drawing of the mirror.
pub fn reflect(direction: Vec3, normal: Vec3) -> Vec3 {
    todo!()
}
