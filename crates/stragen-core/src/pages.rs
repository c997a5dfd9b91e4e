//! Large buffers on huge pages: a buffer read at random (training data of
//! a million rows, a batch of poses) costs a page walk at nearly every
//! access on 4 KiB pages; on 2 MiB pages its translations stay cached.
//! Only the speed depends on this module.

/// Buffers above which the pages are asked to be huge: 4 MiB.
pub const HUGE_BYTES: usize = 1 << 22;

/// `len` copies of `fill`. Every caller fills with a zero (0.0, false),
/// which `vec!` allocates zeroed: a large buffer is fresh zero pages, each
/// mapped when it is first written, so the 128 MB of a batch of 1e6 poses
/// is written once, not filled first (a fifth of `fk`). On Linux a large
/// allocation is advised to use huge pages (`MADV_HUGEPAGE`, honoured
/// where transparent huge pages are `always` or `madvise`): 31 000 faults
/// of 4 KiB pages become 64.
pub fn filled<T: Copy + Send + Sync>(len: usize, fill: T) -> Vec<T> {
    let mut out = vec![fill; len];
    let bytes = len.saturating_mul(std::mem::size_of::<T>());
    if bytes >= HUGE_BYTES {
        advise_huge(out.as_mut_ptr().cast(), bytes);
    }
    out
}

#[cfg(target_os = "linux")]
fn advise_huge(start: *mut u8, bytes: usize) {
    const PAGE: usize = 4096;
    let first = (start as usize).div_ceil(PAGE) * PAGE;
    let end = (start as usize + bytes) / PAGE * PAGE;
    if end > first {
        // SAFETY: the range lies inside an allocation this function's caller
        // owns and has not handed out; madvise only advises (an error, or a
        // kernel without huge pages, changes nothing).
        unsafe {
            libc::madvise(first as *mut libc::c_void, end - first, libc::MADV_HUGEPAGE);
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn advise_huge(_start: *mut u8, _bytes: usize) {}

/// A copy of `values` on huge pages when it is large ([`filled`]): what
/// the training data is copied into, so that a signal's random row costs
/// no page walk (about 5 % of a 1e4-node GNG step on 16 MB of rows).
pub fn copied(values: &[f64]) -> Vec<f64> {
    if std::mem::size_of_val(values) < HUGE_BYTES {
        // Small: a plain copy, not zeroed first (reused heap memory is
        // zeroed by a pass of its own).
        return values.to_vec();
    }
    let mut out = filled(values.len(), 0.0);
    out.copy_from_slice(values);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filled_holds_len_copies_below_and_above_the_huge_page_size() {
        for len in [0, 1, 1000, HUGE_BYTES / 8 + 3] {
            let v = filled(len, 1.5f64);
            assert_eq!(v.len(), len);
            assert!(v.iter().all(|&x| x == 1.5));
        }
    }

    #[test]
    fn a_copy_holds_the_values_below_and_above_the_huge_page_size() {
        for len in [0, 7, HUGE_BYTES / 8 + 3] {
            let v: Vec<f64> = (0..len).map(|i| i as f64 * 0.5 - 3.0).collect();
            assert_eq!(copied(&v), v);
        }
    }
}
