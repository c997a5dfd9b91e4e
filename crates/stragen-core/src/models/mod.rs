//! The learners: one [`Model`] trait shared by every model (GNG, GWR,
//! STRAGEN and the thesis's chapter 3 models), one module a model.
//!
//! Layers: [`data`] and [`state`] are what every model takes and holds,
//! [`common`] what the models share (checks, setup, edge ageing); each model
//! lives in its own module; [`registry`] is the one list of kinds, through
//! which persistence and the binding build models.
//!
//! **Adding a model**: write its module (a parameter struct deriving
//! `Serialize`/`Deserialize` with `#[serde(default, deny_unknown_fields)]`,
//! a `Default` and a `validate()`, and a type implementing [`Model`]), declare
//! it below, and add one line to [`registry::KINDS`]. Nothing else changes:
//! files, the binding and planning see models only through the trait.

pub mod chl;
pub mod common;
pub mod data;
pub mod edit;
pub(crate) mod error_tree;
pub mod gcs;
pub mod gng;
pub mod gwr;
pub(crate) mod hebbian;
pub mod ng;
pub mod rank;
pub mod registry;
pub mod som;
pub mod state;
pub mod stragen;
pub mod trn;
pub(crate) mod validation;

#[cfg(test)]
mod memory_tests;

pub use crate::progress::{Progress, CHUNK};
pub use data::{Data, MAX_ABS_VALUE};
pub use registry::{build, build_json, schema_json, KINDS};
pub use state::State;

use crate::graph::Network;
use crate::layout::Layout;
use crate::metrics::{History, Validation, ValidationOptions, Winner};
use crate::normalize::MinMax;
use crate::{Result, StragenError};
use serde_json::{Map, Value};
use state::EMPTY_HISTORY;

/// A learner of any kind, as persistence, planning and the binding see it.
///
/// **Training.** [`Model::fit`] trains from scratch; [`Model::partial_fit`]
/// continues where the last `fit` or `partial_fit` stopped, so that
/// `fit(d, t1)` then `partial_fit(d, t2)` builds bit for bit the network of
/// `fit(d, t1 + t2)` (each model documents what its schedule depends on).
/// On error or interruption either leaves the model as it was.
///
/// **Persistence.** A saved model is its kind, [`Model::params_value`], the
/// shared [`State`] and the model's [`Model::extras`];
/// [`Model::restore`] takes the last two back.
pub trait Model: std::fmt::Debug + Send + Sync {
    /// The kind's name, as files and the registry spell it (`"stragen"`,
    /// `"gng"`, `"gwr"`).
    fn kind(&self) -> &'static str;

    /// The parameters as a JSON object, every default filled in; the names
    /// are the parameter struct's.
    fn params_value(&self) -> Value;

    /// The seed of the model's random generator.
    fn seed(&self) -> u64;

    /// Trains from scratch on `data` for `t_max` iterations (plus any phase
    /// the model runs after training, such as pruning).
    fn fit(&mut self, data: &Data, t_max: usize, progress: Progress<'_>) -> Result<()>;

    /// Trains `t` more iterations on the same `data`, continuing exactly
    /// where training stopped; on an untrained model, the same as `fit`.
    /// A model that cannot continue (restored from a file, which keeps no
    /// trainer state; STRAGEN after off-line pruning) says so in an error.
    fn partial_fit(&mut self, data: &Data, t: usize, progress: Progress<'_>) -> Result<()>;

    /// The trained state; `None` before training.
    fn trained(&self) -> Option<&State>;

    /// The group the validation error is measured on by default.
    fn default_validation_group(&self) -> String;

    /// Columns of [`Model::default_validation_group`] in `layout`.
    fn default_validation_cols(&self, layout: &Layout) -> Result<Vec<usize>>;

    /// Motor-Babbling candidates used by validation by default.
    fn default_q(&self) -> usize;

    /// The groups the parameters name (STRAGEN's neighbourhood and
    /// activity, GNG's features): a trained state must define each
    /// (checked when a file is loaded).
    fn named_groups(&self) -> Vec<String> {
        Vec::new()
    }

    /// What the model keeps beyond the shared [`State`], as named JSON
    /// values saved beside it (STRAGEN: `"prune"`, its prune report).
    fn extras(&self) -> Map<String, Value> {
        Map::new()
    }

    /// Takes back a saved state and the non-null [`Model::extras`] saved with
    /// it; an extra the model does not know is an error naming it.
    fn restore(&mut self, state: State, extras: &Map<String, Value>) -> Result<()>;

    /// A boxed copy of the model.
    fn clone_box(&self) -> Box<dyn Model>;

    /// The trained network in the model's own (learning) units.
    fn network(&self) -> Option<&Network> {
        self.trained().map(|s| &s.network)
    }

    /// Node weights in raw data units, row-major (`n_nodes * dim`).
    fn nodes_raw(&self) -> Vec<f64> {
        self.trained()
            .map(|s| s.scale.inverse(s.network.all_weights()))
            .unwrap_or_default()
    }

    /// The layout of the data the model was trained on.
    fn layout(&self) -> Option<&Layout> {
        self.trained().map(|s| &s.layout)
    }

    /// The map from raw units to the model's learning units, once trained.
    fn scale(&self) -> Option<&MinMax> {
        self.trained().map(|s| &s.scale)
    }

    /// The training history (empty before training).
    fn history(&self) -> &History {
        self.trained().map_or(&EMPTY_HISTORY, |s| &s.history)
    }

    /// Validation error of the trained map on `data` (thesis 6.1.2), on the
    /// columns of `group` (default: [`Model::default_validation_group`]).
    ///
    /// `model_winner` picks each sample's node as the model itself does
    /// (nearest on its learning columns, in its units) instead of nearest on
    /// `group`; the error is measured on `group` either way.
    ///
    /// `progress(done, total)` is called between blocks of samples;
    /// returning `false` interrupts.
    fn validation_error(
        &self,
        data: &Data,
        options: &ValidationOptions,
        progress: Progress<'_>,
    ) -> Result<Validation> {
        let state = self.trained().ok_or_else(|| {
            StragenError::EmptyData("the model is not trained yet: call fit first".into())
        })?;
        let layout = &state.layout;
        if layout.dim() != data.dim() {
            return Err(StragenError::Shape {
                what: "validation data".into(),
                got: format!("{} columns", data.dim()),
                expected: format!("{} columns, as the training data", layout.dim()),
            });
        }
        let cols = match &options.group {
            Some(g) => layout.cols(g)?,
            None => self.default_validation_cols(layout)?,
        };
        let learn_data = state.scale.forward(data.raw());
        let winner = options.model_winner.then(|| {
            Winner::new(
                state.network.all_weights(),
                &learn_data,
                data.dim(),
                state.network.eta(),
                state.network.eta_metric(),
            )
        });
        crate::metrics::validation_error(
            &self.nodes_raw(),
            data.raw(),
            data.dim(),
            &cols,
            options.iterations,
            options.q.unwrap_or_else(|| self.default_q()),
            options.seed.unwrap_or(self.seed() ^ VALIDATION_STREAM),
            winner,
            progress,
        )
    }
}

impl Clone for Box<dyn Model> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// Seed offset of `validation_error`'s default stream.
const VALIDATION_STREAM: u64 = 0xD1B5_4A32_D192_ED03;
