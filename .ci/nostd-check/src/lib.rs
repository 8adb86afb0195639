//! Links the no_std crates of pislerp into a `#![no_std]` static library, so CI proves they build
//! without `std`. The exported functions keep the generic code instantiated for f32 and f64.
#![no_std]

use core::panic::PanicInfo;

use glam::{DQuat, DVec3, Quat, Vec3};

#[panic_handler]
fn panic(_info: &PanicInfo) -> ! {
    loop {}
}

/// One f32 gyro step and SLERP, as an estimator does each sample.
#[unsafe(no_mangle)]
pub extern "C" fn pislerp_nostd_step_f32(w: f32, dt: f32, t: f32) -> f32 {
    let q = pislerp_quat::gyro_step_exact(Quat::IDENTITY, Vec3::new(w, 0.0, 0.0), dt);
    let r = pislerp_quat::rotation_between(Vec3::Z, Vec3::new(w, 0.0, 1.0)).unwrap_or(Quat::IDENTITY);
    pislerp_quat::angle_between(pislerp_quat::slerp(q, r, t), Quat::IDENTITY)
}

/// The same in f64.
#[unsafe(no_mangle)]
pub extern "C" fn pislerp_nostd_step_f64(w: f64, dt: f64, t: f64) -> f64 {
    let q = pislerp_quat::gyro_step_exact(DQuat::IDENTITY, DVec3::new(w, 0.0, 0.0), dt);
    let e = pislerp_quat::to_euler_zyx(q);
    e.roll_rad + pislerp_quat::wrap_angle(t)
}

/// One f32 PI-SLERP step from a fresh filter: the estimator crate links without std.
#[unsafe(no_mangle)]
pub extern "C" fn pislerp_nostd_filter_f32(gx: f32, ax: f32, dt: f32) -> f32 {
    use pislerp_estimator::{AttitudeEstimator, Initialisation, PiSlerp, PiSlerpParams, Sample};
    let Ok(mut f) = PiSlerp::<f32>::new(PiSlerpParams::default(), 0.01, Initialisation::Given(Quat::IDENTITY)) else {
        return f32::NAN;
    };
    f.update(&Sample::new(dt, Vec3::new(gx, 0.0, 0.0), Vec3::new(ax, 0.0, -9.8)).with_mag(Vec3::X));
    f.attitude().w
}

/// What a sensor driver hands over for each sample: the reading of the estimator crate's no_std
/// example (its README, "Without `std`").
pub struct Reading {
    /// Time since the previous reading, s.
    pub dt_s: f32,
    /// Gyroscope, body FRD, rad/s.
    pub gyr_rad_s: [f32; 3],
    /// Accelerometer, body FRD, m/s^2.
    pub acc_m_s2: [f32; 3],
    /// Magnetometer, body FRD, nT, when the driver has a new one.
    pub mag_nt: Option<[f32; 3]>,
    /// Airspeed, m/s, when there is a pitot.
    pub airspeed_m_s: Option<f32>,
}

/// The README's firmware loop, linked without std: every reading through a fixed-wing PI-SLERP
/// filter, each attitude handed to `publish` once the filter has one.
pub fn run_driver_loop(
    readings: impl Iterator<Item = Reading>,
    mut publish: impl FnMut(Quat),
) -> Result<(), pislerp_estimator::ConfigError> {
    use pislerp_estimator::{AttitudeEstimator, Initialisation, PiSlerp, PiSlerpParams, Sample};
    let mut filter = PiSlerp::<f32>::new(PiSlerpParams::fixed_wing(), 0.01, Initialisation::FirstSample)?;
    for r in readings {
        let gyr = Vec3::from_array(r.gyr_rad_s);
        let mut sample = Sample::new(r.dt_s, gyr, Vec3::from_array(r.acc_m_s2));
        if let Some(m) = r.mag_nt {
            sample = sample.with_mag(Vec3::from_array(m));
        }
        if let Some(v) = r.airspeed_m_s {
            sample = sample.with_airspeed(v);
        }
        filter.update(&sample);
        if !filter.status().initialising {
            publish(filter.attitude());
        }
    }
    Ok(())
}

/// The loop instantiated for the static library: `n` level readings, the last attitude's `w`.
#[unsafe(no_mangle)]
pub extern "C" fn pislerp_nostd_driver_loop(n: u32) -> f32 {
    let level = || Reading {
        dt_s: 0.01,
        gyr_rad_s: [0.0; 3],
        acc_m_s2: [0.0, 0.0, -9.81],
        mag_nt: Some([18_000.0, 0.0, 45_000.0]),
        airspeed_m_s: Some(0.0),
    };
    let mut w = f32::NAN;
    match run_driver_loop(core::iter::repeat_with(level).take(n as usize), |q| w = q.w) {
        Ok(()) => w,
        Err(_) => f32::NAN,
    }
}
