//! `pislerp broad` on the bad trials of `fixtures/bad/broad/` (written by
//! `tools/gen_bad_broad.py`): each is a valid 8-row trial with one thing wrong, and each is refused
//! with exit status 1 and one line naming the file, the variable and what was expected, the trial
//! left as it was. The valid trial they are made from is scored.

mod common;

use std::path::{Path, PathBuf};

use common::{one_error_line, pislerp};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/bad/broad").join(format!("{name}.mat"))
}

/// Runs `pislerp broad` on a directory holding only the fixture `name`; returns the run and the
/// trial's bytes before and after.
fn broad_on(name: &str) -> (std::process::Output, Vec<u8>, Vec<u8>) {
    let dir = tempfile::tempdir().unwrap();
    let trial = dir.path().join(format!("{name}.mat"));
    std::fs::copy(fixture(name), &trial).unwrap();
    let before = std::fs::read(&trial).unwrap();
    let o = pislerp()
        .arg("broad")
        .arg(dir.path())
        .args(["--estimator", "gyro-only", "--out"])
        .arg(dir.path().join("summary.json"))
        .output()
        .unwrap();
    let after = std::fs::read(&trial).unwrap();
    (o, before, after)
}

fn refused(name: &str, expected: &str) {
    let (o, before, after) = broad_on(name);
    assert_eq!(o.status.code(), Some(1), "{name}");
    let line = one_error_line(&o);
    assert!(line.contains(&format!("{name}.mat: ")), "{name}: {line}");
    assert!(line.contains(expected), "{name}: expected {expected:?} in {line}");
    assert_eq!(before, after, "{name}: the trial changed");
}

#[test]
fn the_valid_trial_the_bad_ones_are_made_from_is_scored() {
    let (o, _, _) = broad_on("valid");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn a_sampling_rate_of_1e300_hz_is_refused() {
    refused("sampling_rate_1e300", "variable `sampling_rate`: expected a rate in (0, 100000] Hz, got 1e300");
}

#[test]
fn a_sampling_rate_of_zero_is_refused() {
    refused("sampling_rate_zero", "variable `sampling_rate`: expected a rate in (0, 100000] Hz, got 0");
}

#[test]
fn a_nan_sampling_rate_is_refused() {
    refused("sampling_rate_nan", "variable `sampling_rate`: expected a rate in (0, 100000] Hz, got NaN");
}

#[test]
fn a_sampling_rate_of_two_values_is_refused() {
    refused("sampling_rate_two_values", "variable `sampling_rate`: expected one value in (0, 100000] Hz");
}

#[test]
fn an_all_nan_opt_quat_is_refused() {
    refused("opt_quat_all_nan", "variable `opt_quat`: no finite quaternion on any of the 8 rows");
}

#[test]
fn a_missing_variable_is_named() {
    refused("imu_mag_missing", "variable `imu_mag` is missing");
}

#[test]
fn a_matrix_of_the_wrong_width_is_refused() {
    refused("imu_acc_two_columns", "variable `imu_acc`: shape [8, 2], expected [N, 3]");
}

#[test]
fn a_matrix_of_integers_is_refused() {
    refused("imu_gyr_int16", "variable `imu_gyr`: expected a real double matrix");
}

#[test]
fn a_variable_with_fewer_rows_is_refused() {
    refused("imu_mag_short", "variable `imu_mag`: 7 rows, expected 8 (as `imu_gyr`)");
}

#[test]
fn a_movement_of_the_wrong_type_is_refused() {
    refused("movement_int16", "variable `movement`: expected a real uint8 vector");
}

#[test]
fn a_movement_of_two_columns_is_refused() {
    refused("movement_two_columns", "variable `movement`: shape [8, 2], expected [N, 1]");
}

#[test]
fn a_trial_of_one_row_is_refused() {
    refused("one_row", "variable `imu_gyr`: 1 rows, expected 2 to 10000000");
}

#[test]
fn a_file_cut_inside_a_variable_is_refused() {
    refused(
        "cut_in_element",
        "not a readable MATLAB v5 .mat file (truncated or corrupt?): data element at byte 640",
    );
}

#[test]
fn a_file_that_is_not_a_mat_file_is_refused() {
    refused("not_mat", "not a readable MATLAB v5 .mat file (truncated or corrupt?): no MATLAB 5.0 header");
}
