//! The history's cost as a ratio, measured so that a noisy machine does not
//! decide it: `cargo bench --bench history_ratio [-- ROUNDS]`.
//!
//! Each round fits the two-link cloud for 40 000 iterations twice, with the
//! default history (log-spaced records from iteration 500, 1000 validation
//! samples) and with the history off, one right after the other; the ratio
//! of the pair is taken within the round, and the median of the rounds'
//! ratios reported, with their quartiles and the median and least times.
//! A slow spell of the machine (on shared 2-core hosts the same binary has
//! run a third slower for seconds at a time) slows both fits of a round,
//! and moves the ratio little. STRAGEN and GNG on the effector (issue
//! "speed", item 1: at most 1.2).
//!
//! `once MODEL EVERY` (`stragen` or `gng`, 500 or 0) runs one fit and
//! nothing else, for an instruction count under
//! `valgrind --tool=callgrind`.

#[path = "../crates/stragen-core/tests/common/mod.rs"]
mod common;

use std::hint::black_box;
use std::time::Instant;
use stragen_core::models::gng::{GngModel, GngParams};
use stragen_core::models::stragen::{Stragen, StragenParams};
use stragen_core::models::{Data, Model};

/// Milliseconds of one 40 000-iteration fit, a record every `every`
/// iterations (0: no history).
fn fit_ms(model: &str, every: usize, data: &Data) -> f64 {
    let start = Instant::now();
    let mut m: Box<dyn Model> = if model == "stragen" {
        Box::new(
            Stragen::new(StragenParams {
                history_every: every,
                ..Default::default()
            })
            .unwrap(),
        )
    } else {
        Box::new(
            GngModel::new(GngParams {
                features: vec!["effector".into()],
                history_every: every,
                ..Default::default()
            })
            .unwrap(),
        )
    };
    m.fit(data, 40_000, &mut |_, _| true).unwrap();
    black_box(m.network().map(|n| n.n_nodes()));
    start.elapsed().as_secs_f64() * 1e3
}

fn sorted(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    // `once MODEL EVERY`: one fit, for an instruction count
    // (`valgrind --tool=callgrind BENCH_BINARY once stragen 500`).
    if let [_, once, model, every, ..] = &args[..] {
        if once == "once" {
            let every = every.parse().expect("EVERY: a number of iterations");
            fit_ms(model, every, &common::two_link(0));
            return;
        }
    }
    // `cargo bench` passes `--bench`; a number among the arguments sets
    // the rounds.
    let rounds = std::env::args()
        .filter_map(|a| a.parse::<usize>().ok())
        .next()
        .unwrap_or(30)
        .max(4);
    let data = common::two_link(0);
    println!("{rounds} rounds of (default, off), two-link, 40 000 iterations");
    for model in ["stragen", "gng"] {
        let (mut on, mut off, mut ratio) = (Vec::new(), Vec::new(), Vec::new());
        for _ in 0..rounds {
            let a = fit_ms(model, 500, &data);
            let b = fit_ms(model, 0, &data);
            on.push(a);
            off.push(b);
            ratio.push(a / b);
        }
        let (on, off, ratio) = (sorted(on), sorted(off), sorted(ratio));
        let (q1, mid, q3) = (rounds / 4, rounds / 2, 3 * rounds / 4);
        println!(
            "{model}: default / off {:.3} (quartiles {:.3}-{:.3}); default {:.2} ms (least {:.2}), off {:.2} ms (least {:.2})",
            ratio[mid], ratio[q1], ratio[q3], on[mid], on[0], off[mid], off[0]
        );
    }
}
