//! End-to-end tests of `pislerp import ulog` and `pislerp import csv` on the PX4 fixtures
//! (`fixtures/ulog/`, from pyulog, BSD-3-Clause), on malformed logs, on a simulated stream sent
//! through a column map and back, and of `pislerp estimate` scoring against the log's estimator.

use std::path::{Path, PathBuf};

use glam::{DQuat, DVec3};
use pislerp_harness::io::stream::{Stream, StreamRow, read_stream_file};

mod common;
use common::{one_error_line, pislerp};

const G: f64 = 9.80665;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn ulog_fixture(name: &str) -> PathBuf {
    repo().join("fixtures/ulog").join(name)
}

fn run_ok(args: &[&str]) -> String {
    let out = pislerp().args(args).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn import_ulog(name: &str, dir: &Path, extra: &[&str]) -> (Stream, String) {
    let out = dir.join(format!("{name}.csv"));
    let log = ulog_fixture(name);
    let mut args = vec!["import", "ulog", log.to_str().unwrap(), "--out", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    let stdout = run_ok(&args);
    (read_stream_file(&out, false).unwrap(), stdout)
}

fn median_dt_s(rows: &[StreamRow]) -> f64 {
    let mut d: Vec<f64> = rows.windows(2).map(|w| w[1].t_s - w[0].t_s).collect();
    d.sort_by(f64::total_cmp);
    d[d.len() / 2]
}

/// Every value a row carries is finite; the IMU is on every row.
fn assert_finite(rows: &[StreamRow]) {
    for r in rows {
        let mut v = vec![r.t_s];
        v.extend(r.gyr_rad_s.to_array());
        v.extend(r.acc_m_s2.to_array());
        v.extend(r.mag_nt.map(|m| m.to_array()).unwrap_or_default());
        v.extend(r.airspeed_m_s);
        v.extend(r.position.unwrap_or_default());
        v.extend(r.reference.map(|q| q.to_array()).unwrap_or_default());
        v.extend(r.gps_vel_ned_m_s.map(|m| m.to_array()).unwrap_or_default());
        v.extend(r.decimal_year);
        assert!(v.iter().all(|x| x.is_finite()), "row at {} s: {v:?}", r.t_s);
    }
}

/// |acc| over the first second (the vehicle on the ground), m/s^2.
fn resting_acc_m_s2(rows: &[StreamRow]) -> f64 {
    let t0 = rows[0].t_s;
    let rest: Vec<f64> = rows.iter().filter(|r| r.t_s < t0 + 1.0).map(|r| r.acc_m_s2.length()).collect();
    rest.iter().sum::<f64>() / rest.len() as f64
}

#[test]
fn the_older_px4_log_imports_at_the_imu_rate_with_its_magnetometer_inside_sensor_combined() {
    let dir = tempfile::tempdir().unwrap();
    let (s, stdout) = import_ulog("sample.ulg", dir.path(), &[]);
    // sensor_combined holds 17,070 samples at 250 Hz (4 ms, its gyro_integral_dt).
    assert_eq!(s.rows.len(), 17_070, "{stdout}");
    assert!((median_dt_s(&s.rows) - 0.004).abs() < 1e-6);
    assert!(stdout.contains("magnetometer: sensor_combined.magnetometer_ga"), "{stdout}");
    assert_finite(&s.rows);
    let g = resting_acc_m_s2(&s.rows);
    assert!((g - G).abs() < 0.3, "|acc| at rest {g}");
    // The magnetometer is a separate reading at its own rate: 6,747 of the rows carry one.
    assert_eq!(s.rows.iter().filter(|r| r.mag_nt.is_some()).count(), 6_747);
    // No GNSS in this log: no position, so its field is only checked to be an Earth field.
    let mean_mag = mean_mag_nt(&s.rows);
    assert!((25_000.0..65_000.0).contains(&mean_mag), "{mean_mag}");
    assert!(s.rows.iter().all(|r| r.position.is_none() && r.decimal_year.is_none()));
    assert_unit_references(&s.rows);
}

fn mean_mag_nt(rows: &[StreamRow]) -> f64 {
    let m: Vec<f64> = rows.iter().filter_map(|r| r.mag_nt).map(|m| m.length()).collect();
    m.iter().sum::<f64>() / m.len() as f64
}

fn assert_unit_references(rows: &[StreamRow]) {
    let with_ref: Vec<DQuat> = rows.iter().filter_map(|r| r.reference).collect();
    assert!(with_ref.len() + 1 >= rows.len(), "{} of {} rows", with_ref.len(), rows.len());
    for q in with_ref {
        assert!((q.length() - 1.0).abs() < 1e-9, "{q:?}");
        assert!(q.w >= 0.0);
    }
}

#[test]
fn the_newer_vtol_log_imports_magnetometer_airspeed_gnss_and_its_date() {
    let dir = tempfile::tempdir().unwrap();
    let (s, stdout) = import_ulog("sample_log_small.ulg", dir.path(), &[]);
    assert_eq!(s.rows.len(), 1_298, "{stdout}");
    // The IMU's own interval (gyro_integral_dt 4,889 us), not a resampled clock.
    assert!((median_dt_s(&s.rows) - 0.004889).abs() < 2e-5, "{}", median_dt_s(&s.rows));
    assert_finite(&s.rows);
    let g = resting_acc_m_s2(&s.rows);
    assert!((g - G).abs() < 0.3, "|acc| at rest {g}");
    assert_eq!(s.rows.iter().filter(|r| r.mag_nt.is_some()).count(), 319, "{stdout}");
    // The pitot reads negative at rest, kept as logged.
    assert!(s.rows.iter().all(|r| r.airspeed_m_s.is_some_and(|v| v < 0.0)));
    // GNSS: Trondheim, 2021-04-21 (time_utc_usec).
    let [lat, lon, alt] = s.rows[0].position.unwrap();
    assert!((lat - 63.417).abs() < 0.001 && (lon - 10.408).abs() < 0.001 && (alt - 106.8).abs() < 1.0);
    let year = s.rows[0].decimal_year.unwrap();
    assert!((year - 2021.302).abs() < 0.001, "{year}");
    assert!(s.rows.iter().all(|r| r.gps_vel_ned_m_s.is_some_and(|v| v.length() < 1.0)));
    // |mag| against the IGRF field there: 45,006 nT logged against 52,058 nT of IGRF-14 (the
    // log's magnetometer reads 14 % low), so a unit error (x10, x1000) fails and this passes.
    let model = pislerp_igrf::GeomagneticModel::igrf14();
    let b = model.field(&pislerp_igrf::GeodeticPoint::new(lat, lon, alt), year).unwrap();
    let ratio = mean_mag_nt(&s.rows) / b.total_nt;
    assert!((0.8..1.2).contains(&ratio), "logged / IGRF = {ratio}");
    assert_unit_references(&s.rows);
}

#[test]
fn start_and_end_cut_a_window() {
    let dir = tempfile::tempdir().unwrap();
    let (s, _) = import_ulog("sample.ulg", dir.path(), &["--start-s", "130", "--end-s", "140"]);
    assert!(s.rows[0].t_s >= 130.0 && s.rows.last().unwrap().t_s <= 140.0);
    assert!((2_450..=2_501).contains(&s.rows.len()), "{}", s.rows.len());
    let out = dir.path().join("none.csv");
    let o = pislerp()
        .args([
            "import",
            "ulog",
            ulog_fixture("sample.ulg").to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .args(["--start-s", "500"])
        .output()
        .unwrap();
    let err = one_error_line(&o);
    assert!(err.contains("fewer than two IMU samples between 500.000"), "{err}");
}

/// The tilt between two attitudes (the angle between their gravity directions in the body),
/// deg: independent of heading.
fn tilt_deg(a: DQuat, b: DQuat) -> f64 {
    let (ga, gb) = (a.conjugate() * DVec3::Z, b.conjugate() * DVec3::Z);
    ga.angle_between(gb).to_degrees()
}

fn read_estimates(path: &Path) -> Vec<DQuat> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').take(5).map(|x| x.parse().unwrap()).collect();
            DQuat::from_xyzw(v[2], v[3], v[4], v[1])
        })
        .collect()
}

#[test]
fn estimate_agrees_with_ekf2_in_tilt_and_reports_against_the_log() {
    let dir = tempfile::tempdir().unwrap();
    let (s, _) = import_ulog("sample.ulg", dir.path(), &[]);
    let input = dir.path().join("sample.ulg.csv");
    let (est, sum) = (dir.path().join("est.csv"), dir.path().join("summary.json"));
    let stdout = run_ok(&[
        "estimate",
        "--input",
        input.to_str().unwrap(),
        "--estimator",
        "pi-slerp-hand-held",
        "--out",
        est.to_str().unwrap(),
        "--summary",
        sum.to_str().unwrap(),
    ]);
    assert!(stdout.contains("RMSE against the log's estimator (17069 rows scored)"), "{stdout}");
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&sum).unwrap()).unwrap();
    assert_eq!(summary["reference"], "log");
    assert!(summary["estimators"]["pi-slerp-hand-held"]["rmse_deg"]["total"].as_f64().unwrap() < 2.0);
    // Tilt against EKF2 wherever the vehicle turns slower than 0.5 rad/s (every row of this log
    // but its hardest manoeuvres, 16,366 of 17,069): measured RMSE 0.32 deg, largest 1.23 deg.
    let q = read_estimates(&est);
    let tilts: Vec<f64> = s
        .rows
        .iter()
        .zip(&q)
        .filter(|(r, _)| r.gyr_rad_s.length() < 0.5)
        .filter_map(|(r, q)| Some(tilt_deg(*q, r.reference?)))
        .collect();
    assert!(tilts.len() > 16_000, "{}", tilts.len());
    let rmse = (tilts.iter().map(|t| t * t).sum::<f64>() / tilts.len() as f64).sqrt();
    let max = tilts.iter().copied().fold(0.0, f64::max);
    assert!(rmse < 1.0 && max < 3.0, "tilt RMSE {rmse} deg, max {max} deg over {} rows", tilts.len());
}

#[test]
fn a_window_scores_part_of_the_log_and_plots_are_written() {
    let dir = tempfile::tempdir().unwrap();
    import_ulog("sample_log_small.ulg", dir.path(), &[]);
    let input = dir.path().join("sample_log_small.ulg.csv");
    let (est, sum, plots) = (dir.path().join("est.csv"), dir.path().join("s.json"), dir.path().join("plots"));
    let stdout = run_ok(&[
        "estimate",
        "--input",
        input.to_str().unwrap(),
        "--estimator",
        "madgwick",
        "--out",
        est.to_str().unwrap(),
        "--summary",
        sum.to_str().unwrap(),
        "--window",
        "24:26",
        "--plots",
        plots.to_str().unwrap(),
    ]);
    let scored: u64 =
        stdout.split(" rows scored").next().unwrap().rsplit('(').next().unwrap().parse().unwrap();
    assert!((380..=420).contains(&scored), "{stdout}");
    for axis in ["roll", "pitch", "yaw"] {
        assert!(plots.join(format!("error_{axis}.png")).metadata().unwrap().len() > 1000);
    }
    let o = pislerp()
        .args(["estimate", "--input", input.to_str().unwrap(), "--estimator", "madgwick"])
        .args(["--out", est.to_str().unwrap(), "--window", "90:100"])
        .output()
        .unwrap();
    assert!(
        one_error_line(&o).contains("no row to score against the log's estimator inside --window 90:100")
    );
    let o = pislerp()
        .args(["estimate", "--input", input.to_str().unwrap(), "--estimator", "madgwick"])
        .args(["--out", est.to_str().unwrap(), "--window", "abc"])
        .output()
        .unwrap();
    assert!(one_error_line(&o).contains("--window `abc`: expected START:END"));
}

fn import_error(bytes: &[u8], dir: &Path) -> String {
    let path = dir.join("bad.ulg");
    std::fs::write(&path, bytes).unwrap();
    let o = pislerp()
        .args(["import", "ulog", path.to_str().unwrap(), "--out", dir.join("o.csv").to_str().unwrap()])
        .output()
        .unwrap();
    one_error_line(&o)
}

#[test]
fn malformed_logs_get_one_clear_line() {
    let dir = tempfile::tempdir().unwrap();
    let good = std::fs::read(ulog_fixture("sample_log_small.ulg")).unwrap();
    assert!(import_error(&[], dir.path()).contains("0 bytes: too short for a ULog file"));
    let mut wrong = good.clone();
    wrong[0] = b'X';
    assert!(import_error(&wrong, dir.path()).contains("not a PX4 ULog file"));
    assert!(import_error(&good[..40], dir.path()).contains("ends before its first data message"));
    // The IMU topic renamed (same length, so the file stays valid): a missing topic.
    let mut renamed = good.clone();
    while let Some(at) = renamed.windows(15).position(|w| w == b"sensor_combined") {
        renamed[at + 14] = b'x';
    }
    assert!(import_error(&renamed, dir.path()).contains("no sensor_combined topic (the IMU)"));
    // Corrupted records: never a panic, an error line or a warned import.
    let mut state = 12345u64;
    for k in 0..40 {
        let mut b = good.clone();
        for _ in 0..(1 + k % 7) * 5 {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let i = 16 + (state >> 33) as usize % (b.len() - 16);
            b[i] = (state >> 20) as u8;
        }
        let path = dir.path().join("fuzz.ulg");
        std::fs::write(&path, &b).unwrap();
        let o = pislerp()
            .args([
                "import",
                "ulog",
                path.to_str().unwrap(),
                "--out",
                dir.path().join("f.csv").to_str().unwrap(),
            ])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.code() == Some(0) || o.status.code() == Some(1), "case {k}: {:?} {err}", o.status);
        assert!(err.lines().count() <= 1 && !err.contains("panicked"), "case {k}: {err}");
    }
}

#[test]
fn a_truncated_log_imports_its_valid_prefix_with_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let good = std::fs::read(ulog_fixture("sample.ulg")).unwrap();
    let path = dir.path().join("cut.ulg");
    std::fs::write(&path, &good[..good.len() / 3]).unwrap();
    let out = dir.path().join("cut.csv");
    let o = pislerp()
        .args(["import", "ulog", path.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("the log is truncated; importing the data before the cut"), "{err}");
    let s = read_stream_file(&out, false).unwrap();
    assert!(s.rows.len() > 4_000 && s.rows.len() < 17_070, "{}", s.rows.len());
}

/// A body FRD vector as a logged vector whose axes point along `axes` (FRD unit vectors).
fn to_log_axes(v: DVec3, axes: [DVec3; 3]) -> [f64; 3] {
    axes.map(|a| v.dot(a))
}

fn f(x: f64) -> String {
    format!("{x:?}")
}

#[test]
fn a_simulated_stream_survives_a_round_trip_through_the_research_log_map() {
    let dir = tempfile::tempdir().unwrap();
    let sim = dir.path().join("sim.csv");
    run_ok(&[
        "simulate",
        repo().join("configs/smoke.toml").to_str().unwrap(),
        "--out",
        sim.to_str().unwrap(),
    ]);
    let original = read_stream_file(&sim, false).unwrap().rows;
    // Export with the units and axes of configs/import/research-log-example.toml.
    let flu = [DVec3::X, -DVec3::Y, -DVec3::Z];
    let mag_axes = [-DVec3::Y, -DVec3::Z, -DVec3::X];
    let deg = 180.0 / std::f64::consts::PI;
    let mut imu = String::from(
        "time_ms,gx_dps,gy_dps,gz_dps,ax_g,ay_g,az_g,tas_kmh,lat_e7,lon_e7,alt_mm,roll_deg,pitch_deg,yaw_deg\n",
    );
    let mut mag = String::from("t_mag_ms,mx_ut,my_ut,mz_ut\n");
    for r in &original {
        let t_ms = r.t_s * 1000.0;
        let g = to_log_axes(r.gyr_rad_s, flu).map(|x| x * deg);
        let a = to_log_axes(r.acc_m_s2, flu).map(|x| x / G);
        let [lat, lon, alt] = r.position.unwrap();
        let e = pislerp_quat::to_euler_zyx(pislerp_quat::enu_flu_from_ned_frd(r.truth.unwrap()));
        let mut fields = vec![t_ms];
        fields.extend(g);
        fields.extend(a);
        fields.extend([r.airspeed_m_s.unwrap() * 3.6, lat * 1e7, lon * 1e7, alt * 1e3]);
        fields.extend([e.roll_rad * deg, e.pitch_rad * deg, e.yaw_rad * deg]);
        imu.push_str(&fields.iter().map(|x| f(*x)).collect::<Vec<_>>().join(","));
        imu.push('\n');
        let m = to_log_axes(r.mag_nt.unwrap(), mag_axes).map(|x| x / 1000.0);
        mag.push_str(&format!("{},{},{},{}\n", f(t_ms), f(m[0]), f(m[1]), f(m[2])));
    }
    std::fs::write(dir.path().join("imu.csv"), imu).unwrap();
    std::fs::write(dir.path().join("mag.csv"), mag).unwrap();
    let out = dir.path().join("back.csv");
    let map = repo().join("configs/import/research-log-example.toml");
    let stdout = run_ok(&[
        "import",
        "csv",
        dir.path().join("imu.csv").to_str().unwrap(),
        "--map",
        map.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let back = read_stream_file(&out, false).unwrap().rows;
    assert_eq!(back.len(), original.len(), "{stdout}");
    // Equal to 12 significant digits (the conversions' rounding is a few units of 1e-16).
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(1.0);
    let close3 = |a: DVec3, b: DVec3| (0..3).all(|k| close(a[k], b[k]));
    for (o, b) in original.iter().zip(&back) {
        assert!(close(o.t_s, b.t_s), "{} {}", o.t_s, b.t_s);
        assert!(close3(o.gyr_rad_s, b.gyr_rad_s), "{:?} {:?}", o.gyr_rad_s, b.gyr_rad_s);
        assert!(close3(o.acc_m_s2, b.acc_m_s2));
        assert!(close3(o.mag_nt.unwrap(), b.mag_nt.unwrap()), "{:?} {:?}", o.mag_nt, b.mag_nt);
        assert!(close(o.airspeed_m_s.unwrap(), b.airspeed_m_s.unwrap()));
        let (p, q) = (o.position.unwrap(), b.position.unwrap());
        assert!((0..3).all(|k| close(p[k], q[k])), "{p:?} {q:?}");
        let angle = pislerp_quat::angle_between(o.truth.unwrap(), b.reference.unwrap());
        // Quaternions are printed to 9 decimals (CONVENTIONS.md): equal to that precision.
        assert!(angle < 1e-8, "{angle}");
        assert_eq!(b.decimal_year, pislerp_igrf::parse_date("2024-06-15").ok());
    }
}

#[test]
fn the_ardupilot_map_reads_mavlogdump_csvs_of_instance_zero() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut imu = String::from("timestamp,TimeUS,I,GyrX,GyrY,GyrZ,AccX,AccY,AccZ,EG,EA,T,GH,AH,GHz,AHz\n");
    let mut mag = String::from("timestamp,TimeUS,I,MagX,MagY,MagZ,OfsX,OfsY,OfsZ,MOX,MOY,MOZ,Health,S\n");
    let mut arsp = String::from("timestamp,TimeUS,I,Airspeed,DiffPress,Temp,RawPress,Offset,U,H,Hp,TR,Pri\n");
    let mut gps =
        String::from("timestamp,TimeUS,I,Status,GMS,GWk,NSats,HDop,Lat,Lng,Alt,Spd,GCrs,VZ,Yaw,U\n");
    let mut att = String::from("timestamp,TimeUS,DesRoll,Roll,DesPitch,Pitch,DesYaw,Yaw,ErrRP,ErrYaw,AEKF\n");
    for k in 0..400u64 {
        let t_us = 1_000_000 + k * 2_500;
        for i in 0..2 {
            let acc_z = if i == 0 { -9.81 } else { -99.0 };
            imu.push_str(&format!("0,{t_us},{i},0.01,0.02,0.03,0.1,0.2,{acc_z},0,0,0,1,1,400,400\n"));
        }
        if k % 8 == 0 {
            mag.push_str(&format!("0,{},0,200.5,-30.25,410.0,0,0,0,0,0,0,1,1\n", t_us + 100));
            mag.push_str(&format!("0,{},1,-999,-999,-999,0,0,0,0,0,0,1,1\n", t_us + 100));
        }
        if k % 40 == 0 {
            arsp.push_str(&format!("0,{t_us},0,-1.5,0,20,0,0,1,1,1,1,1\n"));
            gps.push_str(&format!("0,{t_us},0,3,0,0,12,0.8,-35.36,149.16,584.1,0.1,0,0,0,1\n"));
        }
        if k % 10 == 0 {
            att.push_str(&format!("0,{t_us},0,2.0,0,-1.0,0,350.0,0,0,3\n"));
        }
    }
    for (name, text) in [("IMU", imu), ("MAG", mag), ("ARSP", arsp), ("GPS", gps), ("ATT", att)] {
        std::fs::write(d.join(format!("{name}.csv")), text).unwrap();
    }
    let out = d.join("stream.csv");
    let map = repo().join("configs/import/ardupilot-mavlogdump.toml");
    run_ok(&[
        "import",
        "csv",
        d.join("IMU.csv").to_str().unwrap(),
        "--map",
        map.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let rows = read_stream_file(&out, false).unwrap().rows;
    assert_eq!(rows.len(), 399, "from the first IMU row after the first MAG reading");
    assert!(rows.iter().all(|r| r.acc_m_s2.z == -9.81), "instance 0 only");
    assert!((rows[0].t_s - 1.0025).abs() < 1e-12);
    let mags: Vec<DVec3> = rows.iter().filter_map(|r| r.mag_nt).collect();
    assert_eq!(mags.len(), 50);
    assert!(mags.iter().all(|m| *m == DVec3::new(20_050.0, -3_025.0, 41_000.0)), "milligauss x 100 = nT");
    assert!(rows.iter().all(|r| r.airspeed_m_s == Some(-1.5)));
    assert!(rows.iter().all(|r| r.position == Some([-35.36, 149.16, 584.1])));
    let e = pislerp_quat::to_euler_zyx(rows[100].reference.unwrap());
    // The stream's quaternions carry 9 decimals (CONVENTIONS.md): 1e-9 of a unit quaternion.
    assert!((e.roll_rad.to_degrees() - 2.0).abs() < 1e-6 && (e.yaw_rad.to_degrees() + 10.0).abs() < 1e-6);
}

#[test]
fn map_mistakes_name_the_key_or_line() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("log.csv"), "t,gx,gy,gz,ax,ay,az\n0,0,0,0,0,0,-9.8\n0.01,0,0,x,0,0,-9.8\n")
        .unwrap();
    let base = "[time]\ncolumn = \"t\"\nunit = \"s\"\n[gyro]\ncolumns = [\"gx\", \"gy\", \"gz\"]\nunit = \"rad/s\"\n[acc]\ncolumns = [\"ax\", \"ay\", \"az\"]\nunit = \"m/s2\"\n";
    let err = |map: &str| {
        std::fs::write(d.join("map.toml"), map).unwrap();
        let o = pislerp()
            .args([
                "import",
                "csv",
                d.join("log.csv").to_str().unwrap(),
                "--map",
                d.join("map.toml").to_str().unwrap(),
            ])
            .args(["--out", d.join("o.csv").to_str().unwrap()])
            .output()
            .unwrap();
        one_error_line(&o)
    };
    let e = err(base);
    assert!(e.contains("log.csv: line 3: column `gz`: expected a number, got `x`"), "{e}");
    let e = err(&base.replace("\"rad/s\"", "\"rpm\""));
    assert!(e.contains("map.toml") && e.contains("rpm"), "{e}");
    let e = err(&base.replace("[\"ax\", \"ay\", \"az\"]", "[\"ax\", \"ay\", \"accz\"]"));
    assert!(e.contains("[acc] columns: `accz` is not a column of"), "{e}");
    let e = err(&format!(
        "{base}[mag]\ncolumns = [\"gx\", \"gy\", \"gz\"]\nunit = \"ut\"\naxes = [\"forward\", \"back\", \"up\"]\n"
    ));
    assert!(e.contains("[mag]: axes") && e.contains("name a body axis twice"), "{e}");
}

#[test]
fn a_magnetometer_in_counts_is_scaled_to_the_reference_field_after_a_sphere_fit() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (lat, lon, alt) = (-22.0, -47.9, 850.0);
    let year = pislerp_igrf::parse_date("2024-06-15").unwrap();
    let b = pislerp_igrf::GeomagneticModel::igrf14()
        .field(&pislerp_igrf::GeodeticPoint::new(lat, lon, alt), year)
        .unwrap();
    let b_ned = DVec3::new(b.north_nt, b.east_nt, b.down_nt);
    let (counts_per_nt, hard_iron) = (0.0137, DVec3::new(900.0, -350.0, 610.0));
    let mut text = String::from("t,gx,gy,gz,ax,ay,az,mx,my,mz,lat,lon,alt\n");
    for k in 0..1200 {
        let t = k as f64 * 0.01;
        // Tumbling through every direction (a calibration dance).
        let q = DQuat::from_rotation_z(0.9 * t)
            * DQuat::from_rotation_y(0.5 * t.sin() * 2.5)
            * DQuat::from_rotation_x(0.37 * t);
        let m = q.conjugate() * b_ned * counts_per_nt + hard_iron;
        let a = q.conjugate() * DVec3::new(0.0, 0.0, -G);
        text.push_str(&format!(
            "{t},0,0,0,{},{},{},{},{},{},{lat},{lon},{alt}\n",
            a.x, a.y, a.z, m.x, m.y, m.z
        ));
    }
    std::fs::write(d.join("log.csv"), text).unwrap();
    let map = "date = \"2024-06-15\"\n[time]\ncolumn = \"t\"\nunit = \"s\"\n[gyro]\ncolumns = [\"gx\", \"gy\", \"gz\"]\nunit = \"rad/s\"\n[acc]\ncolumns = [\"ax\", \"ay\", \"az\"]\nunit = \"m/s2\"\n[mag]\ncolumns = [\"mx\", \"my\", \"mz\"]\nunit = \"counts\"\n[position]\ncolumns = [\"lat\", \"lon\", \"alt\"]\nlat_lon_unit = \"deg\"\nalt_unit = \"m\"\n";
    std::fs::write(d.join("map.toml"), map).unwrap();
    let out = d.join("o.csv");
    let stdout = run_ok(&[
        "import",
        "csv",
        d.join("log.csv").to_str().unwrap(),
        "--map",
        d.join("map.toml").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(stdout.contains("magnetometer in counts: sphere fit radius"), "{stdout}");
    let rows = read_stream_file(&out, false).unwrap().rows;
    // Scaled to nT with the hard iron kept (scaled): |m - h / (counts per nT)| is the field.
    for r in &rows {
        let m = r.mag_nt.unwrap() - hard_iron / counts_per_nt;
        assert!((m.length() / b.total_nt - 1.0).abs() < 1e-6, "{} vs {}", m.length(), b.total_nt);
    }
    // Without positions and [field], one clear line.
    let bare: String = map.split("[position]").next().unwrap().to_string();
    std::fs::write(d.join("bare.toml"), bare).unwrap();
    let o = pislerp()
        .args([
            "import",
            "csv",
            d.join("log.csv").to_str().unwrap(),
            "--map",
            d.join("bare.toml").to_str().unwrap(),
        ])
        .args(["--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(one_error_line(&o).contains("unit \"counts\" needs the reference field's strength"));
}
