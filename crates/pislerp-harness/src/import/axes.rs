//! Axis mappings of a logged vector to the body FRD frame, and of a logged attitude to the
//! project's body FRD -> NED quaternion.
//!
//! A mapping names where the log's x, y and z axes point: each one of `forward`, `back`,
//! `right`, `left`, `down`, `up`, every body axis once (for example `["forward", "left", "up"]`
//! for a z-up FLU sensor).

use glam::{DMat3, DQuat, DVec3};
use serde::Deserialize;

/// One direction of the body.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BodyDirection {
    /// +x of FRD.
    Forward,
    /// -x of FRD.
    Back,
    /// +y of FRD.
    Right,
    /// -y of FRD.
    Left,
    /// +z of FRD.
    Down,
    /// -z of FRD.
    Up,
}

impl BodyDirection {
    /// The FRD unit vector.
    fn frd(self) -> DVec3 {
        match self {
            Self::Forward => DVec3::X,
            Self::Back => -DVec3::X,
            Self::Right => DVec3::Y,
            Self::Left => -DVec3::Y,
            Self::Down => DVec3::Z,
            Self::Up => -DVec3::Z,
        }
    }
}

/// The earth frame of a logged attitude.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum EarthFrame {
    /// North, east, down (the project's).
    #[default]
    Ned,
    /// East, north, up.
    Enu,
}

/// The matrix taking a logged vector to FRD (`v_frd = M v_log`); `None` unless every body axis
/// appears once. `what` names the mapping in the error.
pub fn to_frd(axes: [BodyDirection; 3], what: &str) -> Result<DMat3, String> {
    let m = DMat3::from_cols(axes[0].frd(), axes[1].frd(), axes[2].frd());
    if (m.determinant().abs() - 1.0).abs() > 1e-12 {
        return Err(format!(
            "{what}: axes {axes:?} name a body axis twice; give each of forward/back, right/left, down/up once"
        ));
    }
    Ok(m)
}

/// The body FRD -> NED attitude of a logged body -> earth quaternion `q_log`, whose body axes
/// are `body` (in FRD terms, [`to_frd`]) and whose earth frame is `earth`.
pub fn attitude_to_ned_frd(q_log: DQuat, body_to_frd: DMat3, earth: EarthFrame) -> DQuat {
    let earth_to_ned = match earth {
        EarthFrame::Ned => DMat3::IDENTITY,
        EarthFrame::Enu => DMat3::from_cols(DVec3::Y, DVec3::X, -DVec3::Z),
    };
    // v_ned = E R_log v_body_log, v_body_log = M^T v_frd.
    let m = earth_to_ned * DMat3::from_quat(q_log) * body_to_frd.transpose();
    DQuat::from_mat3(&m).normalize()
}

/// `true` when a body mapping is a rotation (an attitude's body axes must be right-handed).
pub fn is_rotation(m: DMat3) -> bool {
    (m.determinant() - 1.0).abs() < 1e-12
}

#[cfg(test)]
mod tests {
    use super::*;
    use BodyDirection::*;

    #[test]
    fn flu_vectors_become_frd() {
        let m = to_frd([Forward, Left, Up], "gyro").unwrap();
        assert_eq!(m * DVec3::new(1.0, 2.0, 3.0), DVec3::new(1.0, -2.0, -3.0));
        assert!(is_rotation(m));
        let swapped = to_frd([Right, Forward, Down], "acc").unwrap();
        assert_eq!(swapped * DVec3::new(1.0, 2.0, 3.0), DVec3::new(2.0, 1.0, 3.0));
        assert!(!is_rotation(swapped));
        let e = to_frd([Forward, Back, Up], "mag").unwrap_err();
        assert!(e.starts_with("mag: axes"), "{e}");
    }

    #[test]
    fn an_enu_flu_attitude_matches_the_frames_module() {
        let q = DQuat::from_euler(glam::EulerRot::ZYX, 0.7, -0.2, 0.4);
        let flu = to_frd([Forward, Left, Up], "ref").unwrap();
        let ours = attitude_to_ned_frd(q, flu, EarthFrame::Enu);
        let theirs: DQuat = pislerp_quat::ned_frd_from_enu_flu(q);
        assert!(pislerp_quat::angle_between(ours, theirs) < 1e-12);
        let same = attitude_to_ned_frd(q, DMat3::IDENTITY, EarthFrame::Ned);
        assert!(pislerp_quat::angle_between(same, q) < 1e-12);
    }
}
