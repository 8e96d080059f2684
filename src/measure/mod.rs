//! The figures the chapters report.
//!
//! - [`stats`]: angle statistics (mean, p95, max) and the angle between two directions.
//! - [`normal_error`]: per hit pixel, a shading normal against the exact one.
//! - [`image_diff`]: how two images differ: SSIM, RMS, changed pixels, FLIP.
//! - [`silhouette`]: which pixels meet the object, and how two outlines disagree.
//! - [`position_error`]: how far a mesh lies from its exact patches.
//! - [`exact_stability`]: where the exact intersector misses or finds the wrong root.
//! - [`adaptive_rates`]: chapter 11's rates per patch, measured to meet a budget.
//! - [`cost`]: median timings, thread pools of a given size, peak memory.

pub mod adaptive_rates;
pub mod cost;
pub mod exact_stability;
pub mod image_diff;
pub mod normal_error;
pub mod position_error;
pub mod silhouette;
pub mod stats;
