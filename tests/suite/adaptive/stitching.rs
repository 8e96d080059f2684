//! One patch's tessellation by the adaptive mesher: the plain grid where the edges match, and
//! otherwise an inner grid stitched to its edges, tiling the patch the right way round.

use smoothray::geometry::adaptive::Rates;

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
