//! Neural Gas (Martinetz and Schulten 1991; Martinetz, Berkovich and
//! Schulten 1993; thesis section 3.2.1).
//!
//! **A signal** (thesis 3.2.1.1 steps 2-4): the units are ranked by their
//! distance to the sample on the feature columns, `k = 0` for the nearest
//! (ties go to the lower id), and unit `i_k` moves its whole weight vector
//! by `eps(t) exp(-k / lambda(t)) (xi - w)`, with
//! `eps(t) = eps_i (eps_f / eps_i)^(t / t_max)` and likewise `lambda(t)`.
//! Neural Gas has no edges: the map is its units.
//!
//! **Partial order by selection** ([`super::rank`], shared with TRN): a
//! factor `exp(-k / lambda)` below [`CUTOFF`] is not applied, so only the
//! `K = floor(lambda ln 1e12) + 2` nearest units need their rank, found by
//! selection (O(n) on average) and a sort of those K. With the thesis's
//! `lambda_i = 10`, K is 278 at the start of a run and falls to 2 as lambda
//! decays. The naive twin ([`NeuralGas::fit_full_sort`]) sorts every unit;
//! the two build the same map bit for bit.
//!
//! **Initialisation** (step 1): the units at random data rows, drawn with
//! replacement.
//!
//! **Schedule length** (see [`super::common::Schedule`]): `t_max`, or the
//! first `fit`'s iterations; `partial_fit` continues the same run.

use super::common::{
    check_common, check_groups, check_rate, check_width, restore_plain, resume, signal_model_items,
    Resumable, Schedule, Setup, SignalRun, SignalStep,
};
pub use super::rank::{ranks_needed, select_nearest, CUTOFF};

use super::rank::{GasStep, Ranking};
use super::{Data, Model, Progress, State};
use crate::graph::Network;
use crate::history_schedule::HistorySchedule;
use crate::metrics::History;
use crate::sampling::{below, rng};
use crate::{Result, StragenError};
use serde_json::{Map, Value};

/// Most units a gas may have (a bound on the memory a parameter can ask for).
pub const MAX_UNITS: usize = 1 << 24;

crate::params! {
    /// Neural Gas's parameters. Build with
    /// `NeuralGasParams { n_units: 500, ..Default::default() }` and let
    /// [`NeuralGas::new`] validate them.
    ///
    /// The rates are the thesis's (3.2.1.2), which follow Martinetz, Berkovich
    /// and Schulten (1993); its example runs 40000 signals.
    pub struct NeuralGasParams {
        /// Number of units n. Default 100 (the thesis gives none; 100 is the
        /// size of its SOM example, 3.1.2, so the two compare at equal size).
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
        /// Length t_max of the decay schedule. `None` (the default): the
        /// iterations of the first `fit`; `partial_fit` keeps the length, and
        /// past its end the rates hold their final values.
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

impl NeuralGasParams {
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

/// The Neural Gas model.
#[derive(Debug, Clone)]
pub struct NeuralGas {
    params: NeuralGasParams,
    state: Option<State>,
    /// The run `partial_fit` continues; `None` before `fit` and after
    /// `restore`.
    run: Option<Run>,
}

impl NeuralGas {
    /// A model with validated parameters.
    pub fn new(params: NeuralGasParams) -> Result<NeuralGas> {
        params.validate()?;
        Ok(NeuralGas {
            params,
            state: None,
            run: None,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &NeuralGasParams {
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

    /// Trains ranking every unit by a full sort: the twin the tests (and
    /// `benches/ng.rs`) compare the selection against.
    pub fn fit_full_sort(&mut self, data: &Data, t_max: usize) -> Result<()> {
        self.fit_with(data, t_max, Ranking::FullSort, &mut |_, _| true)
    }
}

impl Model for NeuralGas {
    fn kind(&self) -> &'static str {
        "neural_gas"
    }

    signal_model_items!();

    fn fit(&mut self, data: &Data, t_max: usize, progress: Progress<'_>) -> Result<()> {
        self.fit_with(data, t_max, Ranking::Select, progress)
    }

    /// Continues the run exactly: the signal order and the schedule go on
    /// where they stopped; the schedule's length is the first `fit`'s (see
    /// [`NeuralGasParams::t_max`]), so `fit(d, t1)` then `partial_fit(d, t2)`
    /// equals `fit(d, t1 + t2)` when `t_max` is given. The history gains a
    /// record at the end of every call.
    fn partial_fit(&mut self, data: &Data, t: usize, progress: Progress<'_>) -> Result<()> {
        if resume(&mut self.run, &mut self.state, data, t, progress)? {
            return Ok(());
        }
        self.fit(data, t, progress)
    }

    /// A saved gas must have `n_units` units and no edge.
    fn restore(&mut self, state: State, extras: &Map<String, Value>) -> Result<()> {
        let (n, m) = (state.network.n_nodes(), state.network.n_edges());
        if n != self.params.n_units || m != 0 {
            return Err(StragenError::Format(format!(
                "state: {n} units and {m} edges, but the parameters make {} units and no edge",
                self.params.n_units
            )));
        }
        self.run = None;
        restore_plain(&mut self.state, state, extras)
    }
}

/// A training run.
type Run = SignalRun<Trainer>;

/// Thesis 3.2.1.1 step 1: every unit at a random data row, the schedule at
/// its start.
fn start_run(params: &NeuralGasParams, data: &Data, t_max: usize, ranking: Ranking) -> Result<Run> {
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
    params: NeuralGasParams,
    schedule: Schedule,
    net: Network,
    history: History,
    gas: GasStep,
}

impl Trainer {
    /// Signal number `t` (1-based), `xi` in learning units: thesis 3.2.1.1
    /// steps 2-4.
    fn step(&mut self, xi: &[f64], t: usize) {
        let p = &self.params;
        let progress = self.schedule.progress(t);
        let eps = Schedule::decay(p.eps_i, p.eps_f, progress);
        let lambda = Schedule::decay(p.lambda_i, p.lambda_f, progress);
        if let Some((winner, _)) = self.gas.adapt(&mut self.net, xi, eps, lambda) {
            self.net.wins[winner] += 1;
        }
    }
}

impl SignalStep for Trainer {
    const NAME: &'static str = "Neural Gas";
    const UNSTABLE: &'static str = "check eps_i, eps_f, lambda_i and lambda_f";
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::gng::tests::{annulus, square};
    use crate::models::som::{Som, SomParams};
    use crate::persist::{from_json, to_json};

    fn fit(params: NeuralGasParams, data: &Data, t_max: usize) -> NeuralGas {
        let mut m = NeuralGas::new(params).unwrap();
        m.fit(data, t_max, &mut |_, _| true).unwrap();
        m
    }

    fn effector() -> Vec<String> {
        vec!["effector".into()]
    }

    fn bits(m: &dyn Model) -> Vec<u64> {
        m.nodes_raw().iter().map(|v| v.to_bits()).collect()
    }

    /// Mean distance from every data row to its nearest unit, on (x, y).
    fn quantisation_error(m: &dyn Model, data: &Data) -> f64 {
        let nodes = m.nodes_raw();
        let n = data.n_rows() as f64;
        data.raw()
            .chunks(3)
            .map(|x| {
                nodes
                    .chunks(3)
                    .map(|w| ((w[0] - x[0]).powi(2) + (w[1] - x[1]).powi(2)).sqrt())
                    .fold(f64::INFINITY, f64::min)
            })
            .sum::<f64>()
            / n
    }

    #[test]
    fn selection_matches_the_full_sort_twin() {
        let data = annulus(1_000, 2);
        for (n_units, lambda_i, lambda_f) in [(100, 10.0, 0.01), (400, 10.0, 0.01), (50, 3.0, 2.0)]
        {
            let params = NeuralGasParams {
                n_units,
                lambda_i,
                lambda_f,
                features: effector(),
                history_every: 900,
                ..Default::default()
            };
            let fast = fit(params.clone(), &data, 4_000);
            let mut naive = NeuralGas::new(params).unwrap();
            naive.fit_full_sort(&data, 4_000).unwrap();
            assert_eq!(bits(&fast), bits(&naive));
            let wins = |m: &NeuralGas| {
                let net = m.network().unwrap();
                (0..net.n_nodes()).map(|i| net.wins(i)).collect::<Vec<_>>()
            };
            assert_eq!(wins(&fast), wins(&naive));
            assert_eq!(fast.history(), naive.history());
        }
    }

    #[test]
    fn learns_a_ring_and_beats_a_som_of_equal_size() {
        let data = annulus(2_000, 3);
        let ng = fit(
            NeuralGasParams {
                features: effector(),
                ..Default::default()
            },
            &data,
            40_000,
        );
        for w in ng.nodes_raw().chunks(3) {
            let r = (w[0] * w[0] + w[1] * w[1]).sqrt();
            assert!((0.9..=2.1).contains(&r), "unit at radius {r}");
        }
        let h = ng.history();
        assert!(h.validation_error[0] > 1.5 * *h.validation_error.last().unwrap());
        assert!(h.edges.iter().all(|&e| e == 0));
        let mut som = Som::new(SomParams {
            features: effector(),
            ..Default::default()
        })
        .unwrap();
        som.fit(&data, 40_000, &mut |_, _| true).unwrap();
        let (q_ng, q_som) = (
            quantisation_error(&ng, &data),
            quantisation_error(&som, &data),
        );
        assert!(q_ng < q_som, "NG {q_ng} vs SOM {q_som}");
    }

    #[test]
    fn partial_fit_continues_a_run_of_fixed_length() {
        let data = square(600, 4);
        let params = NeuralGasParams {
            n_units: 30,
            t_max: Some(8_000),
            history_every: 0,
            ..Default::default()
        };
        let whole = fit(params.clone(), &data, 8_000);
        let mut parts = fit(params.clone(), &data, 2_500);
        parts.partial_fit(&data, 3_000, &mut |_, _| true).unwrap();
        parts.partial_fit(&data, 2_500, &mut |_, _| true).unwrap();
        assert_eq!(bits(&whole), bits(&parts));
        // Without t_max the first fit fixes the length.
        let mut free = fit(
            NeuralGasParams {
                t_max: None,
                ..params.clone()
            },
            &data,
            2_500,
        );
        free.partial_fit(&data, 5_500, &mut |_, _| true).unwrap();
        let fixed = fit(
            NeuralGasParams {
                t_max: Some(2_500),
                ..params
            },
            &data,
            8_000,
        );
        assert_eq!(bits(&free), bits(&fixed));
        assert_ne!(bits(&free), bits(&whole));
    }

    #[test]
    fn same_seed_same_gas_and_files_round_trip() {
        let data = annulus(500, 5);
        let params = NeuralGasParams {
            n_units: 25,
            seed: 8,
            ..Default::default()
        };
        let a = fit(params.clone(), &data, 3_000);
        let b = fit(params.clone(), &data, 3_000);
        assert_eq!(bits(&a), bits(&b));
        assert_eq!(a.history(), b.history());
        let c = fit(NeuralGasParams { seed: 9, ..params }, &data, 3_000);
        assert_ne!(bits(&a), bits(&c));
        let mut back = from_json(&to_json(&a).unwrap()).unwrap();
        assert_eq!(back.kind(), "neural_gas");
        assert_eq!(back.params_value(), a.params_value());
        assert_eq!(bits(back.as_ref()), bits(&a));
        assert_eq!(back.history(), a.history());
        assert!(back.partial_fit(&data, 10, &mut |_, _| true).is_err());
        let text = to_json(&a)
            .unwrap()
            .replace("\"n_units\":25", "\"n_units\":26");
        assert!(matches!(from_json(&text), Err(StragenError::Format(_))));
    }

    #[test]
    fn each_bad_parameter_is_refused() {
        let d = NeuralGasParams::default;
        let cases: Vec<(&str, NeuralGasParams)> = vec![
            ("n_units", NeuralGasParams { n_units: 1, ..d() }),
            (
                "n_units",
                NeuralGasParams {
                    n_units: MAX_UNITS + 1,
                    ..d()
                },
            ),
            ("eps_i", NeuralGasParams { eps_i: 0.0, ..d() }),
            ("eps_f", NeuralGasParams { eps_f: 1.01, ..d() }),
            (
                "lambda_i",
                NeuralGasParams {
                    lambda_i: -1.0,
                    ..d()
                },
            ),
            (
                "lambda_f",
                NeuralGasParams {
                    lambda_f: f64::NAN,
                    ..d()
                },
            ),
            (
                "t_max",
                NeuralGasParams {
                    t_max: Some(0),
                    ..d()
                },
            ),
            (
                "history_samples",
                NeuralGasParams {
                    history_samples: 0,
                    ..d()
                },
            ),
            (
                "validation_group",
                NeuralGasParams {
                    validation_group: Some(String::new()),
                    ..d()
                },
            ),
        ];
        for (name, params) in cases {
            match NeuralGas::new(params) {
                Err(StragenError::InvalidParameter { name: got, .. }) => assert_eq!(got, name),
                other => panic!("{name}: {other:?}"),
            }
        }
        assert!(NeuralGas::new(NeuralGasParams { n_units: 2, ..d() }).is_ok());
    }
}
