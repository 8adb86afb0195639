//! [`SweepResult`]: the scores of a whole sweep (every parameter set on every trial and flight),
//! their means, and the choice of the best common parameter set. Shared by the sweep command and
//! its heat map.

use crate::broad_data::trials::Groups;

/// The whole grid's scores.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepResult {
    /// Trial and flight names, in data-set order.
    pub items: Vec<String>,
    /// `scores[k][i]`: parameter set `k` on item `i`, deg (NaN when nothing was scored).
    pub scores: Vec<Vec<f64>>,
    /// BROAD groups (from `trials.json`) and their trials among the items.
    pub groups: Groups,
}

impl SweepResult {
    /// The mean over items of parameter set `k` (NaN when any item is NaN).
    pub fn mean(&self, k: usize) -> f64 {
        mean(self.scores[k].iter().copied())
    }

    /// The mean of parameter set `k` over each group's items present, one per group in group
    /// order (NaN for a group with none).
    pub fn group_means(&self, k: usize) -> Vec<(String, f64)> {
        self.groups
            .iter()
            .map(|(g, members)| {
                let v = members
                    .iter()
                    .filter_map(|m| self.items.iter().position(|i| i == m))
                    .map(|i| self.scores[k][i]);
                (g.clone(), mean(v))
            })
            .collect()
    }

    /// The best common parameter set: the lowest finite mean, the first in grid order on a tie.
    pub fn best(&self) -> Option<usize> {
        best_index(&(0..self.scores.len()).map(|k| self.mean(k)).collect::<Vec<_>>())
    }
}

fn mean(v: impl IntoIterator<Item = f64>) -> f64 {
    let (mut n, mut s) = (0.0, 0.0);
    for x in v {
        n += 1.0;
        s += x;
    }
    s / n
}

/// The index of the lowest finite value (the first of equal ones), `None` when none is finite.
pub fn best_index(means: &[f64]) -> Option<usize> {
    means
        .iter()
        .enumerate()
        .filter(|(_, m)| m.is_finite())
        .fold(None, |best: Option<(usize, f64)>, (k, m)| match best {
            Some((_, b)) if b <= *m => best,
            _ => Some((k, *m)),
        })
        .map(|(k, _)| k)
}
