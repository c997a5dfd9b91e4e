use super::*;
use crate::models::gng::tests::{annulus, square};
use crate::persist::{from_json, to_json};

fn fit(params: GcsParams, data: &Data, t_max: usize) -> Gcs {
    let mut m = Gcs::new(params).unwrap();
    m.fit(data, t_max, &mut |_, _| true).unwrap();
    m
}

fn effector() -> Vec<String> {
    vec!["effector".into()]
}

fn bits(m: &dyn Model) -> Vec<u64> {
    m.nodes_raw().iter().map(|v| v.to_bits()).collect()
}

/// Thesis 3.3: the structure stays a pure k-complex through every
/// insertion and removal, for chains, triangles and tetrahedra.
#[test]
fn every_cell_stays_a_k_simplex() {
    for (k, data, eta) in [
        (1, square(800, 1), 0.09),
        (2, square(800, 2), 0.09),
        (2, annulus(800, 3), 0.09),
        (2, annulus(800, 3), 0.0),
        (3, square(800, 4), 0.09),
    ] {
        let mut m = Gcs::new(GcsParams {
            k,
            eta,
            lam: 50,
            features: effector(),
            history_every: 0,
            ..Default::default()
        })
        .unwrap();
        m.fit(&data, 50, &mut |_, _| true).unwrap();
        for chunk in 1..=120 {
            m.partial_fit(&data, 50, &mut |_, _| true).unwrap();
            let net = m.network().unwrap();
            net.check_invariants().unwrap();
            let cells = m.cells().unwrap();
            assert_eq!(cells.k(), k);
            cells
                .check(net)
                .unwrap_or_else(|e| panic!("k {k}, chunk {chunk}: {e}"));
        }
        let n = m.network().unwrap().n_nodes();
        // One unit per lam signals, fewer where removal took some.
        assert!(n > 20 && n <= k + 1 + 121, "k {k}: {n} units");
    }
}

/// Removal (Fritzke 1994): on a ring, units stranded in the hole are
/// removed; without removal more of them stay.
#[test]
fn removal_clears_the_hole_of_a_ring() {
    let data = annulus(2_000, 5);
    let inside = |m: &Gcs| {
        m.nodes_raw()
            .chunks(3)
            .filter(|w| (w[0] * w[0] + w[1] * w[1]).sqrt() < 0.9)
            .count()
    };
    let params = |eta: f64| GcsParams {
        eta,
        features: effector(),
        history_every: 0,
        ..Default::default()
    };
    let with = fit(params(0.09), &data, 30_000);
    let without = fit(params(0.0), &data, 30_000);
    let n_with = with.network().unwrap().n_nodes();
    let n_without = without.network().unwrap().n_nodes();
    assert_eq!(n_without, 3 + 30_000 / 200);
    assert!(n_with < n_without, "{n_with} vs {n_without}");
    assert!(
        inside(&with) <= inside(&without),
        "{} vs {}",
        inside(&with),
        inside(&without)
    );
    with.cells()
        .unwrap()
        .check(with.network().unwrap())
        .unwrap();
}

/// One insertion by hand: two triangles 0-1-2 and 0-1-3; unit 0 has the
/// largest error and 1 is its farthest neighbour, so 4 goes halfway along
/// 0-1 and the two triangles become four.
#[test]
fn an_insertion_splits_the_longest_edge_of_the_worst_unit() {
    let mut net = Network::new(2, vec![0, 1]);
    for w in [[0.0, 0.0], [2.0, 0.0], [1.0, 1.0], [1.0, -1.0]] {
        net.add_node(&w, None);
    }
    let mut cells = Complex::from_value(&serde_json::json!([[0, 1, 2], [0, 1, 3]]), 2).unwrap();
    for (a, b) in cells.edges() {
        net.connect(a as usize, b as usize);
    }
    cells.check(&net).unwrap();
    for (i, e) in [8.0, 1.0, 2.0, 4.0].into_iter().enumerate() {
        net.error[i] = e;
        net.firing[i] = e;
    }
    let mut tr = Trainer {
        params: GcsParams {
            alpha: 0.2,
            ..Default::default()
        },
        net,
        cells: cells.clone(),
        history: History::default(),
        eta_q: vec![0.0; 2],
    };
    tr.insert();
    let net = &tr.net;
    assert_eq!(net.n_nodes(), 5);
    assert_eq!(net.weights(4), &[1.0, 0.0]);
    assert!(net.find_edge(0, 1).is_none());
    let mut nb: Vec<usize> = net.neighbors(4).collect();
    nb.sort_unstable();
    assert_eq!(nb, vec![0, 1, 2, 3]);
    tr.cells.check(net).unwrap();
    assert_eq!(tr.cells.len(), 4);
    // Each neighbour loses alpha / 4 of its error; r takes their mean.
    let after: Vec<f64> = [8.0, 1.0, 2.0, 4.0].iter().map(|e| e - 0.05 * e).collect();
    assert_eq!(&net.error[..4], &after[..]);
    assert_eq!(net.error[4], after.iter().sum::<f64>() / 4.0);
    cells = tr.cells.clone();
    assert_eq!(cells.edges().len(), net.n_edges());

    // The same with column 0 periodic (period 3.5, kept in [-0.5, 3)): 0
    // and 2 are 1.5 apart the other way round, so the new unit sits halfway
    // along that arc, at -0.75 = 2.75, not at 1.
    use crate::geometry::{ColumnSpace, Topology};
    let space = ColumnSpace::new(
        vec![Topology::periodic(3.5).unwrap(), Topology::Linear],
        vec![-0.5, 0.0],
    )
    .unwrap();
    let mut net = Network::new(2, vec![0, 1]).with_space(space);
    for w in [[0.0, 0.0], [2.0, 0.0], [1.0, 1.0], [1.0, -1.0]] {
        net.add_node(&w, None);
    }
    let cells = Complex::from_value(&serde_json::json!([[0, 1, 2], [0, 1, 3]]), 2).unwrap();
    for (a, b) in cells.edges() {
        net.connect(a as usize, b as usize);
    }
    for (i, e) in [8.0, 1.0, 2.0, 4.0].into_iter().enumerate() {
        net.error[i] = e;
        net.firing[i] = e;
    }
    let mut tr = Trainer {
        params: GcsParams::default(),
        net,
        cells,
        history: History::default(),
        eta_q: vec![0.0; 2],
    };
    tr.insert();
    assert_eq!(tr.net.n_nodes(), 5);
    assert!(
        (tr.net.weights(4)[0] - 2.75).abs() < 1e-12,
        "{:?}",
        tr.net.weights(4)
    );
    assert_eq!(tr.net.weights(4)[1], 0.0);
}

#[test]
fn the_index_matches_the_naive_twin_and_partial_fit_continues() {
    let data = annulus(1_000, 6);
    let params = GcsParams {
        lam: 100,
        features: effector(),
        history_every: 700,
        ..Default::default()
    };
    let fast = fit(params.clone(), &data, 6_000);
    let mut naive = Gcs::new(params.clone()).unwrap();
    naive.fit_naive(&data, 6_000).unwrap();
    assert_eq!(bits(&fast), bits(&naive));
    assert_eq!(
        fast.network().unwrap().edges(),
        naive.network().unwrap().edges()
    );
    assert_eq!(fast.cells(), naive.cells());
    assert_eq!(fast.history(), naive.history());
    let mut parts = fit(params.clone(), &data, 2_550);
    parts.partial_fit(&data, 1_450, &mut |_, _| true).unwrap();
    parts.partial_fit(&data, 2_000, &mut |_, _| true).unwrap();
    assert_eq!(bits(&parts), bits(&fast));
    assert_eq!(
        parts.network().unwrap().edges(),
        fast.network().unwrap().edges()
    );
    assert_eq!(parts.cells(), fast.cells());
    // States of the same layout stream in; another layout is refused.
    let other = annulus(1_000, 7);
    parts
        .clone()
        .partial_fit(&other, 10, &mut |_, _| true)
        .unwrap();
    let flat = crate::models::gng::tests::data_of(vec![0.0; 8], 2, &[("effector", &[0, 1])]);
    assert!(parts.partial_fit(&flat, 10, &mut |_, _| true).is_err());
}

#[test]
fn learns_a_square() {
    let data = square(2_000, 8);
    let m = fit(
        GcsParams {
            features: effector(),
            // Records every 500 iterations: the growth check below.
            history_spacing: "uniform".into(),
            ..Default::default()
        },
        &data,
        20_000,
    );
    let h = m.history();
    assert!(h.validation_error[0] > 2.0 * *h.validation_error.last().unwrap());
    assert!(*h.validation_error.last().unwrap() < 0.08);
    assert!(h.nodes.windows(2).all(|w| w[1] <= w[0] + 3));
}

#[test]
fn same_seed_same_structure_and_files_round_trip() {
    let data = square(500, 9);
    let params = GcsParams {
        lam: 50,
        seed: 3,
        ..Default::default()
    };
    let a = fit(params.clone(), &data, 3_000);
    let b = fit(params.clone(), &data, 3_000);
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(a.cells(), b.cells());
    assert_eq!(a.history(), b.history());
    let c = fit(GcsParams { seed: 4, ..params }, &data, 3_000);
    assert_ne!(bits(&a), bits(&c));
    let text = to_json(&a).unwrap();
    let mut back = from_json(&text).unwrap();
    assert_eq!(back.kind(), "gcs");
    assert_eq!(back.params_value(), a.params_value());
    assert_eq!(bits(back.as_ref()), bits(&a));
    assert_eq!(
        back.network().unwrap().edges(),
        a.network().unwrap().edges()
    );
    assert_eq!(back.extras(), a.extras());
    assert_eq!(back.history(), a.history());
    assert_eq!(to_json(back.as_ref()).unwrap(), text);
    assert!(back.partial_fit(&data, 10, &mut |_, _| true).is_err());
    // Cells that do not match the edges, of the wrong size, or missing.
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let cells = v["state"]["cells"].as_array().unwrap().clone();
    let corrupt = |f: &dyn Fn(&mut serde_json::Value)| {
        let mut w = v.clone();
        f(&mut w);
        match from_json(&w.to_string()) {
            Err(StragenError::Format(msg)) => msg,
            other => panic!("{other:?}"),
        }
    };
    let msg = corrupt(&|w| w["state"]["cells"] = serde_json::Value::from(cells[1..].to_vec()));
    assert!(msg.contains("cells"), "{msg}");
    let msg = corrupt(&|w| w["state"]["cells"][0] = serde_json::json!([0, 1]));
    assert!(msg.contains("cell 0"), "{msg}");
    let msg = corrupt(&|w| {
        w["state"].as_object_mut().unwrap().remove("cells");
    });
    assert!(msg.contains("missing"), "{msg}");
    let msg = corrupt(&|w| w["params"]["k"] = serde_json::json!(3));
    assert!(msg.contains("cell"), "{msg}");
}

#[test]
fn each_bad_parameter_is_refused() {
    let d = GcsParams::default;
    let cases: Vec<(&str, GcsParams)> = vec![
        ("k", GcsParams { k: 0, ..d() }),
        (
            "k",
            GcsParams {
                k: MAX_K + 1,
                ..d()
            },
        ),
        ("eps_b", GcsParams { eps_b: 0.0, ..d() }),
        ("eps_n", GcsParams { eps_n: 1.5, ..d() }),
        ("lam", GcsParams { lam: 0, ..d() }),
        ("alpha", GcsParams { alpha: -0.1, ..d() }),
        (
            "alpha",
            GcsParams {
                alpha: f64::NAN,
                ..d()
            },
        ),
        ("beta", GcsParams { beta: 1.0, ..d() }),
        ("eta", GcsParams { eta: -1.0, ..d() }),
        (
            "eta",
            GcsParams {
                eta: f64::INFINITY,
                ..d()
            },
        ),
        (
            "max_nodes",
            GcsParams {
                max_nodes: Some(2),
                ..d()
            },
        ),
        (
            "history_samples",
            GcsParams {
                history_samples: 0,
                ..d()
            },
        ),
    ];
    for (name, params) in cases {
        match Gcs::new(params) {
            Err(StragenError::InvalidParameter { name: got, .. }) => assert_eq!(got, name),
            other => panic!("{name}: {other:?}"),
        }
    }
    assert!(Gcs::new(GcsParams {
        max_nodes: Some(3),
        ..d()
    })
    .is_ok());
    // A cap holds the size.
    let m = fit(
        GcsParams {
            max_nodes: Some(10),
            lam: 20,
            eta: 0.0,
            ..d()
        },
        &square(300, 1),
        2_000,
    );
    assert_eq!(m.network().unwrap().n_nodes(), 10);
    // Fewer rows than a first cell: an error naming k, untrained.
    let mut m = Gcs::new(GcsParams { k: 3, ..d() }).unwrap();
    match m.fit(&square(3, 1), 10, &mut |_, _| true) {
        Err(StragenError::InvalidParameter { name, .. }) => assert_eq!(name, "k"),
        other => panic!("{other:?}"),
    }
    assert!(m.network().is_none());
}
