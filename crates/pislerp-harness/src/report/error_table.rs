//! The table of errors of estimator runs that `pislerp run` and `pislerp estimate` print.

use crate::estimation::drive::EstimatorRun;
use crate::io::table::{Align, Table};

/// The table of errors of estimator runs (those with truth): RMSE and largest error per axis,
/// rejected samples and time per step, columns as wide as the longest label.
pub fn error_table(runs: &[EstimatorRun]) -> String {
    let axes =
        [("roll", Align::Right), ("pitch", Align::Right), ("yaw", Align::Right), ("total", Align::Right)];
    let mut t = Table::new()
        .block("", &[("estimator", Align::Left)])
        .block("RMSE (deg)", &axes)
        .block("max |error| (deg)", &axes)
        .block("", &[("rejected", Align::Right), ("ns/step", Align::Right)]);
    for run in runs {
        let Some(st) = run.stats else { continue };
        let (e, m) = (st.rmse(), st.max_abs());
        let mut cells = vec![run.label.clone()];
        cells.extend(
            [e.roll, e.pitch, e.yaw, e.total, m.roll, m.pitch, m.yaw, m.total].map(|x| format!("{x:.3}")),
        );
        cells.extend([run.rejected_samples.to_string(), format!("{:.1}", run.ns_per_step)]);
        t.row(cells);
    }
    t.render()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::estimation::metrics::{AttitudeError, ErrorStats};
    use crate::io::table::{LONG_LABEL, assert_aligned};

    #[test]
    fn the_error_table_lines_up_with_a_40_character_label() {
        let mut stats = ErrorStats::default();
        stats.add(&AttitudeError { roll_deg: 1.0, pitch_deg: -20.0, yaw_deg: 170.0, total_deg: 171.0 });
        let run = |label: &str| EstimatorRun {
            label: label.into(),
            estimates: Vec::new(),
            stats: Some(stats),
            errors: Vec::new(),
            rejected_samples: 12,
            acc_rejected_samples: 0,
            mag_rejected_samples: 0,
            ns_per_step: 1234.5,
        };
        let text = error_table(&[run("gyro-only"), run(LONG_LABEL), run("pi-slerp")]);
        assert_aligned(&text, 0);
        assert!(text.lines().nth(3).unwrap().starts_with(LONG_LABEL), "{text}");
    }
}
