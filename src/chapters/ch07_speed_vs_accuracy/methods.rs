//! Chapter 7's rungs: how each point of the sweep gets its geometry and shading normals.

use super::CURVED_MAX_TESSELLATION;
use crate::geometry::mesh::Mesh;
use crate::geometry::normals::Weighting;
use crate::render::surface_point::{Interpolation, ShadingNormals};
use crate::trace::world::TracedAs;

/// A recipe for a scene: its geometry (the mesh, a curved mesh, the exact surface) and its
/// shading normals (flat, or corner normals by a weighting blended by an interpolation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShadingMethod {
    /// What the mesh is traced as.
    pub geometry: TracedAs,
    /// How corner normals are summed; `None` is flat shading.
    pub weighting: Option<Weighting>,
    /// How they are blended across a triangle.
    pub interpolation: Interpolation,
}

impl ShadingMethod {
    /// Every method the chapter sweeps: on the mesh, flat, the tutorial's u/v (area weights,
    /// as the tutorial), and true barycentrics with each of chapter 3's weightings; then Phong
    /// tessellation and PN triangles (area weights, barycentrics), and the exact surface.
    pub fn all() -> Vec<ShadingMethod> {
        let mesh = |weighting, interpolation| ShadingMethod {
            geometry: TracedAs::Mesh,
            weighting,
            interpolation,
        };
        let mut methods = vec![
            mesh(None, Interpolation::Barycentric),
            mesh(Some(Weighting::Area), Interpolation::Article),
        ];
        for w in [
            Weighting::Uniform,
            Weighting::Area,
            Weighting::Angle,
            Weighting::Max,
        ] {
            methods.push(mesh(Some(w), Interpolation::Barycentric));
        }
        for geometry in [TracedAs::Phong, TracedAs::Pn, TracedAs::Exact] {
            methods.push(ShadingMethod {
                geometry,
                weighting: Some(Weighting::Area),
                interpolation: Interpolation::Barycentric,
            });
        }
        methods
    }

    /// The adaptive teapot's shading (chapter 11): angle-weighted vertex normals blended by
    /// barycentrics, on the mesh.
    pub fn adaptive() -> ShadingMethod {
        ShadingMethod {
            geometry: TracedAs::Mesh,
            weighting: Some(crate::measure::adaptive_rates::ADAPTIVE_WEIGHTING),
            interpolation: Interpolation::Barycentric,
        }
    }

    /// Whether the sweep measures this method at tessellation `n` (the exact surface is
    /// measured once per surface, apart from the tessellations).
    pub fn swept_at(&self, n: u32) -> bool {
        match self.geometry {
            TracedAs::Mesh => true,
            TracedAs::Phong | TracedAs::Pn => n <= CURVED_MAX_TESSELLATION,
            TracedAs::Exact => false,
        }
    }

    /// A stable name: `flat`, `article_uv_area`, `barycentric_angle`, …, `phong`, `pn`, `exact`.
    pub fn name(&self) -> String {
        match self.geometry {
            TracedAs::Mesh => {}
            TracedAs::Phong => return "phong".into(),
            TracedAs::Pn => return "pn".into(),
            TracedAs::Exact => return "exact".into(),
        }
        let Some(w) = self.weighting else {
            return "flat".into();
        };
        let w = serde_json::to_value(w)
            .ok()
            .and_then(|v| v.as_str().map(str::to_owned))
            .unwrap_or_default();
        match self.interpolation {
            Interpolation::Article => format!("article_uv_{w}"),
            Interpolation::Barycentric => format!("barycentric_{w}"),
        }
    }

    /// The shading normals this recipe gives `mesh`.
    pub fn normals(&self, mesh: &Mesh) -> ShadingNormals {
        match self.weighting {
            None => ShadingNormals::Flat,
            Some(w) => ShadingNormals::smooth(mesh, w, None, self.interpolation),
        }
    }
}
