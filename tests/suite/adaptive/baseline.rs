//! What chapter 11 compares against: its cameras are `--view`'s, and its baseline is the best
//! uniform mesh, the coarsest that meets the budget under any weighting.

use smoothray::chapters::ch11_adaptive::coarsest_uniform;
use smoothray::geometry::teapot::teapot;
use smoothray::measure::adaptive_rates::standard_view;

/// `--view` and chapter 11's cameras are one set of cameras: the standard scene seen from each
/// viewpoint has the eye chapter 11 frames there, and a point lands on the same pixel.
#[test]
fn every_view_is_chapter_11s_camera() {
    use smoothray::chapters::ch11_adaptive::view_from;
    use smoothray::render::scene::{Scene, Viewpoint};
    let mesh = teapot(8).unwrap();
    let spout_tip = mesh.bounds().max;
    for view in Viewpoint::ALL {
        let ours = Scene::standard(mesh.clone()).seen_from(view).camera;
        let chapter_11 = view_from(view.direction(), 64, 48).unwrap().camera;
        assert!(
            (ours.eye - chapter_11.eye).length() < 1e-4,
            "{}: eye {} against {}",
            view.name(),
            ours.eye,
            chapter_11.eye
        );
        let (a, b) = (
            ours.project(spout_tip, 64, 48).unwrap(),
            chapter_11.project(spout_tip, 64, 48).unwrap(),
        );
        assert!(
            (a.0 - b.0).abs() < 1e-3 && (a.1 - b.1).abs() < 1e-3,
            "{a:?} against {b:?}"
        );
    }
}

/// Chapter 11's baseline is the best uniform mesh: no weighting meets the budget with a
/// coarser uniform n, and the one found does meet it.
#[test]
fn the_best_uniform_mesh_is_the_coarsest_under_any_weighting() {
    use smoothray::chapters::ch11_adaptive::UniformSearch;
    use smoothray::geometry::normals::Weighting;
    let view = standard_view(64, 48).unwrap();
    let mut search = UniformSearch::new();
    for budget in [4.0, 2.0] {
        let best = search.best(budget, &view).unwrap();
        assert!(best.p95_deg <= budget, "{best:?}");
        for w in Weighting::ALL {
            let (n, _) = coarsest_uniform(budget, &view, 1, w).unwrap();
            assert!(
                best.tessellation <= n,
                "{}: n = {n} beats {best:?}",
                w.name()
            );
        }
    }
}
