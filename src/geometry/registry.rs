//! Every mesh a chapter can be given, resolved in one place: `--mesh NAME` (or the path of an
//! OBJ file) at a tessellation, or at a triangle count for chapter 8. What the loader had to
//! say comes back with the mesh, for every chapter to print.

use crate::error::{Error, Result};
use crate::geometry::mesh::Mesh;
use crate::geometry::{obj, shapes, teapot};
use std::path::{Path, PathBuf};

/// The mesh names `--mesh` accepts besides a path.
pub const MESH_NAMES: &str = "teapot, sphere, icosphere, torus, cube, bench-torus, bench-sphere";

/// A mesh by name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MeshName {
    /// Newell's teapot: n × n quads per patch.
    Teapot,
    /// A UV sphere: 4n slices, 2n stacks.
    Sphere,
    /// A subdivided icosahedron about as fine as the sphere.
    Icosphere,
    /// A torus around y: 4n × 2n quads.
    Torus,
    /// A cube: n × n quads per face.
    Cube,
    /// The Embree benchmark's torus (chapter 8), exactly as its C code builds it.
    BenchTorus,
    /// The Embree benchmark's UV sphere.
    BenchSphere,
    /// A Wavefront OBJ file.
    Obj(PathBuf),
}

impl MeshName {
    /// Parses `--mesh`: a name from `MESH_NAMES`, or the path of an `.obj` file (or any file
    /// that exists).
    pub fn parse(name: &str) -> Result<MeshName> {
        crate::ray_path!();
        Ok(match name {
            "teapot" => MeshName::Teapot,
            "sphere" => MeshName::Sphere,
            "icosphere" => MeshName::Icosphere,
            "torus" => MeshName::Torus,
            "cube" => MeshName::Cube,
            "bench-torus" => MeshName::BenchTorus,
            "bench-sphere" => MeshName::BenchSphere,
            path if path.to_ascii_lowercase().ends_with(".obj") || Path::new(path).exists() => {
                MeshName::Obj(PathBuf::from(path))
            }
            other => {
                return Err(Error::new(format!(
                    "unknown mesh '{other}': expected {MESH_NAMES}, or the path of an .obj file"
                )))
            }
        })
    }

    /// The name as `--mesh` spells it (a path as given).
    pub fn label(&self) -> String {
        crate::ray_path!();
        match self {
            MeshName::Teapot => "teapot".into(),
            MeshName::Sphere => "sphere".into(),
            MeshName::Icosphere => "icosphere".into(),
            MeshName::Torus => "torus".into(),
            MeshName::Cube => "cube".into(),
            MeshName::BenchTorus => "bench-torus".into(),
            MeshName::BenchSphere => "bench-sphere".into(),
            MeshName::Obj(path) => path.display().to_string(),
        }
    }

    /// Whether this is one of the Embree benchmark's meshes, traced with its own camera.
    pub fn is_bench(&self) -> bool {
        crate::ray_path!();
        matches!(self, MeshName::BenchTorus | MeshName::BenchSphere)
    }
}

/// How fine a mesh is asked to be.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resolution {
    /// `--tessellation n`: the shape's own parameter (see `MeshName`'s variants).
    Tessellation(u32),
    /// About this many triangles (chapter 8's `--triangles`): the benchmark meshes exactly
    /// (`torus` and `sphere` mean the benchmark's here), the teapot at the nearest n.
    Triangles(usize),
}

/// A mesh with what the loader had to say.
#[derive(Debug)]
pub struct LoadedMesh {
    /// The mesh.
    pub mesh: Mesh,
    /// Warnings that did not stop the load (a missing `.mtl`); every chapter prints them.
    pub warnings: Vec<String>,
}

/// Builds or loads `name` at `resolution`.
pub fn load(name: &MeshName, resolution: Resolution) -> Result<LoadedMesh> {
    crate::ray_path!();
    let mesh = match (name, resolution) {
        (MeshName::Obj(path), _) => {
            let file = obj::load_obj(path)?;
            return Ok(LoadedMesh {
                mesh: file.mesh,
                warnings: file.warnings,
            });
        }
        (MeshName::Teapot, Resolution::Tessellation(n)) => teapot::teapot(n),
        (MeshName::Sphere, Resolution::Tessellation(n)) => shapes::uv_sphere(n),
        (MeshName::Icosphere, Resolution::Tessellation(n)) => shapes::icosphere(icosphere_level(n)),
        (MeshName::Torus, Resolution::Tessellation(n)) => shapes::torus(n),
        (MeshName::Cube, Resolution::Tessellation(n)) => shapes::cube(n),
        // 16 n² triangles, as many as the torus and the sphere at the same n.
        (MeshName::BenchTorus, Resolution::Tessellation(n)) => {
            shapes::bench_torus(16 * n as usize * n as usize)
        }
        (MeshName::BenchSphere, Resolution::Tessellation(n)) => {
            shapes::bench_sphere(16 * n as usize * n as usize)
        }
        (MeshName::BenchTorus | MeshName::Torus, Resolution::Triangles(t)) => {
            shapes::bench_torus(t)
        }
        (MeshName::BenchSphere | MeshName::Sphere, Resolution::Triangles(t)) => {
            shapes::bench_sphere(t)
        }
        (MeshName::Teapot, Resolution::Triangles(t)) => {
            // The teapot has 32 patches of 2n² triangles, less 8n at the poles: about 64 n².
            teapot::teapot(((t as f64 / 64.0).sqrt().round() as u32).clamp(1, 256))
        }
        (other, Resolution::Triangles(_)) => Err(Error::new(format!(
            "--triangles works with bench-torus, bench-sphere, torus, sphere or teapot, not '{}'",
            other.label()
        ))),
    }?;
    Ok(LoadedMesh {
        mesh,
        warnings: Vec::new(),
    })
}

/// Parses and loads `name` at tessellation `n`: what most chapters call.
pub fn load_named(name: &str, n: u32) -> Result<LoadedMesh> {
    crate::ray_path!();
    load(&MeshName::parse(name)?, Resolution::Tessellation(n))
}

/// The icosphere subdivision level whose equator has about as many edges as the UV sphere's
/// `4n` slices (the icosahedron's equator has 5 · 2^level).
pub fn icosphere_level(n: u32) -> u32 {
    crate::ray_path!();
    ((4.0 * n as f64 / 5.0).log2().round().max(0.0) as u32).min(8)
}
