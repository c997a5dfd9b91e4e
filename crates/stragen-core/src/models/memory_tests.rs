//! The memory of a run (docs/design.md, "Data model"): a normalising run
//! that reads its rows normalised on the fly learns exactly what one that
//! keeps a normalised copy learns, and the history, which keeps only its
//! validation rows, measures what a search over the whole data gives.

use super::common::{validation_cols, HISTORY_STREAM, NORMALISE_ON_THE_FLY, VALIDATION_Q};
use super::gng::tests::data_of;
use super::{build_json, Data, Model};
use crate::geometry::{Column, Topology};
use crate::metrics::{babbling_rows, mean_nearest_distance};
use crate::sampling::{rng, unit};
use serde_json::{json, Value};

/// Four columns: a joint angle of period 2 pi over [-pi, pi), two effector
/// columns and a constant one (span 0), rows `from..to` of one stream.
fn rows(from: usize, to: usize, periodic: bool) -> Data {
    let mut r = rng(11);
    let mut raw = Vec::new();
    for i in 0..to {
        let a = (unit(&mut r) - 0.5) * std::f64::consts::TAU;
        let row = [a, 2.0 * a.cos() + unit(&mut r), 3.0 * a.sin(), 0.25];
        if i >= from {
            raw.extend(row);
        }
    }
    let data = data_of(
        raw,
        4,
        &[("joints", &[0]), ("effector", &[1, 2]), ("rest", &[3])],
    );
    if !periodic {
        return data;
    }
    let period = |p: Option<f64>| Column {
        unit: String::new(),
        topology: p.map_or(Topology::Linear, |p| Topology::periodic(p).unwrap()),
    };
    let columns = vec![
        period(Some(std::f64::consts::TAU)),
        period(None),
        period(None),
        period(None),
    ];
    let layout = data.layout().clone().with_columns(columns).unwrap();
    Data::new(data.raw().to_vec(), layout).unwrap()
}

/// Every bit a trained model shows: node weights, edges, the history.
fn bits(m: &dyn Model) -> (Vec<u64>, Vec<(usize, usize)>, Vec<u64>) {
    let h = m.history();
    let history = h
        .validation_error
        .iter()
        .chain(&h.validation_error_winner)
        .map(|v| v.to_bits())
        .chain(h.nodes.iter().copied())
        .collect();
    let net = m.network().unwrap();
    (
        m.nodes_raw().iter().map(|v| v.to_bits()).collect(),
        net.edge_pairs(),
        history,
    )
}

/// `kind` with `params`, fitted on 600 rows then streamed 200 more (both
/// with the history on), normalised on the fly or from a copy.
fn run(kind: &str, params: &Value, periodic: bool, on_the_fly: bool) -> Box<dyn Model> {
    NORMALISE_ON_THE_FLY.set(on_the_fly);
    let mut m = build_json(kind, params).unwrap();
    m.fit(&rows(0, 600, periodic), 3000, &mut |_, _| true)
        .unwrap();
    m.partial_fit(&rows(600, 800, periodic), 1000, &mut |_, _| true)
        .unwrap();
    NORMALISE_ON_THE_FLY.set(false);
    m
}

#[test]
fn normalising_on_the_fly_learns_what_the_copy_learns() {
    let history = json!({"history_every": 250, "history_samples": 300});
    let with = |extra: Value| {
        let mut p = history.clone();
        p.as_object_mut()
            .unwrap()
            .extend(extra.as_object().unwrap().clone());
        p
    };
    let cases = [
        ("stragen", with(json!({"p": 0.05, "seed": 3}))),
        (
            "stragen",
            with(json!({"p": 0.05, "seed": 3, "online": false})),
        ),
        (
            "stragen",
            with(json!({"p": 0.05, "neighborhood": "joints", "activity": ["joints", "effector"]})),
        ),
        ("gng", with(json!({"normalize": true, "lam": 50}))),
        (
            "gwr",
            with(json!({"normalize": true, "features": ["effector"]})),
        ),
        (
            "som",
            with(json!({"normalize": true, "width": 6, "height": 3})),
        ),
        (
            "neural_gas",
            with(json!({"normalize": true, "n_units": 12})),
        ),
        ("gcs", with(json!({"normalize": true}))),
    ];
    for periodic in [false, true] {
        for (kind, params) in &cases {
            let copy = run(kind, params, periodic, false);
            let fly = run(kind, params, periodic, true);
            assert!(copy.history().validation_error.len() > 4, "{kind} {params}");
            assert_eq!(
                bits(&*copy),
                bits(&*fly),
                "{kind} {params}, periodic {periodic}"
            );
        }
    }
}

/// The history's first record equals the mean nearest-node distance of its
/// validation stream over the whole data (raw units), searched afresh.
#[test]
fn the_history_measures_its_stream_over_the_whole_data() {
    let data = rows(0, 700, false);
    for samples in [1, 50, 2000] {
        let params = json!({"history_every": 1, "history_samples": samples, "seed": 5});
        let mut m = build_json("gng", &params).unwrap();
        // One signal: the two first nodes, one moved.
        m.fit(&data, 1, &mut |_, _| true).unwrap();
        let cols = validation_cols(data.layout(), None, &[]).unwrap();
        let stream = babbling_rows(
            data.raw(),
            4,
            &cols,
            samples,
            VALIDATION_Q,
            5 ^ HISTORY_STREAM,
        );
        let want = mean_nearest_distance(&m.nodes_raw(), data.raw(), 4, &cols, &stream);
        let got = m.history().validation_error[0];
        assert_eq!(
            got.to_bits(),
            want.to_bits(),
            "{samples} samples: {got} against {want}"
        );
    }
}
