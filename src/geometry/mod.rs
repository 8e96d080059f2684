//! What the surfaces are: meshes and the exact surfaces they approximate.
//!
//! - [`mesh`]: indexed triangle meshes and the welder that shares seam vertices.
//! - [`bounds`]: axis-aligned bounds, of a mesh or of the exact surface behind it.
//! - [`registry`]: every `--mesh` name (and OBJ paths) resolved in one place, with warnings.
//! - [`teapot`]: Newell's 32 Bézier patches, tessellated on demand.
//! - [`adaptive`]: the teapot at a rate of its own per patch and direction, crack-free.
//! - [`bezier`]: one bicubic Bézier patch: position, partial derivatives, normal, area.
//! - [`shapes`]: spheres, the torus, the cube and the Embree benchmark's meshes.
//! - [`obj`]: Wavefront OBJ files, every error naming its line.
//! - [`polygon`]: polygons made triangles by ear clipping (an OBJ's faces).
//! - [`surface`]: the exact surface behind a mesh, for exact normals at any hit.
//! - [`curved`]: Phong tessellation and PN triangles: curved sub-triangles from vertex normals.
//! - [`normals`]: face normals by the cross product, vertex normals by four weightings.
//! - [`barycentric`]: true barycentrics and the tutorial's u/v projection.

pub mod adaptive;
pub mod barycentric;
pub mod bezier;
pub mod bounds;
pub mod curved;
pub mod mesh;
pub mod normals;
pub mod obj;
pub mod polygon;
pub mod registry;
pub mod shapes;
pub mod surface;
pub mod teapot;
