//! When the training history records (the history schedule in
//! docs/thesis-readings.md, "Defaults the thesis leaves open").
//!
//! A record measures the validation error on every validation sample, so it
//! costs about as much as a few hundred training steps. Recorded every 500
//! iterations (the thesis's Figures 34-36, `"uniform"`), the history cost
//! 1.6-1.9x the training itself. The default, `"log"`, records at the
//! multiples `m * every` with `m` in 1, 2, 3, 4, 6, 8, 12, 16, 24, ...
//! (the powers of two and three times them): dense while the map grows and
//! the error falls fast, two records an octave after that, so the cost of
//! the history falls as training gets longer instead of staying a fixed
//! share. Both record at the end of every training call as well.

use crate::{Result, StragenError};

/// The spacings a user can name, the default first.
pub const SPACINGS: [&str; 2] = ["log", "uniform"];

/// The iterations at which a history records.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HistorySchedule {
    /// The first record's iteration, the unit of the others; 0: no history.
    every: usize,
    /// `"log"` spacing rather than `"uniform"`.
    log: bool,
}

impl HistorySchedule {
    /// The schedule of parameters `history_every` and `history_spacing`.
    ///
    /// # Errors
    /// [`StragenError::InvalidParameter`] for a spacing not in [`SPACINGS`].
    pub fn new(every: usize, spacing: &str) -> Result<HistorySchedule> {
        let log = match spacing {
            "log" => true,
            "uniform" => false,
            _ => {
                return Err(StragenError::param(
                    "history_spacing",
                    format!("{spacing:?}"),
                    "\"log\" or \"uniform\"",
                ))
            }
        };
        Ok(HistorySchedule { every, log })
    }

    /// Whether the history records at all.
    pub fn is_on(&self) -> bool {
        self.every > 0
    }

    /// Whether the history records after iteration `done` (counted from 1)
    /// of a training call that ends at iteration `end`.
    #[inline]
    pub fn records_at(&self, done: usize, end: usize) -> bool {
        if self.every == 0 {
            return false;
        }
        if done == end {
            return true;
        }
        if !done.is_multiple_of(self.every) {
            return false;
        }
        let m = done / self.every;
        !self.log || m.is_power_of_two() || (m.is_multiple_of(3) && (m / 3).is_power_of_two())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn records(spacing: &str, every: usize, end: usize) -> Vec<usize> {
        let s = HistorySchedule::new(every, spacing).unwrap();
        (1..=end).filter(|&t| s.records_at(t, end)).collect()
    }

    #[test]
    fn uniform_records_every_interval_and_at_the_end() {
        assert_eq!(records("uniform", 500, 2200), [500, 1000, 1500, 2000, 2200]);
        assert_eq!(records("uniform", 500, 2000), [500, 1000, 1500, 2000]);
    }

    #[test]
    fn log_records_at_powers_of_two_and_three_times_them() {
        assert_eq!(
            records("log", 500, 40_000),
            [
                500, 1000, 1500, 2000, 3000, 4000, 6000, 8000, 12_000, 16_000, 24_000, 32_000,
                40_000
            ]
        );
        // Two records an octave: about 2 log2(t / every) in all.
        assert_eq!(records("log", 1, 1 << 20).len(), 40);
    }

    #[test]
    fn off_records_nothing_and_spacing_is_checked() {
        assert!(records("log", 0, 1000).is_empty());
        assert!(!HistorySchedule::new(0, "uniform").unwrap().is_on());
        let err = HistorySchedule::new(500, "linear").unwrap_err().to_string();
        assert!(
            err.contains("history_spacing") && err.contains("linear"),
            "{err}"
        );
    }
}
