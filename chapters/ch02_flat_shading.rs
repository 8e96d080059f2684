//! Chapter 2 — flat shading (the tutorial's fig. 1).
//!
//! One normal per triangle: the face normal of chapter 1, lit by two point lights (diffuse and
//! a specular highlight) with hard shadows. Every facet has one colour, so the teapot looks cut
//! from gemstone: look at the highlight breaking into tiles and the jagged silhouette of shading
//! along the body. Chapter 5 removes the facets by interpolating vertex normals.
//!
//! Run: `cargo run --release --bin ch02_flat_shading -- --tessellation 8`

use clap::Parser;
use smoothray::cli::{self, CommonArgs};
use smoothray::figures::Figures;
use smoothray::{chapters, output, render};
use std::time::Instant;

/// The teapot with one normal per triangle, Phong-lit, hard shadows.
#[derive(Parser)]
#[command(version, about)]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
}

fn main() {
    let args: Args = cli::parse();
    cli::run(|| {
        let a = &args.common;
        let loaded = cli::load_mesh(&a.mesh, a.tessellation)?;
        loaded
            .warnings
            .iter()
            .for_each(|w| eprintln!("warning: {w}"));
        let start = Instant::now();
        let scene = chapters::ch02_scene(loaded.mesh);
        let build_ms = start.elapsed().as_secs_f64() * 1e3;

        let start = Instant::now();
        let image = render::render(&scene, a.width, a.height, a.samples).to_rgb8();
        let render_ms = start.elapsed().as_secs_f64() * 1e3;
        let path = a.out_path("ch02_flat_shading");
        output::write_png(&path, &image)?;

        let mut figures = Figures::new("ch02_flat_shading");
        figures
            .set("mesh", &scene.mesh.name)
            .set("tessellation", a.tessellation)
            .set("triangles", scene.mesh.triangles.len())
            .set("shading", "flat")
            .set("image", path.display().to_string())
            .set("width", a.width)
            .set("height", a.height)
            .set("samples_per_pixel", a.samples * a.samples)
            .set("bvh_build_ms", build_ms)
            .set("render_ms", render_ms);
        figures.print(a.json);
        Ok(())
    });
}
