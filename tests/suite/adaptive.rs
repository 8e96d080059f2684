//! The adaptive teapot (chapter 11's mesh): uniform rates give the uniform teapot exactly, and
//! mixed rates leave no crack: the only open edges are the ones the uniform teapot has, and
//! chapter 9's watertight rays find no leak.
//!
//! Here the rate planner's plans: any budget met, at most half the best uniform mesh's
//! triangles, every seam closed, nothing folded, on budget rungs that halve every four (the
//! planner's saved proptest cases are filed under this file's name). One part a file besides:
//!
//! - `mesh_from_rates.rs`: the mesh a set of rates gives, cracks and folds counted;
//! - `stitching.rs`: one patch's tessellation, an inner grid stitched to its edges;
//! - `patch_rates.rs`: the rates a patch is given (by its bend, by the pixel bound, in classes
//!   tied along welded seams), and the weightings measured in one pass;
//! - `baseline.rs`: chapter 11's cameras and its baseline, the best uniform mesh.

mod baseline;
mod mesh_from_rates;
mod patch_rates;
mod stitching;

use proptest::prelude::*;
use smoothray::chapters::ch09_stability::{leak_row, TRANSFORMS};
use smoothray::geometry::adaptive::teapot_adaptive;
use smoothray::geometry::mesh::Mesh;
use smoothray::geometry::surface::Surface;
use smoothray::geometry::teapot::teapot;
use smoothray::measure::adaptive_rates::{
    adaptive_teapot, measure, rates_for_pixels, standard_view, RatePlanner, ADAPTIVE_WEIGHTING,
};
use smoothray::trace::triangle::TriangleTest;
use std::collections::{HashMap, HashSet};
use std::sync::{Mutex, OnceLock};

/// Where a mesh's open edges (used by one triangle) lie: the set of patch edges (patch, and
/// u = 0, u = 1, v = 0 or v = 1) they run along, and how many run inside a patch instead.
fn open_patch_edges(mesh: &Mesh) -> (HashSet<(u16, u8)>, usize) {
    let Surface::Patches {
        triangle_patch,
        corner_uv,
        ..
    } = &mesh.surface
    else {
        panic!("the teapot knows its patches");
    };
    let mut uses: HashMap<(u32, u32), (u32, usize, usize)> = HashMap::new();
    for (t, tri) in mesh.triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            uses.entry((a.min(b), a.max(b))).or_insert((0, t, k)).0 += 1;
        }
    }
    let (mut on_edges, mut inside) = (HashSet::new(), 0);
    for &(n, t, k) in uses.values() {
        if n != 1 {
            continue;
        }
        let (p, q) = (corner_uv[t][k], corner_uv[t][(k + 1) % 3]);
        let edge = if p.x == q.x && (p.x == 0.0 || p.x == 1.0) {
            Some(p.x as u8)
        } else if p.y == q.y && (p.y == 0.0 || p.y == 1.0) {
            Some(2 + p.y as u8)
        } else {
            None
        };
        match edge {
            Some(e) => {
                on_edges.insert((triangle_patch[t], e));
            }
            None => inside += 1,
        }
    }
    (on_edges, inside)
}

/// Cracks: open edges inside a patch, or along a patch edge that the uniform teapot closes
/// (one shared with a neighbour of the same part).
fn cracks(mesh: &Mesh, open_in_uniform: &HashSet<(u16, u8)>) -> usize {
    let (on_edges, inside) = open_patch_edges(mesh);
    inside + on_edges.difference(open_in_uniform).count()
}

/// The planner at one small view, shared by the tests below (its rungs are kept).
fn planner() -> std::sync::MutexGuard<'static, RatePlanner> {
    static PLANNER: OnceLock<Mutex<RatePlanner>> = OnceLock::new();
    PLANNER
        .get_or_init(|| {
            let view = standard_view(160, 120).unwrap();
            Mutex::new(RatePlanner::new(view, ADAPTIVE_WEIGHTING))
        })
        .lock()
        .unwrap_or_else(|e| e.into_inner())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]
    /// Any budget is met as measured (measured again here, on a mesh built afresh), and a
    /// smaller budget never gets fewer triangles.
    #[test]
    fn budgets_are_met_and_smaller_ones_cost_more(a in 0.5f64..8.0, b in 0.5f64..8.0) {
        let mut planner = planner();
        let view = planner.view();
        let mut triangles = Vec::new();
        for budget in [a, b] {
            let rates = planner.plan(budget).unwrap().rates.clone();
            let measured = measure(&rates, &view, ADAPTIVE_WEIGHTING).unwrap();
            prop_assert!(measured.p95_deg <= budget, "{budget}°: measured {measured:?}");
            triangles.push(teapot_adaptive(&rates).unwrap().triangles.len());
        }
        let (fine, coarse) = if a < b { (triangles[0], triangles[1]) } else { (triangles[1], triangles[0]) };
        prop_assert!(fine >= coarse, "{a}° and {b}°: {triangles:?}");
    }
}

/// Spending the budget where the surface bends and the camera looks beats one n for all: at
/// every chapter 11 budget the planned mesh has at most half the triangles of the best uniform
/// mesh (the coarsest n under any weighting) meeting the same budget at the same view, from
/// the standard camera and from `high_back` (chapter 11's target, at 160 × 120). Without the
/// trim, `high_back` at 4° gets 1646 triangles against 3080: 1.87×.
#[test]
fn planned_meshes_need_half_the_triangles_of_the_best_uniform_mesh() {
    use smoothray::chapters::ch11_adaptive::{view_from, UniformSearch};
    use smoothray::render::scene::Viewpoint;
    let high_back = view_from(Viewpoint::HighBack.direction(), 160, 120).unwrap();
    let mut from_high_back = RatePlanner::new(high_back, ADAPTIVE_WEIGHTING);
    let mut standard = planner();
    let planners: [(&str, &mut RatePlanner); 2] = [
        ("standard", &mut standard),
        ("high_back", &mut from_high_back),
    ];
    for (camera, planner) in planners {
        let view = planner.view();
        let mut search = UniformSearch::new();
        for budget in [4.0, 2.0, 1.0, 0.5] {
            let rates = planner.plan(budget).unwrap().rates.clone();
            let adaptive = teapot_adaptive(&rates).unwrap().triangles.len();
            let best = search.best(budget, &view).unwrap();
            assert!(
                2 * adaptive <= best.triangles,
                "{camera}, {budget}°: {adaptive} triangles planned against {best:?}"
            );
        }
    }
}

#[test]
fn planned_meshes_close_every_seam() {
    let (open_in_uniform, _) = open_patch_edges(&teapot(4).unwrap());
    let mut planner = planner();
    let view = planner.view();
    let planned = planner.plan(2.0).unwrap().rates.clone();
    // With the pixel bound as well, some rate classes are raised above the plan.
    let (bounded, rates, _) = adaptive_teapot(&mut planner, 2.0, Some(0.5)).unwrap();
    assert_ne!(rates, planned, "the pixel bound should raise some rates");
    for mesh in [teapot_adaptive(&planned).unwrap(), bounded] {
        assert_eq!(cracks(&mesh, &open_in_uniform), 0);
        let leaks = leak_row(&mesh, &TRANSFORMS[0], TriangleTest::Watertight);
        assert!(leaks.rays > 1000 && leaks.leaks == 0, "{leaks:?}");
    }
    assert!(rates_for_pixels(&view, 0.5)
        .iter()
        .any(|r| r.u > 1 || r.v > 1));
}

/// The planner's budget rungs: 8° halved every four rungs, exact at 8, 4, 2, 1, 0.5 and 0.25
/// (so those budgets are met on a rung of their own, not the one below), evenly spaced in
/// log between them, the last at 0.25° (`MIN_BUDGET_DEG`).
#[test]
fn budget_rungs_halve_every_four() {
    use smoothray::measure::adaptive_rates::{rung_deg, MIN_BUDGET_DEG, RUNGS};
    for j in 0..RUNGS {
        let expected = 8.0 * 2f64.powf(-(j as f64) / 4.0);
        assert!(
            (rung_deg(j) / expected - 1.0).abs() < 1e-12,
            "rung {j}: {}",
            rung_deg(j)
        );
        if j % 4 == 0 {
            assert_eq!(rung_deg(j), 8.0 / 2f64.powi(j as i32 / 4), "rung {j}");
        }
    }
    assert_eq!(rung_deg(RUNGS - 1), MIN_BUDGET_DEG);
}

/// No planned mesh turns a triangle or a vertex normal over: at every chapter 11 budget the
/// planned teapot has no fold (a face more than 90° from the surface at its centroid) and no
/// vertex normal more than 90° from the exact normal there. The p95 budget alone allows both:
/// a patch cut once across the spout's half circle folds.
#[test]
fn planned_meshes_have_no_folds_and_no_turned_normals() {
    use smoothray::geometry::normals::vertex_normals;
    let mut planner = planner();
    for budget in [4.0, 2.0, 1.0, 0.5] {
        let rates = planner.plan(budget).unwrap().rates.clone();
        let mesh = teapot_adaptive(&rates).unwrap();
        assert_eq!(mesh.folded_triangles(), Vec::<usize>::new(), "{budget}°");
        let (normals, _) = vertex_normals(&mesh, ADAPTIVE_WEIGHTING);
        let exact = mesh.true_normals.as_ref().unwrap();
        let turned = normals
            .iter()
            .zip(exact)
            .filter(|(n, e)| n.dot(**e) < 0.0)
            .count();
        assert_eq!(turned, 0, "{budget}°: vertex normals turned over");
    }
}

/// A planner made again at the same view starts from the rungs the first reached (a plan is
/// deterministic: the tour's chapters 7 and 11 share the standard view's), and each step keeps
/// the time its finding took, not the time of the lookup. The size is this test's alone.
#[test]
fn a_planner_made_again_reads_the_rungs_already_reached() {
    let view = standard_view(88, 66).unwrap();
    let first = RatePlanner::new(view, ADAPTIVE_WEIGHTING)
        .plan(4.0)
        .unwrap()
        .clone();
    assert!(first.spent_ms > 0.0, "{first:?}");
    let mut again = RatePlanner::new(view, ADAPTIVE_WEIGHTING);
    let read = again.plan(4.0).unwrap().clone();
    assert_eq!(read.spent_ms, first.spent_ms, "found again, not read");
    assert_eq!((&read.rates, read.tries), (&first.rates, first.tries));
    // A finer rung, found by the second planner, is kept for the next.
    let finer = again.plan(2.0).unwrap().clone();
    assert!(finer.spent_ms > first.spent_ms, "{finer:?}");
    let third = RatePlanner::new(view, ADAPTIVE_WEIGHTING)
        .plan(2.0)
        .unwrap()
        .spent_ms;
    assert_eq!(third, finer.spent_ms);
}
