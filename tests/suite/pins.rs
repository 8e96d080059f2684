//! Behaviour no other test reached, pinned before the ray path's refactor moves the code
//! (issue 40): each test here failed with its bug injected.

use glam::Vec3;
use smoothray::geometry::mesh::Mesh;
use smoothray::render::scene::Scene;
use smoothray::trace::ray::Ray;
use std::collections::HashMap;
use std::path::PathBuf;
use std::process::Command;

const CH05: &str = env!("CARGO_BIN_EXE_ch05_smooth_shading");

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("pins");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The ground blocks a shadow ray only from above: a ray that starts below the ground plane
/// (a mesh point under it, a sphere sunk into it) and rises is not blocked by it, though its
/// line crosses the plane ahead.
#[test]
fn the_ground_blocks_only_rays_that_start_above_it() {
    let sheet = Mesh::new(
        "sheet",
        vec![
            Vec3::new(-1.0, 0.0, -1.0),
            Vec3::new(1.0, 0.0, -1.0),
            Vec3::new(0.0, 0.0, 1.0),
        ],
        vec![[0, 2, 1]],
    )
    .unwrap();
    let scene = Scene::standard(sheet);
    let world = &scene.world;
    let far = Vec3::new(5.0, 0.0, 5.0);
    let up = Ray::new(far - Vec3::Y * 0.5, Vec3::new(0.1, 1.0, 0.0).normalize());
    assert!(
        !world.props_block(&up, 10.0, None),
        "the ground blocked a ray from below"
    );
    let down = Ray::new(far + Vec3::Y * 0.5, Vec3::new(0.1, -1.0, 0.0).normalize());
    assert!(
        world.props_block(&down, 10.0, None),
        "the ground let a ray from above through"
    );
}

/// `--export-obj` writes each corner's own normal: every face lists, at each of its vertices,
/// that vertex's normal (chapter 5 has no creases, so one per vertex).
#[test]
fn exported_normals_belong_to_their_corners() {
    let obj = tmp("corners.obj");
    let out = tmp("corners.png");
    let o = Command::new(CH05)
        .args(["--width", "32", "--height", "24", "--tessellation", "3"])
        .args([
            "--export-obj",
            obj.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&obj).unwrap();
    let numbers = |l: &str| -> Vec<f32> {
        l.split_whitespace()
            .skip(1)
            .map(|w| w.parse().unwrap())
            .collect()
    };
    let v: Vec<Vec3> = text
        .lines()
        .filter(|l| l.starts_with("v "))
        .map(|l| Vec3::from_slice(&numbers(l)))
        .collect();
    let vn: Vec<Vec3> = text
        .lines()
        .filter(|l| l.starts_with("vn "))
        .map(|l| Vec3::from_slice(&numbers(l)))
        .collect();
    let mut at_vertex: HashMap<usize, Vec3> = HashMap::new();
    let mut faces = 0;
    for l in text.lines().filter(|l| l.starts_with("f ")) {
        let corners: Vec<(usize, usize)> = l
            .split_whitespace()
            .skip(1)
            .map(|c| {
                let (p, n) = c.split_once("//").unwrap();
                (
                    p.parse::<usize>().unwrap() - 1,
                    n.parse::<usize>().unwrap() - 1,
                )
            })
            .collect();
        for &(p, n) in &corners {
            let normal = vn[n];
            let first = *at_vertex.entry(p).or_insert(normal);
            assert!(
                (first - normal).length() < 1e-5,
                "vertex {p}: {first} in one face, {normal} in another"
            );
        }
        faces += 1;
    }
    assert!(faces > 100 && at_vertex.len() == v.len().min(at_vertex.len()));
}

/// `--export-obj NAME.obj` with a bare file name writes it in the working folder.
#[test]
fn export_obj_takes_a_bare_file_name() {
    let dir = tmp("bare");
    std::fs::create_dir_all(&dir).unwrap();
    let _ = std::fs::remove_file(dir.join("teapot.obj"));
    let o = Command::new(CH05)
        .current_dir(&dir)
        .args([
            "--width",
            "16",
            "--height",
            "12",
            "--tessellation",
            "2",
            "--export-obj",
            "teapot.obj",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(dir.join("teapot.obj").is_file());
}

/// Chapter 11's baseline: among the weightings that meet the budget at the best uniform n, the
/// one with the smallest p95.
#[test]
fn the_best_uniform_mesh_takes_the_weighting_with_the_smallest_p95() {
    use smoothray::chapters::ch11_adaptive::UniformSearch;
    use smoothray::geometry::adaptive::Rates;
    use smoothray::geometry::normals::Weighting;
    use smoothray::measure::adaptive_rates::{measure_every_weighting, standard_view};
    let view = standard_view(64, 48).unwrap();
    let every = |n: u32| measure_every_weighting(&vec![Rates { u: n, v: n }; 32], &view).unwrap();
    // Budgets every weighting meets at n = 2 and at n = 3, so that several compete there.
    let loosest = |n| every(n).iter().map(|s| s.p95_deg).fold(0.0, f64::max);
    let mut contested = 0;
    for budget in [loosest(2), loosest(3), 4.0, 2.0] {
        let best = UniformSearch::new().best(budget, &view).unwrap();
        let met: Vec<_> = Weighting::ALL
            .into_iter()
            .zip(every(best.tessellation))
            .filter(|(_, s)| s.p95_deg <= budget)
            .collect();
        contested += usize::from(met.len() > 1);
        let (weighting, smallest) = met
            .iter()
            .min_by(|a, b| a.1.p95_deg.total_cmp(&b.1.p95_deg))
            .unwrap();
        assert_eq!(
            (best.weighting, best.p95_deg),
            (*weighting, smallest.p95_deg),
            "budget {budget}"
        );
    }
    assert!(contested > 0, "no budget had two weightings to choose from");
}
