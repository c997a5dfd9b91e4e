//! Which nodes a run of moves moves, each with its rate: one node, a
//! list, a node's neighbours, or a winner and then its neighbours
//! (docs/design.md, "Maps in 1 to 4 dimensions", the bullet "A step's
//! moves in one run"). A run reads a list of neighbours from the
//! network's adjacency in place, borrowed apart from the rows it moves
//! (`crate::graph::Network`'s moves).

use crate::adjacency::Adjacency;

/// Which nodes a run of moves moves, each with its rate: a list of
/// neighbours is read from the network's lists in place, borrowed apart
/// from the rows that move.
pub(crate) trait Moves {
    /// The nodes and their rates, in order.
    fn each<'a>(self, adj: &'a Adjacency) -> impl Iterator<Item = (u32, f64)> + 'a
    where
        Self: 'a;
}

/// One node ([`crate::graph::Network::move_toward`]).
pub(crate) struct OneNode {
    pub node: u32,
    pub rate: f64,
}

impl Moves for OneNode {
    #[inline(always)]
    fn each<'a>(self, _: &'a Adjacency) -> impl Iterator<Item = (u32, f64)> + 'a
    where
        Self: 'a,
    {
        std::iter::once((self.node, self.rate))
    }
}

/// A list of nodes, each with its rate ([`crate::graph::Network::move_all_toward`]).
pub(crate) struct Listed<'a>(pub &'a [(u32, f64)]);

impl Moves for Listed<'_> {
    #[inline(always)]
    fn each<'a>(self, _: &'a Adjacency) -> impl Iterator<Item = (u32, f64)> + 'a
    where
        Self: 'a,
    {
        self.0.iter().copied()
    }
}

/// A node's neighbours at one rate ([`crate::graph::Network::move_neighbours_toward`]).
pub(crate) struct NeighboursOf {
    pub node: usize,
    pub rate: f64,
}

impl Moves for NeighboursOf {
    #[inline(always)]
    fn each<'a>(self, adj: &'a Adjacency) -> impl Iterator<Item = (u32, f64)> + 'a
    where
        Self: 'a,
    {
        adj.list(self.node)
            .iter()
            .map(move |&(n, _)| (n, self.rate))
    }
}

/// A winner at its rate, then its neighbours at theirs
/// ([`crate::graph::Network::move_winner_and_neighbours_toward`]).
pub(crate) struct WinnerAndNeighbours {
    pub winner: usize,
    pub winner_rate: f64,
    pub rate: f64,
}

impl Moves for WinnerAndNeighbours {
    #[inline(always)]
    fn each<'a>(self, adj: &'a Adjacency) -> impl Iterator<Item = (u32, f64)> + 'a
    where
        Self: 'a,
    {
        WinnerThenList {
            winner: Some((self.winner as u32, self.winner_rate)),
            list: adj.list(self.winner).iter(),
            rate: self.rate,
        }
    }
}

/// [`WinnerAndNeighbours`]'s nodes. `once(winner).chain(list)` gives the
/// same moves, but the loop over it compiled worse: 79.1 against 77.9 M
/// instructions of GNG's fit on the two-link dataset
/// (`benches/fit_calls.py`).
struct WinnerThenList<'a> {
    winner: Option<(u32, f64)>,
    list: std::slice::Iter<'a, (u32, u32)>,
    rate: f64,
}

impl Iterator for WinnerThenList<'_> {
    type Item = (u32, f64);

    #[inline(always)]
    fn next(&mut self) -> Option<(u32, f64)> {
        match self.winner.take() {
            Some(w) => Some(w),
            None => self.list.next().map(|&(n, _)| (n, self.rate)),
        }
    }
}
