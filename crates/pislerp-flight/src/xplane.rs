//! Importer for X-Plane's `Data.txt` data output ("Data Output" screen, "disk (data.txt file)").
//!
//! Format: one header row and then one row per frame; fields separated by `|`, right-aligned in
//! fixed-width columns. Header tokens are padded with underscores, e.g. `_real,_time`,
//! `_roll,__deg`, `pitch,__deg`, `hding,_true`, `____P,rad/s`, `___vX,__m/s`, `__lat,__deg`,
//! `__lon,__deg`, `__alt,ftmsl`. Columns are found by name (underscores and blanks ignored, case
//! ignored), in any order; other columns are ignored. Header rows repeated later in the file (X-Plane
//! writes one each time recording restarts) are skipped.
//!
//! Required columns: `_real,_time`, `_roll,__deg`, `pitch,__deg`, `hding,_true`, `___vX,__m/s`,
//! `___vY,__m/s`, `___vZ,__m/s`, `__lat,__deg`, `__lon,__deg`, `__alt,ftmsl`. Optional: `____P,rad/s`,
//! `____Q,rad/s`, `____R,rad/s` (all three: body roll, pitch, yaw rates, used as recorded), and
//! `Vtrue,_ktas` with `alpha,__deg` and `_beta,__deg` (air-relative velocity).
//!
//! Conversions (done here and nowhere else, per the project conventions):
//! - X-Plane's velocity is in its local OpenGL frame: x east, y up, z south, so
//!   `v_ned = (-vZ, vX, -vY)`.
//! - Euler angles roll, pitch, true heading are the aerospace Z-Y-X angles of the project.
//! - P, Q, R are X-Plane's body rates about the nose, right wing and down axes (FRD).
//! - `__alt,ftmsl` (feet above mean sea level) is converted to metres and used as the height; the
//!   geoid undulation (tens of metres) is not applied. It only matters for the geomagnetic
//!   reference field, which changes by about 0.01 % per 100 m.
//!
//! Derived quantities (the same truth stream as the simulation):
//! - body rates, when P, Q, R are absent: `rotvec(conj(q[i-1]) q[i+1]) / (t[i+1] - t[i-1])`
//!   (central difference on the rotation group, second order), one-sided at the ends;
//! - `omega_increment_body_rad_s`: `rotvec(conj(q[i-1]) q[i]) / (t[i] - t[i-1])`;
//! - specific force `f = R^T (dv/dt - g)`, `dv/dt` by the three-point (second-order, non-uniform)
//!   difference, one-sided at the ends, `g = (0, 0, 9.80665)`;
//! - air-relative body velocity `V (cos a cos b, sin b, sin a cos b)` from `Vtrue`, alpha, beta when
//!   recorded, else `R^T v_ned` (calm air assumed).

use glam::{DQuat, DVec3};

use crate::dynamics::rotation_vector;
use crate::earth::STANDARD_GRAVITY_M_S2;
use crate::error::XPlaneError;
use crate::sample::{TruthSample, quat_from_euler_rad};

const FT_M: f64 = 0.3048;
const KT_M_S: f64 = 0.514_444;

fn normalise(token: &str) -> String {
    token.chars().filter(|c| *c != '_' && !c.is_whitespace()).collect::<String>().to_ascii_lowercase()
}

/// Required columns, as X-Plane spells them (used in error messages).
pub const REQUIRED_COLUMNS: [&str; 10] = [
    "_real,_time",
    "_roll,__deg",
    "pitch,__deg",
    "hding,_true",
    "___vX,__m/s",
    "___vY,__m/s",
    "___vZ,__m/s",
    "__lat,__deg",
    "__lon,__deg",
    "__alt,ftmsl",
];

struct Row {
    line: usize,
    v: Vec<f64>,
}

/// Parse an X-Plane `Data.txt` text into truth samples (one per data row, at the recorded times).
pub fn import_xplane_str(text: &str) -> Result<Vec<TruthSample>, XPlaneError> {
    let mut lines = text.lines().enumerate();
    let header: Vec<String> = loop {
        match lines.next() {
            Some((_, l)) if normalise(l).contains("real,time") => {
                break l.split('|').map(normalise).collect();
            }
            Some(_) => continue,
            None => return Err(XPlaneError::NoHeader),
        }
    };
    let raw_header: Vec<&str> = text
        .lines()
        .find(|l| normalise(l).contains("real,time"))
        .map(|l| l.split('|').map(str::trim).collect())
        .unwrap_or_default();
    let find = |name: &str| header.iter().position(|h| *h == normalise(name));
    let mut idx = [0usize; 10];
    for (k, name) in REQUIRED_COLUMNS.iter().enumerate() {
        idx[k] = find(name).ok_or_else(|| XPlaneError::MissingColumn((*name).to_string()))?;
    }
    let pqr = match (find("____P,rad/s"), find("____Q,rad/s"), find("____R,rad/s")) {
        (Some(p), Some(q), Some(r)) => Some([p, q, r]),
        _ => None,
    };
    let air = match (find("Vtrue,_ktas"), find("alpha,__deg"), find("_beta,__deg")) {
        (Some(v), Some(a), Some(b)) => Some([v, a, b]),
        _ => None,
    };
    let n_fields = header.iter().rposition(|h| !h.is_empty()).map_or(0, |i| i + 1);
    let mut rows: Vec<Row> = Vec::new();
    for (i, l) in lines {
        let line = i + 1;
        if l.trim().is_empty() || normalise(l).contains("real,time") {
            continue;
        }
        let fields: Vec<&str> = l.split('|').map(str::trim).collect();
        if fields.len() < n_fields {
            return Err(XPlaneError::ShortRow { line, found: fields.len(), expected: n_fields });
        }
        let mut v = vec![f64::NAN; n_fields];
        let needed = idx.iter().chain(pqr.iter().flatten()).chain(air.iter().flatten());
        for &c in needed {
            let s = fields[c];
            v[c] = s.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| XPlaneError::BadValue {
                line,
                column: raw_header.get(c).copied().unwrap_or("?").to_string(),
                value: s.to_string(),
            })?;
        }
        rows.push(Row { line, v });
    }
    if rows.len() < 3 {
        return Err(XPlaneError::BadTimeBase(format!("{} data rows, need at least 3", rows.len())));
    }
    for w in rows.windows(2) {
        if w[1].v[idx[0]] <= w[0].v[idx[0]] {
            return Err(XPlaneError::BadTimeBase(format!(
                "line {}: time {} is not after the previous row's {}",
                w[1].line, w[1].v[idx[0]], w[0].v[idx[0]]
            )));
        }
    }
    let n = rows.len();
    let t: Vec<f64> = rows.iter().map(|r| r.v[idx[0]]).collect();
    let q: Vec<DQuat> = rows
        .iter()
        .map(|r| {
            quat_from_euler_rad(r.v[idx[1]].to_radians(), r.v[idx[2]].to_radians(), r.v[idx[3]].to_radians())
        })
        .collect();
    let vel: Vec<DVec3> = rows.iter().map(|r| DVec3::new(-r.v[idx[6]], r.v[idx[4]], -r.v[idx[5]])).collect();
    let g = DVec3::new(0.0, 0.0, STANDARD_GRAVITY_M_S2);
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let (a, b) = if i == 0 {
            (0, 1)
        } else if i == n - 1 {
            (n - 2, n - 1)
        } else {
            (i - 1, i + 1)
        };
        let omega = match pqr {
            Some([p, qq, r]) => DVec3::new(rows[i].v[p], rows[i].v[qq], rows[i].v[r]),
            None => rotation_vector(q[a].conjugate() * q[b]) / (t[b] - t[a]),
        };
        let inc =
            if i == 0 { omega } else { rotation_vector(q[i - 1].conjugate() * q[i]) / (t[i] - t[i - 1]) };
        let acc = derivative3(&t, &vel, i);
        let qi = if q[i].w < 0.0 { -q[i] } else { q[i] };
        let f = qi.inverse() * (acc - g);
        let v_air = match air {
            Some([v, al, be]) => {
                let (va, al, be) =
                    (rows[i].v[v] * KT_M_S, rows[i].v[al].to_radians(), rows[i].v[be].to_radians());
                va * DVec3::new(al.cos() * be.cos(), be.sin(), al.sin() * be.cos())
            }
            None => qi.inverse() * vel[i],
        };
        out.push(TruthSample {
            t_s: t[i] - t[0],
            q_body_to_ned: qi,
            omega_body_rad_s: omega,
            omega_increment_body_rad_s: inc,
            earth_rate_body_rad_s: DVec3::ZERO,
            specific_force_body_m_s2: f,
            airspeed_body_m_s: v_air,
            vel_ned_m_s: vel[i],
            lat_deg: rows[i].v[idx[7]],
            lon_deg: rows[i].v[idx[8]],
            alt_m: rows[i].v[idx[9]] * FT_M,
            vibration_acc_m_s2: DVec3::ZERO,
            vibration_gyro_rad_s: DVec3::ZERO,
            on_ground: false,
        });
    }
    Ok(out)
}

/// Three-point derivative of `y` at `i` on a non-uniform grid (second order; the end points use
/// the one-sided three-point formula).
fn derivative3(t: &[f64], y: &[DVec3], i: usize) -> DVec3 {
    let n = t.len();
    let (j0, j1, j2) = if i == 0 {
        (0, 1, 2)
    } else if i == n - 1 {
        (n - 3, n - 2, n - 1)
    } else {
        (i - 1, i, i + 1)
    };
    // Derivative of the Lagrange parabola through (t0,y0),(t1,y1),(t2,y2) at t[i].
    let (t0, t1, t2, x) = (t[j0], t[j1], t[j2], t[i]);
    let c0 = (2.0 * x - t1 - t2) / ((t0 - t1) * (t0 - t2));
    let c1 = (2.0 * x - t0 - t2) / ((t1 - t0) * (t1 - t2));
    let c2 = (2.0 * x - t0 - t1) / ((t2 - t0) * (t2 - t1));
    y[j0] * c0 + y[j1] * c1 + y[j2] * c2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_tokens_normalise() {
        assert_eq!(normalise("   ___vX,__m/s"), "vx,m/s");
        assert_eq!(normalise("_real,_time "), "real,time");
    }

    #[test]
    fn parabola_derivative_is_exact_for_quadratics() {
        let t = [0.0, 0.3, 0.5, 1.1];
        let y: Vec<DVec3> = t.iter().map(|&s| DVec3::splat(2.0 * s * s - s + 3.0)).collect();
        for i in 0..4 {
            let d = derivative3(&t, &y, i);
            assert!((d.x - (4.0 * t[i] - 1.0)).abs() < 1e-12, "{i} {d}");
        }
    }
}
