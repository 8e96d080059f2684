//! Procedural meshes with known surfaces: UV sphere, icosphere, torus, cube.
//! All are centred at the origin, y up, wound counter-clockwise seen from outside.

use crate::error::{Error, Result};
use crate::geometry::mesh::{Mesh, Welder};
use crate::geometry::surface::Surface;
use glam::{DVec3, Vec3};
use std::f64::consts::PI;

/// Welding tolerance for the unit-sized shapes.
const WELD_TOLERANCE: f64 = 1e-9;

/// The quads (a, b, c, d) of an `nu × nv` grid of vertices `vertex(i, j)`, `i` along the first
/// direction: a = (i, j), b = (i + 1, j), c = (i + 1, j + 1), d = (i, j + 1).
fn grid_quads(
    nu: usize,
    nv: usize,
    vertex: &mut impl FnMut(usize, usize) -> u32,
) -> impl Iterator<Item = [u32; 4]> {
    let mut quads = Vec::with_capacity(nu * nv);
    for i in 0..nu {
        for j in 0..nv {
            quads.push([
                vertex(i, j),
                vertex(i + 1, j),
                vertex(i + 1, j + 1),
                vertex(i, j + 1),
            ]);
        }
    }
    quads.into_iter()
}

/// Builds a mesh from a welder's output, turning any inward-wound triangle outward.
fn finish(
    name: &str,
    welder: Welder,
    mut triangles: Vec<[u32; 3]>,
    outward: impl Fn(Vec3) -> Vec3,
    surface: Surface,
    exact: bool,
) -> Result<Mesh> {
    for t in &mut triangles {
        let [a, b, c] = t.map(|i| welder.positions[i as usize]);
        if (b - a).cross(c - a).dot(outward((a + b + c) / 3.0)) < 0.0 {
            t.swap(1, 2);
        }
    }
    let mut mesh = Mesh::new(name, welder.positions, triangles)?;
    if exact {
        mesh.true_normals = Some(welder.normals);
    }
    mesh.surface = surface;
    Ok(mesh)
}

fn check(name: &str, n: u32, max: u32) -> Result<()> {
    if n == 0 || n > max {
        return Err(Error::new(format!(
            "{name}: tessellation {n} is out of range (1 to {max})"
        )));
    }
    Ok(())
}

/// A unit UV sphere: `4n` slices around, `2n` stacks from pole to pole.
pub fn uv_sphere(n: u32) -> Result<Mesh> {
    crate::ray_path!();
    check("sphere", n, 1024)?;
    let (slices, stacks) = (4 * n as usize, 2 * n as usize);
    let mut w = Welder::new(WELD_TOLERANCE);
    let mut vertex = |i: usize, j: usize| {
        let (theta, phi) = (
            PI * i as f64 / stacks as f64,
            2.0 * PI * j as f64 / slices as f64,
        );
        let p = DVec3::new(
            theta.sin() * phi.cos(),
            theta.cos(),
            theta.sin() * phi.sin(),
        );
        // The poles weld all their slices into one vertex.
        w.vertex(p, p.as_vec3())
    };
    let triangles: Vec<[u32; 3]> = grid_quads(stacks, slices, &mut vertex)
        .flat_map(|[a, b, c, d]| [[a, b, c], [a, c, d]])
        .collect();
    let surface = Surface::Sphere {
        center: Vec3::ZERO,
        radius: 1.0,
    };
    finish("sphere", w, triangles, |c| c, surface, true)
}

/// A unit icosphere: the icosahedron with each triangle split in four `level` times.
pub fn icosphere(level: u32) -> Result<Mesh> {
    crate::ray_path!();
    check("icosphere", level.max(1), 8)?;
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut points: Vec<DVec3> = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| DVec3::new(x, y, z).normalize())
    .collect();
    let mut faces: Vec<[usize; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..level {
        let mut midpoint = std::collections::HashMap::new();
        let mut mid = |a: usize, b: usize, points: &mut Vec<DVec3>| {
            *midpoint.entry((a.min(b), a.max(b))).or_insert_with(|| {
                points.push(((points[a] + points[b]) * 0.5).normalize());
                points.len() - 1
            })
        };
        faces = faces
            .iter()
            .flat_map(|&[a, b, c]| {
                let (ab, bc, ca) = (
                    mid(a, b, &mut points),
                    mid(b, c, &mut points),
                    mid(c, a, &mut points),
                );
                [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
            })
            .collect();
    }
    let mut w = Welder::new(WELD_TOLERANCE);
    let ids: Vec<u32> = points.iter().map(|&p| w.vertex(p, p.as_vec3())).collect();
    let triangles = faces.iter().map(|f| f.map(|i| ids[i])).collect();
    let surface = Surface::Sphere {
        center: Vec3::ZERO,
        radius: 1.0,
    };
    finish("icosphere", w, triangles, |c| c, surface, true)
}

/// A torus around the y axis, major radius 1, minor radius 0.4: `4n` segments around the ring,
/// `2n` around the tube.
pub fn torus(n: u32) -> Result<Mesh> {
    crate::ray_path!();
    check("torus", n, 1024)?;
    let (major, minor) = (1.0f64, 0.4f64);
    let (nu, nv) = (4 * n as usize, 2 * n as usize);
    let mut w = Welder::new(WELD_TOLERANCE);
    let mut vertex = |i: usize, j: usize| {
        let (u, v) = (
            2.0 * PI * i as f64 / nu as f64,
            2.0 * PI * j as f64 / nv as f64,
        );
        let normal = DVec3::new(v.cos() * u.cos(), v.sin(), v.cos() * u.sin());
        let p = DVec3::new(major * u.cos(), 0.0, major * u.sin()) + minor * normal;
        w.vertex(p, normal.as_vec3())
    };
    let triangles: Vec<[u32; 3]> = grid_quads(nu, nv, &mut vertex)
        .flat_map(|[a, b, c, d]| [[a, b, c], [a, c, d]])
        .collect();
    let outward = |c: Vec3| c - Vec3::new(c.x, 0.0, c.z).normalize_or_zero() * major as f32;
    let surface = Surface::Torus {
        center: Vec3::ZERO,
        major: major as f32,
        minor: minor as f32,
    };
    finish("torus", w, triangles, outward, surface, true)
}

/// A cube from −1 to 1, each face an `n × n` grid. Its edges are creases: no exact vertex
/// normal exists there, so none is recorded.
pub fn cube(n: u32) -> Result<Mesh> {
    crate::ray_path!();
    check("cube", n, 1024)?;
    let n = n as usize;
    let mut w = Welder::new(WELD_TOLERANCE);
    let mut triangles = Vec::new();
    for axis in 0..3 {
        for side in [-1.0, 1.0] {
            let normal =
                DVec3::from_array(std::array::from_fn(|k| if k == axis { side } else { 0.0 }));
            let (ua, va) = ((axis + 1) % 3, (axis + 2) % 3);
            let mut vertex = |i: usize, j: usize| {
                let mut p = normal;
                p[ua] = 2.0 * i as f64 / n as f64 - 1.0;
                p[va] = 2.0 * j as f64 / n as f64 - 1.0;
                w.vertex(p, normal.as_vec3())
            };
            triangles.extend(
                grid_quads(n, n, &mut vertex).flat_map(|[a, b, c, d]| [[a, b, c], [a, c, d]]),
            );
        }
    }
    // Outward for a triangle: its centroid's largest axis.
    let outward = |c: Vec3| {
        let k = c.abs().max_position();
        Vec3::from_array(std::array::from_fn(|i| {
            if i == k {
                c[k].signum()
            } else {
                0.0
            }
        }))
    };
    finish("cube", w, triangles, outward, Surface::Unknown, false)
}

/// An open cylinder (radius 1, height 2) of rectangles, each split so that both triangles have
/// their right angle at corner 1 (the tutorial's vb): the mesh on which the tutorial's u/v
/// method is exact. `4n` segments around, `2n` up; the exact normals are radial.
pub fn right_angle_cylinder(n: u32) -> Result<Mesh> {
    crate::ray_path!();
    check("right-angle cylinder", n, 1024)?;
    let (around, up) = (4 * n as usize, 2 * n as usize);
    let mut w = Welder::new(WELD_TOLERANCE);
    // φ runs clockwise seen from +y, so (around × up) points outward.
    let mut vertex = |i: usize, j: usize| {
        let phi = 2.0 * PI * i as f64 / around as f64;
        let normal = DVec3::new(phi.cos(), 0.0, -phi.sin());
        w.vertex(
            normal + DVec3::new(0.0, 2.0 * j as f64 / up as f64 - 1.0, 0.0),
            normal.as_vec3(),
        )
    };
    // Right angles at b in (a, b, c) and at d in (c, d, a).
    let triangles: Vec<[u32; 3]> = grid_quads(around, up, &mut vertex)
        .flat_map(|[a, b, c, d]| [[a, b, c], [c, d, a]])
        .collect();
    let mut mesh = Mesh::new("right_angle_cylinder", w.positions, triangles)?;
    mesh.true_normals = Some(w.normals);
    Ok(mesh)
}

/// The torus of Embree's primary-ray benchmark, built exactly as its C code builds it (every
/// coordinate in f64, stored as f32) so that chapter 8 and Embree trace the same triangles: R = 1, r = 0.4 around z, tilted 30°
/// about x, `nv = round(sqrt(N / 4))` (at least 3), `nu = 2 nv`, triangles in its order.
pub fn bench_torus(target_triangles: usize) -> Result<Mesh> {
    crate::ray_path!();
    let nv = ((target_triangles as f64 / 4.0).sqrt().round() as usize).max(3);
    check("bench-torus", nv as u32, 8192)?;
    let nu = 2 * nv;
    let (sa, ca) = (30f64.to_radians().sin(), 30f64.to_radians().cos());
    let mut positions = Vec::with_capacity(nu * nv);
    for i in 0..nu {
        for j in 0..nv {
            let u = 2.0 * PI * i as f64 / nu as f64;
            let w = 2.0 * PI * j as f64 / nv as f64;
            let rho = 1.0 + 0.4 * w.cos();
            let (x, y, z) = (rho * u.cos(), rho * u.sin(), 0.4 * w.sin());
            positions.push(DVec3::new(x, y * ca - z * sa, y * sa + z * ca).as_vec3());
        }
    }
    let index = |i: usize, j: usize| ((i % nu) * nv + j % nv) as u32;
    let mut triangles = Vec::with_capacity(2 * nu * nv);
    for i in 0..nu {
        for j in 0..nv {
            let (a, b, c, d) = (
                index(i, j),
                index(i + 1, j),
                index(i + 1, j + 1),
                index(i, j + 1),
            );
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    Mesh::new("bench-torus", positions, triangles)
}

/// The Embree benchmark's UV sphere: radius 1.2, `stacks = round(sqrt(N / 4))` (at least 3),
/// `slices = 2 stacks`, pole fans and quads in its order (2 · slices · (stacks − 1) triangles).
pub fn bench_sphere(target_triangles: usize) -> Result<Mesh> {
    crate::ray_path!();
    let st = ((target_triangles as f64 / 4.0).sqrt().round() as usize).max(3);
    check("bench-sphere", st as u32, 8192)?;
    let sl = 2 * st;
    let mut positions = vec![Vec3::new(0.0, 1.2, 0.0)];
    for k in 1..st {
        for j in 0..sl {
            let th = PI * k as f64 / st as f64;
            let ph = 2.0 * PI * j as f64 / sl as f64;
            let p = DVec3::new(th.sin() * ph.cos(), th.cos(), th.sin() * ph.sin()) * 1.2;
            positions.push(p.as_vec3());
        }
    }
    let bottom = positions.len() as u32;
    positions.push(Vec3::new(0.0, -1.2, 0.0));
    let ring = |k: usize, j: usize| (1 + (k - 1) * sl + j % sl) as u32;
    let mut triangles = Vec::with_capacity(2 * sl * (st - 1));
    triangles.extend((0..sl).map(|j| [0, ring(1, j + 1), ring(1, j)]));
    for k in 1..st - 1 {
        for j in 0..sl {
            let (a, b, c, d) = (
                ring(k, j),
                ring(k, j + 1),
                ring(k + 1, j + 1),
                ring(k + 1, j),
            );
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    triangles.extend((0..sl).map(|j| [ring(st - 1, j), ring(st - 1, j + 1), bottom]));
    Mesh::new("bench-sphere", positions, triangles)
}
