//! The adaptive teapot (chapter 11's mesh): uniform rates give the uniform teapot exactly, and
//! mixed rates leave no crack: the only open edges are the ones the uniform teapot has, and
//! chapter 9's watertight rays find no leak.

use glam::DVec3;
use proptest::prelude::*;
use smoothray::chapters::ch09_stability::{leak_row, TRANSFORMS};
use smoothray::chapters::ch11_adaptive::coarsest_uniform;
use smoothray::geometry::adaptive::{teapot_adaptive, Rates};
use smoothray::geometry::bezier::BicubicPatch;
use smoothray::geometry::mesh::Mesh;
use smoothray::geometry::surface::Surface;
use smoothray::geometry::teapot::teapot;
use smoothray::geometry::teapot::teapot_patches;
use smoothray::measure::adaptive_rates::{
    adaptive_teapot, measure, rates_alone, rates_for_pixels, standard_view, RatePlanner,
    ADAPTIVE_WEIGHTING,
};
use smoothray::trace::triangle::TriangleTest;
use std::collections::{HashMap, HashSet};
use std::sync::{Mutex, OnceLock};

#[test]
fn uniform_rates_give_the_uniform_teapot() {
    for n in [1, 3, 8] {
        let adaptive = teapot_adaptive(&[Rates { u: n, v: n }; 32]).unwrap();
        let uniform = teapot(n).unwrap();
        assert_eq!(adaptive.positions, uniform.positions, "n = {n}");
        assert_eq!(adaptive.triangles, uniform.triangles, "n = {n}");
    }
}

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

#[test]
fn mixed_rates_leave_no_cracks() {
    let (open_in_uniform, inside) = open_patch_edges(&teapot(4).unwrap());
    assert_eq!(inside, 0);
    assert_eq!(open_patch_edges(&teapot(3).unwrap()).0, open_in_uniform);
    // Rates from a small linear congruential generator: every patch different, in 1 to 9.
    let mut state = 12345u32;
    let mut next = || {
        state = state.wrapping_mul(1_103_515_245).wrapping_add(12_345);
        1 + (state >> 16) % 9
    };
    for round in 0..3 {
        let rates: Vec<Rates> = (0..32)
            .map(|_| Rates {
                u: next(),
                v: next(),
            })
            .collect();
        let mesh = teapot_adaptive(&rates).unwrap();
        assert_eq!(
            cracks(&mesh, &open_in_uniform),
            0,
            "round {round}: {rates:?}"
        );
        // Chapter 9's rays aimed at every shared edge and vertex: none slips through.
        let leaks = leak_row(&mesh, &TRANSFORMS[0], TriangleTest::Watertight);
        assert!(
            leaks.rays > 1000 && leaks.leaks == 0,
            "round {round}: {leaks:?}"
        );
    }
    // The check can fail: without matching edge rates (each patch at its own grid), the body
    // and the bottom cut at different rates leave their seam open.
    let mut rates = vec![Rates { u: 2, v: 2 }; 32];
    for r in &mut rates[28..32] {
        *r = Rates { u: 4, v: 4 };
    }
    let unmatched = smoothray::geometry::teapot::teapot_from_samples(|k| {
        smoothray::geometry::teapot::uniform_grid(rates[k].u as usize, rates[k].v as usize)
    })
    .unwrap();
    assert!(cracks(&unmatched, &open_in_uniform) > 0);
    assert_eq!(
        cracks(&teapot_adaptive(&rates).unwrap(), &open_in_uniform),
        0
    );
}

#[test]
fn bad_rates_are_an_error() {
    assert!(teapot_adaptive(&[Rates { u: 2, v: 2 }; 31]).is_err());
    let mut rates = vec![Rates { u: 2, v: 2 }; 32];
    rates[5].u = 0;
    assert!(teapot_adaptive(&rates).is_err());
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

#[test]
fn a_flat_patch_gets_rate_one_and_a_curved_one_more() {
    // A bilinear quad: control points on a plane, evenly spaced.
    let flat = BicubicPatch {
        points: std::array::from_fn(|i| {
            std::array::from_fn(|j| DVec3::new(i as f64, 0.1 * j as f64 + 0.3 * i as f64, j as f64))
        }),
    };
    let seen: Vec<(f64, f64)> = (0..=20)
        .flat_map(|i| (0..=20).map(move |j| (i as f64 / 20.0, j as f64 / 20.0)))
        .collect();
    for budget in [0.25, 1.0, 4.0, 8.0] {
        assert_eq!(
            rates_alone(&flat, &seen, budget, ADAPTIVE_WEIGHTING).unwrap(),
            Rates { u: 1, v: 1 },
            "{budget}°"
        );
    }
    // The teapot's upper body bends: it needs more than one quad at 1°.
    let body = teapot_patches()[4];
    let r = rates_alone(&body, &seen, 1.0, ADAPTIVE_WEIGHTING).unwrap();
    assert!(r.u > 1 && r.v > 1, "{r:?}");
}

/// Every patch tessellation the adaptive mesher makes, plain grid or inner grid stitched to
/// its edges by zippers, tiles the unit square of (u, v) exactly once with triangles wound
/// clockwise there, as the teapot's outward faces are: no triangle flipped, none degenerate,
/// no overlap, no gap (their areas sum to 1), and every edge sample used.
#[test]
fn stitched_triangles_keep_the_patch_orientation_and_tile_it() {
    use smoothray::geometry::adaptive::patch_samples;
    let mut cases = 0;
    for (ru, rv) in [(1, 1), (1, 3), (2, 2), (3, 1), (3, 5), (4, 4), (6, 2)] {
        for extra in [
            [0, 0, 0, 0],
            [1, 0, 2, 0],
            [0, 3, 0, 1],
            [2, 2, 2, 2],
            [5, 1, 0, 7],
        ] {
            let r = Rates { u: ru, v: rv };
            let edges = [rv + extra[0], rv + extra[1], ru + extra[2], ru + extra[3]];
            let s = patch_samples(r, edges);
            let mut area = 0.0;
            for t in &s.triangles {
                let [a, b, c] = t.map(|k| s.samples[k]);
                let signed = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
                assert!(
                    signed < 0.0,
                    "{r:?} {edges:?}: {a:?} {b:?} {c:?} not clockwise"
                );
                area -= signed / 2.0;
            }
            assert!((area - 1.0).abs() < 1e-12, "{r:?} {edges:?}: area {area}");
            let on_edge = |e: usize, k: u32| {
                let x = k as f64 / edges[e] as f64;
                [(0.0, x), (1.0, x), (x, 0.0), (x, 1.0)][e]
            };
            for e in 0..4 {
                for k in 0..=edges[e] {
                    let p = on_edge(e, k);
                    assert!(s.samples.contains(&p), "{r:?} {edges:?}: {p:?} unused");
                }
            }
            cases += 1;
        }
    }
    assert_eq!(cases, 35);
}

/// Where every edge is sampled at the patch's own rates, the patch is the plain grid, for
/// rates that differ along u and v too (the uniform teapot test has only n × n).
#[test]
fn matching_edges_take_the_plain_grid() {
    use smoothray::geometry::adaptive::patch_samples;
    use smoothray::geometry::teapot::uniform_grid;
    for (u, v) in [(3, 5), (5, 3), (1, 4), (7, 2)] {
        let s = patch_samples(Rates { u, v }, [v, v, u, u]);
        let grid = uniform_grid(u as usize, v as usize);
        assert_eq!(s.samples, grid.samples, "{u} × {v}");
        assert_eq!(s.triangles, grid.triangles, "{u} × {v}");
    }
}

/// One stitched patch, its triangles written out: how the zippers break ties where an edge
/// sample and an inner-grid sample fall at the same u (here at u = 1/2), snapshotted so a
/// change to the stitching is seen and reviewed.
#[test]
fn a_stitched_patch_as_triangles() {
    use smoothray::geometry::adaptive::patch_samples;
    let s = patch_samples(Rates { u: 2, v: 3 }, [3, 4, 2, 4]);
    let text: Vec<String> = s
        .triangles
        .iter()
        .map(|t| {
            t.map(|k| format!("({:.3}, {:.3})", s.samples[k].0, s.samples[k].1))
                .join(" ")
        })
        .collect();
    insta::assert_json_snapshot!("stitched_patch_2x3", text);
}

/// `--adaptive-px`: each patch gets the fewest triangles whose chords stay within the bound.
/// Measured here independently, at every cell's edge and diagonal midpoints: on screen (both
/// the patch's point and the chord's midpoint projected through the camera), the chosen rates
/// stay within 1 pixel; and by the bound's own definition (the 3D distance times the pixels a
/// unit spans at that depth, never less than the projected one) one rung coarser along u or
/// along v leaves it, for every patch whose rates are not already the least.
#[test]
fn pixel_bound_rates_are_the_fewest_within_the_bound() {
    use smoothray::measure::adaptive_rates::RATE_LADDER;
    let view = standard_view(320, 240).unwrap();
    let px = 1.0;
    let rates = rates_for_pixels(&view, px);
    let project = |p: DVec3| {
        view.camera
            .project(p.as_vec3(), view.width, view.height)
            .map(|(x, y)| glam::DVec2::new(x as f64, y as f64))
    };
    // The largest deviation, projected and by the bound's definition.
    let deviation = |patch: &BicubicPatch, ru: u32, rv: u32| {
        let point = |i: f64, j: f64| patch.evaluate(i / ru as f64, j / rv as f64).0;
        let (mut on_screen, mut scaled) = (0.0f64, 0.0f64);
        for i in 0..ru {
            for j in 0..rv {
                let (i, j) = (i as f64, j as f64);
                for (a, b) in [
                    ((i, j), (i + 1.0, j)),
                    ((i, j), (i, j + 1.0)),
                    ((i, j), (i + 1.0, j + 1.0)),
                    ((i + 1.0, j), (i + 1.0, j + 1.0)),
                    ((i, j + 1.0), (i + 1.0, j + 1.0)),
                ] {
                    let mid = point(0.5 * (a.0 + b.0), 0.5 * (a.1 + b.1));
                    let chord = 0.5 * (point(a.0, a.1) + point(b.0, b.1));
                    if let (Some(p), Some(q)) = (project(mid), project(chord)) {
                        on_screen = on_screen.max(p.distance(q));
                    }
                    let per_unit = view.camera.pixels_per_unit(mid.as_vec3(), view.height);
                    let scale = per_unit.unwrap_or(0.0) as f64;
                    scaled = scaled.max(mid.distance(chord) * scale);
                }
            }
        }
        (on_screen, scaled)
    };
    let coarser = |r: u32| {
        let k = RATE_LADDER.iter().position(|&x| x == r).unwrap();
        (k > 0).then(|| RATE_LADDER[k - 1])
    };
    let mut checked = 0;
    for (patch, r) in teapot_patches().iter().zip(&rates) {
        let (on_screen, _) = deviation(patch, r.u, r.v);
        assert!(on_screen <= px, "{r:?}: {on_screen} px on screen");
        for (ru, rv) in [(coarser(r.u), Some(r.v)), (Some(r.u), coarser(r.v))] {
            if let (Some(ru), Some(rv)) = (ru, rv) {
                let (_, d) = deviation(patch, ru, rv);
                assert!(d > px, "{r:?} is not the fewest: {ru} × {rv} is {d} px");
                checked += 1;
            }
        }
    }
    assert!(checked > 20, "{checked} coarser rates checked");
}

/// Chapter 11's rate classes tie a patch's rate along u or v to its welded neighbours' along
/// the seam they share: whatever rates the planner picks per class, every welded seam (same
/// part, not a pole) is sampled alike from both sides; and two (patch, direction) pairs share
/// a class exactly when such seams connect them (found here by a search of the seams), so no
/// rate is tied to another for nothing.
#[test]
fn rate_classes_are_the_welded_seams_components() {
    use smoothray::geometry::bezier::{edge_point, shared_edges};
    use smoothray::geometry::teapot::part_of_patch;
    use smoothray::measure::adaptive_rates::{RateClasses, RATE_LADDER};
    let patches = teapot_patches();
    let classes = RateClasses::new(&patches);
    let seams = shared_edges(&patches);
    let pole = |k: usize, e: usize| {
        let (a, b) = (
            edge_point(&patches[k], e, 0.0),
            edge_point(&patches[k], e, 1.0),
        );
        (a - b).length() + (a - edge_point(&patches[k], e, 0.5)).length() < 1e-9
    };
    // Edges u = 0 and u = 1 run along v (direction 1); v = 0 and v = 1 along u (direction 0).
    let along = |e: usize| if e < 2 { 1 } else { 0 };
    let welded: Vec<((usize, usize), (usize, usize))> = seams
        .iter()
        .enumerate()
        .flat_map(|(k, s)| {
            (0..4).flat_map(move |e| s[e].iter().map(move |&(other, f)| (k, e, other, f)))
        })
        .filter(|&(k, e, other, _)| part_of_patch(k) == part_of_patch(other) && !pole(k, e))
        .map(|(k, e, other, f)| ((k, along(e)), (other, along(f))))
        .collect();
    assert!(welded.len() > 40, "{} welded seams", welded.len());
    // Any choice per class: here each class its own rung.
    let choice: Vec<usize> = (0..classes.count).map(|c| c % RATE_LADDER.len()).collect();
    let rates = classes.rates(&choice);
    let rate = |(k, d): (usize, usize)| if d == 0 { rates[k].u } else { rates[k].v };
    for &(a, b) in &welded {
        assert_eq!(
            rate(a),
            rate(b),
            "seam {a:?} - {b:?} sampled otherwise from its sides"
        );
    }
    // The components of the seams, by a search from each (patch, direction).
    let n = patches.len();
    let mut component = vec![usize::MAX; 2 * n];
    let mut count = 0;
    for start in 0..2 * n {
        if component[start] != usize::MAX {
            continue;
        }
        let mut stack = vec![start];
        component[start] = count;
        while let Some(x) = stack.pop() {
            for &((k, d), (o, g)) in &welded {
                for (from, to) in [(2 * k + d, 2 * o + g), (2 * o + g, 2 * k + d)] {
                    if from == x && component[to] == usize::MAX {
                        component[to] = count;
                        stack.push(to);
                    }
                }
            }
        }
        count += 1;
    }
    assert_eq!(
        classes.count, count,
        "classes against the seams' components"
    );
    for x in 0..2 * n {
        for y in 0..2 * n {
            let class = |z: usize| classes.of_patch[z / 2][z % 2];
            assert_eq!(
                class(x) == class(y),
                component[x] == component[y],
                "(patch {}, direction {}) and (patch {}, direction {})",
                x / 2,
                x % 2,
                y / 2,
                y % 2
            );
        }
    }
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

/// A fold is a triangle turned more than 90° from the surface: none in a uniform teapot, and
/// exactly one when one triangle's winding is reversed.
#[test]
fn folds_count_triangles_turned_from_the_surface() {
    let mut mesh = teapot(4).unwrap();
    assert_eq!(mesh.folded_triangles().len(), 0);
    mesh.triangles[100].swap(1, 2);
    assert_eq!(mesh.folded_triangles(), vec![100]);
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

/// Measuring every weighting in one pass gives exactly what four separate measurements give.
#[test]
fn one_pass_measures_every_weighting_as_four_would() {
    use smoothray::geometry::normals::Weighting;
    use smoothray::measure::adaptive_rates::measure_every_weighting;
    let view = standard_view(64, 48).unwrap();
    let rates = vec![Rates { u: 3, v: 5 }; 32];
    let together = measure_every_weighting(&rates, &view).unwrap();
    for (w, stats) in Weighting::ALL.into_iter().zip(together) {
        assert_eq!(stats, measure(&rates, &view, w).unwrap(), "{}", w.name());
    }
}
