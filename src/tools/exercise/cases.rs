//! The checks' inputs, the same on every run (so a grade never changes between runs), and
//! how an answer is compared with the expected value and shown to the learner.

use glam::Vec3;

/// A small deterministic random source for the checks' inputs (xorshift): the same cases on
/// every run, so a grade never changes with the weather.
pub struct Cases(u64);

impl Cases {
    /// A source started from `seed`.
    pub fn new(seed: u64) -> Cases {
        Cases(seed.max(1))
    }

    /// A number in [lo, hi).
    pub fn uniform(&mut self, lo: f32, hi: f32) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + (hi - lo) * ((self.0 >> 40) as f32 / (1u64 << 24) as f32)
    }

    /// A point in the cube [-r, r]³.
    pub fn point(&mut self, r: f32) -> Vec3 {
        Vec3::new(
            self.uniform(-r, r),
            self.uniform(-r, r),
            self.uniform(-r, r),
        )
    }

    /// A unit vector.
    pub fn direction(&mut self) -> Vec3 {
        loop {
            let v = self.point(1.0);
            if (0.01..=1.0).contains(&v.length_squared()) {
                return v.normalize();
            }
        }
    }
}

/// Whether `a` and `b` agree within `tolerance`, relative to their size (at least 1).
pub fn near(a: Vec3, b: Vec3, tolerance: f32) -> bool {
    (a - b).length() <= tolerance * a.length().max(b.length()).max(1.0)
}

/// A vector as a learner reads it, three decimals.
pub fn show(v: Vec3) -> String {
    format!("({:.3}, {:.3}, {:.3})", v.x, v.y, v.z)
}

/// Triangles of every shape and size, none degenerate.
pub fn triangles(seed: u64, count: usize) -> Vec<[Vec3; 3]> {
    let mut cases = Cases::new(seed);
    let mut out = Vec::new();
    while out.len() < count {
        let t = [cases.point(3.0), cases.point(3.0), cases.point(3.0)];
        if (t[1] - t[0]).cross(t[2] - t[0]).length() > 0.5 {
            out.push(t);
        }
    }
    out
}
