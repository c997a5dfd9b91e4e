//! The training history's two validation errors (thesis Figures 34-36),
//! record after record: the mean distance from a fixed set of validation
//! samples to their nearest node on the validation columns (raw units), and
//! to the node the network itself picks (nearest on its eta columns, in its
//! learning units).
//!
//! Each record gives exactly the numbers of a fresh search for every sample
//! ([`mean_nearest_distance`], [`mean_winner_distance`]: the naive twin, kept
//! and compared in the tests), summed in the same order, but the nearest
//! nodes are carried from one record to the next by a [`NearestCache`], so a
//! record costs a few distances a sample instead of two searches.
//!
//! When the network learns in min-max units on the validation columns
//! themselves (STRAGEN's effector), the raw nearest node is read from the
//! learning search whenever the spans prove it: a raw distance is a learning
//! distance scaled column by column by the spans, so it lies between the
//! smallest and the largest span times the learning distance. A node nearer
//! than the smallest span times the bound on every other node is the raw
//! nearest too, by a margin far above rounding (no tie can arise inside
//! it), and its raw distance is computed as a fresh search computes it.

use crate::geometry::sq_dist;
use crate::geometry::Metric;
use crate::graph::Network;
use crate::index::brute_nearest_two;
use crate::metrics::{mean_nearest_distance, mean_winner_distance};
use crate::nearest_cache::NearestCache;
use crate::normalize::MinMax;

/// Above this many samples the caches (about 40 bytes a sample) are not
/// kept: every record searches afresh.
const MAX_CACHED_SAMPLES: usize = 1 << 20;
/// Samples a record may search one by one, over every node, when the spans
/// do not prove their raw nearest; past this the raw cache answers the
/// record.
const UNPROVED_SEARCHES: usize = 32;
/// Relative margin of the proof (rounding is below 1e-15 relative).
const PROOF_MARGIN: f64 = 1e-9;

/// The spans of the validation columns, when the network learns on them in
/// min-max units under the Euclidean distance: a raw distance is at least
/// `smallest` and at most `largest` times the learning one, within rounding.
#[derive(Debug, Clone)]
struct Spans {
    smallest: f64,
    largest: f64,
    /// Per validation column, `|lo| + span`: the size of the data's raw
    /// coordinates (the validation samples are rows of that data).
    size: Vec<f64>,
}

impl Spans {
    fn new(scale: &MinMax, cols: &[usize]) -> Option<Spans> {
        // Constant columns add nothing to either distance.
        let spans: Vec<f64> = cols
            .iter()
            .map(|&c| scale.span[c])
            .filter(|&s| s > 0.0)
            .collect();
        let smallest = spans.iter().copied().fold(f64::INFINITY, f64::min);
        let largest = spans.iter().copied().fold(0.0, f64::max);
        let size: Vec<f64> = cols
            .iter()
            .map(|&c| scale.lo[c].abs() + scale.span[c])
            .collect();
        let finite =
            smallest.is_finite() && largest.is_finite() && size.iter().all(|s| s.is_finite());
        finite.then_some(Spans {
            smallest,
            largest,
            size,
        })
    }

    /// The absolute slack of the proof over `nodes` (raw, `size.len()`
    /// columns): 1e-9 of the coordinates' size, the data's or a node's
    /// past it, where rounding is below 1e-15 of it.
    fn slack(&self, nodes: &[f64]) -> f64 {
        let k = self.size.len();
        let mut size = self.size.clone();
        for node in nodes.chunks_exact(k.max(1)) {
            for (s, &v) in size.iter_mut().zip(node) {
                *s = s.max(v.abs());
            }
        }
        PROOF_MARGIN * size.iter().sum::<f64>()
    }

    /// Whether a node at learning distance `d` (squared: `d_sq`) from a
    /// sample, every other node at least `lb` away, is its raw nearest,
    /// given the record's `slack` ([`Spans::slack`]).
    #[inline]
    fn proves(&self, d_sq: f64, lb: f64, slack: f64) -> bool {
        let near = d_sq.sqrt() * self.largest * (1.0 + PROOF_MARGIN) + slack;
        let far = lb * self.smallest * (1.0 - PROOF_MARGIN) - slack;
        near < far
    }
}

/// The history's validation samples and what is carried between records.
#[derive(Debug, Clone)]
pub struct HistoryError {
    dim: usize,
    /// The validation columns.
    cols: Vec<usize>,
    /// Data rows of the validation samples.
    rows: Vec<usize>,
    /// Search every sample afresh at every record (the naive twin).
    naive: bool,
    /// Nearest on the validation columns in raw units; `None` when that is
    /// the network's own search (learning in raw units on those columns).
    raw: Option<NearestCache>,
    /// When the raw nearest may be proved from the learning search.
    spans: Option<Spans>,
    /// The raw nearest of each sample, when proved: (node id, squared
    /// distance), as [`NearestCache::answer`].
    proved: Vec<(u32, f64)>,
    /// Records whose raw nearest nodes were all proved or searched one by
    /// one (the tests check the proof is taken).
    proved_records: usize,
    /// The network's own winner: nearest on eta in learning units.
    learn: NearestCache,
    /// The samples on the validation columns, raw units (row-major).
    raw_queries: Vec<f64>,
    /// Scratch: the nodes on the validation columns, raw units.
    raw_nodes: Vec<f64>,
}

impl HistoryError {
    /// The errors of samples `rows` of the data (`data_raw` in raw units,
    /// `learn` in the learning units, both `dim` columns), measured on
    /// columns `cols`, for networks that search on `eta` under `metric`
    /// (`None`: Euclidean; see [`crate::graph::Network::eta_metric`]).
    /// `scale` maps raw units to learning units; `None` when they are the
    /// same.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        data_raw: &[f64],
        learn: &[f64],
        dim: usize,
        cols: &[usize],
        eta: &[usize],
        rows: Vec<usize>,
        scale: Option<&MinMax>,
        metric: Option<&Metric>,
    ) -> HistoryError {
        let metric = metric.filter(|m| !m.is_euclidean()).cloned();
        let gather = |data: &[f64], cols: &[usize]| -> Vec<f64> {
            rows.iter()
                .flat_map(|&r| cols.iter().map(move |&c| data[r * dim + c]))
                .collect()
        };
        let naive = rows.len() > MAX_CACHED_SAMPLES;
        // The raw nearest is proved from the learning search when the
        // network learns in min-max units on the validation columns.
        let spans = scale
            .filter(|_| !naive && cols == eta && metric.is_none())
            .and_then(|s| Spans::new(s, cols));
        let (raw_queries, learn_cache, raw_cache) = if naive {
            (Vec::new(), NearestCache::new(Vec::new(), eta.len()), None)
        } else {
            let raw_queries = gather(data_raw, cols);
            // The validation distance is Euclidean: shared only when the
            // network's search is too.
            let shared = scale.is_none() && cols == eta && metric.is_none();
            let raw_cache = (!shared).then(|| NearestCache::new(raw_queries.clone(), cols.len()));
            let learn_queries = if shared {
                raw_queries.clone()
            } else {
                gather(learn, eta)
            };
            (
                raw_queries,
                NearestCache::new(learn_queries, eta.len()).with_metric(metric),
                raw_cache,
            )
        };
        HistoryError {
            dim,
            cols: cols.to_vec(),
            rows,
            naive,
            raw: raw_cache,
            spans,
            proved: Vec::new(),
            proved_records: 0,
            learn: learn_cache,
            raw_queries,
            raw_nodes: Vec::new(),
        }
    }

    /// The same, searching every sample afresh at every record: the naive
    /// twin the tests compare against.
    pub fn naive(mut self) -> HistoryError {
        self.naive = true;
        self
    }

    /// Data rows of the validation samples.
    pub fn rows(&self) -> &[usize] {
        &self.rows
    }

    /// The record's two errors for `net` (raw units of the validation
    /// columns): to the nearest node, and to the network's own winner.
    /// `data_raw`, `learn` and `scale` as given to [`HistoryError::new`].
    pub fn record(
        &mut self,
        net: &Network,
        data_raw: &[f64],
        learn: &[f64],
        scale: Option<&MinMax>,
    ) -> (f64, f64) {
        if self.naive || net.n_nodes() == 0 {
            return self.fresh(net, data_raw, learn, scale);
        }
        let search = |q: &[f64]| net.nearest_two(q);
        self.learn
            .update(net.eta_coords(), net.serials(), Some(&search));
        let kc = self.cols.len();
        self.raw_nodes.clear();
        for i in 0..net.n_nodes() {
            let w = net.weights(i);
            self.raw_nodes.extend(
                self.cols
                    .iter()
                    .map(|&c| scale.map_or(w[c], |s| s.inverse_value(c, w[c]))),
            );
        }
        let proved = self.prove_raw(kc);
        let nearest = match &mut self.raw {
            _ if proved => {
                self.proved_records += 1;
                &self.proved
            }
            Some(raw) => {
                // Skipping updates leaves the cache right: its bounds hold
                // from the points it last saw, however far back.
                raw.update(&self.raw_nodes, net.serials(), None);
                raw.answer()
            }
            None => self.learn.answer(),
        };
        // The sums of `mean_nearest_distance` and `mean_distance_to`, term
        // for term and in the same order.
        let m = self.rows.len().max(1) as f64;
        let mut total = 0.0;
        for &(_, sq) in nearest {
            total += sq.sqrt();
        }
        let (nodes, queries) = (&self.raw_nodes, &self.raw_queries);
        let won: f64 = self
            .learn
            .answer()
            .iter()
            .enumerate()
            .map(|(s, &(n, _))| {
                // No answer only when the nodes are not finite (a diverged
                // run, refused by the next finiteness check).
                if n == u32::MAX {
                    return f64::NAN;
                }
                let n = n as usize;
                (0..kc)
                    .map(|j| (queries[s * kc + j] - nodes[n * kc + j]).powi(2))
                    .sum::<f64>()
                    .sqrt()
            })
            .sum();
        (total / m, won / m)
    }

    /// Fills `self.proved` with every sample's raw nearest node (over
    /// `self.raw_nodes`, `kc` columns) from the learning search's answer and
    /// bound, searching the few it does not prove over every node; false
    /// when there are no spans or too many are not proved.
    fn prove_raw(&mut self, kc: usize) -> bool {
        let Some(spans) = &self.spans else {
            return false;
        };
        let (nodes, queries) = (&self.raw_nodes, &self.raw_queries);
        // An infinite coordinate makes it infinite (nothing is proved); a
        // NaN one is skipped here as by both searches.
        let slack = spans.slack(nodes);
        self.proved.clear();
        let mut unproved = 0;
        for (s, &(n, d_sq)) in self.learn.answer().iter().enumerate() {
            let q = &queries[s * kc..(s + 1) * kc];
            let answer = if n != u32::MAX && spans.proves(d_sq, self.learn.bound(s), slack) {
                let i = n as usize;
                (n, sq_dist(&nodes[i * kc..(i + 1) * kc], q))
            } else {
                unproved += 1;
                if unproved > UNPROVED_SEARCHES {
                    return false;
                }
                match brute_nearest_two(nodes, kc, q) {
                    Some(nt) => (nt.first as u32, nt.first_sq),
                    None => (u32::MAX, f64::NAN),
                }
            };
            self.proved.push(answer);
        }
        true
    }

    /// The naive twin: a fresh search for every sample.
    fn fresh(
        &self,
        net: &Network,
        data_raw: &[f64],
        learn: &[f64],
        scale: Option<&MinMax>,
    ) -> (f64, f64) {
        let nodes: std::borrow::Cow<[f64]> = match scale {
            Some(s) => s.inverse(net.all_weights()).into(),
            None => net.all_weights().into(),
        };
        let (dim, cols, rows) = (self.dim, &self.cols, &self.rows);
        (
            mean_nearest_distance(&nodes, data_raw, dim, cols, rows),
            mean_winner_distance(net, learn, &nodes, data_raw, dim, cols, rows),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_xoshiro::Xoshiro256PlusPlus;

    /// Every record equals the naive twin's, bit for bit: shared search
    /// (raw units, validation columns = eta), validation columns apart from
    /// eta, and normalised learning units, on columns of unlike spans (the
    /// raw cache answers) and of spans within 1 % (the raw nearest is
    /// mostly proved from the learning search, the rest searched).
    #[test]
    fn records_equal_the_naive_twin() {
        for spans in [[1.0, 3.0, 0.5, 8.0], [1.0, 1.01, 0.5, 8.0]] {
            let proved = records_equal_the_naive_twin_on(spans);
            if spans[1] < 2.0 {
                assert!(proved > 20, "{proved} of 40 records proved");
            }
        }
    }

    /// [`records_equal_the_naive_twin`] on uniform data of column spans
    /// `spans`; the records of the normalised Euclidean case whose raw
    /// nearest nodes were proved.
    fn records_equal_the_naive_twin_on(spans: [f64; 4]) -> usize {
        let dim = 4;
        let mut proved = 0;
        let mut r = Xoshiro256PlusPlus::seed_from_u64(5);
        let raw: Vec<f64> = (0..2000 * dim)
            .map(|i| r.random_range(0.0..1.0) * spans[i % dim])
            .collect();
        let scale = MinMax::fit(&raw, dim);
        let norm = scale.forward(&raw);
        let rows: Vec<usize> = (0..400).map(|_| r.random_range(0..2000)).collect();
        // The last two search eta under a wrapped metric (column 0 of
        // period 0.6, its values spanning 1): the caches bound distances on
        // the circle.
        let cases: [(&[usize], &[usize], bool, bool); 6] = [
            (&[0, 1], &[0, 1], false, false),
            (&[2, 3], &[0, 1], false, false),
            (&[0, 1, 2, 3], &[0, 1], false, false),
            (&[0, 1], &[0, 1], true, false),
            (&[0, 1], &[0, 1], false, true),
            (&[2, 3], &[0, 1], true, true),
        ];
        for (cols, eta, normalize, periodic) in cases {
            let (learn, scale) = if normalize {
                (&norm, Some(&scale))
            } else {
                (&raw, None)
            };
            let metric = periodic.then(|| {
                use crate::geometry::{Metric, Topology};
                Metric::new(vec![Topology::periodic(0.6).unwrap(), Topology::Linear])
            });
            let mut fast = HistoryError::new(
                &raw,
                learn,
                dim,
                cols,
                eta,
                rows.clone(),
                scale,
                metric.as_ref(),
            );
            let slow = fast.clone().naive();
            let mut net = Network::new(dim, eta.to_vec());
            if let Some(m) = &metric {
                net = net.with_metric(m.clone());
            }
            for row in 0..60 {
                net.add_node(&learn[row * dim..(row + 1) * dim], Some(row));
            }
            for record in 0..40 {
                for _ in 0..50 {
                    let row = r.random_range(0..2000);
                    let x = &learn[row * dim..(row + 1) * dim];
                    let q: Vec<f64> = eta.iter().map(|&c| x[c]).collect();
                    let (i, _) = net.nearest(&q).unwrap();
                    match r.random_range(0..25) {
                        0 => {
                            net.add_node(x, Some(row));
                        }
                        1 if net.n_nodes() > 10 => net.remove_node(i),
                        _ => net.move_toward(i, x, 0.05),
                    }
                }
                let got = fast.record(&net, &raw, learn, scale);
                let want = slow.fresh(&net, &raw, learn, scale);
                assert_eq!(
                    (got.0.to_bits(), got.1.to_bits()),
                    (want.0.to_bits(), want.1.to_bits()),
                    "spans {spans:?}, cols {cols:?}, eta {eta:?}, normalize {normalize}, periodic {periodic}, record {record}"
                );
            }
            if normalize && !periodic && cols == eta {
                proved = fast.proved_records;
            }
        }
        proved
    }
}
