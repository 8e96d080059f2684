//! smoothray: a step-by-step CPU ray tracer that shows how triangle meshes go from faceted to
//! smooth, and measures every step. Modules follow the chapters; see README.md for the tour.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod barycentric;
pub mod bezier;
pub mod bvh;
pub mod camera;
pub mod chapters;
pub mod chart;
pub mod cli;
pub mod compare;
pub mod error;
pub mod figures;
pub mod golden;
pub mod material;
pub mod mesh;
pub mod normals;
pub mod obj;
pub mod output;
pub mod picture;
pub mod progress;
pub mod ray;
pub mod render;
pub mod report;
pub mod scene;
pub mod secondary;
pub mod shading;
pub mod shapes;
pub mod stats;
pub mod surface;
pub mod teapot;
pub mod triangle;
