//! [`PiSlerp::set_state`] refuses a state that would spoil the filter: a zero attitude, or a
//! non-finite number anywhere (built here, inside the crate, where the state's fields are
//! writable), and restores an accepted one as it was.

use glam::{DQuat, DVec3};

use super::PiSlerp;
use crate::estimator::{AttitudeEstimator, Initialisation};
use crate::pi_slerp::PiSlerpParams;
use crate::sample::Sample;

/// A filter after two seconds at rest at 60 Hz, tilted 0.3 rad about y, with a small gyro bias.
fn settled() -> PiSlerp<f64> {
    let q = DQuat::from_rotation_y(0.3);
    let mut f = PiSlerp::<f64>::new(PiSlerpParams::default(), 1.0 / 60.0, Initialisation::Given(q)).unwrap();
    let acc = q.conjugate() * DVec3::new(0.0, 0.0, -9.80665);
    let mag = q.conjugate() * DVec3::new(20_000.0, 0.0, 40_000.0);
    for _ in 0..120 {
        f.update(&Sample::new(1.0 / 60.0, DVec3::new(0.01, 0.0, 0.0), acc).with_mag(mag));
    }
    f
}

#[test]
fn set_state_refuses_a_zero_attitude_and_non_finite_numbers() {
    let mut f = settled();
    let saved = f.state();
    let spoilt: [fn(&mut super::PiSlerpState<f64>); 5] = [
        |s| s.attitude = DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0),
        |s| s.alpha_rad = f64::NAN,
        |s| s.acc_bias_m_s2 = DVec3::new(f64::INFINITY, 0.0, 0.0),
        |s| s.mag_bias_nt = DVec3::new(0.0, f64::NAN, 0.0),
        |s| s.acc_sum_m_s2 = DVec3::new(0.0, 0.0, f64::NAN),
    ];
    for (i, spoil) in spoilt.iter().enumerate() {
        let mut bad = saved;
        spoil(&mut bad);
        assert!(!f.set_state(bad), "spoilt state {i} accepted");
        assert_eq!(f.state(), saved, "state {i} changed by a refused restore");
    }
    // The control: the unspoilt state is accepted as it was.
    assert!(f.set_state(saved));
    assert_eq!(f.state(), saved);
}

#[test]
fn set_state_renormalises_an_attitude_off_unit_norm() {
    let mut f = settled();
    let mut s = f.state();
    s.attitude *= 2.0;
    assert!(f.set_state(s));
    assert!((f.attitude().length() - 1.0).abs() < 1e-12);
}
