//! Shared by the integration tests and the benches: the thesis's two-link
//! cloud generated in Rust (the Python package has the real dataset).

use stragen_core::layout::{Group, Layout};
use stragen_core::models::Data;
use stragen_core::sampling::{rng, unit};

/// The thesis's two-link cloud (2.2.3) in radians: elbow, effector, angles.
pub fn two_link(seed: u64) -> Data {
    let mut r = rng(seed);
    let mut raw = Vec::new();
    for i in 0..120 {
        let t1 = (3.0 * i as f64).to_radians();
        let mut t2deg = 0.0;
        while t2deg <= 330.0 {
            let t2 = f64::to_radians(t2deg);
            let (ex, ey) = (2.0 * t1.cos(), 2.0 * t1.sin());
            raw.extend([
                ex,
                ey,
                ex + 1.5 * (t1 + t2).cos(),
                ey + 1.5 * (t1 + t2).sin(),
                t1,
                t2,
            ]);
            t2deg += unit(&mut r) * 30.0;
        }
    }
    let g = |name: &str, cols: [usize; 2]| Group {
        name: name.into(),
        cols: cols.to_vec(),
    };
    let layout = Layout::new(
        6,
        vec![
            g("elbow", [0, 1]),
            g("effector", [2, 3]),
            g("angles", [4, 5]),
        ],
    )
    .unwrap();
    Data::new(raw, layout).unwrap()
}
