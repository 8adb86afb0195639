//! What `pislerp estimate` scores an estimate against: the stream's truth (`true_q*` on every
//! row) or, without truth, the log's own estimator (`ref_q*`, rows that carry one), over the
//! whole stream or a time window (`--window START:END`).

use glam::DQuat;

use crate::estimation::metrics::{AttitudeError, ErrorStats, attitude_error};
use crate::io::stream::StreamRow;

/// Which attitude the errors are against.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReferenceKind {
    /// The stream's ground truth.
    Truth,
    /// The log's own estimator (an autopilot's filter, not truth).
    Log,
}

impl ReferenceKind {
    /// The summary.json value of `reference`.
    pub fn json_name(self) -> &'static str {
        match self {
            Self::Truth => "truth",
            Self::Log => "log",
        }
    }

    /// The words of the printed report.
    pub fn against(self) -> &'static str {
        match self {
            Self::Truth => "against truth",
            Self::Log => "against the log's estimator",
        }
    }
}

/// A scoring window, s (inclusive; open ends when `None`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TimeWindow {
    /// First time scored.
    pub start_s: Option<f64>,
    /// Last time scored.
    pub end_s: Option<f64>,
}

impl TimeWindow {
    /// Parses `START:END` (either side may be empty: `30:`, `:120`).
    pub fn parse(text: &str) -> Result<Self, String> {
        let bad = || format!("--window `{text}`: expected START:END in seconds, for example 30:120 or 30:");
        let (a, b) = text.split_once(':').ok_or_else(bad)?;
        let side = |s: &str| -> Result<Option<f64>, String> {
            let s = s.trim();
            if s.is_empty() {
                Ok(None)
            } else {
                s.parse::<f64>().ok().filter(|x| x.is_finite()).map(Some).ok_or_else(bad)
            }
        };
        let w = Self { start_s: side(a)?, end_s: side(b)? };
        if let (Some(a), Some(b)) = (w.start_s, w.end_s)
            && a >= b
        {
            return Err(format!("--window `{text}`: START must be before END"));
        }
        Ok(w)
    }

    /// `true` when `t_s` is inside.
    pub fn contains(&self, t_s: f64) -> bool {
        self.start_s.is_none_or(|a| t_s >= a) && self.end_s.is_none_or(|b| t_s <= b)
    }
}

/// Errors of an estimate against the stream's reference.
#[derive(Debug, Clone)]
pub struct Scored {
    /// What they are against.
    pub kind: ReferenceKind,
    /// RMSE and maxima over the scored rows.
    pub stats: ErrorStats,
    /// Per row: the error, or `None` when the row is outside the window or has no reference.
    pub errors: Vec<Option<AttitudeError>>,
}

/// The attitude each row is scored against, and of which kind; `None` when the stream has
/// neither truth on every row nor any reference.
pub fn reference_of(rows: &[StreamRow]) -> Option<(ReferenceKind, Vec<Option<DQuat>>)> {
    if !rows.is_empty() && rows.iter().all(|r| r.truth.is_some()) {
        Some((ReferenceKind::Truth, rows.iter().map(|r| r.truth).collect()))
    } else if rows.iter().any(|r| r.reference.is_some()) {
        Some((ReferenceKind::Log, rows.iter().map(|r| r.reference).collect()))
    } else {
        None
    }
}

/// Scores `estimates` (one per row) inside `window`.
pub fn score(rows: &[StreamRow], estimates: &[DQuat], window: TimeWindow) -> Option<Scored> {
    let (kind, reference) = reference_of(rows)?;
    let mut stats = ErrorStats::default();
    let errors = rows
        .iter()
        .zip(estimates)
        .zip(reference)
        .map(|((r, q), reference)| {
            let e = attitude_error(*q, reference.filter(|_| window.contains(r.t_s))?);
            stats.add(&e);
            Some(e)
        })
        .collect();
    Some(Scored { kind, stats, errors })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_parse_with_open_ends_and_refuse_nonsense() {
        assert_eq!(
            TimeWindow::parse("30:120").unwrap(),
            TimeWindow { start_s: Some(30.0), end_s: Some(120.0) }
        );
        assert_eq!(TimeWindow::parse("30:").unwrap(), TimeWindow { start_s: Some(30.0), end_s: None });
        assert_eq!(TimeWindow::parse(":5").unwrap().end_s, Some(5.0));
        assert!(TimeWindow::parse("30").unwrap_err().contains("expected START:END"));
        assert!(TimeWindow::parse("a:b").is_err());
        assert!(TimeWindow::parse("9:3").unwrap_err().contains("before END"));
        let w = TimeWindow::parse("1:2").unwrap();
        assert!(w.contains(1.0) && w.contains(2.0) && !w.contains(2.5));
    }
}
