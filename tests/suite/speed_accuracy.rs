//! Chapter 7: the sweep's accuracy figures behave as the mathematics says, the Pareto front
//! is the set of undominated points, and `--max-error` picks the cheapest point in budget.

use smoothray::chapters::ch07_speed_vs_accuracy::{
    chart, cheapest_within, mark_pareto, sweep, triangle_chart, ErrorAxis, Point, ShadingMethod,
    SweepConfig, ADAPTIVE_METHOD,
};
use smoothray::measure::cost::median;
use smoothray::render::scene::Viewpoint;

/// A small sweep: the teapot at three tessellations, tiny images, one timed render each.
fn small_sweep() -> Vec<Point> {
    sweep(&SweepConfig {
        surfaces: vec!["teapot".into()],
        tessellations: vec![1, 4, 16],
        size: (96, 72),
        samples: 1,
        reps: 1,
        adaptive_budgets: Vec::new(),
        adaptive_px: None,
        view: Viewpoint::Standard,
    })
    .unwrap()
}

fn find<'a>(points: &'a [Point], method: &str, n: u32) -> &'a Point {
    points
        .iter()
        .find(|p| p.method == method && p.tessellation == n)
        .unwrap_or_else(|| panic!("no point {method} n={n}"))
}

/// The new rungs: curved meshes have a smaller silhouette error than the mesh they curve,
/// every rung's outline converges to the exact one, and the exact render is the reference
/// (no image or silhouette error) at the highest cost per image.
#[test]
fn curved_rungs_and_the_exact_reference_take_their_place() {
    let points = small_sweep();
    let exact = find(&points, "exact", 0);
    assert_eq!((exact.image_rms, exact.silhouette_pixels), (0.0, 0));
    assert!(exact.mean_deg < 1e-3, "{exact:?}");
    for n in [4, 16] {
        let mesh = find(&points, "barycentric_area", n);
        for curved in ["phong", "pn"] {
            let c = find(&points, curved, n);
            assert!(
                c.silhouette_pixels < mesh.silhouette_pixels,
                "{c:?} vs {mesh:?}"
            );
            assert!(c.image_rms < mesh.image_rms, "{c:?} vs {mesh:?}");
            assert_eq!(c.triangles, mesh.triangles * 16);
        }
    }
    for method in ["flat", "phong", "pn"] {
        let s: Vec<usize> = [1, 4, 16]
            .map(|n| find(&points, method, n).silhouette_pixels)
            .into();
        assert!(s.windows(2).all(|w| w[1] < w[0]), "{method}: {s:?}");
    }
}

#[test]
fn accuracy_improves_with_tessellation_and_barycentrics_beat_the_tutorial() {
    let points = small_sweep();
    assert_eq!(
        points.len(),
        3 * 8 + 1,
        "3 tessellations × (6 mesh methods, Phong, PN), and the exact surface once"
    );
    for method in ["flat", "article_uv_area", "barycentric_area"] {
        let errors: Vec<f64> = [1, 4, 16].map(|n| find(&points, method, n).mean_deg).into();
        assert!(
            errors.windows(2).all(|w| w[1] < w[0]),
            "{method}: {errors:?}"
        );
        let image: Vec<f64> = [1, 4, 16]
            .map(|n| find(&points, method, n).image_rms)
            .into();
        assert!(image.windows(2).all(|w| w[1] < w[0]), "{method}: {image:?}");
        let flip: Vec<f64> = [1, 4, 16]
            .map(|n| find(&points, method, n).image_flip)
            .into();
        assert!(flip.windows(2).all(|w| w[1] < w[0]), "{method}: {flip:?}");
    }
    for n in [4, 16] {
        let (flat, article, bary) = (
            find(&points, "flat", n).mean_deg,
            find(&points, "article_uv_area", n).mean_deg,
            find(&points, "barycentric_area", n).mean_deg,
        );
        assert!(
            bary < article && article < flat,
            "n={n}: {bary} {article} {flat}"
        );
    }
    for p in &points {
        assert!(p.p95_deg >= p.mean_deg && p.max_deg >= p.p95_deg, "{p:?}");
    }
}

/// The charts plot the sweep's own figures: for each method a series of its points in order
/// of tessellation, at (median render time, mean error), and the ringed front is made of
/// measured points, each better than every cheaper one. (How long a render takes is a
/// benchmark's business, never a test's; what the chart does with the figure is.)
#[test]
fn the_charts_plot_each_points_measured_cost_and_error() {
    let mut points = small_sweep();
    mark_pareto(&mut points);
    let c = chart(&points, "teapot", ErrorAxis::AngleDeg);
    let methods = ShadingMethod::all();
    assert_eq!(c.series.len(), methods.len());
    for (series, method) in c.series.iter().zip(&methods) {
        // The exact surface is one point, apart from the tessellations (n = 0).
        let tessellations: &[u32] = if method.name() == "exact" {
            &[0]
        } else {
            &[1, 4, 16]
        };
        let expected: Vec<(f64, f64)> = tessellations
            .iter()
            .map(|&n| {
                let p = find(&points, &method.name(), n);
                (p.render_ms, p.mean_deg.max(1e-4))
            })
            .collect();
        assert_eq!(series.name, method.name());
        assert_eq!(series.points, expected, "{}", series.name);
    }
    let front = c.highlight.expect("the front is ringed").points;
    assert!(!front.is_empty());
    for w in front.windows(2) {
        assert!(
            w[0].0 <= w[1].0 && w[1].1 < w[0].1,
            "front not monotone: {front:?}"
        );
    }
    for (x, y) in &front {
        assert!(
            points
                .iter()
                .any(|p| p.render_ms == *x && p.mean_deg.max(1e-4) == *y),
            "({x}, {y}) is not a measured point"
        );
    }
}

/// Chapter 11's adaptive teapots join the sweep: each meets its budget in chapter 7's own
/// measurement at the sweep's camera, a smaller budget costs more triangles, and the
/// triangle chart plots them at (triangles, p95) beside the uniform meshes.
#[test]
fn adaptive_rungs_meet_their_budgets_in_the_sweep() {
    let points = sweep(&SweepConfig {
        surfaces: vec!["teapot".into()],
        tessellations: vec![4],
        size: (96, 72),
        samples: 1,
        reps: 1,
        adaptive_budgets: vec![4.0, 1.0],
        adaptive_px: None,
        view: Viewpoint::Standard,
    })
    .unwrap();
    let adaptive: Vec<&Point> = points
        .iter()
        .filter(|p| p.method == ADAPTIVE_METHOD)
        .collect();
    assert_eq!(adaptive.len(), 2);
    for (p, budget) in adaptive.iter().zip([4.0, 1.0]) {
        assert_eq!(p.adaptive_deg, Some(budget));
        assert!(p.p95_deg <= budget, "{p:?}");
        assert_eq!(p.patch_rates.as_ref().map(Vec::len), Some(32));
    }
    assert!(adaptive[1].triangles > adaptive[0].triangles);
    let c = triangle_chart(&points, "teapot");
    let series = c
        .series
        .iter()
        .find(|s| s.name == ADAPTIVE_METHOD)
        .expect("an adaptive series");
    let expected: Vec<(f64, f64)> = adaptive
        .iter()
        .map(|p| (p.triangles as f64, p.p95_deg))
        .collect();
    assert_eq!(series.points, expected);
    assert!(
        c.series.iter().all(|s| s.name != "exact"),
        "the exact surface has no triangles"
    );
}

/// `--adaptive DEG` adds its budget to chapter 11's, once, largest first; a budget chapter
/// 11 refuses is refused here too.
#[test]
fn adaptive_flag_adds_a_budget_to_the_sweep() {
    use smoothray::chapters::ch07_speed_vs_accuracy::adaptive_budgets;
    assert_eq!(adaptive_budgets(None).unwrap(), [4.0, 2.0, 1.0, 0.5]);
    assert_eq!(
        adaptive_budgets(Some(3.0)).unwrap(),
        [4.0, 3.0, 2.0, 1.0, 0.5]
    );
    assert_eq!(adaptive_budgets(Some(2.0)).unwrap(), [4.0, 2.0, 1.0, 0.5]);
    assert!(adaptive_budgets(Some(0.1)).is_err());
}

/// A figure timed several times reports the median, which one slow run does not move.
#[test]
fn a_timed_figure_is_the_median_of_its_runs() {
    assert_eq!(median(&mut [30.0, 10.0, 20.0]), 20.0);
    assert_eq!(median(&mut [10.0, 500.0, 11.0]), 11.0);
    assert_eq!(median(&mut [4.0]), 4.0);
}

/// The choice meets the budget, no cheaper measured point does, and it lies on the front.
#[test]
fn max_error_picks_the_cheapest_point_within_budget() {
    let points = small_sweep();
    let mut budgets: Vec<f64> = points.iter().map(|p| p.mean_deg * 1.01).collect();
    budgets.sort_by(f64::total_cmp);
    for budget in budgets {
        let choice = cheapest_within(&points, "teapot", budget).expect("a point within");
        assert!(choice.mean_deg <= budget);
        for p in &points {
            if p.render_ms < choice.render_ms {
                assert!(p.mean_deg > budget, "{p:?} is cheaper and within {budget}");
            }
        }
        assert!(
            choice.pareto,
            "the cheapest point in budget is dominated: {choice:?}"
        );
    }
    let best = points.iter().map(|p| p.mean_deg).fold(f64::MAX, f64::min);
    assert!(cheapest_within(&points, "teapot", best * 0.5).is_none());
    assert!(
        cheapest_within(&points, "sphere", 90.0).is_none(),
        "not swept"
    );
}

fn point(surface: &str, render_ms: f64, mean_deg: f64) -> Point {
    Point {
        surface: surface.into(),
        method: "flat".into(),
        tessellation: 1,
        triangles: 1,
        render_ms,
        ns_per_normal: 1.0,
        mean_deg,
        p95_deg: mean_deg,
        max_deg: mean_deg,
        image_rms: 0.1,
        image_ssim: 0.9,
        image_flip: 0.1,
        silhouette_pixels: 0,
        silhouette_per_mille: 0.0,
        pareto: false,
        adaptive_deg: None,
        patch_rates: None,
    }
}

/// The front by hand: (1, 10) (2, 5) (4, 1) are undominated; (3, 6) is beaten by (2, 5);
/// (4, 2) by (4, 1); a point of another surface is judged only against its own.
#[test]
fn pareto_front_is_the_undominated_points() {
    let mut points = vec![
        point("a", 1.0, 10.0),
        point("a", 2.0, 5.0),
        point("a", 3.0, 6.0),
        point("a", 4.0, 1.0),
        point("a", 4.0, 2.0),
        point("b", 9.0, 9.0),
    ];
    mark_pareto(&mut points);
    let front: Vec<bool> = points.iter().map(|p| p.pareto).collect();
    assert_eq!(front, [true, true, false, true, false, true]);
}
