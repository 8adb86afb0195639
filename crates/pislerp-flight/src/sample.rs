//! One output sample of the truth stream.

use glam::{DQuat, DVec3};

use crate::aerosonde::AirData;

/// True state of the aircraft at one output time.
///
/// Frames follow the project conventions: NED earth frame, FRD body frame, `q_body_to_ned` rotates
/// body vectors into NED (`v_ned = q * v_body * conj(q)`, Hamilton). glam stores quaternions as
/// `(x, y, z, w)`; the project writes them **scalar first, (w, x, y, z)** = `(q.w, q.x, q.y, q.z)`.
/// Samples from this crate have `q.w >= 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TruthSample {
    /// Time (s) from the start of the flight.
    pub t_s: f64,
    /// Attitude, body FRD -> NED (unit quaternion, `w >= 0`).
    pub q_body_to_ned: DQuat,
    /// Instantaneous body angular rate relative to the local NED frame at `t_s` (rad/s, body axes):
    /// the `omega` of the integrated state, `q' = q (0, omega) / 2`.
    pub omega_body_rad_s: DVec3,
    /// Interval-average ("coning-free") rate (rad/s): the rotation vector of
    /// `conj(q[k-1]) * q[k]` divided by the output period, so a constant-rate integration
    /// `q[k] = q[k-1] * exp(omega_increment dt / 2)` reproduces the true attitude exactly (to
    /// rounding). Equals `omega_body_rad_s` at the first sample. This is what an ideal gyro with
    /// delta-angle output (integrating over the sample interval) would report.
    pub omega_increment_body_rad_s: DVec3,
    /// Earth rotation rate in body axes (rad/s), `R^T (Omega cos lat, 0, -Omega sin lat)`, when the
    /// plan sets `earth_rate_in_gyro`; zero otherwise. An ideal gyro reads
    /// `omega_body_rad_s + earth_rate_body_rad_s` (see [`TruthSample::gyro_true_rad_s`]).
    pub earth_rate_body_rad_s: DVec3,
    /// Specific force (m/s^2, body axes): aerodynamic and propulsive force over mass, so that
    /// `dv_ned/dt = R f + (0, 0, g)`. About (0, 0, -g) in level flight; what an ideal accelerometer reads.
    pub specific_force_body_m_s2: DVec3,
    /// Air-relative velocity in body axes (m/s): `R^T (v_ned - wind_ned) - gust_body`.
    pub airspeed_body_m_s: DVec3,
    /// Ground velocity in NED (m/s).
    pub vel_ned_m_s: DVec3,
    /// Geodetic latitude (deg, WGS84).
    pub lat_deg: f64,
    /// Longitude (deg).
    pub lon_deg: f64,
    /// Height above the WGS84 ellipsoid (m).
    pub alt_m: f64,
    /// Engine vibration on the accelerometer (m/s^2, body axes): an IMU-side signal that is *not*
    /// part of [`Self::specific_force_body_m_s2`] or of the motion; a sensor simulation adds it to
    /// the ideal reading. Zero unless the plan's `[engine]` sets a vibration (see [`crate::engine`]).
    pub vibration_acc_m_s2: DVec3,
    /// Engine vibration on the gyroscope (rad/s, body axes): as [`Self::vibration_acc_m_s2`], not
    /// part of the attitude or the body rates.
    pub vibration_gyro_rad_s: DVec3,
    /// On the wheels (ground segments and a parked vehicle); false in the air (and for X-Plane
    /// imports, which do not record it).
    pub on_ground: bool,
}

/// `atan2(y, x)` through `atan` of the smaller-over-larger ratio plus the quadrant. glibc's `atan2`
/// takes a slow multi-precision path for some arguments (hundreds of instructions on average in
/// the simulation loop); this agrees with it to a few ulp. Returns 0 for (0, 0) and NaN for NaN input.
pub fn atan2_fast(y: f64, x: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, PI};
    if x.abs() >= y.abs() {
        if x == 0.0 {
            return 0.0;
        }
        let a = (y / x).atan();
        if x > 0.0 {
            a
        } else if y >= 0.0 {
            a + PI
        } else {
            a - PI
        }
    } else {
        let a = -(x / y).atan();
        if y > 0.0 { a + FRAC_PI_2 } else { a - FRAC_PI_2 }
    }
}

/// Roll, pitch, yaw (rad) of `q` in the project's Z-Y-X convention
/// (`q = q_z(yaw) q_y(pitch) q_x(roll)`); pitch from `asin` clamped to [-1, 1] so a quaternion
/// slightly off unit norm at +-90 deg stays finite.
pub fn euler_rad(q: DQuat) -> (f64, f64, f64) {
    let (w, x, y, z) = (q.w, q.x, q.y, q.z);
    let roll = (2.0 * (w * x + y * z)).atan2(1.0 - 2.0 * (x * x + y * y));
    let pitch = (2.0 * (w * y - z * x)).clamp(-1.0, 1.0).asin();
    let yaw = (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z));
    (roll, pitch, yaw)
}

/// Quaternion of Z-Y-X Euler angles (rad): `q_z(yaw) q_y(pitch) q_x(roll)`.
pub fn quat_from_euler_rad(roll: f64, pitch: f64, yaw: f64) -> DQuat {
    DQuat::from_rotation_z(yaw) * DQuat::from_rotation_y(pitch) * DQuat::from_rotation_x(roll)
}

impl TruthSample {
    /// Air data (airspeed, alpha, beta) of [`Self::airspeed_body_m_s`]; zero airspeed gives zeros.
    pub fn air_data(&self) -> AirData {
        AirData::from_body_velocity(self.airspeed_body_m_s)
    }

    /// Angle of attack (rad), `atan2(w_r, u_r)`; 0 at zero airspeed.
    pub fn alpha_rad(&self) -> f64 {
        self.air_data().alpha_rad
    }

    /// Sideslip (rad), `asin(v_r / V_a)`; 0 at zero airspeed.
    pub fn beta_rad(&self) -> f64 {
        self.air_data().beta_rad
    }

    /// True airspeed (m/s).
    pub fn airspeed_m_s(&self) -> f64 {
        self.airspeed_body_m_s.length()
    }

    /// Roll, pitch, yaw (deg), Z-Y-X.
    pub fn euler_deg(&self) -> (f64, f64, f64) {
        let (r, p, y) = euler_rad(self.q_body_to_ned);
        (r.to_degrees(), p.to_degrees(), y.to_degrees())
    }

    /// What an ideal gyro measures: rate relative to NED plus the Earth rate (when enabled). The
    /// transport rate of the NED frame over the curved Earth (`v / R`, about 2e-4 deg/s at 25 m/s) is
    /// not included.
    pub fn gyro_true_rad_s(&self) -> DVec3 {
        self.omega_body_rad_s + self.earth_rate_body_rad_s
    }

    /// Load factor `-f_z / g` (body z), about 1 in level flight and `1/cos(phi)` in a level turn.
    pub fn load_factor(&self, gravity_m_s2: f64) -> f64 {
        -self.specific_force_body_m_s2.z / gravity_m_s2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atan2_fast_matches_atan2() {
        for i in 0..3600 {
            let a = (i as f64 * 0.1 - 180.0).to_radians();
            for r in [1e-3, 1.0, 25.0] {
                let (y, x) = (r * a.sin(), r * a.cos());
                assert!((atan2_fast(y, x) - y.atan2(x)).abs() < 1e-15, "{y} {x}");
            }
        }
        assert_eq!(atan2_fast(0.0, 0.0), 0.0);
        assert_eq!(atan2_fast(0.0, -1.0), std::f64::consts::PI);
        assert!(atan2_fast(f64::NAN, 1.0).is_nan());
    }

    #[test]
    fn euler_round_trip_and_convention() {
        let (r, p, y) = (0.3, -0.2, 2.5);
        let q = quat_from_euler_rad(r, p, y);
        let (r2, p2, y2) = euler_rad(q);
        assert!((r - r2).abs() < 1e-12 && (p - p2).abs() < 1e-12 && (y - y2).abs() < 1e-12);
        // Yaw 90 deg: body x points east.
        let q = quat_from_euler_rad(0.0, 0.0, std::f64::consts::FRAC_PI_2);
        assert!((q * DVec3::X - DVec3::Y).length() < 1e-12);
    }
}
