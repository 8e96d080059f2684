//! How paths are followed: the integrator's settings, a value of their own apart from the
//! scene's contents (chapter 6 varies them).

use crate::trace::ray::RayOffset;

/// The most reflections a path follows unless told otherwise.
pub const DEFAULT_DEPTH: u32 = 4;

/// How paths are followed: the integrator's settings, apart from the scene's contents.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathSettings {
    /// The most reflections a path follows (`--depth`).
    pub max_depth: u32,
    /// How secondary rays leave a surface.
    pub offset: RayOffset,
    /// Bend reflections that point below the geometric surface back above it.
    pub bend_reflections: bool,
    /// Where shadow rays from mesh hits start.
    pub terminator: Terminator,
    /// Never let a secondary ray hit what it leaves: the oracle chapter 6's acne count
    /// compares against (a flat triangle or a convex sphere cannot truly be met again).
    pub exclude_own: bool,
    /// Count in the path log the secondary rays that meet the triangle or sphere they leave
    /// (`PathLog::own_met`): the oracle traces the same path wherever none does, so chapter 6
    /// re-traces only the other pixels. Costs one triangle or sphere test per shadow ray.
    pub count_own: bool,
}

impl Default for PathSettings {
    fn default() -> Self {
        crate::ray_path!();
        PathSettings {
            max_depth: DEFAULT_DEPTH,
            offset: RayOffset::ErrorBound,
            bend_reflections: true,
            terminator: Terminator::Flat,
            exclude_own: false,
            count_own: false,
        }
    }
}

/// Where shadow rays from a mesh hit start.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Terminator {
    /// At the flat hit: coarse smooth meshes get a jagged shadow terminator.
    #[default]
    Flat,
    /// At Hanika's point, lifted towards the smooth surface (Ray Tracing Gems II, 2021).
    Hanika,
}
