//! The whole test suite as one crate: one link instead of ten, so `cargo test` builds in
//! minutes on two cores. Each module is one part of the project, named for it.

mod acceleration;
mod cli;
mod curved;
mod exact;
mod geometry;
mod golden;
mod obj;
mod reflective;
mod smooth;
mod speed_accuracy;
mod stability;
mod workflow;
