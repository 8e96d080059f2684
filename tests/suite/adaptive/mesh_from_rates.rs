//! The adaptive teapot from per-patch rates: uniform rates give the uniform teapot exactly,
//! mixed rates leave no crack, bad rates are an error, and folded triangles are counted.

use super::{cracks, open_patch_edges};
use smoothray::chapters::ch09_stability::{leak_row, TRANSFORMS};
use smoothray::geometry::adaptive::{teapot_adaptive, Rates};
use smoothray::geometry::teapot::teapot;
use smoothray::trace::triangle::TriangleTest;

#[test]
fn uniform_rates_give_the_uniform_teapot() {
    for n in [1, 3, 8] {
        let adaptive = teapot_adaptive(&[Rates { u: n, v: n }; 32]).unwrap();
        let uniform = teapot(n).unwrap();
        assert_eq!(adaptive.positions, uniform.positions, "n = {n}");
        assert_eq!(adaptive.triangles, uniform.triangles, "n = {n}");
    }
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

/// A fold is a triangle turned more than 90° from the surface: none in a uniform teapot, and
/// exactly one when one triangle's winding is reversed.
#[test]
fn folds_count_triangles_turned_from_the_surface() {
    let mut mesh = teapot(4).unwrap();
    assert_eq!(mesh.folded_triangles().len(), 0);
    mesh.triangles[100].swap(1, 2);
    assert_eq!(mesh.folded_triangles(), vec![100]);
}
