//! Batched per-configuration work with rayon: each configuration writes its
//! own slice of the output, so the result does not depend on the number of
//! threads.

use crate::pages::filled;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn per_row_writes_every_row_at_any_size() {
        let n = crate::pages::HUGE_BYTES / 16 + 5; // two f64 outputs a row: above the threshold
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
