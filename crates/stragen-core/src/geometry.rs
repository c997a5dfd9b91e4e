//! Distances and boxes over row-major points: the one definition of the
//! squared distance every search, cost and metric uses, and the per-column
//! metric hook ([`Column`], [`Topology`], [`Metric`]), and the one place
//! that moves values along a column's topology ([`Topology::toward`],
//! [`Topology::midpoint`], [`ColumnSpace`]).

use serde::{Deserialize, Serialize};

/// Squared Euclidean distance; the one definition both searches use.
#[inline(always)]
pub fn sq_dist(a: &[f64], b: &[f64]) -> f64 {
    let mut s = 0.0;
    for (x, y) in a.iter().zip(b) {
        let d = x - y;
        s += d * d;
    }
    s
}

/// Per-column minimum and maximum of row-major `coords`: rows of 1 to 8
/// columns as fixed-size arrays, which the compiler unrolls and takes a
/// pair of columns at a time (a fit computes the box of its data twice,
/// and the loop of run-time length took 13 instructions a value), the
/// same `min` and `max` in the same order either way.
pub fn bounding_box(coords: &[f64], dim: usize) -> (Vec<f64>, Vec<f64>) {
    let (mut lo, mut hi) = match dim {
        1 => fixed_box::<1>(coords),
        2 => fixed_box::<2>(coords),
        3 => fixed_box::<3>(coords),
        4 => fixed_box::<4>(coords),
        5 => fixed_box::<5>(coords),
        6 => fixed_box::<6>(coords),
        7 => fixed_box::<7>(coords),
        8 => fixed_box::<8>(coords),
        _ => any_box(coords, dim),
    };
    if coords.is_empty() {
        lo.fill(0.0);
        hi.fill(0.0);
    }
    (lo, hi)
}

/// [`bounding_box`] of rows of `D` columns.
fn fixed_box<const D: usize>(coords: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut lo = [f64::INFINITY; D];
    let mut hi = [f64::NEG_INFINITY; D];
    for p in coords.chunks_exact(D) {
        if let Some(p) = p.first_chunk::<D>() {
            for a in 0..D {
                lo[a] = lo[a].min(p[a]);
                hi[a] = hi[a].max(p[a]);
            }
        }
    }
    (lo.to_vec(), hi.to_vec())
}

/// [`bounding_box`] of rows of any number of columns.
fn any_box(coords: &[f64], dim: usize) -> (Vec<f64>, Vec<f64>) {
    let mut lo = vec![f64::INFINITY; dim];
    let mut hi = vec![f64::NEG_INFINITY; dim];
    for p in coords.chunks_exact(dim) {
        for a in 0..dim {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    (lo, hi)
}

/// How a column measures differences: on a line, or on a circle (a
/// full-circle revolute joint, whose values `x` and `x + period` are the same
/// state). [`Metric`] is the one place that turns a topology into distances.
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Topology {
    /// A real line: the difference is `a - b`.
    #[default]
    Linear,
    /// A circle of circumference `period` (in the column's units): the
    /// difference is the shorter arc, wrapped into `[-period/2, period/2)`.
    Periodic {
        /// The circumference (`2 pi` for an angle in radians); positive.
        period: f64,
    },
}

// Periods compare by their bits, so that topologies (and layouts) are `Eq`
// and `Hash`; periods are finite and positive, so no NaN comparison arises.
impl PartialEq for Topology {
    fn eq(&self, other: &Topology) -> bool {
        match (self, other) {
            (Topology::Linear, Topology::Linear) => true,
            (Topology::Periodic { period: a }, Topology::Periodic { period: b }) => {
                a.to_bits() == b.to_bits()
            }
            _ => false,
        }
    }
}

impl Eq for Topology {}

impl std::hash::Hash for Topology {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        match self {
            Topology::Linear => 0u8.hash(state),
            Topology::Periodic { period } => {
                1u8.hash(state);
                period.to_bits().hash(state);
            }
        }
    }
}

impl Topology {
    /// The periodic topology of circumference `period`; an error unless
    /// `period` is finite and positive.
    pub fn periodic(period: f64) -> crate::Result<Topology> {
        if period.is_finite() && period > 0.0 {
            Ok(Topology::Periodic { period })
        } else {
            Err(crate::StragenError::param(
                "period",
                period,
                "a finite positive circumference (2 pi for a full-circle joint in radians)",
            ))
        }
    }

    /// The period, or `None` on a line.
    pub fn period(&self) -> Option<f64> {
        match self {
            Topology::Linear => None,
            Topology::Periodic { period } => Some(*period),
        }
    }

    /// The same topology with values multiplied by `factor` (positive): a
    /// period `p` becomes `p * factor`. How a min-max normalisation (value
    /// divided by the column's span) carries a period into learning units.
    pub fn scaled(self, factor: f64) -> Topology {
        match self {
            Topology::Linear => Topology::Linear,
            Topology::Periodic { period } => Topology::Periodic {
                period: period * factor,
            },
        }
    }

    /// The difference `a - b` on this topology.
    #[inline(always)]
    pub fn diff(&self, a: f64, b: f64) -> f64 {
        match self {
            Topology::Linear => a - b,
            Topology::Periodic { period } => wrap(a - b, *period),
        }
    }

    /// `value` moved a fraction `rate` of the way towards `target`:
    /// `value + rate (target - value)` on a line; on a circle along the
    /// shorter arc, the result wrapped back into `[lo, lo + period)`. The
    /// adaptation step of every learner.
    #[inline(always)]
    pub fn toward(&self, value: f64, target: f64, rate: f64, lo: f64) -> f64 {
        match self {
            Topology::Linear => value + rate * (target - value),
            Topology::Periodic { period } => toward_on_circle(value, target, rate, lo, *period),
        }
    }

    /// The point halfway between `a` and `b`: `(a + b) / 2` on a line; on a
    /// circle the middle of the shorter arc from `a` (of the arc towards
    /// `-period/2` for a half turn), wrapped into `[lo, lo + period)`. Where
    /// GNG and GCS insert a node between two, GWR between a node and a
    /// signal.
    #[inline(always)]
    pub fn midpoint(&self, a: f64, b: f64, lo: f64) -> f64 {
        match self {
            Topology::Linear => (a + b) / 2.0,
            Topology::Periodic { period } => wrap_into(a + wrap(b - a, *period) / 2.0, lo, *period),
        }
    }
}

/// [`Topology::toward`] on a circle of circumference `period`.
#[inline(always)]
fn toward_on_circle(value: f64, target: f64, rate: f64, lo: f64, period: f64) -> f64 {
    wrap_into(value + rate * wrap(target - value, period), lo, period)
}

/// [`toward_on_circle`] on `N` circles at once: each value's difference
/// to its target one turn off at most, and each move within its range (a
/// node's move, but where it crosses a seam), the common case, computed
/// lane by lane without a branch, the same operations in the same order;
/// any other case goes column by column.
#[inline(always)]
fn toward_on_circles<const N: usize>(
    value: [f64; N],
    target: [f64; N],
    rate: f64,
    circles: &[Circle; N],
) -> [f64; N] {
    #[cfg(target_arch = "x86_64")]
    if N == 2 {
        // Two circles (the two-link arm's angles) in one register.
        let [a, b] = [&circles[0], &circles[1]];
        let bounds = [
            [a.period, b.period],
            [a.half, b.half],
            [a.lo, b.lo],
            [a.hi, b.hi],
        ];
        let pair = |v: &[f64; N]| [v[0], v[1]];
        return match crate::column_pairs::toward_on_two_circles(
            pair(&value),
            pair(&target),
            rate,
            bounds,
        ) {
            Some(m) => std::array::from_fn(|j| m[j]),
            None => toward_on_circles_one_by_one(value, target, rate, circles),
        };
    }
    let mut moved = [0.0; N];
    let mut common = true;
    for (j, c) in circles.iter().enumerate() {
        let d = target[j] - value[j];
        let turns = f64::from(u8::from(d >= c.half)) - f64::from(u8::from(d < -c.half));
        let once = d - c.period * turns;
        let m = value[j] + rate * once;
        common &= (once >= -c.half) & (once < c.half) & (m >= c.lo) & (m < c.hi);
        moved[j] = m;
    }
    if common {
        moved
    } else {
        toward_on_circles_one_by_one(value, target, rate, circles)
    }
}

/// [`toward_on_circles`] outside the common case, apart so that its
/// general wraps leave the common case's registers alone.
#[cold]
#[inline(never)]
fn toward_on_circles_one_by_one<const N: usize>(
    value: [f64; N],
    target: [f64; N],
    rate: f64,
    circles: &[Circle; N],
) -> [f64; N] {
    std::array::from_fn(|j| {
        let c = &circles[j];
        toward_on_circle(value[j], target[j], rate, c.lo, c.period)
    })
}

/// `x` shifted by whole periods into `[lo, lo + period)` (`period > 0`).
#[inline(always)]
pub fn wrap_into(x: f64, lo: f64, period: f64) -> f64 {
    let hi = lo + period;
    if x >= lo && x < hi {
        return x;
    }
    // One turn out: a move or a midpoint that crossed the seam.
    let once = if x >= hi { x - period } else { x + period };
    if once >= lo && once < hi {
        return once;
    }
    let r = x - period * ((x - lo) / period).floor();
    // Rounding may land on the excluded end or just outside the range; a
    // value that far out is within rounding of `lo` (the same point).
    let r = if r >= hi { r - period } else { r };
    if r >= lo && r < hi {
        r
    } else {
        lo
    }
}

/// `d` wrapped into `[-period/2, period/2)`: the shorter arc of a circle of
/// circumference `period` (a half turn counts as `-period/2`).
#[inline(always)]
pub fn wrap(d: f64, period: f64) -> f64 {
    let half = 0.5 * period;
    // In range, or one turn off (the difference of two values in one
    // period's range), without a branch on which: a scan meets either at
    // random. `d - period * 0` is `d` itself, zeros keeping their sign.
    let turns = f64::from(u8::from(d >= half)) - f64::from(u8::from(d < -half));
    let once = d - period * turns;
    if (-half..half).contains(&once) {
        return once;
    }
    let r = d - period * ((d + half) / period).floor();
    // Rounding may land on the excluded end or just outside the interval.
    if r >= half {
        r - period
    } else if r < -half {
        r + period
    } else {
        r
    }
}

/// What a column of the state vector is: its unit and its topology.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Column {
    /// The unit of the column's values (`"m"`, `"rad"`, ...); empty when
    /// unknown.
    pub unit: String,
    /// How differences are measured on the column.
    pub topology: Topology,
}

/// The columns of a state vector as a learner moves along them: each
/// column's [`Topology`] and, on a periodic column, the start `lo` of the
/// range `[lo, lo + period)` its values are kept in (the learners take the
/// column's smallest training value, so that nodes stay in the range of
/// the data). [`ColumnSpace::move_toward`] and [`ColumnSpace::midpoint_into`]
/// are the adaptation and insertion steps of every learner; while every
/// column is linear they are the plain straight-line formulas, bit for bit.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ColumnSpace {
    topologies: Vec<Topology>,
    lo: Vec<f64>,
    /// The periodic columns alone, in order (the moves' fast lookup).
    circles: Vec<Circle>,
    linear: bool,
}

/// A periodic column of a [`ColumnSpace`]: its index, circumference and
/// range `[lo, hi)`, and half its circumference (the bounds
/// [`toward_on_circle`] computes, computed once).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Circle {
    col: usize,
    period: f64,
    half: f64,
    lo: f64,
    hi: f64,
}

/// A space's `N` periodic columns, copied out of it for a run of moves
/// ([`ColumnSpace::fixed_circles`]): a loop over a winner's neighbours
/// reads them from registers, where the space's own list was read again
/// on every node (the stores of each move might, for all the compiler
/// knew, have changed it).
#[derive(Debug, Clone, Copy)]
pub(crate) struct FixedCircles<const N: usize> {
    circles: [Circle; N],
    /// The row's values on the circles, read once for the run.
    target: [f64; N],
}

impl<const N: usize> FixedCircles<N> {
    /// [`ColumnSpace::move_toward`] on a whole row `w` towards the row
    /// `x` the circles were taken for: the `N` periodic columns moved
    /// together, every column then moved straight (the fixed-size move) and
    /// the periodic ones written over.
    #[inline(always)]
    pub(crate) fn move_row(&self, w: &mut [f64], x: &[f64], rate: f64) {
        let value: [f64; N] = std::array::from_fn(|j| w[self.circles[j].col]);
        let moved = toward_on_circles(value, self.target, rate, &self.circles);
        move_linear(w, x, rate);
        for (c, m) in self.circles.iter().zip(moved) {
            w[c.col] = m;
        }
    }
}

impl ColumnSpace {
    /// `dim` linear columns.
    pub fn linear(dim: usize) -> ColumnSpace {
        ColumnSpace {
            topologies: vec![Topology::Linear; dim],
            lo: vec![0.0; dim],
            circles: Vec::new(),
            linear: true,
        }
    }

    /// Columns of the given topologies whose periodic values are kept in
    /// `[lo[c], lo[c] + period)`; `lo` has one entry per column (ignored on
    /// a linear column).
    pub fn new(topologies: Vec<Topology>, lo: Vec<f64>) -> crate::Result<ColumnSpace> {
        if lo.len() != topologies.len() {
            return Err(crate::StragenError::Shape {
                what: "range starts".into(),
                got: format!("{} values", lo.len()),
                expected: format!("{} values, one per column", topologies.len()),
            });
        }
        for (c, (t, &l)) in topologies.iter().zip(&lo).enumerate() {
            if let Some(p) = t.period() {
                // What Topology::periodic checks, for a variant built by hand.
                Topology::periodic(p)?;
            }
            if t.period().is_some() && !l.is_finite() {
                return Err(crate::StragenError::param(
                    &format!("lo[{c}]"),
                    l,
                    "a finite start of the periodic column's range",
                ));
            }
        }
        let linear = topologies.iter().all(|t| *t == Topology::Linear);
        let circles = topologies
            .iter()
            .zip(&lo)
            .enumerate()
            .filter_map(|(col, (t, &lo))| {
                t.period().map(|period| Circle {
                    col,
                    period,
                    half: 0.5 * period,
                    lo,
                    hi: lo + period,
                })
            })
            .collect();
        Ok(ColumnSpace {
            topologies,
            lo,
            circles,
            linear,
        })
    }

    /// Number of columns.
    pub fn dim(&self) -> usize {
        self.topologies.len()
    }

    /// Whether every column is linear.
    #[inline(always)]
    pub fn is_linear(&self) -> bool {
        self.linear
    }

    /// The number of periodic columns.
    #[inline(always)]
    pub fn n_circles(&self) -> usize {
        self.circles.len()
    }

    /// The columns' topologies, in order.
    pub fn topologies(&self) -> &[Topology] {
        &self.topologies
    }

    /// The start of each column's range (meaningful on periodic columns).
    pub fn range_starts(&self) -> &[f64] {
        &self.lo
    }

    /// The metric over columns `cols`, in order.
    pub fn metric(&self, cols: &[usize]) -> Metric {
        Metric::new(
            cols.iter()
                .map(|&c| self.topologies.get(c).copied().unwrap_or_default())
                .collect(),
        )
    }

    /// The difference `a - b` on column `c` (the shorter arc on a periodic
    /// column).
    #[inline(always)]
    pub fn diff(&self, c: usize, a: f64, b: f64) -> f64 {
        if self.linear {
            return a - b;
        }
        match self.topologies.get(c) {
            Some(t) => t.diff(a, b),
            None => a - b,
        }
    }

    /// Moves `w` a fraction `rate` of the way towards `x`, column by column
    /// ([`Topology::toward`]): `w += rate (x - w)` while every column is
    /// linear.
    #[inline]
    pub fn move_toward(&self, w: &mut [f64], x: &[f64], rate: f64) {
        if self.linear {
            move_linear(w, x, rate);
        } else {
            self.move_on_circles(w, x, rate);
        }
    }

    /// [`ColumnSpace::move_toward`] with a periodic column: apart, so that
    /// the linear move stays small where the learners inline it. Up to
    /// four periodic columns take the fixed-size path
    /// ([`ColumnSpace::move_on_fixed_circles`]), more column by column.
    #[inline(never)]
    fn move_on_circles(&self, w: &mut [f64], x: &[f64], rate: f64) {
        match self.circles.len() {
            1 => self.move_on_fixed_circles::<1>(w, x, rate),
            2 => self.move_on_fixed_circles::<2>(w, x, rate),
            3 => self.move_on_fixed_circles::<3>(w, x, rate),
            4 => self.move_on_fixed_circles::<4>(w, x, rate),
            _ => self.move_column_by_column(w, x, rate),
        }
    }

    /// [`FixedCircles::move_row`] where the space has exactly `N` periodic
    /// columns and `w` and `x` are whole rows, else column by column: the
    /// values of [`Topology::toward`] column by column either way, the
    /// first without a branch on each column's topology. That loop was a
    /// fifth of a default GNG fit on the two-link dataset, whose angles are
    /// periodic (169 instructions a node's move).
    #[inline(always)]
    pub(crate) fn move_on_fixed_circles<const N: usize>(
        &self,
        w: &mut [f64],
        x: &[f64],
        rate: f64,
    ) {
        match self.fixed_circles::<N>(x) {
            Some(circles) if w.len() == self.dim() => circles.move_row(w, x, rate),
            _ => self.move_column_by_column(w, x, rate),
        }
    }

    /// The space's periodic columns copied out for moves towards `x`:
    /// `None` unless the space has exactly `N` and `x` is a whole row.
    #[inline(always)]
    pub(crate) fn fixed_circles<const N: usize>(&self, x: &[f64]) -> Option<FixedCircles<N>> {
        let circles = <[Circle; N]>::try_from(self.circles.as_slice()).ok()?;
        if x.len() != self.dim() {
            return None;
        }
        let target = std::array::from_fn(|j| x[circles[j].col]);
        Some(FixedCircles { circles, target })
    }

    /// [`ColumnSpace::move_toward`] column by column ([`Topology::toward`]).
    fn move_column_by_column(&self, w: &mut [f64], x: &[f64], rate: f64) {
        for (c, (w, &xv)) in w.iter_mut().zip(x).enumerate() {
            if let (Some(t), Some(&lo)) = (self.topologies.get(c), self.lo.get(c)) {
                *w = t.toward(*w, xv, rate, lo);
            }
        }
    }

    /// The point halfway between `a` and `b` into `out`, column by column
    /// ([`Topology::midpoint`]): `(a + b) / 2` while every column is linear.
    pub fn midpoint_into(&self, a: &[f64], b: &[f64], out: &mut [f64]) {
        for (c, ((o, &x), &y)) in out.iter_mut().zip(a).zip(b).enumerate() {
            *o = match (self.topologies.get(c), self.lo.get(c)) {
                (Some(t), Some(&lo)) => t.midpoint(x, y, lo),
                _ => (x + y) / 2.0,
            };
        }
    }
}

/// `w += rate (x - w)` on every column of `w`: a loop of fixed length for
/// 1 to 8 columns, which the compiler unrolls (a GNG step moves the winner
/// and its neighbours, several hundred thousand moves a fit, where the
/// loop of run-time length cost about 90 instructions a 6-column move).
#[inline(always)]
pub(crate) fn move_linear(w: &mut [f64], x: &[f64], rate: f64) {
    #[inline(always)]
    fn fixed<const D: usize>(w: &mut [f64], x: &[f64], rate: f64) {
        if let (Some(w), Some(x)) = (w.first_chunk_mut::<D>(), x.first_chunk::<D>()) {
            crate::column_pairs::move_linear(w, x, rate);
        }
    }
    match w.len().min(x.len()) {
        1 => fixed::<1>(w, x, rate),
        2 => fixed::<2>(w, x, rate),
        3 => fixed::<3>(w, x, rate),
        4 => fixed::<4>(w, x, rate),
        5 => fixed::<5>(w, x, rate),
        6 => fixed::<6>(w, x, rate),
        7 => fixed::<7>(w, x, rate),
        8 => fixed::<8>(w, x, rate),
        _ => {
            for (w, &xv) in w.iter_mut().zip(x) {
                *w += rate * (xv - *w);
            }
        }
    }
}

/// Distances over a set of columns, following their [`Topology`]: the one
/// place that knows about column topology. While every column is linear
/// ([`Metric::is_euclidean`]) each method is the plain Euclidean one
/// ([`sq_dist`], `a - b`, `a + t (b - a)`), bit for bit, and searches keep
/// their Euclidean fast path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Metric {
    topologies: Vec<Topology>,
    euclidean: bool,
}

impl Metric {
    /// The metric of columns with the given topologies, in order.
    pub fn new(topologies: Vec<Topology>) -> Metric {
        let euclidean = topologies.iter().all(|t| *t == Topology::Linear);
        Metric {
            topologies,
            euclidean,
        }
    }

    /// The Euclidean metric on `dim` linear columns.
    pub fn euclidean(dim: usize) -> Metric {
        Metric::new(vec![Topology::Linear; dim])
    }

    /// Number of columns.
    pub fn dim(&self) -> usize {
        self.topologies.len()
    }

    /// The columns' topologies, in order.
    pub fn topologies(&self) -> &[Topology] {
        &self.topologies
    }

    /// Whether every column is linear, so that [`sq_dist`] is the distance.
    #[inline(always)]
    pub fn is_euclidean(&self) -> bool {
        self.euclidean
    }

    /// The metric with column `k`'s values multiplied by `factors[k]` (see
    /// [`Topology::scaled`]): the same metric in normalised units.
    pub fn scaled(&self, factors: &[f64]) -> Metric {
        Metric::new(
            self.topologies
                .iter()
                .zip(factors)
                .map(|(t, &f)| t.scaled(f))
                .collect(),
        )
    }

    /// The difference `a - b` on column `k` of the metric (the shorter arc
    /// on a periodic column).
    #[inline(always)]
    pub fn diff(&self, k: usize, a: f64, b: f64) -> f64 {
        match self.topologies.get(k) {
            Some(t) => t.diff(a, b),
            None => a - b,
        }
    }

    /// The difference vector `a - b` into `out`, column by column.
    pub fn diff_into(&self, a: &[f64], b: &[f64], out: &mut [f64]) {
        for (k, ((o, x), y)) in out.iter_mut().zip(a).zip(b).enumerate() {
            *o = self.diff(k, *x, *y);
        }
    }

    /// Squared distance between two points of the metric's columns.
    #[inline(always)]
    pub fn sq_dist(&self, a: &[f64], b: &[f64]) -> f64 {
        if self.euclidean {
            return sq_dist(a, b);
        }
        let mut s = 0.0;
        for (k, (x, y)) in a.iter().zip(b).enumerate() {
            let d = self.diff(k, *x, *y);
            s += d * d;
        }
        s
    }

    /// The point a fraction `t` of the way from `a` to `b` into `out`:
    /// `a + t (b - a)`, along the shorter arc on a periodic column. The value
    /// is not wrapped back into a range: at `t = 1` it may differ from `b` by
    /// a whole period, so that interpolated rows stay continuous.
    pub fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        for (k, ((o, x), y)) in out.iter_mut().zip(a).zip(b).enumerate() {
            *o = x + t * self.diff(k, *y, *x);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_and_box() {
        assert_eq!(sq_dist(&[0.0, 0.0], &[3.0, 4.0]), 25.0);
        let (lo, hi) = bounding_box(&[1.0, 5.0, -2.0, 7.0], 2);
        assert_eq!((lo, hi), (vec![-2.0, 5.0], vec![1.0, 7.0]));
        assert_eq!(bounding_box(&[], 2), (vec![0.0; 2], vec![0.0; 2]));
    }

    /// The fixed-size boxes are the loop of run-time length's, bit for bit,
    /// for 1 to 10 columns, with signed zeros and NaN among the values.
    #[test]
    fn boxes_of_every_width_are_the_plain_loop() {
        let mut r = crate::sampling::rng(3);
        for dim in 1..=10 {
            let coords: Vec<f64> = (0..37 * dim)
                .map(|k| match k % 11 {
                    3 => 0.0,
                    5 => -0.0,
                    7 if k % 3 == 0 => f64::NAN,
                    _ => crate::sampling::unit(&mut r) * 4.0 - 2.0,
                })
                .collect();
            let bits = |(lo, hi): (Vec<f64>, Vec<f64>)| {
                let b = |v: Vec<f64>| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                (b(lo), b(hi))
            };
            assert_eq!(
                bits(bounding_box(&coords, dim)),
                bits(any_box(&coords, dim)),
                "{dim} columns"
            );
        }
    }

    #[test]
    fn linear_columns_give_the_euclidean_fast_path() {
        let m = Metric::euclidean(2);
        assert!(m.is_euclidean());
        let (a, b) = ([0.25, -1.0], [3.5, 2.0]);
        assert_eq!(m.sq_dist(&a, &b).to_bits(), sq_dist(&a, &b).to_bits());
        assert_eq!(m.diff(1, 2.0, 0.5), 1.5);
    }

    #[test]
    fn periodic_columns_take_the_shorter_arc() {
        use std::f64::consts::PI;
        let tau = 2.0 * PI;
        let m = Metric::new(vec![Topology::Linear, Topology::periodic(tau).unwrap()]);
        assert!(!m.is_euclidean());
        // 355 deg and 5 deg are 10 deg apart, not 350.
        let (a, b) = (355f64.to_radians(), 5f64.to_radians());
        assert!((m.diff(1, a, b) + 10f64.to_radians()).abs() < 1e-12);
        assert!((m.diff(1, b, a) - 10f64.to_radians()).abs() < 1e-12);
        assert_eq!(m.diff(0, a, b), a - b);
        // A half turn is -period/2; whole turns vanish.
        assert_eq!(wrap(PI, tau), -PI);
        assert_eq!(wrap(-PI, tau), -PI);
        assert_eq!(wrap(3.0 * tau + 0.5, tau), 0.5 + 3.0 * tau - 3.0 * tau);
        for k in -50..50 {
            let d = k as f64 * 0.37;
            let w = wrap(d, tau);
            assert!((-PI..PI).contains(&w), "{d} -> {w}");
            let turns = (d - w) / tau;
            assert!((turns - turns.round()).abs() < 1e-9, "{d} -> {w}");
        }
        let (p, q) = ([1.0, a], [3.0, b]);
        let sq = m.sq_dist(&p, &q);
        assert!((sq - (4.0 + 10f64.to_radians().powi(2))).abs() < 1e-12);
        let mut d = [0.0; 2];
        m.diff_into(&q, &p, &mut d);
        assert!((d[0] - 2.0).abs() < 1e-15 && (d[1] - 10f64.to_radians()).abs() < 1e-12);
        // Halfway from 355 deg to 5 deg passes through 360 deg, not 180.
        let mut mid = [0.0; 2];
        m.interpolate(&p, &q, 0.5, &mut mid);
        assert_eq!(mid[0], 2.0);
        assert!((mid[1] - tau).abs() < 1e-12);
        // Normalised units: a span of pi makes the period 2.
        let n = m.scaled(&[0.5, 1.0 / PI]);
        assert_eq!(n.topologies()[1].period(), Some(tau / PI));
        assert_eq!(n.topologies()[0], Topology::Linear);
        assert!(Topology::periodic(0.0).is_err());
        assert!(Topology::periodic(f64::NAN).is_err());
        let err = Topology::periodic(-1.0).unwrap_err().to_string();
        assert!(err.contains("period") && err.contains("-1"), "{err}");
    }

    #[test]
    fn adaptation_follows_the_shorter_arc_and_stays_in_range() {
        use std::f64::consts::{PI, TAU};
        let circle = Topology::periodic(TAU).unwrap();
        let lo = -PI;
        // From 170 deg towards -170 deg: through 180, not back through 0.
        let (a, b) = (170f64.to_radians(), -170f64.to_radians());
        let half = circle.toward(a, b, 0.5, lo);
        assert!((half - (-PI)).abs() < 1e-12, "{half}");
        let quarter = circle.toward(a, b, 0.25, lo);
        assert!((quarter - 175f64.to_radians()).abs() < 1e-12, "{quarter}");
        // Past the seam the value comes back into [lo, lo + period).
        let past = circle.toward(a, b, 0.75, lo);
        assert!((past - (-175f64.to_radians())).abs() < 1e-12, "{past}");
        // rate 1 lands on the target, rate 0 stays.
        assert!((circle.toward(a, b, 1.0, lo) - b).abs() < 1e-12);
        assert_eq!(circle.toward(a, b, 0.0, lo), a);
        // Midpoints along the shorter arc, either way round.
        assert!((circle.midpoint(a, b, lo) + PI).abs() < 1e-12);
        assert!((circle.midpoint(b, a, lo) + PI).abs() < 1e-12);
        assert!((circle.midpoint(0.2, 0.6, lo) - 0.4).abs() < 1e-15);
        // A range that does not start at -pi: [0, 2 pi).
        let m = circle.midpoint(0.1, TAU - 0.3, 0.0);
        assert!((m - (TAU - 0.1)).abs() < 1e-12, "{m}");
        // The line keeps the straight formulas, bit for bit.
        let line = Topology::Linear;
        assert_eq!(line.toward(1.0, 3.0, 0.3, 0.0), 1.0 + 0.3 * (3.0 - 1.0));
        assert_eq!(line.midpoint(1.0, 4.0, 0.0), 2.5);
        // Random moves: the result is in range, on the shorter arc, and the
        // distance to the target shrinks by the factor (1 - rate).
        use rand::{Rng, SeedableRng};
        let mut r = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(4);
        let u = |r: &mut rand_xoshiro::Xoshiro256PlusPlus| r.random::<f64>();
        for _ in 0..10_000 {
            let period = 0.5 + 5.0 * u(&mut r);
            let c = Topology::periodic(period).unwrap();
            let lo = 4.0 * u(&mut r) - 2.0;
            let (v, t) = (lo + period * u(&mut r), lo + period * u(&mut r));
            let rate = u(&mut r);
            let got = c.toward(v, t, rate, lo);
            assert!(
                got >= lo && got < lo + period,
                "{got} outside [{lo}, {})",
                lo + period
            );
            let before = c.diff(t, v).abs();
            let after = c.diff(t, got).abs();
            assert!(
                (after - (1.0 - rate) * before).abs() < 1e-9,
                "{before} {after} {rate}"
            );
            // The edges of the range stay in it.
            for x in [
                lo,
                lo + period,
                lo - period,
                lo + period * (1.0 - 1e-16),
                -1e-300,
            ] {
                let w = wrap_into(x, lo, period);
                assert!(w >= lo && w < lo + period, "{x} -> {w}");
                assert!(c.diff(w, x).abs() < 1e-9, "{x} -> {w}");
            }
            let m = c.midpoint(v, t, lo);
            assert!(m >= lo && m < lo + period);
            assert!((c.diff(m, v).abs() - c.diff(t, m).abs()).abs() < 1e-9);
            assert!((2.0 * c.diff(m, v).abs() - before).abs() < 1e-9);
        }
    }

    /// The fixed-length moves give the plain loop's bits at every length.
    #[test]
    fn linear_moves_of_every_length_are_the_plain_loop() {
        for dim in 0..12 {
            let x: Vec<f64> = (0..dim).map(|k| 0.3 * k as f64 - 1.1).collect();
            let mut w: Vec<f64> = (0..dim).map(|k| 1.7 / (k as f64 + 0.9)).collect();
            let mut want = w.clone();
            for (w, &xv) in want.iter_mut().zip(&x) {
                *w += 0.007 * (xv - *w);
            }
            ColumnSpace::linear(dim).move_toward(&mut w, &x, 0.007);
            let bits = |v: &[f64]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&w), bits(&want), "{dim} columns");
        }
    }

    /// With a periodic column, a move of any length is each column's
    /// `Topology::toward`, bit for bit: within a range, across the seam
    /// and out of a range, with 1 to 10 periodic columns (the fixed-size
    /// path's one to four, and past them).
    #[test]
    fn moves_on_circles_of_every_length_are_each_columns_toward() {
        use std::f64::consts::PI;
        for dim in 1..16 {
            let topologies: Vec<Topology> = (0..dim)
                .map(|k| match k % 3 {
                    0 => Topology::Linear,
                    1 => Topology::periodic(2.0 * PI).unwrap(),
                    _ => Topology::periodic(1.5).unwrap(),
                })
                .collect();
            let span = |k: usize| topologies[k].period().unwrap_or(1.0);
            let lo: Vec<f64> = (0..dim).map(|k| -0.4 * k as f64).collect();
            let space = ColumnSpace::new(topologies.clone(), lo.clone()).unwrap();
            // (value, target) a column: near the ends of the range, a
            // short arc; near its start, a target near its end (the move
            // crosses the seam backwards); one column out of its range.
            let cases: [&dyn Fn(usize) -> (f64, f64); 3] = [
                &|k| {
                    (
                        lo[k] + 0.05 * (k + 1) as f64,
                        lo[k] + 1.45 - 0.01 * k as f64,
                    )
                },
                &|k| (lo[k] + 0.01, lo[k] + span(k) - 0.2),
                &|k| match k {
                    1 => (lo[k] + 1.9 * span(k), lo[k] + 0.1 * span(k)),
                    _ => (lo[k] + 0.3, lo[k] + 0.6),
                },
            ];
            for (case, at) in cases.iter().enumerate() {
                // A rate past 1 as well, where a move out of a range may
                // land in it.
                for rate in [0.1, 0.5, 0.9, 1.5] {
                    let (mut w, x): (Vec<f64>, Vec<f64>) = (0..dim).map(at).unzip();
                    let want: Vec<u64> = (0..dim)
                        .map(|k| topologies[k].toward(w[k], x[k], rate, lo[k]).to_bits())
                        .collect();
                    space.move_toward(&mut w, &x, rate);
                    let got: Vec<u64> = w.iter().map(|v| v.to_bits()).collect();
                    assert_eq!(got, want, "{dim} columns, case {case}, rate {rate}");
                }
            }
        }
    }

    /// The fixed-size path asked for fewer periodic columns than the space
    /// has still moves every column by its own topology.
    #[test]
    fn a_fixed_circle_count_other_than_the_spaces_moves_column_by_column() {
        let circle = Topology::periodic(1.5).unwrap();
        let topologies = vec![circle, Topology::Linear, circle, circle];
        let lo = vec![-0.75; 4];
        let space = ColumnSpace::new(topologies.clone(), lo.clone()).unwrap();
        let x = [0.7, 0.3, 0.7, -0.7];
        let start = [-0.7, 0.1, 0.6, 0.7];
        let want: Vec<u64> = (0..4)
            .map(|k| topologies[k].toward(start[k], x[k], 0.5, lo[k]).to_bits())
            .collect();
        let bits = |w: [f64; 4]| w.map(f64::to_bits).to_vec();
        let (mut one, mut two) = (start, start);
        space.move_on_fixed_circles::<1>(&mut one, &x, 0.5);
        space.move_on_fixed_circles::<2>(&mut two, &x, 0.5);
        assert_eq!(bits(one), want);
        assert_eq!(bits(two), want);
    }

    #[test]
    fn a_column_space_moves_each_column_by_its_topology() {
        use std::f64::consts::{PI, TAU};
        let lin = ColumnSpace::linear(2);
        assert!(lin.is_linear());
        let mut w = [1.0, -2.0];
        lin.move_toward(&mut w, &[3.0, 2.0], 0.25);
        assert_eq!(w, [1.0 + 0.25 * 2.0, -2.0 + 0.25 * 4.0]);
        let circle = Topology::periodic(TAU).unwrap();
        let space = ColumnSpace::new(vec![Topology::Linear, circle], vec![0.0, -PI]).unwrap();
        assert!(!space.is_linear());
        let mut w = [1.0, 3.0];
        space.move_toward(&mut w, &[3.0, -3.0], 0.5);
        assert_eq!(w[0], 2.0);
        assert!((w[1] - (-PI)).abs() < 1e-12, "{}", w[1]);
        let mut mid = [0.0; 2];
        space.midpoint_into(&[1.0, 3.0], &[3.0, -3.0], &mut mid);
        assert_eq!(mid[0], 2.0);
        assert!((mid[1] + PI).abs() < 1e-12);
        assert!((space.diff(1, 3.0, -3.0) - (6.0 - TAU)).abs() < 1e-12);
        assert_eq!(space.metric(&[1]).topologies(), &[circle]);
        assert!(space.metric(&[0]).is_euclidean());
        assert!(ColumnSpace::new(vec![circle], vec![]).is_err());
        let err = ColumnSpace::new(vec![circle], vec![f64::NAN]).unwrap_err();
        assert!(err.to_string().contains("lo[0]"), "{err}");
        let flat = Topology::Periodic { period: 0.0 };
        assert!(ColumnSpace::new(vec![flat], vec![0.0]).is_err());
    }

    #[test]
    fn topology_round_trips_through_json() {
        let c = Column {
            unit: "rad".into(),
            topology: Topology::periodic(std::f64::consts::TAU).unwrap(),
        };
        let json = serde_json::to_string(&c).unwrap();
        assert_eq!(serde_json::from_str::<Column>(&json).unwrap(), c);
        let lin: Column = serde_json::from_str(r#"{"unit": "m"}"#).unwrap();
        assert_eq!(lin.topology, Topology::Linear);
    }
}
