//! Summaries of angular errors: mean, 95th percentile and maximum, in degrees.

use glam::Vec3;

/// Angular error statistics over a set of samples, in degrees.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct AngleStats {
    /// Number of samples.
    pub count: usize,
    /// Mean error.
    pub mean_deg: f64,
    /// 95th percentile (nearest rank).
    pub p95_deg: f64,
    /// Largest error.
    pub max_deg: f64,
}

impl AngleStats {
    /// Statistics of `errors_deg` (NaN samples are a bug upstream and are counted as 180°).
    pub fn of(errors_deg: &[f64]) -> AngleStats {
        if errors_deg.is_empty() {
            return AngleStats::default();
        }
        let mut sorted: Vec<f64> = errors_deg
            .iter()
            .map(|e| if e.is_nan() { 180.0 } else { *e })
            .collect();
        sorted.sort_by(f64::total_cmp);
        let rank = ((0.95 * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len()) - 1;
        AngleStats {
            count: sorted.len(),
            mean_deg: sorted.iter().sum::<f64>() / sorted.len() as f64,
            p95_deg: sorted[rank],
            max_deg: sorted[sorted.len() - 1],
        }
    }

    /// Rounded to `digits` decimals, for snapshots and tables.
    pub fn rounded(&self, digits: i32) -> AngleStats {
        let r = |x: f64| (x * 10f64.powi(digits)).round() / 10f64.powi(digits);
        AngleStats {
            count: self.count,
            mean_deg: r(self.mean_deg),
            p95_deg: r(self.p95_deg),
            max_deg: r(self.max_deg),
        }
    }
}

/// The angle between two directions in degrees, in f64, accurate near 0 (atan2, not acos).
pub fn angle_deg(a: Vec3, b: Vec3) -> f64 {
    let (a, b) = (a.as_dvec3(), b.as_dvec3());
    a.cross(b).length().atan2(a.dot(b)).to_degrees()
}
