//! Bad input, for every estimator in f32 and f64: bad start attitudes are refused when the
//! estimator is built, rejected samples leave the state unchanged and are flagged, skipped
//! corrections are flagged, and whatever arrives the attitude stays a finite unit quaternion
//! (proptest over NaN, infinities, zeros, denormals, huge values and bad time steps, from every
//! kind of start).

use pislerp_estimator::{
    AttitudeEstimator, ConfigError, GyroOnly, GyroOnlyParams, Initialisation, MAX_GYRO_RAD_S, Madgwick,
    MadgwickParams, Mahony, MahonyParams, PiSlerp, PiSlerpParams, Sample,
};
use proptest::prelude::*;

macro_rules! robustness_tests {
    ($modname:ident, $real:ident, $quat:ty, $vec:ty) => {
        mod $modname {
            use super::*;
            type R = $real;
            type Q = $quat;
            type V = $vec;

            type Built = Result<Box<dyn AttitudeEstimator<R>>, ConfigError>;

            /// Every estimator built from `init`, or the error each gave.
            fn build_all(init: Initialisation<Q>) -> Vec<(&'static str, Built)> {
                fn boxed<E: AttitudeEstimator<R> + 'static>(e: Result<E, ConfigError>) -> Built {
                    e.map(|e| Box::new(e) as Box<dyn AttitudeEstimator<R>>)
                }
                vec![
                    ("gyro-only", boxed(GyroOnly::new(GyroOnlyParams::default(), init))),
                    ("pi-slerp", boxed(PiSlerp::new(PiSlerpParams::default(), 0.01, init))),
                    ("pi-slerp-paper", boxed(PiSlerp::new(PiSlerpParams::paper(0.02, 1e-4), 0.01, init))),
                    ("mahony", boxed(Mahony::new(MahonyParams { ki_per_s2: 0.1, ..Default::default() }, init))),
                    ("madgwick", boxed(Madgwick::new(MadgwickParams::default(), init))),
                ]
            }

            fn all(init: Initialisation<Q>) -> Vec<(&'static str, Box<dyn AttitudeEstimator<R>>)> {
                build_all(init).into_iter().map(|(name, e)| (name, e.unwrap())).collect()
            }

            /// The samples every estimator must reject: time step not finite or not positive, gyro
            /// not finite or beyond `MAX_GYRO_RAD_S` (at a time step long enough that the rotation
            /// of the step is not small).
            fn must_reject(s: &Sample<R>) -> bool {
                let g = s.gyr_rad_s;
                !(s.dt_s.is_finite() && s.dt_s > 0.0)
                    || !g.is_finite()
                    || (f64::from(g.length()) > MAX_GYRO_RAD_S * 1.001 && s.dt_s >= 1e-3)
            }

            #[test]
            fn bad_start_attitudes_are_refused_by_every_estimator() {
                let bad = [
                    Q::from_xyzw(R::NAN, 0.0, 0.0, 1.0),
                    Q::from_xyzw(0.0, R::INFINITY, 0.0, 1.0),
                    Q::from_xyzw(0.0, 0.0, 0.0, 0.0),
                    Q::from_xyzw(0.0, 0.0, 0.0, 2.0),
                    Q::from_xyzw(1.0, 1.0, 0.0, 0.0),
                    Q::from_xyzw(R::MIN_POSITIVE, 0.0, 0.0, 0.0),
                ];
                for q in bad {
                    for (name, e) in build_all(Initialisation::Given(q)) {
                        let err = e.err().unwrap_or_else(|| panic!("{name} accepted {q:?}"));
                        assert_eq!(err.name, "initialisation", "{name}");
                    }
                }
            }

            #[test]
            fn nearly_unit_start_is_accepted_and_normalised() {
                let q = Q::from_rotation_x(0.3) * (1.0 + 5e-4);
                for (name, e) in all(Initialisation::Given(q)) {
                    assert!((e.attitude().length() - 1.0).abs() < 1e-6, "{name}");
                    assert!(pislerp_quat::angle_between(e.attitude(), Q::from_rotation_x(0.3)) < 1e-3, "{name}");
                }
            }

            #[test]
            fn gyro_beyond_the_mems_range_is_rejected_and_state_kept() {
                for (name, mut e) in all(Initialisation::Given(start())) {
                    e.update(&good());
                    let before = e.attitude();
                    for g in [V::new(1e6, 0.0, 0.0), V::new(0.0, -800.0, 800.0)] {
                        e.update(&Sample { gyr_rad_s: g, ..good() });
                        assert!(e.status().sample_rejected, "{name} {g:?}");
                        assert_eq!(e.attitude(), before, "{name}");
                    }
                    e.update(&Sample { gyr_rad_s: V::new(0.0, 0.0, 900.0), ..good() });
                    assert!(!e.status().sample_rejected, "{name}: 900 rad/s is within the limit");
                }
            }

            fn good() -> Sample<R> {
                Sample::new(0.01, V::new(0.01, -0.02, 0.005), V::new(0.3, -0.2, -9.7))
                    .with_mag(V::new(17_000.0, -6_000.0, -14_000.0))
                    .with_mag_reference(V::new(16_700.0, -6_400.0, -14_500.0))
                    .with_airspeed(20.0)
            }

            fn start() -> Q {
                Q::from_rotation_z(0.5)
            }

            #[test]
            fn non_finite_gyro_is_rejected_and_state_kept() {
                for (name, mut e) in all(Initialisation::Given(start())) {
                    e.update(&good());
                    let before = e.attitude();
                    for g in [V::new(R::NAN, 0.0, 0.0), V::new(0.0, R::INFINITY, 0.0)] {
                        e.update(&Sample { gyr_rad_s: g, ..good() });
                        assert!(e.status().sample_rejected, "{name}");
                        assert_eq!(e.attitude(), before, "{name}");
                    }
                }
            }

            #[test]
            fn bad_dt_is_rejected_and_state_kept() {
                for (name, mut e) in all(Initialisation::Given(start())) {
                    for dt in [0.0, -0.01, R::NAN, R::INFINITY] {
                        e.update(&Sample { dt_s: dt, ..good() });
                        assert!(e.status().sample_rejected, "{name} dt={dt}");
                        assert_eq!(e.attitude(), start(), "{name}");
                    }
                }
            }

            #[test]
            fn bad_accelerometer_is_skipped_and_flagged() {
                for (name, mut e) in all(Initialisation::Given(start())) {
                    for a in [V::ZERO, V::new(R::NAN, 0.0, -9.8), V::new(0.0, 0.0, R::NEG_INFINITY)] {
                        e.update(&Sample { acc_m_s2: a, ..good() });
                        let s = e.status();
                        assert!(s.acc_rejected && !s.sample_rejected, "{name}");
                        assert!((e.attitude().length() - 1.0).abs() < 1e-5);
                    }
                }
            }

            #[test]
            fn bad_magnetometer_is_skipped_and_flagged() {
                for (name, mut e) in all(Initialisation::Given(start())) {
                    if name == "gyro-only" {
                        continue;
                    }
                    for m in [V::ZERO, V::new(R::NAN, 0.0, 0.0)] {
                        e.update(&good().with_mag(m));
                        assert!(e.status().mag_rejected && !e.status().acc_rejected, "{name}");
                    }
                }
            }

            #[test]
            fn long_gap_is_bounded_and_flagged() {
                for (name, mut e) in all(Initialisation::Given(Q::IDENTITY)) {
                    e.update(&Sample { dt_s: 3600.0, gyr_rad_s: V::new(0.0, 0.0, 1.0), ..good() });
                    assert!(e.status().gap_bounded, "{name}");
                    // At most max_dt (0.5 s) of 1 rad/s was integrated, plus the correction.
                    let angle = pislerp_quat::angle_between(e.attitude(), Q::IDENTITY);
                    assert!(angle < 0.6 + 0.2, "{name}: {angle}");
                }
            }

            #[test]
            fn initialising_until_a_valid_accelerometer() {
                for (name, mut e) in all(Initialisation::FirstSample) {
                    assert!(e.status().initialising, "{name}");
                    e.update(&Sample { acc_m_s2: V::ZERO, ..good() });
                    assert!(e.status().initialising, "{name}");
                    e.update(&good());
                    assert!(!e.status().initialising, "{name}");
                }
            }

            fn component() -> impl Strategy<Value = R> {
                prop_oneof![
                    4 => -20.0..20.0 as R,
                    1 => Just(R::NAN),
                    1 => Just(R::INFINITY),
                    1 => Just(R::NEG_INFINITY),
                    1 => Just(0.0 as R),
                    1 => Just(R::MAX),
                    1 => Just(R::MIN_POSITIVE),
                    1 => Just(R::MIN_POSITIVE / 8.0),
                    1 => Just(-R::MIN_POSITIVE / 1024.0),
                    1 => Just(-1e30 as R),
                    1 => Just(2e3 as R),
                ]
            }

            fn vector() -> impl Strategy<Value = V> {
                (component(), component(), component()).prop_map(|(x, y, z)| V::new(x, y, z))
            }

            fn sample() -> impl Strategy<Value = Sample<R>> {
                (
                    prop_oneof![
                        6 => 0.0001..0.1 as R,
                        1 => component(),
                        1 => Just(1e6 as R),
                        1 => Just(-0.01 as R),
                        1 => Just(R::MIN_POSITIVE / 8.0),
                    ],
                    vector(),
                    vector(),
                    proptest::option::of(vector()),
                    proptest::option::of(component()),
                    proptest::option::of(vector()),
                    proptest::option::of((component(), component())),
                )
                    .prop_map(|(dt, g, a, m, v, r, fl)| {
                        let mut s = Sample::new(dt, g, a);
                        s.mag_nt = m;
                        s.airspeed_m_s = v;
                        s.mag_ref_ned_nt = r;
                        s.flow_angles = fl.map(|(alpha_rad, beta_rad)| pislerp_estimator::FlowAngles { alpha_rad, beta_rad });
                        s
                    })
            }

            proptest! {
                #![proptest_config(ProptestConfig::with_cases(500))]
                #[test]
                fn attitude_is_always_a_finite_unit_quaternion(
                    samples in proptest::collection::vec(sample(), 1..40),
                    q_start in (component(), component(), component(), component()),
                ) {
                    let arbitrary = Q::from_xyzw(q_start.0, q_start.1, q_start.2, q_start.3);
                    let inits = [
                        Initialisation::FirstSample,
                        Initialisation::Given(start()),
                        Initialisation::Given(arbitrary),
                        Initialisation::Given(arbitrary.normalize()),
                    ];
                    for init in inits {
                        for (name, built) in build_all(init) {
                            let Ok(mut e) = built else {
                                // Refused: only a start that is not a finite unit quaternion may be.
                                let Initialisation::Given(q) = init else { panic!("{name}: FirstSample refused") };
                                prop_assert!(!q.is_finite() || (q.length() - 1.0).abs() > 1e-3, "{} refused {:?}", name, q);
                                continue;
                            };
                            for s in &samples {
                                let before = e.attitude();
                                e.update(s);
                                let q = e.attitude();
                                prop_assert!(q.is_finite(), "{} gave {:?} after {:?}", name, q, s);
                                prop_assert!((q.length() - 1.0).abs() < 1e-4, "{} gave |q| = {}", name, q.length());
                                if must_reject(s) {
                                    prop_assert!(e.status().sample_rejected, "{} took {:?}", name, s);
                                    prop_assert_eq!(q, before, "{} changed on a rejected sample", name);
                                }
                            }
                        }
                    }
                }
            }
        }
    };
}

robustness_tests!(f32_tests, f32, glam::Quat, glam::Vec3);
robustness_tests!(f64_tests, f64, glam::DQuat, glam::DVec3);
