//! STRAGEN's learning rate (thesis 6.2.1 step 7): `eps_b * alpha_f^(w /
//! sigma_f)` for a winner of `w` wins while `w <= sigma_f`, then
//! `eps_b * alpha_f`.

/// Most win counts whose decay is kept in the table.
const MAX_TABLE: usize = 4096;

/// The rate schedule, with `alpha_f^(w / sigma_f)` computed once for the
/// win counts up to `sigma_f` (at most [`MAX_TABLE`]) by the same `powf`:
/// a power a step cost as much as the rest of the move.
#[derive(Debug, Clone)]
pub(super) struct Rate {
    eps_b: f64,
    alpha_f: f64,
    sigma_f: f64,
    /// `alpha_f.powf(w as f64 / sigma_f)` for `w = 0, 1, ...` while
    /// `w <= sigma_f`.
    decay: Vec<f64>,
}

impl Rate {
    pub(super) fn new(eps_b: f64, alpha_f: f64, sigma_f: f64) -> Rate {
        let decay = (0..=MAX_TABLE)
            .map(|w| w as f64)
            .take_while(|&w| w <= sigma_f)
            .map(|w| alpha_f.powf(w / sigma_f))
            .collect();
        Rate {
            eps_b,
            alpha_f,
            sigma_f,
            decay,
        }
    }

    /// The rate of a winner with `wins` wins.
    #[inline]
    pub(super) fn of(&self, wins: u64) -> f64 {
        if let Some(&d) = usize::try_from(wins).ok().and_then(|w| self.decay.get(w)) {
            return self.eps_b * d;
        }
        let sigma = wins as f64;
        if sigma <= self.sigma_f {
            self.eps_b * self.alpha_f.powf(sigma / self.sigma_f)
        } else {
            self.eps_b * self.alpha_f
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table gives the bits of the expression it replaces, on both
    /// sides of sigma_f and past the table.
    #[test]
    fn the_table_gives_the_direct_rate() {
        for sigma_f in [0.5, 1.0, 29.29, 100.0, 5000.5] {
            let rate = Rate::new(0.3, 0.05, sigma_f);
            for wins in (0..6000u64).chain([u64::MAX]) {
                let sigma = wins as f64;
                let direct = if sigma <= sigma_f {
                    0.3 * 0.05f64.powf(sigma / sigma_f)
                } else {
                    0.3 * 0.05
                };
                assert_eq!(
                    rate.of(wins).to_bits(),
                    direct.to_bits(),
                    "{sigma_f}, {wins}"
                );
            }
        }
    }
}
