//! Heap bytes held by what one thread builds: a counting allocator for the tests that check a
//! structure's own account of its memory (`memory_bytes`) against what it really allocated.
//! The only `unsafe` in the project: `GlobalAlloc` cannot be implemented without it, and it
//! only forwards to the system allocator.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    /// Bytes this thread holds, counted only while `held_by` runs on it.
    static HELD: Cell<Option<isize>> = const { Cell::new(None) };
}

fn count(delta: isize) {
    // `try_with`: a thread being torn down has no counter, and is not being measured.
    let _ = HELD.try_with(|h| {
        if let Some(bytes) = h.get() {
            h.set(Some(bytes + delta));
        }
    });
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count(layout.size() as isize);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        count(-(layout.size() as isize));
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count(new_size as isize - layout.size() as isize);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// `build()` and the heap bytes it still holds when it returns (what it allocated and did not
/// free), counted on this thread: `build` must not hand work to other threads.
pub fn held_by<T>(build: impl FnOnce() -> T) -> (T, usize) {
    HELD.with(|h| h.set(Some(0)));
    let value = build();
    let bytes = HELD.with(|h| h.replace(None)).unwrap_or(0);
    (value, bytes.max(0) as usize)
}
