//! The reader's tools over every chapter.
//!
//! - [`golden`]: golden images: tolerances, checks that write their evidence, re-blessing.
//! - [`compare`]: two images or two chapters side by side, with every metric.
//! - [`report`]: one static HTML page with every chapter's goldens and figures.
//! - [`book`]: the book's markdown as HTML pages, code included by anchor, this run's figures.
//! - [`exercise`]: exercises that grade themselves: property checks with hints, the picture.

pub mod book;
pub mod compare;
pub mod exercise;
pub mod golden;
pub mod report;
