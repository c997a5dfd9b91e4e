//! The grid's cells laid out flat. An occupied cell owns a bucket of
//! [`SLOTS`] points held in place, their coordinates column by column, so
//! a query reads a cell's points from one or two cache lines, four at a
//! time; every empty cell shares bucket 0, whose slots stay free, so a
//! query reads it without a branch (docs/design.md, "Maps in 1 to 4
//! dimensions"). A cell's points past its slots spill into a side list,
//! read one by one. An empty cell costs one `u32`.
//!
//! Each point's copy is the one its index holds, bit for bit: the grid
//! writes it on every insert and move.

/// Points a bucket holds in place: one AVX2 vector a column.
pub(super) const SLOTS: usize = 4;

/// The bucket every empty cell names.
const EMPTY: u32 = 0;
/// A bucket without a spill.
const NO_SPILL: u32 = u32::MAX;

/// A cell's points past its bucket's slots, in the order they came.
#[derive(Debug, Clone, Default)]
struct Spill {
    ids: Vec<u32>,
    coords: Vec<f64>,
}

/// The points of every cell of a grid, by cell. A point sits at a
/// position of its cell: `0..SLOTS` in its bucket's slots, then in the
/// cell's spill.
#[derive(Debug, Clone)]
pub(super) struct Cells {
    dim: usize,
    /// Each cell's bucket ([`EMPTY`] while it holds no point).
    bucket_of: Vec<u32>,
    /// Bucket `b`, axis `a`, slot `j` at `(b * dim + a) * SLOTS + j`; NaN in
    /// a free slot, which no comparison of the search accepts.
    coords: Vec<f64>,
    /// Bucket `b`'s ids, slot `j` at `b * SLOTS + j`.
    ids: Vec<u32>,
    /// Points of each bucket's cell, its slots' and its spill's.
    lens: Vec<u32>,
    /// Buckets given back by cells that emptied.
    free: Vec<u32>,
    /// Each bucket's spill ([`NO_SPILL`] while its cell holds at most
    /// [`SLOTS`] points).
    spill_of: Vec<u32>,
    /// The spills, some given back (empty, listed in `free_spills`).
    spills: Vec<Spill>,
    free_spills: Vec<u32>,
}

impl Cells {
    /// `n` empty cells of points with `dim` columns.
    pub(super) fn new(n: usize, dim: usize) -> Cells {
        Cells {
            dim,
            bucket_of: vec![EMPTY; n],
            coords: vec![f64::NAN; dim * SLOTS],
            ids: vec![u32::MAX; SLOTS],
            lens: vec![0],
            free: Vec::new(),
            spill_of: vec![NO_SPILL],
            spills: Vec::new(),
            free_spills: Vec::new(),
        }
    }

    /// Whether some cell holds more than [`SLOTS`] points.
    #[inline(always)]
    pub(super) fn any_spill(&self) -> bool {
        self.spills.len() > self.free_spills.len()
    }

    /// Cell `c`'s bucket.
    #[inline(always)]
    pub(super) fn bucket(&self, c: usize) -> usize {
        self.bucket_of[c] as usize
    }

    /// Bucket `b`'s slots: `dim` columns of [`SLOTS`] coordinates (the
    /// tests' view at any `dim`; the search reads [`Cells::slots_of`]).
    #[cfg(test)]
    fn slots(&self, b: usize) -> &[f64] {
        let at = b * self.dim * SLOTS;
        &self.coords[at..at + self.dim * SLOTS]
    }

    /// Bucket `b`'s slots, points of `K` columns: `K` columns of
    /// [`SLOTS`] coordinates.
    #[inline(always)]
    pub(super) fn slots_of<const K: usize>(&self, b: usize) -> &[f64] {
        let at = b * K * SLOTS;
        &self.coords[at..at + K * SLOTS]
    }

    /// The id in slot `j` of bucket `b`.
    #[inline(always)]
    pub(super) fn slot_id(&self, b: usize, j: usize) -> usize {
        self.ids[b * SLOTS + j] as usize
    }

    /// Calls `f(id, point)` for each point of cell `c` past its slots.
    #[inline(always)]
    pub(super) fn for_spilled(&self, c: usize, mut f: impl FnMut(usize, &[f64])) {
        let b = self.bucket(c);
        if self.lens[b] as usize > SLOTS {
            let s = &self.spills[self.spill_of[b] as usize];
            for (&id, p) in s.ids.iter().zip(s.coords.chunks_exact(self.dim)) {
                f(id as usize, p);
            }
        }
    }

    /// Calls `f(id)` for every point of cell `c`.
    #[inline(always)]
    pub(super) fn for_each_id(&self, c: usize, mut f: impl FnMut(usize)) {
        let b = self.bucket(c);
        let n = (self.lens[b] as usize).min(SLOTS);
        for j in 0..n {
            f(self.slot_id(b, j));
        }
        self.for_spilled(c, |id, _| f(id));
    }

    /// Coordinate `a` of the point at position `pos` of cell `c`.
    fn coord(&self, c: usize, pos: usize, a: usize) -> f64 {
        if pos < SLOTS {
            self.coords[(self.bucket(c) * self.dim + a) * SLOTS + pos]
        } else {
            self.spill(c).coords[(pos - SLOTS) * self.dim + a]
        }
    }

    /// Sets coordinate `a` of the point at position `pos` of cell `c`.
    fn set_coord(&mut self, c: usize, pos: usize, a: usize, v: f64) {
        if pos < SLOTS {
            let at = (self.bucket(c) * self.dim + a) * SLOTS + pos;
            self.coords[at] = v;
        } else {
            let dim = self.dim;
            self.spill_mut(c).coords[(pos - SLOTS) * dim + a] = v;
        }
    }

    /// Adds point `id` at `p` to cell `c`; returns its position.
    pub(super) fn push(&mut self, c: usize, id: usize, p: &[f64]) -> usize {
        if self.bucket_of[c] == EMPTY {
            self.bucket_of[c] = self.fresh_bucket();
        }
        let b = self.bucket(c);
        let pos = self.lens[b] as usize;
        self.lens[b] += 1;
        if pos < SLOTS {
            self.ids[b * SLOTS + pos] = id as u32;
        } else {
            if self.spill_of[b] == NO_SPILL {
                self.spill_of[b] = match self.free_spills.pop() {
                    Some(i) => i,
                    None => {
                        self.spills.push(Spill::default());
                        (self.spills.len() - 1) as u32
                    }
                };
            }
            let dim = self.dim;
            let s = self.spill_mut(c);
            s.ids.push(id as u32);
            s.coords.resize(s.ids.len() * dim, 0.0);
        }
        self.set(c, pos, p);
        pos
    }

    /// A bucket with every slot free: a given-back one, or a new one.
    fn fresh_bucket(&mut self) -> u32 {
        if let Some(b) = self.free.pop() {
            return b;
        }
        let b = self.lens.len() as u32;
        self.coords
            .resize(self.coords.len() + self.dim * SLOTS, f64::NAN);
        self.ids.resize(self.ids.len() + SLOTS, u32::MAX);
        self.lens.push(0);
        self.spill_of.push(NO_SPILL);
        b
    }

    /// Writes `p` as the point at position `pos` of cell `c`.
    #[inline(always)]
    pub(super) fn set(&mut self, c: usize, pos: usize, p: &[f64]) {
        let dim = self.dim;
        if pos < SLOTS {
            let base = self.bucket(c) * dim * SLOTS + pos;
            for (a, &v) in p[..dim].iter().enumerate() {
                self.coords[base + a * SLOTS] = v;
            }
        } else {
            for (a, &v) in p[..dim].iter().enumerate() {
                self.set_coord(c, pos, a, v);
            }
        }
    }

    /// [`Cells::set`] for a point of the cells' `K` columns.
    #[inline(always)]
    pub(super) fn set_fixed<const K: usize>(&mut self, c: usize, pos: usize, p: &[f64; K]) {
        debug_assert_eq!(K, self.dim);
        if pos < SLOTS {
            let base = self.bucket(c) * K * SLOTS + pos;
            let to = &mut self.coords[base..base + (K - 1) * SLOTS + 1];
            for (a, &v) in p.iter().enumerate() {
                to[a * SLOTS] = v;
            }
        } else {
            self.set(c, pos, p);
        }
    }

    /// The id at position `pos` of cell `c`.
    fn id_at(&self, c: usize, pos: usize) -> u32 {
        if pos < SLOTS {
            self.ids[self.bucket(c) * SLOTS + pos]
        } else {
            self.spill(c).ids[pos - SLOTS]
        }
    }

    /// Takes the point at position `pos` out of cell `c`: the cell's last
    /// point takes its position. Returns that point's id when it moved.
    pub(super) fn remove(&mut self, c: usize, pos: usize) -> Option<usize> {
        let b = self.bucket(c);
        let last = self.lens[b] as usize - 1;
        let moved = (pos != last).then(|| {
            let id = self.id_at(c, last);
            self.rename(c, pos, id as usize);
            for a in 0..self.dim {
                let v = self.coord(c, last, a);
                self.set_coord(c, pos, a, v);
            }
            id as usize
        });
        if last < SLOTS {
            self.ids[b * SLOTS + last] = u32::MAX;
            for a in 0..self.dim {
                self.coords[(b * self.dim + a) * SLOTS + last] = f64::NAN;
            }
        } else {
            let dim = self.dim;
            let s = self.spill_mut(c);
            s.ids.pop();
            s.coords.truncate(s.ids.len() * dim);
            if s.ids.is_empty() {
                self.free_spills.push(self.spill_of[b]);
                self.spill_of[b] = NO_SPILL;
            }
        }
        self.lens[b] = last as u32;
        if last == 0 {
            self.bucket_of[c] = EMPTY;
            self.free.push(b as u32);
        }
        moved
    }

    /// Names the point at position `pos` of cell `c` `id`.
    pub(super) fn rename(&mut self, c: usize, pos: usize, id: usize) {
        if pos < SLOTS {
            let b = self.bucket(c);
            self.ids[b * SLOTS + pos] = id as u32;
        } else {
            self.spill_mut(c).ids[pos - SLOTS] = id as u32;
        }
    }

    /// Cell `c`'s spill (it holds more than [`SLOTS`] points).
    fn spill(&self, c: usize) -> &Spill {
        &self.spills[self.spill_of[self.bucket(c)] as usize]
    }

    fn spill_mut(&mut self, c: usize) -> &mut Spill {
        let i = self.spill_of[self.bucket(c)] as usize;
        &mut self.spills[i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng as _, SeedableRng};

    /// Cells against a plain list per cell, through random pushes, moves
    /// and removals that fill cells past their slots and empty them again.
    #[test]
    fn cells_hold_what_a_list_per_cell_holds() {
        let mut r = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(3);
        for dim in [1, 2, 3, 5] {
            let n_cells = 4;
            let mut cells = Cells::new(n_cells, dim);
            let mut model: Vec<Vec<(usize, Vec<f64>)>> = vec![Vec::new(); n_cells];
            let mut next_id = 0;
            for _ in 0..3000 {
                let c = r.random_range(0..n_cells);
                let op = r.random_range(0..3);
                let point: Vec<f64> = (0..dim).map(|_| r.random_range(-1.0..1.0)).collect();
                if op == 0 || model[c].is_empty() {
                    let pos = cells.push(c, next_id, &point);
                    assert_eq!(pos, model[c].len());
                    model[c].push((next_id, point));
                    next_id += 1;
                } else if op == 1 {
                    let pos = r.random_range(0..model[c].len());
                    cells.set(c, pos, &point);
                    model[c][pos].1 = point;
                } else {
                    let pos = r.random_range(0..model[c].len());
                    let moved = cells.remove(c, pos);
                    let last = model[c].len() - 1;
                    assert_eq!(moved, (pos != last).then(|| model[c][last].0));
                    model[c].swap_remove(pos);
                }
                for (c, want) in model.iter().enumerate() {
                    let mut got = Vec::new();
                    let b = cells.bucket(c);
                    for j in 0..SLOTS.min(want.len()) {
                        let slots = cells.slots(b);
                        let p: Vec<f64> = (0..dim).map(|a| slots[a * SLOTS + j]).collect();
                        got.push((cells.slot_id(b, j), p));
                    }
                    cells.for_spilled(c, |id, p| got.push((id, p.to_vec())));
                    assert_eq!(&got, want, "dim {dim}, cell {c}");
                    let mut ids = Vec::new();
                    cells.for_each_id(c, |id| ids.push(id));
                    assert!(ids.iter().eq(want.iter().map(|w| &w.0)));
                    // Free slots stay NaN: the search refuses them.
                    let slots = cells.slots(b);
                    for j in want.len().min(SLOTS)..SLOTS {
                        assert!((0..dim).all(|a| slots[a * SLOTS + j].is_nan()));
                    }
                }
                assert_eq!(cells.any_spill(), model.iter().any(|m| m.len() > SLOTS));
            }
            // Bucket 0, the empty cells', never holds a point.
            assert!(cells.slots(0).iter().all(|v| v.is_nan()));
        }
    }
}
