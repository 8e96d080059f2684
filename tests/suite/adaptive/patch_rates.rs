//! The rates a patch is given: one when it is flat, more where it bends, the fewest within the
//! pixel bound, and tied along welded seams by rate classes; and every weighting measured at
//! once is what four measurements give.

use glam::DVec3;
use smoothray::geometry::adaptive::Rates;
use smoothray::geometry::bezier::BicubicPatch;
use smoothray::geometry::teapot::teapot_patches;
use smoothray::measure::adaptive_rates::{
    measure, rates_alone, rates_for_pixels, standard_view, ADAPTIVE_WEIGHTING,
};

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
