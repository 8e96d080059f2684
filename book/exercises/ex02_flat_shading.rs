// Exercise 2 (chapter 2, flat shading). Write the function below, then grade it:
//
//     cargo run --release --bin exercise -- check ex02
//
// Keep the signature: the grader calls it by this name and type.

use glam::Vec3;
use smoothray::render::material::Phong;

/// The light one lamp sends towards the eye from a point with unit normal `normal`, per unit
/// of the lamp's intensity: Phong's model without its ambient term.
///
/// - `to_light` and `to_eye` are unit vectors from the point towards the lamp and the eye.
/// - Diffuse (Lambert): `material.diffuse` × cos × `material.color`, where cos = n · l.
/// - Highlight (Phong): `material.specular` × (r · e)^`material.shininess`, white, where
///   r = 2 (n · l) n − l is the light's mirror direction and r · e is clamped at 0.
/// - A lamp below the horizon (n · l ≤ 0) sends nothing: give `Vec3::ZERO`.
///
/// Hint: chapter 2, its opening and its listing of `Phong::direct`.
pub fn phong(normal: Vec3, to_light: Vec3, to_eye: Vec3, material: &Phong) -> Vec3 {
    todo!()
}
