//! The rest's bias hold-back (`RestDetection::bias_holdback_s`): the bias learnt in the last
//! seconds of a rest is discarded when the rest ends.
//!
//! A vehicle starts to move more slowly than the rest conditions can see: a taxi's turn that
//! ends in a creep below the gyro threshold, the first seconds of a take-off roll, an engine
//! whose vibration, aliased into the gyro readings, slows to a swing of a few hundredths of a
//! degree per second as the throttle opens, a hand lifting a sensor. The gyro reads that motion,
//! and the rest's bias estimate (a low-pass of the gyro, `RestDetection::bias_tau_s`) takes it
//! in as bias, which the heading then carries into the flight: on the flight family's trainer
//! circuit (`configs/sweeps/family.md`) 0.002-0.003 deg/s from the end of a taxi turn and the
//! take-off roll, 0.4 deg of yaw over the circuit against gyro-only's 0.13.
//!
//! The estimate is snapshotted every `h = bias_holdback_s` seconds of rest; when the rest ends
//! it goes back to the older of the two last snapshots, its value between `h` and `2 h` before
//! the end (at a rest shorter than `h`, its value when the rest began). A bias learnt at rest is
//! kept as long as the rest went on for `2 h` after it, so a still vehicle loses at most `2 h` of
//! a rest that lasts minutes.

use pislerp_quat::{Real, Vector3};

/// The two snapshots of the bias estimate taken during a rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RestHoldback<R: Real> {
    /// The estimate at the start of the last whole block of `h` seconds (or at the rest's start).
    older: R::Vec3,
    /// The estimate at the start of the current block.
    newer: R::Vec3,
    /// Time since `newer` was taken, s.
    since_newer_s: R,
}

impl<R: Real> RestHoldback<R> {
    /// The snapshots of a rest that begins with the estimate `bias`.
    pub(crate) fn starting(bias: R::Vec3) -> Self {
        Self { older: bias, newer: bias, since_newer_s: R::ZERO }
    }

    /// One correction `dt_s` from the last, `was_at_rest` at the last and `at_rest` now, the
    /// bias estimate `bias` (the integral's correction, body frame, rad/s) before this
    /// correction's update, `holdback_s` the block length: snapshots taken during a rest, and
    /// the estimate put back to the older one when the rest ends.
    #[inline]
    pub(crate) fn advance(
        &mut self,
        bias: &mut R::Vec3,
        was_at_rest: bool,
        at_rest: bool,
        dt_s: R,
        holdback_s: R,
    ) {
        match (was_at_rest, at_rest) {
            (false, true) => *self = Self::starting(*bias),
            (true, true) => {
                self.since_newer_s += dt_s;
                if self.since_newer_s >= holdback_s {
                    *self = Self { older: self.newer, newer: *bias, since_newer_s: R::ZERO };
                }
            }
            (true, false) => *bias = self.older,
            (false, false) => {}
        }
    }

    /// `true` when every number is finite.
    pub(crate) fn is_finite(&self) -> bool {
        self.older.is_finite() && self.newer.is_finite() && self.since_newer_s.is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::RestHoldback;
    use pislerp_quat::Vector3;

    type V = glam::DVec3;

    #[test]
    fn the_end_of_a_rest_goes_back_one_to_two_blocks() {
        let mut bias = V::ZERO;
        let mut h = RestHoldback::<f64>::starting(bias);
        h.advance(&mut bias, false, true, 0.5, 2.0);
        // At rest for 5 s, the estimate rising by 1 per second: snapshots at 2 s (value 2) and
        // 4 s (value 4).
        for step in 1..=10 {
            bias = V::new(0.5 * step as f64, 0.0, 0.0);
            h.advance(&mut bias, true, true, 0.5, 2.0);
        }
        h.advance(&mut bias, true, false, 0.5, 2.0);
        assert_eq!(bias.x(), 2.0);
    }

    #[test]
    fn a_rest_shorter_than_a_block_goes_back_to_its_start() {
        let mut bias = V::new(0.1, 0.2, 0.3);
        let mut h = RestHoldback::<f64>::starting(V::ZERO);
        h.advance(&mut bias, false, true, 0.3, 2.0);
        bias = V::new(5.0, 5.0, 5.0);
        h.advance(&mut bias, true, true, 0.3, 2.0);
        h.advance(&mut bias, true, false, 0.3, 2.0);
        assert_eq!(bias, V::new(0.1, 0.2, 0.3));
    }

    #[test]
    fn outside_a_rest_the_estimate_is_left_alone() {
        let mut bias = V::new(0.1, 0.2, 0.3);
        let mut h = RestHoldback::<f64>::starting(V::ZERO);
        h.advance(&mut bias, false, false, 0.3, 2.0);
        assert_eq!(bias, V::new(0.1, 0.2, 0.3));
    }
}
