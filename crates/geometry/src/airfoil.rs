//! Section shapes: NACA 4-digit sections and arbitrary sections from coordinates, with Selig and
//! Lednicer `.dat` files.
//!
//! Every shape answers the same questions at a mean-line station `x` in `[0, 1]`: the mean-line
//! ordinate, and the upper and lower surface points that belong to that station. Wings are built
//! from those answers, so a section of either kind panels the same way.

use crate::error::{GeometryError, Result};
use crate::naca::Naca4;
use crate::spacing::Spacing;
use crate::spline::{akima, ArcSpline};
use std::fmt::Write as _;

/// The shape of a wing section, in chord-normalised coordinates (leading edge at 0, trailing edge at 1).
#[derive(Debug, Clone, PartialEq)]
pub enum Airfoil {
    /// A NACA 4-digit section from its closed form.
    Naca4(Naca4),
    /// A section given by its coordinates.
    Coordinates(CoordinateAirfoil),
}

impl Default for Airfoil {
    /// A flat plate: the NACA 0000 mean line, which is what a vortex lattice of an uncambered wing uses.
    fn default() -> Self {
        Airfoil::Naca4(Naca4::new(0.0, 0.0, 0.0).expect("flat plate is valid"))
    }
}

impl From<Naca4> for Airfoil {
    fn from(section: Naca4) -> Self {
        Airfoil::Naca4(section)
    }
}

impl Airfoil {
    /// The section's name.
    pub fn name(&self) -> String {
        match self {
            Airfoil::Naca4(s) => s.name(),
            Airfoil::Coordinates(c) => c.name.clone(),
        }
    }

    /// Mean-line ordinate at station `x`.
    pub fn mean_line(&self, x: f64) -> f64 {
        match self {
            Airfoil::Naca4(s) => s.mean_line(x),
            Airfoil::Coordinates(c) => 0.5 * (c.upper_at(x) + c.lower_at(x)),
        }
    }

    /// Mean-line slope $dy_c/dx$ at station `x`: closed form for NACA sections; for coordinates,
    /// AVL's smooth slope of the splined outline's camber line
    /// ([`CoordinateAirfoil::camber_slope`]).
    pub fn mean_line_slope(&self, x: f64) -> f64 {
        match self {
            Airfoil::Naca4(s) => s.mean_line_slope(x),
            Airfoil::Coordinates(c) => c.camber_slope(x),
        }
    }

    /// Upper-surface point belonging to station `x`.
    pub fn upper(&self, x: f64) -> [f64; 2] {
        match self {
            Airfoil::Naca4(s) => s.upper(x),
            Airfoil::Coordinates(c) => [x.clamp(0.0, 1.0), c.upper_at(x)],
        }
    }

    /// Lower-surface point belonging to station `x`.
    pub fn lower(&self, x: f64) -> [f64; 2] {
        match self {
            Airfoil::Naca4(s) => s.lower(x),
            Airfoil::Coordinates(c) => [x.clamp(0.0, 1.0), c.lower_at(x)],
        }
    }

    /// Largest distance between the surfaces, sampled at 201 stations.
    pub fn max_thickness(&self) -> f64 {
        (0..=200)
            .map(|i| {
                let x = f64::from(i) / 200.0;
                let (u, l) = (self.upper(x), self.lower(x));
                (u[0] - l[0]).hypot(u[1] - l[1])
            })
            .fold(0.0, f64::max)
    }

    /// Coordinates in Selig order (trailing edge, upper surface, leading edge, lower surface,
    /// trailing edge), `n` chordwise intervals per surface spaced by `spacing`.
    pub fn coordinates(&self, n: usize, spacing: Spacing) -> Result<Vec<[f64; 2]>> {
        let stations = spacing.points(n)?;
        let upper = stations.iter().rev().map(|&x| self.upper(x));
        let lower = stations.iter().skip(1).map(|&x| self.lower(x));
        Ok(upper.chain(lower).collect())
    }

    /// The coordinates as a Selig `.dat` text: the name on the first line, then `x y` pairs.
    pub fn to_selig(&self, n: usize, spacing: Spacing) -> Result<String> {
        let mut text = format!("{}\n", self.name());
        for [x, y] in self.coordinates(n, spacing)? {
            // Writing to a String cannot fail.
            let _ = writeln!(text, "{x:10.7} {y:10.7}");
        }
        Ok(text)
    }
}

/// A section given by coordinates, split at its leading edge into upper and lower surfaces,
/// each sorted from leading to trailing edge and scaled to unit chord along its own x axis.
#[derive(Debug, Clone, PartialEq)]
pub struct CoordinateAirfoil {
    /// The section's name (the first line of its file).
    pub name: String,
    upper: Vec<[f64; 2]>,
    lower: Vec<[f64; 2]>,
    /// The camber line's slope at 50 even stations from 0 to 1 ([`CoordinateAirfoil::camber_slope`]).
    slopes: Vec<[f64; 2]>,
}

impl CoordinateAirfoil {
    /// A section from its upper and lower surfaces, each from leading edge to trailing edge.
    /// Both are translated and scaled so that the leading edge (the surfaces' first point) is at
    /// the origin and the trailing edge's midpoint at x = 1; they are not turned, so the file's x
    /// axis stays the zero-incidence line, as AVL reads such files.
    pub fn from_surfaces(name: &str, upper: &[[f64; 2]], lower: &[[f64; 2]]) -> Result<Self> {
        for (surface, points) in [("upper", upper), ("lower", lower)] {
            if points.len() < 2 {
                return Err(GeometryError::Coordinates {
                    line: 0,
                    message: format!("{surface} surface needs at least 2 points"),
                });
            }
            if points.iter().flatten().any(|v| !v.is_finite()) {
                return Err(GeometryError::Coordinates {
                    line: 0,
                    message: format!("{surface} surface has a non-finite coordinate"),
                });
            }
        }
        let (ue, le) = (upper[upper.len() - 1], lower[lower.len() - 1]);
        let lead = upper[0];
        // The file's own x axis is the section's zero-incidence line, as AVL and XFoil take it:
        // the coordinates are scaled to unit chord along x and moved so that the leading edge is
        // at the origin, not turned onto the line from the leading to the trailing edge (a file
        // whose nose sits above its tail keeps that incidence).
        let chord = 0.5 * (ue[0] + le[0]) - lead[0];
        if !(chord > 1e-12) {
            return Err(GeometryError::Coordinates {
                line: 0,
                message: "the trailing edge does not lie aft of the leading edge".into(),
            });
        }
        let map = |p: &[f64; 2]| [(p[0] - lead[0]) / chord, (p[1] - lead[1]) / chord];
        let normalise = |points: &[[f64; 2]]| -> Result<Vec<[f64; 2]>> {
            let mapped: Vec<[f64; 2]> = points.iter().map(map).collect();
            if mapped.windows(2).any(|w| w[1][0] < w[0][0] - 1e-9) {
                return Err(GeometryError::Coordinates {
                    line: 0,
                    message: "a surface doubles back in x; only single-valued surfaces are supported".into(),
                });
            }
            Ok(mapped)
        };
        let (upper, lower) = (normalise(upper)?, normalise(lower)?);
        let slopes = camber_slopes(&upper, &lower, [0.0, 1.0]).ok_or_else(|| GeometryError::Coordinates {
            line: 0,
            message: "the outline cannot be splined (repeated or non-finite points)".into(),
        })?;
        let airfoil = Self { name: name.trim().to_string(), upper, lower, slopes };
        if airfoil.upper_at(0.5) < airfoil.lower_at(0.5) {
            return Err(GeometryError::Coordinates {
                line: 0,
                message: "upper surface lies below the lower surface".into(),
            });
        }
        Ok(airfoil)
    }

    /// Reads a Selig (trailing edge → upper → leading edge → lower → trailing edge) or Lednicer
    /// (counts line, then upper and lower surfaces from the leading edge) `.dat` text.
    pub fn parse_dat(text: &str) -> Result<Self> {
        let mut lines = text.lines().enumerate();
        let name = lines
            .by_ref()
            .find(|(_, l)| !l.trim().is_empty())
            .map(|(_, l)| l.trim().to_string())
            .ok_or_else(|| GeometryError::Coordinates { line: 1, message: "empty file".into() })?;
        let mut rows: Vec<(usize, [f64; 2])> = Vec::new();
        for (index, line) in lines {
            let line = line.trim();
            if line.is_empty() {
                continue;
            }
            let values: Vec<f64> =
                line.split_whitespace().map(str::parse).collect::<std::result::Result<_, _>>().map_err(|_| {
                    GeometryError::Coordinates {
                        line: index + 1,
                        message: format!("expected two numbers, found {line:?}"),
                    }
                })?;
            if values.len() != 2 {
                return Err(GeometryError::Coordinates {
                    line: index + 1,
                    message: format!("expected two numbers, found {}", values.len()),
                });
            }
            rows.push((index + 1, [values[0], values[1]]));
        }
        let first =
            rows.first().ok_or_else(|| GeometryError::Coordinates { line: 2, message: "no coordinates".into() })?;
        if first.1[0] > 1.5 && first.1[1] > 1.5 {
            Self::lednicer(&name, first.0, first.1, &rows[1..])
        } else {
            Self::selig(&name, &rows)
        }
    }

    fn selig(name: &str, rows: &[(usize, [f64; 2])]) -> Result<Self> {
        let points: Vec<[f64; 2]> = rows.iter().map(|r| r.1).collect();
        let nose = points.iter().enumerate().min_by(|a, b| a.1[0].total_cmp(&b.1[0])).map(|(i, _)| i).unwrap_or(0);
        if nose == 0 || nose + 1 >= points.len() {
            return Err(GeometryError::Coordinates {
                line: rows[0].0,
                message: "Selig coordinates must run trailing edge → leading edge → trailing edge".into(),
            });
        }
        let upper: Vec<[f64; 2]> = points[..=nose].iter().rev().copied().collect();
        Self::from_surfaces(name, &upper, &points[nose..])
    }

    fn lednicer(name: &str, line: usize, counts: [f64; 2], rows: &[(usize, [f64; 2])]) -> Result<Self> {
        let (nu, nl) = (counts[0] as usize, counts[1] as usize);
        if counts[0].fract() != 0.0 || counts[1].fract() != 0.0 || nu + nl != rows.len() {
            return Err(GeometryError::Coordinates {
                line,
                message: format!("Lednicer counts {nu} + {nl} do not match the {} points that follow", rows.len()),
            });
        }
        let points: Vec<[f64; 2]> = rows.iter().map(|r| r.1).collect();
        Self::from_surfaces(name, &points[..nu], &points[nu..])
    }

    /// The camber line's slope at station `x`, as AVL takes a coordinate file's (its `GETCAM`
    /// and `AKIMA`): the outline splined in its arc length from trailing edge round the leading
    /// edge (the spline's leftmost point) and back, the camber line the mean of its two sides at
    /// 50 cosine-spaced stations, its slope from Akima's interpolation at 50 even stations, and
    /// that slope interpolated by Akima's at `x`.
    pub fn camber_slope(&self, x: f64) -> f64 {
        let (xs, ys): (Vec<f64>, Vec<f64>) = self.slopes.iter().map(|p| (p[0], p[1])).unzip();
        akima(&xs, &ys, x).0
    }

    /// The section as AVL reads `AFILE … X1 X2`: the camber slopes of the chord range from `x1` to
    /// `x2` (fractions of the chord) taken as the whole section's.
    pub fn with_chord_range(mut self, x1: f64, x2: f64) -> Result<Self> {
        if !(x1.is_finite() && x2.is_finite() && x2 > x1) {
            return Err(GeometryError::Coordinates { line: 0, message: format!("chord range {x1} … {x2} is empty") });
        }
        self.slopes = camber_slopes(&self.upper, &self.lower, [x1, x2])
            .ok_or_else(|| GeometryError::Coordinates { line: 0, message: "the outline cannot be splined".into() })?;
        Ok(self)
    }

    /// Upper-surface ordinate at `x`, linear between the given points.
    pub fn upper_at(&self, x: f64) -> f64 {
        interpolate(&self.upper, x)
    }

    /// Lower-surface ordinate at `x`, linear between the given points.
    pub fn lower_at(&self, x: f64) -> f64 {
        interpolate(&self.lower, x)
    }
}

/// The camber line's slopes of AVL's reading of a coordinate section ([`CoordinateAirfoil::camber_slope`])
/// at 50 even stations of the chord range `[x1, x2]`, mapped onto 0 … 1. `None` if the outline
/// cannot be splined.
fn camber_slopes(upper: &[[f64; 2]], lower: &[[f64; 2]], [x1, x2]: [f64; 2]) -> Option<Vec<[f64; 2]>> {
    const STATIONS: usize = 50;
    // Trailing edge over the upper side to the leading edge, and back along the lower side.
    let mut outline: Vec<[f64; 2]> = upper.iter().rev().copied().collect();
    let same = |a: &[f64; 2], b: &[f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]) == 0.0;
    let skip = usize::from(same(&lower[0], &upper[0]));
    outline.extend(&lower[skip..]);
    let curve = ArcSpline::new(&outline)?;
    let nose = curve.leftmost();
    let (x_le, y_le) = (curve.x(nose)[0], curve.y(nose)[0]);
    let x_te = 0.5 * (outline[0][0] + outline[outline.len() - 1][0]);
    let chord = x_te - x_le;
    if !(chord > 0.0) {
        return None;
    }
    // The camber line at cosine-spaced stations, normalised to unit chord from the leading edge.
    let last = (STATIONS - 1) as f64;
    let (mut xc, mut yc) = (vec![0.0], vec![y_le / chord]);
    for i in 1..STATIONS {
        let x = x_le + chord * 0.5 * (1.0 - (std::f64::consts::PI * i as f64 / last).cos());
        let [upper, lower] = curve.sides_at(x, nose);
        xc.push((x - x_le) / chord);
        yc.push(0.5 * (upper + lower) / chord);
    }
    let points: Vec<[f64; 2]> = (0..STATIONS)
        .map(|i| {
            let f = x1 + (x2 - x1) * i as f64 / last;
            let x = xc[0] + f * (xc[STATIONS - 1] - xc[0]);
            [i as f64 / last, akima(&xc, &yc, x).1]
        })
        .collect();
    points.iter().flatten().all(|v| v.is_finite()).then_some(points)
}

/// Piecewise-linear interpolation in points sorted by x, held constant beyond the ends.
fn interpolate(points: &[[f64; 2]], x: f64) -> f64 {
    let k = points.partition_point(|p| p[0] < x);
    if k == 0 {
        return points[0][1];
    }
    if k == points.len() {
        return points[k - 1][1];
    }
    let (a, b) = (points[k - 1], points[k]);
    if b[0] - a[0] <= f64::EPSILON {
        return b[1];
    }
    a[1] + (b[1] - a[1]) * (x - a[0]) / (b[0] - a[0])
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn selig_round_trip_reproduces_naca() {
        let naca = Airfoil::Naca4(Naca4::parse("2412").unwrap());
        let text = naca.to_selig(80, Spacing::Cosine).unwrap();
        let read = Airfoil::Coordinates(CoordinateAirfoil::parse_dat(&text).unwrap());
        assert_eq!(read.name(), "NACA 2412");
        let Airfoil::Coordinates(c) = &read else { unreachable!() };
        for x in [0.05, 0.1, 0.3, 0.5, 0.8] {
            // The file's surface points lie on the closed-form surfaces, to linear interpolation.
            let (u, l) = (naca.upper(x), naca.lower(x));
            assert_relative_eq!(c.upper_at(u[0]), u[1], epsilon = 1e-4);
            assert_relative_eq!(c.lower_at(l[0]), l[1], epsilon = 1e-4);
        }
        assert_relative_eq!(read.max_thickness(), 0.12, epsilon = 2e-3);
    }

    #[test]
    fn lednicer_reads() {
        let text = "FLAT\n3. 3.\n\n0 0\n0.5 0.05\n1 0\n\n0 0\n0.5 -0.05\n1 0\n";
        let a = CoordinateAirfoil::parse_dat(text).unwrap();
        assert_relative_eq!(a.upper_at(0.25), 0.025);
        assert_relative_eq!(a.lower_at(0.75), -0.025);
        let bad = "FLAT\n3. 4.\n0 0\n0.5 0.05\n1 0\n0 0\n0.5 -0.05\n1 0\n";
        assert!(CoordinateAirfoil::parse_dat(bad).is_err());
    }

    #[test]
    fn bad_coordinates_name_the_line() {
        let err = CoordinateAirfoil::parse_dat("X\n1 0\n0 oops\n1 0\n").unwrap_err();
        assert_eq!(
            err,
            GeometryError::Coordinates { line: 3, message: "expected two numbers, found \"0 oops\"".into() }
        );
        assert!(CoordinateAirfoil::parse_dat("").is_err());
        assert!(CoordinateAirfoil::parse_dat("name only\n").is_err());
    }
}
