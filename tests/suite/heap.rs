//! The library's allocator (`smoothray::pages`), which the suite runs on like every binary:
//! large blocks on pages of their own, their bytes kept as they grow, shrink and cross the
//! threshold; and `held_by`, the count the memory-accounting tests read.

pub use smoothray::pages::held_by;
use smoothray::pages::OWN_PAGES;

const HUGE_PAGE: usize = 2 << 20;

/// A fresh large block starts on a huge page's boundary: the allocator is the one in use, and
/// it mapped the block itself (glibc's large blocks start 16 bytes past a page).
#[test]
#[cfg(all(target_os = "linux", target_arch = "x86_64"))]
fn a_large_block_gets_pages_of_its_own() {
    for size in [OWN_PAGES, OWN_PAGES + 1, 3 * OWN_PAGES + 12_345] {
        let block: Vec<u8> = Vec::with_capacity(size);
        assert_eq!(block.as_ptr() as usize % HUGE_PAGE, 0, "{size} bytes");
    }
}

/// A zeroed large block (fresh pages) reads as zero, and writes stick.
#[test]
fn a_zeroed_large_block_is_zero() {
    let mut block = vec![0u64; 2 * OWN_PAGES / 8 + 3];
    assert!(block.iter().all(|&x| x == 0));
    block
        .iter_mut()
        .enumerate()
        .for_each(|(i, x)| *x = i as u64);
    assert!(block.iter().enumerate().all(|(i, &x)| x == i as u64));
}

/// A vector that grows from small to large (system → own pages), grows on (the pages moved),
/// shrinks within its pages, then shrinks small again (own pages → system) keeps every value.
#[test]
fn a_block_keeps_its_bytes_across_the_threshold() {
    let value = |i: usize| (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    let mut v: Vec<u64> = Vec::with_capacity(1024);
    let large = 5 * OWN_PAGES / 8;
    for i in 0..large {
        v.push(value(i));
    }
    assert!(v.capacity() * 8 >= OWN_PAGES);
    assert!(v.iter().enumerate().all(|(i, &x)| x == value(i)));
    v.truncate(large / 2);
    v.shrink_to_fit();
    assert!(v.iter().enumerate().all(|(i, &x)| x == value(i)));
    v.truncate(OWN_PAGES / 64);
    v.shrink_to_fit();
    assert!(v.capacity() * 8 < OWN_PAGES);
    assert!(v.iter().enumerate().all(|(i, &x)| x == value(i)));
}

/// `held_by` counts what a build keeps, large blocks and small, and not what it frees.
#[test]
fn held_by_counts_what_is_kept() {
    let (kept, held) = held_by(|| {
        let scratch = vec![1u8; 3 * OWN_PAGES];
        let kept = (vec![2u8; OWN_PAGES + 7], vec![3u8; 100]);
        drop(scratch);
        kept
    });
    assert_eq!(held, kept.0.len() + kept.1.len());
}
