//! Batched per-configuration work with rayon: each configuration writes its
//! own slice of the output, so the result does not depend on the number of
//! threads.

use rayon::prelude::*;

/// Configurations per rayon task: enough work to amortise the scheduling.
const MIN_LEN: usize = 256;

/// Calls `f(scratch, q_row, out_row)` for every configuration of the
/// row-major `q` (`dof` values per row), `width` outputs per row, in
/// parallel; `init` makes one scratch buffer per task.
pub(crate) fn per_row<T, S, I, F>(
    q: &[f64],
    dof: usize,
    width: usize,
    fill: T,
    init: I,
    f: F,
) -> Vec<T>
where
    T: Copy + Send + Sync,
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, &[f64], &mut [T]) + Sync,
{
    per_block(q, dof, width, 1, fill, init, f)
}

/// [`per_row`] by blocks: `f(scratch, q_rows, out_rows)` gets `rows`
/// consecutive configurations (fewer in the last block), for models that
/// pose several at once.
pub(crate) fn per_block<T, S, I, F>(
    q: &[f64],
    dof: usize,
    width: usize,
    rows: usize,
    fill: T,
    init: I,
    f: F,
) -> Vec<T>
where
    T: Copy + Send + Sync,
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, &[f64], &mut [T]) + Sync,
{
    let n = q.len().checked_div(dof).unwrap_or(0);
    let mut out = filled(n * width, fill);
    if width == 0 || dof == 0 {
        return out;
    }
    out.par_chunks_mut(width * rows)
        .zip(q.par_chunks(dof * rows))
        .with_min_len(MIN_LEN.div_ceil(rows))
        .for_each_init(init, |s, (o, block)| f(s, block, o));
    out
}

/// Outputs above which the pages are asked to be huge: 4 MiB.
const HUGE_BYTES: usize = 1 << 22;

/// `len` copies of `fill`. Every caller fills with a zero (0.0, false),
/// which `vec!` allocates zeroed: a large output is fresh zero pages, each
/// mapped when the task computing its rows first writes it, so the 128 MB
/// of a batch of 1e6 poses is written once, not filled first (a fifth of
/// `fk`). On Linux the allocation is advised to use huge pages
/// (`MADV_HUGEPAGE`, honoured where transparent huge pages are `always` or
/// `madvise`): 31 000 faults of 4 KiB pages become 64. Only the speed
/// depends on either.
fn filled<T: Copy + Send + Sync>(len: usize, fill: T) -> Vec<T> {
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
    fn per_row_writes_every_row_at_any_size() {
        let n = HUGE_BYTES / 16 + 5; // two f64 outputs a row: above the threshold
        let q: Vec<f64> = (0..n).map(|i| i as f64).collect();
        let out = per_row(
            &q,
            1,
            2,
            0.0,
            || (),
            |_, row, o| {
                o[0] = row[0];
                o[1] = -row[0];
            },
        );
        assert!(out
            .chunks_exact(2)
            .enumerate()
            .all(|(i, o)| o == [i as f64, -(i as f64)]));
    }
}
