//! Version-1 model files, written by stragen 0.1 before the model trait
//! existed, still load: one checked-in file per model kind (STRAGEN on-line,
//! STRAGEN off-line with its prune report, GNG, GWR), small enough to read.
//!
//! Each file must load, equal bit for bit a model trained today with the same
//! data, parameters and iterations (so the file format and training agree),
//! and write itself back as today's version with only the documented
//! differences (see `persist`'s module docs).
//!
//! The files are never regenerated: they are what version 1 wrote (made by
//! this test file's `write_v1_files` at commit 7fb0970).

mod common;

use common::two_link;
use serde_json::Value;
use std::path::PathBuf;
use stragen_core::models::gng::{GngModel, GngParams};
use stragen_core::models::gwr::{GwrModel, GwrParams};
use stragen_core::models::stragen::{Stragen, StragenParams};
use stragen_core::models::Model;
use stragen_core::persist::{from_json, to_json, VERSION};

/// One fixture: file name, the untrained model, iterations, and the node and
/// edge counts the file records.
struct Case {
    file: &'static str,
    model: Box<dyn Model>,
    t_max: usize,
    nodes: usize,
    edges: usize,
}

fn cases() -> Vec<Case> {
    let effector = || vec!["effector".to_string()];
    vec![
        Case {
            file: "stragen_online.json",
            model: Box::new(
                Stragen::new(StragenParams {
                    p: 0.15,
                    history_every: 300,
                    history_samples: 50,
                    seed: 3,
                    ..Default::default()
                })
                .unwrap(),
            ),
            t_max: 1_200,
            nodes: 12,
            edges: 22,
        },
        Case {
            file: "stragen_offline.json",
            model: Box::new(
                Stragen::new(StragenParams {
                    p: 0.15,
                    online: false,
                    prune_iterations: Some(800),
                    history_every: 300,
                    history_samples: 50,
                    seed: 4,
                    ..Default::default()
                })
                .unwrap(),
            ),
            t_max: 1_200,
            nodes: 13,
            edges: 22,
        },
        Case {
            file: "gng.json",
            model: Box::new(
                GngModel::new(GngParams {
                    features: effector(),
                    lam: 60,
                    history_every: 300,
                    history_samples: 50,
                    seed: 5,
                    ..Default::default()
                })
                .unwrap(),
            ),
            t_max: 1_200,
            nodes: 22,
            edges: 38,
        },
        Case {
            file: "gwr.json",
            model: Box::new(
                GwrModel::new(GwrParams {
                    features: effector(),
                    a_t: 0.3,
                    history_every: 300,
                    history_samples: 50,
                    seed: 6,
                    ..Default::default()
                })
                .unwrap(),
            ),
            t_max: 1_200,
            nodes: 23,
            edges: 44,
        },
    ]
}

fn path(file: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/v1")
        .join(file)
}

fn trained(mut model: Box<dyn Model>, t_max: usize) -> Box<dyn Model> {
    model.fit(&two_link(0), t_max, &mut |_, _| true).unwrap();
    model
}

fn bits(model: &dyn Model) -> Vec<u64> {
    model.nodes_raw().iter().map(|v| v.to_bits()).collect()
}

/// STRAGEN's prune report, as its extras hold it.
fn prune(model: &dyn Model) -> Value {
    model.extras().get("prune").cloned().unwrap_or(Value::Null)
}

#[test]
fn version_1_files_load_and_match_todays_training() {
    for case in cases() {
        let text = std::fs::read_to_string(path(case.file)).unwrap();
        assert!(text.contains("\"version\":1"), "{}", case.file);
        let loaded = from_json(&text).unwrap_or_else(|e| panic!("{}: {e}", case.file));
        assert_eq!(loaded.kind(), case.model.kind(), "{}", case.file);
        let net = loaded.network().unwrap();
        assert_eq!(
            (net.n_nodes(), net.n_edges()),
            (case.nodes, case.edges),
            "{}",
            case.file
        );
        net.check_invariants().unwrap();

        let fresh = trained(case.model, case.t_max);
        assert_eq!(bits(&*loaded), bits(&*fresh), "{}: nodes", case.file);
        let edges = |m: &dyn Model| m.network().unwrap().edge_pairs();
        assert_eq!(edges(&*loaded), edges(&*fresh), "{}: edges", case.file);
        assert_eq!(loaded.history(), fresh.history(), "{}: history", case.file);
        assert_eq!(prune(&*loaded), prune(&*fresh), "{}", case.file);
        assert_eq!(
            !prune(&*loaded).is_null(),
            case.file == "stragen_offline.json"
        );

        // Written back as version 2: the same document, except that
        // version-1 writers stored `"prune": null` for GNG and GWR too and
        // spelt GWR's a_T and h_T in lower case; GNG's `utility` and the
        // history's spacing are newer.
        let again = to_json(&*loaded).unwrap();
        assert_eq!(VERSION, 2);
        let mut expected: Value = serde_json::from_str(&text).unwrap();
        expected["version"] = Value::from(2);
        // Their history was recorded at every multiple of history_every.
        expected["params"]
            .as_object_mut()
            .unwrap()
            .insert("history_spacing".into(), Value::from("uniform"));
        if loaded.kind() != "stragen" {
            let state = expected["state"].as_object_mut().unwrap();
            assert_eq!(state.remove("prune"), Some(Value::Null));
        }
        if loaded.kind() == "gng" {
            // A parameter added since (GNG-U's factor) is written with its default.
            let params = expected["params"].as_object_mut().unwrap();
            params.insert("utility".into(), Value::Null);
        }
        if loaded.kind() == "gwr" {
            let params = expected["params"].as_object_mut().unwrap();
            for (old, new) in [("a_t", "a_T"), ("h_t", "h_T")] {
                let v = params.remove(old).unwrap();
                params.insert(new.into(), v);
            }
        }
        let got: Value = serde_json::from_str(&again).unwrap();
        assert_eq!(got, expected, "{}: written back", case.file);
        let back = from_json(&again).unwrap();
        assert_eq!(bits(&*back), bits(&*loaded));
        assert_eq!(edges(&*back), edges(&*loaded));
    }
}
