//! STRAGEN, the State Trajectory Generator (Benante 2008; thesis chapter 6):
//! training with Motor Babbling (6.2.1), on-line pruning (6.3.1) or the
//! off-line pruning phase (6.2.2).

pub mod prune;
mod rate;

use super::common::{
    add_iterations, cannot_continue, check_common, resume, Resumable, Setup, HISTORY_STREAM,
};
use super::{Data, Model, Progress, State};
use crate::draw_ahead::with_draws;
use crate::graph::Network;
use crate::history_schedule::HistorySchedule;
use crate::layout::Layout;
use crate::metrics::{babbling_rows_of, babbling_rows_reading, History, Record};
use crate::progress::{check_finite_every, run_chunked};
use crate::sampling::{rng, MotorBabbling, Rng};
use crate::second_core::RECORD_COPY_MAX_NODES;
use crate::{Result, StragenError};
use prune::{prune_offline, PruneReport};
use rate::Rate;
use serde_json::{Map, Value};

crate::params! {
    /// STRAGEN's parameters. Build with `StragenParams { p: 0.02, ..Default::default() }`
    /// and let [`Stragen::new`] validate them.
    pub struct StragenParams {
        /// Neighbourhood criterion eta: the group used for the nearest-two search
        /// and edge lengths (thesis 6.1). Default `"effector"` (thesis 7.1, DE).
        neighborhood: String = "effector".into(),
        /// Activity criterion zeta: one subgroup per group, each with its own
        /// threshold (thesis 6.1, Table 6). Default `["effector"]`.
        activity: Vec<String> = vec!["effector".into()],
        /// P: a node is inserted when the winner is farther than `p * sqrt(D_k)`
        /// from the sample in some subgroup k (normalised units;
        /// docs/thesis-readings.md, reading 3). Default 0.0227, calibrated on
        /// thesis Table 7 (see the README).
        p: f64 = 0.0227,
        /// Q: Motor-Babbling candidates a draw. Default 100 (thesis 7.1).
        q: usize = 100,
        /// Learning rate eps_b. Default 0.2 (thesis symbol table).
        eps_b: f64 = 0.2,
        /// Final learning-rate factor alpha_f. Default 0.1 (thesis 7.1).
        alpha_f: f64 = 0.1,
        /// sigma_f, the wins after which the rate stops decaying. `None`: 2 t_max / L
        /// (thesis 7.1).
        sigma_f: Option<f64> = None,
        /// On-line pruning during training (6.3.1); `false` runs the off-line
        /// pruning phase after training (6.2.2). Default `true`.
        online: bool = true,
        /// Motor-Babbling draws of the off-line pruning phase. `None`: t_max
        /// (thesis 7.2: pruning runs as long as training).
        prune_iterations: Option<usize> = None,
        /// Cap on the number of nodes; once reached the winner adapts instead.
        /// `None`: no cap.
        max_nodes: Option<usize> = None,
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
        /// omega in the on-line pruning threshold chi = mean + omega * std.
        /// Default 1.5 (thesis 6.3.1).
        omega: f64 = 1.5,
        /// Seed of the random generator. Default 0.
        seed: u64 = 0,
    }
}

impl StragenParams {
    /// Checks every parameter's range.
    pub fn validate(&self) -> Result<()> {
        if self.neighborhood.is_empty() {
            return Err(StragenError::param("neighborhood", "\"\"", "a group name"));
        }
        if self.activity.is_empty() {
            return Err(StragenError::param("activity", "[]", "at least one group"));
        }
        if !(self.p.is_finite() && self.p > 0.0) {
            return Err(StragenError::param("p", self.p, "a finite number > 0"));
        }
        if self.q < 1 {
            return Err(StragenError::param("q", self.q, "at least 1"));
        }
        if !(self.eps_b > 0.0 && self.eps_b <= 1.0) {
            return Err(StragenError::param("eps_b", self.eps_b, "in (0, 1]"));
        }
        if !(self.alpha_f > 0.0 && self.alpha_f <= 1.0) {
            return Err(StragenError::param("alpha_f", self.alpha_f, "in (0, 1]"));
        }
        if let Some(s) = self.sigma_f {
            if !(s.is_finite() && s > 0.0) {
                return Err(StragenError::param("sigma_f", s, "a finite number > 0"));
            }
        }
        if self.prune_iterations == Some(0) {
            // No draw: no node would count as having won, and all would go.
            return Err(StragenError::param(
                "prune_iterations",
                0,
                "at least 1 (None: t_max draws)",
            ));
        }
        check_common(
            self.max_nodes,
            self.history_every,
            self.history_samples,
            &self.history_spacing,
        )?;
        if !(self.omega.is_finite() && self.omega >= 0.0) {
            return Err(StragenError::param(
                "omega",
                self.omega,
                "a finite number >= 0",
            ));
        }
        Ok(())
    }
}

/// The STRAGEN model.
#[derive(Debug, Clone)]
pub struct Stragen {
    params: StragenParams,
    state: Option<State>,
    /// What the off-line pruning phase removed (off-line models only).
    prune: Option<PruneReport>,
    /// The run `partial_fit` continues, never pruned (`None` before `fit`
    /// and after `restore`). An off-line model shows a pruned copy of it.
    run: Option<Run>,
}

/// One activity subgroup: its columns and insertion distance.
#[derive(Debug, Clone)]
struct Subgroup {
    cols: Vec<usize>,
    threshold: f64,
}

impl Stragen {
    /// A model with validated parameters.
    pub fn new(params: StragenParams) -> Result<Stragen> {
        params.validate()?;
        Ok(Stragen {
            params,
            state: None,
            prune: None,
            run: None,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &StragenParams {
        &self.params
    }

    /// What the off-line pruning phase removed; `None` for on-line models
    /// and before training.
    pub fn prune_report(&self) -> Option<PruneReport> {
        self.prune
    }

    /// Trains with the naive nearest-two scan instead of the index, and a
    /// history searched afresh at every record (the twin the tests compare
    /// against).
    pub fn fit_brute_force(&mut self, data: &Data, t_max: usize) -> Result<()> {
        self.fit_with(data, t_max, true, &mut |_, _| true)
    }

    fn fit_with(
        &mut self,
        data: &Data,
        t_max: usize,
        brute_force: bool,
        progress: Progress<'_>,
    ) -> Result<()> {
        let mut run = Run::start(&self.params, data, t_max, brute_force)?;
        let grand_total = t_max.saturating_add(self.prune_iterations(t_max));
        run.train_for(t_max, grand_total, progress)?;
        let (state, prune) = self.shown(&mut run, progress)?;
        (self.state, self.prune, self.run) = (Some(state), prune, Some(run));
        Ok(())
    }

    /// Iterations of the off-line pruning phase after `trained` iterations
    /// (0 on-line).
    fn prune_iterations(&self, trained: usize) -> usize {
        match self.params.online {
            true => 0,
            false => self.params.prune_iterations.unwrap_or(trained),
        }
    }

    /// What the model shows of `run`: the run itself on-line; off-line, a
    /// copy pruned as if training ended here (the run goes on unpruned, so
    /// `fit(d, t1)` then `partial_fit(d, t2)` prunes what `fit(d, t1 + t2)`
    /// prunes).
    fn shown(&self, run: &mut Run, progress: Progress<'_>) -> Result<(State, Option<PruneReport>)> {
        if self.params.online {
            return Ok((run.state(), None));
        }
        let (state, report) = run.pruned(self.prune_iterations(run.done), progress)?;
        Ok((state, Some(report)))
    }
}

impl Model for Stragen {
    fn kind(&self) -> &'static str {
        "stragen"
    }

    fn params_value(&self) -> Value {
        serde_json::to_value(&self.params).unwrap_or_default()
    }

    fn seed(&self) -> u64 {
        self.params.seed
    }

    fn fit(&mut self, data: &Data, t_max: usize, progress: Progress<'_>) -> Result<()> {
        self.fit_with(data, t_max, false, progress)
    }

    /// Continues an on-line run exactly: Motor Babbling, the generator and
    /// every node's win count go on where they stopped. The learning-rate
    /// schedule is fixed by the first `fit`: with `sigma_f` unset it is
    /// `2 * t_max / rows` of that fit's `t_max` and rows, so `fit(d, t1)`
    /// then `partial_fit(d, t2)` equals `fit(d, t1 + t2)` when `sigma_f` is
    /// given (or equals `2 * t1 / rows`). The history gains a record at the
    /// end of every call.
    ///
    /// **Streaming.** Other data of the same layout are new states: they
    /// are normalised with the first fit's scale and join the Motor-Babbling
    /// pool of the current pass (and every pass after), then `t` more
    /// iterations train ([`MotorBabbling::add_rows`]; a batch given again is
    /// not added twice). Insertion thresholds, `sigma_f` and the history's
    /// validation samples stay the first fit's.
    ///
    /// **Off-line.** The run trains on unpruned and the model shows it
    /// pruned again, with `prune_iterations` (default: every iteration
    /// trained so far), so the split equals one `fit` here too.
    fn partial_fit(&mut self, data: &Data, t: usize, progress: Progress<'_>) -> Result<()> {
        if self.params.online {
            if !resume(&mut self.run, &mut self.state, data, t, progress)? {
                return self.fit(data, t, progress);
            }
            return Ok(());
        }
        // On copies: an error (an interrupted pruning) leaves the model as it was.
        let (mut run, mut state) = (self.run.clone(), self.state.clone());
        if !resume(&mut run, &mut state, data, t, progress)? {
            return self.fit(data, t, progress);
        }
        let Some(mut next) = run else {
            return Err(cannot_continue("the run was lost; call fit"));
        };
        let (state, prune) = self.shown(&mut next, progress)?;
        (self.state, self.prune, self.run) = (Some(state), prune, Some(next));
        Ok(())
    }

    fn trained(&self) -> Option<&State> {
        self.state.as_ref()
    }

    /// The neighbourhood group.
    fn default_validation_group(&self) -> String {
        self.params.neighborhood.clone()
    }

    fn default_validation_cols(&self, layout: &Layout) -> Result<Vec<usize>> {
        layout.cols(&self.params.neighborhood)
    }

    fn default_q(&self) -> usize {
        self.params.q
    }

    /// `"prune"`: the prune report (null for on-line models).
    fn extras(&self) -> Map<String, Value> {
        let prune = serde_json::to_value(self.prune).unwrap_or_default();
        Map::from_iter([("prune".to_string(), prune)])
    }

    fn named_groups(&self) -> Vec<String> {
        let mut names = vec![self.params.neighborhood.clone()];
        names.extend(self.params.activity.iter().cloned());
        names
    }

    fn restore(&mut self, state: State, extras: &Map<String, Value>) -> Result<()> {
        let mut prune = None;
        for (name, value) in extras {
            match name.as_str() {
                "prune" => {
                    prune = serde_json::from_value(value.clone())
                        .map_err(|e| StragenError::Format(format!("state: prune: {e}")))?;
                }
                _ => {
                    return Err(StragenError::Format(format!(
                        "state: {name:?} is not part of a STRAGEN state"
                    )))
                }
            }
        }
        self.state = Some(state);
        self.prune = prune;
        self.run = None;
        Ok(())
    }

    fn clone_box(&self) -> Box<dyn Model> {
        Box::new(self.clone())
    }
}

/// A training run: the states in normalised units and the history's
/// validation stream (a [`Setup`] whose features are the eta columns, so
/// that streamed states join it as they join the other models'), Motor
/// Babbling over the same rows, the generator, the trainer and the
/// iteration count.
#[derive(Debug, Clone)]
struct Run {
    setup: Setup,
    mb: MotorBabbling,
    rng: Rng,
    trainer: Trainer,
    done: usize,
}

impl Run {
    /// Normalisation, Motor Babbling and the two first nodes (thesis 6.1.3).
    fn start(params: &StragenParams, data: &Data, t_max: usize, brute_force: bool) -> Result<Run> {
        let layout = data.layout();
        let eta = layout.cols(&params.neighborhood)?;
        let subgroups: Vec<Subgroup> = params
            .activity
            .iter()
            .map(|g| {
                let cols = layout.cols(g)?;
                let threshold = params.p * (cols.len() as f64).sqrt();
                Ok(Subgroup { cols, threshold })
            })
            .collect::<Result<_>>()?;

        let mut setup = Setup::prepare(data, eta.clone(), true);
        let n_rows = data.n_rows();
        let mut r = rng(params.seed);

        // Fixed by the first fit's t_max (see `partial_fit`).
        let sigma_f = params
            .sigma_f
            .unwrap_or(2.0 * t_max as f64 / n_rows as f64)
            .max(f64::MIN_POSITIVE);
        // The network's search metric (HistoryError drops a Euclidean one).
        let trainer_metric = setup.space.metric(&eta);
        if params.history_every > 0 {
            // Before the run's own babbling, so that the two never hold
            // their copies of the eta columns at once (none of large data).
            let (samples, seed) = (params.history_samples, params.seed ^ HISTORY_STREAM);
            let rows = if setup.reads_in_place() {
                let eta_of = |row: usize, q: &mut [f64]| setup.learn_row_cols(row, &eta, q);
                babbling_rows_reading(n_rows, eta.len(), samples, params.q, seed, eta_of)
            } else {
                let columns = setup.learn_cols(0..n_rows, &eta);
                babbling_rows_of(columns, eta.len(), samples, params.q, seed)
            };
            setup.attach_history(&eta, rows, Some(&trainer_metric));
            // The brute-force twin searches the history afresh as well.
            if brute_force {
                setup.naive_history();
            }
        }
        let mb = if setup.reads_in_place() {
            MotorBabbling::in_place(n_rows, eta.len(), params.q)
        } else {
            MotorBabbling::new(setup.learn_cols(0..n_rows, &eta), eta.len(), params.q)
        };
        let mut net = setup.network(brute_force);
        // Two random, distinct samples (thesis 6.1.3).
        for row in setup.two_rows(&mut r) {
            net.add_node(setup.row(row), Some(row));
        }
        net.connect(0, 1);
        let trainer = Trainer {
            params: params.clone(),
            subgroups,
            rate: Rate::new(params.eps_b, params.alpha_f, sigma_f),
            net,
            history: History::default(),
            eta_q: vec![0.0; eta.len()],
            lengths: Vec::new(),
            cut: Vec::new(),
        };
        Ok(Run {
            setup,
            mb,
            rng: r,
            trainer,
            done: 0,
        })
    }

    /// `t` more iterations on the run's states, progress reported as
    /// `done` of `grand_total` counted from this call's start.
    fn train_for(&mut self, t: usize, grand_total: usize, progress: Progress<'_>) -> Result<()> {
        let (start, end) = (self.done, add_iterations(self.done, t)?);
        let Run {
            setup,
            mb,
            rng,
            trainer,
            ..
        } = self;
        let p = &trainer.params;
        let schedule = HistorySchedule::new(p.history_every, &p.history_spacing)?;
        // The rows are drawn ahead on a second core when there is one, and
        // the history recorded there from copies of the network
        // (`draw_ahead.rs`): the same rows in the same order, the same
        // records.
        let features = setup.features.clone();
        let (mut rows, mut recorder) = setup.split();
        let learn = rows.shared();
        let eta_of = move |row: usize, q: &mut [f64]| learn.cols(row, &features, q);
        let recording = recorder.is_some();
        let mut records = Vec::new();
        let record = |done: usize, net: &Network| {
            if let Some(recorder) = recorder.as_mut() {
                records.push(Record::of(done, net, recorder.record(net)));
            }
        };
        with_draws(mb, rng, t, eta_of, record, |draws| {
            run_chunked(t, 0, grand_total, progress, |i| {
                // None: the drawing thread failed, and its panic is raised
                // once it is joined.
                let row = draws.next().ok_or(StragenError::Interrupted)?;
                let t = start + i;
                trainer.step(rows.row(row), row, t);
                let done = t + 1;
                check_finite_every(
                    &trainer.net,
                    done,
                    done == end,
                    "STRAGEN",
                    "check eps_b, alpha_f and sigma_f",
                )?;
                if recording && schedule.records_at(done, end) {
                    let copy = trainer.net.n_nodes() <= RECORD_COPY_MAX_NODES;
                    draws.hand(done, &trainer.net, copy);
                }
                Ok(())
            })
        })?;
        trainer.history.append(records);
        self.done = end;
        Ok(())
    }

    /// The off-line pruning phase (thesis 6.2.2) after the iterations
    /// trained so far, on copies of the network and the generator and on
    /// the run's own babbling, put back where it stood afterwards (a mark,
    /// not a clone of its eta columns): the run itself can train on. The
    /// pruned state (the history as it stands) and the report.
    fn pruned(
        &mut self,
        iterations: usize,
        progress: Progress<'_>,
    ) -> Result<(State, PruneReport)> {
        // Each drawn state's eta columns, read from the run's rows.
        let setup = &self.setup;
        let eta_of = |row: usize, q: &mut [f64]| setup.learn_row_cols(row, &setup.features, q);
        let (mut net, mut rng, mark) = (self.trainer.net.clone(), self.rng.clone(), self.mb.mark());
        let report = prune_offline(
            &mut net,
            &mut self.mb,
            eta_of,
            &mut rng,
            iterations,
            self.done,
            self.done.saturating_add(iterations),
            progress,
        );
        self.mb.restore(mark)?;
        Ok((self.state_with(net), report?))
    }

    /// The run's state with `network` in place of its own.
    fn state_with(&self, network: Network) -> State {
        State {
            layout: self.setup.layout.clone(),
            scale: self.setup.scale.clone(),
            network,
            history: self.trainer.history.clone(),
        }
    }
}

impl Resumable for Run {
    fn data_id(&self) -> u64 {
        self.setup.data_id
    }

    /// Streaming: the new states, normalised with the first fit's scale,
    /// join the learning rows and the Motor-Babbling pool under the same
    /// row numbers (a node's origin is its row among all the states given,
    /// in the order given).
    fn add_states(&mut self, data: &Data) -> Result<()> {
        let Some(rows) = self.setup.add_batch(data)? else {
            return Ok(());
        };
        // On a copy of the run (see `resume`): an error leaves the model as it was.
        self.mb
            .add_rows(&self.setup.learn_cols(rows, &self.setup.features))
    }

    /// Trains on the run's own states (`_data` was added by `add_states`).
    fn train(&mut self, _data: &Data, t: usize, progress: Progress<'_>) -> Result<()> {
        self.train_for(t, t, progress)
    }

    fn state(&self) -> State {
        self.state_with(self.trainer.net.clone())
    }
}

/// The training loop's state and scratch space.
#[derive(Debug, Clone)]
struct Trainer {
    params: StragenParams,
    subgroups: Vec<Subgroup>,
    rate: Rate,
    net: Network,
    history: History,
    eta_q: Vec<f64>,
    lengths: Vec<f64>,
    cut: Vec<usize>,
}

impl Trainer {
    /// One training iteration on normalised sample `xi` (data row `row`):
    /// thesis 6.2.1 steps 2-7, then 6.3.1 steps 8-10 when on-line.
    fn step(&mut self, xi: &[f64], row: usize, t: usize) {
        let net = &mut self.net;
        for (slot, &c) in self.eta_q.iter_mut().zip(net.eta()) {
            *slot = xi[c];
        }
        let Some(nt) = net.nearest_two(&self.eta_q) else {
            return;
        };
        let (s1, s2) = (nt.first, nt.second);
        net.wins[s1] += 1;
        net.connect(s1, s2);

        let w1 = net.weights(s1);
        let space = net.space();
        let far = self.subgroups.iter().any(|g| {
            // The shorter arc on a periodic column, as the search measures.
            let d2: f64 = g
                .cols
                .iter()
                .map(|&c| space.diff(c, xi[c], w1[c]).powi(2))
                .sum();
            d2 > g.threshold * g.threshold
        });
        let capped = self.params.max_nodes.is_some_and(|m| net.n_nodes() >= m);
        if far && capped && self.history.capped_at.is_none() {
            self.history.capped_at = Some(t as u64 + 1);
        }
        if far && !capped {
            let s3 = net.add_node(xi, Some(row));
            net.disconnect(s1, s2);
            // Keep the two shortest sides of the triangle s1, s2, s3.
            let mut sides = [
                (net.eta_dist(s3, s1), s3, s1),
                (net.eta_dist(s3, s2), s3, s2),
                (net.eta_dist(s1, s2), s1, s2),
            ];
            sides.sort_by(|a, b| a.0.total_cmp(&b.0));
            for &(_, a, b) in &sides[..2] {
                net.connect(a, b);
            }
        } else {
            net.move_toward(s1, xi, self.rate.of(net.wins[s1]));
        }
        if self.params.online {
            self.prune_online(s1);
        }
    }

    /// Thesis 6.3.1 steps 8-10 (docs/thesis-readings.md, reading 8): when the winner has more
    /// than two neighbours, cut its edges longer than chi = mean + omega *
    /// (sample) std, then remove the neighbours left isolated.
    fn prune_online(&mut self, s1: usize) {
        let net = &mut self.net;
        let k = net.degree(s1);
        if k <= 2 {
            return;
        }
        net.neighbour_eta_dists(s1, &mut self.lengths);
        let mean = self.lengths.iter().sum::<f64>() / k as f64;
        let var = self.lengths.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / (k - 1) as f64;
        let chi = mean + self.params.omega * var.sqrt();
        self.cut.clear();
        for (&(n, _), &d) in net.adjacency(s1).iter().zip(&self.lengths) {
            if d > chi {
                self.cut.push(n as usize);
            }
        }
        if self.cut.is_empty() {
            return;
        }
        for &n in &self.cut {
            net.disconnect(s1, n);
        }
        // Remove the isolated ones, highest id first so swap-remove never
        // moves a node that is still to be removed.
        self.cut.retain(|&n| net.degree(n) == 0);
        self.cut.sort_unstable_by(|a, b| b.cmp(a));
        for &n in &self.cut {
            net.remove_node(n);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::{Group, Layout};

    fn ring_data(n: usize) -> Data {
        // Points on an annulus, columns (x, y, angle).
        let mut raw = Vec::new();
        let mut r = rng(9);
        for _ in 0..n {
            let a = crate::sampling::unit(&mut r) * std::f64::consts::TAU;
            let rad = 1.0 + crate::sampling::unit(&mut r);
            raw.extend([rad * a.cos(), rad * a.sin(), a]);
        }
        let layout = Layout::new(
            3,
            vec![
                Group {
                    name: "effector".into(),
                    cols: vec![0, 1],
                },
                Group {
                    name: "angles".into(),
                    cols: vec![2],
                },
            ],
        )
        .unwrap();
        Data::new(raw, layout).unwrap()
    }

    /// The chi rule with k = 3 never cuts; with k = 5 it can (docs/thesis-readings.md, reading 8).
    #[test]
    fn chi_rule_needs_five_neighbours() {
        let params = StragenParams::default();
        let subgroups: [Subgroup; 0] = [];
        for (k, expect_cut) in [(3usize, false), (5, true)] {
            let mut net = Network::new(2, vec![0, 1]);
            net.add_node(&[0.0, 0.0], None);
            // k - 1 short edges and one very long one.
            for i in 0..k - 1 {
                let a = i as f64;
                net.add_node(&[a.cos() * 0.1, a.sin() * 0.1], None);
                net.connect(0, i + 1);
            }
            net.add_node(&[100.0, 0.0], None);
            net.connect(0, k);
            let mut tr = Trainer {
                params: params.clone(),
                subgroups: subgroups.to_vec(),
                rate: Rate::new(params.eps_b, params.alpha_f, 1.0),
                net,
                history: History::default(),
                eta_q: vec![0.0; 2],
                lengths: Vec::new(),
                cut: Vec::new(),
            };
            tr.prune_online(0);
            let cut = tr.net.n_nodes() == k;
            assert_eq!(cut, expect_cut, "k = {k}");
            tr.net.check_invariants().unwrap();
        }
    }

    #[test]
    fn trains_and_keeps_invariants() {
        let data = ring_data(2000);
        for online in [true, false] {
            let mut m = Stragen::new(StragenParams {
                online,
                p: 0.05,
                ..Default::default()
            })
            .unwrap();
            m.fit(&data, 8000, &mut |_, _| true).unwrap();
            let net = m.network().unwrap();
            net.check_invariants().unwrap();
            assert!(net.n_nodes() > 20, "{} nodes", net.n_nodes());
            assert!((0..net.n_nodes()).all(|i| net.degree(i) > 0));
            assert_eq!(m.history().iteration.len(), 8);
        }
    }

    /// Drawn ahead on a second thread or one by one, a run trains the same
    /// map, bit for bit (nodes, edges and history), on-line and off-line,
    /// with the babbling columns held or read from the rows in place (the
    /// same map either way); and a continued run (`partial_fit`) goes on
    /// the same, so the sampler and the generator ended where the draws one
    /// by one leave them (docs/design.md, "Motor Babbling drawn ahead").
    #[test]
    fn drawing_ahead_trains_the_same_map() {
        use crate::models::common::NORMALISE_ON_THE_FLY;
        let data = ring_data(1500);
        let mut online_maps = Vec::new();
        for (online, in_place) in [(true, false), (false, false), (true, true)] {
            let runs = [true, false].map(|ahead| {
                crate::second_core::force(Some(ahead));
                NORMALISE_ON_THE_FLY.set(in_place);
                let mut m = Stragen::new(StragenParams {
                    online,
                    history_every: 1000,
                    ..Default::default()
                })
                .unwrap();
                let mut seen = Vec::new();
                m.fit(&data, 6000, &mut |_, _| true).unwrap();
                seen.push((m.nodes_raw(), m.network().unwrap().edges().to_vec()));
                m.partial_fit(&data, 5000, &mut |_, _| true).unwrap();
                seen.push((m.nodes_raw(), m.network().unwrap().edges().to_vec()));
                NORMALISE_ON_THE_FLY.set(false);
                (seen, m.history().clone())
            });
            crate::second_core::force(None);
            assert!(runs[0] == runs[1], "online {online}, in place {in_place}");
            if online {
                online_maps.push(runs[0].0.clone());
            }
        }
        assert!(online_maps[0] == online_maps[1], "held and in place");
    }

    #[test]
    fn bad_parameters_are_refused() {
        let bad = [
            StragenParams {
                p: 0.0,
                ..Default::default()
            },
            StragenParams {
                p: f64::NAN,
                ..Default::default()
            },
            StragenParams {
                q: 0,
                ..Default::default()
            },
            StragenParams {
                eps_b: 1.5,
                ..Default::default()
            },
            StragenParams {
                alpha_f: 0.0,
                ..Default::default()
            },
            StragenParams {
                max_nodes: Some(1),
                ..Default::default()
            },
            StragenParams {
                activity: vec![],
                ..Default::default()
            },
            StragenParams {
                sigma_f: Some(-1.0),
                ..Default::default()
            },
        ];
        for p in bad {
            assert!(Stragen::new(p).is_err());
        }
        let data = ring_data(50);
        let mut m = Stragen::new(StragenParams {
            neighborhood: "wrist".into(),
            ..Default::default()
        })
        .unwrap();
        let err = m.fit(&data, 10, &mut |_, _| true).unwrap_err();
        assert!(matches!(err, StragenError::UnknownGroup { .. }));
    }
}
