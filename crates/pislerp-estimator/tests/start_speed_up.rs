//! The start speed-up of PI-SLERP (`PiSlerpParams::start_speed_up`): the loop runs faster at the
//! filter's start and falls to its own speed over `start_speed_up_s`.

mod common;

use common::{coordinated_turn, run, turn_start};
use glam::{DQuat, DVec3};
use pislerp_estimator::{AttitudeEstimator, Initialisation, PiSlerp, PiSlerpParams, Sample};

const RATE_HZ: f64 = 60.0;

/// A consumer gyro's bias (0.3 deg/s per axis) in a slow coordinated turn at 25 m/s.
fn consumer_turn(seconds: f64) -> Vec<(Sample<f64>, DQuat)> {
    coordinated_turn(0.3, 25.0, seconds, RATE_HZ, DVec3::splat(0.3f64.to_radians()))
}

fn filter(params: PiSlerpParams) -> PiSlerp<f64> {
    PiSlerp::new(params, 1.0 / RATE_HZ, Initialisation::Given(turn_start(0.3))).unwrap()
}

fn without_speed_up() -> PiSlerpParams {
    PiSlerpParams { start_speed_up: None, ..PiSlerpParams::consumer() }
}

/// Feeds both filters the same samples; their attitudes must be equal, bit for bit, after each.
fn step_alike(a: &mut PiSlerp<f64>, b: &mut PiSlerp<f64>, samples: &[(Sample<f64>, DQuat)]) {
    for (s, _) in samples {
        a.update(s);
        b.update(s);
        assert_eq!(a.attitude(), b.attitude());
    }
}

/// A factor of 1 is no speed-up: the attitude is bit for bit the one of the filter without it.
#[test]
fn a_factor_of_one_is_the_filter_without_it() {
    let mut a = filter(PiSlerpParams { start_speed_up: Some(1.0), ..PiSlerpParams::consumer() });
    let mut b = filter(without_speed_up());
    step_alike(&mut a, &mut b, &consumer_turn(90.0));
}

/// The consumer set's speed-up (3 times, over 60 s) has learnt more of the bias after 20 s than
/// the same set without it.
#[test]
fn the_speed_up_learns_a_consumer_bias_sooner() {
    let samples = consumer_turn(20.0);
    let bias_error_deg_s = |params: PiSlerpParams| {
        let mut f = filter(params);
        run(&mut f, &samples);
        (f.gyro_bias_rad_s() - DVec3::splat(0.3f64.to_radians())).length().to_degrees()
    };
    let (with, without) = (bias_error_deg_s(PiSlerpParams::consumer()), bias_error_deg_s(without_speed_up()));
    eprintln!("bias error after 20 s: {with} deg/s with the speed-up, {without} without");
    assert!(with < 0.8 * without, "{with} deg/s with the speed-up, {without} without");
}

/// Once `start_speed_up_s` has passed the filter is the one without the speed-up: given the same
/// state, both go on bit for bit.
#[test]
fn after_its_time_the_speed_up_is_over() {
    let samples = consumer_turn(100.0);
    let (first, rest) = samples.split_at(70 * RATE_HZ as usize);
    let mut a = filter(PiSlerpParams::consumer());
    run(&mut a, first);
    assert_eq!(a.state().start_elapsed_s(), 60.0);
    let mut b = filter(without_speed_up());
    assert!(b.set_state(a.state()));
    step_alike(&mut a, &mut b, rest);
}

/// A state saved during the speed-up, restored into a new filter, goes on bit for bit.
#[test]
fn a_state_saved_during_the_speed_up_is_restored() {
    let samples = consumer_turn(40.0);
    let (first, rest) = samples.split_at(20 * RATE_HZ as usize);
    let mut a = filter(PiSlerpParams::consumer());
    run(&mut a, first);
    let elapsed_s = a.state().start_elapsed_s();
    assert!(elapsed_s > 19.0 && elapsed_s < 21.0, "{elapsed_s}");
    let mut b = filter(PiSlerpParams::consumer());
    assert!(b.set_state(a.state()));
    step_alike(&mut a, &mut b, rest);
}

fn refused(params: PiSlerpParams) -> &'static str {
    PiSlerp::<f64>::new(params, 1.0 / RATE_HZ, Initialisation::FirstSample).unwrap_err().name
}

#[test]
fn a_factor_below_one_is_refused() {
    assert_eq!(
        refused(PiSlerpParams { start_speed_up: Some(0.5), ..PiSlerpParams::consumer() }),
        "start_speed_up"
    );
}

#[test]
fn a_non_finite_factor_is_refused() {
    for f in [f64::NAN, f64::INFINITY] {
        assert_eq!(
            refused(PiSlerpParams { start_speed_up: Some(f), ..PiSlerpParams::consumer() }),
            "start_speed_up"
        );
    }
}

#[test]
fn a_zero_or_non_finite_time_is_refused() {
    for t in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert_eq!(
            refused(PiSlerpParams { start_speed_up_s: t, ..PiSlerpParams::consumer() }),
            "start_speed_up_s"
        );
    }
}
