//! Every node's list of (neighbour, edge id), each held in place in one
//! cache line while it is short.
//!
//! A growing network's step reads its winner's list, and the lists of the
//! nodes it joins or cuts, at random ids. A list per node on the heap costs
//! two dependent loads a read (the list's header, then its entries) and a
//! heap block of its own. Here node `i`'s entries sit in block `i`, a
//! 64-byte line of its own, up to [`INLINE`] of them: one load. A longer
//! list (a GNG node on a 2-D map has about five neighbours: 5.2 on the
//! 1e4-node map of `benches/bench_gng_scale.py`, 1.3 % of its nodes more than
//! seven) moves whole to a side list, and back when it shrinks to
//! [`INLINE`]. Entries keep their order through every change: a list reads
//! the same as a `Vec` per node given the same pushes and removals.

/// Entries a block holds in place.
pub const INLINE: usize = 7;

/// Marks a block whose entries are in place.
const IN_PLACE: u32 = u32::MAX;

/// One node's list: its length and entries, or the side list holding them.
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
struct Block {
    /// The list's length, wherever its entries are.
    len: u32,
    /// [`IN_PLACE`], or the side list holding every entry.
    side: u32,
    items: [(u32, u32); INLINE],
}

const EMPTY: Block = Block {
    len: 0,
    side: IN_PLACE,
    items: [(0, 0); INLINE],
};

/// The lists of nodes `0..len`.
#[derive(Debug, Clone, Default)]
pub struct Adjacency {
    blocks: Vec<Block>,
    /// Lists longer than [`INLINE`]; an entry freed is reused.
    side: Vec<Vec<(u32, u32)>>,
    /// Side lists not in use (empty, their capacity kept).
    free: Vec<u32>,
}

impl Adjacency {
    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.blocks.len()
    }

    /// Whether there is no node.
    pub fn is_empty(&self) -> bool {
        self.blocks.is_empty()
    }

    /// Adds a node with an empty list (id `len`).
    pub fn push_node(&mut self) {
        self.blocks.push(EMPTY);
    }

    /// Node `i`'s entries.
    #[inline]
    pub fn list(&self, i: usize) -> &[(u32, u32)] {
        let b = &self.blocks[i];
        if b.side == IN_PLACE {
            &b.items[..b.len as usize]
        } else {
            &self.side[b.side as usize]
        }
    }

    /// Asks the CPU for node `i`'s block, which a later read will need.
    #[inline]
    pub fn prefetch(&self, i: usize) {
        if let Some(b) = self.blocks.get(i) {
            crate::prefetch::prefetch(b);
        }
    }

    /// The length of node `i`'s list.
    #[inline]
    pub fn degree(&self, i: usize) -> usize {
        self.blocks[i].len as usize
    }

    /// Node `i`'s entries, to rewrite in place.
    #[inline]
    pub fn list_mut(&mut self, i: usize) -> &mut [(u32, u32)] {
        let b = &mut self.blocks[i];
        if b.side == IN_PLACE {
            &mut b.items[..b.len as usize]
        } else {
            &mut self.side[b.side as usize]
        }
    }

    /// Appends `entry` to node `i`'s list.
    pub fn push(&mut self, i: usize, entry: (u32, u32)) {
        let b = &mut self.blocks[i];
        if b.side != IN_PLACE {
            self.side[b.side as usize].push(entry);
            b.len += 1;
            return;
        }
        let n = b.len as usize;
        if n < INLINE {
            b.items[n] = entry;
            b.len += 1;
            return;
        }
        let s = match self.free.pop() {
            Some(s) => s,
            None => {
                self.side.push(Vec::new());
                (self.side.len() - 1) as u32
            }
        };
        let list = &mut self.side[s as usize];
        list.extend_from_slice(&b.items);
        list.push(entry);
        b.side = s;
        b.len += 1;
    }

    /// Removes entry `pos` of node `i`'s list, keeping the others' order.
    pub fn remove(&mut self, i: usize, pos: usize) {
        let b = &mut self.blocks[i];
        if b.side == IN_PLACE {
            let n = b.len as usize;
            b.items.copy_within(pos + 1..n, pos);
            b.len -= 1;
            return;
        }
        let list = &mut self.side[b.side as usize];
        list.remove(pos);
        b.len -= 1;
        if list.len() <= INLINE {
            b.items[..list.len()].copy_from_slice(list);
            list.clear();
            self.free.push(b.side);
            b.side = IN_PLACE;
        }
    }

    /// Removes node `i`'s list; the last node's list takes id `i`.
    pub fn swap_remove(&mut self, i: usize) {
        let b = self.blocks.swap_remove(i);
        if b.side != IN_PLACE {
            self.side[b.side as usize].clear();
            self.free.push(b.side);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::{below, rng};

    /// Random pushes, removals, rewrites and node removals, against a `Vec`
    /// per node, through lists that cross [`INLINE`] both ways.
    #[test]
    fn lists_read_as_a_vec_per_node_reads() {
        let mut r = rng(11);
        let mut adj = Adjacency::default();
        let mut naive: Vec<Vec<(u32, u32)>> = Vec::new();
        let mut longest = 0;
        for step in 0..20_000u32 {
            let n = naive.len();
            match below(&mut r, 10) {
                _ if n < 3 => {
                    adj.push_node();
                    naive.push(Vec::new());
                }
                0 => {
                    adj.push_node();
                    naive.push(Vec::new());
                }
                1..=4 => {
                    // Node 0 and 1 collect long lists.
                    let i = if below(&mut r, 3) == 0 {
                        below(&mut r, 2)
                    } else {
                        below(&mut r, n)
                    };
                    adj.push(i, (step, step ^ 5));
                    naive[i].push((step, step ^ 5));
                }
                5..=7 => {
                    let i = below(&mut r, n);
                    if !naive[i].is_empty() {
                        let pos = below(&mut r, naive[i].len());
                        adj.remove(i, pos);
                        naive[i].remove(pos);
                    }
                }
                8 => {
                    let i = below(&mut r, n);
                    adj.list_mut(i).iter_mut().for_each(|e| e.1 += 1);
                    naive[i].iter_mut().for_each(|e| e.1 += 1);
                }
                _ => {
                    let i = below(&mut r, n);
                    adj.swap_remove(i);
                    naive.swap_remove(i);
                }
            }
            assert_eq!(adj.len(), naive.len());
            for (i, want) in naive.iter().enumerate() {
                assert_eq!(adj.list(i), &want[..], "node {i} at step {step}");
                assert_eq!(adj.degree(i), want.len());
                longest = longest.max(want.len());
            }
        }
        assert!(longest > 2 * INLINE, "the lists grew past the blocks");
        assert!(
            adj.side.len() <= 8,
            "side lists are reused: {}",
            adj.side.len()
        );
    }
}
