//! Competitive Hebbian Learning (Martinetz 1993; thesis section 3.2.2).
//!
//! **Centres** (thesis 3.2.2.1 step 1: "n units at random positions"): the
//! `n_units` centres are distinct data rows drawn at random (without
//! replacement, so no two start at the same row), and they never move: CHL
//! learns edges only. A centre no signal ever reaches stays without an edge,
//! the thesis's "dead unit" (3.2.2.2).
//!
//! **A signal** (steps 2-4): the nearest `s1` and the second nearest `s2`
//! centre to the sample, on the feature columns (ties go to the lower id),
//! are joined by an edge unless already joined. The graph that results is a
//! subgraph of the Delaunay triangulation of the centres (the induced
//! Delaunay triangulation, Martinetz and Schulten 1994): the sample is the
//! centre of a ball through `s2` that holds `s1` and no other centre.
//!
//! The reading of the thesis and papers: `docs/thesis-readings.md, reading 12`.
//!
//! **No ageing.** Neither the thesis's algorithm (3.2.2.1) nor Martinetz's
//! rule ages edges: on fixed centres an edge once made stays valid. Ageing
//! belongs to TRN ([`super::trn`]), whose centres move.
//!
//! **Naive twin** ([`Chl::fit_naive`]): the two nearest by a full scan
//! instead of the nearest-two index; the two build the same graph.

use super::common::{
    check_common, check_groups, restore_plain, resume, signal_model_items, Resumable, Setup,
    SignalRun, SignalStep,
};
use super::hebbian::connect_fresh;
use super::{Data, Model, Progress, State};
use crate::graph::Network;
use crate::history_schedule::HistorySchedule;
use crate::metrics::History;
use crate::sampling::{distinct, rng};
use crate::{Result, StragenError};
use serde_json::{Map, Value};

/// Most centres a model may have (a bound on the memory a parameter can ask for).
pub const MAX_UNITS: usize = 1 << 24;

crate::params! {
    /// Competitive Hebbian Learning's parameters. Build with
    /// `ChlParams { n_units: 50, ..Default::default() }` and let
    /// [`Chl::new`] validate them.
    pub struct ChlParams {
        /// Number of centres n, distinct data rows. Default 100 (the thesis
        /// gives none; Fritzke 1997, 5.2, whose figure the thesis shows as its
        /// Figure 11, uses 100, as for Neural Gas).
        n_units: usize = 100,
        /// Groups the two nearest centres are sought on; their columns are
        /// joined in order. Empty (the default): the whole vector, `"all"`.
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

impl ChlParams {
    /// Checks every parameter's range.
    pub fn validate(&self) -> Result<()> {
        check_groups(&self.features, self.validation_group.as_deref())?;
        if !(2..=MAX_UNITS).contains(&self.n_units) {
            return Err(StragenError::param(
                "n_units",
                self.n_units,
                &format!("between 2 and {MAX_UNITS}"),
            ));
        }
        check_common(
            None,
            self.history_every,
            self.history_samples,
            &self.history_spacing,
        )
    }
}

/// The Competitive Hebbian Learning model.
#[derive(Debug, Clone)]
pub struct Chl {
    params: ChlParams,
    state: Option<State>,
    /// The run `partial_fit` continues; `None` before `fit` and after
    /// `restore`.
    run: Option<Run>,
}

impl Chl {
    /// A model with validated parameters.
    pub fn new(params: ChlParams) -> Result<Chl> {
        params.validate()?;
        Ok(Chl {
            params,
            state: None,
            run: None,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &ChlParams {
        &self.params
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
        self.run = Some(run);
        Ok(())
    }

    /// Trains finding the two nearest by a full scan: the twin the tests
    /// compare the nearest-two index against.
    pub fn fit_naive(&mut self, data: &Data, t_max: usize) -> Result<()> {
        self.fit_with(data, t_max, true, &mut |_, _| true)
    }
}

impl Model for Chl {
    fn kind(&self) -> &'static str {
        "chl"
    }

    signal_model_items!();

    fn fit(&mut self, data: &Data, t_max: usize, progress: Progress<'_>) -> Result<()> {
        self.fit_with(data, t_max, false, progress)
    }

    /// Continues the run exactly (CHL has no schedule): `fit(d, t1)` then
    /// `partial_fit(d, t2)` equals `fit(d, t1 + t2)`. The history gains a
    /// record at the end of every call.
    fn partial_fit(&mut self, data: &Data, t: usize, progress: Progress<'_>) -> Result<()> {
        if resume(&mut self.run, &mut self.state, data, t, progress)? {
            return Ok(());
        }
        self.fit(data, t, progress)
    }

    /// A saved model must have `n_units` centres.
    fn restore(&mut self, state: State, extras: &Map<String, Value>) -> Result<()> {
        let n = state.network.n_nodes();
        if n != self.params.n_units {
            return Err(StragenError::Format(format!(
                "state: {n} centres, but the parameters make {}",
                self.params.n_units
            )));
        }
        self.run = None;
        restore_plain(&mut self.state, state, extras)
    }
}

/// A training run.
type Run = SignalRun<Trainer>;

/// Thesis 3.2.2.1 step 1: the centres at distinct random data rows, no edge.
fn start_run(params: &ChlParams, data: &Data, brute: bool) -> Result<Run> {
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
    let mut net = setup.network(brute);
    let n = data.n_rows();
    if params.n_units > n {
        return Err(StragenError::param(
            "n_units",
            params.n_units,
            &format!("at most the number of data rows ({n}): the centres are distinct rows"),
        ));
    }
    for row in distinct(&mut rng, n, params.n_units) {
        net.add_node(setup.row(row), Some(row));
    }
    let trainer = Trainer {
        eta_q: vec![0.0; setup.features.len()],
        history: History::default(),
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

/// The training loop's state and scratch space.
#[derive(Debug, Clone)]
struct Trainer {
    net: Network,
    history: History,
    eta_q: Vec<f64>,
}

impl SignalStep for Trainer {
    const NAME: &'static str = "CHL";
    const UNSTABLE: &'static str = "check the data (CHL moves no centre)";

    /// Thesis 3.2.2.1 steps 2-4.
    fn step(&mut self, xi: &[f64], _t: usize) {
        let net = &mut self.net;
        for (slot, &c) in self.eta_q.iter_mut().zip(net.eta()) {
            *slot = xi[c];
        }
        let Some(two) = net.nearest_two(&self.eta_q) else {
            return;
        };
        net.wins[two.first] += 1;
        connect_fresh(net, two.first, two.second);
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
pub(crate) mod tests {
    use super::*;
    use crate::models::gng::tests::{annulus, square};
    use crate::persist::{from_json, to_json};

    fn fit(params: ChlParams, data: &Data, t_max: usize) -> Chl {
        let mut m = Chl::new(params).unwrap();
        m.fit(data, t_max, &mut |_, _| true).unwrap();
        m
    }

    fn effector() -> Vec<String> {
        vec!["effector".into()]
    }

    fn bits(m: &dyn Model) -> Vec<u64> {
        m.nodes_raw().iter().map(|v| v.to_bits()).collect()
    }

    /// Whether `a`-`b` is an edge of the Delaunay triangulation of the 2-D
    /// points `p`: some circle through both holds no other point strictly
    /// inside. Its centres lie on the bisector `m + s n`; each other point
    /// bounds `s` from one side, and the edge is Delaunay when the bounds
    /// leave room (up to rounding).
    pub(crate) fn is_delaunay_edge(p: &[[f64; 2]], a: usize, b: usize) -> bool {
        let (pa, pb) = (p[a], p[b]);
        let m = [(pa[0] + pb[0]) / 2.0, (pa[1] + pb[1]) / 2.0];
        let n = [pa[1] - pb[1], pb[0] - pa[0]];
        let sq = |u: [f64; 2], v: [f64; 2]| (u[0] - v[0]).powi(2) + (u[1] - v[1]).powi(2);
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for (i, &q) in p.iter().enumerate() {
            if i == a || i == b {
                continue;
            }
            // |c(s) - q|^2 - |c(s) - a|^2 = c0 + s c1 must stay >= 0.
            let c0 = sq(m, q) - sq(m, pa);
            let c1 = 2.0 * (n[0] * (pa[0] - q[0]) + n[1] * (pa[1] - q[1]));
            if c1 > 0.0 {
                lo = lo.max(-c0 / c1);
            } else if c1 < 0.0 {
                hi = hi.min(-c0 / c1);
            } else if c0 < -1e-12 {
                return false;
            }
        }
        lo <= hi + 1e-9 * (1.0 + lo.abs().max(hi.abs()).min(1e9))
    }

    fn centres(m: &Chl) -> Vec<[f64; 2]> {
        m.nodes_raw().chunks(3).map(|w| [w[0], w[1]]).collect()
    }

    /// The thesis's claim (3.2.2): every CHL edge is a Delaunay edge of the
    /// centres, and the centres never move from their data rows.
    #[test]
    fn every_edge_is_a_delaunay_edge_of_the_fixed_centres() {
        for (data, n_units) in [(square(3_000, 1), 60), (annulus(3_000, 2), 80)] {
            let m = fit(
                ChlParams {
                    n_units,
                    features: effector(),
                    ..Default::default()
                },
                &data,
                20_000,
            );
            let net = m.network().unwrap();
            net.check_invariants().unwrap();
            let p = centres(&m);
            assert!(net.n_edges() > n_units, "{} edges", net.n_edges());
            for e in net.edges() {
                assert!(is_delaunay_edge(&p, e.a as usize, e.b as usize), "{e:?}");
                assert_eq!(e.age, 0);
            }
            for i in 0..net.n_nodes() {
                let row = net.origin(i).unwrap();
                assert_eq!(net.weights(i), &data.raw()[row * 3..row * 3 + 3]);
            }
            let mut rows: Vec<usize> = (0..net.n_nodes()).map(|i| net.origin(i).unwrap()).collect();
            rows.sort_unstable();
            rows.dedup();
            assert_eq!(rows.len(), n_units);
        }
        // The check itself: the diagonal of a unit square with a point
        // inside the circle through three corners is no Delaunay edge.
        let p = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.6, 0.5]];
        assert!(is_delaunay_edge(&p, 0, 1));
        assert!(!is_delaunay_edge(&p, 0, 2));
        assert!(!is_delaunay_edge(&p, 1, 3));
    }

    #[test]
    fn the_index_matches_the_naive_twin_and_partial_fit_continues() {
        let data = annulus(1_000, 3);
        let params = ChlParams {
            n_units: 70,
            features: effector(),
            history_every: 700,
            ..Default::default()
        };
        let fast = fit(params.clone(), &data, 5_000);
        let mut naive = Chl::new(params.clone()).unwrap();
        naive.fit_naive(&data, 5_000).unwrap();
        let (a, b) = (fast.network().unwrap(), naive.network().unwrap());
        assert_eq!(a.edges(), b.edges());
        assert_eq!(
            (0..a.n_nodes()).map(|i| a.wins(i)).collect::<Vec<_>>(),
            (0..b.n_nodes()).map(|i| b.wins(i)).collect::<Vec<_>>()
        );
        assert_eq!(fast.history(), naive.history());
        let mut parts = fit(params.clone(), &data, 2_000);
        parts.partial_fit(&data, 3_000, &mut |_, _| true).unwrap();
        assert_eq!(parts.network().unwrap().edges(), a.edges());
        assert_eq!(bits(&parts), bits(&fast));
        // The history grows its edges as the graph does.
        let h = fast.history();
        assert!(h.edges.windows(2).all(|w| w[0] <= w[1]));
        assert!(h.nodes.iter().all(|&n| n == 70));
    }

    #[test]
    fn same_seed_same_graph_and_files_round_trip() {
        let data = square(500, 5);
        let params = ChlParams {
            n_units: 25,
            seed: 8,
            ..Default::default()
        };
        let a = fit(params.clone(), &data, 3_000);
        let b = fit(params.clone(), &data, 3_000);
        assert_eq!(bits(&a), bits(&b));
        assert_eq!(a.network().unwrap().edges(), b.network().unwrap().edges());
        assert_eq!(a.history(), b.history());
        let c = fit(ChlParams { seed: 9, ..params }, &data, 3_000);
        assert_ne!(bits(&a), bits(&c));
        let mut back = from_json(&to_json(&a).unwrap()).unwrap();
        assert_eq!(back.kind(), "chl");
        assert_eq!(back.params_value(), a.params_value());
        assert_eq!(bits(back.as_ref()), bits(&a));
        assert_eq!(
            back.network().unwrap().edges(),
            a.network().unwrap().edges()
        );
        assert_eq!(back.history(), a.history());
        assert!(back.partial_fit(&data, 10, &mut |_, _| true).is_err());
        let text = to_json(&a)
            .unwrap()
            .replace("\"n_units\":25", "\"n_units\":26");
        assert!(matches!(from_json(&text), Err(StragenError::Format(_))));
    }

    #[test]
    fn each_bad_parameter_is_refused() {
        let d = ChlParams::default;
        let cases: Vec<(&str, ChlParams)> = vec![
            ("n_units", ChlParams { n_units: 1, ..d() }),
            (
                "n_units",
                ChlParams {
                    n_units: MAX_UNITS + 1,
                    ..d()
                },
            ),
            (
                "history_samples",
                ChlParams {
                    history_samples: 0,
                    ..d()
                },
            ),
            (
                "features",
                ChlParams {
                    features: vec![String::new()],
                    ..d()
                },
            ),
        ];
        for (name, params) in cases {
            match Chl::new(params) {
                Err(StragenError::InvalidParameter { name: got, .. }) => assert_eq!(got, name),
                other => panic!("{name}: {other:?}"),
            }
        }
        assert!(Chl::new(ChlParams { n_units: 2, ..d() }).is_ok());
        // More centres than rows: an error at fit naming n_units, untrained.
        let mut m = Chl::new(ChlParams { n_units: 51, ..d() }).unwrap();
        match m.fit(&square(50, 8), 10, &mut |_, _| true) {
            Err(StragenError::InvalidParameter { name, .. }) => assert_eq!(name, "n_units"),
            other => panic!("{other:?}"),
        }
        assert!(m.network().is_none());
        let mut m = Chl::new(ChlParams { n_units: 50, ..d() }).unwrap();
        m.fit(&square(50, 8), 10, &mut |_, _| true).unwrap();
    }
}
