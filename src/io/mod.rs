//! What goes in and out: flags, figures, files and pictures.
//!
//! - [`cli`]: the flags every chapter shares, and how a binary reports an error.
//! - [`figures`]: a chapter's figures as a short table or one JSON object.
//! - [`files`]: atomic writes, images in the format their name says, CSV rows.
//! - [`picture`]: heatmaps, labels, strips of images side by side, difference maps.
//! - [`chart`]: log–log charts as PNG and SVG.

pub mod chart;
pub mod cli;
pub mod figures;
pub mod files;
pub mod picture;
