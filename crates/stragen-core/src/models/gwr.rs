//! Grow When Required (Marsland, Shapiro and Nehmzow 2002; thesis section
//! 5.1, docs/thesis-readings.md, reading 4).
//!
//! Columns are handled as in GNG (see [`super::gng`]): the network stores the
//! full state vector, the nearest-two search and the activity use the feature
//! columns, and adaptation and insertion act on the whole vector.
//!
//! **Firing counters** follow the discrete form of Marsland's
//! `tau dh/dt = alpha (h0 - h) - S`, stepped once per win: the winner by
//! [`firing_step`] with `alpha_b`, `tau_b`, each of its neighbours with
//! `alpha_n`, `tau_n`. A counter starts at `h0` and decreases geometrically
//! (ratio `1 - alpha / tau`) towards the fixed point `h0 - S / alpha`. With
//! the thesis's values that fixed point is positive and the ratio lies in
//! (0, 1), so the counter never goes negative; for other values (a fixed point
//! below 0, or `alpha > tau`, which overshoots) it is clamped at 0.
//!
//! **Initialisation** (thesis 5.1 step 1): two nodes at two random distinct
//! samples, firing `h0`, no edge; the first signal joins its winner and second.

use super::common::{
    check_common, check_groups, restore_plain, resume, validation_cols, validation_label,
    AgeScratch, Resumable, Setup, SignalRun, SignalStep, VALIDATION_Q,
};
use super::{Data, Model, Progress, State};
use crate::graph::Network;
use crate::history_schedule::HistorySchedule;
use crate::layout::Layout;
use crate::metrics::History;
use crate::sampling::rng;
use crate::{Result, StragenError};
use serde_json::{Map, Value};

crate::params! {
    /// GWR's parameters. Build with `GwrParams { a_t: 0.9, ..Default::default() }`
    /// and let [`GwrModel::new`] validate them.
    ///
    /// The defaults are the thesis's (section 7.1), which are Marsland's (2002)
    /// values except the activity threshold.
    pub struct GwrParams {
        /// Groups learned on (nearest-two search and activity); their columns
        /// are joined in order. Empty (the default): the whole vector, `"all"`.
        features: Vec<String> = Vec::new(),
        /// Learning rate of the winner, eps_b. Default 0.2 (thesis 7.1).
        eps_b: f64 = 0.2,
        /// Learning rate of the winner's neighbours, eps_n, below eps_b.
        /// Default 0.006 (thesis 7.1; the print of 5.1 swaps the inequality,
        /// docs/thesis-readings.md, reading 4).
        eps_n: f64 = 0.006,
        /// a_max: edges older than this are removed. Default 50 (thesis 7.1).
        max_age: usize = 50,
        /// Activity threshold a_T: a node is inserted when the winner's activity
        /// `exp(-||xi - w_s1||)` is below it (and the winner has fired often).
        /// Default 0.8 (thesis 7.1), a radius of `-ln 0.8 = 0.223` raw units.
        a_t ["a_T", "a_t"]: f64 = 0.8,
        /// Firing threshold h_T: a winner whose counter is below it has fired
        /// often. Default 0.1 (thesis 7.1).
        h_t ["h_T", "h_t"]: f64 = 0.1,
        /// Initial firing counter h0 of every node. Default 1 (thesis 7.1).
        h0: f64 = 1.0,
        /// Stimulus strength S. Default 1 (thesis 7.1).
        s: f64 = 1.0,
        /// alpha_b of the winner's counter. Default 1.05 (thesis 7.1).
        alpha_b: f64 = 1.05,
        /// alpha_n of the neighbours' counters. Default 1.05 (thesis 7.1).
        alpha_n: f64 = 1.05,
        /// tau_b of the winner's counter. Default 3.33 (thesis 7.1).
        tau_b: f64 = 3.33,
        /// tau_n of the neighbours' counters. Default 14.3 (thesis 7.1).
        tau_n: f64 = 14.3,
        /// Cap on the number of nodes; once reached the winner adapts instead of
        /// inserting and the history records when. `None` (the default): no cap.
        max_nodes: Option<usize> = None,
        /// Learn in min-max normalised units instead of raw units. Default
        /// `false` (the thesis learns in raw units: a_T is a raw-unit radius).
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

fn positive(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(StragenError::param(name, v, "a finite number > 0"))
    }
}

impl GwrParams {
    /// Checks every parameter's range.
    pub fn validate(&self) -> Result<()> {
        check_groups(&self.features, self.validation_group.as_deref())?;
        if !(self.eps_b > 0.0 && self.eps_b <= 1.0) {
            return Err(StragenError::param("eps_b", self.eps_b, "in (0, 1]"));
        }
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
        if !(self.a_t > 0.0 && self.a_t < 1.0) {
            return Err(StragenError::param("a_T", self.a_t, "in (0, 1)"));
        }
        positive("h_T", self.h_t)?;
        positive("h0", self.h0)?;
        if !(self.s.is_finite() && self.s >= 0.0) {
            return Err(StragenError::param("s", self.s, "a finite number >= 0"));
        }
        positive("alpha_b", self.alpha_b)?;
        positive("alpha_n", self.alpha_n)?;
        positive("tau_b", self.tau_b)?;
        positive("tau_n", self.tau_n)?;
        check_common(
            self.max_nodes,
            self.history_every,
            self.history_samples,
            &self.history_spacing,
        )
    }
}

/// One step of a firing counter: `h + (alpha (h0 - h) - s) / tau`, clamped
/// at 0 (the discrete form of `tau dh/dt = alpha (h0 - h) - S`; its fixed
/// point is `h0 - s / alpha`).
#[inline]
pub fn firing_step(h: f64, h0: f64, s: f64, alpha: f64, tau: f64) -> f64 {
    (h + (alpha * (h0 - h) - s) / tau).max(0.0)
}

/// The Grow When Required model.
#[derive(Debug, Clone)]
pub struct GwrModel {
    params: GwrParams,
    state: Option<State>,
    /// The run `partial_fit` continues; `None` before `fit` and after
    /// `restore`.
    run: Option<Run>,
}

impl GwrModel {
    /// A model with validated parameters.
    pub fn new(params: GwrParams) -> Result<GwrModel> {
        params.validate()?;
        Ok(GwrModel {
            params,
            state: None,
            run: None,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &GwrParams {
        &self.params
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

impl Model for GwrModel {
    fn kind(&self) -> &'static str {
        "gwr"
    }

    fn params_value(&self) -> Value {
        serde_json::to_value(&self.params).unwrap_or_default()
    }

    fn seed(&self) -> u64 {
        self.params.seed
    }

    fn fit(&mut self, data: &Data, t_max: usize, progress: Progress<'_>) -> Result<()> {
        let mut run = start_run(&self.params, data)?;
        run.train(data, t_max, progress)?;
        self.state = Some(run.state());
        self.run = Some(run);
        Ok(())
    }

    /// Continues the run exactly (signal order, firing counters, edge
    /// ages); the history gains a record at the end of every call.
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

/// Thesis 5.1 step 1: two nodes at two random distinct samples, firing h0,
/// no edge.
fn start_run(params: &GwrParams, data: &Data) -> Result<Run> {
    let mut setup = Setup::new(
        data,
        &params.features,
        params.validation_group.as_deref(),
        params.normalize,
        params.history_every,
        params.history_samples,
        params.seed,
    )?;
    let mut rng = rng(params.seed);
    let mut net = setup.network(false);
    for row in setup.two_rows(&mut rng) {
        let id = net.add_node(setup.row(row), Some(row));
        net.firing[id] = params.h0;
    }
    let trainer = Trainer::new(params, net);
    Ok(SignalRun::new(
        setup,
        data,
        rng,
        trainer,
        HistorySchedule::new(params.history_every, &params.history_spacing)?,
    ))
}

impl SignalStep for Trainer {
    const NAME: &'static str = "GWR";
    const UNSTABLE: &'static str =
        "the firing counters' constants make it unstable: check h0, s, alpha_b, alpha_n, tau_b and tau_n";
    fn step(&mut self, xi: &[f64], t: usize) {
        Trainer::step(self, xi, t);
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

/// The training loop's state and scratch space.
#[derive(Debug, Clone)]
struct Trainer {
    params: GwrParams,
    net: Network,
    history: History,
    eta_q: Vec<f64>,
    /// A step's moves: its winner and each neighbour, with their rates.
    moves: Vec<(u32, f64)>,
    w_r: Vec<f64>,
    ages: AgeScratch,
}

impl Trainer {
    fn new(params: &GwrParams, net: Network) -> Trainer {
        Trainer {
            params: params.clone(),
            eta_q: vec![0.0; net.eta().len()],
            moves: Vec::new(),
            w_r: vec![0.0; net.dim()],
            ages: AgeScratch::default(),
            history: History::default(),
            net,
        }
    }

    /// Signal number `t` (1-based), `xi` in learning units: thesis 5.1 steps
    /// 3-8 and Marsland's deletion step.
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
        // Steps 5-6 before step 4 (they read other data): the activity is
        // worked out while the winner's list of neighbours, a random cache
        // line of a large map, is fetched (as GNG's step does).
        net.prefetch_adjacency(s1);
        net.wins[s1] += 1;
        // Steps 5-6: activity on the features, firing counter before its update.
        let activity = (-nt.first_sq.sqrt()).exp();
        let h1 = net.firing[s1];
        let wanted = activity < p.a_t && h1 < p.h_t;
        let capped = p.max_nodes.is_some_and(|m| net.n_nodes() >= m);
        if wanted && capped && self.history.capped_at.is_none() {
            self.history.capped_at = Some(t as u64);
        }
        // Step 4: connect, or refresh the edge's age.
        net.prefetch_neighbours(s1);
        if let Some((e, _)) = net.connect(s1, s2) {
            *net.age_mut(e) = 0;
        }
        if wanted && !capped {
            net.midpoint_to(s1, xi, &mut self.w_r);
            let r = net.add_node(&self.w_r, None);
            net.firing[r] = p.h0;
            net.connect(r, s1);
            net.connect(r, s2);
            net.disconnect(s1, s2);
        } else {
            // The winner, then its neighbours, each at its rate, in one
            // run of moves.
            self.moves.clear();
            self.moves.push((s1 as u32, p.eps_b * h1));
            let firing = &net.firing;
            let neighbours = net.adjacency(s1).iter();
            self.moves
                .extend(neighbours.map(|&(n, _)| (n, p.eps_n * firing[n as usize])));
            net.move_all_toward(&self.moves, xi);
        }
        // Step 8: the winner's counter and its neighbours' (after insertion,
        // the new node is one of them).
        net.firing[s1] = firing_step(h1, p.h0, p.s, p.alpha_b, p.tau_b);
        for k in 0..net.degree(s1) {
            let n = net.adjacency(s1)[k].0 as usize;
            net.firing[n] = firing_step(net.firing[n], p.h0, p.s, p.alpha_n, p.tau_n);
        }
        // Step 7 and deletion.
        self.ages.age_and_prune(net, s1, p.max_age);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::gng::tests::{annulus, data_of, square};
    use crate::sampling::unit;

    fn fit(params: GwrParams, data: &Data, t_max: usize) -> GwrModel {
        let mut m = GwrModel::new(params).unwrap();
        m.fit(data, t_max, &mut |_, _| true).unwrap();
        m
    }

    fn two_nodes(firing: f64) -> Network {
        let mut net = Network::new(2, vec![0, 1]);
        for p in [[0.0, 0.0], [1.0, 0.0]] {
            let id = net.add_node(&p, None);
            net.firing[id] = firing;
        }
        net.connect(0, 1);
        net
    }

    /// A node is inserted only when the sample is far (activity < a_T) and
    /// the winner has fired often (h < h_T).
    #[test]
    fn inserts_only_when_both_conditions_hold() {
        let params = GwrParams::default();
        // Far (activity exp(-3) < 0.8) but the winner is fresh (h = 1): adapt.
        let mut tr = Trainer::new(&params, two_nodes(1.0));
        tr.step(&[-3.0, 0.0], 1);
        assert_eq!(tr.net.n_nodes(), 2);
        assert!((tr.net.weights(0)[0] - (-0.6)).abs() < 1e-12);
        // Near (activity exp(-0.01) > 0.8) and fired often: adapt.
        let mut tr = Trainer::new(&params, two_nodes(0.05));
        tr.step(&[-0.01, 0.0], 1);
        assert_eq!(tr.net.n_nodes(), 2);
        // Far and fired often: a node at (w_s1 + xi) / 2, joined to s1 and
        // s2, and the edge s1-s2 removed.
        let mut tr = Trainer::new(&params, two_nodes(0.05));
        tr.step(&[-3.0, 0.0], 1);
        let net = &tr.net;
        net.check_invariants().unwrap();
        assert_eq!(net.n_nodes(), 3);
        assert_eq!(net.weights(2), &[-1.5, 0.0]);
        assert_eq!(net.weights(0), &[0.0, 0.0], "no adaptation on insertion");
        assert!(net.find_edge(0, 1).is_none());
        assert!(net.find_edge(2, 0).is_some() && net.find_edge(2, 1).is_some());
        // The new node starts at h0 and, as a neighbour of the winner, has
        // already taken one neighbour step.
        let h = firing_step(1.0, 1.0, 1.0, 1.05, 14.3);
        assert_eq!(net.firing(2), h);
        // On a periodic column (angles in [-pi, pi)) the new node is halfway
        // along the shorter arc from the winner at 3 to the sample at -3:
        // at pi, kept as -pi; not at 0.
        use crate::geometry::{ColumnSpace, Topology};
        use std::f64::consts::{PI, TAU};
        let space = ColumnSpace::new(
            vec![Topology::periodic(TAU).unwrap(), Topology::Linear],
            vec![-PI, 0.0],
        )
        .unwrap();
        let mut net = Network::new(2, vec![0, 1]).with_space(space);
        for p in [[3.0, 0.0], [2.0, 0.0]] {
            let id = net.add_node(&p, None);
            net.firing[id] = 0.05;
        }
        net.connect(0, 1);
        let mut tr = Trainer::new(&params, net);
        tr.step(&[-3.0, 0.0], 1);
        assert_eq!(tr.net.n_nodes(), 3);
        let w = tr.net.weights(2)[0];
        assert!(
            (-PI..PI).contains(&w) && (w.abs() - PI).abs() < 1e-12,
            "{w}"
        );
        // A cap refuses the insertion, adapts instead and is recorded.
        let capped = GwrParams {
            max_nodes: Some(2),
            ..Default::default()
        };
        let mut tr = Trainer::new(&capped, two_nodes(0.05));
        tr.step(&[-3.0, 0.0], 7);
        assert_eq!(tr.net.n_nodes(), 2);
        assert_eq!(tr.history.capped_at, Some(7));
        assert!(tr.net.weights(0)[0] < 0.0);
    }

    /// The counters decrease monotonically from h0 to the fixed point
    /// h0 - S / alpha of the discrete form.
    #[test]
    fn firing_counters_decay_to_the_fixed_point() {
        let p = GwrParams::default();
        for (alpha, tau) in [(p.alpha_b, p.tau_b), (p.alpha_n, p.tau_n)] {
            let fixed = p.h0 - p.s / alpha;
            assert_eq!(firing_step(fixed, p.h0, p.s, alpha, tau), fixed);
            let mut h = p.h0;
            for _ in 0..400 {
                let next = firing_step(h, p.h0, p.s, alpha, tau);
                assert!(next < h || (h - fixed).abs() < 1e-15);
                assert!(next >= fixed - 1e-15);
                h = next;
            }
            assert!((h - fixed).abs() < 1e-12, "{h} vs {fixed}");
        }
        // The winner's counter passes below h_T = 0.1 after 8 wins.
        let wins = (1..)
            .scan(p.h0, |h, k| {
                *h = firing_step(*h, p.h0, p.s, p.alpha_b, p.tau_b);
                Some((k, *h))
            })
            .find(|&(_, h)| h < p.h_t)
            .map(|(k, _)| k);
        assert_eq!(wins, Some(8));
        // A stimulus stronger than alpha h0 would drive it negative: clamped.
        assert_eq!(firing_step(0.01, 1.0, 2.0, 1.05, 3.33), 0.0);
        // In training, every counter stays within [0, h0].
        let data = square(600, 8);
        let m = fit(GwrParams::default(), &data, 5_000);
        let net = m.network().unwrap();
        assert!((0..net.n_nodes()).all(|i| (0.0..=1.0).contains(&net.firing(i))));
    }

    #[test]
    fn trains_on_an_annulus() {
        let data = annulus(2700, 2);
        let m = fit(
            GwrParams {
                features: vec!["effector".into()],
                ..Default::default()
            },
            &data,
            20_000,
        );
        let net = m.network().unwrap();
        net.check_invariants().unwrap();
        assert!((0..net.n_nodes()).all(|i| net.degree(i) > 0));
        // Area 3 pi covered at a spacing of about 0.22: some tens of nodes.
        assert!(net.n_nodes() > 50, "{} nodes", net.n_nodes());
        let h = m.history();
        assert_eq!(h.iteration.len(), 11);
        assert!(h.validation_error.last() < h.validation_error.first());
        assert!(*h.validation_error.last().unwrap() < 0.2);
        assert_eq!(m.validation_group(), "effector");
    }

    #[test]
    fn same_seed_same_network() {
        let data = annulus(800, 5);
        let params = GwrParams {
            seed: 3,
            ..Default::default()
        };
        let a = fit(params.clone(), &data, 6_000);
        let b = fit(params.clone(), &data, 6_000);
        let bits =
            |m: &GwrModel| -> Vec<u64> { m.nodes_raw().iter().map(|v| v.to_bits()).collect() };
        assert_eq!(bits(&a), bits(&b));
        assert_eq!(a.network().unwrap().edges(), b.network().unwrap().edges());
        assert_eq!(a.history(), b.history());
        let c = fit(GwrParams { seed: 4, ..params }, &data, 6_000);
        assert_ne!(bits(&a), bits(&c));
    }

    #[test]
    fn normalised_learning_reports_raw_units() {
        let mut raw = Vec::new();
        let mut r = rng(6);
        for _ in 0..500 {
            raw.extend([unit(&mut r) * 100.0, unit(&mut r) * 50.0]);
        }
        let data = data_of(raw, 2, &[]);
        let m = fit(
            GwrParams {
                normalize: true,
                a_t: 0.95,
                ..Default::default()
            },
            &data,
            3_000,
        );
        assert!(m.network().unwrap().n_nodes() > 2);
        assert!(m
            .nodes_raw()
            .chunks(2)
            .all(|w| (0.0..=100.0).contains(&w[0]) && (0.0..=50.0).contains(&w[1])));
        assert_eq!(m.validation_group(), "all");
    }

    #[test]
    fn unstable_counters_stop_training_with_an_error() {
        let data = annulus(2700, 2);
        let mut m = GwrModel::new(GwrParams {
            features: vec!["effector".into()],
            h0: 20.0,
            ..Default::default()
        })
        .unwrap();
        let err = m.fit(&data, 3000, &mut |_, _| true).unwrap_err();
        assert!(
            matches!(&err, StragenError::Diverged { model, .. } if model == "GWR"),
            "{err}"
        );
        assert!(m.trained().is_none());
    }

    #[test]
    fn each_bad_parameter_is_refused() {
        let d = GwrParams::default;
        let cases: Vec<(&str, GwrParams)> = vec![
            ("eps_b", GwrParams { eps_b: 0.0, ..d() }),
            ("eps_b", GwrParams { eps_b: 1.1, ..d() }),
            ("eps_n", GwrParams { eps_n: 0.2, ..d() }),
            ("eps_n", GwrParams { eps_n: 0.5, ..d() }),
            ("eps_n", GwrParams { eps_n: -0.1, ..d() }),
            ("max_age", GwrParams { max_age: 0, ..d() }),
            ("a_T", GwrParams { a_t: 0.0, ..d() }),
            ("a_T", GwrParams { a_t: 1.0, ..d() }),
            (
                "a_T",
                GwrParams {
                    a_t: f64::NAN,
                    ..d()
                },
            ),
            ("h_T", GwrParams { h_t: 0.0, ..d() }),
            ("h0", GwrParams { h0: -1.0, ..d() }),
            (
                "h0",
                GwrParams {
                    h0: f64::INFINITY,
                    ..d()
                },
            ),
            ("s", GwrParams { s: -1.0, ..d() }),
            (
                "alpha_b",
                GwrParams {
                    alpha_b: 0.0,
                    ..d()
                },
            ),
            (
                "alpha_n",
                GwrParams {
                    alpha_n: f64::NAN,
                    ..d()
                },
            ),
            ("tau_b", GwrParams { tau_b: 0.0, ..d() }),
            ("tau_n", GwrParams { tau_n: -2.0, ..d() }),
            (
                "max_nodes",
                GwrParams {
                    max_nodes: Some(0),
                    ..d()
                },
            ),
            (
                "history_samples",
                GwrParams {
                    history_samples: 0,
                    ..d()
                },
            ),
            (
                "features",
                GwrParams {
                    features: vec![String::new()],
                    ..d()
                },
            ),
        ];
        for (name, params) in cases {
            match GwrModel::new(params) {
                Err(StragenError::InvalidParameter { name: got, .. }) => assert_eq!(got, name),
                other => panic!("{name}: {other:?}"),
            }
        }
    }
}
