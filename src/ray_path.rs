//! Which source files a ray runs through, recorded as it runs: the book's "A camera ray's path"
//! is checked against this record by the suite (`tests/suite/structure.rs`), not written from
//! memory. Every function another file can call in `geometry`, `trace` and `render` opens with
//! [`ray_path!`] (the structure test checks that too), so no file a ray enters goes unrecorded.
//!
//! Without the `ray-path` feature (which only the test suite turns on) the macro is nothing at
//! all: release builds pay not even a branch.

use std::cell::Cell;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

/// One function entered: the file it is in, and how many recorded calls enclose it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Entered {
    /// The source file, as `file!()` names it (`src/trace/world.rs`).
    pub file: &'static str,
    /// The line of the mark: the first line of the function's body.
    pub line: u32,
    /// Recorded calls around this one on its thread: 0 for the outermost.
    pub depth: u32,
}

/// Whether a recording is under way (checked first, so nothing else is touched otherwise).
static RECORDING: AtomicBool = AtomicBool::new(false);
/// The entries of the recording under way, in the order they ran.
static LOG: Mutex<Vec<Entered>> = Mutex::new(Vec::new());
/// Only one recording at a time: tests run in parallel.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

thread_local! {
    static DEPTH: Cell<u32> = const { Cell::new(0) };
}

/// Runs `work` and returns what it returned with every recorded function it entered, on any
/// thread, in order. Calls made by other work at the same moment are recorded too, so record
/// only work that runs alone (one pixel, one ray).
pub fn record<R>(work: impl FnOnce() -> R) -> (R, Vec<Entered>) {
    let _alone = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    LOG.lock().unwrap_or_else(|e| e.into_inner()).clear();
    RECORDING.store(true, Ordering::SeqCst);
    let out = work();
    RECORDING.store(false, Ordering::SeqCst);
    let log = std::mem::take(&mut *LOG.lock().unwrap_or_else(|e| e.into_inner()));
    (out, log)
}

/// Notes that the function whose body starts at `line` of `file` was entered, until the guard is dropped (what
/// [`ray_path!`] expands to).
#[doc(hidden)]
#[inline]
pub fn enter(file: &'static str, line: u32) -> Option<Leave> {
    if !RECORDING.load(Ordering::Relaxed) {
        return None;
    }
    let depth = DEPTH.with(|d| d.replace(d.get() + 1));
    LOG.lock()
        .unwrap_or_else(|e| e.into_inner())
        .push(Entered { file, line, depth });
    Some(Leave)
}

/// Leaving a recorded function: its callees' depth goes back down.
#[doc(hidden)]
pub struct Leave;

impl Drop for Leave {
    fn drop(&mut self) {
        DEPTH.with(|d| d.set(d.get().saturating_sub(1)));
    }
}

/// Opens every function other files call in `geometry`, `trace` and `render`: with the
/// `ray-path` feature it records the function's file for [`record`]; without, it is nothing.
#[macro_export]
macro_rules! ray_path {
    () => {
        #[cfg(feature = "ray-path")]
        let _entered = $crate::ray_path::enter(file!(), line!());
    };
}
