//! Chapter 8: the benchmark meshes are Embree's, and the BVH finds what brute force finds.
//! One part a file:
//!
//! - `benchmark.rs`: the benchmark's meshes and camera are Embree's, and its figures are the
//!   same on one thread or two;
//! - `bvh_build.rs`: the tree the build makes: the same on any thread count, as good as
//!   measured, and its leaves split to fit;
//! - `traversal.rs`: every walk of the tree (single rays four- and eight-wide, packets of 4
//!   and 16, shadow rays, a tree deeper than the short stack) finds what brute force finds.
//!
//! What they share is here: whether this CPU runs the eight-wide walk.

mod benchmark;
mod bvh_build;
mod traversal;

/// Whether this CPU has what the eight-wide walk needs (AVX2 and FMA, as pulp's x86-64-v3
/// level), asked of the standard library rather than of the tracer: where it does, the
/// eight-wide tests demand that the eight-wide path ran; elsewhere they say that they skip.
fn cpu_has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    return std::arch::is_x86_feature_detected!("avx2")
        && std::arch::is_x86_feature_detected!("fma");
    #[cfg(not(target_arch = "x86_64"))]
    return false;
}
