//! Growing Cell Structures (Fritzke 1994; thesis section 3.3).
//!
//! **Structure.** The units are the vertices of a pure simplicial complex of
//! k-simplices ([`complex::Complex`]; k = 2, triangles, by default); the
//! network's edges are the edges of the cells. The run starts from one
//! k-simplex over `k + 1` distinct random data rows.
//!
//! **A signal** (thesis 3.3.1 steps 1-3; Fritzke 1997, 6.2, the variant of
//! the thesis's Figure 14, whose parameters it gives): the winner `s` is the
//! unit nearest the sample on the feature columns; its error grows by the
//! squared distance and its signal counter by one; `s` moves by `eps_b` and
//! its direct neighbours by `eps_n`, the whole weight vector. Then every
//! unit's error and signal counter decay by the fraction `beta`.
//!
//! **Insertion** every `lam` signals (thesis 3.3.1, Figure 13): `q` is the
//! unit of largest error, `f` its farthest neighbour; the new unit `r` sits
//! halfway, every cell holding the edge `q`-`f` is split in two, and `r` is
//! joined to `q`, `f` and their common neighbours in those cells. The
//! neighbours of `r` lose `alpha / |N_r|` of their error and `r` takes their
//! mean (Fritzke 1997, 6.2). The thesis's counter redistribution by Voronoi
//! volumes (3.3.1) needs the volumes of D-dimensional Voronoi regions; the
//! signal counter is redistributed as the error is, instead.
//!
//! **Removal** (Fritzke 1994; thesis 3.3.1, "removal of nodes"), at every
//! insertion step before inserting: each unit's probability density is
//! estimated as its relative signal frequency `h_c / sum h` over its
//! relative volume `F_c / sum F`, with `F_c` the volume of a D-cube whose
//! side is the mean length of the unit's edges (D the number of feature
//! columns). The unit of lowest estimate is removed when it is below `eta`
//! (0.09, thesis 3.3.1), with every cell that holds it; edges and units
//! left in no cell go too, so the structure stays a pure k-complex. A unit
//! held by every cell is kept (the structure never loses its last cell).
//! One unit at most is removed per insertion step. `eta = 0` turns removal
//! off (Fritzke 1997's variant has none).
//!
//! The reading of the thesis and papers: `docs/thesis-readings.md, reading 12`.
//!
//! **Naive twin** ([`Gcs::fit_naive`]): the winner by a full scan instead
//! of the nearest-neighbour index; the two build the same structure.

pub mod complex;

use super::common::{
    check_common, check_groups, check_rate, restore_plain, resume, signal_model_items, Resumable,
    Setup, SignalRun, SignalStep,
};
use super::{Data, Model, Progress, State};
use crate::graph::Network;
use crate::history_schedule::HistorySchedule;
use crate::metrics::History;
use crate::sampling::{distinct, rng};
use crate::{Result, StragenError};
use complex::Complex;
use serde_json::{Map, Value};

/// Largest cell dimension k.
pub const MAX_K: usize = 8;

crate::params! {
    /// Growing Cell Structures' parameters. Build with
    /// `GcsParams { k: 1, ..Default::default() }` and let [`Gcs::new`]
    /// validate them.
    ///
    /// The defaults are those of the thesis's GCS example (Figure 14, after
    /// Fritzke 1997) and its removal threshold (3.3.1, after Fritzke 1994).
    pub struct GcsParams {
        /// Dimension k of the cells: 1 a chain of segments, 2 triangles, 3
        /// tetrahedra. Default 2 (thesis 3.3).
        k: usize = 2,
        /// Learning rate of the winner eps_b. Default 0.02 (thesis Figure 14).
        eps_b: f64 = 0.02,
        /// Learning rate of the winner's neighbours eps_n. Default 0.006
        /// (thesis Figure 14).
        eps_n: f64 = 0.006,
        /// lambda: a unit is inserted every `lam` signals. Default 200 (thesis
        /// Figure 14).
        lam: usize = 200,
        /// Fraction of their error the new unit's neighbours share out,
        /// `alpha / |N_r|` each. Default 0.2 (thesis Figure 14).
        alpha: f64 = 0.2,
        /// Fraction of its error and signal counter every unit loses each
        /// signal. Default 0.005 (thesis Figure 14).
        beta: f64 = 0.005,
        /// Removal threshold on the normalised density estimate; 0 removes
        /// nothing. Default 0.09 (thesis 3.3.1, after Fritzke 1994).
        eta: f64 = 0.09,
        /// Upper bound on the number of units; `None` for no bound.
        max_nodes: Option<usize> = None,
        /// Groups the winner is sought on; their columns are joined in order.
        /// Empty (the default): the whole vector, `"all"`.
        features: Vec<String> = Vec::new(),
        /// Learn in min-max normalised units instead of raw units. Default
        /// `false` (as GNG and GWR).
        normalize: bool = false,
        /// Group the history's validation error is measured on. `None` (the
        /// default): `"effector"` when the data has that group, else the features.
        validation_group: Option<String> = None,
        /// Iterations to the first history record, the unit of the others; 0
        /// disables the history. Default 500.
        history_every: usize = 500,
        /// Motor-Babbling samples of the validation error in each history record.
        /// Default 1000.
        history_samples: usize = 1000,
        /// When the history records: `"log"` (the default) at `history_every`
        /// times 1, 2, 3, 4, 6, 8, 12, 16, ... (the powers of two and three
        /// times them), `"uniform"` at every multiple of `history_every` (the
        /// thesis's Figures 34-36); both at the end of every training call.
        history_spacing: String = "log".into(),
        /// Seed of the random generator. Default 0.
        seed: u64 = 0,
    }
}

impl GcsParams {
    /// Checks every parameter's range.
    pub fn validate(&self) -> Result<()> {
        check_groups(&self.features, self.validation_group.as_deref())?;
        if !(1..=MAX_K).contains(&self.k) {
            return Err(StragenError::param(
                "k",
                self.k,
                &format!("between 1 and {MAX_K}"),
            ));
        }
        check_rate("eps_b", self.eps_b)?;
        check_rate("eps_n", self.eps_n)?;
        if self.lam < 1 {
            return Err(StragenError::param("lam", self.lam, "at least 1"));
        }
        if !(0.0..=1.0).contains(&self.alpha) {
            return Err(StragenError::param("alpha", self.alpha, "in [0, 1]"));
        }
        if !(0.0..1.0).contains(&self.beta) {
            return Err(StragenError::param("beta", self.beta, "in [0, 1)"));
        }
        if !(self.eta >= 0.0 && self.eta.is_finite()) {
            return Err(StragenError::param(
                "eta",
                self.eta,
                "a finite number >= 0 (0: no removal)",
            ));
        }
        if let Some(m) = self.max_nodes {
            if m < self.k + 1 {
                return Err(StragenError::param(
                    "max_nodes",
                    m,
                    &format!("at least k + 1 = {}, the first cell", self.k + 1),
                ));
            }
        }
        check_common(
            self.max_nodes,
            self.history_every,
            self.history_samples,
            &self.history_spacing,
        )
    }
}

/// The Growing Cell Structure.
#[derive(Debug, Clone)]
pub struct Gcs {
    params: GcsParams,
    state: Option<State>,
    /// The cells of the trained structure.
    cells: Option<Complex>,
    /// The run `partial_fit` continues; `None` before `fit` and after
    /// `restore`.
    run: Option<Run>,
}

impl Gcs {
    /// A model with validated parameters.
    pub fn new(params: GcsParams) -> Result<Gcs> {
        params.validate()?;
        Ok(Gcs {
            params,
            state: None,
            cells: None,
            run: None,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &GcsParams {
        &self.params
    }

    /// The cells of the trained structure (`None` before training).
    pub fn cells(&self) -> Option<&Complex> {
        self.cells.as_ref()
    }

    fn fit_with(
        &mut self,
        data: &Data,
        t_max: usize,
        brute: bool,
        progress: Progress<'_>,
    ) -> Result<()> {
        let mut run = start_run(&self.params, data, brute)?;
        run.train(data, t_max, progress)?;
        self.state = Some(run.state());
        self.cells = Some(run.trainer().cells.clone());
        self.run = Some(run);
        Ok(())
    }

    /// Trains finding the winner by a full scan: the twin the tests compare
    /// the nearest-neighbour index against.
    pub fn fit_naive(&mut self, data: &Data, t_max: usize) -> Result<()> {
        self.fit_with(data, t_max, true, &mut |_, _| true)
    }
}

impl Model for Gcs {
    fn kind(&self) -> &'static str {
        "gcs"
    }

    signal_model_items!();

    fn fit(&mut self, data: &Data, t_max: usize, progress: Progress<'_>) -> Result<()> {
        self.fit_with(data, t_max, false, progress)
    }

    /// Continues the run exactly (GCS has no schedule; insertions stay on
    /// the multiples of `lam` of the whole run): `fit(d, t1)` then
    /// `partial_fit(d, t2)` equals `fit(d, t1 + t2)`. The history gains a
    /// record at the end of every call.
    fn partial_fit(&mut self, data: &Data, t: usize, progress: Progress<'_>) -> Result<()> {
        if resume(&mut self.run, &mut self.state, data, t, progress)? {
            self.cells = self.run.as_ref().map(|r| r.trainer().cells.clone());
            return Ok(());
        }
        self.fit(data, t, progress)
    }

    /// `"cells"`: the k-simplices, a list of lists of `k + 1` unit ids.
    fn extras(&self) -> Map<String, Value> {
        self.cells
            .iter()
            .map(|c| ("cells".to_string(), c.to_value()))
            .collect()
    }

    /// A saved structure must carry its cells, k-simplices that make a
    /// valid complex with the saved edges.
    fn restore(&mut self, state: State, extras: &Map<String, Value>) -> Result<()> {
        let bad = |why: String| StragenError::Format(format!("state: cells: {why}"));
        let v = extras
            .get("cells")
            .ok_or_else(|| bad("missing (a GCS saves its k-simplices)".into()))?;
        let cells = Complex::from_value(v, self.params.k).map_err(bad)?;
        if cells.is_empty() {
            return Err(bad("no cell".into()));
        }
        cells.check(&state.network).map_err(bad)?;
        let mut rest = extras.clone();
        rest.remove("cells");
        restore_plain(&mut self.state, state, &rest)?;
        self.cells = Some(cells);
        self.run = None;
        Ok(())
    }
}

/// A training run.
type Run = SignalRun<Trainer>;

/// One k-simplex over `k + 1` distinct random data rows.
fn start_run(params: &GcsParams, data: &Data, brute: bool) -> Result<Run> {
    let mut setup = Setup::new(
        data,
        &params.features,
        params.validation_group.as_deref(),
        params.normalize,
        params.history_every,
        params.history_samples,
        params.seed,
    )?;
    let n = data.n_rows();
    if n < params.k + 1 {
        return Err(StragenError::param(
            "k",
            params.k,
            &format!(
                "at most the number of data rows minus one ({}): the first cell is k + 1 distinct rows",
                n.saturating_sub(1)
            ),
        ));
    }
    let mut rng = rng(params.seed);
    let mut net = setup.network(brute);
    for row in distinct(&mut rng, n, params.k + 1) {
        net.add_node(setup.row(row), Some(row));
    }
    let cells = Complex::simplex(params.k);
    for (a, b) in cells.edges() {
        net.connect(a as usize, b as usize);
    }
    let trainer = Trainer {
        params: params.clone(),
        eta_q: vec![0.0; setup.features.len()],
        history: History::default(),
        cells,
        net,
    };
    Ok(SignalRun::new(
        setup,
        data,
        rng,
        trainer,
        HistorySchedule::new(params.history_every, &params.history_spacing)?,
    ))
}

/// The training loop's state: the network, its cells and scratch space.
#[derive(Debug, Clone)]
pub(crate) struct Trainer {
    params: GcsParams,
    net: Network,
    /// The k-simplices over the network's units.
    pub cells: Complex,
    history: History,
    eta_q: Vec<f64>,
}

impl Trainer {
    /// Thesis 3.3.1, Figure 13: a unit halfway along the longest edge of
    /// the unit of largest error, the cells split around it, the error (and
    /// signal counter) shared out (Fritzke 1997, 6.2).
    fn insert(&mut self) {
        let net = &mut self.net;
        let n = net.n_nodes();
        if self.params.max_nodes.is_some_and(|m| n >= m) {
            return;
        }
        let Some(q) = argmax((0..n).map(|i| net.error[i])) else {
            return;
        };
        // The farthest neighbour on the feature columns, the lower id of equals.
        let mut farthest: Option<(usize, f64)> = None;
        for j in net.neighbors(q) {
            let d = net.eta_dist(q, j);
            if farthest.is_none_or(|(b, bd)| d > bd || (d == bd && j < b)) {
                farthest = Some((j, d));
            }
        }
        let Some((f, _)) = farthest else {
            return;
        };
        let mut w = vec![0.0; net.dim()];
        net.midpoint_of(q, f, &mut w);
        let r = net.add_node(&w, None);
        let joined = self.cells.split(q, f, r);
        net.disconnect(q, f);
        for &u in &joined {
            net.connect(r, u);
        }
        let (share, m) = (self.params.alpha / joined.len() as f64, joined.len() as f64);
        let (mut error, mut signals) = (0.0, 0.0);
        for &u in &joined {
            net.error[u] -= share * net.error[u];
            net.firing[u] -= share * net.firing[u];
            error += net.error[u];
            signals += net.firing[u];
        }
        net.error[r] = error / m;
        net.firing[r] = signals / m;
    }

    /// Fritzke (1994): removes the unit of lowest density estimate when it
    /// is below `eta`, with its cells and whatever they leave in no cell.
    fn remove_sparse(&mut self) {
        let net = &mut self.net;
        let n = net.n_nodes();
        if self.params.eta <= 0.0 || n <= self.params.k + 1 {
            return;
        }
        let dim = net.eta().len() as i32;
        let volume: Vec<f64> = (0..n)
            .map(|c| {
                let deg = net.degree(c).max(1) as f64;
                let mean = net.neighbors(c).map(|j| net.eta_dist(c, j)).sum::<f64>() / deg;
                mean.powi(dim)
            })
            .collect();
        let total_h: f64 = net.firing.iter().sum();
        let total_v: f64 = volume.iter().sum();
        if !(total_h > 0.0 && total_v > 0.0) {
            return;
        }
        let density = (0..n).map(|c| {
            let v = volume[c] / total_v;
            if v > 0.0 {
                (net.firing[c] / total_h) / v
            } else {
                f64::INFINITY
            }
        });
        let Some(c) = argmax(density.map(|d| -d)) else {
            return;
        };
        let low = net.firing[c] / total_h < self.params.eta * volume[c] / total_v;
        if !low || self.cells.all_hold(c) {
            return;
        }
        self.cells.remove_cells_of(c);
        let kept = self.cells.edges();
        for (a, b) in net.edge_pairs() {
            if !kept.contains(&(a.min(b) as u32, a.max(b) as u32)) {
                net.disconnect(a, b);
            }
        }
        // Highest id first, so swap-remove never moves a unit still to go.
        for u in (0..n).rev() {
            if !self.cells.holds(u) {
                let last = net.n_nodes() - 1;
                net.remove_node(u);
                self.cells.relabel(last, u);
            }
        }
    }
}

/// The index of the largest value, the first of equals (`None` when empty
/// or every value is NaN).
fn argmax(values: impl Iterator<Item = f64>) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, v) in values.enumerate() {
        if best.is_none_or(|(_, b)| v > b) && !v.is_nan() {
            best = Some((i, v));
        }
    }
    best.map(|(i, _)| i)
}

impl SignalStep for Trainer {
    const NAME: &'static str = "GCS";
    const UNSTABLE: &'static str = "check eps_b, eps_n, alpha and beta";

    /// Signal number `t` (1-based), `xi` in learning units.
    fn step(&mut self, xi: &[f64], t: usize) {
        let p = &self.params;
        let net = &mut self.net;
        for (slot, &c) in self.eta_q.iter_mut().zip(net.eta()) {
            *slot = xi[c];
        }
        let Some((s, d2)) = net.nearest(&self.eta_q) else {
            return;
        };
        net.wins[s] += 1;
        net.error[s] += d2;
        net.firing[s] += 1.0;
        net.move_winner_and_neighbours_toward(s, xi, p.eps_b, p.eps_n);
        if t.is_multiple_of(p.lam) {
            self.remove_sparse();
            self.insert();
        }
        let beta = self.params.beta;
        let net = &mut self.net;
        for e in net.error.iter_mut() {
            *e -= beta * *e;
        }
        for h in net.firing.iter_mut() {
            *h -= beta * *h;
        }
    }

    fn net(&self) -> &Network {
        &self.net
    }

    fn history(&self) -> &History {
        &self.history
    }

    fn history_mut(&mut self) -> &mut History {
        &mut self.history
    }
}

#[cfg(test)]
mod tests;
