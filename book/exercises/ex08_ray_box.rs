// Exercise 8 (chapter 8, acceleration). Write the function below, then grade it:
//
//     cargo run --release --bin exercise -- check ex08
//
// Keep the signature: the grader calls it by this name and type.

use glam::Vec3;

/// The slab test: the distance t at which the ray `origin + t · direction` enters the box
/// from `min` to `max`, given `inverse_direction` = 1 / direction (per component).
///
/// - A ray that starts inside the box enters at 0.
/// - `None` when the ray misses the box, when the box is behind it, or when its entry is
///   greater than `t_max` (the nearest hit found so far). No widening of the exit is asked for.
/// - A direction component may be 0 (so its inverse is ±∞), and any may be negative.
///
/// Hint: chapter 8, "The slab test" and its drawing.
pub fn ray_box(origin: Vec3, inverse_direction: Vec3, min: Vec3, max: Vec3, t_max: f32) -> Option<f32> {
    todo!()
}
