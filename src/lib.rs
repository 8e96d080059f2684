//! smoothray: a step-by-step CPU ray tracer that shows how triangle meshes go from faceted to
//! smooth, and measures every step. The folders are the layers, each using only those above it
//! in this list (README.md draws the same map; the book's first page follows a camera ray
//! through it; the suite's `structure` test reads this list and enforces it):
//!
//! - [`pages`]: where the heap's blocks live: large ones on pages of their own, given back
//!   when freed (the allocator, and the library's one `unsafe` file).
//! - [`error`]: errors as values, one line that names the input; every layer returns them.
//! - [`progress`]: progress bars on stderr for long work, from the pixel loop up.
//! - [`ray_path`](mod@ray_path): which files a ray runs through, recorded for the suite (`ray-path` feature).
//! - [`geometry`]: what the surfaces are: meshes, the teapot's patches, shapes, OBJ files,
//!   face and vertex normals, and the exact surface behind each mesh.
//! - [`trace`]: rays meeting geometry: the triangle tests, the hierarchy, the exact patches and
//!   shapes, the props' shapes, and the world that owns a mesh and what traces it together,
//!   among the props: one hit per ray.
//! - [`render`]: from a camera ray to a pixel's colour: camera, scene, integrator, surface
//!   points and their normals, materials, how the props look.
//! - [`measure`]: the figures: angle statistics, per-pixel normal errors, image metrics,
//!   silhouettes, distances to the exact surface, the exact intersector's failures, cost.
//! - [`io`]: what goes in and out: flags, figures as tables or JSON, images, charts, CSV.
//! - [`chapters`]: the chapters, each a module with its scenes, figures and goldens.
//! - [`tools`]: the reader's tools over every chapter: golden checks, compare, the report.
// No `unsafe` but in `pages` (the suite's `structure` test checks it).
#![deny(unsafe_code)]
#![warn(missing_docs)]

pub mod chapters;
pub mod error;
pub mod geometry;
pub mod io;
pub mod measure;
#[allow(unsafe_code)]
pub mod pages;
pub mod progress;
pub mod ray_path;
pub mod render;
pub mod tools;
pub mod trace;
