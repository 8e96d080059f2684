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

/// One step of a recording, in the order they ran.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Step {
    /// A marked function was entered.
    Enter(Entered),
    /// The function entered last and not yet left returned.
    Leave,
    /// The integrator starts on its shadow rays (`ray_path!(shadow_rays)`).
    ShadowRays,
}

/// Whether a recording is under way anywhere (checked first, so that nothing else is touched
/// otherwise).
static RECORDING: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// This thread's recording, when it is the one recorded: the steps in the order they ran.
    static LOG: RefCell<Option<Vec<Step>>> = const { RefCell::new(None) };
}

/// Runs `work` on a thread pool of its own, one thread wide (so its parallel loops run there
/// too, in order), and returns what it returned with every step of the recorded functions it
/// entered. Other work running at the same moment, on other threads, is not recorded.
pub fn record<R: Send>(work: impl FnOnce() -> R + Send) -> (R, Vec<Step>) {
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

/// Notes `step` if this thread is the one recorded; whether it was noted.
#[cold]
#[inline(never)]
fn note(step: Step) -> bool {
    LOG.with(|log| match log.borrow_mut().as_mut() {
        Some(log) => {
            log.push(step);
            true
        }
        None => false,
    })
}

/// A marked function while it runs: made by [`ray_path!`], it notes the function's entry, and
/// its return when dropped, so the suite can tell which file called which.
#[doc(hidden)]
pub struct Frame(bool);

impl Frame {
    /// Notes that the function whose body starts at `line` of `file` was entered, if this
    /// thread is the one recorded.
    #[doc(hidden)]
    #[inline(always)]
    pub fn enter(file: &'static str, line: u32) -> Frame {
        Frame(recording() && note(Step::Enter(Entered { file, line })))
    }
}

impl Drop for Frame {
    #[inline(always)]
    fn drop(&mut self) {
        if self.0 {
            note(Step::Leave);
        }
    }
}

/// Notes that the integrator starts on its shadow rays, if this thread is the one recorded.
#[doc(hidden)]
#[inline(always)]
pub fn shadow_rays() {
    if recording() {
        note(Step::ShadowRays);
    }
}

/// Opens every function other files call in `geometry`, `trace` and `render`: with the
/// `ray-path` feature it records the function's file, and its return, for [`record`]; without,
/// it is nothing. `ray_path!(shadow_rays)` marks where the integrator's shadow rays begin.
#[macro_export]
macro_rules! ray_path {
    () => {
        #[cfg(feature = "ray-path")]
        let _entered = $crate::ray_path::Frame::enter(file!(), line!());
    };
    (shadow_rays) => {
        #[cfg(feature = "ray-path")]
        $crate::ray_path::shadow_rays();
    };
}
