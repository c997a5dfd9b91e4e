//! `partial_fit` continues exactly where training stopped: `fit(d, t1)` then
//! `partial_fit(d, t2)` builds bit for bit the model of `fit(d, t1 + t2)`.

mod common;

use common::two_link;
use stragen_core::models::gng::{GngModel, GngParams};
use stragen_core::models::gwr::{GwrModel, GwrParams};
use stragen_core::models::stragen::{Stragen, StragenParams};
use stragen_core::models::{Data, Model};
use stragen_core::persist::{from_json, to_json};
use stragen_core::StragenError;

fn go(_: usize, _: usize) -> bool {
    true
}

/// Weight and counter bits, edges, win counts.
type Decided = (Vec<u64>, Vec<u64>, Vec<(usize, usize)>, Vec<u64>);

/// Everything training decides, bit for bit: weights, counters, edges.
fn fingerprint(m: &dyn Model) -> Decided {
    let net = m.network().unwrap();
    let n = net.n_nodes();
    let bits = |v: Vec<f64>| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let counters = (0..n)
        .flat_map(|i| [net.stored_error(i), net.firing(i)])
        .collect();
    let wins = (0..n).map(|i| net.wins(i)).collect();
    (bits(m.nodes_raw()), bits(counters), net.edge_pairs(), wins)
}

/// `whole` trained for `t1 + t2` in one call equals `split` trained for
/// `t1`, then `t2` more.
fn check_split(
    mut whole: Box<dyn Model>,
    mut split: Box<dyn Model>,
    data: &Data,
    t1: usize,
    t2: usize,
) {
    whole.fit(data, t1 + t2, &mut go).unwrap();
    split.fit(data, t1, &mut go).unwrap();
    split.partial_fit(data, t2, &mut go).unwrap();
    let kind = whole.kind();
    assert_eq!(
        fingerprint(&*whole),
        fingerprint(&*split),
        "{kind} {t1}+{t2}"
    );
    // t1 is a record of the schedule: the same records.
    assert_eq!(whole.history(), split.history(), "{kind} {t1}+{t2}");
}

fn gng() -> Box<dyn Model> {
    Box::new(
        GngModel::new(GngParams {
            features: vec!["effector".into()],
            history_every: 50,
            history_samples: 100,
            seed: 3,
            ..Default::default()
        })
        .unwrap(),
    )
}

fn gwr() -> Box<dyn Model> {
    Box::new(
        GwrModel::new(GwrParams {
            features: vec!["effector".into()],
            normalize: true,
            a_t: 0.95,
            history_every: 50,
            history_spacing: "uniform".into(),
            history_samples: 100,
            seed: 4,
            ..Default::default()
        })
        .unwrap(),
    )
}

fn stragen(sigma_f: Option<f64>, online: bool) -> Box<dyn Model> {
    Box::new(
        Stragen::new(StragenParams {
            sigma_f,
            online,
            history_every: 50,
            history_spacing: "uniform".into(),
            history_samples: 100,
            seed: 5,
            ..Default::default()
        })
        .unwrap(),
    )
}

#[test]
fn gng_and_gwr_continue_bit_for_bit() {
    let data = two_link(0);
    // 150 < lam = 200: the first call ends before any insertion, and its
    // error decay must still continue as one run. GNG's history is
    // log-spaced (150 and 1200 are records), GWR's uniform.
    for (t1, t2) in [(150, 2850), (1200, 1800)] {
        check_split(gng(), gng(), &data, t1, t2);
        check_split(gwr(), gwr(), &data, t1, t2);
    }
}

#[test]
fn stragen_online_continues_bit_for_bit() {
    let data = two_link(1);
    for (t1, t2) in [(1000, 4000), (3000, 2000)] {
        check_split(
            stragen(Some(4.0), true),
            stragen(Some(4.0), true),
            &data,
            t1,
            t2,
        );
        // Unset sigma_f: the schedule is 2 * t1 / rows, fixed by the first fit.
        let fixed = 2.0 * t1 as f64 / data.n_rows() as f64;
        check_split(
            stragen(Some(fixed), true),
            stragen(None, true),
            &data,
            t1,
            t2,
        );
    }
}

#[test]
fn stragen_offline_continues_bit_for_bit_and_prunes_as_one_fit() {
    let data = two_link(1);
    for (t1, t2) in [(1000, 4000), (3000, 2000)] {
        check_split(
            stragen(Some(4.0), false),
            stragen(Some(4.0), false),
            &data,
            t1,
            t2,
        );
    }
    // The pruning is the one fit(d, t1 + t2) does, report included.
    let mut whole = stragen(Some(4.0), false);
    whole.fit(&data, 5000, &mut go).unwrap();
    let mut split = stragen(Some(4.0), false);
    split.fit(&data, 1000, &mut go).unwrap();
    let first = split.extras()["prune"].clone();
    split.partial_fit(&data, 4000, &mut go).unwrap();
    assert_eq!(whole.extras()["prune"], split.extras()["prune"]);
    assert_ne!(first, split.extras()["prune"]);
}

#[test]
fn partial_fit_on_an_untrained_model_is_fit() {
    let data = two_link(2);
    for (mut a, mut b) in [
        (gng(), gng()),
        (gwr(), gwr()),
        (stragen(None, true), stragen(None, true)),
    ] {
        a.fit(&data, 2000, &mut go).unwrap();
        b.partial_fit(&data, 2000, &mut go).unwrap();
        assert_eq!(fingerprint(&*a), fingerprint(&*b));
    }
}

fn refused(err: StragenError) -> String {
    match err {
        StragenError::InvalidParameter { name, .. } => name,
        other => panic!("{other:?}"),
    }
}

#[test]
fn what_cannot_continue_says_why_and_changes_nothing() {
    let data = two_link(3);
    let other = two_link(4);
    for mut m in [gng(), gwr(), stragen(None, true), stragen(None, false)] {
        m.fit(&data, 1500, &mut go).unwrap();
        let before = fingerprint(&*m);
        // Other states of the layout stream in, STRAGEN's into its
        // babbling pool (on a copy: `m` is checked unchanged below).
        let mut streamed = m.clone_box();
        streamed.partial_fit(&other, 10, &mut go).unwrap();
        // Interrupted, in training or (off-line STRAGEN) in the pruning
        // after it: the model is as it was.
        let offline = m.kind() == "stragen" && !m.extras()["prune"].is_null();
        // Pruning reports from the run's iterations on (1500 + 5000).
        let stops: &[usize] = if offline { &[2000, 6600] } else { &[2000] };
        for &stop in stops {
            let err = m.partial_fit(&data, 5000, &mut |done, _| done < stop);
            assert_eq!(err, Err(StragenError::Interrupted), "{} {stop}", m.kind());
        }
        assert_eq!(fingerprint(&*m), before, "{}", m.kind());
        // A model read back from a file keeps no trainer state.
        let mut loaded = from_json(&to_json(&*m).unwrap()).unwrap();
        let err = loaded.partial_fit(&data, 10, &mut go).unwrap_err();
        assert_eq!(refused(err), "partial_fit");
        // Fitting again starts afresh.
        loaded.fit(&data, 1500, &mut go).unwrap();
        assert_eq!(fingerprint(&*loaded), before);
    }
}
