//! Section drag polars: typed as AVL takes them (`CDCL`: three (c_l, c_d) points, the drag minimum
//! between the two stall points, and AVL's piecewise-parabolic c_d(c_l) through them), or
//! tabulated against lift at several Reynolds numbers ([`PolarTable`], from a section solver or a
//! wind tunnel); a section carries either ([`SectionPolar`]) and a lattice strip the blend of its
//! two sections' ([`StripPolar`]).

use std::sync::Arc;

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

/// A section polar tabulated against lift coefficient at several Reynolds numbers: $c_d(c_l)$
/// linear between the points of each curve and in $\ln Re$ between curves, the end curves held
/// beyond the range of Re. Beyond a curve's lift range (its stall points) the drag continues
/// from the end point along the end segment's slope plus AVL's quadratic stall rise
/// ([`CDCL_STALL_RISE`] per [`CDCL_STALL_SPAN`] squared), as [`Cdcl`] does.
#[derive(Debug, Clone, PartialEq)]
pub struct PolarTable {
    curves: Vec<PolarCurve>,
}

/// One curve of a [`PolarTable`]: its Reynolds number and its (c_l, c_d) points in increasing c_l.
#[derive(Debug, Clone, PartialEq)]
pub struct PolarCurve {
    /// The Reynolds number on the chord.
    pub reynolds: f64,
    /// (c_l, c_d) points, c_l strictly increasing.
    pub points: Vec<[f64; 2]>,
}

impl PolarTable {
    /// The table of `curves`, sorted by Reynolds number. `None` unless there is at least one
    /// curve, every Reynolds number is positive, finite and distinct, and every curve has at
    /// least two finite points in strictly increasing c_l with c_d ≥ 0.
    pub fn new(mut curves: Vec<PolarCurve>) -> Option<Self> {
        curves.sort_by(|a, b| a.reynolds.total_cmp(&b.reynolds));
        let curve_ok = |c: &PolarCurve| {
            c.reynolds.is_finite()
                && c.reynolds > 0.0
                && c.points.len() >= 2
                && c.points.iter().all(|[l, d]| l.is_finite() && d.is_finite() && *d >= 0.0)
                && c.points.windows(2).all(|w| w[0][0] < w[1][0])
        };
        let distinct = curves.windows(2).all(|w| w[0].reynolds < w[1].reynolds);
        (!curves.is_empty() && distinct && curves.iter().all(curve_ok)).then_some(Self { curves })
    }

    /// The curves, in increasing Reynolds number.
    pub fn curves(&self) -> &[PolarCurve] {
        &self.curves
    }

    /// The two curves around `reynolds` and the weight of the upper one (0 at or below the
    /// lowest, 1 at or above the highest).
    fn bracket(&self, reynolds: f64) -> (&PolarCurve, &PolarCurve, f64) {
        let c = &self.curves;
        let k = c.partition_point(|x| x.reynolds <= reynolds);
        if k == 0 {
            (&c[0], &c[0], 0.0)
        } else if k == c.len() {
            (&c[k - 1], &c[k - 1], 0.0)
        } else {
            let (a, b) = (&c[k - 1], &c[k]);
            (a, b, (reynolds / a.reynolds).ln() / (b.reynolds / a.reynolds).ln())
        }
    }

    /// The drag coefficient at lift coefficient `cl` and Reynolds number `reynolds`, and its slope
    /// $dc_d/dc_l$.
    pub fn drag(&self, cl: f64, reynolds: f64) -> (f64, f64) {
        let (a, b, f) = self.bracket(reynolds);
        let (da, sa) = a.drag(cl);
        if f == 0.0 {
            return (da, sa);
        }
        let (db, sb) = b.drag(cl);
        ((1.0 - f) * da + f * db, (1.0 - f) * sa + f * sb)
    }

    /// The lift range of the tabulated (attached) points at `reynolds`: the lowest and highest
    /// c_l, interpolated in ln Re as the drag is.
    pub fn lift_range(&self, reynolds: f64) -> [f64; 2] {
        let (a, b, f) = self.bracket(reynolds);
        let ends = |c: &PolarCurve| [c.points[0][0], c.points[c.points.len() - 1][0]];
        let (ea, eb) = (ends(a), ends(b));
        [(1.0 - f) * ea[0] + f * eb[0], (1.0 - f) * ea[1] + f * eb[1]]
    }
}

impl PolarCurve {
    /// This curve's drag and its slope at `cl`.
    fn drag(&self, cl: f64) -> (f64, f64) {
        let p = &self.points;
        let k = CDCL_STALL_RISE / (CDCL_STALL_SPAN * CDCL_STALL_SPAN);
        let slope = |i: usize| (p[i + 1][1] - p[i][1]) / (p[i + 1][0] - p[i][0]);
        let n = p.len();
        if cl < p[0][0] {
            let (s, d) = (slope(0), cl - p[0][0]);
            (p[0][1] + s * d + k * d * d, s + 2.0 * k * d)
        } else if cl > p[n - 1][0] {
            let (s, d) = (slope(n - 2), cl - p[n - 1][0]);
            (p[n - 1][1] + s * d + k * d * d, s + 2.0 * k * d)
        } else {
            let i = (p.partition_point(|q| q[0] <= cl).max(1) - 1).min(n - 2);
            let s = slope(i);
            (p[i][1] + s * (cl - p[i][0]), s)
        }
    }
}

/// A section's drag polar: typed ([`Cdcl`]) or tabulated over Reynolds number ([`PolarTable`],
/// shared between the sections of a surface).
#[derive(Debug, Clone, PartialEq)]
pub enum SectionPolar {
    /// AVL's three-point polar, the same at every Reynolds number.
    Typed(Cdcl),
    /// A table over lift and Reynolds number.
    Table(Arc<PolarTable>),
}

/// A lattice strip's drag polar, a fraction of the way between its two sections' polars.
#[derive(Debug, Clone, PartialEq)]
pub enum StripPolar {
    /// Typed polars interpolated number by number ([`Cdcl::between`], AVL's rule).
    Typed(Cdcl),
    /// Tables blended by their drags at the strip's c_l and Re: $c_d = (1-f)\,c_{d,a} + f\,c_{d,b}$, a
    /// section without a table counting as zero drag (AVL's rule for a section without a polar).
    Table {
        /// The inner section's table.
        inner: Option<Arc<PolarTable>>,
        /// The outer section's table.
        outer: Option<Arc<PolarTable>>,
        /// The strip's fraction of the way from inner to outer.
        fraction: f64,
    },
}

impl StripPolar {
    /// The polar a fraction `f` of the way from section polar `a` to `b`: typed polars as
    /// [`Cdcl::between`] takes them; where either is a table, the blend of the tables (a typed one
    /// then counts as none). `None` where neither section has a polar.
    pub fn between(a: Option<&SectionPolar>, b: Option<&SectionPolar>, f: f64) -> Option<Self> {
        let table = |p: Option<&SectionPolar>| match p {
            Some(SectionPolar::Table(t)) => Some(t.clone()),
            _ => None,
        };
        let typed = |p: Option<&SectionPolar>| match p {
            Some(SectionPolar::Typed(c)) => Some(*c),
            _ => None,
        };
        let (inner, outer) = (table(a), table(b));
        if inner.is_some() || outer.is_some() {
            (f < 1.0 && inner.is_some() || f > 0.0 && outer.is_some()).then_some(StripPolar::Table {
                inner,
                outer,
                fraction: f,
            })
        } else {
            Cdcl::between(typed(a).as_ref(), typed(b).as_ref(), f).map(StripPolar::Typed)
        }
    }

    /// The drag coefficient at lift coefficient `cl` and chord Reynolds number `reynolds`, and its
    /// slope $dc_d/dc_l$ (a typed polar ignores the Reynolds number).
    pub fn drag(&self, cl: f64, reynolds: f64) -> (f64, f64) {
        match self {
            StripPolar::Typed(c) => c.drag(cl),
            StripPolar::Table { inner, outer, fraction } => {
                let part = |t: &Option<Arc<PolarTable>>, w: f64| {
                    t.as_ref().filter(|_| w > 0.0).map_or((0.0, 0.0), |t| {
                        let (d, s) = t.drag(cl, reynolds);
                        (w * d, w * s)
                    })
                };
                let (a, b) = (part(inner, 1.0 - fraction), part(outer, *fraction));
                (a.0 + b.0, a.1 + b.1)
            }
        }
    }

    /// The upper end of the attached lift range at `reynolds` ([`PolarTable::lift_range`]): the
    /// tables' blended, or the one table's where only one section has a table; `None` for a typed
    /// polar, whose stall points are not a maximum lift.
    pub fn lift_max(&self, reynolds: f64) -> Option<f64> {
        let StripPolar::Table { inner, outer, fraction } = self else { return None };
        let top = |t: &Option<Arc<PolarTable>>| t.as_ref().map(|t| t.lift_range(reynolds)[1]);
        match (top(inner), top(outer)) {
            (Some(a), Some(b)) => Some((1.0 - fraction) * a + fraction * b),
            (Some(a), None) | (None, Some(a)) => Some(a),
            (None, None) => None,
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

    fn table() -> PolarTable {
        let curve = |reynolds: f64, scale: f64| PolarCurve {
            reynolds,
            points: vec![[-0.4, 0.02 * scale], [0.2, 0.01 * scale], [1.0, 0.018 * scale]],
        };
        PolarTable::new(vec![curve(1e6, 1.0), curve(1e5, 2.0)]).unwrap()
    }

    /// Linear in c_l within a curve, linear in ln Re between curves, the end curves held beyond
    /// the Reynolds range, and beyond the lift range the end slope plus the stall rise.
    #[test]
    fn a_table_interpolates_in_lift_and_log_reynolds() {
        let t = table();
        assert_relative_eq!(t.drag(0.2, 1e6).0, 0.01);
        assert_relative_eq!(t.drag(0.6, 1e6).0, 0.014, epsilon = 1e-15);
        assert_relative_eq!(t.drag(0.6, 1e6).1, 0.01, epsilon = 1e-15);
        assert_relative_eq!(t.drag(0.2, 1e5f64.sqrt() * 1e6f64.sqrt()).0, 0.015, epsilon = 1e-12);
        assert_relative_eq!(t.drag(0.2, 1e4).0, 0.02);
        assert_relative_eq!(t.drag(0.2, 1e7).0, 0.01);
        let beyond = t.drag(1.2, 1e6);
        assert_relative_eq!(beyond.0, 0.018 + 0.01 * 0.2 + CDCL_STALL_RISE, epsilon = 1e-12);
        for cl in [-0.9, -0.1, 0.5, 1.3] {
            let numeric = (t.drag(cl + 1e-7, 3e5).0 - t.drag(cl - 1e-7, 3e5).0) / 2e-7;
            assert_relative_eq!(t.drag(cl, 3e5).1, numeric, epsilon = 1e-6);
        }
        let range = t.lift_range(1e6);
        assert_relative_eq!(range[0], -0.4);
        assert_relative_eq!(range[1], 1.0);
        assert!(PolarTable::new(vec![]).is_none());
        assert!(PolarTable::new(vec![PolarCurve { reynolds: 1e5, points: vec![[0.3, 0.01], [0.2, 0.01]] }]).is_none());
    }

    /// A strip between a table and no polar takes its share of the table's drag; typed polars
    /// blend as AVL's.
    #[test]
    fn strips_blend_their_sections() {
        let t = SectionPolar::Table(Arc::new(table()));
        let s = StripPolar::between(Some(&t), None, 0.25).unwrap();
        assert_relative_eq!(s.lift_max(1e6).unwrap(), 1.0);
        assert_relative_eq!(s.drag(0.2, 1e6).0, 0.0075, epsilon = 1e-15);
        assert!(StripPolar::between(None, Some(&t), 0.0).is_none());
        let c = Cdcl::from_points([-0.5, 0.02, 0.2, 0.01, 1.0, 0.03]).unwrap();
        let typed = StripPolar::between(Some(&SectionPolar::Typed(c)), None, 0.5).unwrap();
        assert_eq!(typed, StripPolar::Typed(Cdcl::between(Some(&c), None, 0.5).unwrap()));
        assert!(typed.lift_max(1e6).is_none());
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
