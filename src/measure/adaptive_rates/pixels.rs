//! The screen-space bound (`--adaptive-px`): rates whose chords stay within a number of pixels
//! of the patch at the view.

use super::classes::triangles;
use super::predict::RATE_LADDER;
use super::View;
use crate::geometry::adaptive::Rates;
use crate::geometry::bezier::BicubicPatch;
use crate::geometry::teapot::teapot_patches;

/// Per patch, the fewest triangles whose chords stay within `px` pixels of the patch at
/// `view`: the distance from each cell's edge and diagonal midpoints to the surface there,
/// times the pixels a unit spans at that depth. That is how far an outline can move, so it
/// bounds the silhouette error in pixels (RenderMan dices to about a pixel for the same
/// reason); patches far away or small get few triangles, patches behind the eye none extra.
pub fn rates_for_pixels(view: &View, px: f64) -> Vec<Rates> {
    let l = RATE_LADDER.len();
    let mut order: Vec<(usize, usize)> = (0..l).flat_map(|i| (0..l).map(move |j| (i, j))).collect();
    order.sort_by(|a, b| {
        triangles(a.0, a.1)
            .total_cmp(&triangles(b.0, b.1))
            .then(a.cmp(b))
    });
    teapot_patches()
        .iter()
        .map(|patch| {
            let fits = |ru: u32, rv: u32| chord_deviation_px(patch, ru, rv, view) <= px;
            let &(iu, iv) = order
                .iter()
                .find(|&&(iu, iv)| fits(RATE_LADDER[iu], RATE_LADDER[iv]))
                .unwrap_or(&(l - 1, l - 1));
            Rates {
                u: RATE_LADDER[iu],
                v: RATE_LADDER[iv],
            }
        })
        .collect()
}

/// The largest distance, in pixels at `view`, between a patch and its `ru × rv` grid's
/// chords, sampled at the midpoints of every cell's edges and diagonal.
fn chord_deviation_px(patch: &BicubicPatch, ru: u32, rv: u32, view: &View) -> f64 {
    let (ru, rv) = (ru as usize, rv as usize);
    let point = |i: f64, j: f64| patch.evaluate(i / ru as f64, j / rv as f64).0;
    let mut worst = 0.0f64;
    for i in 0..ru {
        for j in 0..rv {
            let (i, j) = (i as f64, j as f64);
            for ((a, b), mid) in [
                (((i, j), (i + 1.0, j)), (i + 0.5, j)),
                (((i, j), (i, j + 1.0)), (i, j + 0.5)),
                (((i, j), (i + 1.0, j + 1.0)), (i + 0.5, j + 0.5)),
                (((i + 1.0, j), (i + 1.0, j + 1.0)), (i + 1.0, j + 0.5)),
                (((i, j + 1.0), (i + 1.0, j + 1.0)), (i + 0.5, j + 1.0)),
            ] {
                let on_surface = point(mid.0, mid.1);
                let chord = 0.5 * (point(a.0, a.1) + point(b.0, b.1));
                let scale = view
                    .camera
                    .pixels_per_unit(on_surface.as_vec3(), view.height)
                    .unwrap_or(0.0) as f64;
                worst = worst.max((on_surface - chord).length() * scale);
            }
        }
    }
    worst
}
