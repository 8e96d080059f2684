//! What each chapter renders and measures, one file per chapter named like its binary
//! (`chapters/ch01_cross_product.rs` parses flags; `src/chapters/ch01_cross_product.rs` holds
//! the scenes, the figures and the goldens). The binaries, the tests, the tour and the report
//! all go through `CHAPTERS`; what chapters share is in `common`.

pub mod ch01_cross_product;
pub mod ch02_flat_shading;
pub mod ch03_vertex_normals;
pub mod ch04_uv_vs_barycentric;
pub mod ch05_smooth_shading;
pub mod ch06_reflective;
pub mod ch07_speed_vs_accuracy;
pub mod ch08_acceleration;
pub mod ch09_stability;
pub mod ch10_curved_silhouettes;
pub mod ch11_adaptive;
pub mod common;
pub mod goldens;

use crate::error::Result;
use crate::io::cli::CommonArgs;
use crate::io::figures::Figures;
use crate::render::settings::DEFAULT_DEPTH;
use crate::render::surface_point::Interpolation;
use goldens::Golden;

/// A chapter as the tour, the report and the golden tests see it.
pub struct Chapter {
    /// Its number.
    pub number: u32,
    /// The binary's name, e.g. `ch01_cross_product`.
    pub name: &'static str,
    /// Runs the chapter with the shared flags (its own flags at their defaults).
    pub run: fn(&CommonArgs) -> Result<Figures>,
    /// The key in its figures that sums it up.
    pub key_figure: &'static str,
    /// Its idea in a sentence (for the tour and the report).
    pub idea: &'static str,
    /// Its golden images.
    pub goldens: &'static [&'static Golden],
}

/// Half the tour's image size (320 × 240 at its default 640 × 480): where the tour measures
/// its sweeps and plans, so that it stays quick and a smaller tour is smaller throughout.
fn half_size(a: &CommonArgs) -> (u32, u32) {
    ((a.width / 2).max(1), (a.height / 2).max(1))
}

/// Every chapter, in order.
pub const CHAPTERS: &[Chapter] = &[
    Chapter {
        number: 1,
        name: "ch01_cross_product",
        run: ch01_cross_product::run,
        key_figure: "area_error_percent",
        idea: "A triangle's face normal is the cross product of two edges; its winding decides which way it points.",
        goldens: &[&ch01_cross_product::GOLDEN],
    },
    Chapter {
        number: 2,
        name: "ch02_flat_shading",
        run: ch02_flat_shading::run,
        key_figure: "render_ms",
        idea: "One normal per triangle: Phong lighting shows every facet of the teapot.",
        goldens: &[&ch02_flat_shading::GOLDEN],
    },
    Chapter {
        number: 3,
        name: "ch03_vertex_normals",
        run: |a| ch03_vertex_normals::run(a, ch03_vertex_normals::DEFAULT_CREASE_DEG),
        key_figure: "two_sided_sheet_fallbacks",
        idea: "A vertex normal is the sum of its faces' normals; the weights (uniform, area, angle, Max) decide how good it is.",
        goldens: &[
            &ch03_vertex_normals::CUBE_NO_CREASE,
            &ch03_vertex_normals::CUBE_CREASE,
        ],
    },
    Chapter {
        number: 4,
        name: "ch04_uv_vs_barycentric",
        run: ch04_uv_vs_barycentric::run,
        key_figure: "teapot_mean_deg",
        idea: "The tutorial's u/v (acos of a projection) against true barycentric coordinates: where and by how much it is wrong.",
        goldens: &[&ch04_uv_vs_barycentric::GOLDEN],
    },
    Chapter {
        number: 5,
        name: "ch05_smooth_shading",
        run: |a| {
            ch05_smooth_shading::run(
                a,
                crate::geometry::normals::Weighting::Area,
                Interpolation::Barycentric,
            )
        },
        key_figure: "smooth_mean_deg",
        idea: "Corner normals blended across each triangle: the facets vanish, the silhouette stays polygonal.",
        goldens: &[
            &ch05_smooth_shading::SMOOTH,
            &ch05_smooth_shading::ARTICLE_UV,
        ],
    },
    Chapter {
        number: 6,
        name: "ch06_reflective",
        run: |a| ch06_reflective::run(a, ch06_reflective::DEFAULT_REFLECTANCE, DEFAULT_DEPTH),
        key_figure: "robust_acne_pixels_worst_render",
        idea: "A mirror teapot, and secondary rays that stay stable: robust offsets, reflections bent above the surface, Hanika's terminator fix.",
        goldens: &[
            &ch06_reflective::FLAT,
            &ch06_reflective::SMOOTH,
            &ch06_reflective::BELOW_SURFACE_UNBENT,
            &ch06_reflective::TERMINATOR_FLAT,
            &ch06_reflective::TERMINATOR_HANIKA,
        ],
    },
    Chapter {
        number: 7,
        name: "ch07_speed_vs_accuracy",
        // The tour times each point once at half its size, so that it stays quick; the chapter
        // alone sweeps at its image size and takes the median of DEFAULT_REPS (or --reps)
        // renders. Every sweep point is kept.
        run: |a| ch07_speed_vs_accuracy::run(a, None, 1, Some(half_size(a))),
        key_figure: "cheapest_within_1_deg",
        idea: "Every method at every tessellation, cost against error, the Pareto front and the cheapest point within a budget.",
        goldens: &[],
    },
    Chapter {
        number: 8,
        name: "ch08_acceleration",
        // The tour sweeps up to 10^5 triangles; the chapter alone goes to 10^6.
        run: |a| ch08_acceleration::run(a, Some(100_000), false, 3),
        key_figure: "largest_teapot_bvh_speedup",
        idea: "Brute force against a BVH, from 100 to a million triangles, beside Embree.",
        goldens: &[],
    },
    Chapter {
        number: 9,
        name: "ch09_stability",
        run: ch09_stability::run,
        key_figure: "watertight_leaks",
        idea: "Rays aimed exactly where methods fail: shared edges and vertices, far from the origin, at tiny and huge scales.",
        goldens: &[&ch09_stability::GOLDEN],
    },
    Chapter {
        number: 10,
        name: "ch10_curved_silhouettes",
        // The tour measures at half its size so that it stays quick; the chapter alone measures at
        // its image size.
        run: |a| ch10_curved_silhouettes::run(a, Some(half_size(a))),
        key_figure: "exact_ratio_to_mesh_n8",
        idea: "The exact teapot traced directly, and meshes curved by Phong tessellation and PN triangles: the outline measured against the truth.",
        goldens: &[
            &ch10_curved_silhouettes::FLAT,
            &ch10_curved_silhouettes::SMOOTH,
            &ch10_curved_silhouettes::PHONG,
            &ch10_curved_silhouettes::PN,
            &ch10_curved_silhouettes::EXACT,
        ],
    },
    Chapter {
        number: 11,
        name: "ch11_adaptive",
        // The tour measures at half its size so that it stays quick; the chapter alone measures at
        // its image size.
        run: |a| ch11_adaptive::run(a, Some(half_size(a))),
        key_figure: "min_ratio_to_best_uniform",
        idea: "Each patch at its own rates, chosen to meet a measured normal-error budget with fewer triangles than any uniform n.",
        goldens: &[&ch11_adaptive::ADAPTIVE_WIRE, &ch11_adaptive::UNIFORM_WIRE],
    },
];
