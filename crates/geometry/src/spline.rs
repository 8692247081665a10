//! Cubic splines of a curve's coordinates in its arc length, as a coordinate file's shape is
//! interpolated (AVL and XFoil spline airfoil and body files so).

/// A cubic spline $y(s)$ through knots $(s_i, y_i)$ with $C^2$ continuity and a zero third derivative
/// on the first and last intervals (each end interval a parabola, the end condition AVL and XFoil
/// use for coordinate files).
#[derive(Debug, Clone, PartialEq)]
pub struct Spline {
    s: Vec<f64>,
    y: Vec<f64>,
    slope: Vec<f64>,
}

impl Spline {
    /// The spline through the knots; `s` strictly increasing, at least two knots.
    pub fn new(s: &[f64], y: &[f64]) -> Option<Self> {
        let n = s.len();
        if n < 2 || y.len() != n || s.windows(2).any(|w| !(w[1] > w[0])) || y.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let h: Vec<f64> = s.windows(2).map(|w| w[1] - w[0]).collect();
        let m: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
        if n == 2 {
            return Some(Self { s: s.to_vec(), y: y.to_vec(), slope: vec![m[0]; 2] });
        }
        // Tridiagonal system for the knot slopes: rows (lower, diagonal, upper, right-hand side).
        let mut rows = Vec::with_capacity(n);
        rows.push((0.0, 1.0, 1.0, 2.0 * m[0]));
        for i in 1..n - 1 {
            rows.push((h[i], 2.0 * (h[i - 1] + h[i]), h[i - 1], 3.0 * (h[i] * m[i - 1] + h[i - 1] * m[i])));
        }
        rows.push((1.0, 1.0, 0.0, 2.0 * m[n - 2]));
        // Thomas algorithm.
        let (mut c, mut d) = (vec![0.0; n], vec![0.0; n]);
        for i in 0..n {
            let (a, b, u, r) = rows[i];
            let (cp, dp) = if i == 0 { (0.0, 0.0) } else { (c[i - 1], d[i - 1]) };
            let pivot = b - a * cp;
            if pivot.abs() < 1e-300 {
                return None;
            }
            c[i] = u / pivot;
            d[i] = (r - a * dp) / pivot;
        }
        let mut slope = vec![0.0; n];
        slope[n - 1] = d[n - 1];
        for i in (0..n - 1).rev() {
            slope[i] = d[i] - c[i] * slope[i + 1];
        }
        Some(Self { s: s.to_vec(), y: y.to_vec(), slope })
    }

    /// The value and the first and second derivatives at `s` (extrapolated beyond the ends by the
    /// end intervals' cubics).
    pub fn eval(&self, s: f64) -> [f64; 3] {
        let k = self.s.partition_point(|&x| x <= s).clamp(1, self.s.len() - 1) - 1;
        let h = self.s[k + 1] - self.s[k];
        let t = (s - self.s[k]) / h;
        let (y0, y1, d0, d1) = (self.y[k], self.y[k + 1], self.slope[k] * h, self.slope[k + 1] * h);
        // Hermite basis and its derivatives in t.
        let (t2, t3) = (t * t, t * t * t);
        let value =
            (2.0 * t3 - 3.0 * t2 + 1.0) * y0 + (t3 - 2.0 * t2 + t) * d0 + (-2.0 * t3 + 3.0 * t2) * y1 + (t3 - t2) * d1;
        let first = (6.0 * t2 - 6.0 * t) * y0
            + (3.0 * t2 - 4.0 * t + 1.0) * d0
            + (-6.0 * t2 + 6.0 * t) * y1
            + (3.0 * t2 - 2.0 * t) * d1;
        let second = (12.0 * t - 6.0) * y0 + (6.0 * t - 4.0) * d0 + (-12.0 * t + 6.0) * y1 + (6.0 * t - 2.0) * d1;
        [value, first / h, second / (h * h)]
    }
}

/// A plane curve splined in its arc length (the chord-line polygon's length, as AVL's `SCALC`):
/// $x(s)$ and $y(s)$. A point given twice in a row is a corner: the curve is splined separately
/// on each side of it (AVL's and XFoil's `SEGSPL`), so a straight stretch between corners stays
/// straight.
#[derive(Debug, Clone, PartialEq)]
pub struct ArcSpline {
    /// The knots' arc lengths (a corner's twice).
    pub s: Vec<f64>,
    /// The pieces between corners: their first arc length, $x(s)$ and $y(s)$.
    pieces: Vec<(f64, Spline, Spline)>,
}

impl ArcSpline {
    /// The curve through `points` in order, a repeated point a corner. `None` for fewer than two
    /// distinct points or a non-finite coordinate.
    pub fn new(points: &[[f64; 2]]) -> Option<Self> {
        if points.iter().flatten().any(|v| !v.is_finite()) {
            return None;
        }
        let mut s = vec![0.0];
        for w in points.windows(2) {
            s.push(s[s.len() - 1] + (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]));
        }
        let mut pieces = Vec::new();
        let mut start = 0;
        for end in 1..=points.len() {
            if end == points.len() || s[end] <= s[end - 1] {
                // Knots start..end form one piece (a repeated knot starts the next).
                let (knots, xs, ys): (Vec<f64>, Vec<f64>, Vec<f64>) = (
                    s[start..end].to_vec(),
                    points[start..end].iter().map(|p| p[0]).collect(),
                    points[start..end].iter().map(|p| p[1]).collect(),
                );
                if knots.len() >= 2 {
                    pieces.push((knots[0], Spline::new(&knots, &xs)?, Spline::new(&knots, &ys)?));
                }
                start = end;
            }
        }
        if pieces.is_empty() {
            return None;
        }
        Some(Self { s, pieces })
    }

    /// The piece that holds arc length `s` (the first or last beyond the ends).
    fn piece(&self, s: f64) -> &(f64, Spline, Spline) {
        let k = self.pieces.partition_point(|p| p.0 <= s).max(1) - 1;
        &self.pieces[k]
    }

    /// $x$ and its first and second derivatives at arc length `s`.
    pub fn x(&self, s: f64) -> [f64; 3] {
        self.piece(s).1.eval(s)
    }

    /// $y$ and its first and second derivatives at arc length `s`.
    pub fn y(&self, s: f64) -> [f64; 3] {
        self.piece(s).2.eval(s)
    }

    /// The arc length where x is least (the leading edge or the nose): the zero of $x'(s)$ by
    /// bisection in the intervals beside the leftmost knot.
    pub fn leftmost(&self) -> f64 {
        let k = (0..self.s.len()).min_by(|&a, &b| self.x(self.s[a])[0].total_cmp(&self.x(self.s[b])[0]));
        let k = k.unwrap_or(0);
        let (mut a, mut b) = (self.s[k.saturating_sub(1)], self.s[(k + 1).min(self.s.len() - 1)]);
        let slope = |s: f64| self.x(s)[1];
        if slope(a) > 0.0 || slope(b) < 0.0 {
            return self.s[k];
        }
        for _ in 0..64 {
            let m = 0.5 * (a + b);
            if slope(m) < 0.0 {
                a = m;
            } else {
                b = m;
            }
        }
        0.5 * (a + b)
    }

    /// The ordinates at station `x` of the curve's two sides about its leftmost point `nose`
    /// (the first side from the start to the nose, the second from the nose to the end): an
    /// outline's upper and lower surfaces.
    pub fn sides_at(&self, x: f64, nose: f64) -> [f64; 2] {
        let end = *self.s.last().expect("two knots at least");
        [self.y(self.at_x(x, 0.0, nose))[0], self.y(self.at_x(x, nose, end))[0]]
    }

    /// The arc length in `[from, to]` where $x(s) = x$, by bisection (the branch taken as monotone
    /// in x); the nearer end where x lies beyond the branch.
    pub fn at_x(&self, x: f64, from: f64, to: f64) -> f64 {
        let f = |s: f64| self.x(s)[0] - x;
        let (fa, fb) = (f(from), f(to));
        if fa * fb > 0.0 {
            return if fa.abs() < fb.abs() { from } else { to };
        }
        let (mut a, mut b, mut fa) = (from, to, fa);
        // 64 halvings take the interval below a double's resolution.
        for _ in 0..64 {
            let m = 0.5 * (a + b);
            let fm = f(m);
            if fa * fm <= 0.0 {
                b = m;
            } else {
                (a, fa) = (m, fm);
            }
        }
        0.5 * (a + b)
    }
}

/// Akima's interpolation (Akima 1970, *J. ACM* 17(4)) of the points `(xs, ys)`, `xs` increasing,
/// at `x`: the value and the slope. Each point's slope is the secants' weighted mean
/// $t = (|d_4 - d_3| d_2 + |d_2 - d_1| d_3)/(|d_4 - d_3| + |d_2 - d_1|)$ (the plain mean where both
/// weights vanish), each interval a cubic in Hermite form; beyond the ends the secants continue
/// linearly ($d_{n+1} = 2d_n - d_{n-1}$), the quadratic extrapolation AVL's `AKIMA` uses too. One
/// point gives its value; two a line.
pub fn akima(xs: &[f64], ys: &[f64], x: f64) -> (f64, f64) {
    let n = xs.len().min(ys.len());
    if n == 0 {
        return (0.0, 0.0);
    }
    if n == 1 || xs[n - 1] <= xs[0] {
        return (ys[0], 0.0);
    }
    // The interval [i, i+1] holding x (the first or last beyond the ends).
    let i = xs[..n].partition_point(|&v| v <= x).clamp(1, n - 1) - 1;
    // Secant k is of interval [k, k+1], for k = i−2 … i+2, continued linearly past the data.
    let secant = |k: isize| -> Option<f64> {
        (k >= 0 && (k as usize) + 1 < n).then(|| {
            let k = k as usize;
            (ys[k + 1] - ys[k]) / (xs[k + 1] - xs[k])
        })
    };
    let mut d = [0.0; 5];
    let i = i as isize;
    d[2] = secant(i).expect("the interval of x");
    d[3] = secant(i + 1).unwrap_or(if n == 2 { d[2] } else { f64::NAN });
    d[1] = secant(i - 1).unwrap_or(if n == 2 { d[2] } else { f64::NAN });
    if d[3].is_nan() {
        d[3] = 2.0 * d[2] - d[1];
    }
    if d[1].is_nan() {
        d[1] = 2.0 * d[2] - d[3];
    }
    d[4] = secant(i + 2).unwrap_or(2.0 * d[3] - d[2]);
    d[0] = secant(i - 2).unwrap_or(2.0 * d[1] - d[2]);
    let slope_at = |d1: f64, d2: f64, d3: f64, d4: f64| {
        let (a, b) = ((d4 - d3).abs(), (d2 - d1).abs());
        if a + b > 0.0 {
            (a * d2 + b * d3) / (a + b)
        } else {
            0.5 * (d2 + d3)
        }
    };
    let (t0, t1) = (slope_at(d[0], d[1], d[2], d[3]), slope_at(d[1], d[2], d[3], d[4]));
    let k = i as usize;
    let h = xs[k + 1] - xs[k];
    let u = (x - xs[k]) / h;
    let (y0, y1) = (ys[k], ys[k + 1]);
    let (u2, u3) = (u * u, u * u * u);
    let value = (2.0 * u3 - 3.0 * u2 + 1.0) * y0
        + (u3 - 2.0 * u2 + u) * h * t0
        + (-2.0 * u3 + 3.0 * u2) * y1
        + (u3 - u2) * h * t1;
    let slope = ((6.0 * u2 - 6.0 * u) * y0
        + (3.0 * u2 - 4.0 * u + 1.0) * h * t0
        + (-6.0 * u2 + 6.0 * u) * y1
        + (3.0 * u2 - 2.0 * u) * h * t1)
        / h;
    (value, slope)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// A cubic whose third derivative vanishes near the ends is not reproduced, but a parabola
    /// (zero third derivative everywhere) is, exactly.
    #[test]
    fn reproduces_a_parabola() {
        let s: Vec<f64> = (0..7).map(|i| f64::from(i).powf(1.3)).collect();
        let y: Vec<f64> = s.iter().map(|s| 1.0 - 2.0 * s + 0.5 * s * s).collect();
        let spline = Spline::new(&s, &y).unwrap();
        for t in [0.0, 0.3, 1.7, 4.2, 6.0] {
            let [v, d, dd] = spline.eval(t);
            assert_relative_eq!(v, 1.0 - 2.0 * t + 0.5 * t * t, epsilon = 1e-12);
            assert_relative_eq!(d, -2.0 + t, epsilon = 1e-11);
            assert_relative_eq!(dd, 1.0, epsilon = 1e-10);
        }
    }

    /// Akima's interpolation reproduces a line and a parabola's interior, passes through its
    /// points, and continues a parabola beyond the data (its secants extended linearly).
    #[test]
    fn akima_through_its_points() {
        let xs: Vec<f64> = (0..8).map(|i| f64::from(i) * 0.5).collect();
        let line: Vec<f64> = xs.iter().map(|x| 2.0 * x - 1.0).collect();
        let (v, d) = akima(&xs, &line, 1.3);
        assert_relative_eq!(v, 1.6, epsilon = 1e-12);
        assert_relative_eq!(d, 2.0, epsilon = 1e-12);
        let parabola: Vec<f64> = xs.iter().map(|x| x * x).collect();
        for (x, y) in xs.iter().zip(&parabola) {
            assert_relative_eq!(akima(&xs, &parabola, *x).0, *y, epsilon = 1e-12);
        }
        assert_relative_eq!(akima(&xs, &parabola, 1.75).0, 1.75 * 1.75, epsilon = 1e-2);
        assert_relative_eq!(akima(&xs, &parabola, 3.5).1, 7.0, epsilon = 1e-9);
    }

    /// A repeated point is a corner: the straight side beyond it stays straight.
    #[test]
    fn a_repeated_point_is_a_corner() {
        let points = [[0.0, 0.0], [1.0, 1.0], [2.0, 1.5], [2.0, 1.5], [6.0, 0.5]];
        let c = ArcSpline::new(&points).unwrap();
        let (s0, s1) = (c.s[3], c.s[4]);
        for t in [0.25, 0.5, 0.75] {
            let s = s0 + t * (s1 - s0);
            assert_relative_eq!(c.x(s)[0], 2.0 + 4.0 * t, epsilon = 1e-12);
            assert_relative_eq!(c.y(s)[0], 1.5 - t, epsilon = 1e-12);
        }
    }

    /// A circle's leftmost point and the arc lengths of its x stations.
    #[test]
    fn finds_a_circles_nose() {
        let points: Vec<[f64; 2]> = (0..=40)
            .map(|i| {
                // From the tail (2, 0) over the top to the nose (0, 0) and back below.
                let t = 2.0 * std::f64::consts::PI * f64::from(i) / 40.0;
                [1.0 + t.cos(), t.sin()]
            })
            .collect();
        let c = ArcSpline::new(&points).unwrap();
        let nose = c.leftmost();
        assert_relative_eq!(c.x(nose)[0], 0.0, epsilon = 1e-5);
        let s = c.at_x(1.0, 0.0, nose);
        assert_relative_eq!(c.y(s)[0].abs(), 1.0, epsilon = 1e-4);
    }
}
