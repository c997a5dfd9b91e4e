//! The Self-Organizing Map (Kohonen 1982, 1990; thesis section 3.1).
//!
//! **Lattice.** `width x height` units on a fixed rectangular grid
//! (`height = 1`: a 1-D chain); unit `r * width + c` sits at row `r`,
//! column `c`. The grid's 4-neighbourhood is the network's edges, made at
//! the start and never changed (the map does not grow; edges do not age).
//!
//! **A signal** (thesis 3.1.1 steps 3-7): the winner `s` is the unit nearest
//! the sample on the feature columns; every unit `r` moves the whole weight
//! vector by `eps(t) h_rs(t) (xi - w_r)` with the Gaussian neighbourhood
//! `h_rs = exp(-d(r, s)^2 / (2 sigma(t)^2))`, `d` the grid's Manhattan
//! distance (Ritter, Martinetz and Schulten 1991, as Fritzke 1997, section
//! 6.1, writes it). The thesis names a Gaussian neighbourhood that shrinks
//! (step 7) and a learning rate, and gives the shape of the decay only for
//! Neural Gas (3.2.1.1); the SOM takes that same exponential decay for both,
//! `eps(t) = eps_i (eps_f / eps_i)^(t / t_max)` and likewise `sigma(t)`, as
//! Fritzke (1997) and DemoGNG do for the map of the thesis's Figure 8.
//!
//! **Truncation.** Units whose factor `h` is below [`CUTOFF`] are not moved
//! (a move of less than 1e-12 of the way). They lie outside a diamond of grid
//! radius `sigma sqrt(2 ln 1e12)` around the winner, so a signal visits only
//! that diamond: O(sigma^2) units, not the whole map, once sigma has
//! shrunk. The naive twin ([`Som::fit_naive`]) finds the winner by a full
//! scan and visits every unit, testing the same factor; the two build the
//! same map bit for bit.
//!
//! **Schedule length** (see [`super::common::Schedule`]): `t_max`, or the
//! first `fit`'s iterations; `partial_fit` continues the same run.

use super::common::{
    check_common, check_groups, check_rate, check_width, restore_plain, resume, signal_model_items,
    Resumable, Schedule, Setup, SignalRun, SignalStep,
};
use super::{Data, Model, Progress, State};
use crate::graph::Network;
use crate::history_schedule::HistorySchedule;
use crate::metrics::History;
use crate::sampling::{below, rng};
use crate::{Result, StragenError};
use serde_json::{Map, Value};

/// Neighbourhood factors below this are not applied (a move of less than
/// 1e-12 of the way; the same cutoff as Neural Gas's).
pub const CUTOFF: f64 = 1e-12;

/// Most units a map may have (a bound on the memory a parameter can ask for).
pub const MAX_UNITS: usize = 1 << 24;

crate::params! {
    /// The SOM's parameters. Build with `SomParams { width: 20, ..Default::default() }`
    /// and let [`Som::new`] validate them.
    ///
    /// The thesis gives no values for the SOM; the defaults are those of its
    /// Figure 8 (a 10 x 10 map, thesis 3.1.2) and of the simulations that
    /// figure comes from (Fritzke 1997, section 6.1: eps 0.5 to 0.005,
    /// sigma 3 to 0.1, 40000 signals), the same as Neural Gas's rates
    /// (thesis 3.2.1.2).
    pub struct SomParams {
        /// Units along a grid row. Default 10 (thesis 3.1.2: a rectangular map
        /// of 100 units).
        width: usize = 10,
        /// Grid rows; 1 makes a 1-D chain. Default 10 (thesis 3.1.2).
        height: usize = 10,
        /// Initial learning rate eps_i. Default 0.5 (Fritzke 1997, 6.1).
        eps_i: f64 = 0.5,
        /// Final learning rate eps_f. Default 0.005 (Fritzke 1997, 6.1).
        eps_f: f64 = 0.005,
        /// Initial neighbourhood width sigma_i, in grid steps. Default 3
        /// (Fritzke 1997, 6.1).
        sigma_i: f64 = 3.0,
        /// Final neighbourhood width sigma_f, in grid steps. Default 0.1
        /// (Fritzke 1997, 6.1).
        sigma_f: f64 = 0.1,
        /// Length t_max of the decay schedule. `None` (the default): the
        /// iterations of the first `fit`; `partial_fit` keeps the length, and
        /// past its end the rates hold their final values.
        t_max: Option<usize> = None,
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

impl SomParams {
    /// Checks every parameter's range.
    pub fn validate(&self) -> Result<()> {
        check_groups(&self.features, self.validation_group.as_deref())?;
        for (name, v) in [("width", self.width), ("height", self.height)] {
            if v < 1 {
                return Err(StragenError::param(name, v, "at least 1"));
            }
        }
        match self.width.checked_mul(self.height) {
            Some(n) if (2..=MAX_UNITS).contains(&n) => {}
            _ => {
                return Err(StragenError::param(
                    "width",
                    format!("{} (x height {})", self.width, self.height),
                    &format!("width * height between 2 and {MAX_UNITS} units"),
                ))
            }
        }
        check_rate("eps_i", self.eps_i)?;
        check_rate("eps_f", self.eps_f)?;
        check_width("sigma_i", self.sigma_i)?;
        check_width("sigma_f", self.sigma_f)?;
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

    /// Number of units, `width * height`.
    pub fn n_units(&self) -> usize {
        self.width * self.height
    }
}

/// How a signal's units are visited.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Visit {
    /// The diamond around the winner where factors reach the cutoff.
    Diamond,
    /// Every unit, the winner by a full scan (the naive twin).
    All,
}

/// The Self-Organizing Map.
#[derive(Debug, Clone)]
pub struct Som {
    params: SomParams,
    state: Option<State>,
    /// The run `partial_fit` continues; `None` before `fit` and after
    /// `restore`.
    run: Option<Run>,
}

impl Som {
    /// A model with validated parameters.
    pub fn new(params: SomParams) -> Result<Som> {
        params.validate()?;
        Ok(Som {
            params,
            state: None,
            run: None,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &SomParams {
        &self.params
    }

    fn fit_with(
        &mut self,
        data: &Data,
        t_max: usize,
        visit: Visit,
        progress: Progress<'_>,
    ) -> Result<()> {
        let mut run = start_run(&self.params, data, t_max, visit)?;
        run.train(data, t_max, progress)?;
        self.state = Some(run.state());
        self.run = Some(run);
        Ok(())
    }

    /// Trains visiting every unit, the winner by a full scan: the twin the
    /// tests compare the diamond against.
    pub fn fit_naive(&mut self, data: &Data, t_max: usize) -> Result<()> {
        self.fit_with(data, t_max, Visit::All, &mut |_, _| true)
    }
}

impl Model for Som {
    fn kind(&self) -> &'static str {
        "som"
    }

    signal_model_items!();

    fn fit(&mut self, data: &Data, t_max: usize, progress: Progress<'_>) -> Result<()> {
        self.fit_with(data, t_max, Visit::Diamond, progress)
    }

    /// Continues the run exactly: the signal order and the schedule go on
    /// where they stopped; the schedule's length is the first `fit`'s (see
    /// [`SomParams::t_max`]), so `fit(d, t1)` then `partial_fit(d, t2)`
    /// equals `fit(d, t1 + t2)` when `t_max` is given. The history gains a
    /// record at the end of every call.
    fn partial_fit(&mut self, data: &Data, t: usize, progress: Progress<'_>) -> Result<()> {
        if resume(&mut self.run, &mut self.state, data, t, progress)? {
            return Ok(());
        }
        self.fit(data, t, progress)
    }

    /// A saved map must have the grid's number of units.
    fn restore(&mut self, state: State, extras: &Map<String, Value>) -> Result<()> {
        let n = state.network.n_nodes();
        if n != self.params.n_units() {
            return Err(StragenError::Format(format!(
                "state: {n} units, but the parameters make a {} x {} grid",
                self.params.width, self.params.height
            )));
        }
        self.run = None;
        restore_plain(&mut self.state, state, extras)
    }
}

/// A training run.
type Run = SignalRun<Trainer>;

/// Thesis 3.1.1 steps 1-2: every unit at a random data row (drawn with
/// replacement), the grid's edges, the schedule at its start.
fn start_run(params: &SomParams, data: &Data, t_max: usize, visit: Visit) -> Result<Run> {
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
    let mut net = setup.network(visit == Visit::All);
    for _ in 0..params.n_units() {
        let row = below(&mut rng, data.n_rows());
        net.add_node(setup.row(row), Some(row));
    }
    let (w, h) = (params.width, params.height);
    for r in 0..h {
        for c in 0..w {
            let i = r * w + c;
            if c + 1 < w {
                net.connect(i, i + 1);
            }
            if r + 1 < h {
                net.connect(i, i + w);
            }
        }
    }
    let trainer = Trainer {
        params: params.clone(),
        schedule: Schedule::new(params.t_max, t_max),
        visit,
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

/// The Gaussian neighbourhood factor at grid distance `d`.
#[inline]
fn factor(d: usize, two_sigma_sq: f64) -> f64 {
    (-((d * d) as f64) / two_sigma_sq).exp()
}

/// The training loop's state and scratch space.
#[derive(Debug, Clone)]
struct Trainer {
    params: SomParams,
    schedule: Schedule,
    visit: Visit,
    net: Network,
    history: History,
    eta_q: Vec<f64>,
}

impl Trainer {
    /// Signal number `t` (1-based), `xi` in learning units: thesis 3.1.1
    /// steps 3-7.
    fn step(&mut self, xi: &[f64], t: usize) {
        let p = &self.params;
        let net = &mut self.net;
        for (slot, &c) in self.eta_q.iter_mut().zip(net.eta()) {
            *slot = xi[c];
        }
        let Some((s, _)) = net.nearest(&self.eta_q) else {
            return;
        };
        net.wins[s] += 1;
        let progress = self.schedule.progress(t);
        let eps = Schedule::decay(p.eps_i, p.eps_f, progress);
        let sigma = Schedule::decay(p.sigma_i, p.sigma_f, progress);
        let two_sigma_sq = 2.0 * sigma * sigma;
        let (w, h) = (p.width, p.height);
        let (sr, sc) = (s / w, s % w);
        let adapt = |net: &mut Network, r: usize, c: usize| {
            let f = factor(r.abs_diff(sr) + c.abs_diff(sc), two_sigma_sq);
            if f >= CUTOFF {
                net.move_toward(r * w + c, xi, eps * f);
            }
        };
        match self.visit {
            Visit::Diamond => {
                // exp(-d^2 / 2 sigma^2) >= CUTOFF needs d <= sigma sqrt(2 ln(1 / CUTOFF));
                // one step more guards the rounding, `adapt` tests each unit.
                let reach = (sigma * (2.0 * (1.0 / CUTOFF).ln()).sqrt()).ceil() + 1.0;
                let reach = if reach < (w + h) as f64 {
                    reach as usize
                } else {
                    w + h
                };
                for r in sr.saturating_sub(reach)..=(sr.saturating_add(reach)).min(h - 1) {
                    let left = reach - r.abs_diff(sr);
                    for c in sc.saturating_sub(left)..=(sc.saturating_add(left)).min(w - 1) {
                        adapt(net, r, c);
                    }
                }
            }
            Visit::All => {
                for r in 0..h {
                    for c in 0..w {
                        adapt(net, r, c);
                    }
                }
            }
        }
    }
}

impl SignalStep for Trainer {
    const NAME: &'static str = "SOM";
    const UNSTABLE: &'static str = "check eps_i, eps_f, sigma_i and sigma_f";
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
    use crate::persist::{from_json, to_json};

    fn fit(params: SomParams, data: &Data, t_max: usize) -> Som {
        let mut m = Som::new(params).unwrap();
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
    fn quantisation_error(m: &Som, data: &Data) -> f64 {
        let nodes = m.nodes_raw();
        let rows = data.raw().chunks(3);
        let n = data.n_rows() as f64;
        rows.map(|x| {
            nodes
                .chunks(3)
                .map(|w| ((w[0] - x[0]).powi(2) + (w[1] - x[1]).powi(2)).sqrt())
                .fold(f64::INFINITY, f64::min)
        })
        .sum::<f64>()
            / n
    }

    #[test]
    fn the_grid_is_the_edges() {
        let data = square(300, 1);
        for (w, h, edges) in [(10, 10, 180), (20, 1, 19), (1, 5, 4), (4, 3, 17)] {
            let m = fit(
                SomParams {
                    width: w,
                    height: h,
                    ..Default::default()
                },
                &data,
                500,
            );
            let net = m.network().unwrap();
            net.check_invariants().unwrap();
            assert_eq!((net.n_nodes(), net.n_edges()), (w * h, edges));
            for e in net.edges() {
                let (a, b) = (e.a as usize, e.b as usize);
                let (ra, ca, rb, cb) = (a / w, a % w, b / w, b % w);
                assert_eq!(ra.abs_diff(rb) + ca.abs_diff(cb), 1, "{a}-{b}");
                assert_eq!(e.age, 0);
            }
        }
    }

    /// Kohonen's classic result: a 10 x 10 map started at random samples
    /// unfolds over a uniform square: neighbours end close, every unit is
    /// near its share of the data, and no grid edge spans the square.
    #[test]
    fn a_grid_unfolds_over_a_square() {
        let data = square(2000, 2);
        let m = fit(
            SomParams {
                features: effector(),
                ..Default::default()
            },
            &data,
            40_000,
        );
        let net = m.network().unwrap();
        let len = |a: usize, b: usize| {
            let (p, q) = (net.weights(a), net.weights(b));
            ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt()
        };
        let longest = net
            .edges()
            .iter()
            .map(|e| len(e.a as usize, e.b as usize))
            .fold(0.0, f64::max);
        // Cells of a 10 x 10 grid over the unit square have side 0.1.
        assert!(longest < 0.25, "longest grid edge {longest}");
        let qe = quantisation_error(&m, &data);
        // The mean distance to the centre of a 0.1-square cell is 0.038.
        assert!(qe < 0.06, "quantisation error {qe}");
        // The map started tangled: the first record's error is larger.
        let h = m.history();
        assert!(h.validation_error[0] > *h.validation_error.last().unwrap());
        assert_eq!(h.iteration.len(), 13);
        assert!(h.edges.iter().all(|&e| e == 180));
    }

    #[test]
    fn a_chain_follows_a_ring() {
        let data = annulus(2000, 3);
        let m = fit(
            SomParams {
                width: 30,
                height: 1,
                features: effector(),
                ..Default::default()
            },
            &data,
            20_000,
        );
        // Every unit ends on the annulus 1 <= r <= 2 (give or take).
        for w in m.nodes_raw().chunks(3) {
            let r = (w[0] * w[0] + w[1] * w[1]).sqrt();
            assert!((0.8..=2.2).contains(&r), "unit at radius {r}");
        }
        assert!(quantisation_error(&m, &data) < 0.35);
    }

    #[test]
    fn the_diamond_matches_the_naive_twin() {
        let data = annulus(800, 4);
        for (w, h, sigma_i, sigma_f) in [(10, 10, 3.0, 0.1), (7, 1, 50.0, 0.5), (3, 9, 1e3, 1e-3)] {
            let params = SomParams {
                width: w,
                height: h,
                sigma_i,
                sigma_f,
                history_every: 700,
                ..Default::default()
            };
            let fast = fit(params.clone(), &data, 5_000);
            let mut naive = Som::new(params).unwrap();
            naive.fit_naive(&data, 5_000).unwrap();
            assert_eq!(bits(&fast), bits(&naive));
            let (a, b) = (fast.network().unwrap(), naive.network().unwrap());
            assert_eq!(
                (0..a.n_nodes()).map(|i| a.wins(i)).collect::<Vec<_>>(),
                (0..b.n_nodes()).map(|i| b.wins(i)).collect::<Vec<_>>()
            );
            assert_eq!(fast.history(), naive.history());
        }
    }

    #[test]
    fn the_schedule_decays_from_initial_to_final_and_holds() {
        let s = Schedule::new(None, 100);
        assert_eq!(s.progress(1), 0.0);
        assert_eq!(s.progress(51), 0.5);
        assert_eq!(s.progress(101), 1.0);
        assert_eq!(s.progress(10_000), 1.0);
        assert_eq!(Schedule::new(Some(8), 100).progress(3), 0.25);
        assert_eq!(Schedule::new(Some(8), 100).progress(9), 1.0);
        assert_eq!(Schedule::decay(0.5, 0.005, 0.0), 0.5);
        assert!((Schedule::decay(0.5, 0.005, 1.0) - 0.005).abs() < 1e-15);
        assert!((Schedule::decay(3.0, 0.1, 0.5) - (0.3f64).sqrt()).abs() < 1e-12);
        assert_eq!(Schedule::new(None, 0).progress(1), 1.0);
    }

    #[test]
    fn partial_fit_continues_a_run_of_fixed_length() {
        let data = annulus(600, 5);
        let params = SomParams {
            width: 6,
            height: 5,
            t_max: Some(9_000),
            history_every: 1_000,
            ..Default::default()
        };
        let whole = fit(params.clone(), &data, 9_000);
        let mut parts = fit(params.clone(), &data, 3_500);
        parts.partial_fit(&data, 5_500, &mut |_, _| true).unwrap();
        assert_eq!(bits(&whole), bits(&parts));
        assert_eq!(whole.history(), &{
            // The split run records once more, at the end of its first call.
            let mut h = parts.history().clone();
            let i = h.iteration.iter().position(|&t| t == 3_500).unwrap();
            for v in [&mut h.iteration, &mut h.nodes, &mut h.edges] {
                v.remove(i);
            }
            h.validation_error.remove(i);
            h.validation_error_winner.remove(i);
            h
        });
        // Without t_max the first fit fixes the length: 3500 signals, then
        // the final rates, as a run of t_max = 3500 would.
        let free = SomParams {
            t_max: None,
            ..params.clone()
        };
        let mut a = fit(free, &data, 3_500);
        a.partial_fit(&data, 5_500, &mut |_, _| true).unwrap();
        let b = fit(
            SomParams {
                t_max: Some(3_500),
                ..params
            },
            &data,
            9_000,
        );
        assert_eq!(bits(&a), bits(&b));
        assert_ne!(bits(&a), bits(&whole));
        // Data of another layout is refused, naming it; states of the same
        // layout stream in.
        let other = annulus(600, 6);
        a.clone().partial_fit(&other, 10, &mut |_, _| true).unwrap();
        let flat = crate::models::gng::tests::data_of(vec![0.0; 8], 2, &[("effector", &[0, 1])]);
        let err = a.partial_fit(&flat, 10, &mut |_, _| true).unwrap_err();
        assert!(err.to_string().contains("layout"), "{err}");
    }

    #[test]
    fn same_seed_same_map_and_files_round_trip() {
        let data = square(500, 7);
        let params = SomParams {
            width: 5,
            height: 4,
            seed: 3,
            ..Default::default()
        };
        let a = fit(params.clone(), &data, 3_000);
        let b = fit(params.clone(), &data, 3_000);
        assert_eq!(bits(&a), bits(&b));
        assert_eq!(a.history(), b.history());
        let c = fit(SomParams { seed: 4, ..params }, &data, 3_000);
        assert_ne!(bits(&a), bits(&c));
        let back = from_json(&to_json(&a).unwrap()).unwrap();
        assert_eq!(back.kind(), "som");
        assert_eq!(back.params_value(), a.params_value());
        assert_eq!(bits(back.as_ref()), bits(&a));
        assert_eq!(
            back.network().unwrap().edges(),
            a.network().unwrap().edges()
        );
        assert_eq!(back.history(), a.history());
        let v = |m: &dyn Model| {
            let options = crate::metrics::ValidationOptions::new(500);
            m.validation_error(&data, &options, &mut |_, _| true)
                .unwrap()
        };
        assert_eq!(v(back.as_ref()), v(&a));
        // A restored map keeps no trainer: partial_fit says so.
        let mut back = back;
        assert!(back.partial_fit(&data, 10, &mut |_, _| true).is_err());
        // A file whose grid does not match its parameters is refused.
        let text = to_json(&a).unwrap().replace("\"width\":5", "\"width\":6");
        assert!(matches!(from_json(&text), Err(StragenError::Format(_))));
    }

    #[test]
    fn each_bad_parameter_is_refused() {
        let d = SomParams::default;
        let cases: Vec<(&str, SomParams)> = vec![
            ("width", SomParams { width: 0, ..d() }),
            ("height", SomParams { height: 0, ..d() }),
            (
                "width",
                SomParams {
                    width: 1,
                    height: 1,
                    ..d()
                },
            ),
            (
                "width",
                SomParams {
                    width: usize::MAX,
                    height: 2,
                    ..d()
                },
            ),
            (
                "width",
                SomParams {
                    width: 1 << 13,
                    height: 1 << 12,
                    ..d()
                },
            ),
            ("eps_i", SomParams { eps_i: 0.0, ..d() }),
            ("eps_i", SomParams { eps_i: 1.5, ..d() }),
            (
                "eps_f",
                SomParams {
                    eps_f: f64::NAN,
                    ..d()
                },
            ),
            (
                "sigma_i",
                SomParams {
                    sigma_i: 0.0,
                    ..d()
                },
            ),
            (
                "sigma_f",
                SomParams {
                    sigma_f: f64::INFINITY,
                    ..d()
                },
            ),
            (
                "sigma_f",
                SomParams {
                    sigma_f: -1.0,
                    ..d()
                },
            ),
            (
                "t_max",
                SomParams {
                    t_max: Some(0),
                    ..d()
                },
            ),
            (
                "history_samples",
                SomParams {
                    history_samples: 0,
                    ..d()
                },
            ),
            (
                "features",
                SomParams {
                    features: vec![String::new()],
                    ..d()
                },
            ),
        ];
        for (name, params) in cases {
            match Som::new(params) {
                Err(StragenError::InvalidParameter { name: got, .. }) => assert_eq!(got, name),
                other => panic!("{name}: {other:?}"),
            }
        }
        assert!(Som::new(SomParams {
            width: 2,
            height: 1,
            ..d()
        })
        .is_ok());
        // An unknown group is an error at fit, and the model stays untrained.
        let mut m = Som::new(SomParams {
            features: vec!["wrist".into()],
            ..d()
        })
        .unwrap();
        let err = m.fit(&square(50, 8), 10, &mut |_, _| true).unwrap_err();
        assert!(matches!(err, StragenError::UnknownGroup { .. }), "{err}");
        assert!(m.network().is_none());
    }
}
