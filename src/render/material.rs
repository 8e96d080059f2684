//! Materials: the chapters' Phong model, with a reflectance for chapter 6's mirrors, the
//! mirror's direction and its bend above the surface.

use glam::Vec3;

/// Phong's model: ambient + diffuse (Lambert) + specular highlight, per point light, blended
/// with a mirror reflection by `reflectance`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Phong {
    /// Base colour (linear RGB).
    pub color: Vec3,
    /// Share of the colour seen without direct light.
    pub ambient: f32,
    /// Weight of the Lambert term.
    pub diffuse: f32,
    /// Weight of the white highlight.
    pub specular: f32,
    /// Phong exponent: larger is a tighter highlight.
    pub shininess: f32,
    /// Share of the colour that is mirror reflection: 0 is Phong alone, 1 a perfect mirror.
    pub reflectance: f32,
}

impl Phong {
    /// The teapot's glazed red.
    pub const GLAZED: Phong = Phong {
        color: Vec3::new(0.75, 0.18, 0.12),
        ambient: 0.08,
        diffuse: 0.85,
        specular: 0.5,
        shininess: 60.0,
        reflectance: 0.0,
    };

    /// Chapter 6's polished metal: a pale grey, mostly mirror (the tutorial's fig. 3).
    pub const CHROME: Phong = Phong {
        color: Vec3::new(0.8, 0.8, 0.82),
        ambient: 0.05,
        diffuse: 0.6,
        specular: 0.8,
        shininess: 120.0,
        reflectance: 0.8,
    };

    /// A matte prop for the mirror to show.
    pub fn matte(color: Vec3) -> Phong {
        crate::ray_path!();
        Phong {
            color,
            specular: 0.2,
            shininess: 20.0,
            ..Phong::GLAZED
        }
    }

    // ANCHOR: direct
    /// Light reflected towards `to_eye` from one light in direction `to_light` (both unit)
    /// at a point with unit normal `n`, per unit of light intensity. Zero below the horizon.
    pub fn direct(&self, n: Vec3, to_light: Vec3, to_eye: Vec3) -> Vec3 {
        crate::ray_path!();
        let cos = n.dot(to_light);
        if cos <= 0.0 {
            return Vec3::ZERO;
        }
        let mirror = 2.0 * cos * n - to_light;
        let highlight = mirror.dot(to_eye).max(0.0).powf(self.shininess);
        self.diffuse * cos * self.color + Vec3::splat(self.specular * highlight)
    }
    // ANCHOR_END: direct
}

/// Phong's light from one lamp: `(n, to_light, to_eye, material)`, as `Phong::direct`.
pub type DirectFn = fn(Vec3, Vec3, Vec3, &Phong) -> Vec3;
/// The mirror's direction: `(direction, normal)`, as `reflect`.
pub type ReflectFn = fn(Vec3, Vec3) -> Vec3;

/// The two formulas of a lit point that an exercise hands in (2: Phong's light, 6: the mirror's
/// direction): the library's own unless the grader's picture puts the learner's in their place
/// (`Some`). The library's stay inlined: a render's speed is unchanged.
#[derive(Debug, Clone, Copy, Default)]
pub struct Formulas {
    /// In place of `Phong::direct`: `(n, to_light, to_eye, material)`.
    pub direct: Option<DirectFn>,
    /// In place of `reflect`: `(direction, normal)`.
    pub reflect: Option<ReflectFn>,
}

impl Formulas {
    /// Light from one lamp, as `Phong::direct` or the learner's.
    #[inline]
    pub fn direct(&self, n: Vec3, to_light: Vec3, to_eye: Vec3, material: &Phong) -> Vec3 {
        crate::ray_path!();
        match self.direct {
            None => material.direct(n, to_light, to_eye),
            Some(f) => f(n, to_light, to_eye, material),
        }
    }

    /// The mirror's direction, as `reflect` or the learner's.
    #[inline]
    pub fn reflect(&self, d: Vec3, n: Vec3) -> Vec3 {
        crate::ray_path!();
        match self.reflect {
            None => reflect(d, n),
            Some(f) => f(d, n),
        }
    }
}

// ANCHOR: reflect
/// The mirror direction of `d` about the unit normal `n` (`d` need not be unit).
#[inline]
pub fn reflect(d: Vec3, n: Vec3) -> Vec3 {
    crate::ray_path!();
    d - 2.0 * d.dot(n) * n
}
// ANCHOR_END: reflect

/// The smallest cosine a bent reflection keeps with the geometric surface: just above it.
pub const BENT_MIN_COS: f32 = 1e-3;

// ANCHOR: bend_above
/// A reflected unit direction `r` that points below the geometric surface (unit normal `n_g`,
/// on the side the ray came from), bent back to graze just above it; others unchanged.
/// Bending rather than mirroring keeps the reflection continuous with neighbouring pixels
/// (the adaptation Iray makes; Keller et al., "The Iray Light Transport Simulation and
/// Rendering System", 2017).
#[inline]
pub fn bend_above(r: Vec3, n_g: Vec3) -> Vec3 {
    crate::ray_path!();
    let cos = r.dot(n_g);
    if clears_the_bend(cos) {
        return r;
    }
    (r + (BENT_MIN_COS - cos) * n_g)
        .try_normalize()
        .unwrap_or(n_g)
}
// ANCHOR_END: bend_above

/// Whether `bend_above` keeps a reflection with cosine `cos` to the geometric normal as it is
/// (`PathLog::grazing` counts the others).
#[inline]
pub(super) fn clears_the_bend(cos: f32) -> bool {
    crate::ray_path!();
    cos >= BENT_MIN_COS
}
