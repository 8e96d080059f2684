//! The camera and its film, where a camera ray's path starts and ends (as Ray Tracing in One
//! Weekend's camera renders). The pinhole camera: where it looks from, the ray through any
//! point of the image, and where a point appears in it. The film: a linear-RGB framebuffer,
//! encoded to sRGB bytes, and the pixel loops that fill it. Rows (or bands of 4 × 4 tiles) run
//! as jobs on rayon's pool with one writer per pixel, so the bytes are the same for one thread
//! or many.

use crate::progress::Progress;
use crate::trace::ray::Ray;
use glam::Vec3;
use image::RgbImage;
use rayon::prelude::*;

/// A perspective camera looking from `eye` towards a target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// The centre of projection.
    pub eye: Vec3,
    /// The point looked at: what the camera orbits about when the view changes.
    target: Vec3,
    forward: Vec3,
    right: Vec3,
    up: Vec3,
    /// tan(vertical field of view / 2).
    tan_half_fov: f32,
}

impl Camera {
    /// A camera at `eye` looking at `target`, with `up` roughly up and a vertical field of view
    /// in degrees.
    pub fn look_at(eye: Vec3, target: Vec3, up: Vec3, vertical_fov_deg: f32) -> Self {
        crate::ray_path!();
        let forward = (target - eye).normalize();
        let right = forward.cross(up).normalize();
        let up = right.cross(forward);
        Camera {
            eye,
            target,
            forward,
            right,
            up,
            tan_half_fov: (vertical_fov_deg.to_radians() * 0.5).tan(),
        }
    }

    /// The camera with its eye moved by `offset`, still aimed at the point `pivot` ahead of
    /// the old eye: a small perturbation for tolerance tests.
    pub fn nudged(&self, offset: Vec3, pivot: f32) -> Self {
        crate::ray_path!();
        let eye = self.eye + offset;
        let target = self.eye + self.forward * pivot;
        let forward = (target - eye).normalize();
        let right = forward.cross(Vec3::Y).normalize();
        Camera {
            eye,
            target,
            forward,
            right,
            up: right.cross(forward),
            tan_half_fov: self.tan_half_fov,
        }
    }

    /// The point it looks at.
    pub fn target(&self) -> Vec3 {
        crate::ray_path!();
        self.target
    }

    /// Its vertical field of view, in degrees.
    pub fn vertical_fov_deg(&self) -> f32 {
        crate::ray_path!();
        2.0 * self.tan_half_fov.atan().to_degrees()
    }

    /// The same camera moved around its target to look from `direction` (from the target
    /// towards the eye), at the same distance: the framing is kept, the viewpoint changes.
    pub fn orbit(&self, direction: Vec3) -> Self {
        crate::ray_path!();
        let distance = (self.eye - self.target).length();
        let fov_deg = (self.tan_half_fov.atan() * 2.0).to_degrees();
        let eye = self.target + direction.normalize() * distance;
        Camera::look_at(eye, self.target, Vec3::Y, fov_deg)
    }

    /// Where `p` appears in the image (pixels, `y = 0` at the top), if it is in front of the
    /// camera: the inverse of `ray`.
    pub fn project(&self, p: Vec3, width: u32, height: u32) -> Option<(f32, f32)> {
        crate::ray_path!();
        let d = p - self.eye;
        let z = d.dot(self.forward);
        if z <= 0.0 {
            return None;
        }
        let aspect = width as f32 / height as f32;
        let px = d.dot(self.right) / z / (aspect * self.tan_half_fov);
        let py = d.dot(self.up) / z / self.tan_half_fov;
        Some((
            (px + 1.0) * 0.5 * width as f32,
            (1.0 - py) * 0.5 * height as f32,
        ))
    }

    /// How many pixels one unit of length spans at `p`, across the line of sight, in an image
    /// `height` pixels tall; `None` behind the camera.
    pub fn pixels_per_unit(&self, p: Vec3, height: u32) -> Option<f32> {
        crate::ray_path!();
        let z = (p - self.eye).dot(self.forward);
        (z > 0.0).then(|| height as f32 / (2.0 * self.tan_half_fov * z))
    }

    /// The ray through image position (`x`, `y`) in pixels, `y = 0` at the top; pixel centres
    /// sit at half-integers. The direction is unit length.
    pub fn ray(&self, x: f32, y: f32, width: u32, height: u32) -> Ray {
        crate::ray_path!();
        let aspect = width as f32 / height as f32;
        let px = (x / width as f32 * 2.0 - 1.0) * aspect * self.tan_half_fov;
        let py = (1.0 - y / height as f32 * 2.0) * self.tan_half_fov;
        let direction = (self.forward + px * self.right + py * self.up).normalize();
        Ray::new(self.eye, direction)
    }
}

/// What the film is exposed to: the camera its rays leave, and the radiance along them, one
/// by one and in rows of four (for a `Scene`, the integrator's `trace` and `trace_rows`). A
/// trait only so that this file, whose camera the scene holds, need not import the scene.
pub trait Radiance: Sync {
    /// The camera.
    fn camera(&self) -> &Camera;
    /// The radiance (linear RGB) along one camera ray.
    fn trace(&self, ray: &Ray) -> Vec3;
    /// The radiance along each of `G` rows of four camera rays, traced as packets.
    fn trace_rows<const G: usize>(&self, rows: &[[Ray; 4]; G]) -> [[Vec3; 4]; G];
}

/// A linear-RGB image.
#[derive(Debug, Clone, PartialEq)]
pub struct Framebuffer {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row-major pixels, top row first.
    pub pixels: Vec<Vec3>,
}

impl Framebuffer {
    /// 8-bit sRGB. Anything non-finite becomes black, so no NaN reaches a pixel.
    pub fn to_rgb8(&self) -> RgbImage {
        crate::ray_path!();
        encode_image(self.width, self.height, &self.pixels, |&c| c)
    }
}

/// The 8-bit sRGB image of row-major `pixels`, each's linear colour `linear(pixel)`: encoded
/// in parallel over rows, as three `powf` a pixel add up on a large image.
pub fn encode_image<T: Sync>(
    width: u32,
    height: u32,
    pixels: &[T],
    linear: impl Fn(&T) -> Vec3 + Sync,
) -> RgbImage {
    crate::ray_path!();
    let mut img = RgbImage::new(width, height);
    let row = width.max(1) as usize;
    img.par_chunks_mut(3 * row)
        .zip(pixels.par_chunks(row))
        .for_each(|(bytes, pixels)| {
            for (dst, src) in bytes.chunks_exact_mut(3).zip(pixels) {
                let rgb = linear(src).to_array().map(encode_srgb);
                dst.copy_from_slice(&rgb);
            }
        });
    img
}

/// Linear [0, 1] to an sRGB byte (clamped; NaN to 0).
pub fn encode_srgb(linear: f32) -> u8 {
    crate::ray_path!();
    let x = if linear.is_finite() {
        linear.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0 + 0.5) as u8
}

/// Evaluates `f(x, y)` for every pixel in parallel over rows, with a progress bar on long runs.
pub fn par_pixels<T: Send + Clone + Default>(
    width: u32,
    height: u32,
    label: &str,
    f: impl Fn(u32, u32) -> T + Sync,
) -> Vec<T> {
    crate::ray_path!();
    let mut out = vec![T::default(); width as usize * height as usize];
    let progress = Progress::new(height as u64, label);
    out.par_chunks_mut(width.max(1) as usize)
        .enumerate()
        .for_each(|(y, row)| {
            for (x, px) in row.iter_mut().enumerate() {
                *px = f(x as u32, y as u32);
            }
            progress.inc();
        });
    progress.finish();
    out
}

/// Evaluates `tile(x, y)` for every 4 × 4 tile of pixels (its top left corner, rows of four
/// in the answer) in parallel over bands of four rows. Past the image's right and bottom
/// edges the tile's answers are dropped. Each pixel has one writer: the same bytes for one
/// thread or many.
pub fn par_tiles<T: Send + Clone + Default>(
    width: u32,
    height: u32,
    label: &str,
    tile: impl Fn(u32, u32) -> [[T; 4]; 4] + Sync,
) -> Vec<T> {
    crate::ray_path!();
    let mut out = vec![T::default(); width as usize * height as usize];
    let progress = Progress::new(height.div_ceil(4) as u64, label);
    out.par_chunks_mut(4 * width.max(1) as usize)
        .enumerate()
        .for_each(|(band, rows)| {
            let y = 4 * band as u32;
            for x in (0..width).step_by(4) {
                let answers = tile(x, y);
                for (dy, line) in rows.chunks_mut(width as usize).enumerate() {
                    let columns = (width - x).min(4) as usize;
                    let start = x as usize;
                    line[start..start + columns].clone_from_slice(&answers[dy][..columns]);
                }
            }
            progress.inc();
        });
    progress.finish();
    out
}

/// The rays `ray(x, y)` of the 4 × 4 tile at (`x`, `y`), row by row. Pixels past the image's
/// edges repeat its last column or row (their answers are dropped). Plain loops: the compiler
/// left nested array closures as calls, which cost as much as tracing the rays.
pub fn tile_rays(
    x: u32,
    y: u32,
    width: u32,
    height: u32,
    ray: impl Fn(u32, u32) -> Ray,
) -> [[Ray; 4]; 4] {
    crate::ray_path!();
    let mut rows = [[Ray::new(Vec3::ZERO, Vec3::Z); 4]; 4];
    for (dy, row) in (0u32..).zip(&mut rows) {
        for (dx, r) in (0u32..).zip(row) {
            *r = ray((x + dx).min(width - 1), (y + dy).min(height - 1));
        }
    }
    rows
}

/// The most samples per axis traced in packets (the command line's limit).
const MAX_PACKED_SAMPLES: u32 = 16;

/// Renders `scene` with `samples × samples` stratified rays per pixel (1 = pixel centres).
/// Camera rays are traced in packets, the same image as one by one: each 4 × 4 tile's pixel
/// centres (one sample), or each 2 × 2 block of a pixel's samples (an even number per axis;
/// faster than a packet of four pixels' samples at two per axis: see the performance notes,
/// "What the code's comments measured").
pub fn render(scene: &impl Radiance, width: u32, height: u32, samples: u32) -> Framebuffer {
    crate::ray_path!();
    let camera = scene.camera();
    let samples = samples.max(1);
    let weight = 1.0 / (samples * samples) as f32;
    let ray = |x: u32, y: u32, i: u32, j: u32| {
        let sx = x as f32 + (j as f32 + 0.5) / samples as f32;
        let sy = y as f32 + (i as f32 + 0.5) / samples as f32;
        camera.ray(sx, sy, width, height)
    };
    if samples == 1 {
        // Each 4 × 4 tile's pixel centres are one packet.
        let pixels = par_tiles(width, height, "render", |x, y| {
            let rows = tile_rays(x, y, width, height, |px, py| ray(px, py, 0, 0));
            // The sum of one sample, as below, so that the pixel is the same.
            scene
                .trace_rows(&rows)
                .map(|row| row.map(|c| (Vec3::ZERO + c) * weight))
        });
        return Framebuffer {
            width,
            height,
            pixels,
        };
    }
    let pixels = par_pixels(width, height, "render", |x, y| {
        let mut sum = Vec3::ZERO;
        if samples % 2 == 0 && samples <= MAX_PACKED_SAMPLES {
            // Each 2 × 2 block of a pixel's samples is one packet. A pair
            // of sample rows is kept and summed row by row, the order of one by one, so the
            // pixel is the same.
            let n = samples as usize;
            for i in (0..samples).step_by(2) {
                let mut rows = [[Vec3::ZERO; MAX_PACKED_SAMPLES as usize]; 2];
                for j in (0..samples).step_by(2) {
                    let block = [(0, 0), (0, 1), (1, 0), (1, 1)];
                    let rays = block.map(|(di, dj)| ray(x, y, i + di, j + dj));
                    let [colours] = scene.trace_rows(std::array::from_ref(&rays));
                    for ((di, dj), r) in block.iter().zip(colours) {
                        rows[*di as usize][(j + dj) as usize] = r;
                    }
                }
                for row in &rows {
                    for r in &row[..n] {
                        sum += *r;
                    }
                }
            }
        } else {
            for i in 0..samples {
                for j in 0..samples {
                    sum += scene.trace(&ray(x, y, i, j));
                }
            }
        }
        sum * weight
    });
    Framebuffer {
        width,
        height,
        pixels,
    }
}

/// `render` with the radiance of each camera ray given by `radiance` (an exercise's picture:
/// the scene traced with the learner's function in one step), ray by ray: where `radiance` is
/// `Scene::trace`, the same pixels as `render`, bit for bit.
pub fn render_rays(
    scene: &impl Radiance,
    width: u32,
    height: u32,
    samples: u32,
    radiance: impl Fn(&Ray) -> Vec3 + Sync,
) -> Framebuffer {
    crate::ray_path!();
    let (camera, samples) = (scene.camera(), samples.max(1));
    let weight = 1.0 / (samples * samples) as f32;
    let pixels = par_pixels(width, height, "render", |x, y| {
        let mut sum = Vec3::ZERO;
        for i in 0..samples {
            for j in 0..samples {
                let sx = x as f32 + (j as f32 + 0.5) / samples as f32;
                let sy = y as f32 + (i as f32 + 0.5) / samples as f32;
                sum += radiance(&camera.ray(sx, sy, width, height));
            }
        }
        sum * weight
    });
    Framebuffer {
        width,
        height,
        pixels,
    }
}
