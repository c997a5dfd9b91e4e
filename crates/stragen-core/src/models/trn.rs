//! Topology-Representing Networks: Neural Gas with Competitive Hebbian
//! Learning (Martinetz and Schulten 1994; thesis section 3.2.3).
//!
//! **A signal** (Martinetz and Schulten 1994, as Fritzke 1997, 5.3, writes
//! it): the units are ranked and moved as in Neural Gas ([`super::rank`],
//! the same step and the same selection as [`super::ng`]); then the two
//! nearest units of that ranking, `i_0` and `i_1` (before the move), are
//! joined by an edge of age zero (refreshed when it exists), every edge of
//! `i_0` ages by one, and the edges older than `T(t)` are removed
//! ([`super::hebbian`]). Units are never removed: a unit may end without an
//! edge.
//!
//! The reading of the thesis and papers: `docs/thesis-readings.md, reading 12`.
//!
//! **Schedules** (thesis 3.2.1.1's decay): `eps`, `lambda` and the edge
//! lifetime `T(t) = T_i (T_f / T_i)^(t / t_max)` over one run of fixed
//! length (see [`super::common::Schedule`]): `t_max`, or the first `fit`'s
//! iterations; `partial_fit` continues the same run.
//!
//! **Initialisation**: the units at random data rows, drawn with
//! replacement, as Neural Gas does; with the same seed and rates a TRN's
//! units are those of Neural Gas, bit for bit (the edges do not steer the
//! adaptation).
//!
//! **Naive twin** ([`Trn::fit_full_sort`]): the full-sort ranking.

use super::common::{
    check_common, check_groups, check_rate, check_width, restore_plain, resume, signal_model_items,
    Resumable, Schedule, Setup, SignalRun, SignalStep,
};
use super::hebbian::{age_edges, connect_fresh};
use super::rank::{GasStep, Ranking};
use super::{Data, Model, Progress, State};
use crate::graph::Network;
use crate::history_schedule::HistorySchedule;
use crate::metrics::History;
use crate::sampling::{below, rng};
use crate::{Result, StragenError};
use serde_json::{Map, Value};

/// Most units a network may have (a bound on the memory a parameter can ask for).
pub const MAX_UNITS: usize = 1 << 24;

crate::params! {
    /// The Topology-Representing Network's parameters. Build with
    /// `TrnParams { n_units: 200, ..Default::default() }` and let
    /// [`Trn::new`] validate them.
    ///
    /// The thesis runs its TRN example (Figure 12) with Neural Gas's
    /// parameters (3.2.1.2); the edge lifetimes are those of the simulation
    /// it shows (Fritzke 1997, 5.3, after Martinetz et al. 1993).
    pub struct TrnParams {
        /// Number of units n. Default 100 (Fritzke 1997, 5.3, the network of
        /// the thesis's Figure 12).
        n_units: usize = 100,
        /// Initial learning rate eps_i. Default 0.5 (thesis 3.2.1.2).
        eps_i: f64 = 0.5,
        /// Final learning rate eps_f. Default 0.005 (thesis 3.2.1.2).
        eps_f: f64 = 0.005,
        /// Initial neighbourhood range lambda_i, in ranks. Default 10 (thesis
        /// 3.2.1.2).
        lambda_i: f64 = 10.0,
        /// Final neighbourhood range lambda_f, in ranks. Default 0.01 (thesis
        /// 3.2.1.2).
        lambda_f: f64 = 0.01,
        /// Initial edge lifetime T_i, in signals won: an edge older than T(t)
        /// is removed. Default 20 (Fritzke 1997, 5.3).
        t_i ["T_i"]: f64 = 20.0,
        /// Final edge lifetime T_f. Default 200 (Fritzke 1997, 5.3).
        t_f ["T_f"]: f64 = 200.0,
        /// Length t_max of the decay schedules. `None` (the default): the
        /// iterations of the first `fit`; `partial_fit` keeps the length, and
        /// past its end the schedules hold their final values.
        t_max: Option<usize> = None,
        /// Groups the units are ranked on; their columns are joined in order.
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

impl TrnParams {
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
        check_rate("eps_i", self.eps_i)?;
        check_rate("eps_f", self.eps_f)?;
        check_width("lambda_i", self.lambda_i)?;
        check_width("lambda_f", self.lambda_f)?;
        check_width("T_i", self.t_i)?;
        check_width("T_f", self.t_f)?;
        if self.t_max == Some(0) {
            return Err(StragenError::param("t_max", 0, "at least 1, or None"));
        }
        check_common(
            None,
            self.history_every,
            self.history_samples,
            &self.history_spacing,
        )
    }
}

/// The Topology-Representing Network.
#[derive(Debug, Clone)]
pub struct Trn {
    params: TrnParams,
    state: Option<State>,
    /// The run `partial_fit` continues; `None` before `fit` and after
    /// `restore`.
    run: Option<Run>,
}

impl Trn {
    /// A model with validated parameters.
    pub fn new(params: TrnParams) -> Result<Trn> {
        params.validate()?;
        Ok(Trn {
            params,
            state: None,
            run: None,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &TrnParams {
        &self.params
    }

    fn fit_with(
        &mut self,
        data: &Data,
        t_max: usize,
        ranking: Ranking,
        progress: Progress<'_>,
    ) -> Result<()> {
        let mut run = start_run(&self.params, data, t_max, ranking)?;
        run.train(data, t_max, progress)?;
        self.state = Some(run.state());
        self.run = Some(run);
        Ok(())
    }

    /// Trains ranking every unit by a full sort: the twin the tests compare
    /// the selection against.
    pub fn fit_full_sort(&mut self, data: &Data, t_max: usize) -> Result<()> {
        self.fit_with(data, t_max, Ranking::FullSort, &mut |_, _| true)
    }
}

impl Model for Trn {
    fn kind(&self) -> &'static str {
        "trn"
    }

    signal_model_items!();

    fn fit(&mut self, data: &Data, t_max: usize, progress: Progress<'_>) -> Result<()> {
        self.fit_with(data, t_max, Ranking::Select, progress)
    }

    /// Continues the run exactly: the signal order and the schedules go on
    /// where they stopped; their length is the first `fit`'s (see
    /// [`TrnParams::t_max`]), so `fit(d, t1)` then `partial_fit(d, t2)`
    /// equals `fit(d, t1 + t2)` when `t_max` is given. The history gains a
    /// record at the end of every call.
    fn partial_fit(&mut self, data: &Data, t: usize, progress: Progress<'_>) -> Result<()> {
        if resume(&mut self.run, &mut self.state, data, t, progress)? {
            return Ok(());
        }
        self.fit(data, t, progress)
    }

    /// A saved network must have `n_units` units.
    fn restore(&mut self, state: State, extras: &Map<String, Value>) -> Result<()> {
        let n = state.network.n_nodes();
        if n != self.params.n_units {
            return Err(StragenError::Format(format!(
                "state: {n} units, but the parameters make {}",
                self.params.n_units
            )));
        }
        self.run = None;
        restore_plain(&mut self.state, state, extras)
    }
}

/// A training run.
type Run = SignalRun<Trainer>;

/// Every unit at a random data row (as Neural Gas), no edge, the schedules
/// at their start.
fn start_run(params: &TrnParams, data: &Data, t_max: usize, ranking: Ranking) -> Result<Run> {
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
    for _ in 0..params.n_units {
        let row = below(&mut rng, data.n_rows());
        net.add_node(setup.row(row), Some(row));
    }
    let trainer = Trainer {
        params: params.clone(),
        schedule: Schedule::new(params.t_max, t_max),
        gas: GasStep::new(ranking, setup.features.len(), params.n_units),
        cut: Vec::new(),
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
    params: TrnParams,
    schedule: Schedule,
    net: Network,
    history: History,
    gas: GasStep,
    cut: Vec<usize>,
}

impl SignalStep for Trainer {
    const NAME: &'static str = "TRN";
    const UNSTABLE: &'static str = "check eps_i, eps_f, lambda_i and lambda_f";

    /// Signal number `t` (1-based), `xi` in learning units.
    fn step(&mut self, xi: &[f64], t: usize) {
        let p = &self.params;
        let progress = self.schedule.progress(t);
        let eps = Schedule::decay(p.eps_i, p.eps_f, progress);
        let lambda = Schedule::decay(p.lambda_i, p.lambda_f, progress);
        let max_age = Schedule::decay(p.t_i, p.t_f, progress);
        let Some((s1, second)) = self.gas.adapt(&mut self.net, xi, eps, lambda) else {
            return;
        };
        self.net.wins[s1] += 1;
        if let Some(s2) = second {
            connect_fresh(&mut self.net, s1, s2);
        }
        age_edges(&mut self.net, s1, max_age, &mut self.cut);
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
mod tests {
    use super::*;
    use crate::models::gng::tests::{annulus, square};
    use crate::models::ng::{NeuralGas, NeuralGasParams};
    use crate::persist::{from_json, to_json};

    fn fit(params: TrnParams, data: &Data, t_max: usize) -> Trn {
        let mut m = Trn::new(params).unwrap();
        m.fit(data, t_max, &mut |_, _| true).unwrap();
        m
    }

    fn effector() -> Vec<String> {
        vec!["effector".into()]
    }

    fn bits(m: &dyn Model) -> Vec<u64> {
        m.nodes_raw().iter().map(|v| v.to_bits()).collect()
    }

    /// Thesis Figure 12: on a ring the units are Neural Gas's and the edges
    /// join neighbours along the ring, none across the hole.
    #[test]
    fn the_units_are_neural_gas_and_the_edges_follow_the_ring() {
        let data = annulus(2_000, 3);
        let trn = fit(
            TrnParams {
                features: effector(),
                ..Default::default()
            },
            &data,
            40_000,
        );
        let mut ng = NeuralGas::new(NeuralGasParams {
            features: effector(),
            ..Default::default()
        })
        .unwrap();
        ng.fit(&data, 40_000, &mut |_, _| true).unwrap();
        assert_eq!(bits(&trn), bits(&ng));
        let net = trn.network().unwrap();
        net.check_invariants().unwrap();
        assert!(net.n_edges() > 150, "{} edges", net.n_edges());
        for e in net.edges() {
            let (p, q) = (net.weights(e.a as usize), net.weights(e.b as usize));
            let mid = ((p[0] + q[0]).powi(2) + (p[1] + q[1]).powi(2)).sqrt() / 2.0;
            assert!(mid > 0.9, "edge {e:?} crosses the hole");
            // Edges live at most T_f signals won without a refresh.
            assert!(e.age <= 200, "{e:?}");
        }
        let h = trn.history();
        assert!(h.validation_error[0] > 1.5 * *h.validation_error.last().unwrap());
    }

    #[test]
    fn short_lifetimes_remove_edges() {
        let data = square(1_000, 1);
        let params = |t: f64| TrnParams {
            n_units: 40,
            t_i: t,
            t_f: t,
            history_every: 0,
            ..Default::default()
        };
        let long = fit(params(1e9), &data, 6_000);
        let short = fit(params(1.5), &data, 6_000);
        let (l, s) = (long.network().unwrap(), short.network().unwrap());
        assert!(
            s.n_edges() < l.n_edges(),
            "{} vs {}",
            s.n_edges(),
            l.n_edges()
        );
        assert!(s.edges().iter().all(|e| e.age <= 1));
        assert_eq!(bits(&long), bits(&short));
    }

    #[test]
    fn selection_matches_the_full_sort_twin_and_partial_fit_continues() {
        let data = annulus(800, 2);
        let params = TrnParams {
            n_units: 120,
            t_max: Some(5_000),
            features: effector(),
            history_every: 900,
            ..Default::default()
        };
        let fast = fit(params.clone(), &data, 5_000);
        let mut naive = Trn::new(params.clone()).unwrap();
        naive.fit_full_sort(&data, 5_000).unwrap();
        assert_eq!(bits(&fast), bits(&naive));
        assert_eq!(
            fast.network().unwrap().edges(),
            naive.network().unwrap().edges()
        );
        assert_eq!(fast.history(), naive.history());
        let mut parts = fit(params.clone(), &data, 1_500);
        parts.partial_fit(&data, 2_000, &mut |_, _| true).unwrap();
        parts.partial_fit(&data, 1_500, &mut |_, _| true).unwrap();
        assert_eq!(bits(&parts), bits(&fast));
        assert_eq!(
            parts.network().unwrap().edges(),
            fast.network().unwrap().edges()
        );
        // Without t_max the first fit fixes the length.
        let mut free = fit(
            TrnParams {
                t_max: None,
                ..params.clone()
            },
            &data,
            1_500,
        );
        free.partial_fit(&data, 3_500, &mut |_, _| true).unwrap();
        let fixed = fit(
            TrnParams {
                t_max: Some(1_500),
                ..params
            },
            &data,
            5_000,
        );
        assert_eq!(bits(&free), bits(&fixed));
        assert_ne!(bits(&free), bits(&fast));
    }

    #[test]
    fn same_seed_same_network_and_files_round_trip() {
        let data = annulus(500, 5);
        let params = TrnParams {
            n_units: 25,
            seed: 8,
            ..Default::default()
        };
        let a = fit(params.clone(), &data, 3_000);
        let b = fit(params.clone(), &data, 3_000);
        assert_eq!(bits(&a), bits(&b));
        assert_eq!(a.network().unwrap().edges(), b.network().unwrap().edges());
        assert_eq!(a.history(), b.history());
        let c = fit(TrnParams { seed: 9, ..params }, &data, 3_000);
        assert_ne!(bits(&a), bits(&c));
        let mut back = from_json(&to_json(&a).unwrap()).unwrap();
        assert_eq!(back.kind(), "trn");
        assert_eq!(back.params_value(), a.params_value());
        assert_eq!(back.params_value()["T_i"], 20.0);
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
        let d = TrnParams::default;
        let cases: Vec<(&str, TrnParams)> = vec![
            ("n_units", TrnParams { n_units: 1, ..d() }),
            ("eps_i", TrnParams { eps_i: 0.0, ..d() }),
            ("eps_f", TrnParams { eps_f: 1.5, ..d() }),
            (
                "lambda_i",
                TrnParams {
                    lambda_i: -1.0,
                    ..d()
                },
            ),
            (
                "lambda_f",
                TrnParams {
                    lambda_f: f64::NAN,
                    ..d()
                },
            ),
            ("T_i", TrnParams { t_i: 0.0, ..d() }),
            (
                "T_f",
                TrnParams {
                    t_f: f64::INFINITY,
                    ..d()
                },
            ),
            (
                "t_max",
                TrnParams {
                    t_max: Some(0),
                    ..d()
                },
            ),
            (
                "history_samples",
                TrnParams {
                    history_samples: 0,
                    ..d()
                },
            ),
        ];
        for (name, params) in cases {
            match Trn::new(params) {
                Err(StragenError::InvalidParameter { name: got, .. }) => assert_eq!(got, name),
                other => panic!("{name}: {other:?}"),
            }
        }
        assert!(Trn::new(TrnParams { t_i: 0.5, ..d() }).is_ok());
    }
}
