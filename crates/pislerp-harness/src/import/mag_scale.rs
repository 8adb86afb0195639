//! A magnetometer in unscaled counts made usable: a sphere fitted to its readings (centre: the
//! hard iron; radius: the field's strength in counts), then every reading scaled by the
//! reference field's strength over that radius, so the readings come out in nT. The hard iron
//! stays in the readings (scaled with them) for the estimator's own hard-iron handling; only the
//! unit changes. Needs readings spread over many directions (a flight with turns).

use glam::DVec3;

/// A sphere fitted to points by linear least squares: centre and radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    /// Centre (the hard iron), in the points' unit.
    pub centre: DVec3,
    /// Radius, in the points' unit.
    pub radius: f64,
}

/// The least-squares sphere through `points` (`|p|^2 = 2 c.p + d`, `r^2 = d + |c|^2`), or an
/// error when the points span too few directions to fix one.
pub fn fit_sphere(points: &[DVec3]) -> Result<Sphere, String> {
    if points.len() < 10 {
        return Err(format!("{} magnetometer readings; a sphere fit needs at least 10", points.len()));
    }
    // Normal equations of [2x 2y 2z 1] [c; d] = |p|^2, centred on the mean for conditioning.
    let mean = points.iter().copied().sum::<DVec3>() / points.len() as f64;
    let mut a = [[0.0f64; 5]; 4];
    for p in points {
        let q = *p - mean;
        let row = [2.0 * q.x, 2.0 * q.y, 2.0 * q.z, 1.0];
        let rhs = q.length_squared();
        for i in 0..4 {
            for j in 0..4 {
                a[i][j] += row[i] * row[j];
            }
            a[i][4] += row[i] * rhs;
        }
    }
    let x = solve4(a).ok_or("the magnetometer readings span too few directions for a sphere fit")?;
    let c = DVec3::new(x[0], x[1], x[2]);
    let r2 = x[3] + c.length_squared();
    if !(r2 > 0.0) {
        return Err("the magnetometer readings do not fit a sphere".into());
    }
    Ok(Sphere { centre: c + mean, radius: r2.sqrt() })
}

/// Gaussian elimination with partial pivoting on an augmented 4x5 system.
fn solve4(mut a: [[f64; 5]; 4]) -> Option<[f64; 4]> {
    let scale = a.iter().map(|r| r[..4].iter().fold(0.0f64, |m, x| m.max(x.abs()))).fold(0.0, f64::max);
    for col in 0..4 {
        let pivot = (col..4).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if !(a[pivot][col].abs() > 1e-12 * scale) {
            return None;
        }
        a.swap(col, pivot);
        let pivot_row = a[col];
        for (row, r) in a.iter_mut().enumerate() {
            if row != col {
                let f = r[col] / pivot_row[col];
                for (x, p) in r.iter_mut().zip(pivot_row).skip(col) {
                    *x -= f * p;
                }
            }
        }
    }
    Some(std::array::from_fn(|i| a[i][4] / a[i][i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_hard_iron_larger_than_the_field() {
        let centre = DVec3::new(900.0, -400.0, 250.0);
        let radius = 480.0;
        let points: Vec<DVec3> = (0..200)
            .map(|i| {
                let (a, b) = (i as f64 * 0.37, (i as f64 * 0.11).sin() * 1.4);
                centre + radius * DVec3::new(b.cos() * a.cos(), b.cos() * a.sin(), b.sin())
            })
            .collect();
        let s = fit_sphere(&points).unwrap();
        assert!((s.centre - centre).length() < 1e-6, "{:?}", s.centre);
        assert!((s.radius - radius).abs() < 1e-6);
    }

    #[test]
    fn one_direction_is_refused() {
        let points: Vec<DVec3> = (0..50).map(|i| DVec3::new(i as f64, 0.0, 0.0)).collect();
        assert!(fit_sphere(&points).is_err());
        assert!(fit_sphere(&points[..5]).unwrap_err().contains("at least 10"));
    }
}
