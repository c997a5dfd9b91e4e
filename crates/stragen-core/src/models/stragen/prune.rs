//! STRAGEN's off-line pruning phase (thesis 6.2.2, docs/thesis-readings.md, reading 9).

use crate::draw_ahead::{no_jobs, with_draws};
use crate::graph::{BridgeScratch, Network};
use crate::progress::{run_chunked, Progress};
use crate::sampling::{MotorBabbling, Rng};
use crate::{Result, StragenError};
use serde::{Deserialize, Serialize};

/// What the pruning phase removed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct PruneReport {
    /// Motor-Babbling draws presented.
    pub draws: usize,
    /// Nodes removed because they never won.
    pub never_won: usize,
    /// Unused edges deleted.
    pub unused_edges: usize,
    /// Unused edges kept because deleting them would split their component.
    pub kept_bridges: usize,
    /// Nodes removed because they were left isolated.
    pub isolated: usize,
}

/// Runs the pruning phase for `iterations` Motor-Babbling draws on `net`
/// (normalised units): nodes that never won are removed first; then every edge that never joined
/// a winner and its second is deleted, in edge-id order, unless that splits
/// its component; then isolated nodes go. Progress is reported as
/// `offset + draws` of `grand_total`. Each drawn row's eta columns are
/// written by `eta_of(row, out)`: a run reads them from its own rows,
/// without a copy of every row's. The draws are taken ahead on a second
/// core when there is one (`draw_ahead.rs`): the same rows.
#[allow(clippy::too_many_arguments)]
pub fn prune_offline(
    net: &mut Network,
    mb: &mut MotorBabbling,
    eta_of: impl Fn(usize, &mut [f64]) + Sync,
    rng: &mut Rng,
    iterations: usize,
    offset: usize,
    grand_total: usize,
    progress: Progress<'_>,
) -> Result<PruneReport> {
    let mut q = vec![0.0; net.eta().len()];
    let mut won = vec![false; net.n_nodes()];
    let mut used = vec![false; net.n_edges()];
    with_draws(mb, rng, iterations, &eta_of, no_jobs, |draws| {
        run_chunked(iterations, offset, grand_total, progress, |_| {
            // None: the drawing thread failed, and its panic is raised once
            // it is joined.
            let row = draws.next().ok_or(StragenError::Interrupted)?;
            eta_of(row, &mut q);
            if let Some(nt) = net.nearest_two(&q) {
                won[nt.first] = true;
                if let Some(e) = net.find_edge(nt.first, nt.second) {
                    used[e] = true;
                }
            }
            Ok(())
        })
    })?;
    let mut report = PruneReport {
        draws: iterations,
        never_won: won.iter().filter(|w| !**w).count(),
        ..PruneReport::default()
    };

    // Surviving edges keep their relative order through retain_nodes, so
    // the used flags can follow them.
    let used_after: Vec<bool> = net
        .edges()
        .iter()
        .zip(&used)
        .filter(|(e, _)| won[e.a as usize] && won[e.b as usize])
        .map(|(_, &u)| u)
        .collect();
    net.retain_nodes(&won);
    let unused: Vec<(usize, usize)> = net
        .edge_pairs()
        .into_iter()
        .zip(&used_after)
        .filter(|(_, u)| !**u)
        .map(|(pair, _)| pair)
        .collect();
    let mut scratch = BridgeScratch::default();
    for (a, b) in unused {
        let Some(e) = net.find_edge(a, b) else {
            continue;
        };
        if net.is_bridge(e, &mut scratch) {
            report.kept_bridges += 1;
        } else {
            net.remove_edge(e);
            report.unused_edges += 1;
        }
    }
    report.isolated = net.remove_isolated();
    Ok(report)
}
