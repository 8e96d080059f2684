//! Which source files a ray runs through, recorded as it runs: the book's "A camera ray's path"
//! is checked against this record by the suite (`tests/suite/structure.rs`), not written from
//! memory. Every function another file can call in `geometry`, `trace` and `render` opens with
//! [`ray_path!`] (the structure test checks that too), so no file a ray enters goes unrecorded.
//!
//! Without the `ray-path` feature (which only the test suite turns on) the macro is nothing at
//! all: release builds pay not even a branch.

use std::cell::{Cell, RefCell};
use std::sync::atomic::{AtomicUsize, Ordering};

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

/// Whether a recording is under way anywhere (checked first, so that nothing else is touched
/// otherwise).
static RECORDING: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// This thread's recording, when it is the one recorded: the entries in the order they ran.
    static LOG: RefCell<Option<Vec<Entered>>> = const { RefCell::new(None) };
    static DEPTH: Cell<u32> = const { Cell::new(0) };
}

/// Runs `work` on a thread pool of its own, one thread wide (so its parallel loops run there
/// too, in order), and returns what it returned with every recorded function it entered.
/// Other work running at the same moment, on other threads, is not recorded.
pub fn record<R: Send>(work: impl FnOnce() -> R + Send) -> (R, Vec<Entered>) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a thread for the recording");
    pool.install(|| {
        LOG.with(|log| *log.borrow_mut() = Some(Vec::new()));
        RECORDING.fetch_add(1, Ordering::SeqCst);
        let out = work();
        RECORDING.fetch_sub(1, Ordering::SeqCst);
        let log = LOG.with(|log| log.borrow_mut().take()).unwrap_or_default();
        (out, log)
    })
}

/// Notes that the function whose body starts at `line` of `file` was entered, until the guard is dropped (what
/// [`ray_path!`] expands to).
#[doc(hidden)]
#[inline]
pub fn enter(file: &'static str, line: u32) -> Option<Leave> {
    if RECORDING.load(Ordering::Relaxed) == 0 {
        return None;
    }
    LOG.with(|log| {
        let mut log = log.borrow_mut();
        let log = log.as_mut()?;
        let depth = DEPTH.with(|d| d.replace(d.get() + 1));
        log.push(Entered { file, line, depth });
        Some(Leave)
    })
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
