//! Cost of one hit's normals per method (chapter 4's cost figure, charted in chapter 7): the
//! face normal plus a shading normal that is flat, blended by true barycentrics, or blended by
//! the tutorial's u/v.
//!
//! Run: `cargo bench --bench normals`

use criterion::{criterion_group, criterion_main, Criterion};
use smoothray::geometry::normals::Weighting;
use smoothray::geometry::teapot::teapot;
use smoothray::measure::cost::sample_hits;
use smoothray::render::surface_point::{normals_at, Interpolation, ShadingNormals};
use std::hint::black_box;

fn normal_evaluation(c: &mut Criterion) {
    let mesh = teapot(8).expect("the teapot builds");
    // Hits spread over every triangle, at a fixed interior point of each.
    let hits = sample_hits(&mesh, usize::MAX);
    let smooth = |i| ShadingNormals::smooth(&mesh, Weighting::Area, None, i);
    let mut group = c.benchmark_group("shading_normal");
    group.throughput(criterion::Throughput::Elements(hits.len() as u64));
    for (name, normals) in [
        ("flat", ShadingNormals::Flat),
        ("barycentric", smooth(Interpolation::Barycentric)),
        ("article_uv", smooth(Interpolation::Article)),
    ] {
        group.bench_function(name, |bench| {
            bench.iter(|| {
                let mut sum = glam::Vec3::ZERO;
                for (hit, p) in &hits {
                    sum += normals_at(&mesh, hit, *p, black_box(&normals))[1];
                }
                black_box(sum)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, normal_evaluation);
criterion_main!(benches);
