//! How the numbers of the estimate and sensor-stream CSVs are printed.
//!
//! Compact form (the default), one fixed precision per class of column:
//!
//! | class | columns | printed |
//! | --- | --- | --- |
//! | time | `t_s` | as given: the shortest text that reads back to the same f64 |
//! | degrees | `*_deg` (Euler angles, errors, latitude, longitude) | 6 decimals (1e-6 deg) |
//! | quaternion | `qw..qz`, `true_qw..true_qz` (unit quaternions) | 9 decimals (9 significant digits of the largest component, 1e-7 deg of attitude) |
//! | other values | gyroscope, accelerometer, magnetometer, airspeed, height, velocity | 9 significant digits (an f32 round-trips in 9) |
//!
//! Trailing zeros are dropped (`0.5`, not `0.500000`), so a value takes only the digits it needs.
//! Full form (`--precision full`): every value as the shortest text that reads back to the same
//! f64 (up to 17 significant digits).
//!
//! The errors a file read back gives are those of the run to the digits the summary prints: the
//! largest rounding is 5e-7 deg on an angle and 5e-10 on a quaternion component.

use std::fmt::Write as _;

/// The digits a CSV writer gives each number.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Precision {
    /// One fixed precision per class of column (the module's table), trailing zeros dropped.
    #[default]
    Compact,
    /// Every value as the shortest text that reads back to the same f64.
    Full,
}

/// What a column holds, which sets its digits in compact form.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnClass {
    /// Time, s: always the shortest round-trip text.
    Time,
    /// An angle in degrees: 6 decimals.
    Degrees,
    /// A component of a unit quaternion: 9 decimals.
    Quaternion,
    /// Any other value (quaternion component, sensor reading, height, velocity): 9 significant
    /// digits.
    Value,
}

/// Decimals of a [`ColumnClass::Degrees`] value in compact form.
pub const DEGREES_DECIMALS: usize = 6;
/// Decimals of a [`ColumnClass::Quaternion`] component in compact form.
pub const QUATERNION_DECIMALS: usize = 9;
/// Significant digits of a [`ColumnClass::Value`] in compact form.
pub const VALUE_SIGNIFICANT_DIGITS: i32 = 9;
/// Beyond this many decimals a tiny value is printed in the shortest round-trip form instead.
const MAX_DECIMALS: i32 = 20;

/// Prints numbers into CSV lines at one [`Precision`].
pub struct NumberWriter {
    precision: Precision,
    shortest: ryu::Buffer,
}

impl NumberWriter {
    /// A writer at `precision`.
    pub fn new(precision: Precision) -> Self {
        Self { precision, shortest: ryu::Buffer::new() }
    }

    /// Appends `x`, printed for a column of `class`, to `line`.
    pub fn push(&mut self, line: &mut String, class: ColumnClass, x: f64) {
        let decimals = match (self.precision, class) {
            (Precision::Full, _) | (_, ColumnClass::Time) => None,
            _ if !x.is_finite() || x == 0.0 => None,
            (Precision::Compact, ColumnClass::Degrees) => Some(DEGREES_DECIMALS as i32),
            (Precision::Compact, ColumnClass::Quaternion) => Some(QUATERNION_DECIMALS as i32),
            (Precision::Compact, ColumnClass::Value) => {
                Some(VALUE_SIGNIFICANT_DIGITS - 1 - exponent10(x.abs()))
            }
        };
        match decimals {
            Some(d) if d <= MAX_DECIMALS => push_fixed(line, x, d.max(0) as usize),
            _ if x == 0.0 => line.push('0'),
            _ => line.push_str(self.shortest.format(x)),
        }
    }
}

/// Appends `x` rounded to `decimals` decimals, trailing zeros (and a bare point) dropped, `-0` as
/// `0`.
fn push_fixed(line: &mut String, x: f64, decimals: usize) {
    let start = line.len();
    if !push_fixed_fast(line, x, decimals) {
        // Writing into a String cannot fail.
        let _ = write!(line, "{x:.decimals$}");
        if line[start..].contains('.') {
            let kept = line.trim_end_matches('0').trim_end_matches('.').len();
            line.truncate(kept);
        }
        if &line[start..] == "-0" {
            line.truncate(start);
            line.push('0');
        }
    }
}

/// `10^k` for `k` in 0..=22, each exact in f64.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18,
    1e19, 1e20, 1e21, 1e22,
];

/// The decimal exponent of `a > 0`, `floor(log10(a))` (within one at exact powers of ten, which
/// only adds or drops one digit).
fn exponent10(a: f64) -> i32 {
    if (1e-21..1e21).contains(&a) {
        let p = |e: i32| if e >= 0 { POW10[e as usize] } else { 1.0 / POW10[(-e) as usize] };
        let mut e = 0i32;
        while e < 21 && a >= p(e + 1) {
            e += 1;
        }
        while e > -21 && a < p(e) {
            e -= 1;
        }
        e
    } else {
        a.log10().floor() as i32
    }
}

/// The exact-rounding fast path of [`push_fixed`]: `x * 10^decimals` rounded to an integer and
/// its digits written with the point put back. Declines (returns false, writing nothing) when the
/// product is too large for exact integers or so close to a half that the product's own rounding
/// could have tipped it; the caller then formats exactly.
fn push_fixed_fast(line: &mut String, x: f64, decimals: usize) -> bool {
    if decimals > 22 {
        return false;
    }
    let scaled = x.abs() * POW10[decimals];
    if !(scaled < 9.0e15) {
        return false;
    }
    let whole = scaled.trunc();
    let fraction = scaled - whole;
    // The product carries a relative error below 2^-53: near a half the rounding is decided
    // exactly instead.
    if (fraction - 0.5).abs() <= scaled * 4.0e-16 + 1e-300 {
        return false;
    }
    let mut n = whole as u64 + u64::from(fraction > 0.5);
    // Trailing zeros of the decimals are dropped.
    let mut decimals = decimals;
    while decimals > 0 && n.is_multiple_of(10) {
        n /= 10;
        decimals -= 1;
    }
    let negative = x.is_sign_negative() && n > 0;
    // Digits from the right: at most 16 of the integer, a point, a sign.
    let mut text = [0u8; 40];
    let mut at = text.len();
    let mut put = |b: u8| {
        at -= 1;
        text[at] = b;
    };
    let mut written = 0;
    while n > 0 || written <= decimals {
        if written == decimals && decimals > 0 {
            put(b'.');
        }
        put(b'0' + (n % 10) as u8);
        n /= 10;
        written += 1;
    }
    if negative {
        put(b'-');
    }
    line.push_str(std::str::from_utf8(&text[at..]).unwrap_or("NaN"));
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn compact(class: ColumnClass, x: f64) -> String {
        let mut s = String::new();
        NumberWriter::new(Precision::Compact).push(&mut s, class, x);
        s
    }

    #[test]
    fn degrees_get_six_decimals_without_trailing_zeros() {
        assert_eq!(compact(ColumnClass::Degrees, 12.345_678_91), "12.345679");
        assert_eq!(compact(ColumnClass::Degrees, -179.5), "-179.5");
        assert_eq!(compact(ColumnClass::Degrees, 3.0), "3");
        assert_eq!(compact(ColumnClass::Degrees, -1e-9), "0");
        assert_eq!(compact(ColumnClass::Degrees, 0.0), "0");
    }

    #[test]
    fn quaternion_components_get_nine_decimals() {
        assert_eq!(compact(ColumnClass::Quaternion, 0.999_154_093_8), "0.999154094");
        assert_eq!(compact(ColumnClass::Quaternion, -0.000_005_121_680_31), "-0.000005122");
        assert_eq!(compact(ColumnClass::Quaternion, 1.0), "1");
    }

    #[test]
    fn values_get_nine_significant_digits() {
        assert_eq!(compact(ColumnClass::Value, 0.123_456_789_123), "0.123456789");
        assert_eq!(compact(ColumnClass::Value, -0.000_123_456_789_123), "-0.000123456789");
        assert_eq!(compact(ColumnClass::Value, 23_456.789_123_4), "23456.7891");
        assert_eq!(compact(ColumnClass::Value, 1.0), "1");
        assert_eq!(compact(ColumnClass::Value, 1.234_567_891_2e12), "1234567891200");
        // Far below any sensor's resolution: the exact shortest form rather than 20+ zeros.
        assert_eq!(compact(ColumnClass::Value, 1.5e-30), "1.5e-30");
    }

    #[test]
    fn time_and_full_precision_round_trip_exactly() {
        let t = 1.0 / 60.0;
        assert_eq!(compact(ColumnClass::Time, t).parse::<f64>().unwrap(), t);
        let mut s = String::new();
        NumberWriter::new(Precision::Full).push(&mut s, ColumnClass::Value, 0.1 + 0.2);
        assert_eq!(s, "0.30000000000000004");
    }

    #[test]
    fn non_finite_values_read_back() {
        for class in [ColumnClass::Degrees, ColumnClass::Value, ColumnClass::Time] {
            assert!(compact(class, f64::NAN).parse::<f64>().unwrap().is_nan());
            assert_eq!(compact(class, f64::NEG_INFINITY).parse::<f64>().unwrap(), f64::NEG_INFINITY);
        }
    }

    #[test]
    fn the_fast_path_rounds_as_the_standard_formatting() {
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut checked = 0;
        for i in 0..200_000u64 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let mantissa = state as f64 / u64::MAX as f64 - 0.5;
            // Random values, and exact halves of the last decimal (ties) now and then.
            let x = if i % 7 == 0 {
                (state % 2_000_001) as f64 / 2e6 - 0.5
            } else {
                mantissa * 10f64.powi((state % 17) as i32 - 8)
            };
            let decimals = (state >> 40) as usize % 12;
            let mut fast = String::new();
            if push_fixed_fast(&mut fast, x, decimals) {
                let mut exact = format!("{x:.decimals$}");
                if exact.contains('.') {
                    exact = exact.trim_end_matches('0').trim_end_matches('.').to_string();
                }
                if exact == "-0" {
                    exact = "0".into();
                }
                assert_eq!(fast, exact, "{x} to {decimals} decimals");
                checked += 1;
            }
        }
        assert!(checked > 180_000, "the fast path declined too often: {checked}");
    }

    #[test]
    fn exponents_of_ten() {
        for (a, e) in [
            (1.0, 0),
            (9.99, 0),
            (10.0, 1),
            (0.5, -1),
            (0.099, -2),
            (123_456.0, 5),
            (3e-9, -9),
            (2e30, 30),
            (4e-25, -25),
        ] {
            assert_eq!(exponent10(a), e, "{a}");
        }
    }

    #[test]
    fn compact_values_stay_within_their_precision() {
        let mut state = 0x2545_F491_4F6C_DD1Du64;
        for _ in 0..10_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let x = (state as f64 / u64::MAX as f64 - 0.5) * 10f64.powi((state % 13) as i32 - 6);
            let v: f64 = compact(ColumnClass::Value, x).parse().unwrap();
            assert!((v - x).abs() <= 5.01e-9 * x.abs(), "{x} -> {v}");
            let d: f64 = compact(ColumnClass::Degrees, x).parse().unwrap();
            assert!((d - x).abs() <= 5.01e-7, "{x} -> {d}");
        }
    }
}
