//! The centripetal correction of the accelerometer (the paper's eqs. 8 and 15).
//!
//! In a coordinated turn the accelerometer reads gravity plus the centripetal acceleration. With
//! the air-relative velocity `v` fixed in the body (steady flight) the inertial acceleration in
//! body axes is `omega x v`, so the gravity the accelerometer sees is
//! `a' = a - omega x v` (eq. 15). Speed changes (`dv/dt`) and wind changes are not modelled.

use pislerp_quat::Vector3;

/// Which air-relative velocity the centripetal correction of the accelerometer (the paper's
/// eqs. 8 and 15) uses: in a coordinated turn the accelerometer reads gravity plus the centripetal
/// acceleration; with the air-relative velocity `v` fixed in the body (steady flight) the gravity
/// the accelerometer sees is `a' = a - omega x v` (with `PiSlerpParams::airspeed_rate_tau_s`, also
/// less the acceleration of the airspeed's rate along `v`). Wind changes are not modelled.
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(rename_all = "kebab-case"))]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CentripetalModel {
    /// No correction: the accelerometer is taken for gravity.
    Off,
    /// The paper's model: the airspeed along the body x axis, `v = (V, 0, 0)`.
    #[default]
    BodyX,
    /// When the sample carries angle of attack and sideslip, the full air-relative velocity
    /// `v = V (cos a cos b, sin b, sin a cos b)`; otherwise as `BodyX`.
    FlowAngles,
}

/// `a' = a - omega x v` (eq. 15): the accelerometer with the centripetal acceleration removed.
#[inline]
pub(crate) fn corrected_acc<V: Vector3>(acc_m_s2: V, gyr_rad_s: V, air_velocity_m_s: V) -> V {
    acc_m_s2 - gyr_rad_s.cross(air_velocity_m_s)
}
