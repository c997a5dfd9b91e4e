//! Saving and loading models: a versioned JSON document.
//!
//! ```json
//! {"format": "stragen.model", "version": 2, "kind": "stragen",
//!  "params": {...}, "state": null | {"layout", "scale", "network", "history", ...extras}}
//! ```
//!
//! JSON because it is plain text a user can inspect, every value round-trips
//! exactly (floats are written in their shortest exact form), and it needs no
//! code execution to read (no pickle). Models are built through the
//! registry ([`crate::models::registry`]) and see only their own
//! parameters and extras ([`Model::restore`]). Loading validates everything: a
//! corrupt, truncated, wrong-type or newer-version file is a
//! [`StragenError::Format`] saying which.
//!
//! Versions: 1 spelt GWR's thresholds `a_t` and `h_t` and stored
//! `"prune": null` in every state; 2 spells every parameter as the user
//! does (`a_T`, `h_T`) and stores model-specific entries only for the model
//! that has them. Version-1 files load unchanged (tests/data/v1).

use crate::graph::{Edge, Network};
use crate::layout::Layout;
use crate::metrics::History;
use crate::models::registry::build_json;
use crate::models::{Model, State, KINDS};
use crate::normalize::MinMax;
use crate::{Result, StragenError};
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

/// The `format` tag of a model file.
pub const FORMAT: &str = "stragen.model";
/// The newest file version this library writes and reads.
pub const VERSION: u64 = 2;

/// A network as stored in a file.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct NetworkSnapshot {
    dim: usize,
    eta: Vec<usize>,
    weights: Vec<f64>,
    wins: Vec<u64>,
    error: Vec<f64>,
    firing: Vec<f64>,
    stamp: Vec<u64>,
    origin: Vec<u32>,
    moves: Vec<u32>,
    edges: Vec<Edge>,
}

/// A trained state as stored in a file: the shared part. The model's
/// extras (STRAGEN's `"prune"`) are further keys of the same object.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct StateSnapshot {
    layout: Layout,
    scale: MinMax,
    network: NetworkSnapshot,
    history: History,
}

/// The keys of a state object that are not the model's extras.
const SHARED_KEYS: [&str; 4] = ["layout", "scale", "network", "history"];

fn bad(msg: impl Into<String>) -> StragenError {
    StragenError::Format(msg.into())
}

fn snapshot(net: &Network) -> NetworkSnapshot {
    NetworkSnapshot {
        dim: net.dim(),
        eta: net.eta().to_vec(),
        weights: net.all_weights().to_vec(),
        wins: net.wins.clone(),
        error: net.error.clone(),
        firing: net.firing.clone(),
        stamp: net.stamp.clone(),
        origin: net.origin.clone(),
        moves: net.moves.clone(),
        edges: net.edges().to_vec(),
    }
}

fn restore(s: NetworkSnapshot) -> Result<Network> {
    let n = s.wins.len();
    if s.dim == 0 {
        return Err(bad("network: dim is 0"));
    }
    if s.eta.is_empty() || s.eta.iter().any(|&c| c >= s.dim) {
        return Err(bad(format!(
            "network: eta columns {:?} do not fit {} columns",
            s.eta, s.dim
        )));
    }
    let lengths = [
        ("weights", s.weights.len(), n * s.dim),
        ("error", s.error.len(), n),
        ("firing", s.firing.len(), n),
        ("stamp", s.stamp.len(), n),
        ("origin", s.origin.len(), n),
        ("moves", s.moves.len(), n),
    ];
    for (what, got, want) in lengths {
        if got != want {
            return Err(bad(format!(
                "network: {what} holds {got} values, expected {want}"
            )));
        }
    }
    if s.weights
        .iter()
        .chain(&s.error)
        .chain(&s.firing)
        .any(|v| !v.is_finite())
    {
        return Err(bad("network: a weight or counter is not finite"));
    }
    let mut net = Network::new(s.dim, s.eta);
    for i in 0..n {
        let origin = (s.origin[i] != crate::graph::NO_ORIGIN).then_some(s.origin[i] as usize);
        net.add_node(&s.weights[i * s.dim..(i + 1) * s.dim], origin);
        net.wins[i] = s.wins[i];
        net.error[i] = s.error[i];
        net.firing[i] = s.firing[i];
        net.stamp[i] = s.stamp[i];
        net.moves[i] = s.moves[i];
    }
    for (k, e) in s.edges.iter().enumerate() {
        let (a, b) = (e.a as usize, e.b as usize);
        if a >= n || b >= n || a == b {
            return Err(bad(format!(
                "network: edge {k} joins {a} and {b}, with {n} nodes"
            )));
        }
        match net.connect(a, b) {
            Some((id, true)) => *net.age_mut(id) = e.age,
            _ => return Err(bad(format!("network: edge {a}-{b} is stored twice"))),
        }
    }
    Ok(net)
}

fn state_snapshot(state: &State) -> StateSnapshot {
    StateSnapshot {
        layout: state.layout.clone(),
        scale: state.scale.clone(),
        network: snapshot(&state.network),
        history: state.history.clone(),
    }
}

fn restore_state(s: StateSnapshot) -> Result<State> {
    let dim = s.layout.dim();
    // Re-validate the layout: the file may have been edited.
    let mut layout =
        Layout::new(dim, s.layout.groups().to_vec()).map_err(|e| bad(e.to_string()))?;
    let described = s.layout.described_columns();
    if !described.is_empty() {
        layout = layout
            .with_columns(described.to_vec())
            .map_err(|e| bad(e.to_string()))?;
    }
    if s.scale.lo.len() != dim || s.scale.span.len() != dim {
        return Err(bad("scale does not match the layout's column count"));
    }
    if s.scale
        .lo
        .iter()
        .chain(&s.scale.span)
        .any(|v| !v.is_finite())
    {
        return Err(bad("scale holds a non-finite value"));
    }
    if let Some(c) = s.scale.span.iter().position(|&v| v < 0.0) {
        return Err(bad(format!(
            "scale: column {c} has a negative span ({})",
            s.scale.span[c]
        )));
    }
    if s.network.dim != dim {
        return Err(bad("network column count does not match the layout"));
    }
    let h = &s.history;
    let n = h.iteration.len();
    let winner_ok = h.validation_error_winner.is_empty() || h.validation_error_winner.len() == n;
    if h.nodes.len() != n || h.edges.len() != n || h.validation_error.len() != n || !winner_ok {
        return Err(bad("history arrays have different lengths"));
    }
    let network = restore(s.network)?;
    // The search metric is not stored: it is the learners' (see
    // models::common::learning_metric). A restored network never learns
    // again, so it needs no range to wrap moves into.
    let metric = crate::models::common::learning_metric(&s.layout, &s.scale, network.eta());
    let network = network.with_metric(metric);
    let raw = s.scale.inverse(network.all_weights());
    if let Some(i) = raw.iter().position(|v| !v.is_finite()) {
        return Err(bad(format!(
            "node {} is not finite in raw units (its weight times the scale overflows)",
            i / dim
        )));
    }
    Ok(State {
        layout,
        scale: s.scale,
        network,
        history: s.history,
    })
}

/// The model as a JSON document.
pub fn to_json(model: &dyn Model) -> Result<String> {
    let state = match model.trained() {
        None => Value::Null,
        Some(state) => {
            // A file must load again: never write what loading refuses.
            if let Some(detail) = state.network.non_finite() {
                return Err(bad(format!("cannot save this model: {detail}")));
            }
            let mut object = match serde_json::to_value(state_snapshot(state)) {
                Ok(Value::Object(o)) => o,
                Ok(_) => return Err(bad("state: not an object")),
                Err(e) => return Err(bad(e.to_string())),
            };
            object.extend(model.extras());
            Value::Object(object)
        }
    };
    let doc = serde_json::json!({
        "format": FORMAT,
        "version": VERSION,
        "kind": model.kind(),
        "params": model.params_value(),
        "state": state,
    });
    serde_json::to_string(&doc).map_err(|e| bad(e.to_string()))
}

/// Reads a model from a JSON document written by [`to_json`] (any version
/// up to [`VERSION`]).
pub fn from_json(text: &str) -> Result<Box<dyn Model>> {
    let doc: Value = serde_json::from_str(text).map_err(|e| {
        if e.is_eof() {
            bad(format!("the file is truncated ({e})"))
        } else {
            bad(format!("not a stragen model file: invalid JSON ({e})"))
        }
    })?;
    if doc.get("format").and_then(Value::as_str) != Some(FORMAT) {
        return Err(bad(format!(
            "not a stragen model file (no \"format\": \"{FORMAT}\" tag)"
        )));
    }
    let version = doc
        .get("version")
        .and_then(Value::as_u64)
        .ok_or_else(|| bad("the file has no version number"))?;
    if version > VERSION {
        return Err(bad(format!(
            "file version {version} is newer than this stragen reads (up to {VERSION}); upgrade stragen"
        )));
    }
    if version == 0 {
        return Err(bad("file version 0 does not exist"));
    }
    let kind = doc.get("kind").and_then(Value::as_str).unwrap_or("");
    if !KINDS.iter().any(|k| k.name == kind) {
        return Err(bad(format!("unknown model kind {kind:?}")));
    }
    let mut params = doc.get("params").cloned().unwrap_or(Value::Null);
    // Files written before the history had a spacing recorded it at every
    // multiple of `history_every`: so they train on.
    if let Value::Object(p) = &mut params {
        p.entry("history_spacing")
            .or_insert_with(|| Value::from("uniform"));
    }
    let mut model = build_json(kind, &params).map_err(|e| bad(format!("params: {e}")))?;
    match doc.get("state") {
        None | Some(Value::Null) => {}
        Some(Value::Object(object)) => {
            let (shared, extras): (Map<String, Value>, Map<String, Value>) = object
                .clone()
                .into_iter()
                .partition(|(k, _)| SHARED_KEYS.contains(&k.as_str()));
            let snap: StateSnapshot = serde_json::from_value(Value::Object(shared))
                .map_err(|e| bad(format!("state: {e}")))?;
            // Version-1 writers stored `"prune": null` for every model:
            // a null extra is no extra.
            let extras = extras.into_iter().filter(|(_, v)| !v.is_null()).collect();
            let state = restore_state(snap)?;
            for group in model.named_groups() {
                state.layout.cols(&group).map_err(|e| {
                    bad(format!(
                        "params name group {group:?}, which the state lacks ({e})"
                    ))
                })?;
            }
            model.restore(state, &extras)?;
        }
        Some(_) => return Err(bad("state: not an object")),
    }
    Ok(model)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::Group;
    use crate::models::stragen::{Stragen, StragenParams};
    use crate::models::Data;

    fn trained() -> Box<dyn Model> {
        let raw: Vec<f64> = (0..600)
            .map(|i| ((i * 7919) % 1000) as f64 / 100.0)
            .collect();
        let layout = Layout::new(
            3,
            vec![Group {
                name: "effector".into(),
                cols: vec![0, 1],
            }],
        )
        .unwrap();
        let data = Data::new(raw, layout).unwrap();
        let mut m = Stragen::new(StragenParams {
            p: 0.1,
            online: false,
            ..Default::default()
        })
        .unwrap();
        m.fit(&data, 3000, &mut |_, _| true).unwrap();
        Box::new(m)
    }

    #[test]
    fn round_trip_is_exact() {
        let m = trained();
        let text = to_json(&*m).unwrap();
        let back = from_json(&text).unwrap();
        assert_eq!(to_json(&*back).unwrap(), text);
        let (a, b) = (&m, &back);
        assert_eq!(a.nodes_raw(), b.nodes_raw());
        assert_eq!(
            a.network().unwrap().edge_pairs(),
            b.network().unwrap().edge_pairs()
        );
        assert_eq!(a.history(), b.history());
        // An untrained model too.
        let fresh = Stragen::new(StragenParams::default()).unwrap();
        assert!(from_json(&to_json(&fresh).unwrap())
            .unwrap()
            .network()
            .is_none());
    }

    /// A file from before the history had a spacing recorded uniformly, and
    /// a model loaded from it trains on so; a new file keeps its spacing.
    #[test]
    fn files_without_a_history_spacing_load_as_uniform() {
        let text = to_json(&*trained()).unwrap();
        assert!(text.contains("\"history_spacing\":\"log\""));
        let old = text.replace("\"history_spacing\":\"log\",", "");
        assert!(!old.contains("history_spacing"));
        let uniform = |t: &str| {
            let doc: Value =
                serde_json::from_str(&to_json(&*from_json(t).unwrap()).unwrap()).unwrap();
            doc["params"]["history_spacing"].as_str().map(str::to_owned)
        };
        assert_eq!(uniform(&old).as_deref(), Some("uniform"));
        assert_eq!(uniform(&text).as_deref(), Some("log"));
    }

    #[test]
    fn a_model_that_is_not_finite_is_not_saved() {
        let m = trained();
        let mut state = m.trained().unwrap().clone();
        let mut w = state.network.weights(3).to_vec();
        w[1] = f64::NAN;
        state.network.set_weights(3, &w);
        let mut broken = Stragen::new(StragenParams::default()).unwrap();
        broken.restore(state, &Map::new()).unwrap();
        let err = to_json(&broken).unwrap_err().to_string();
        assert!(
            err.contains("cannot save") && err.contains("node 3"),
            "{err}"
        );
        assert!(to_json(&*m).is_ok());
    }

    #[test]
    fn corrupt_files_say_why() {
        let text = to_json(&*trained()).unwrap();
        let msg = |t: &str| from_json(t).unwrap_err().to_string();
        assert!(msg(&text[..text.len() / 2]).contains("truncated"));
        assert!(msg("hello").contains("not a stragen model"));
        assert!(msg("{\"format\": \"other\"}").contains("not a stragen model"));
        assert!(msg(&text.replace("\"version\":2", "\"version\":7")).contains("newer"));
        assert!(
            msg(&text.replace("\"kind\":\"stragen\"", "\"kind\":\"kohonen\""))
                .contains("unknown model kind")
        );
        assert!(msg(&text.replace("\"p\":0.1", "\"p\":-1.0")).contains("params"));
        // Unknown parameters and unknown state entries are named.
        let typo = msg(&text.replace("\"p\":0.1", "\"p\":0.1,\"typo\":1"));
        assert!(typo.contains("params") && typo.contains("typo"), "{typo}");
        let mut extra: Value = serde_json::from_str(&text).unwrap();
        extra["state"]["surprise"] = Value::from(1);
        assert!(msg(&extra.to_string()).contains("surprise"));
        // An edge pointing past the last node.
        let v: Value = serde_json::from_str(&text).unwrap();
        let mut v2 = v.clone();
        v2["state"]["network"]["edges"][0]["a"] = Value::from(100_000);
        assert!(msg(&v2.to_string()).contains("edge 0"));
        let mut v3 = v;
        v3["state"]["network"]["weights"]
            .as_array_mut()
            .unwrap()
            .pop();
        assert!(msg(&v3.to_string()).contains("weights"));
    }
}
