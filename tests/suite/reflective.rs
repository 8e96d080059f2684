//! Chapter 6: acne, below-surface reflections and the shadow terminator, counted on small
//! renders and snapshotted; and the pieces (offsets, bend, Hanika's point, spheres) checked
//! against exact arithmetic.
//!
//! Here the three tables, snapshotted (their snapshots are named for this file): acne under
//! each offset, below-surface reflections before and after the bend, and the terminator with
//! and without Hanika's point. One part a file besides:
//!
//! - `shortcuts.rs`: what chapter 6 traces again, and packets, give the whole render's image;
//! - `mirror_scene.rs`: the mirror's depth and reflectance, and the nearest thing a ray meets;
//! - `exact_arithmetic.rs`: the offsets, the bend and Hanika's point against exact arithmetic,
//!   and spheres far out hit precisely.
//!
//! What they share is here: the render size, the teapot and a flat sheet.

mod exact_arithmetic;
mod mirror_scene;
mod shortcuts;

use glam::Vec3;
use smoothray::chapters::ch06_reflective::{
    acne_table, below_surface, differing_pixels, scene, terminator_table, DEFAULT_REFLECTANCE,
    TRANSLATIONS,
};
use smoothray::geometry::mesh::Mesh;
use smoothray::render::settings::DEFAULT_DEPTH;
use smoothray::trace::ray::RayOffset;
use smoothray::trace::world::TracedAs;

const SIZE: (u32, u32) = (160, 120);

fn teapot() -> smoothray::geometry::mesh::Mesh {
    smoothray::geometry::teapot::teapot(8).unwrap()
}

/// A square sheet of side 2 in the plane y = 0, centred on the origin, facing up.
fn sheet() -> Mesh {
    let positions = vec![
        Vec3::new(-1.0, 0.0, -1.0),
        Vec3::new(1.0, 0.0, -1.0),
        Vec3::new(1.0, 0.0, 1.0),
        Vec3::new(-1.0, 0.0, 1.0),
    ];
    Mesh::new("sheet", positions, vec![[0, 2, 1], [0, 3, 2]]).unwrap()
}

/// Both robust offsets give no acne at any translation; the naive epsilon gives acne far from
/// the origin (so the oracle comparison can fail), and none at the origin.
#[test]
fn robust_offsets_have_no_acne_and_the_naive_one_does() {
    let rows = acne_table(&teapot(), (TracedAs::Mesh, 1), SIZE).unwrap();
    assert_eq!(rows.len(), 3 * 2 * TRANSLATIONS.len());
    for r in &rows {
        match (r.offset, r.translation) {
            (RayOffset::Naive, t) if t >= 1e5 => {
                assert!(r.acne_pixels > 100, "naive at {t} shows no acne: {r:?}")
            }
            (RayOffset::Naive, _) => {}
            _ => assert_eq!(r.acne_pixels, 0, "robust offset with acne: {r:?}"),
        }
        if r.translation == 0.0 {
            assert_eq!(r.acne_pixels, 0, "acne at the origin: {r:?}");
        }
    }
    // The error bound is the tighter of the two robust offsets, everywhere.
    for t in TRANSLATIONS {
        let of = |o: RayOffset| {
            rows.iter()
                .find(|r| r.offset == o && r.translation == t)
                .map(|r| r.mean_offset)
                .unwrap()
        };
        assert!(of(RayOffset::ErrorBound) * 10.0 < of(RayOffset::WaechterBinder));
    }
    insta::assert_json_snapshot!("acne_table", rows);
}

/// Smooth normals reflect some rays into the surface; bending fixes every one. Flat normals
/// never do it.
#[test]
fn bending_removes_every_below_surface_reflection() {
    let smooth = scene(teapot(), true, DEFAULT_REFLECTANCE, DEFAULT_DEPTH);
    let flat = scene(teapot(), false, DEFAULT_REFLECTANCE, DEFAULT_DEPTH);
    let (s, before, after) = below_surface(&smooth, SIZE);
    let (f, _, _) = below_surface(&flat, SIZE);
    assert!(s.before_pixels > 0, "{s:?}");
    assert_eq!(s.after_pixels, 0, "{s:?}");
    assert!(
        s.changed_pixels > 0 && s.changed_pixels <= s.before_pixels,
        "{s:?}"
    );
    assert_eq!(differing_pixels(&before, &after), s.changed_pixels);
    assert_eq!((f.before_pixels, f.changed_pixels), (0, 0), "{f:?}");
    insta::assert_json_snapshot!("below_surface", [f, s]);
}

/// Hanika's point shadows fewer lit-side samples near their start, at every tessellation,
/// and the terminator shrinks as the mesh gets finer.
#[test]
fn hanikas_point_shrinks_the_terminator() {
    let rows = terminator_table(SIZE).unwrap();
    for pair in rows.chunks(2) {
        let (flat, hanika) = (&pair[0], &pair[1]);
        assert_eq!(flat.lit_samples, hanika.lit_samples);
        assert!(hanika.locally_blocked < flat.locally_blocked, "{pair:?}");
    }
    let flat: Vec<f64> = rows.iter().step_by(2).map(|r| r.blocked_percent).collect();
    assert!(flat.windows(2).all(|w| w[1] < w[0]), "{flat:?}");
    insta::assert_json_snapshot!("terminator_table", rows);
}
