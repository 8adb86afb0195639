//! Where the instructions of one `pi-slerp` f32 step go: each building block of the step, called
//! alone on the estimator bench's flight (realistic arguments), and the step with one default
//! improvement switched off at a time. Counted by callgrind (`benches/pi_slerp_breakdown.sh`):
//!
//! ```text
//! valgrind --tool=callgrind --toggle-collect='*measure*' \
//!     target/release/examples/pi_slerp_breakdown log 4096
//! ```
//!
//! Usage: `pi_slerp_breakdown NAME STEPS`, `pi_slerp_breakdown --list` (the names),
//! `pi_slerp_breakdown --exe` (this binary's path, for the script).

use std::hint::black_box;
use std::process::ExitCode;

use glam::{Quat, Vec3};
use pislerp_benches::flight::{Flight, FlightSettings, periodic_flight};
use pislerp_estimator::{
    AttitudeEstimator, Initialisation, PiSlerp, PiSlerpParams, Sample, gravity_first, twist_about,
};
use pislerp_quat::{exp, gyro_step_exact, gyro_step_small_rotations, log, rotation_between, try_normalize};

/// The flight's noise seed (the same as the criterion bench's).
const SEED: u64 = 0x5EED_E571;

/// The arguments of one step's building blocks, f32, from the flight.
struct Args {
    q: Quat,
    gyr: Vec3,
    dt: f32,
    acc: Vec3,
    mag: Vec3,
    mag_ref: Vec3,
    q_err: Quat,
    e: Vec3,
}

fn v3(v: [f64; 3]) -> Vec3 {
    Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32)
}

fn args(flight: &Flight) -> Vec<Args> {
    let mag_ref = v3(flight.mag_ref_ned_nt);
    flight
        .steps
        .iter()
        .map(|s| {
            let [w, x, y, z] = s.q_true_wxyz;
            let q = Quat::from_xyzw(x as f32, y as f32, z as f32, w as f32);
            // An error quaternion of a converged filter: about 0.5 deg.
            let e = Vec3::new(0.006, -0.004, 0.003);
            Args {
                q,
                gyr: v3(s.gyr_rad_s),
                dt: s.dt_s as f32,
                acc: v3(s.acc_m_s2),
                mag: v3(s.mag_nt),
                mag_ref,
                q_err: exp(e),
                e,
            }
        })
        .collect()
}

/// Calls `f` on each argument set, cycling, `steps` times. Counted by callgrind.
#[inline(never)]
fn measure<T>(a: &[Args], steps: usize, f: impl Fn(&Args) -> T) {
    let mut left = steps;
    while left > 0 {
        let chunk = left.min(a.len());
        for x in &a[..chunk] {
            black_box(f(black_box(x)));
        }
        left -= chunk;
    }
}

fn filter(params: PiSlerpParams, flight: &Flight) -> PiSlerp<f32> {
    let [w, x, y, z] = flight.q_before_first_wxyz;
    let q0 = Quat::from_xyzw(x as f32, y as f32, z as f32, w as f32);
    PiSlerp::new(params, flight.dt_s, Initialisation::Given(q0)).expect("valid params")
}

fn samples(flight: &Flight) -> Vec<Sample<f32>> {
    let mag_ref = v3(flight.mag_ref_ned_nt);
    flight
        .steps
        .iter()
        .map(|s| {
            Sample::new(s.dt_s as f32, v3(s.gyr_rad_s), v3(s.acc_m_s2))
                .with_mag(v3(s.mag_nt))
                .with_mag_reference(mag_ref)
                .with_airspeed(s.airspeed_m_s as f32)
        })
        .collect()
}

/// Runs `steps` filter steps (after one uncounted pass), counted by callgrind.
#[inline(never)]
fn measure_filter(f: &mut PiSlerp<f32>, s: &[Sample<f32>], steps: usize) {
    let mut left = steps;
    while left > 0 {
        let chunk = left.min(s.len());
        for x in &s[..chunk] {
            f.update(black_box(x));
        }
        left -= chunk;
    }
    black_box(f.attitude());
}

/// A prototype, not in the crate: `gravity_first` specialised for the fixed reference
/// `up = (0, 0, -1)` (NED), to size what a closed form would save. `q_g` takes the unit
/// accelerometer `u` onto `up`: `normalise(1 - u_z, -u_y, u_x, 0)` (the generic
/// `(1 + u.up, u x up)`), and the twist about the vertical is the half-angle quaternion of the
/// horizontal parts `a` (levelled magnetometer) and `b` (reference): `normalise(|a||b| + a.b, 0, 0,
/// a_x b_y - a_y b_x)`. Same special cases as the generic form (near-180-degree tilt and a vertical
/// field give `None` here; the crate falls back to tilt-only then).
#[inline(never)]
fn gravity_first_down(acc: Vec3, mag: Vec3, mag_ref: Vec3) -> Option<Quat> {
    let l2 = acc.length_squared();
    if !(l2 >= f32::MIN_POSITIVE && l2.is_finite()) {
        return None;
    }
    let u = acc * (1.0 / l2.sqrt());
    let w = 1.0 - u.z;
    if w < 16.0 * f32::EPSILON {
        return None;
    }
    let q_g = Quat::from_xyzw(-u.y, u.x, 0.0, w);
    let q_g = q_g * (1.0 / q_g.length());
    let m = q_g * mag;
    let (ax, ay, bx, by) = (m.x, m.y, mag_ref.x, mag_ref.y);
    let (la2, lb2) = (ax * ax + ay * ay, bx * bx + by * by);
    if !(la2 > 1e-12 * mag.length_squared()) || !(lb2 > 1e-12 * mag_ref.length_squared()) {
        return None;
    }
    let ab = (la2 * lb2).sqrt();
    let q_m = Quat::from_xyzw(0.0, 0.0, ax * by - ay * bx, ab + ax * bx + ay * by);
    Some((q_m * (1.0 / q_m.length())) * q_g)
}

const BLOCKS: [&str; 13] = [
    "noop",
    "gyro_step_exact",
    "gyro_step_small_rotations",
    "rotation_between",
    "twist_about",
    "gravity_first",
    "gravity_first_down_prototype",
    "log",
    "exp",
    "try_normalize",
    "length",
    "acos",
    "atan2",
];

/// The step with the default parameters, then with one improvement off at a time (each still
/// takes the full path: both sensors used). Turning the centripetal correction off is not among
/// them: the uncorrected accelerometer then fails the magnetometer's dip gate and the step takes
/// the cheaper tilt-only path, so the difference would not be the correction's cost (one cross
/// product).
const VARIANTS: [&str; 15] = [
    "step:default",
    "step:every-sample",
    "step:interval-0.05s",
    "step:interval-1s",
    "step:no-rotation-trigger",
    "step:no-mag-gate",
    "step:no-rest",
    "step:no-bias-limit",
    "step:no-mag-gate-no-rest-no-bias-limit",
    "step:no-hard-iron",
    "step:no-mag-bias",
    "step:no-acc-bias",
    "step:no-alpha-estimation",
    "step:no-error-gain",
    "step:no-acc-lowpass",
];

fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    if argv.len() == 1 && argv[0] == "--list" {
        for n in BLOCKS.iter().chain(&VARIANTS) {
            println!("{n}");
        }
        return ExitCode::SUCCESS;
    }
    if argv.len() == 1 && argv[0] == "--exe" {
        return match std::env::current_exe() {
            Ok(p) => {
                println!("{}", p.display());
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("pi_slerp_breakdown: {e}");
                ExitCode::FAILURE
            }
        };
    }
    let [name, steps] = argv.as_slice() else {
        eprintln!("usage: pi_slerp_breakdown NAME STEPS | --list | --exe");
        return ExitCode::from(2);
    };
    let Ok(steps) = steps.parse::<usize>() else {
        eprintln!("pi_slerp_breakdown: STEPS must be a count");
        return ExitCode::from(2);
    };
    let flight = periodic_flight(&FlightSettings::default(), SEED);
    let a = args(&flight);
    let up = Vec3::new(0.0, 0.0, -1.0);
    match name.as_str() {
        "noop" => measure(&a, steps, |x| x.dt),
        "gyro_step_exact" => measure(&a, steps, |x| gyro_step_exact(x.q, x.gyr, x.dt)),
        "gyro_step_small_rotations" => measure(&a, steps, |x| gyro_step_small_rotations(x.q, x.gyr, x.dt)),
        "rotation_between" => measure(&a, steps, |x| rotation_between(x.acc, up)),
        "twist_about" => measure(&a, steps, |x| twist_about(up, x.mag, x.mag_ref)),
        "gravity_first" => measure(&a, steps, |x| gravity_first(x.acc, x.mag, up, x.mag_ref)),
        "gravity_first_down_prototype" => {
            let worst = a
                .iter()
                .map(|x| {
                    let g = gravity_first(x.acc, x.mag, up, x.mag_ref).expect("a rotation");
                    let p = gravity_first_down(x.acc, x.mag, x.mag_ref).expect("a rotation");
                    // 2 |vector part| of the difference rotation: no acos rounding near 0.
                    let d = g.conjugate() * p;
                    2.0 * d.xyz().length()
                })
                .fold(0.0_f32, f32::max);
            // The same, away from a twist of 180 deg (heading opposite to the reference's), where
            // `1 + cos` cancels in both forms (error about EPSILON / (pi - twist) rad in f32).
            let worst_away = a
                .iter()
                .filter(|x| {
                    let m = rotation_between(x.acc, up).expect("a rotation") * x.mag;
                    let (h, r) = (Vec3::new(m.x, m.y, 0.0), Vec3::new(x.mag_ref.x, x.mag_ref.y, 0.0));
                    h.angle_between(r) < 179_f32.to_radians()
                })
                .map(|x| {
                    let g = gravity_first(x.acc, x.mag, up, x.mag_ref).expect("a rotation");
                    let p = gravity_first_down(x.acc, x.mag, x.mag_ref).expect("a rotation");
                    2.0 * (g.conjugate() * p).xyz().length()
                })
                .fold(0.0_f32, f32::max);
            eprintln!(
                "gravity_first_down_prototype: largest difference from gravity_first {worst:e} rad, \
                 {worst_away:e} rad with the twist below 179 deg"
            );
            measure(&a, steps, |x| gravity_first_down(x.acc, x.mag, x.mag_ref))
        }
        "log" => measure(&a, steps, |x| log(x.q_err)),
        "exp" => measure(&a, steps, |x| exp(x.e * 0.0033)),
        "try_normalize" => measure(&a, steps, |x| try_normalize(x.q)),
        "length" => measure(&a, steps, |x| x.mag.length()),
        "acos" => measure(&a, steps, |x| (x.acc.dot(x.mag) / 1e6).acos()),
        "atan2" => measure(&a, steps, |x| x.acc.y.atan2(x.acc.z)),
        v if v.starts_with("step:") => {
            let mut p = PiSlerpParams::default();
            match v {
                "step:default" => {}
                "step:every-sample" => p.correction_interval_s = 0.0,
                "step:interval-0.05s" => p.correction_interval_s = 0.05,
                "step:interval-1s" => p.correction_interval_s = 1.0,
                "step:no-rotation-trigger" => p.correction_max_rotation_deg = f64::INFINITY,
                "step:no-hard-iron" => p.hard_iron = None,
                "step:no-mag-bias" => p.mag_bias_tau_s = None,
                "step:no-acc-bias" => p.acc_bias_tau_s = None,
                "step:no-alpha-estimation" => p.alpha_estimation_tau_s = None,
                "step:no-error-gain" => p.error_gain_ref_deg = None,
                "step:no-acc-lowpass" => p.acc_lowpass_tau_s = None,
                "step:no-mag-gate" => p.mag_gate = None,
                "step:no-rest" => p.rest = None,
                "step:no-bias-limit" => p.max_bias_deg_s = None,
                "step:no-mag-gate-no-rest-no-bias-limit" => {
                    p.mag_gate = None;
                    p.rest = None;
                    p.max_bias_deg_s = None;
                }
                _ => {
                    eprintln!("pi_slerp_breakdown: no variant {v:?}");
                    return ExitCode::from(2);
                }
            }
            let s = samples(&flight);
            let mut f = filter(p, &flight);
            for x in &s {
                f.update(x);
            }
            for x in &s {
                f.update(x);
                let normal = pislerp_estimator::Status { correction_skipped: false, ..f.status() };
                if normal != pislerp_estimator::Status::default() {
                    eprintln!("pi_slerp_breakdown: {v}: a step off the normal path: {:?}", f.status());
                    return ExitCode::FAILURE;
                }
            }
            measure_filter(&mut f, &s, steps);
        }
        other => {
            eprintln!("pi_slerp_breakdown: no block {other:?} (see --list)");
            return ExitCode::from(2);
        }
    }
    ExitCode::SUCCESS
}
