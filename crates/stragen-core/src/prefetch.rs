//! A hint to the CPU to start loading memory a later step will read.
//!
//! Training on a large map is bound by memory latency, not by arithmetic: a
//! GNG signal at 5e4 nodes reads a random data row and a few dozen random
//! cache lines of the network. Where an address is known a step ahead (the
//! next signal's row is the generator's next draw), asking for it early
//! hides its latency behind the current step. A hint changes no result.

/// Asks for the cache line holding `*p` (a no-op off x86-64).
#[inline(always)]
pub(crate) fn prefetch<T>(p: &T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: a prefetch never faults and reads nothing into the program;
    // SSE, which provides it, is part of every x86-64 CPU.
    unsafe {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        _mm_prefetch::<_MM_HINT_T0>((p as *const T).cast());
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = p;
}
