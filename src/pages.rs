//! Where the heap's blocks live: a block of at least [`OWN_PAGES`] bytes is mapped on pages of
//! its own (from a huge page's boundary, and marked for transparent huge pages) and unmapped
//! when it is freed; smaller blocks go to the system allocator. Why: glibc keeps the large
//! blocks a build frees (its threshold for mapping them grows with each one freed), and its
//! other threads' arenas cannot reuse them, so chapter 8's peak memory at 10⁶ triangles was
//! nearly twice what the mesh and the hierarchy hold (measured: see the performance notes,
//! book/src/performance.md, session 24).
//!
//! This is the library's one `unsafe` file: an allocator and the system calls behind it cannot
//! be written without it, and the suite checks that nothing else is.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Blocks at least this large get pages of their own: four megabytes, so the tree's largest
/// arrays and the images do, and the build's middling vectors stay with glibc, which reuses
/// them from build to build (a lower threshold mapped those fresh each time, a higher one
/// left the large ones to glibc: both measured, in the performance notes).
pub const OWN_PAGES: usize = 4 << 20;

/// The allocator every smoothray binary and test runs on.
pub struct PageAllocator;

#[global_allocator]
static ALLOCATOR: PageAllocator = PageAllocator;

thread_local! {
    /// Bytes this thread holds, counted only while `held_by` runs on it.
    static HELD: Cell<Option<isize>> = const { Cell::new(None) };
}

/// `build()` and the heap bytes it still holds when it returns (what it allocated and did not
/// free), counted on this thread: for the tests that check a structure's own account of its
/// memory. `build` must not hand work to other threads.
pub fn held_by<T>(build: impl FnOnce() -> T) -> (T, usize) {
    HELD.with(|h| h.set(Some(0)));
    let value = build();
    let bytes = HELD.with(|h| h.replace(None)).unwrap_or(0);
    (value, bytes.max(0) as usize)
}

fn count(delta: isize) {
    // `try_with`: a thread being torn down has no counter, and is not being measured.
    let _ = HELD.try_with(|h| {
        if let Some(bytes) = h.get() {
            h.set(Some(bytes + delta));
        }
    });
}

/// Whether a block of this layout lives on pages of its own. Page alignment is all a mapping
/// promises once `mremap` has moved it, so larger alignments stay with the system allocator.
fn own_pages(layout: &Layout) -> bool {
    cfg!(all(target_os = "linux", target_arch = "x86_64"))
        && layout.size() >= OWN_PAGES
        && layout.align() <= sys::PAGE
}

impl PageAllocator {
    unsafe fn allocate(&self, layout: Layout, zeroed: bool) -> *mut u8 {
        if own_pages(&layout) {
            // Fresh pages are zero already.
            return unsafe { sys::map(layout.size()) };
        }
        match zeroed {
            true => unsafe { System.alloc_zeroed(layout) },
            false => unsafe { System.alloc(layout) },
        }
    }

    unsafe fn free(&self, ptr: *mut u8, layout: Layout) {
        match own_pages(&layout) {
            true => unsafe { sys::unmap(ptr, layout.size()) },
            false => unsafe { System.dealloc(ptr, layout) },
        }
    }
}

unsafe impl GlobalAlloc for PageAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count(layout.size() as isize);
        unsafe { self.allocate(layout, false) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count(layout.size() as isize);
        unsafe { self.allocate(layout, true) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        count(-(layout.size() as isize));
        unsafe { self.free(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // The caller promises a valid layout of `new_size` at this alignment.
        let new_layout = unsafe { Layout::from_size_align_unchecked(new_size, layout.align()) };
        let moved = match (own_pages(&layout), own_pages(&new_layout)) {
            (false, false) => unsafe { System.realloc(ptr, layout, new_size) },
            (true, true) => unsafe { sys::remap(ptr, layout.size(), new_size) },
            // Across the threshold: a new block, the bytes both hold copied, the old one freed.
            _ => {
                let new = unsafe { self.allocate(new_layout, false) };
                if !new.is_null() {
                    unsafe {
                        std::ptr::copy_nonoverlapping(ptr, new, layout.size().min(new_size));
                        self.free(ptr, layout);
                    }
                }
                new
            }
        };
        if !moved.is_null() {
            count(new_size as isize - layout.size() as isize);
        }
        moved
    }
}

/// The system calls, where pages are 4 KiB and huge pages 2 MiB (x86-64 Linux).
#[cfg(all(target_os = "linux", target_arch = "x86_64"))]
mod sys {
    use libc::{c_void, MAP_ANONYMOUS, MAP_FAILED, MAP_PRIVATE, PROT_READ, PROT_WRITE};

    pub(super) const PAGE: usize = 4096;
    const HUGE_PAGE: usize = 2 << 20;

    /// `size` bytes of fresh (zero) pages, starting on a huge page's boundary; null when the
    /// system has none to give.
    pub(super) unsafe fn map(size: usize) -> *mut u8 {
        let len = size.next_multiple_of(PAGE);
        // A huge page's worth more than needed, so that a 2 MB boundary falls inside; the
        // slack on either side is given back at once.
        let span = len + HUGE_PAGE;
        let flags = MAP_PRIVATE | MAP_ANONYMOUS;
        let start = unsafe {
            libc::mmap(
                std::ptr::null_mut(),
                span,
                PROT_READ | PROT_WRITE,
                flags,
                -1,
                0,
            )
        };
        if start == MAP_FAILED {
            return std::ptr::null_mut();
        }
        let start = start as usize;
        let block = start.next_multiple_of(HUGE_PAGE);
        unsafe {
            if block > start {
                libc::munmap(start as *mut c_void, block - start);
            }
            if start + span > block + len {
                libc::munmap((block + len) as *mut c_void, start + span - block - len);
            }
            // A hint: where the kernel gives no huge pages, the block is on small ones.
            libc::madvise(block as *mut c_void, len, libc::MADV_HUGEPAGE);
        }
        block as *mut u8
    }

    /// Gives back the pages of a block `map` (or `remap`) made for `size` bytes.
    pub(super) unsafe fn unmap(ptr: *mut u8, size: usize) {
        unsafe { libc::munmap(ptr as *mut c_void, size.next_multiple_of(PAGE)) };
    }

    /// The block grown or shrunk to `new_size` bytes, moved by the kernel if it must (its
    /// pages are moved, not copied); null, and the block untouched, when it cannot be.
    pub(super) unsafe fn remap(ptr: *mut u8, size: usize, new_size: usize) -> *mut u8 {
        let (len, new_len) = (size.next_multiple_of(PAGE), new_size.next_multiple_of(PAGE));
        if len == new_len {
            return ptr;
        }
        let moved = unsafe { libc::mremap(ptr as *mut c_void, len, new_len, libc::MREMAP_MAYMOVE) };
        match moved == MAP_FAILED {
            true => std::ptr::null_mut(),
            false => moved as *mut u8,
        }
    }
}

/// Elsewhere every block goes to the system allocator (`own_pages` is false), and these are
/// never called.
#[cfg(not(all(target_os = "linux", target_arch = "x86_64")))]
mod sys {
    pub(super) const PAGE: usize = 4096;
    pub(super) unsafe fn map(_: usize) -> *mut u8 {
        std::ptr::null_mut()
    }
    pub(super) unsafe fn unmap(_: *mut u8, _: usize) {}
    pub(super) unsafe fn remap(_: *mut u8, _: usize, _: usize) -> *mut u8 {
        std::ptr::null_mut()
    }
}
