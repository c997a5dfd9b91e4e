//! Growing Neural Gas (Fritzke 1995; thesis section 4.1, docs/thesis-readings.md, reading 5).
//!
//! **Columns.** The network stores the full `D`-column state vector of every
//! node. GNG learns on the *feature* columns (the union of
//! [`GngParams::features`], every column when empty): the nearest-two search
//! (the network's eta columns) and the accumulated error use only those
//! columns, while adaptation and interpolation act on the whole weight vector,
//! as STRAGEN does, so nodes carry the other columns (joint angles, ...) along
//! for pattern completion.
//!
//! **Error decay.** Step 10 multiplies every error by `beta` after every
//! signal. That is done lazily: a cycle counter counts the decays applied so
//! far and each node's `stamp` says up to which cycle its stored error is
//! current; a node's error is brought up to date (one multiplication by a
//! power of `beta`) when it wins or takes part in an insertion, and, on maps
//! of fewer than 4096 nodes, every `lam` signals, when a scan seeks the node
//! of largest error. From 4096 nodes on it comes from a tournament tree over
//! the errors' log keys instead ([`super::error_tree`]; compared exactly
//! among near ties), so no step costs O(N) (GNG-U's removal, which reads
//! every utility, aside). Those maps' errors are no longer all brought up to
//! date together, which splits the powers of `beta` differently than before
//! the tree (December 2026): their errors differ from then by a few ulps,
//! and the networks only where two errors tie within that rounding. The
//! naive twin
//! ([`GngModel::fit_naive_decay`]) multiplies every error every step; the two
//! round differently (one product `E * beta^k` against `k` products), by a few
//! ulps a step, so their errors agree to a relative 1e-12 or so. Only the
//! choice of `q` and `f` depends on the errors; it could differ only if two
//! errors tied to within that rounding, and the tests check that the two
//! twins build the same network. (Errors of nodes that have not won for some
//! 140000 signals fall below the normal range of `f64`, where the naive
//! twin's repeated products keep subnormal values the single product rounds
//! to 0; a tie between such errors is the one place the twins could choose
//! differently.)

use super::common::{
    check_common, check_groups, restore_plain, resume, validation_cols, validation_label,
    AgeScratch, Resumable, Setup, SignalRun, SignalStep, VALIDATION_Q,
};
use super::error_tree::ErrorTree;
use super::{Data, Model, Progress, State};
use crate::graph::Network;
use crate::history_schedule::HistorySchedule;
use crate::layout::Layout;
use crate::metrics::History;
use crate::sampling::rng;
use crate::{Result, StragenError};
use serde_json::{Map, Value};

crate::params! {
    /// GNG's parameters. Build with `GngParams { lam: 100, ..Default::default() }`
    /// and let [`GngModel::new`] validate them.
    ///
    /// The defaults are the thesis's (section 7.1), which are Fritzke's (1995)
    /// except `beta`, which the thesis applies as a factor (docs/thesis-readings.md, reading 5).
    pub struct GngParams {
        /// Groups learned on (nearest-two search and error); their columns are
        /// joined in order. Empty (the default): the whole vector, `"all"`.
        features: Vec<String> = Vec::new(),
        /// Learning rate of the winner, eps_b. Default 0.1 (thesis 7.1).
        eps_b: f64 = 0.1,
        /// Learning rate of the winner's neighbours, eps_n. Default 0.007
        /// (thesis 7.1).
        eps_n: f64 = 0.007,
        /// a_max: edges older than this are removed. Default 50 (thesis 7.1).
        max_age: usize = 50,
        /// lambda: a node is inserted every `lam` signals. Default 200 (thesis 7.1).
        lam: usize = 200,
        /// alpha: factor applied to the errors of q and f when a node is inserted
        /// between them. Default 0.5 (thesis 7.1).
        alpha: f64 = 0.5,
        /// beta: factor applied to every error after every signal. Default 0.995
        /// (thesis 7.1; docs/thesis-readings.md, reading 5).
        beta: f64 = 0.995,
        /// Cap on the number of nodes; once reached no node is inserted and the
        /// history records when. `None` (the default): no cap.
        max_nodes: Option<usize> = None,
        /// GNG-U's removal factor k (Fritzke 1997; DemoGNG's `utilfac`, whose
        /// default is 20): every `lam` signals, after the insertion, the node
        /// of least utility is removed when its utility times k is below the
        /// largest error, so the map follows a distribution that moves.
        /// `None` (the default): plain GNG, nothing removed for utility.
        utility: Option<f64> = None,
        /// Learn in min-max normalised units instead of raw units. Default
        /// `false` (the thesis learns in raw units; docs/design.md, "Data model").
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

impl GngParams {
    /// Checks every parameter's range.
    pub fn validate(&self) -> Result<()> {
        check_groups(&self.features, self.validation_group.as_deref())?;
        if !(self.eps_b > 0.0 && self.eps_b <= 1.0) {
            return Err(StragenError::param("eps_b", self.eps_b, "in (0, 1]"));
        }
        // The neighbours move less than the winner (Fritzke 1995), as GWR checks.
        if !(self.eps_n >= 0.0 && self.eps_n < self.eps_b) {
            return Err(StragenError::param(
                "eps_n",
                self.eps_n,
                &format!("in [0, eps_b) = [0, {})", self.eps_b),
            ));
        }
        if self.max_age < 1 {
            return Err(StragenError::param("max_age", self.max_age, "at least 1"));
        }
        if self.lam < 1 {
            return Err(StragenError::param("lam", self.lam, "at least 1"));
        }
        if !(self.alpha > 0.0 && self.alpha <= 1.0) {
            return Err(StragenError::param("alpha", self.alpha, "in (0, 1]"));
        }
        if !(self.beta > 0.0 && self.beta <= 1.0) {
            return Err(StragenError::param("beta", self.beta, "in (0, 1]"));
        }
        if let Some(k) = self.utility {
            if !(k.is_finite() && k > 0.0) {
                return Err(StragenError::param(
                    "utility",
                    k,
                    "a finite factor > 0, or None",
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

/// Largest precomputed power of beta; longer gaps (only with `lam` above
/// this) use `powf`.
const MAX_POW_TABLE: usize = 1 << 16;

/// How the global error decay is applied.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum DecayMode {
    /// Cycle counter and per-node stamps (the fast path).
    Lazy,
    /// Every error multiplied every step (the naive twin).
    Naive,
}

/// The error decay of step 10, lazy or naive.
#[derive(Debug, Clone)]
struct Decay {
    mode: DecayMode,
    beta: f64,
    /// Decays applied so far (lazy mode): a node's true error is
    /// `error * beta^(cycle - stamp)`.
    cycle: u64,
    /// `pow[k] = beta^k`, for every gap that can occur.
    pow: Vec<f64>,
    /// `ln(beta)`, for the error tree's keys.
    ln_beta: f64,
}

impl Decay {
    fn new(mode: DecayMode, beta: f64, max_gap: usize) -> Decay {
        let mut pow = Vec::new();
        if mode == DecayMode::Lazy {
            pow.reserve(max_gap + 1);
            let mut p = 1.0;
            for _ in 0..=max_gap {
                pow.push(p);
                p *= beta;
            }
        }
        Decay {
            mode,
            beta,
            cycle: 0,
            pow,
            ln_beta: beta.ln(),
        }
    }

    /// `beta^gap`.
    #[inline]
    fn power(&self, gap: u64) -> f64 {
        match self.pow.get(gap as usize) {
            Some(&f) => f,
            None => self.beta.powi(gap.min(i32::MAX as u64) as i32),
        }
    }

    /// Node `i`'s error now: what [`Decay::touch`] would store.
    #[inline]
    fn current(&self, net: &Network, i: usize) -> f64 {
        let gap = self.cycle - net.stamp[i];
        if self.mode == DecayMode::Naive || gap == 0 {
            return net.error[i];
        }
        let f = match self.pow.get(gap as usize) {
            Some(&f) => f,
            // Through i64 (a count of signals, far below 2^63): one
            // conversion, not an unsigned one's six instructions.
            None => self.beta.powf(gap as i64 as f64),
        };
        net.error[i] * f
    }

    /// Brings node `i`'s stored error up to date.
    #[inline]
    fn touch(&self, net: &mut Network, i: usize) {
        if self.mode == DecayMode::Lazy && self.cycle != net.stamp[i] {
            net.error[i] = self.current(net, i);
            net.stamp[i] = self.cycle;
        }
    }

    /// Node `i`'s key in the [`ErrorTree`]: the errors' order at any cycle.
    #[inline]
    fn key(&self, net: &Network, i: usize) -> f64 {
        net.error[i].ln() - net.stamp[i] as i64 as f64 * self.ln_beta
    }

    /// Brings every node's error up to date.
    fn sync_all(&self, net: &mut Network) {
        for i in 0..net.n_nodes() {
            self.touch(net, i);
        }
    }

    /// Marks node `i`'s error as current (a node just given its error).
    #[inline]
    fn adopt(&self, net: &mut Network, i: usize) {
        net.stamp[i] = self.cycle;
    }

    /// Step 10: every error times beta.
    #[inline]
    fn end_step(&mut self, net: &mut Network) {
        match self.mode {
            DecayMode::Lazy => self.cycle += 1,
            DecayMode::Naive => {
                for e in net.error.iter_mut() {
                    *e *= self.beta;
                }
            }
        }
    }
}

/// The Growing Neural Gas model.
#[derive(Debug, Clone)]
pub struct GngModel {
    params: GngParams,
    state: Option<State>,
    /// The run `partial_fit` continues; `None` before `fit` and after
    /// `restore`.
    run: Option<Run>,
}

impl GngModel {
    /// A model with validated parameters.
    pub fn new(params: GngParams) -> Result<GngModel> {
        params.validate()?;
        Ok(GngModel {
            params,
            state: None,
            run: None,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &GngParams {
        &self.params
    }

    fn fit_with(
        &mut self,
        data: &Data,
        t_max: usize,
        mode: DecayMode,
        brute: bool,
        progress: Progress<'_>,
    ) -> Result<()> {
        let mut run = start_run(&self.params, data, mode, brute)?;
        run.train(data, t_max, progress)?;
        self.state = Some(run.state());
        self.run = Some(run);
        Ok(())
    }

    /// Trains with the naive error decay (every error multiplied every
    /// step) and a history searched afresh at every record: the twin the
    /// tests compare the lazy decay and the history's caches against.
    pub fn fit_naive_decay(&mut self, data: &Data, t_max: usize) -> Result<()> {
        self.fit_with(data, t_max, DecayMode::Naive, false, &mut |_, _| true)
    }

    /// Trains as [`Model::fit`] with a nearest-two index that always scans
    /// (no grid, no tree): the twin the tests compare the index against;
    /// `partial_fit` continues with the scan.
    pub fn fit_brute_force(&mut self, data: &Data, t_max: usize) -> Result<()> {
        self.fit_with(data, t_max, DecayMode::Lazy, true, &mut |_, _| true)
    }

    /// Name of the group the validation error uses by default: the
    /// parameter, else `"effector"` when the training data has it (or before
    /// training), else the features.
    pub fn validation_group(&self) -> String {
        validation_label(
            self.layout(),
            self.params.validation_group.as_deref(),
            &self.params.features,
        )
    }

    /// Columns of the default validation group in `layout`.
    pub fn validation_cols(&self, layout: &Layout) -> Result<Vec<usize>> {
        validation_cols(
            layout,
            self.params.validation_group.as_deref(),
            &self.params.features,
        )
    }
}

impl Model for GngModel {
    fn kind(&self) -> &'static str {
        "gng"
    }

    fn params_value(&self) -> Value {
        serde_json::to_value(&self.params).unwrap_or_default()
    }

    fn seed(&self) -> u64 {
        self.params.seed
    }

    fn fit(&mut self, data: &Data, t_max: usize, progress: Progress<'_>) -> Result<()> {
        self.fit_with(data, t_max, DecayMode::Lazy, false, progress)
    }

    /// Continues the run exactly: the signal order, the insertion steps
    /// (every `lam` signals counted from the first `fit`) and the lazy error
    /// decay all go on where they stopped. The history gains a record at the
    /// end of every call.
    fn partial_fit(&mut self, data: &Data, t: usize, progress: Progress<'_>) -> Result<()> {
        if resume(&mut self.run, &mut self.state, data, t, progress)? {
            return Ok(());
        }
        self.fit(data, t, progress)
    }

    fn trained(&self) -> Option<&State> {
        self.state.as_ref()
    }

    fn default_validation_group(&self) -> String {
        self.validation_group()
    }

    fn default_validation_cols(&self, layout: &Layout) -> Result<Vec<usize>> {
        self.validation_cols(layout)
    }

    fn default_q(&self) -> usize {
        VALIDATION_Q
    }

    fn named_groups(&self) -> Vec<String> {
        let p = &self.params;
        p.features
            .iter()
            .chain(&p.validation_group)
            .cloned()
            .collect()
    }

    fn restore(&mut self, state: State, extras: &Map<String, Value>) -> Result<()> {
        self.run = None;
        restore_plain(&mut self.state, state, extras)
    }

    fn clone_box(&self) -> Box<dyn Model> {
        Box::new(self.clone())
    }
}

/// A training run.
type Run = SignalRun<Trainer>;

/// Thesis 4.1 step 1: two nodes at two random distinct samples, joined by an
/// edge of age 0.
fn start_run(params: &GngParams, data: &Data, mode: DecayMode, brute: bool) -> Result<Run> {
    let mut setup = Setup::new(
        data,
        &params.features,
        params.validation_group.as_deref(),
        params.normalize,
        params.history_every,
        params.history_samples,
        params.seed,
    )?;
    if mode == DecayMode::Naive {
        // The whole naive twin: the history searched afresh as well.
        setup.naive_history();
    }
    let mut rng = rng(params.seed);
    let mut net = setup.network(brute);
    for row in setup.two_rows(&mut rng) {
        net.add_node(setup.row(row), Some(row));
    }
    net.connect(0, 1);
    let trainer = Trainer {
        params: params.clone(),
        // Sized by lam alone, so that a run's decays do not depend on how
        // its iterations are split between calls.
        decay: Decay::new(mode, params.beta, params.lam.min(MAX_POW_TABLE)),
        eta_q: vec![0.0; setup.features.len()],
        w_r: vec![0.0; setup.dim],
        ages: AgeScratch::default(),
        history: History::default(),
        utility: Utility::default(),
        largest: None,
        candidates: Vec::new(),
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

impl SignalStep for Trainer {
    const NAME: &'static str = "GNG";
    const UNSTABLE: &'static str = "check eps_b, eps_n, alpha and beta";
    fn step(&mut self, xi: &[f64], t: usize) {
        Trainer::step(self, xi, t);
    }

    fn net(&self) -> &Network {
        &self.net
    }

    /// Every error brought up to date; the run's own network keeps its lazy
    /// stamps, so that continuing rounds as one run does.
    fn shown_network(&self) -> Network {
        let mut net = self.net.clone();
        self.decay.sync_all(&mut net);
        net
    }

    fn history(&self) -> &History {
        &self.history
    }

    fn history_mut(&mut self) -> &mut History {
        &mut self.history
    }
}

/// Nodes from which the largest error is found with the error tree.
const TREE_NODES: usize = 4096;

#[cfg(test)]
thread_local! {
    /// Tests: the tree from this many nodes instead.
    static TREE_FROM: std::cell::Cell<usize> = const { std::cell::Cell::new(TREE_NODES) };
}

/// [`TREE_NODES`], or the tests' choice.
fn tree_from() -> usize {
    #[cfg(test)]
    return TREE_FROM.get();
    #[cfg(not(test))]
    TREE_NODES
}

/// The training loop's state and scratch space.
#[derive(Debug, Clone)]
struct Trainer {
    params: GngParams,
    decay: Decay,
    net: Network,
    history: History,
    eta_q: Vec<f64>,
    w_r: Vec<f64>,
    ages: AgeScratch,
    utility: Utility,
    /// The errors' order, for the node of largest error without a scan
    /// (the lazy decay; `None` for the naive twin, which scans).
    largest: Option<ErrorTree>,
    /// Scratch: the tree's candidates for the largest error.
    candidates: Vec<usize>,
}

/// GNG-U's utilities (Fritzke 1997), by node serial (a node keeps its
/// serial when a removal renames it), decayed by beta every signal as the
/// errors are, lazily: `value * beta^(steps - stamp)` is current.
#[derive(Debug, Clone, Default)]
struct Utility {
    value: Vec<f64>,
    stamp: Vec<u64>,
    /// Signals presented so far.
    steps: u64,
}

impl Utility {
    /// Node serial `s`'s current utility (0 for a node never given one).
    fn current(&mut self, s: u64, decay: &Decay) -> f64 {
        let s = s as usize;
        if s >= self.value.len() {
            self.value.resize(s + 1, 0.0);
            self.stamp.resize(s + 1, self.steps);
        }
        let gap = self.steps - self.stamp[s];
        if gap > 0 {
            self.value[s] *= decay.power(gap);
            self.stamp[s] = self.steps;
        }
        self.value[s]
    }

    fn set(&mut self, s: u64, v: f64, decay: &Decay) {
        self.current(s, decay);
        self.value[s as usize] = v;
    }
}

impl Trainer {
    /// Signal number `t` (1-based), `xi` in learning units: thesis 4.1 steps
    /// 3-10.
    fn step(&mut self, xi: &[f64], t: usize) {
        let p = &self.params;
        let net = &mut self.net;
        for (slot, &c) in self.eta_q.iter_mut().zip(net.eta()) {
            *slot = xi[c];
        }
        let Some(nt) = net.nearest_two(&self.eta_q) else {
            return;
        };
        let (s1, s2) = (nt.first, nt.second);
        // Steps 5 and the winner's move before step 4 (they touch other
        // data): the winner's error, key, utility and weights are worked
        // out while its list of neighbours, a random cache line of a large
        // map, is fetched.
        net.prefetch_adjacency(s1);
        net.wins[s1] += 1;
        // Step 5: squared distance on the features.
        self.decay.touch(net, s1);
        net.error[s1] += nt.first_sq;
        if let Some(tree) = &mut self.largest {
            tree.set(s1, self.decay.key(net, s1));
        }
        if p.utility.is_some() {
            // GNG-U: what the error would grow by without s1.
            let s = net.serials()[s1];
            let u = self.utility.current(s, &self.decay) + (nt.second_sq - nt.first_sq);
            self.utility.set(s, u, &self.decay);
        }
        // Step 6 moves the winner's whole weight vector, then its
        // neighbours' (s2 among them after step 4). A map in cache moves
        // them in one loop after step 4 (the same moves: step 4 reads no
        // weights); a larger one moves the winner first, while its list of
        // neighbours is fetched.
        let large = net.prefetches();
        if large {
            net.move_toward(s1, xi, p.eps_b);
            net.prefetch_neighbours(s1);
        }
        // Step 4: connect, or refresh the edge's age.
        if let Some((e, _)) = net.connect(s1, s2) {
            *net.age_mut(e) = 0;
        }
        if large {
            net.move_neighbours_toward(s1, xi, p.eps_n);
        } else {
            net.move_winner_and_neighbours_toward(s1, xi, p.eps_b, p.eps_n);
        }
        // Steps 7-8.
        self.ages.age_and_prune(net, s1, p.max_age);
        if let Some(tree) = &mut self.largest {
            for &n in self.ages.removed() {
                tree.swap_remove(n);
            }
        }
        // Step 9.
        if t.is_multiple_of(p.lam) {
            self.insert(t);
            if let Some(k) = self.params.utility {
                self.remove_useless(k);
            }
        }
        // Step 10.
        self.decay.end_step(&mut self.net);
        self.utility.steps += 1;
    }

    /// GNG-U: removes the node of least utility (the lower id on ties) when
    /// its utility times `k` is below the largest error, and the nodes this
    /// leaves without an edge; never below two nodes.
    fn remove_useless(&mut self, k: f64) {
        let net = &mut self.net;
        if net.n_nodes() <= 2 {
            return;
        }
        self.decay.sync_all(net);
        let mut least = (f64::INFINITY, 0);
        let mut e_max = 0.0f64;
        for i in 0..net.n_nodes() {
            let u = self.utility.current(net.serials()[i], &self.decay);
            if u < least.0 {
                least = (u, i);
            }
            e_max = e_max.max(net.error[i]);
        }
        let (u_min, i) = least;
        if u_min * k >= e_max {
            return;
        }
        let mut gone: Vec<usize> = net.adjacency(i).iter().map(|&(n, _)| n as usize).collect();
        net.remove_node(i);
        // The last node took id i: a neighbour that was last is now i.
        let last = net.n_nodes();
        for n in gone.iter_mut() {
            if *n == last {
                *n = i;
            }
        }
        gone.retain(|&n| net.degree(n) == 0);
        gone.sort_unstable_by(|a, b| b.cmp(a));
        gone.dedup();
        for n in gone {
            if net.n_nodes() > 2 {
                net.remove_node(n);
            }
        }
        // Every error was brought up to date, and nodes renamed.
        self.rebuild_error_tree();
    }

    /// Keeps the error tree while the map has at least [`tree_from`] nodes
    /// (lazy decay only), half that before it is dropped again. Smaller
    /// maps scan: keeping the tree costs a logarithm and a tree update a
    /// signal, which on the thesis's 202-node map was a sixth of the fit,
    /// where a scan every `lam` signals costs less than a tenth of that.
    fn choose_error_search(&mut self) {
        let n = self.net.n_nodes();
        let from = tree_from();
        if self.decay.mode != DecayMode::Lazy {
            return;
        }
        if self.largest.is_none() && n >= from {
            self.largest = Some(ErrorTree::default());
            self.rebuild_error_tree();
        } else if self.largest.is_some() && n < from / 2 {
            self.largest = None;
        }
    }

    /// The error tree built afresh from every node.
    fn rebuild_error_tree(&mut self) {
        if self.largest.is_some() {
            let (net, decay) = (&self.net, &self.decay);
            self.largest = Some(ErrorTree::from_keys(
                (0..net.n_nodes()).map(|i| decay.key(net, i)),
            ));
        }
    }

    /// The node of largest error now, the lower id on ties (as a scan of
    /// every node brought up to date finds it).
    fn largest_error(&mut self) -> usize {
        let net = &mut self.net;
        let Some(tree) = &self.largest else {
            self.decay.sync_all(net);
            let mut q = 0;
            for i in 1..net.n_nodes() {
                if net.error[i] > net.error[q] {
                    q = i;
                }
            }
            return q;
        };
        tree.candidates(&mut self.candidates);
        let mut q = self.candidates[0];
        let mut eq = self.decay.current(net, q);
        for &i in &self.candidates[1..] {
            let e = self.decay.current(net, i);
            if e > eq {
                (q, eq) = (i, e);
            }
        }
        q
    }

    /// Step 9: a node r between q (largest error) and f (q's neighbour with
    /// the largest error); ties go to the lower id.
    fn insert(&mut self, t: usize) {
        let net = &mut self.net;
        if self.params.max_nodes.is_some_and(|m| net.n_nodes() >= m) {
            if self.history.capped_at.is_none() {
                self.history.capped_at = Some(t as u64);
            }
            // No node of largest error is sought, so the errors are left
            // lazy (each brought up to date when its node wins): no O(N)
            // work a lambda signals once the map is capped.
            return;
        }
        self.choose_error_search();
        let q = self.largest_error();
        let net = &mut self.net;
        let decay = &self.decay;
        let mut f: Option<(usize, f64)> = None;
        for &(n, _) in net.adjacency(q) {
            let n = n as usize;
            let e = decay.current(net, n);
            let better = match f {
                None => true,
                Some((b, eb)) => e > eb || (e == eb && n < b),
            };
            if better {
                f = Some((n, e));
            }
        }
        let Some((f, _)) = f else {
            return;
        };
        net.midpoint_of(q, f, &mut self.w_r);
        let r = net.add_node(&self.w_r, None);
        net.disconnect(q, f);
        net.connect(q, r);
        net.connect(r, f);
        let alpha = self.params.alpha;
        decay.touch(net, q);
        decay.touch(net, f);
        net.error[q] *= alpha;
        net.error[f] *= alpha;
        net.error[r] = (net.error[q] + net.error[f]) / 2.0;
        decay.adopt(net, r);
        if let Some(tree) = &mut self.largest {
            tree.set(q, decay.key(net, q));
            tree.set(f, decay.key(net, f));
            tree.push(decay.key(net, r));
        }
        if self.params.utility.is_some() {
            let serials = net.serials();
            let (sq, sf, sr) = (serials[q], serials[f], serials[r]);
            let u = (self.utility.current(sq, &self.decay) + self.utility.current(sf, &self.decay))
                / 2.0;
            self.utility.set(sr, u, &self.decay);
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::layout::Group;
    use crate::metrics::ValidationOptions;
    use crate::sampling::unit;

    /// Rows of `cols` columns with groups `(name, columns)`.
    pub(crate) fn data_of(raw: Vec<f64>, dim: usize, groups: &[(&str, &[usize])]) -> Data {
        let groups = groups
            .iter()
            .map(|(name, cols)| Group {
                name: name.to_string(),
                cols: cols.to_vec(),
            })
            .collect();
        Data::new(raw, Layout::new(dim, groups).unwrap()).unwrap()
    }

    /// Uniform points in the unit square plus a third column, (x, y, x + y).
    pub(crate) fn square(n: usize, seed: u64) -> Data {
        let mut r = rng(seed);
        let mut raw = Vec::new();
        for _ in 0..n {
            let (x, y) = (unit(&mut r), unit(&mut r));
            raw.extend([x, y, x + y]);
        }
        data_of(raw, 3, &[("effector", &[0, 1]), ("angles", &[2])])
    }

    /// Points on the annulus 1 <= r <= 2, columns (x, y, angle).
    pub(crate) fn annulus(n: usize, seed: u64) -> Data {
        let mut r = rng(seed);
        let mut raw = Vec::new();
        for _ in 0..n {
            let a = unit(&mut r) * std::f64::consts::TAU;
            let rad = 1.0 + unit(&mut r);
            raw.extend([rad * a.cos(), rad * a.sin(), a]);
        }
        data_of(raw, 3, &[("effector", &[0, 1]), ("angles", &[2])])
    }

    fn fit(params: GngParams, data: &Data, t_max: usize) -> GngModel {
        let mut m = GngModel::new(params).unwrap();
        m.fit(data, t_max, &mut |_, _| true).unwrap();
        m
    }

    fn effector() -> Vec<String> {
        vec!["effector".into()]
    }

    #[test]
    fn grows_by_one_node_every_lambda_signals() {
        let data = square(1000, 1);
        let m = fit(
            GngParams {
                features: effector(),
                max_age: 1_000_000,
                lam: 100,
                ..Default::default()
            },
            &data,
            10_000,
        );
        let net = m.network().unwrap();
        net.check_invariants().unwrap();
        assert_eq!(net.n_nodes(), 2 + 10_000 / 100);
        assert!((0..net.n_nodes()).all(|i| net.degree(i) > 0));
        let h = m.history();
        // Log-spaced records from 500 (history_schedule.rs).
        assert_eq!(
            h.iteration,
            [500, 1000, 1500, 2000, 3000, 4000, 6000, 8000, 10_000]
        );
        assert_eq!(h.nodes.last(), Some(&102));
        assert!(h.validation_error.windows(2).any(|w| w[1] < w[0]));
    }

    /// Thesis parameters (7.1) on a 2-D annulus: 2 + 40000 / 200 = 202 nodes,
    /// as in Table 7, when no node dies.
    #[test]
    fn thesis_parameters_give_202_nodes() {
        let data = annulus(2700, 2);
        for features in [effector(), Vec::new()] {
            let m = fit(
                GngParams {
                    features,
                    ..Default::default()
                },
                &data,
                40_000,
            );
            let net = m.network().unwrap();
            net.check_invariants().unwrap();
            assert_eq!(net.n_nodes(), 202);
            // A planar map: the edge count of a triangulation-like graph.
            assert!(
                net.n_edges() > 300 && net.n_edges() < 600,
                "{}",
                net.n_edges()
            );
        }
    }

    #[test]
    fn lazy_decay_matches_the_naive_twin() {
        let data = annulus(1500, 3);
        // The fourth case is capped at 2900 of 20000 signals: its errors then
        // stay lazy over gaps far longer than lam. The last ages edges out
        // after 2 signals, so nodes left without an edge are removed (and the
        // error tree follows the renames).
        for (features, beta, max_nodes, max_age) in [
            (effector(), 0.995, None, 20),
            (Vec::new(), 0.9, None, 20),
            (effector(), 1.0, None, 20),
            (effector(), 0.995, Some(60), 20),
            (effector(), 0.995, None, 2),
        ] {
            let params = GngParams {
                features,
                beta,
                lam: 50,
                max_age,
                max_nodes,
                ..Default::default()
            };
            // The error tree from the first insertion on (the default
            // keeps it for maps of 4096 nodes and more).
            TREE_FROM.set(0);
            let lazy = fit(params.clone(), &data, 20_000);
            TREE_FROM.set(TREE_NODES);
            let scanned = fit(params.clone(), &data, 20_000);
            let (a, b) = (lazy.network().unwrap(), scanned.network().unwrap());
            assert_eq!((a.all_weights(), a.edges()), (b.all_weights(), b.edges()));
            if max_age == 2 {
                let n = lazy.network().unwrap().n_nodes();
                assert!(n < 2 + 20_000 / 50, "no node was removed ({n} nodes)");
            }
            let mut naive = GngModel::new(params).unwrap();
            naive.fit_naive_decay(&data, 20_000).unwrap();
            let (a, b) = (lazy.network().unwrap(), naive.network().unwrap());
            assert_eq!(a.all_weights(), b.all_weights());
            assert_eq!(a.edges(), b.edges());
            assert_eq!(lazy.history(), naive.history());
            for i in 0..a.n_nodes() {
                let (x, y) = (a.stored_error(i), b.stored_error(i));
                // Relative, except below the normal range, where the naive
                // twin's repeated products lose precision in subnormals.
                assert!(
                    (x - y).abs() <= 1e-11 * x.abs().max(y.abs()) + 1e-300,
                    "node {i}: {x} vs {y}"
                );
            }
        }
    }

    fn trainer(params: &GngParams, net: Network) -> Trainer {
        Trainer {
            params: params.clone(),
            decay: Decay::new(DecayMode::Lazy, params.beta, params.lam),
            eta_q: vec![0.0; net.eta().len()],
            w_r: vec![0.0; net.dim()],
            ages: AgeScratch::default(),
            history: History::default(),
            utility: Utility::default(),
            largest: None,
            candidates: Vec::new(),
            net,
        }
    }

    /// The square shifted by `dx` along x.
    fn shifted(n: usize, seed: u64, dx: f64) -> Data {
        let base = square(n, seed);
        let raw = base
            .raw()
            .chunks(3)
            .flat_map(|r| [r[0] + dx, r[1], r[2]])
            .collect();
        data_of(raw, 3, &[("effector", &[0, 1]), ("angles", &[2])])
    }

    /// Nodes of `m` left in the first square (x below 2).
    fn left_behind(m: &GngModel) -> usize {
        m.nodes_raw().chunks(3).filter(|w| w[0] < 2.0).count()
    }

    #[test]
    fn streamed_states_join_the_sample_and_gng_u_follows_them() {
        // A small square first, then many states in a square 3 to the right:
        // the pool keeps the first (1 % of it), so plain GNG keeps its nodes
        // there while GNG-U removes them as they stop being useful.
        let (first, then) = (square(200, 1), shifted(20_000, 2, 3.0));
        let run = |utility: Option<f64>| {
            let params = GngParams {
                features: effector(),
                utility,
                history_every: 0,
                ..Default::default()
            };
            let mut m = fit(params, &first, 10_000);
            let before = left_behind(&m);
            m.partial_fit(&then, 40_000, &mut |_, _| true).unwrap();
            (before, m)
        };
        let (before, plain) = run(None);
        let (before_u, gng_u) = run(Some(20.0));
        assert_eq!(
            before, before_u,
            "GNG-U removes nothing while the data stay"
        );
        assert!(before >= 30, "{before} nodes in the first square");
        let (kept, kept_u) = (left_behind(&plain), left_behind(&gng_u));
        assert!(
            kept >= before / 2,
            "plain GNG keeps its nodes there: {kept} of {before}"
        );
        assert!(
            kept_u * 5 <= kept,
            "GNG-U follows the data: {kept_u} left, plain GNG {kept}"
        );
        // Both cover the new square; GNG-U's nodes are almost all there.
        let right = |m: &GngModel| m.nodes_raw().chunks(3).filter(|w| w[0] > 2.9).count();
        assert!(
            right(&plain) >= 100,
            "plain GNG: {} nodes on the new square",
            right(&plain)
        );
        assert!(
            right(&gng_u) >= 5 * kept_u.max(8),
            "GNG-U: {} on the new square, {kept_u} behind",
            right(&gng_u)
        );
        // Streaming is deterministic, and a batch given again is not added twice.
        let (_, again) = run(Some(20.0));
        assert_eq!(again.nodes_raw(), gng_u.nodes_raw());
        let mut twice = again.clone();
        twice.partial_fit(&then, 1_000, &mut |_, _| true).unwrap();
        let mut once = again.clone();
        once.partial_fit(&first, 0, &mut |_, _| true).unwrap();
        once.partial_fit(&then, 1_000, &mut |_, _| true).unwrap();
        assert_eq!(twice.nodes_raw(), once.nodes_raw());
    }

    #[test]
    fn streamed_states_must_share_the_layout() {
        let mut m = fit(GngParams::default(), &square(200, 1), 1_000);
        let other = data_of(vec![0.0; 8], 2, &[("effector", &[0, 1])]);
        let before = m.nodes_raw();
        let err = m.partial_fit(&other, 100, &mut |_, _| true).unwrap_err();
        assert!(err.to_string().contains("same layout"), "{err}");
        assert_eq!(
            m.nodes_raw(),
            before,
            "a refused batch leaves the model as it was"
        );
    }

    #[test]
    fn edge_ages_refresh_and_expire() {
        let params = GngParams {
            max_age: 10,
            lam: 1_000,
            eps_b: 0.01,
            eps_n: 0.0,
            ..Default::default()
        };
        let mut net = Network::new(2, vec![0, 1]);
        for p in [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [5.0, 5.0], [6.0, 5.0]] {
            net.add_node(&p, None);
        }
        for (a, b, age) in [(0, 1, 30), (0, 2, 9), (3, 4, 40)] {
            let (e, _) = net.connect(a, b).unwrap();
            *net.age_mut(e) = age;
        }
        let mut tr = trainer(&params, net);
        // s1 = 0, s2 = 1: edge 0-1 refreshed to 0 then aged to 1; 0-2 aged to 10.
        tr.step(&[0.4, 0.0], 1);
        let net = &tr.net;
        assert_eq!(net.edge(net.find_edge(0, 1).unwrap()).age, 1);
        assert_eq!(net.edge(net.find_edge(0, 2).unwrap()).age, 10);
        // Edges not touching the winner do not age.
        assert_eq!(net.edge(net.find_edge(3, 4).unwrap()).age, 40);
        // Next win of node 0: 0-2 reaches 11 > 10 and goes; node 2 is left
        // without edges and goes too (node 4 takes its id).
        tr.step(&[0.4, 0.0], 2);
        let net = &tr.net;
        net.check_invariants().unwrap();
        assert_eq!(net.n_nodes(), 4);
        assert_eq!(net.n_edges(), 2);
        assert_eq!(net.weights(2), &[6.0, 5.0]);
        assert!(net.find_edge(2, 3).is_some());
        assert_eq!(net.edge(net.find_edge(0, 1).unwrap()).age, 1);
    }

    #[test]
    fn insertion_splits_the_largest_error_edge() {
        let params = GngParams {
            lam: 1,
            eps_b: 0.5,
            eps_n: 0.0,
            beta: 1.0,
            ..Default::default()
        };
        let mut net = Network::new(3, vec![0, 1]);
        for p in [[0.0, 0.0, 10.0], [2.0, 0.0, 20.0], [0.0, 2.0, 30.0]] {
            net.add_node(&p, None);
        }
        net.connect(0, 1);
        net.connect(0, 2);
        net.error[1] = 5.0;
        net.error[2] = 1.0;
        let mut tr = trainer(&params, net);
        // Node 0 wins with error 9 (distance 3); f = node 1 (error 5).
        tr.step(&[-3.0, 0.0, 10.0], 1);
        let net = &tr.net;
        net.check_invariants().unwrap();
        assert_eq!(net.n_nodes(), 4);
        // w_0 moved halfway to the sample before the insertion.
        assert_eq!(net.weights(0), &[-1.5, 0.0, 10.0]);
        assert_eq!(net.weights(3), &[0.25, 0.0, 15.0]);
        assert!(net.find_edge(0, 1).is_none());
        assert!(net.find_edge(0, 3).is_some() && net.find_edge(3, 1).is_some());
        assert_eq!(net.stored_error(0), 4.5);
        assert_eq!(net.stored_error(1), 2.5);
        assert_eq!(net.stored_error(3), 3.5);
    }

    #[test]
    fn node_cap_stops_insertion_and_is_recorded() {
        let data = square(500, 4);
        let m = fit(
            GngParams {
                max_nodes: Some(10),
                ..Default::default()
            },
            &data,
            4_000,
        );
        assert_eq!(m.network().unwrap().n_nodes(), 10);
        // The 8th insertion (t = 1600) reaches 10 nodes; the next is refused.
        assert_eq!(m.history().capped_at, Some(1800));
    }

    /// Every search a CPU may pick learns the same network, bit for bit:
    /// the block scan on AVX2 (with its own switch-over to the grid), the
    /// baseline scan (this thread forced onto it, so the grid takes over
    /// sooner) and the naive twin's scalar scan, on 1 to 4 features of
    /// small integers (many exact ties), on maps grown past both
    /// switch-overs.
    #[test]
    fn every_scan_width_learns_the_same_network() {
        use crate::index::scan::force_baseline;
        use crate::index::scan_max_points;
        for dim in 1..=4 {
            let mut r = rng(40 + dim as u64);
            let raw: Vec<f64> = (0..3000 * dim)
                .map(|_| (unit(&mut r) * 12.0).floor())
                .collect();
            let cols: Vec<usize> = (0..dim).collect();
            let data = data_of(raw, dim, &[("x", &cols)]);
            let params = GngParams {
                lam: 10,
                history_every: 2000,
                history_samples: 200,
                ..Default::default()
            };
            let wide_from = scan_max_points(dim);
            force_baseline(true);
            let base_from = scan_max_points(dim);
            let t_max = 10 * (wide_from.max(base_from) + 50);
            let baseline = fit(params.clone(), &data, t_max);
            force_baseline(false);
            let wide = fit(params.clone(), &data, t_max);
            let mut naive = GngModel::new(params).unwrap();
            naive.fit_brute_force(&data, t_max).unwrap();
            let bits = |m: &GngModel| -> (Vec<u64>, Vec<u64>) {
                let net = m.network().unwrap();
                let w = net.all_weights().iter().map(|v| v.to_bits()).collect();
                let e = (0..net.n_nodes())
                    .map(|i| net.stored_error(i).to_bits())
                    .collect();
                (w, e)
            };
            assert!(wide.network().unwrap().n_nodes() > wide_from.max(base_from));
            for other in [&baseline, &naive] {
                assert_eq!(bits(&wide), bits(other), "{dim} columns");
                assert_eq!(
                    wide.network().unwrap().edges(),
                    other.network().unwrap().edges()
                );
                assert_eq!(wide.history(), other.history());
            }
        }
    }

    /// The history recorded on a second thread is the history recorded one
    /// by one (docs/design.md, "History records aside"), for GNG and GWR,
    /// normalised or not, through a `partial_fit`; the maps are the same.
    #[test]
    fn records_aside_are_the_records_one_by_one() {
        let data = annulus(800, 5);
        for (kind, normalize) in [("gng", false), ("gng", true), ("gwr", false)] {
            let runs = [true, false].map(|aside| {
                crate::second_core::force(Some(aside));
                let params = serde_json::json!({
                    "features": ["effector"],
                    "normalize": normalize,
                    "history_every": 300,
                    "history_spacing": "uniform",
                });
                let mut m = crate::models::registry::build_json(kind, &params).unwrap();
                m.fit(&data, 5_000, &mut |_, _| true).unwrap();
                m.partial_fit(&data, 3_000, &mut |_, _| true).unwrap();
                let state = m.trained().unwrap();
                let bits: Vec<u64> = state
                    .network
                    .all_weights()
                    .iter()
                    .map(|v| v.to_bits())
                    .collect();
                (bits, state.network.edges().to_vec(), state.history.clone())
            });
            crate::second_core::force(None);
            assert_eq!(runs[0].2.iteration.len(), 28, "{kind}");
            assert!(runs[0] == runs[1], "{kind}, normalize {normalize}");
        }
    }

    #[test]
    fn same_seed_same_network() {
        let data = annulus(800, 5);
        let params = GngParams {
            features: effector(),
            seed: 11,
            ..Default::default()
        };
        let a = fit(params.clone(), &data, 6_000);
        let b = fit(params.clone(), &data, 6_000);
        let bits =
            |m: &GngModel| -> Vec<u64> { m.nodes_raw().iter().map(|v| v.to_bits()).collect() };
        assert_eq!(bits(&a), bits(&b));
        assert_eq!(a.network().unwrap().edges(), b.network().unwrap().edges());
        assert_eq!(a.history(), b.history());
        let c = fit(GngParams { seed: 12, ..params }, &data, 6_000);
        assert_ne!(bits(&a), bits(&c));
    }

    #[test]
    fn normalised_learning_reports_raw_units() {
        let mut raw = Vec::new();
        let mut r = rng(6);
        for _ in 0..500 {
            raw.extend([unit(&mut r) * 100.0, unit(&mut r), 7.0]);
        }
        let data = data_of(raw, 3, &[("xy", &[0, 1])]);
        let m = fit(
            GngParams {
                features: vec!["xy".into()],
                normalize: true,
                ..Default::default()
            },
            &data,
            2_000,
        );
        let nodes = m.nodes_raw();
        assert!(nodes.chunks(3).all(|w| (0.0..=100.0).contains(&w[0])
            && (0.0..=1.0).contains(&w[1])
            && (w[2] - 7.0).abs() < 1e-12));
        let internal = m.network().unwrap().all_weights();
        assert!(internal.iter().all(|v| (-1e-12..=1.0 + 1e-12).contains(v)));
        // No "effector" group: validation on the features.
        assert_eq!(m.validation_group(), "xy");
    }

    #[test]
    fn failures_leave_the_model_untouched() {
        let data = square(200, 7);
        let mut m = fit(GngParams::default(), &data, 1_000);
        let before = m.nodes_raw();
        let err = m
            .fit(&data, 5_000, &mut |done, _| done < 2_000)
            .unwrap_err();
        assert_eq!(err, StragenError::Interrupted);
        assert_eq!(m.nodes_raw(), before);
        for (features, group) in [(vec!["wrist".to_string()], None), (vec![], Some("wrist"))] {
            let mut m = GngModel::new(GngParams {
                features,
                validation_group: group.map(String::from),
                ..Default::default()
            })
            .unwrap();
            let err = m.fit(&data, 10, &mut |_, _| true).unwrap_err();
            assert!(matches!(err, StragenError::UnknownGroup { .. }), "{err}");
            assert!(m.network().is_none());
        }
    }

    #[test]
    fn gng_and_gwr_as_models() {
        use crate::models::gwr::{GwrModel, GwrParams};
        let data = annulus(600, 9);
        let models: [Box<dyn Model>; 2] = [
            Box::new(GngModel::new(GngParams::default()).unwrap()),
            Box::new(
                GwrModel::new(GwrParams {
                    features: vec!["angles".into()],
                    ..Default::default()
                })
                .unwrap(),
            ),
        ];
        for (mut m, kind) in models.into_iter().zip(["gng", "gwr"]) {
            assert_eq!(m.kind(), kind);
            assert_eq!(m.default_q(), VALIDATION_Q);
            assert_eq!(m.seed(), 0);
            assert!(m.network().is_none());
            assert!(m
                .validation_error(
                    &data,
                    &ValidationOptions {
                        group: None,
                        model_winner: false,
                        ..ValidationOptions::new(100)
                    },
                    &mut |_, _| true,
                )
                .is_err());
            m.fit(&data, 3_000, &mut |_, _| true).unwrap();
            assert!(m.extras().is_empty());
            // The layout has "effector": validation on it by default.
            assert_eq!(m.default_validation_group(), "effector");
            let v = m
                .validation_error(
                    &data,
                    &ValidationOptions {
                        group: None,
                        model_winner: false,
                        ..ValidationOptions::new(1_000)
                    },
                    &mut |_, _| true,
                )
                .unwrap();
            let on = m
                .validation_error(
                    &data,
                    &ValidationOptions {
                        group: Some("effector".into()),
                        model_winner: false,
                        ..ValidationOptions::new(1_000)
                    },
                    &mut |_, _| true,
                )
                .unwrap();
            assert_eq!(v, on);
            // The model's own winner is never nearer on the group than the
            // group's nearest node.
            let won = m
                .validation_error(
                    &data,
                    &ValidationOptions {
                        group: Some("effector".into()),
                        model_winner: true,
                        ..ValidationOptions::new(1_000)
                    },
                    &mut |_, _| true,
                )
                .unwrap();
            assert!(won.raw >= v.raw);
            assert!(v.raw > 0.0 && v.normalized > 0.0);
        }
    }

    #[test]
    fn validation_defaults_follow_the_layout() {
        let data = data_of(vec![0.0; 12], 4, &[("a", &[0]), ("b", &[2, 3])]);
        let layout = data.layout();
        let both = vec!["a".to_string(), "b".to_string()];
        assert_eq!(validation_cols(layout, None, &both).unwrap(), vec![0, 2, 3]);
        assert_eq!(validation_label(Some(layout), None, &both), "a+b");
        assert_eq!(validation_label(Some(layout), None, &[]), "all");
        assert_eq!(
            validation_cols(layout, None, &[]).unwrap(),
            vec![0, 1, 2, 3]
        );
        assert_eq!(
            validation_cols(layout, Some("b"), &both).unwrap(),
            vec![2, 3]
        );
        assert_eq!(validation_label(None, None, &both), "effector");
        assert!(validation_cols(layout, Some("effector"), &both).is_err());
    }

    #[test]
    fn each_bad_parameter_is_refused() {
        let d = GngParams::default;
        let cases: Vec<(&str, GngParams)> = vec![
            ("eps_b", GngParams { eps_b: 0.0, ..d() }),
            ("eps_b", GngParams { eps_b: 1.5, ..d() }),
            (
                "eps_b",
                GngParams {
                    eps_b: f64::NAN,
                    ..d()
                },
            ),
            ("eps_n", GngParams { eps_n: -0.1, ..d() }),
            ("eps_n", GngParams { eps_n: 2.0, ..d() }),
            // Neighbours faster than the winner (eps_b = 0.1 by default).
            ("eps_n", GngParams { eps_n: 0.2, ..d() }),
            ("max_age", GngParams { max_age: 0, ..d() }),
            ("lam", GngParams { lam: 0, ..d() }),
            ("alpha", GngParams { alpha: 0.0, ..d() }),
            ("alpha", GngParams { alpha: 1.5, ..d() }),
            ("beta", GngParams { beta: 0.0, ..d() }),
            ("beta", GngParams { beta: 1.01, ..d() }),
            (
                "beta",
                GngParams {
                    beta: f64::NAN,
                    ..d()
                },
            ),
            (
                "max_nodes",
                GngParams {
                    max_nodes: Some(1),
                    ..d()
                },
            ),
            (
                "history_samples",
                GngParams {
                    history_samples: 0,
                    ..d()
                },
            ),
            (
                "features",
                GngParams {
                    features: vec![String::new()],
                    ..d()
                },
            ),
            (
                "validation_group",
                GngParams {
                    validation_group: Some(String::new()),
                    ..d()
                },
            ),
        ];
        for (name, params) in cases {
            match GngModel::new(params) {
                Err(StragenError::InvalidParameter { name: got, .. }) => assert_eq!(got, name),
                other => panic!("{name}: {other:?}"),
            }
        }
        assert!(GngModel::new(GngParams {
            history_every: 0,
            history_samples: 0,
            ..d()
        })
        .is_ok());
    }
}
