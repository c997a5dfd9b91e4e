//! What GNG, GWR and STRAGEN share: parameter checks, the default validation
//! group, the setup of a GNG/GWR run (columns, learning units, the history's
//! validation rows) and the edge-ageing step.

use super::validation::{Source, Validation, ValidationDraw};
use super::{Data, Progress, State};
use crate::geometry::{ColumnSpace, Metric};
use crate::graph::Network;
use crate::history_schedule::HistorySchedule;
use crate::layout::select_cols;
use crate::layout::Layout;
use crate::metrics::History;
use crate::normalize::MinMax;
use crate::progress::{check_finite_every, run_chunked};
use crate::records_aside::with_records;
use crate::sampling::{below, RandomOrder, Rng};
use crate::{Result, StragenError};
use serde_json::{Map, Value};
use std::sync::Arc;

/// Motor-Babbling candidates used to draw validation samples for GNG and GWR
/// (thesis 7.1: Q = 100).
pub const VALIDATION_Q: usize = 100;

/// Seed offset of the history's validation stream, so recording never
/// changes training.
pub(crate) const HISTORY_STREAM: u64 = 0x9E37_79B9_7F4A_7C15;

/// Feature and validation group names must be non-empty.
pub(crate) fn check_groups(features: &[String], validation_group: Option<&str>) -> Result<()> {
    if let Some(i) = features.iter().position(String::is_empty) {
        return Err(StragenError::param(
            "features",
            format!("{features:?} (entry {i} is empty)"),
            "a list of group names",
        ));
    }
    if validation_group == Some("") {
        return Err(StragenError::param(
            "validation_group",
            "\"\"",
            "a group name or None",
        ));
    }
    Ok(())
}

/// A learning rate in (0, 1].
pub(crate) fn check_rate(name: &str, v: f64) -> Result<()> {
    if v > 0.0 && v <= 1.0 {
        Ok(())
    } else {
        Err(StragenError::param(name, v, "in (0, 1]"))
    }
}

/// A finite width > 0.
pub(crate) fn check_width(name: &str, v: f64) -> Result<()> {
    if v > 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(StragenError::param(name, v, "a finite number > 0"))
    }
}

/// The node cap and the history settings.
pub(crate) fn check_common(
    max_nodes: Option<usize>,
    history_every: usize,
    history_samples: usize,
    history_spacing: &str,
) -> Result<()> {
    HistorySchedule::new(history_every, history_spacing)?;
    if let Some(m) = max_nodes {
        if m < 2 {
            return Err(StragenError::param("max_nodes", m, "at least 2"));
        }
    }
    if history_every > 0 && history_samples == 0 {
        return Err(StragenError::param("history_samples", 0, "at least 1"));
    }
    if history_samples > crate::metrics::MAX_HISTORY_SAMPLES {
        return Err(StragenError::param(
            "history_samples",
            history_samples,
            "at most 10000000 (the validation stream is kept in memory)",
        ));
    }
    Ok(())
}

/// Columns learned on: the union of `features`, every column when empty.
pub(crate) fn feature_cols(layout: &Layout, features: &[String]) -> Result<Vec<usize>> {
    if features.is_empty() {
        Ok((0..layout.dim()).collect())
    } else {
        layout.union(features)
    }
}

fn has_effector(layout: &Layout) -> bool {
    layout.groups().iter().any(|g| g.name == "effector")
}

/// Columns of the validation error: `group`, else `"effector"` when the
/// layout has it, else the feature columns.
pub(crate) fn validation_cols(
    layout: &Layout,
    group: Option<&str>,
    features: &[String],
) -> Result<Vec<usize>> {
    match group {
        Some(g) => layout.cols(g),
        None if has_effector(layout) => layout.cols("effector"),
        None => feature_cols(layout, features),
    }
}

/// The name of the default validation group (see [`validation_cols`]): the
/// given group, `"effector"` (also before training), or the features joined
/// by `+` (`"all"` when they are empty).
pub(crate) fn validation_label(
    layout: Option<&Layout>,
    group: Option<&str>,
    features: &[String],
) -> String {
    match group {
        Some(g) => g.to_string(),
        None if layout.is_none_or(has_effector) => "effector".into(),
        None if features.is_empty() => "all".into(),
        None => features.join("+"),
    }
}

/// Up to this many bytes of data, a run that normalises keeps its rows in
/// learning units as well (one division less a signal); beyond, it keeps
/// only the raw rows and normalises each row as it is drawn, with the same
/// expression ([`MinMax::forward_value`]), so with the same bits: a large
/// data set is held once, not twice.
const NORMALISED_COPY_MAX_BYTES: usize = 64 << 20;

#[cfg(test)]
thread_local! {
    /// Tests: normalise on the fly whatever the size (the twin of the copy).
    pub(crate) static NORMALISE_ON_THE_FLY: std::cell::Cell<bool> =
        const { std::cell::Cell::new(false) };
}

/// Whether a normalising run keeps a copy of `bytes` of data in learning
/// units ([`NORMALISED_COPY_MAX_BYTES`]); beyond, a run also copies no
/// column of it ([`Setup::reads_in_place`]).
fn keeps_normalised_copy(bytes: usize) -> bool {
    #[cfg(test)]
    if NORMALISE_ON_THE_FLY.get() {
        return false;
    }
    bytes <= NORMALISED_COPY_MAX_BYTES
}

/// A setup's learning rows, borrowed: what a training step reads, and what
/// Motor Babbling drawn on a second thread reads at the same time
/// (`draw_ahead.rs`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct LearnRows<'a> {
    raw: &'a [f64],
    /// The rows in learning units, when a copy is kept.
    normalised: Option<&'a [f64]>,
    dim: usize,
    /// `None` unless the learning units are normalised.
    scale: Option<&'a MinMax>,
}

impl<'a> LearnRows<'a> {
    /// Columns `cols` of row `row` in learning units, written into `out`.
    #[inline]
    pub fn cols(&self, row: usize, cols: &[usize], out: &mut [f64]) {
        let span = row * self.dim..(row + 1) * self.dim;
        match (self.normalised, self.scale) {
            (Some(n), _) => {
                let x = &n[span];
                out.iter_mut().zip(cols).for_each(|(o, &c)| *o = x[c]);
            }
            (None, None) => {
                let x = &self.raw[span];
                out.iter_mut().zip(cols).for_each(|(o, &c)| *o = x[c]);
            }
            (None, Some(scale)) => {
                let x = &self.raw[span];
                out.iter_mut()
                    .zip(cols)
                    .for_each(|(o, &c)| *o = scale.forward_value(c, x[c]));
            }
        }
    }

    /// Asks the CPU for row `row` (as the values [`LearnRows::row`] reads),
    /// which a later step will read.
    #[inline]
    pub fn prefetch(&self, row: usize) {
        let values = self.normalised.unwrap_or(self.raw);
        if let Some(x) = values.get(row * self.dim) {
            crate::prefetch::prefetch(x);
        }
    }

    /// Row `row` in learning units: in place when it is kept so, else
    /// normalised into `scratch`.
    #[inline(always)]
    pub fn row<'s>(&self, row: usize, scratch: &'s mut [f64]) -> &'s [f64]
    where
        'a: 's,
    {
        let span = row * self.dim..(row + 1) * self.dim;
        match (self.normalised, self.scale) {
            (Some(n), _) => &n[span],
            (None, None) => &self.raw[span],
            (None, Some(scale)) => {
                for (c, (slot, &x)) in scratch.iter_mut().zip(&self.raw[span]).enumerate() {
                    *slot = scale.forward_value(c, x);
                }
                scratch
            }
        }
    }
}

/// Where a GNG or GWR learns: data in learning units, columns, the scale back
/// to raw units and the history's validation rows.
#[derive(Debug, Clone)]
pub(crate) struct Setup {
    /// The training data's layout.
    pub layout: Layout,
    /// Columns of the state vector.
    pub dim: usize,
    /// Feature columns: the network's search (eta) columns.
    pub features: Vec<usize>,
    /// Raw units to learning units (the identity unless normalising).
    pub scale: MinMax,
    /// Whether the learning units are normalised.
    pub normalize: bool,
    /// The data in raw units, row-major (kept for `partial_fit`), shared
    /// with the first [`Data`] and with clones of the run until streamed
    /// states extend it.
    raw: Arc<Vec<f64>>,
    /// The data in learning units when normalising small data
    /// ([`NORMALISED_COPY_MAX_BYTES`]); `None`: rows are read from `raw`
    /// (normalised on the fly when normalising).
    normalised: Option<Arc<Vec<f64>>>,
    /// Scratch: the row last normalised on the fly.
    row: Vec<f64>,
    /// The history's validation samples and their nearest-node caches;
    /// `None` when the history is off or its samples are not drawn yet.
    history: Option<Validation>,
    /// The history's samples to draw by the first record
    /// (`models/validation.rs`).
    history_draw: Option<ValidationDraw>,
    /// How nodes move on each column, in learning units
    /// ([`learning_space`]).
    pub space: ColumnSpace,
    /// Fingerprint of the first data, then of every batch added: a batch
    /// given again is trained on, not added twice.
    pub seen: Vec<u64>,
    /// Fingerprint of the data last given ([`Resumable::data_id`]).
    pub data_id: u64,
}

impl Setup {
    /// Resolves the columns (errors on an unknown group before any work) and
    /// prepares the learning data.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        data: &Data,
        features: &[String],
        validation_group: Option<&str>,
        normalize: bool,
        history_every: usize,
        history_samples: usize,
        seed: u64,
    ) -> Result<Setup> {
        let layout = data.layout();
        let features_cols = feature_cols(layout, features)?;
        let val_cols = validation_cols(layout, validation_group, features)?;
        let mut setup = Setup::prepare(data, features_cols, normalize);
        if history_every > 0 {
            setup.history_draw = Some(ValidationDraw {
                val_cols,
                samples: history_samples,
                q: VALIDATION_Q,
                seed: seed ^ HISTORY_STREAM,
                rows: setup.n_rows(),
                metric: setup.space.metric(&setup.features),
            });
        }
        Ok(setup)
    }

    /// The learning data of `data` (normalised by its column ranges when
    /// `normalize`), searched on columns `features`; no history yet
    /// ([`Setup::attach_history`]).
    pub fn prepare(data: &Data, features: Vec<usize>, normalize: bool) -> Setup {
        let layout = data.layout().clone();
        let dim = layout.dim();
        let raw = data.shared_raw();
        let scale = if normalize {
            MinMax::fit(&raw, dim)
        } else {
            MinMax::identity(dim)
        };
        let normalised = (normalize && keeps_normalised_copy(std::mem::size_of_val(&raw[..])))
            .then(|| Arc::new(scale.forward(&raw)));
        let id = data.fingerprint();
        let mut setup = Setup {
            layout,
            dim,
            features,
            scale,
            normalize,
            raw,
            normalised,
            row: vec![0.0; dim],
            history: None,
            history_draw: None,
            space: ColumnSpace::linear(dim),
            seen: vec![id],
            data_id: id,
        };
        setup.space = learning_space(&setup.layout, &setup.scale, || setup.learn_lo());
        setup
    }

    /// Turns the history on: validation samples `rows` of the data (row
    /// numbers, the first data's), measured on columns `val_cols`, for a
    /// network searching its features under `metric` (see
    /// [`Validation::new`]).
    pub fn attach_history(
        &mut self,
        val_cols: &[usize],
        rows: Vec<usize>,
        metric: Option<&Metric>,
    ) {
        self.history = Some(Validation::new(self.source(), val_cols, rows, metric));
        self.history_draw = None;
    }

    /// What the history's samples are built from.
    fn source(&self) -> Source<'_> {
        Source {
            raw: &self.raw,
            dim: self.dim,
            scale: self.normalize.then_some(&self.scale),
            features: &self.features,
        }
    }

    /// The smallest value of each column in learning units (as
    /// [`crate::geometry::bounding_box`] gives it).
    fn learn_lo(&self) -> Vec<f64> {
        match (&self.normalised, self.normalize) {
            (Some(n), _) => crate::geometry::bounding_box(n, self.dim).0,
            (None, false) => crate::geometry::bounding_box(&self.raw, self.dim).0,
            (None, true) => {
                let mut lo = vec![f64::INFINITY; self.dim];
                for p in self.raw.chunks_exact(self.dim) {
                    for (a, l) in lo.iter_mut().enumerate() {
                        *l = l.min(self.scale.forward_value(a, p[a]));
                    }
                }
                lo
            }
        }
    }

    /// Columns `cols` of row `row` in learning units, written into `out`.
    pub fn learn_row_cols(&self, row: usize, cols: &[usize], out: &mut [f64]) {
        self.learn_rows().cols(row, cols, out);
    }

    /// The learning rows, borrowed.
    #[inline]
    pub fn learn_rows(&self) -> LearnRows<'_> {
        LearnRows {
            raw: &self.raw,
            normalised: self.normalised.as_deref().map(Vec::as_slice),
            dim: self.dim,
            scale: self.normalize.then_some(&self.scale),
        }
    }

    /// Whether the data is too large to copy columns of
    /// ([`NORMALISED_COPY_MAX_BYTES`]): STRAGEN's Motor Babbling then reads
    /// its candidates' coordinates from the rows ([`Setup::learn_row_cols`]).
    pub fn reads_in_place(&self) -> bool {
        !keeps_normalised_copy(self.raw_bytes())
    }

    /// The size of the learning data in raw units, in bytes.
    fn raw_bytes(&self) -> usize {
        std::mem::size_of_val(&self.raw[..])
    }

    /// Columns `cols` of rows `rows` in learning units, row-major.
    pub fn learn_cols(&self, rows: std::ops::Range<usize>, cols: &[usize]) -> Vec<f64> {
        let d = self.dim;
        let span = rows.start * d..rows.end * d;
        match (&self.normalised, self.normalize) {
            (Some(n), _) => select_cols(&n[span], d, cols),
            (None, false) => select_cols(&self.raw[span], d, cols),
            (None, true) => {
                let mut out = Vec::with_capacity(rows.len() * cols.len());
                for row in self.raw[span].chunks_exact(d) {
                    out.extend(cols.iter().map(|&c| self.scale.forward_value(c, row[c])));
                }
                out
            }
        }
    }

    /// An empty network of the run's columns, searched on the features
    /// and moving in the run's space; `brute` makes its index always scan
    /// (the naive twin).
    pub fn network(&self, brute: bool) -> Network {
        let net = if brute {
            Network::new_brute_force(self.dim, self.features.clone())
        } else {
            Network::new(self.dim, self.features.clone())
        };
        net.with_space(self.space.clone())
    }

    /// Adds `data`'s rows to the learning data, in the run's units (the
    /// scale of the first `fit`, so new values may leave its range); the
    /// validation stream of the history stays the first data's.
    ///
    /// # Errors
    /// [`StragenError::Layout`] when `data` has another layout.
    pub fn append(&mut self, data: &Data) -> Result<()> {
        if data.layout() != &self.layout {
            return Err(StragenError::Layout(format!(
                "partial_fit adds states of the same layout as the first fit's ({} columns, groups {:?}); got {} columns, groups {:?}",
                self.dim,
                self.layout.groups().iter().map(|g| g.name.as_str()).collect::<Vec<_>>(),
                data.dim(),
                data.layout().groups().iter().map(|g| g.name.as_str()).collect::<Vec<_>>(),
            )));
        }
        // A copy only when another run (the model's own, see `resume`)
        // still shares the rows.
        Arc::make_mut(&mut self.raw).extend_from_slice(data.raw());
        if let Some(n) = &mut self.normalised {
            Arc::make_mut(n).extend(self.scale.forward(data.raw()));
        }
        Ok(())
    }

    /// Streaming ([`Resumable::add_states`]): adds `data`'s rows with
    /// [`Setup::append`] unless a batch with its fingerprint was added
    /// before, and makes it the data last given. Returns the rows added:
    /// `None` for a batch seen before, else the first new row and the new
    /// row count, for the run to extend its sampler with.
    ///
    /// # Errors
    /// As [`Setup::append`]; the setup is then unchanged.
    pub fn add_batch(&mut self, data: &Data) -> Result<Option<std::ops::Range<usize>>> {
        let id = data.fingerprint();
        let added = if self.seen.contains(&id) {
            None
        } else {
            let first = self.n_rows();
            self.append(data)?;
            self.seen.push(id);
            Some(first..self.n_rows())
        };
        self.data_id = id;
        Ok(added)
    }

    /// Rows of the learning data.
    #[inline]
    pub fn n_rows(&self) -> usize {
        self.raw.len() / self.dim
    }

    /// Row `row` of the learning data (normalised into scratch space when
    /// no normalised copy is kept).
    #[inline]
    pub fn row(&mut self, row: usize) -> &[f64] {
        self.split().0.into_row(row)
    }

    /// The rows a training step reads and the history's recorder (`None`
    /// when the history is off), borrowed apart: a run records on a second
    /// thread while it trains (`draw_ahead.rs`, `records_aside.rs`).
    #[inline(always)]
    pub fn split(&mut self) -> (StepRows<'_>, Option<Recorder<'_>>) {
        let scale = self.normalize.then_some(&self.scale);
        let rows = StepRows {
            rows: LearnRows {
                raw: &self.raw,
                normalised: self.normalised.as_deref().map(Vec::as_slice),
                dim: self.dim,
                scale,
            },
            scratch: &mut self.row,
        };
        let source = Source {
            raw: &self.raw,
            dim: self.dim,
            scale,
            features: &self.features,
        };
        let samples = match (&mut self.history, self.history_draw.as_ref()) {
            (Some(drawn), _) => Some(Samples::Drawn(drawn)),
            (slot, Some(draw)) => Some(Samples::ToDraw(slot, draw)),
            (None, None) => None,
        };
        let recorder = samples.map(|samples| Recorder { samples, source });
        (rows, recorder)
    }

    /// Two random distinct data rows (thesis 4.1 and 5.1 step 1).
    pub fn two_rows(&self, r: &mut Rng) -> [usize; 2] {
        let n = self.n_rows();
        let first = below(r, n);
        let second = (first + 1 + below(r, n - 1)) % n;
        [first, second]
    }

    /// The history searches every validation sample afresh at every record
    /// (the naive twin of its nearest-node caches, for the tests).
    pub fn naive_history(&mut self) {
        if let (None, Some(draw)) = (&self.history, &self.history_draw) {
            self.history = Some(draw.draw(self.source()));
        }
        self.history = self.history.take().map(Validation::naive);
    }
}

/// The learning rows of a [`Setup`] and its scratch row, borrowed apart
/// from its history.
pub(crate) struct StepRows<'a> {
    rows: LearnRows<'a>,
    /// Where a row normalised on the fly is written.
    scratch: &'a mut [f64],
}

impl<'a> StepRows<'a> {
    /// [`Setup::row`].
    #[inline(always)]
    pub fn row(&mut self, row: usize) -> &[f64] {
        self.rows.row(row, self.scratch)
    }

    /// [`LearnRows::prefetch`].
    #[inline]
    pub fn prefetch(&self, row: usize) {
        self.rows.prefetch(row);
    }

    /// The rows alone, which another thread may read meanwhile.
    pub fn shared(&self) -> LearnRows<'a> {
        self.rows
    }

    /// [`StepRows::row`], for as long as the setup is borrowed.
    #[inline(always)]
    fn into_row(self, row: usize) -> &'a [f64] {
        self.rows.row(row, self.scratch)
    }
}

/// The history's validation error of a [`Setup`], borrowed apart from its
/// rows.
pub(crate) struct Recorder<'a> {
    samples: Samples<'a>,
    source: Source<'a>,
}

/// A recorder's validation samples: drawn, or to draw by its first record
/// into the setup's slot.
enum Samples<'a> {
    Drawn(&'a mut Validation),
    ToDraw(&'a mut Option<Validation>, &'a ValidationDraw),
}

impl Recorder<'_> {
    /// Validation errors of `net` in raw units of the validation columns:
    /// to the nearest node on them, and to the node the net itself picks.
    pub fn record(&mut self, net: &Network) -> (f64, f64) {
        let source = self.source;
        let history = match &mut self.samples {
            Samples::Drawn(drawn) => &mut **drawn,
            Samples::ToDraw(slot, draw) => slot.get_or_insert_with(|| draw.draw(source)),
        };
        history.record(net, source.scale)
    }
}

/// Scratch space of the edge-ageing step, reused every signal.
#[derive(Debug, Clone, Default)]
pub(crate) struct AgeScratch {
    cut: Vec<usize>,
}

impl AgeScratch {
    /// The nodes the last [`AgeScratch::age_and_prune`] removed, in the
    /// order it removed them (each by `Network::remove_node`, the last node
    /// taking the removed id).
    pub fn removed(&self) -> &[usize] {
        &self.cut
    }

    /// Thesis 4.1 steps 7-8 (and 5.1 step 7 with Marsland's deletion step):
    /// ages every edge of `s1` by one, removes those older than `max_age`,
    /// then the nodes this left without an edge. Only `s1`'s edges age, so
    /// only they can exceed `max_age`.
    pub fn age_and_prune(&mut self, net: &mut Network, s1: usize, max_age: usize) {
        self.cut.clear();
        net.age_edges_of(s1, max_age, &mut self.cut);
        if self.cut.is_empty() {
            return;
        }
        for &n in &self.cut {
            net.disconnect(s1, n);
        }
        if net.degree(s1) == 0 {
            self.cut.push(s1);
        }
        self.cut.retain(|&n| net.degree(n) == 0);
        // Highest id first, so swap-remove never moves a node still to go.
        self.cut.sort_unstable_by(|a, b| b.cmp(a));
        self.cut.dedup();
        for &n in &self.cut {
            net.remove_node(n);
        }
    }
}

/// Restores a GNG or GWR state: these models keep no extras.
pub(crate) fn restore_plain(
    slot: &mut Option<State>,
    state: State,
    extras: &Map<String, Value>,
) -> Result<()> {
    if let Some(name) = extras.keys().next() {
        return Err(StragenError::Format(format!(
            "state: {name:?} is not part of this model's state"
        )));
    }
    *slot = Some(state);
    Ok(())
}

/// The error of `partial_fit` on a model that cannot continue.
pub(crate) fn cannot_continue(why: &str) -> StragenError {
    StragenError::param("partial_fit", "called", why)
}

/// A run that can go on: what `partial_fit` continues (trainer, generator,
/// sampler, iteration count), kept in memory by the model.
pub(crate) trait Resumable: Clone {
    /// [`Data::fingerprint`] of the data the run trains on.
    fn data_id(&self) -> u64;
    /// Trains `t` more iterations on `data` (the run's own data).
    fn train(&mut self, data: &Data, t: usize, progress: Progress<'_>) -> Result<()>;
    /// The trained state the model shows.
    fn state(&self) -> State;
    /// Adds the states of `data` (not yet trained on) to what the run
    /// samples from. By default a run cannot: an error saying so.
    fn add_states(&mut self, data: &Data) -> Result<()> {
        Err(StragenError::param(
            "data",
            format!("{} rows of {} columns", data.n_rows(), data.dim()),
            "the data the model was fitted on (this model's partial_fit continues the same run)",
        ))
    }
}

/// `partial_fit` over a model's run and state: `Ok(false)` when the model
/// is untrained (the caller fits from scratch); else continues the run on a
/// copy, so that an error leaves the model as it was, and takes the result.
pub(crate) fn resume<R: Resumable>(
    run: &mut Option<R>,
    state: &mut Option<State>,
    data: &Data,
    t: usize,
    progress: Progress<'_>,
) -> Result<bool> {
    let Some(current) = run.as_ref() else {
        if state.is_some() {
            return Err(cannot_continue(
                "a model restored from a file keeps no trainer state; call fit",
            ));
        }
        return Ok(false);
    };
    let mut next = current.clone();
    if current.data_id() != data.fingerprint() {
        next.add_states(data)?;
    }
    next.train(data, t, progress)?;
    *state = Some(next.state());
    *run = Some(next);
    Ok(true)
}

/// One GNG or GWR trainer: the network it grows, one signal at a time.
pub(crate) trait SignalStep: Clone {
    /// The model's name, for errors.
    const NAME: &'static str;
    /// The parameters to look at when training diverges.
    const UNSTABLE: &'static str;
    /// Presents signal number `t` (1-based), `xi` in learning units.
    fn step(&mut self, xi: &[f64], t: usize);
    /// The network being trained.
    fn net(&self) -> &Network;
    /// The network as the model shows it (GNG brings lazy errors up to date).
    fn shown_network(&self) -> Network {
        self.net().clone()
    }
    /// The history recorded so far.
    fn history(&self) -> &History;
    /// The history, to append records to.
    fn history_mut(&mut self) -> &mut History;
}

/// A GNG or GWR training run: setup, generator, signal order (thesis 4.1
/// and 5.1: random data rows), trainer and iteration count.
#[derive(Debug, Clone)]
pub(crate) struct SignalRun<T> {
    setup: Setup,
    rng: Rng,
    order: RandomOrder,
    trainer: T,
    done: usize,
    history: HistorySchedule,
}

impl<T: SignalStep> SignalRun<T> {
    /// A run over `data` from a trainer whose first nodes `rng` placed.
    pub fn new(setup: Setup, data: &Data, rng: Rng, trainer: T, history: HistorySchedule) -> Self {
        SignalRun {
            setup,
            rng,
            order: RandomOrder::new(data.n_rows()),
            trainer,
            done: 0,
            history,
        }
    }
}

impl<T> SignalRun<T> {
    /// The trainer (a model that keeps more than the network reads it here).
    pub fn trainer(&self) -> &T {
        &self.trainer
    }
}

impl<T: SignalStep + std::fmt::Debug> Resumable for SignalRun<T> {
    fn data_id(&self) -> u64 {
        self.setup.data_id
    }

    /// Streaming: the new rows join the uniform random order (with
    /// replacement), so the model samples from every state given so far.
    fn add_states(&mut self, data: &Data) -> Result<()> {
        if self.setup.add_batch(data)?.is_some() {
            self.order = RandomOrder::new(self.setup.n_rows());
        }
        Ok(())
    }

    /// Trains on the run's own states (`_data` was added by `add_states`).
    fn train(&mut self, _data: &Data, t: usize, progress: Progress<'_>) -> Result<()> {
        let (start, end) = (self.done, add_iterations(self.done, t)?);
        let SignalRun {
            setup,
            rng,
            order,
            trainer,
            history: schedule,
            ..
        } = self;
        // Data in the caches (a 40 000-row two-link set is 2 MB) is not
        // worth the generator's extra draw a signal.
        let prefetch = setup.raw_bytes() >= crate::pages::HUGE_BYTES;
        let (mut rows, mut recorder) = setup.split();
        let recording = recorder.is_some();
        // The records are taken on a second core when there is one
        // (`records_aside.rs`): the same records, in the same order. A run
        // without a history never calls `record`, and starts no thread:
        // `with_records` is told of no iterations.
        let record = |net: &Network| recorder.as_mut().map_or((0.0, 0.0), |r| r.record(net));
        let ((), records) = with_records(if recording { t } else { 0 }, record, |records| {
            run_chunked(t, 0, t, progress, |i| {
                let row = order.next(rng);
                // The next row is a random one of perhaps millions: its load
                // starts now, behind this step.
                if prefetch {
                    rows.prefetch(order.peek(rng));
                }
                let done = start + i + 1;
                trainer.step(rows.row(row), done);
                check_finite_every(trainer.net(), done, done == end, T::NAME, T::UNSTABLE)?;
                if recording && schedule.records_at(done, end) {
                    if done == end {
                        records.take_last(done, trainer.net());
                    } else {
                        records.take(done, trainer.net());
                    }
                }
                Ok(())
            })
        })?;
        trainer.history_mut().append(records);
        self.done = end;
        Ok(())
    }

    fn state(&self) -> State {
        State {
            layout: self.setup.layout.clone(),
            scale: self.setup.scale.clone(),
            network: self.trainer.shown_network(),
            history: self.trainer.history().clone(),
        }
    }
}

/// The iteration after `t` more, or the error for a count that overflows.
pub(crate) fn add_iterations(done: usize, t: usize) -> Result<usize> {
    done.checked_add(t).ok_or_else(|| {
        StragenError::param(
            "t_max",
            t,
            &format!("at most {} more iterations", usize::MAX - done),
        )
    })
}

/// The length of a run whose rates decay (SOM, Neural Gas): the thesis's
/// `t_max` in `y(t) = y_i (y_f / y_i)^(t / t_max)` (thesis 3.2.1.1).
///
/// **Rule.** The length is fixed once, by the first `fit`: the model's
/// `t_max` parameter when given, else that fit's number of iterations.
/// `partial_fit` keeps it, so `fit(d, t1)` then `partial_fit(d, t2)`
/// equals `fit(d, t1 + t2)` bit for bit whenever both runs have the same
/// length: when the parameter is given. Without it the first run's length
/// is `t1`, and the `t2` signals after it train at the final rates: past
/// the end of its run a model holds the final values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Schedule {
    length: usize,
}

impl Schedule {
    /// The schedule of a run whose first `fit` trains `first_fit`
    /// iterations, with the model's `t_max` parameter `param`.
    pub fn new(param: Option<usize>, first_fit: usize) -> Schedule {
        Schedule {
            length: param.unwrap_or(first_fit),
        }
    }

    /// `t / t_max` for signal number `t` (1-based; the thesis counts from
    /// 0, so the first signal has the initial values), 1 from the end of
    /// the run on.
    #[inline]
    pub fn progress(&self, t: usize) -> f64 {
        if self.length == 0 {
            return 1.0;
        }
        (t.saturating_sub(1) as f64 / self.length as f64).min(1.0)
    }

    /// `initial (final / initial)^progress`: thesis 3.2.1.1's decay.
    #[inline]
    pub fn decay(initial: f64, last: f64, progress: f64) -> f64 {
        initial * (last / initial).powf(progress)
    }
}

/// The metric a learner searches its network with, over `cols` in
/// learning units: each column's topology from `layout`, a period carried
/// into learning units by `scale` (see [`MinMax::metric`]). Periodic columns
/// are searched with the shorter arc, as the learners move nodes along it
/// ([`learning_space`]); every other column is Euclidean, so a layout with
/// no period keeps the plain Euclidean search, bit for bit.
pub(crate) fn learning_metric(layout: &Layout, scale: &MinMax, cols: &[usize]) -> Metric {
    scale.metric(layout, cols)
}

/// The space a learner moves its nodes in, in learning units (`learn_lo`:
/// the smallest value of each column of the training data in those units): every column's topology as in
/// [`learning_metric`], and on a periodic column the range its node values
/// are wrapped into, `[lo, lo + period)` with `lo` the column's smallest
/// training value, so that nodes stay in the range the data are in (a
/// joint sampled over `[-pi, pi)` keeps its nodes there, one sampled over
/// `[0, 2 pi)` keeps them there).
pub(crate) fn learning_space(
    layout: &Layout,
    scale: &MinMax,
    learn_lo: impl FnOnce() -> Vec<f64>,
) -> ColumnSpace {
    let dim = layout.dim();
    let all: Vec<usize> = (0..dim).collect();
    let metric = learning_metric(layout, scale, &all);
    if metric.is_euclidean() {
        return ColumnSpace::linear(dim);
    }
    let lo = learn_lo();
    // The data are finite (checked by `Data::new`), so are their minima.
    ColumnSpace::new(metric.topologies().to_vec(), lo).unwrap_or_else(|_| ColumnSpace::linear(dim))
}

/// The `Model` methods every signal-run model (SOM, Neural Gas, CHL, TRN,
/// GCS) writes the same way: its `params` (with `seed`, `features` and
/// `validation_group`), its `state`, its clone. Invoke inside the
/// `impl Model` block.
macro_rules! signal_model_items {
    () => {
        fn params_value(&self) -> serde_json::Value {
            serde_json::to_value(&self.params).unwrap_or_default()
        }

        fn seed(&self) -> u64 {
            self.params.seed
        }

        fn trained(&self) -> Option<&State> {
            self.state.as_ref()
        }

        fn default_validation_group(&self) -> String {
            $crate::models::common::validation_label(
                self.layout(),
                self.params.validation_group.as_deref(),
                &self.params.features,
            )
        }

        fn default_validation_cols(&self, layout: &$crate::layout::Layout) -> Result<Vec<usize>> {
            $crate::models::common::validation_cols(
                layout,
                self.params.validation_group.as_deref(),
                &self.params.features,
            )
        }

        fn default_q(&self) -> usize {
            $crate::models::common::VALIDATION_Q
        }

        fn clone_box(&self) -> Box<dyn Model> {
            Box::new(self.clone())
        }
    };
}
pub(crate) use signal_model_items;
