//! Chapter 8's sweep: each mesh traced by brute force and through the BVH, and the sweep as
//! files: the CSV and the two charts (throughput, build time).

use super::{trace_primary, trace_primary_brute_force, Eye};
use crate::error::Result;
use crate::geometry::mesh::Mesh;
use crate::io::chart::{write_chart, Chart, Series, SeriesLabelPosition};
use crate::io::files::write_csv;
use crate::measure::cost::median_time;
use crate::trace::bvh::Bvh;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// One point of the sweep: a mesh traced by brute force and through the BVH.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SweepPoint {
    /// `bench-torus` or `teapot`.
    pub mesh: String,
    /// Triangles in the mesh.
    pub triangles: usize,
    /// Median BVH build time, all threads.
    pub build_ms: f64,
    /// Primary rays per second through the BVH, all threads, millions.
    pub bvh_mrays_per_s: f64,
    /// Primary rays per second testing every triangle, all threads, millions.
    pub brute_force_mrays_per_s: f64,
    /// Rays the brute-force figure traced (every k-th pixel, so huge meshes finish).
    pub brute_force_rays: u64,
    /// Of those rays, how many the BVH and brute force disagree on (hit or miss, or distance).
    pub disagreements: u64,
}

/// Brute force is timed on at most this many triangle tests per point: plenty for a figure three
/// orders of magnitude below the BVH's, and a small part of the chapter's time (see
/// the performance notes (book/src/performance.md, "What the code's comments measured")).
const BRUTE_FORCE_BUDGET: usize = 50_000_000;

/// Measures one mesh both ways at `width × height`.
pub fn sweep_point(mesh: &Mesh, eye: &Eye, width: u32, height: u32, reps: usize) -> SweepPoint {
    let (build_s, bvh) = median_time(reps, || Bvh::build(&mesh.positions, &mesh.triangles));
    let (trace_s, sum) = median_time(reps, || trace_primary(&bvh, eye, width, height));
    let pixels = (width * height) as usize;
    let stride = (pixels * mesh.triangles.len())
        .div_ceil(BRUTE_FORCE_BUDGET)
        .max(1);
    let start = Instant::now();
    let brute = trace_primary_brute_force(mesh, eye, width, height, stride);
    let brute_s = start.elapsed().as_secs_f64();
    // The same rays through the BVH: both must find the same nearest distance.
    let disagreements = (0..width * height)
        .step_by(stride)
        .zip(&brute)
        .filter(|&(p, slow)| {
            let ray = eye.ray(p % width, p / width, width, height);
            let fast = bvh.intersect(&ray, f32::INFINITY).map(|h| h.t);
            match (fast, slow.map(|s| s.1)) {
                (Some(a), Some(b)) => a != b,
                (None, None) => false,
                _ => true,
            }
        })
        .count() as u64;
    SweepPoint {
        mesh: mesh.name.clone(),
        triangles: mesh.triangles.len(),
        build_ms: build_s * 1e3,
        bvh_mrays_per_s: sum.rays as f64 / trace_s / 1e6,
        brute_force_mrays_per_s: brute.len() as f64 / brute_s / 1e6,
        brute_force_rays: brute.len() as u64,
        disagreements,
    }
}

/// Writes the sweep's CSV and its two charts (throughput, build time) next to `image`.
pub fn write_sweep(points: &[SweepPoint], image: &Path) -> Result<[PathBuf; 3]> {
    let stem = image.with_extension("");
    let stem = stem.display();
    let (csv, speed, build) = (
        PathBuf::from(format!("{stem}.csv")),
        PathBuf::from(format!("{stem}_throughput.png")),
        PathBuf::from(format!("{stem}_build.png")),
    );
    write_csv(&csv, points)?;
    let series = |mesh: &str, label: &str, y: fn(&SweepPoint) -> f64| Series {
        name: format!("{label}, {mesh}"),
        points: points
            .iter()
            .filter(|p| p.mesh == mesh)
            .map(|p| (p.triangles as f64, y(p)))
            .collect(),
        line: true,
    };
    let meshes = ["bench-torus", "teapot"];
    write_chart(
        &Chart {
            title: "Primary rays per second: BVH vs testing every triangle".into(),
            x_label: "triangles".into(),
            y_label: "million rays per second (all threads)".into(),
            series: meshes
                .iter()
                .flat_map(|m| {
                    [
                        series(m, "BVH", |p| p.bvh_mrays_per_s),
                        series(m, "brute force", |p| p.brute_force_mrays_per_s),
                    ]
                })
                .collect(),
            highlight: None,
            legend: SeriesLabelPosition::LowerLeft,
        },
        &speed,
    )?;
    write_chart(
        &Chart {
            title: "BVH build time".into(),
            x_label: "triangles".into(),
            y_label: "build time (ms, all threads)".into(),
            series: meshes
                .iter()
                .map(|m| series(m, "build", |p| p.build_ms))
                .collect(),
            highlight: None,
            legend: SeriesLabelPosition::UpperLeft,
        },
        &build,
    )?;
    Ok([csv, speed, build])
}
