//! The ground segments of a plan (`ground_idle`, `taxi`, `takeoff`, `landing`): their keys,
//! defaults and checks, resolved into legs. The ground model itself is [`crate::ground`].
//!
//! Defaults (per airframe where they depend on its speeds; `V_s` is the 1-g stall speed):
//! taxi `speed_m_s` 3, taxi steering `turn_rate_deg_s` 20; take-off `rotation_airspeed_m_s`
//! 1.15 `V_s`, `climb_rate_m_s` 0.1 x the cruise airspeed, climb-out `airspeed_m_s` the start
//! airspeed; landing `airspeed_m_s` the larger of 1.3 `V_s` and the minimum airspeed,
//! `glide_slope_deg` 4, `flare_height_m` 3.

use crate::error::ConfigError;
use crate::plan::{
    End, Envelope, FlightPlan, Lateral, Leg, Phase, Segment, SegmentKind, label_of, positive, seg_err,
};

/// Default taxi ground speed (m/s).
pub const DEFAULT_TAXI_SPEED_M_S: f64 = 3.0;
/// Highest taxi speed accepted (m/s).
pub const MAX_TAXI_SPEED_M_S: f64 = 10.0;
/// Default taxi steering rate limit (deg/s).
pub const DEFAULT_TAXI_TURN_RATE_DEG_S: f64 = 20.0;
/// Default rotation airspeed, in 1-g stall speeds.
pub const ROTATION_STALL_FACTOR: f64 = 1.15;
/// Default climb-out rate, in cruise airspeeds (m/s per m/s).
pub const CLIMB_OUT_RATE_PER_CRUISE: f64 = 0.1;
/// Default approach airspeed, in 1-g stall speeds.
pub const APPROACH_STALL_FACTOR: f64 = 1.3;
/// Default glide slope (deg).
pub const DEFAULT_GLIDE_SLOPE_DEG: f64 = 4.0;
/// Default flare height (m).
pub const DEFAULT_FLARE_HEIGHT_M: f64 = 3.0;
/// Airspeed ramp of the take-off and landing airspeed commands (m/s^2).
const AIRSPEED_RAMP_M_S2: f64 = 0.5;

/// Resolves a ground segment (or a `landing`), updating the running altitude, airspeed and
/// whether the aircraft is on the ground after it.
pub(crate) fn resolve_ground_segment(
    i: usize,
    s: &Segment,
    plan: &FlightPlan,
    env: &Envelope,
    alt: &mut f64,
    va: &mut f64,
    on_ground: &mut bool,
) -> Result<Leg, ConfigError> {
    let err = |reason: String| seg_err(i, s, &reason);
    let pos = |key: &str, v: Option<f64>| positive(i, s, key, v);
    let ground = plan.ground_alt_m();
    let stall = plan.stall_speed_m_s();
    let course = match s.course_deg {
        Some(c) if !c.is_finite() => return Err(err("`course_deg` must be finite".into())),
        c => c.map(f64::to_radians),
    };
    let in_envelope = |key: &str, v: f64| {
        if v.is_finite() && v >= env.v_min && v <= env.v_max {
            Ok(v)
        } else {
            Err(err(format!(
                "`{key}` {v} m/s outside the envelope [{:.1}, {:.1}] m/s (stall margin / max speed)",
                env.v_min, env.v_max
            )))
        }
    };
    let mut leg = Leg {
        number: i + 1,
        label: label_of(s),
        lateral: Lateral::Course(course),
        alt_target_m: ground,
        alt_rate_m_s: 2.0,
        airspeed_target_m_s: *va,
        airspeed_rate_m_s2: AIRSPEED_RAMP_M_S2,
        end: End::Stopped,
        phase: Phase::GroundIdle,
    };
    match s.kind {
        SegmentKind::GroundIdle | SegmentKind::Taxi => {
            let d = pos("duration_s", s.duration_s)?
                .ok_or_else(|| err(format!("`{}` needs `duration_s`", s.kind.name())))?;
            leg.end = End::Duration(d);
            if s.kind == SegmentKind::Taxi {
                let speed = pos("speed_m_s", s.speed_m_s)?.unwrap_or(DEFAULT_TAXI_SPEED_M_S);
                if speed > MAX_TAXI_SPEED_M_S {
                    return Err(err(format!(
                        "`speed_m_s` {speed} m/s is faster than a taxi ({MAX_TAXI_SPEED_M_S} m/s at most)"
                    )));
                }
                let rate = pos("turn_rate_deg_s", s.turn_rate_deg_s)?.unwrap_or(DEFAULT_TAXI_TURN_RATE_DEG_S);
                if rate > 90.0 {
                    return Err(err(format!(
                        "`turn_rate_deg_s` {rate} deg/s: at most 90 deg/s on the ground"
                    )));
                }
                leg.phase = Phase::Taxi {
                    speed_m_s: speed,
                    course_rad: course,
                    turn_rate_max_rad_s: rate.to_radians(),
                };
            }
        }
        SegmentKind::Takeoff => {
            let target = match s.alt_m {
                Some(a) if a.is_finite() => a,
                Some(_) => return Err(err("`alt_m` must be finite".into())),
                None => return Err(err("`takeoff` needs the climb-out target `alt_m`".into())),
            };
            if target < ground + plan.limits.min_agl_m {
                return Err(err(format!(
                    "climb-out target {target:.1} m is below the ground ({ground:.1} m) plus limits.min_agl_m ({:.1} m)",
                    plan.limits.min_agl_m
                )));
            }
            let climb_va = in_envelope("airspeed_m_s", s.airspeed_m_s.unwrap_or(*va))?;
            let rotation = pos("rotation_airspeed_m_s", s.rotation_airspeed_m_s)?
                .unwrap_or(ROTATION_STALL_FACTOR * stall);
            if rotation < 1.05 * stall || rotation > env.v_max {
                return Err(err(format!(
                    "`rotation_airspeed_m_s` {rotation} m/s outside [{:.1}, {:.1}] m/s (1.05 x stall, max speed)",
                    1.05 * stall,
                    env.v_max
                )));
            }
            let rate = pos("climb_rate_m_s", s.climb_rate_m_s)?
                .unwrap_or(CLIMB_OUT_RATE_PER_CRUISE * plan.aircraft.model.cruise_airspeed_m_s());
            let gamma = (rate / climb_va.min(rotation)).clamp(-1.0, 1.0).asin();
            if gamma > plan.limits.max_climb_angle_deg.to_radians() {
                return Err(err(format!(
                    "climb-out flight-path angle {:.1} deg beyond limits.max_climb_angle_deg {:.1}",
                    gamma.to_degrees(),
                    plan.limits.max_climb_angle_deg
                )));
            }
            leg.alt_target_m = target;
            leg.alt_rate_m_s = rate;
            leg.airspeed_target_m_s = climb_va;
            leg.end = End::AltitudeCommand;
            leg.phase = Phase::Takeoff { rotation_airspeed_m_s: rotation };
            *alt = target;
            *va = climb_va;
            *on_ground = false;
        }
        SegmentKind::Landing => {
            let approach = in_envelope(
                "airspeed_m_s",
                s.airspeed_m_s.unwrap_or((APPROACH_STALL_FACTOR * stall).max(env.v_min)),
            )?;
            let glide = pos("glide_slope_deg", s.glide_slope_deg)?.unwrap_or(DEFAULT_GLIDE_SLOPE_DEG);
            if glide > plan.limits.max_climb_angle_deg {
                return Err(err(format!(
                    "`glide_slope_deg` {glide} beyond limits.max_climb_angle_deg {:.1}",
                    plan.limits.max_climb_angle_deg
                )));
            }
            let flare = pos("flare_height_m", s.flare_height_m)?.unwrap_or(DEFAULT_FLARE_HEIGHT_M);
            if flare > 30.0 {
                return Err(err(format!("`flare_height_m` {flare} m: at most 30 m")));
            }
            if *alt < ground + flare {
                return Err(err(format!(
                    "starts at {:.1} m, below its flare height {flare} m above the ground ({ground:.1} m)",
                    *alt
                )));
            }
            leg.alt_target_m = ground + flare;
            leg.alt_rate_m_s = approach * glide.to_radians().sin();
            leg.airspeed_target_m_s = approach;
            leg.end = End::Stopped;
            leg.phase = Phase::Landing { flare_height_m: flare };
            *alt = ground;
            *va = plan.start_airspeed_m_s();
            *on_ground = true;
        }
        other => return Err(err(format!("`{}` is not a ground segment", other.name()))),
    }
    Ok(leg)
}
