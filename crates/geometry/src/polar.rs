//! Section drag polars typed as AVL takes them (`CDCL`): three (c_l, c_d) points, the drag minimum
//! between the two stall points, and AVL's piecewise-parabolic c_d(c_l) through them.

/// AVL's typed section polar: the lift and drag at the point before negative stall, at minimum
/// drag, and at the point before positive stall (in that order of lift, whatever the file's
/// order). Between the points c_d is parabolic with zero slope at the minimum; beyond the stall
/// points it rises by a further [`CDCL_STALL_RISE`] per [`CDCL_STALL_SPAN`] of lift, squared
/// (AVL's `cdcl.f`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cdcl {
    /// c_l and c_d at the negative stall point.
    pub negative: [f64; 2],
    /// c_l and c_d at minimum drag.
    pub minimum: [f64; 2],
    /// c_l and c_d at the positive stall point.
    pub positive: [f64; 2],
}

/// The drag rise beyond a stall point over [`CDCL_STALL_SPAN`] of lift (AVL's `CDINC`).
pub const CDCL_STALL_RISE: f64 = 0.05;

/// The lift over which the drag beyond stall rises by [`CDCL_STALL_RISE`] (AVL's `CLINC`).
pub const CDCL_STALL_SPAN: f64 = 0.2;

impl Cdcl {
    /// The polar through three (c_l, c_d) points in any order, sorted by lift as AVL sorts them.
    /// `None` unless the three lifts are finite and distinct and the drags finite.
    pub fn from_points(values: [f64; 6]) -> Option<Self> {
        if values.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let mut points = [[values[0], values[1]], [values[2], values[3]], [values[4], values[5]]];
        points.sort_by(|a, b| a[0].total_cmp(&b[0]));
        if !(points[0][0] < points[1][0] && points[1][0] < points[2][0]) {
            return None;
        }
        Some(Self { negative: points[0], minimum: points[1], positive: points[2] })
    }

    /// The polar a strip a fraction `f` of the way from section `a` to section `b` takes: each of
    /// the six numbers interpolated linearly, a section without a polar counting as all zeros
    /// (AVL's rule); `None` where the interpolated minimum drag is zero (AVL then adds no
    /// viscous force) or the lifts fall out of order.
    pub fn between(a: Option<&Cdcl>, b: Option<&Cdcl>, f: f64) -> Option<Self> {
        if a.is_none() && b.is_none() {
            return None;
        }
        let numbers = |p: Option<&Cdcl>| {
            p.map_or([0.0; 6], |p| {
                [p.negative[0], p.negative[1], p.minimum[0], p.minimum[1], p.positive[0], p.positive[1]]
            })
        };
        let (x, y) = (numbers(a), numbers(b));
        let v: [f64; 6] = std::array::from_fn(|k| (1.0 - f) * x[k] + f * y[k]);
        if v[3] == 0.0 || !(v[0] < v[2] && v[2] < v[4]) {
            return None;
        }
        Some(Self { negative: [v[0], v[1]], minimum: [v[2], v[3]], positive: [v[4], v[5]] })
    }

    /// The drag coefficient at lift coefficient `cl` and its slope $dc_d/dc_l$.
    pub fn drag(&self, cl: f64) -> (f64, f64) {
        let ([l1, d1], [l0, d0], [l2, d2]) = (self.negative, self.minimum, self.positive);
        let k = CDCL_STALL_RISE / (CDCL_STALL_SPAN * CDCL_STALL_SPAN);
        if cl < l1 {
            // Beyond negative stall: the parabola's value and slope at the stall point, continued,
            // plus the quadratic rise.
            let slope = 2.0 * (d1 - d0) / (l1 - l0);
            (d1 + slope * (cl - l1) + k * (cl - l1).powi(2), slope + 2.0 * k * (cl - l1))
        } else if cl < l0 {
            let a = (d1 - d0) / (l1 - l0).powi(2);
            (d0 + a * (cl - l0).powi(2), 2.0 * a * (cl - l0))
        } else if cl < l2 {
            let a = (d2 - d0) / (l2 - l0).powi(2);
            (d0 + a * (cl - l0).powi(2), 2.0 * a * (cl - l0))
        } else {
            let slope = 2.0 * (d2 - d0) / (l2 - l0);
            (d2 + slope * (cl - l2) + k * (cl - l2).powi(2), slope + 2.0 * k * (cl - l2))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn through_its_points_smooth_at_the_joins() {
        let p = Cdcl::from_points([1.2, 0.02, -0.4, 0.015, 0.3, 0.008]).unwrap();
        assert_relative_eq!(p.minimum[0], 0.3);
        assert_relative_eq!(p.minimum[1], 0.008);
        for [cl, cd] in [p.negative, p.minimum, p.positive] {
            assert_relative_eq!(p.drag(cl).0, cd, epsilon = 1e-15);
        }
        assert_relative_eq!(p.drag(0.3).1, 0.0);
        // Value and slope continuous across each stall point; the slope is the value's rate.
        for l in [-0.4, 1.2] {
            let (below, above) = (p.drag(l - 1e-9), p.drag(l + 1e-9));
            assert_relative_eq!(below.0, above.0, epsilon = 1e-9);
            assert_relative_eq!(below.1, above.1, epsilon = 1e-6);
        }
        for cl in [-1.0, -0.2, 0.7, 1.6] {
            let numeric = (p.drag(cl + 1e-6).0 - p.drag(cl - 1e-6).0) / 2e-6;
            assert_relative_eq!(p.drag(cl).1, numeric, epsilon = 1e-7);
        }
        // A lift CDCL_STALL_SPAN beyond stall adds CDCL_STALL_RISE to the continued parabola.
        let continued = 0.02 + 2.0 * (0.02 - 0.008) / 0.9 * 0.2;
        assert_relative_eq!(p.drag(1.4).0, continued + 0.05, epsilon = 1e-12);
    }

    #[test]
    fn interpolates_as_avl_does() {
        let p = Cdcl::from_points([-0.5, 0.02, 0.2, 0.01, 1.0, 0.03]).unwrap();
        let half = Cdcl::between(Some(&p), None, 0.5).unwrap();
        assert_relative_eq!(half.minimum[0], 0.1);
        assert_relative_eq!(half.minimum[1], 0.005);
        assert!(Cdcl::between(None, None, 0.3).is_none());
        assert!(Cdcl::between(Some(&p), None, 1.0).is_none());
        assert!(Cdcl::from_points([0.1, 0.01, 0.1, 0.02, 0.3, 0.03]).is_none());
    }
}
