//! Point distributions along a chord or a span.

use crate::error::{GeometryError, Result};
use std::f64::consts::PI;

/// How `n` intervals are distributed over the unit interval.
///
/// Cosine spacing clusters points at both ends (leading and trailing edge, or root and tip), where
/// the loading changes fastest; half-cosine clusters at the start only, half-sine at the end only.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Spacing {
    /// Equal intervals.
    Uniform,
    /// $x_i = \tfrac12\\,(1 - \cos(\pi i / n))$: fine at both ends.
    #[default]
    Cosine,
    /// $x_i = 1 - \cos(\tfrac{\pi}{2} i / n)$: fine at the start (AVL's "sine", +2).
    HalfCosine,
    /// $x_i = \sin(\tfrac{\pi}{2} i / n)$: fine at the end (AVL's "−sine", −2).
    HalfSine,
    /// AVL's spacing parameter, from −3 to 3, as given, blending its neighbours linearly when it is
    /// not a whole number (see [`avl_weights`]).
    Blended(f64),
}

impl Spacing {
    /// The spacing that AVL's parameter selects: its named values (±3 or 0 equal, ±1 cosine,
    /// +2 sine, −2 −sine) by name, any other value from −3 to 3 as [`Spacing::Blended`].
    pub fn from_avl(parameter: f64) -> Result<Self> {
        if !(parameter.is_finite() && parameter.abs() <= 3.0) {
            return Err(GeometryError::OutOfRange { name: "spacing parameter", value: parameter, valid: "in [-3, 3]" });
        }
        if parameter.fract() != 0.0 {
            return Ok(Spacing::Blended(parameter));
        }
        Ok(match parameter as i64 {
            1 | -1 => Spacing::Cosine,
            2 => Spacing::HalfCosine,
            -2 => Spacing::HalfSine,
            _ => Spacing::Uniform,
        })
    }

    /// AVL's spacing parameter of this spacing.
    pub fn avl_parameter(self) -> f64 {
        match self {
            Spacing::Uniform => 0.0,
            Spacing::Cosine => 1.0,
            Spacing::HalfCosine => 2.0,
            Spacing::HalfSine => -2.0,
            Spacing::Blended(p) => p,
        }
    }

    /// The position in `[0, 1]` of point `i` of `n` intervals.
    pub fn at(self, i: usize, n: usize) -> f64 {
        let s = i as f64 / n as f64;
        match self {
            Spacing::Uniform => s,
            Spacing::Cosine => 0.5 * (1.0 - (PI * s).cos()),
            Spacing::HalfCosine => 1.0 - (0.5 * PI * s).cos(),
            Spacing::HalfSine => (0.5 * PI * s).sin(),
            Spacing::Blended(p) => {
                let [u, c, h] = avl_weights(p);
                let half = if p >= 0.0 { Spacing::HalfCosine } else { Spacing::HalfSine };
                u * s + c * Spacing::Cosine.at(i, n) + h * half.at(i, n)
            }
        }
    }

    /// The `n + 1` points that bound `n` intervals, from exactly 0 to exactly 1.
    pub fn points(self, n: usize) -> Result<Vec<f64>> {
        if n == 0 {
            return Err(GeometryError::TooFew { name: "intervals", min: 1, found: 0 });
        }
        let mut points: Vec<f64> = (0..=n).map(|i| self.at(i, n)).collect();
        points[0] = 0.0;
        points[n] = 1.0;
        Ok(points)
    }
}

/// AVL's blending weights of equal, cosine and sine spacing for a parameter `p`:
/// $(1-|p|,\\,|p|,\\,0)$ for $0 \le |p| < 1$, $(0,\\,2-|p|,\\,|p|-1)$ for $1 \le |p| < 2$ and
/// $(|p|-2,\\,0,\\,3-|p|)$ for $2 \le |p| \le 3$.
pub fn avl_weights(p: f64) -> [f64; 3] {
    let a = p.abs().min(3.0);
    if a < 1.0 {
        [1.0 - a, a, 0.0]
    } else if a < 2.0 {
        [0.0, 2.0 - a, a - 1.0]
    } else {
        [a - 2.0, 0.0, 3.0 - a]
    }
}

/// Chordwise fractions of AVL's lattice for `n` panels: each panel's leading edge (`n + 1`
/// edges, from exactly 0 to exactly 1), bound vortex and control point.
#[derive(Debug, Clone, PartialEq)]
pub struct ChordwisePoints {
    /// Panel edges, `n + 1` of them.
    pub edges: Vec<f64>,
    /// Bound-vortex fractions, one a panel.
    pub vortices: Vec<f64>,
    /// Control-point fractions, one a panel.
    pub controls: Vec<f64>,
}

/// AVL's chordwise placement for `n` panels and spacing parameter `p`. With
/// $\Delta\theta = \pi/(4n+2)$ and $x = \frac12(1-\cos\theta)$ (cosine), panel $i = 1..n$ has its edge,
/// vortex and control point at $(4i-3,\\,4i-2,\\,4i)\\,\Delta\theta$; equal spacing puts them at
/// $(i-1,\\,i-\frac34,\\,i-\frac14)/n$; sine ($p > 0$) uses $\Delta\theta = \frac{\pi}{2}/(4n+1)$,
/// $x = 1-\cos\theta$ with the cosine pattern, −sine ($p < 0$) $x = \sin\theta$ at
/// $(4i-4,\\,4i-3,\\,4i-1)\\,\Delta\theta$. Drela & Youngren, *AVL 3.3 User Primer*, and AVL's `CSPACER`.
pub fn avl_chordwise(n: usize, p: f64) -> Result<ChordwisePoints> {
    if n == 0 {
        return Err(GeometryError::TooFew { name: "chordwise panels", min: 1, found: 0 });
    }
    let blend = |i: usize, step: f64| quarter_step(n, p, i, step);
    let mut edges: Vec<f64> = (1..=n).map(|i| blend(i, 0.0)).collect();
    edges[0] = 0.0;
    edges.push(1.0);
    Ok(ChordwisePoints {
        edges,
        vortices: (1..=n).map(|i| blend(i, 1.0)).collect(),
        controls: avl_control_points(n, p, 1.0),
    })
}

/// The control points of [`avl_chordwise`] for a lift-slope factor `claf` (AVL's `CLAF`): each
/// panel's control point at quarter step $1 + 2\,\mathrm{CLAF}$ of the spacing's four, so 1 gives the
/// usual three-quarter point (AVL's `CSPACER`).
pub fn avl_control_points(n: usize, p: f64, claf: f64) -> Vec<f64> {
    (1..=n).map(|i| quarter_step(n, p, i, 1.0 + 2.0 * claf)).collect()
}

/// The chordwise fraction `step` quarter steps into panel `i` (1-based) of `n` with AVL's spacing
/// parameter `p`: the blend of uniform, cosine and sine spacings (AVL's `CSPACER`).
fn quarter_step(n: usize, p: f64, i: usize, step: f64) -> f64 {
    let [w0, w1, w2] = avl_weights(p);
    let (nf, i) = (n as f64, i as f64);
    let (d1, d2, d0) = (PI / (4.0 * nf + 2.0), 0.5 * PI / (4.0 * nf + 1.0), 1.0 / (4.0 * nf));
    let uniform = (4.0 * i - 4.0 + step) * d0;
    let cosine = 0.5 * (1.0 - ((4.0 * i - 3.0 + step) * d1).cos());
    let sine = if p >= 0.0 { 1.0 - ((4.0 * i - 3.0 + step) * d2).cos() } else { ((4.0 * i - 4.0 + step) * d2).sin() };
    w0 * uniform + w1 * cosine + w2 * sine
}

/// AVL's spanwise points for `n` strips and spacing parameter `p`: the `2n + 1` points of
/// [`avl_spacer`]. The even points bound the strips; each odd point is its strip's control
/// station.
pub fn avl_spanwise(n: usize, p: f64) -> Result<Vec<f64>> {
    if n == 0 {
        return Err(GeometryError::TooFew { name: "spanwise strips", min: 1, found: 0 });
    }
    Ok(avl_spacer(2 * n + 1, p))
}

/// AVL's `SPACER`: `points` fractions from 0 to 1,
/// $f_k = w_u s + w_c \frac12(1-\cos\pi s) + w_s (1-\cos\frac{\pi s}{2})$ ($p \ge 0$; $\sin\frac{\pi s}{2}$ for
/// $p < 0$) with $s = k/(\text{points}-1)$ and the weights of [`avl_weights`] (a body's nodes, a
/// surface's strip edges). At least two points.
pub fn avl_spacer(points: usize, p: f64) -> Vec<f64> {
    let [w0, w1, w2] = avl_weights(p);
    let m = points.max(2) - 1;
    (0..=m)
        .map(|k| {
            let s = k as f64 / m as f64;
            let sine = if p >= 0.0 { 1.0 - (0.5 * PI * s).cos() } else { (0.5 * PI * s).sin() };
            w0 * s + w1 * 0.5 * (1.0 - (PI * s).cos()) + w2 * sine
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn endpoints_and_monotonic() {
        for spacing in
            [Spacing::Uniform, Spacing::Cosine, Spacing::HalfCosine, Spacing::HalfSine, Spacing::Blended(-2.5)]
        {
            let p = spacing.points(7).unwrap();
            assert_eq!(p.len(), 8);
            assert_relative_eq!(p[0], 0.0);
            assert_relative_eq!(p[7], 1.0);
            assert!(p.windows(2).all(|w| w[1] > w[0]), "{spacing:?}");
        }
    }

    #[test]
    fn clustering() {
        let n = 10;
        let first = |s: Spacing| s.at(1, n);
        let last = |s: Spacing| 1.0 - s.at(n - 1, n);
        assert!(first(Spacing::Cosine) < first(Spacing::Uniform));
        assert!(last(Spacing::Cosine) < last(Spacing::Uniform));
        assert!(first(Spacing::HalfCosine) < first(Spacing::Uniform));
        assert!(last(Spacing::HalfCosine) > last(Spacing::Uniform));
        assert!(last(Spacing::HalfSine) < last(Spacing::Uniform));
        assert_relative_eq!(Spacing::Cosine.at(5, 10), 0.5, epsilon = 1e-15);
    }

    #[test]
    fn avl_chordwise_cosine_and_uniform() {
        let n = 4;
        let c = avl_chordwise(n, 1.0).unwrap();
        let d = PI / (4.0 * n as f64 + 2.0);
        let x = |k: f64| 0.5 * (1.0 - (k * d).cos());
        assert_eq!(c.edges.len(), n + 1);
        assert_relative_eq!(c.edges[0], 0.0);
        assert_relative_eq!(c.edges[n], 1.0);
        for i in 1..=n {
            let k = i as f64;
            if i > 1 {
                assert_relative_eq!(c.edges[i - 1], x(4.0 * k - 3.0), epsilon = 1e-15);
            }
            assert_relative_eq!(c.vortices[i - 1], x(4.0 * k - 2.0), epsilon = 1e-15);
            assert_relative_eq!(c.controls[i - 1], x(4.0 * k), epsilon = 1e-15);
        }
        let u = avl_chordwise(n, 0.0).unwrap();
        for i in 0..n {
            assert_relative_eq!(u.edges[i], i as f64 / 4.0, epsilon = 1e-15);
            assert_relative_eq!(u.vortices[i], (i as f64 + 0.25) / 4.0, epsilon = 1e-15);
            assert_relative_eq!(u.controls[i], (i as f64 + 0.75) / 4.0, epsilon = 1e-15);
        }
        // A blended parameter is the weighted mean of its neighbours.
        let (b, s) = (avl_chordwise(n, 1.25).unwrap(), avl_chordwise(n, 2.0).unwrap());
        for i in 0..n {
            assert_relative_eq!(b.controls[i], 0.75 * c.controls[i] + 0.25 * s.controls[i], epsilon = 1e-15);
        }
        assert!(avl_chordwise(0, 1.0).is_err());
    }

    #[test]
    fn avl_spanwise_points() {
        let f = avl_spanwise(3, 1.0).unwrap();
        assert_eq!(f.len(), 7);
        assert_relative_eq!(f[0], 0.0);
        assert_relative_eq!(f[6], 1.0, epsilon = 1e-15);
        // Even points are the regular cosine strip edges.
        for k in 0..=3 {
            assert_relative_eq!(f[2 * k], Spacing::Cosine.at(k, 3), epsilon = 1e-15);
        }
        let neg = avl_spanwise(3, -2.0).unwrap();
        assert_relative_eq!(neg[1], (PI / 12.0).sin(), epsilon = 1e-15);
        assert!(f.windows(2).all(|w| w[1] > w[0]) && neg.windows(2).all(|w| w[1] > w[0]));
    }

    #[test]
    fn avl_codes() {
        assert_eq!(Spacing::from_avl(1.0).unwrap(), Spacing::Cosine);
        assert_eq!(Spacing::from_avl(2.0).unwrap(), Spacing::HalfCosine);
        assert_eq!(Spacing::from_avl(-2.0).unwrap(), Spacing::HalfSine);
        assert_eq!(Spacing::from_avl(3.0).unwrap(), Spacing::Uniform);
        assert_eq!(Spacing::from_avl(1.5).unwrap(), Spacing::Blended(1.5));
        assert_relative_eq!(Spacing::Blended(0.5).at(1, 4), 0.5 * 0.25 + 0.5 * Spacing::Cosine.at(1, 4));
        assert!(Spacing::from_avl(f64::NAN).is_err());
        assert!(Spacing::from_avl(3.5).is_err());
        assert!(Spacing::Cosine.points(0).is_err());
    }
}
