//! Planners already made in this process, by view and weighting. A plan is deterministic, and
//! the tour's chapters 7 and 11 plan the same view: the second starts from the first's rungs.
//! Each step keeps the time its finding took (`Step::spent_ms`), so a figure read from here is
//! still the time that work took, not the time of the lookup.

use super::RatePlanner;
use crate::geometry::normals::Weighting;
use std::sync::Mutex;

static MADE: Mutex<Vec<RatePlanner>> = Mutex::new(Vec::new());

/// The planner made for `view` and `weighting`, with every rung it has reached, if any.
pub(super) fn made(view: &super::View, weighting: Weighting) -> Option<RatePlanner> {
    let made = MADE.lock().unwrap_or_else(|e| e.into_inner());
    made.iter()
        .find(|p| p.view == *view && p.weighting == weighting)
        .cloned()
}

/// Keeps `planner` for the next `RatePlanner::new` at its view, unless one with as many rungs
/// is kept already.
pub(super) fn keep(planner: &RatePlanner) {
    let mut made = MADE.lock().unwrap_or_else(|e| e.into_inner());
    match made
        .iter_mut()
        .find(|p| p.view == planner.view && p.weighting == planner.weighting)
    {
        Some(kept) if kept.chain.len() >= planner.chain.len() => {}
        Some(kept) => *kept = planner.clone(),
        None => made.push(planner.clone()),
    }
}
