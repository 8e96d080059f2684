//! What goes in and out: flags, figures, files and pictures.
//!
//! - [`cli`]: the flags every chapter shares, and how a binary reports an error.
//! - [`figures`]: a chapter's figures as a short table or one JSON object.
//! - [`files`]: atomic writes, images in the format their name says, CSV rows.
//! - [`picture`]: heatmaps, strips of labelled images side by side, difference maps.
//! - [`label`]: a line of text drawn into a picture, in the charts' DejaVu Sans.
//! - [`chart`]: log–log charts as PNG and SVG.

pub mod chart;
pub mod cli;
pub mod figures;
pub mod files;
pub mod label;
pub mod picture;
