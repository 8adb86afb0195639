//! The few f64 functions parameter derivation needs, from `std` or, without it, `libm`.

/// `exp(x) - 1`, accurate for small `x`.
#[inline]
pub(crate) fn exp_m1(x: f64) -> f64 {
    #[cfg(feature = "std")]
    return x.exp_m1();
    #[cfg(not(feature = "std"))]
    return libm::expm1(x);
}
