//! The correction of PI-SLERP (steps 2-7 of the step in [`PiSlerp`]'s docs), in stages, each a function:
//!
//! 1. [`interval_means`](PiSlerp::interval_means): the interval's mean accelerometer, gyro and
//!    magnetometer readings, the hard iron removed from the magnetometer's mean (the fit takes
//!    every correction's reading, before any gate).
//! 2. [`centripetal_correction`](PiSlerp::centripetal_correction) (eqs. 8, 15): the air velocity
//!    and the accelerometer without the centripetal acceleration; before the first attitude,
//!    [`initialise_or_wait`](PiSlerp::initialise_or_wait). Then the propagation (eq. 5, with the
//!    integral's correction of eq. 28), rest detection ([`update_rest`], `rest.rs`: the
//!    conditions, the steady accelerometer and the bias hold-back when a rest ends) and the accelerometer
//!    gate on the earth-frame low-pass ([`gated_acc_ned`](PiSlerp::gated_acc_ned)).
//! 3. [`acc_bias_and_alpha`](PiSlerp::acc_bias_and_alpha): the accelerometer-bias and
//!    angle-of-attack estimates from the residual against gravity.
//! 4. [`magnetometer`](PiSlerp::magnetometer): the magnetometer-bias loop, the reference field and
//!    the magnetometer gate.
//! 5. [`am_correction`](PiSlerp::am_correction) (eqs. 9-19) and
//!    [`pi_merge`](PiSlerp::pi_merge) (eqs. 20-29): the accelerometer/magnetometer attitude, the
//!    PI law's gains and the SLERP merge.
//!
//! Every stage is inlined into the step: the stages are a reading of the code, not calls that
//! cost instructions (benches/README.md).

use pislerp_quat::{Real, Vector3, exp, log};

use super::adaptive_gain::adapted_gains;
use super::air_motion::{air_velocity, airspeed_rate, given_flow, update_alpha};
use super::coarse_gyro::coarse_gyro_on;
use super::mag_bias::{MagBiasStep, heading_turn_fraction, remove_mag_bias};
use super::mag_calibration::calibrate;
use super::mag_gate::mag_gate_accepts;
use super::rest::update_rest;
use super::{Coefficients, Construction, HardIron, HardIronState, PiSlerp, PiSlerpState};
use crate::body_to_earth::BodyToEarth;
use crate::centripetal::corrected_acc;
use crate::estimator::Initialisation;
use crate::init::{acc_ref_ned, initial_attitude};
use crate::input::{Checked, usable};
use crate::length_limit::limit_length;
use crate::sample::{Sample, Status};
use crate::vector_attitude::{field_first, gravity_first_ned, level_correction_ned};

impl<R: Real> PiSlerp<R> {
    /// The full step of a sample whose correction is due (every sample before initialisation and
    /// at `correction_interval_s == 0`): propagation and the accelerometer/magnetometer
    /// correction, with gains for the time since the last correction (`elapsed_s`, this sample's
    /// interval included), in the stages of this file's docs. Inlined into `update` (out
    /// of line, the call and its argument copies cost 60 instructions more on the correction step
    /// and 20 on the steps between).
    #[inline(always)]
    pub(super) fn correct(&mut self, sample: &Sample<R>, checked: Checked<R>, elapsed_s: R) {
        self.state.since_correction_s = R::ZERO;
        // The time the correction's gains cover: since the last correction, but not the time of
        // an accelerometer outage past the interval (`elapsed_s == dt` at every-sample correction).
        let gain_dt_s = elapsed_s.min(self.coefficients.correction_interval_s.max(checked.dt_s));
        let mut status = checked.status;
        let means = self.interval_means(sample, &checked, elapsed_s, gain_dt_s);
        let (acc, air) = self.centripetal_correction(sample, &means);
        if !self.state.initialised {
            self.initialise_or_wait(sample, acc, means.mag_nt, status);
            return;
        }
        // Propagation (eq. 5) with the integral's correction (eq. 28).
        let omega = checked.gyr_rad_s + self.state.bias_correction_rad_s;
        let q_pred = self.params.gyro_step.apply(self.state.attitude, omega, checked.dt_s);
        let (gyr, airspeed) = (means.gyr_rad_s, sample.airspeed_m_s);
        status.at_rest =
            update_rest(&mut self.state, gyr, means.acc_m_s2, airspeed, gain_dt_s, &self.coefficients.rest);
        // The rest of the step works in the earth frame: the vectors are rotated there once with
        // the predicted attitude (one matrix for four rotations) and the accelerometer/magnetometer
        // attitude is found as the earth-frame correction `C = q_am conj(q_pred)`. The rotations
        // are those of `PiSlerp`'s docs, applied on the other side: `log(C)` is the earth-frame form
        // `R e` of the body-frame error `e`, and `q_pred exp(K_p e) = exp(K_p R e) q_pred`.
        let r = BodyToEarth::<R::Vec3>::new(q_pred);
        let acc_ned = self.gated_acc_ned(acc, &r);
        status.acc_rejected = acc_ned.is_none();
        let Some(acc_ned) = acc_ned else {
            return self.keep_prediction(q_pred, status);
        };
        self.acc_bias_and_alpha(acc_ned, &r, gyr, &air, status.at_rest);
        let mag_pair = self.magnetometer(sample, &means, acc_ned, &r, gain_dt_s, &mut status);
        let Some(correction) = self.am_correction(acc_ned, mag_pair) else {
            return self.keep_prediction(q_pred, status);
        };
        self.pi_merge(correction, q_pred, &r, gyr, status.at_rest, air.motion.is_some());
        self.status = status;
    }

    /// Stage 1: the readings a correction uses, the interval's means ([`interval_readings`]
    /// (Self::interval_readings), [`interval_mag`](Self::interval_mag)), with the coefficients
    /// refreshed for `gain_dt_s` and the magnetometer's mean freed of the hard iron
    /// ([`remove_hard_iron`]) and turned to this sample's body frame ([`turn_field`]).
    #[inline(always)]
    fn interval_means(
        &mut self,
        sample: &Sample<R>,
        checked: &Checked<R>,
        elapsed_s: R,
        gain_dt_s: R,
    ) -> IntervalMeans<R> {
        let readings = self.interval_readings(checked, elapsed_s);
        self.refresh_coefficients(gain_dt_s);
        let mag_reading = self.interval_mag(checked.mag);
        let coeffs = &self.coefficients;
        let mag = match (mag_reading, self.params.hard_iron) {
            (Some(m), Some(h)) => Some(remove_hard_iron(&mut self.state, m, gain_dt_s, coeffs, &h, sample)),
            (m, _) => m,
        };
        let mag = match (mag, readings.lag_rad) {
            (Some(m), Some(lag)) => Some(turn_field(m, self.state.mag_bias_nt, lag)),
            (m, _) => m,
        };
        IntervalMeans {
            acc_m_s2: readings.acc_m_s2,
            gyr_rad_s: readings.gyr_rad_s,
            mag_nt: mag,
            lag_rad: readings.lag_rad,
        }
    }

    /// Stage 2, the centripetal correction (eqs. 8, 15; improved: with the estimated angle of
    /// attack and the airspeed's rate, `air_motion.rs`): the interval's mean accelerometer
    /// without the acceleration of the flight path, turned to this sample's body frame (the
    /// corrected mean is gravity in the body frame of the interval's middle), and the air motion
    /// it used. Updates the low-passed airspeed of the airspeed's rate.
    #[inline(always)]
    fn centripetal_correction(
        &mut self,
        sample: &Sample<R>,
        means: &IntervalMeans<R>,
    ) -> (Option<R::Vec3>, AirMotion<R>) {
        let coeffs = &self.coefficients;
        let airspeed = sample.airspeed_m_s.filter(|v| v.is_finite() && *v > R::ONE);
        let flow = given_flow(self.params.centripetal, sample.flow_angles);
        let model = self.params.centripetal;
        let alpha_sin_cos = self.state.alpha_sin_cos;
        // The air velocity and the airspeed it comes from (`None`: no correction).
        let air = airspeed
            .and_then(|speed| Some((air_velocity::<R::Vec3>(model, speed, flow, alpha_sin_cos)?, speed)));
        // The air velocity and the acceleration of the airspeed's rate along it.
        let motion = air.map(|(velocity_m_s, airspeed_m_s)| {
            let rate_m_s2 = match coeffs.airspeed_rate {
                Some((k_lp, tau)) => airspeed_rate(&mut self.state.airspeed_lp_m_s, airspeed_m_s, k_lp, tau),
                None => R::ZERO,
            };
            AirVelocity { velocity_m_s, along_m_s2: velocity_m_s * (rate_m_s2 / airspeed_m_s), airspeed_m_s }
        });
        let acc = means.acc_m_s2.map(|a| match motion {
            Some(m) => corrected_acc(a, means.gyr_rad_s, m.velocity_m_s) - m.along_m_s2,
            None => a,
        });
        let acc = match (acc, means.lag_rad) {
            (Some(a), Some(lag)) => Some(a - lag.cross(a)),
            (a, _) => a,
        };
        (acc, AirMotion { flow_given: flow.is_some(), motion })
    }

    /// Stage 2 before the first attitude: the accelerometer gate (section 3: `0.8 g <= |a'| <=
    /// 1.2 g`) on the corrected body-frame reading, and the first attitude from it and the
    /// magnetometer ([`initialise`](Self::initialise)), or the sample flagged and the start
    /// deferred.
    #[inline(always)]
    fn initialise_or_wait(
        &mut self,
        sample: &Sample<R>,
        acc: Option<R::Vec3>,
        mag: Option<R::Vec3>,
        status: Status,
    ) {
        let mut status = status;
        match acc.filter(|a| acc_in_gate(&self.coefficients, a)) {
            Some(a) => self.initialise(sample, a, mag),
            None => {
                status.acc_rejected = true;
                status.initialising = true;
            }
        }
        self.status = status;
    }

    /// The first attitude from the accelerometer `acc` and the magnetometer `mag`, and the filter's
    /// own reference field when the samples carry none.
    fn initialise(&mut self, sample: &Sample<R>, acc: R::Vec3, mag: Option<R::Vec3>) {
        let (q, reference) = initial_attitude(acc, mag, sample.mag_ref_ned_nt);
        self.state.attitude = q;
        self.state.initialised = true;
        if sample.mag_ref_ned_nt.is_none() {
            self.state.own_mag_ref_ned = reference;
        }
    }

    /// A correction that found no usable accelerometer or no accelerometer/magnetometer attitude:
    /// the predicted attitude stands.
    #[inline(always)]
    fn keep_prediction(&mut self, q_pred: R::Quat, status: Status) {
        self.state.attitude = q_pred;
        self.status = status;
    }

    /// Stage 2, the accelerometer gate: the corrected accelerometer (its estimated bias removed)
    /// in the earth frame, low-passed there (improvement, `acc_lowpass_tau_s`), and kept only
    /// within `0.8 g <= |a'| <= 1.2 g`. Every usable reading enters the low-pass, and the gate then
    /// judges the low-passed vector: a reading far from 1 g during a fast translation is mostly
    /// acceleration that the low-pass averages out, so dropping it (the paper's gate on the raw
    /// reading) would leave long gyro-only stretches.
    #[inline(always)]
    fn gated_acc_ned(&mut self, acc: Option<R::Vec3>, r: &BodyToEarth<R::Vec3>) -> Option<R::Vec3> {
        let coeffs = &self.coefficients;
        let bias_on = self.params.acc_bias_tau_s.is_some();
        let acc_ned = acc.map(|a| r.rotate_to_earth(if bias_on { a - self.state.acc_bias_m_s2 } else { a }));
        let acc_ned = if self.params.acc_lowpass_tau_s.is_some() {
            acc_ned.map(|a_ned| {
                let lp = match self.state.acc_lowpass_ned_m_s2 {
                    Some(lp) => lp + (a_ned - lp) * coeffs.k_acc_lowpass,
                    None => a_ned,
                };
                self.state.acc_lowpass_ned_m_s2 = Some(lp);
                lp
            })
        } else {
            acc_ned
        };
        acc_ned.filter(|a| acc_in_gate(coeffs, a))
    }

    /// Stage 3, the accelerometer-bias estimate (improvement, `acc_bias_tau_s`) and the
    /// angle-of-attack estimate of the centripetal correction (`alpha_estimation_tau_s`, when
    /// the sample gives no flow angles): both from the residual of the gated earth-frame
    /// accelerometer against the gravity the predicted attitude expects, turned to the body
    /// frame. Frozen at rest, where a bias cannot be told from tilt. The angle-of-attack
    /// estimate slows down in rough air (the low-passed `|gyr - gyr_lp|^2`).
    #[inline(always)]
    fn acc_bias_and_alpha(
        &mut self,
        acc_ned: R::Vec3,
        r: &BodyToEarth<R::Vec3>,
        gyr: R::Vec3,
        air: &AirMotion<R>,
        at_rest: bool,
    ) {
        let coeffs = &self.coefficients;
        let bias_on = self.params.acc_bias_tau_s.is_some();
        let alpha_on =
            self.params.alpha_estimation_tau_s.is_some() && !air.flow_given && air.motion.is_some();
        if !(bias_on || alpha_on) || at_rest {
            return;
        }
        let up = acc_ref_ned::<R::Vec3>();
        let residual = r.rotate_to_body(acc_ned - up * coeffs.gravity_m_s2);
        if bias_on {
            self.state.acc_bias_m_s2 =
                limit_length(self.state.acc_bias_m_s2 + residual * coeffs.k_acc_bias, R::ONE);
        }
        if let (true, Some(m)) = (alpha_on, air.motion) {
            let w = self.state.gyr_lp_rad_s + (gyr - self.state.gyr_lp_rad_s) * coeffs.k_acc_lowpass;
            self.state.gyr_lp_rad_s = w;
            let rough = &mut self.state.gyr_roughness_rad2_s2;
            *rough += ((gyr - w).length_squared() - *rough) * coeffs.k_acc_lowpass;
            let calm = R::ONE / (R::ONE + *rough * R::from_f64(1e4));
            let alpha = (self.state.alpha_rad, self.state.alpha_sin_cos);
            (self.state.alpha_rad, self.state.alpha_sin_cos) =
                update_alpha(alpha, residual, w, m.airspeed_m_s, coeffs.k_alpha * calm);
        }
    }

    /// Stage 4, the magnetometer: the reference field (the sample's, else the filter's own from
    /// the first magnetometer reading), the magnetometer-bias loop against a given reference
    /// (improvement, `mag_bias.rs`; its heading-ambiguous part per degree turned, from the
    /// interval's mean rate), and the magnetometer gate (`mag_gate.rs`, which sets
    /// `status.mag_rejected`). Returns the reading and the reference, both in the earth frame
    /// (`None`: no usable magnetometer; the correction then corrects tilt only).
    #[inline(always)]
    fn magnetometer(
        &mut self,
        sample: &Sample<R>,
        means: &IntervalMeans<R>,
        acc_ned: R::Vec3,
        r: &BodyToEarth<R::Vec3>,
        gain_dt_s: R,
        status: &mut Status,
    ) -> Option<(R::Vec3, R::Vec3)> {
        let coeffs = &self.coefficients;
        let at_rest = status.at_rest;
        let given_ref = sample.mag_ref_ned_nt.filter(|m| usable(*m));
        let mag_ref = given_ref.or(self.state.own_mag_ref_ned);
        let mag = match (means.mag_nt, given_ref, coeffs.k_mag_bias) {
            (Some(m), Some(g), km) => {
                let in_use = self.state.mag_calibration.is_some_and(|c| c.in_use);
                let looped = match km {
                    Some(km) if !in_use || coeffs.mag_calibration.is_none() => {
                        // The heading turned in this correction (the bias-corrected mean rate about the
                        // vertical), for the part of the offset a heading error looks like.
                        let k_turn = coeffs.inv_mag_bias_turn_rad.map(|inv| {
                            let omega_ned =
                                r.rotate_to_earth(means.gyr_rad_s + self.state.bias_correction_rad_s);
                            heading_turn_fraction(omega_ned.z(), gain_dt_s, inv)
                        });
                        let step = MagBiasStep { k: km, k_turn, from_start: self.params.mag_bias_from_start };
                        remove_mag_bias(&mut self.state, m, g, r, step, at_rest)
                    }
                    _ => m,
                };
                Some(match coeffs.mag_calibration {
                    Some(c) => calibrate(&mut self.state, m, g, r, c, gain_dt_s, at_rest).unwrap_or(looped),
                    None => looped,
                })
            }
            (m, _, _) => m,
        };
        let mag_pair = match (mag.map(|m| r.rotate_to_earth(m)), mag_ref) {
            (Some(m), Some(field)) => Some((m, field)),
            (Some(h), None) => {
                let field = R::Vec3::new((h.x() * h.x() + h.y() * h.y()).sqrt(), R::ZERO, h.z());
                self.state.own_mag_ref_ned = Some(field);
                Some((h, field))
            }
            (None, _) => None,
        };
        mag_pair.filter(|(m, field)| {
            let ok = mag_gate_accepts(&mut self.state, acc_ned, *m, *field, gain_dt_s, coeffs);
            status.mag_rejected |= !ok;
            ok
        })
    }

    /// Stage 5, the accelerometer/magnetometer attitude (section 4.3, eqs. 9-19) as the
    /// earth-frame correction `C = q_am conj(q_pred)`: field first then gravity about it
    /// (paper), or gravity first (improved); without a usable magnetometer (or when the
    /// construction fails) the tilt-only correction that keeps the heading.
    #[inline(always)]
    fn am_correction(&self, acc_ned: R::Vec3, mag_pair: Option<(R::Vec3, R::Vec3)>) -> Option<R::Quat> {
        match mag_pair {
            Some((m, field)) => match self.params.construction {
                Construction::FieldFirst => field_first(acc_ned, m, acc_ref_ned(), field),
                Construction::GravityFirst => gravity_first_ned(acc_ned, m, field),
            }
            .or_else(|| level_correction_ned(acc_ned)),
            None => level_correction_ned(acc_ned),
        }
    }

    /// Stage 5, the PI law and the SLERP merge: the error (eqs. 24-25) `e = log(C)`, the gains
    /// (rate- and error-dependent, `adaptive_gain.rs`; the rest gains at rest), the integral
    /// (eqs. 26-28) as the bias-correcting rate, limited to `max_bias_rad_s` (at rest pulled
    /// towards the gyro reading), and the SLERP (eqs. 20-23, 29) `q = exp(K_p e) q_pred`. The
    /// heading part (earth z) has its own time constant (`heading_tau_s`); at rest the heading
    /// is held unless `RestDetection::heading_at_rest` (the vehicle does not turn and the gyro's
    /// bias is being learnt, while rest says nothing of the magnetometer's calibration). Then
    /// the coarse-gyro switch (`coarse_gyro.rs`) judges the new bias estimate.
    #[inline(always)]
    fn pi_merge(
        &mut self,
        correction: R::Quat,
        q_pred: R::Quat,
        r: &BodyToEarth<R::Vec3>,
        gyr: R::Vec3,
        at_rest: bool,
        motion_corrected: bool,
    ) {
        let coeffs = &self.coefficients;
        let e_ned = log(correction);
        let (kp, k_bias) = if at_rest {
            (coeffs.kp_rest, R::ZERO)
        } else {
            adapted_gains(&mut self.state, e_ned, gyr, motion_corrected, coeffs)
        };
        let trust = match (coeffs.heading_trust, self.initialisation) {
            (Some(t), Initialisation::Given(_)) => {
                let omega_ned = r.rotate_to_earth(gyr + self.state.bias_correction_rad_s);
                t.advance(&mut self.state, e_ned, omega_ned.z(), coeffs.dt_s)
            }
            _ => R::ONE,
        };
        let h = match (at_rest, coeffs.rest.heading) {
            (true, true) => R::ONE,
            (true, false) => R::ZERO,
            _ => coeffs.heading_ratio * trust,
        };
        // The start speed-up's clock (at rest too), held at its end.
        if let Some((_, duration_s)) = coeffs.start_speed_up {
            self.state.start_elapsed_s = (self.state.start_elapsed_s + coeffs.dt_s).min(duration_s);
        }
        let mut c = self.state.bias_correction_rad_s + r.rotate_to_body(scale_z(e_ned, h * h)) * k_bias;
        if at_rest {
            c = c + (-gyr - c) * coeffs.k_bias_rest;
        }
        self.state.bias_correction_rad_s = limit_length(c, coeffs.max_bias_rad_s);
        let q = exp(scale_z(e_ned, h) * kp) * q_pred;
        self.state.attitude = pislerp_quat::try_normalize(q).unwrap_or(q_pred);
        self.update_coarse_gyro(motion_corrected || at_rest);
    }

    /// Recomputes the coefficients when the time a correction covers differs from theirs.
    fn refresh_coefficients(&mut self, dt_s: R) {
        if dt_s != self.coefficients.dt_s {
            self.coefficients = Coefficients::new(&self.active_params(), dt_s.to_f64());
        }
    }

    /// The coarse-gyro switch after the integral's update (`coarse_gyro.rs`), judged only when
    /// the accelerometer's attitude is the vehicle's (`trusted`: motion-corrected, or at rest);
    /// the coefficients follow a change.
    fn update_coarse_gyro(&mut self, trusted: bool) {
        let Some(c) = self.params.coarse_gyro else { return };
        if !trusted {
            return;
        }
        let min_bias_rad_s = R::from_f64(c.min_bias_deg_s.to_radians());
        let on = coarse_gyro_on(
            self.state.coarse_gyro,
            self.state.bias_correction_rad_s,
            min_bias_rad_s * min_bias_rad_s,
        );
        if on != self.state.coarse_gyro {
            self.state.coarse_gyro = on;
            if let (true, true, Some(start)) =
                (on, c.mag_bias_from_start, self.state.mag_bias_start_nt.take())
            {
                self.state.mag_bias_nt = start;
            }
            self.coefficients = Coefficients::new(&self.active_params(), self.coefficients.dt_s.to_f64());
        }
    }

    /// The accelerometer and gyro readings a correction uses: this sample's, or, after samples
    /// between corrections, the means of the interval's usable readings (this sample's included;
    /// the gyro's is what the correction uses of the rates: centripetal term, angle-of-attack
    /// estimate, bias at rest; the propagation keeps each sample's own). The mean is a box-car
    /// anti-aliasing filter: a correction that took one accelerometer reading in `n` would alias
    /// vibration and translation accelerations above its own Nyquist rate into the low-pass
    /// (measured: `configs/sweeps/pi-slerp-correction-interval.md`, BROAD's vibration and
    /// translation trials). The (corrected) mean of gravity, a vector fixed in the earth frame,
    /// is its body-frame value at the interval's middle, `lag = (elapsed - dt)/2` before this
    /// sample (equally spaced samples): the step turns it to this sample's body frame to first
    /// order, `v(t + lag) = v(t) - (omega x v) lag` (`omega` the bias-corrected mean rate; the
    /// rotation vector `omega lag` is returned), leaving `(|omega| lag)^2 / 2` (0.1 % at 1 rad/s
    /// and a 0.1 s interval). Clears the sums it used.
    #[inline]
    fn interval_readings(&mut self, checked: &Checked<R>, elapsed_s: R) -> IntervalReadings<R> {
        let n = self.state.readings_since_correction;
        match checked.acc_m_s2 {
            Some(a) if n > 0 => {
                let w = R::ONE / R::from_f64(f64::from(n + 1));
                let acc_m_s2 = (self.state.acc_sum_m_s2 + a) * w;
                let gyr_rad_s = (self.state.gyr_sum_rad_s + checked.gyr_rad_s) * w;
                let lag_s = (elapsed_s - checked.dt_s) * R::HALF;
                self.state.acc_sum_m_s2 = R::Vec3::ZERO;
                self.state.gyr_sum_rad_s = R::Vec3::ZERO;
                self.state.readings_since_correction = 0;
                IntervalReadings {
                    acc_m_s2: Some(acc_m_s2),
                    gyr_rad_s,
                    // A turn above 1 rad (beyond what a first-order turn can follow; with a gyro
                    // near the float range, one that would overflow) is not made.
                    lag_rad: Some((gyr_rad_s + self.state.bias_correction_rad_s) * lag_s)
                        .filter(|l| l.length_squared() <= R::ONE),
                }
            }
            // No readings summed (every-sample correction, before initialisation): the sums are
            // zero already.
            acc => IntervalReadings { acc_m_s2: acc, gyr_rad_s: checked.gyr_rad_s, lag_rad: None },
        }
    }

    /// The magnetometer reading a correction uses: this sample's, or after samples between
    /// corrections the mean of the interval's usable readings with this one: one reading in `n`
    /// would leave the heading `n` times the magnetometer's noise variance per correction
    /// (measured on BROAD, `configs/sweeps/pi-slerp-correction-rotation.md`). Not yet turned to
    /// this sample's body frame: the hard-iron fit takes the mean as it is (the turn is for the
    /// earth-fixed field only, [`turn_field`]). `None` when this sample has no reading (the
    /// interval's readings are then dropped: the correction corrects tilt only). Clears the sum.
    #[inline]
    fn interval_mag(&mut self, mag: Option<R::Vec3>) -> Option<R::Vec3> {
        let n = core::mem::replace(&mut self.state.mag_readings_since_correction, 0);
        let sum = core::mem::replace(&mut self.state.mag_sum_nt, R::Vec3::ZERO);
        match mag {
            Some(m) if n > 0 => Some((sum + m) * (R::ONE / R::from_f64(f64::from(n + 1)))),
            m => m,
        }
    }
}

/// Whether `a`'s norm is within the accelerometer gate (`0.8 g <= |a| <= 1.2 g` by default),
/// compared squared.
#[inline(always)]
fn acc_in_gate<R: Real>(coeffs: &Coefficients<R>, a: &R::Vec3) -> bool {
    let n2 = a.length_squared();
    n2 >= coeffs.acc_min2 && n2 <= coeffs.acc_max2
}

/// The readings of a correction after stage 1 ([`PiSlerp::interval_means`]).
struct IntervalMeans<R: Real> {
    /// The accelerometer as measured, m/s^2 (`None`: unusable); rest detection judges it.
    acc_m_s2: Option<R::Vec3>,
    /// The gyro, rad/s.
    gyr_rad_s: R::Vec3,
    /// The magnetometer, the hard iron removed and turned to this sample's body frame, its unit
    /// (`None`: no usable reading).
    mag_nt: Option<R::Vec3>,
    /// The rotation vector from the interval's middle to this sample, rad (`None`: no mean).
    lag_rad: Option<R::Vec3>,
}

/// The air motion of the centripetal correction ([`PiSlerp::centripetal_correction`]).
struct AirMotion<R: Real> {
    /// Whether the sample gave flow angles the model uses (the angle-of-attack estimate then
    /// rests).
    flow_given: bool,
    /// The air velocity the correction used (`None`: no correction).
    motion: Option<AirVelocity<R>>,
}

/// The air velocity of a centripetal correction.
#[derive(Clone, Copy)]
struct AirVelocity<R: Real> {
    /// The air velocity, body frame, m/s.
    velocity_m_s: R::Vec3,
    /// The acceleration of the airspeed's rate along it, m/s^2.
    along_m_s2: R::Vec3,
    /// The airspeed, m/s.
    airspeed_m_s: R,
}

/// The magnetometer reading `m` with the hard-iron offset removed (unchanged until the fit has
/// accepted one). The fit starts at the first reading. When it accepts its first offset the
/// filter's own reference field (if it built one, without a reference in the samples) and the
/// gate's adopted field were built from uncorrected readings: they are dropped, to be rebuilt from
/// the next corrected reading (so the heading is kept, not turned to the old reference).
#[inline]
fn remove_hard_iron<R: Real>(
    state: &mut PiSlerpState<R>,
    m: R::Vec3,
    dt_s: R,
    coeffs: &Coefficients<R>,
    params: &HardIron,
    sample: &Sample<R>,
) -> R::Vec3 {
    let fit = state.hard_iron.get_or_insert_with(|| HardIronState::start(m));
    let first = fit.offset.is_none();
    if fit.update(m, dt_s, coeffs.k_hard_iron, params) && first {
        if sample.mag_ref_ned_nt.is_none() {
            state.own_mag_ref_ned = None;
        }
        state.mag_gate_ref_ned = None;
        state.mag_rejected_s = R::ZERO;
    }
    match fit.offset {
        Some(c) => m - c,
        None => m,
    }
}

/// The interval's mean magnetometer reading `m` (hard iron removed) turned from the body frame
/// of the interval's middle to this sample's by the rotation vector `lag_rad`, like the
/// accelerometer's mean ([`PiSlerp::interval_readings`]): to first order, `m - lag x (m - b)`.
/// Only the earth-fixed field turns with the body; the magnetometer-bias estimate `b` is
/// body-fixed, so it is kept out of the turn.
#[inline]
fn turn_field<V: Vector3>(m: V, bias: V, lag_rad: V) -> V {
    m - lag_rad.cross(m - bias)
}

/// The readings a correction uses ([`PiSlerp::interval_readings`]).
struct IntervalReadings<R: Real> {
    /// The accelerometer, m/s^2 (`None`: unusable).
    acc_m_s2: Option<R::Vec3>,
    /// The gyro, rad/s.
    gyr_rad_s: R::Vec3,
    /// For a mean over the interval: the rotation vector from the interval's middle to this
    /// sample, rad (`omega lag`), which turns the corrected mean into this sample's body frame.
    lag_rad: Option<R::Vec3>,
}

/// `v` with its z component (the earth's vertical: heading) multiplied by `f`.
#[inline(always)]
fn scale_z<V: Vector3>(v: V, f: V::Real) -> V {
    V::new(v.x(), v.y(), v.z() * f)
}
