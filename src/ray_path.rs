//! Which source files a ray runs through, recorded as it runs: the book's "A camera ray's path"
//! is checked against this record by the suite (`tests/suite/ray_path.rs`), not written from
//! memory. Every function another file can call in `geometry`, `trace` and `render` opens with
//! [`ray_path!`](crate::ray_path!) (the suite checks that too), so no file a ray enters goes unrecorded.
//!
//! Without the `ray-path` feature (which only the test suite turns on) the macro is nothing at
//! all: release builds pay not even a branch.

use std::cell::RefCell;
use std::sync::atomic::{AtomicUsize, Ordering};

/// One function entered: the file it is in, and where.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Entered {
    /// The source file, as `file!()` names it (`src/trace/world.rs`).
    pub file: &'static str,
    /// The line of the mark: the first line of the function's body.
    pub line: u32,
}

/// Whether a recording is under way anywhere (checked first, so that nothing else is touched
/// otherwise).
static RECORDING: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// This thread's recording, when it is the one recorded: the entries in the order they ran.
    static LOG: RefCell<Option<Vec<Entered>>> = const { RefCell::new(None) };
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

/// Whether a recording is under way anywhere: the one test the mark makes when no recording
/// is (a load and a branch).
#[doc(hidden)]
#[inline(always)]
pub fn recording() -> bool {
    RECORDING.load(Ordering::Relaxed) != 0
}

/// Notes that the function whose body starts at `line` of `file` was entered, if this thread
/// is the one recorded (what [`ray_path!`] calls while a recording is under way).
#[doc(hidden)]
#[cold]
#[inline(never)]
pub fn enter(file: &'static str, line: u32) {
    LOG.with(|log| {
        if let Some(log) = log.borrow_mut().as_mut() {
            log.push(Entered { file, line });
        }
    });
}

/// Opens every function other files call in `geometry`, `trace` and `render`: with the
/// `ray-path` feature it records the function's file for [`record`]; without, it is nothing.
#[macro_export]
macro_rules! ray_path {
    () => {
        #[cfg(feature = "ray-path")]
        if $crate::ray_path::recording() {
            $crate::ray_path::enter(file!(), line!());
        }
    };
}
