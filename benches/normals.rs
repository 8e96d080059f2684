//! Cost of one shading-normal evaluation per method (chapter 4's cost figure, charted in
//! chapter 7): flat, blended by true barycentrics, blended by the tutorial's u/v.
//!
//! Run: `cargo bench --bench normals`

use criterion::{criterion_group, criterion_main, Criterion};
use smoothray::normals::{corner_normals, Weighting};
use smoothray::shading::{shading_normal, Normals};
use smoothray::teapot::teapot;
use std::hint::black_box;

fn normal_evaluation(c: &mut Criterion) {
    let mesh = teapot(8).expect("the teapot builds");
    let corners = corner_normals(&mesh, Weighting::Area, None).normals;
    // Hits spread over every triangle, at a fixed interior point of each.
    let hits: Vec<(usize, [f32; 3], glam::Vec3)> = (0..mesh.triangles.len())
        .map(|t| {
            let [a, b, c] = mesh.corners(t);
            let bary = [0.2, 0.3, 0.5];
            (t, bary, a * bary[0] + b * bary[1] + c * bary[2])
        })
        .collect();
    let mut group = c.benchmark_group("shading_normal");
    group.throughput(criterion::Throughput::Elements(hits.len() as u64));
    for (name, method) in [
        ("flat", Normals::Flat),
        ("barycentric", Normals::Interpolated(&corners)),
        ("article_uv", Normals::ArticleUv(&corners)),
    ] {
        group.bench_function(name, |bench| {
            bench.iter(|| {
                let mut sum = glam::Vec3::ZERO;
                for &(t, bary, p) in &hits {
                    sum += shading_normal(&mesh, t, bary, p, black_box(method));
                }
                black_box(sum)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, normal_evaluation);
criterion_main!(benches);
