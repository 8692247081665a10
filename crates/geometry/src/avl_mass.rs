//! AVL mass files (`.mass`): the units, gravity and air density lines, the multiplier (`*`) and
//! adder (`+`) lines, and one row per mass item: mass, position of its centre, and optionally its
//! own inertias `Ixx Iyy Izz Ixy Ixz Iyz` about that centre, as AVL's documentation and its reader
//! define them. Products of inertia are given as $I_{xy} = \int x y\\,dm$ and enter the tensor with a
//! minus sign. Lengths and positions are in the file's `Lunit` (the geometry file's length unit),
//! masses in `Munit`, times in `Tunit`. As AVL's documentation says, `g` and `rho` are in the units
//! *named* on those lines (`Lunit = 0.0254 m` names metres: g in m/s², ρ in kg/m³); the names m,
//! cm, mm, in, ft, kg, g, lb, slug and s are known, and a line without one names the unit itself.
//! Comments (`!` anywhere, `#` or `!` starting a line) come off before a line is read, so a row's
//! comment may hold an `=`. An item whose own moments break the triangle inequality (a flat part
//! rounded: Izz above Ixx + Iyy) is taken with a warning, as AVL takes it; a total tensor that
//! breaks it by less than 1 % has its two smaller principal moments raised onto the bound (with a
//! warning), and one beyond is refused.

use crate::error::{GeometryError, Result};
use nalgebra::{Matrix3, Vector3};
use std::path::Path;

/// The total mass properties an AVL mass file describes, in SI units and AVL's axes (x aft, y
/// right, z up).
#[derive(Debug, Clone, PartialEq)]
pub struct AvlMass {
    /// Total mass, kg.
    pub mass: f64,
    /// Centre of gravity, m.
    pub cg: Vector3<f64>,
    /// Inertia tensor about the centre of gravity, kg·m² (off-diagonal entries $-I_{xy}$ …).
    pub inertia: Matrix3<f64>,
    /// Gravity, m/s².
    pub gravity: f64,
    /// Air density, kg/m³.
    pub density: f64,
    /// The file's length unit, m (`Lunit`): the geometry file's lengths are in it too.
    pub length_unit: f64,
    /// The lines AVL would skip as bad data (neither a comment, a setting nor a row of numbers).
    pub ignored_lines: Vec<usize>,
    /// What was taken with a correction, with its line (0 for the totals).
    pub warnings: Vec<(usize, String)>,
}

/// The SI factor of a unit name on a `Lunit`, `Munit` or `Tunit` line.
pub(crate) fn si_factor(name: &str) -> Option<f64> {
    Some(match name.trim().to_ascii_lowercase().as_str() {
        "m" | "meter" | "meters" | "metre" | "metres" => 1.0,
        "cm" => 0.01,
        "mm" => 0.001,
        "in" | "inch" | "inches" => 0.0254,
        "ft" | "foot" | "feet" => 0.3048,
        "kg" => 1.0,
        "g" | "gram" | "grams" => 0.001,
        "lb" | "lbm" => 0.453_592_37,
        "slug" | "slugs" => 14.593_902_9,
        "s" | "sec" | "second" | "seconds" => 1.0,
        _ => return None,
    })
}

/// How far the largest principal moment of `moments` exceeds the sum of the other two, as a share
/// of that sum (0 or less: the triangle inequality holds).
fn triangle_excess(moments: [f64; 3]) -> f64 {
    let sum: f64 = moments.iter().sum();
    let largest = moments.iter().fold(0.0f64, |m, v| m.max(*v));
    if sum - largest > 0.0 {
        largest / (sum - largest) - 1.0
    } else if largest > 0.0 {
        f64::INFINITY
    } else {
        0.0
    }
}

/// The share by which an inertia may break the triangle inequality and be taken (rounding).
const TRIANGLE_SLACK: f64 = 0.01;

impl AvlMass {
    /// Reads a mass file.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| GeometryError::Io { path: path.display().to_string(), message: e.to_string() })?;
        Self::parse(&text)
    }

    /// Parses the text of a mass file.
    pub fn parse(text: &str) -> Result<Self> {
        // The unit values and their SI names' factors; g and ρ as written.
        let (mut unit_l, mut unit_m, mut unit_t) = ([1.0, f64::NAN], [1.0, f64::NAN], [1.0, f64::NAN]);
        let (mut gee, mut rho) = (1.0, 1.0);
        let (mut factor, mut adder) = ([1.0; 10], [0.0; 10]);
        let mut rows: Vec<[f64; 10]> = Vec::new();
        let (mut ignored_lines, mut warnings) = (Vec::new(), Vec::new());
        for (index, raw) in text.lines().enumerate() {
            let line_no = index + 1;
            let bad = |message: String| GeometryError::AvlMass { line: line_no, message };
            if raw.starts_with(['#', '!']) {
                continue;
            }
            let line = raw[..raw.find('!').unwrap_or(raw.len())].trim();
            if line.is_empty() {
                continue;
            }
            if let Some(rest) = line.strip_prefix('*').or_else(|| line.strip_prefix('+')) {
                let values = numbers(rest);
                if values.is_empty() {
                    return Err(bad(format!("{:?} line without numbers", &line[..1])));
                }
                let target = if line.starts_with('*') { &mut factor } else { &mut adder };
                target[..values.len().min(10)].copy_from_slice(&values[..values.len().min(10)]);
                continue;
            }
            if let Some(eq) = line.find('=').filter(|&k| k > 0) {
                let key = &line[..eq];
                let mut words = line[eq + 1..].split_whitespace();
                let value = words.next().and_then(|v| v.parse::<f64>().ok());
                let name = words.next();
                let Some(v) = value.filter(|v| v.is_finite() && *v > 0.0) else {
                    return Err(bad(format!("{} needs a positive number after \"=\"", key.trim())));
                };
                // AVL looks for these names, in this order, before the "=".
                let unit = if key.contains("Lunit") {
                    Some(&mut unit_l)
                } else if key.contains("Munit") {
                    Some(&mut unit_m)
                } else if key.contains("Tunit") {
                    Some(&mut unit_t)
                } else {
                    None
                };
                match unit {
                    Some(slot) => {
                        let si = match name {
                            None => v,
                            Some(n) => si_factor(n).ok_or_else(|| bad(format!("unknown unit name {n:?}")))?,
                        };
                        *slot = [v, si];
                    }
                    None if key.contains('g') => gee = v,
                    None if key.contains("rho") => rho = v,
                    None => ignored_lines.push(line_no),
                }
                continue;
            }
            let values = numbers(line);
            if values.is_empty() {
                ignored_lines.push(line_no);
                continue;
            }
            let mut row = [0.0; 10];
            for (k, slot) in row.iter_mut().enumerate() {
                *slot = factor[k] * values.get(k).copied().unwrap_or(0.0) + adder[k];
            }
            if row.iter().any(|v| !v.is_finite()) {
                return Err(bad("a value is not finite".into()));
            }
            // An item's own moments may break the triangle inequality (AVL takes any); only the
            // total tensor must be physical.
            let excess = triangle_excess([row[4], row[5], row[6]]);
            if excess > 1e-12 {
                let share = if excess.is_finite() { format!("{:.3} %", 100.0 * excess) } else { "any share".into() };
                warnings.push((
                    line_no,
                    format!("the item's moments break the triangle inequality by {share}: taken, as AVL takes them"),
                ));
            }
            rows.push(row);
        }
        let (total, cg, inertia) = totals(&rows, &mut warnings)?;
        // `Lunit = 0.0254 m`: a file unit is 0.0254 of the named unit, and g and ρ are in the named
        // units. A unit line without a name names itself: its SI factor is its value.
        let named = |[value, name]: [f64; 2]| if name.is_nan() { value } else { name };
        let per_file_unit = |[value, name]: [f64; 2]| if name.is_nan() { value } else { value * name };
        let (l_si, m_si, t_si) = (named(unit_l), named(unit_m), named(unit_t));
        let [l, m] = [per_file_unit(unit_l), per_file_unit(unit_m)];
        Ok(Self {
            mass: total * m,
            cg: cg * l,
            inertia: inertia * m * l * l,
            gravity: gee * l_si / (t_si * t_si),
            density: rho * m_si / l_si.powi(3),
            length_unit: l,
            ignored_lines,
            warnings,
        })
    }

    /// The centre of gravity in the file's length unit (the geometry file's).
    pub fn cg_in_file_units(&self) -> Vector3<f64> {
        self.cg / self.length_unit
    }

    /// These mass properties as an AVL run case states them, AVL's `MODE` flying the case's
    /// (a run file keeps its own, which may differ from the mass file's): its `mass`, `X_cg`
    /// `Y_cg` `Z_cg` (in the geometry's lengths, whatever unit name the file prints beside them),
    /// `Ixx` … `Izx` (products positive as AVL writes them), `grav.acc.` and `density`, each in
    /// SI from its unit; what the case leaves out stays.
    pub fn as_in_run_case(&self, case: &crate::avl_run::RunCase) -> Self {
        let mut m = self.clone();
        let si = |name: &str| case.parameter_si(name);
        if let Some(v) = si("mass") {
            m.mass = v;
        }
        for (k, name) in ["X_cg", "Y_cg", "Z_cg"].iter().enumerate() {
            if let Some(v) = case.parameter(name) {
                m.cg[k] = v * self.length_unit;
            }
        }
        for (k, name) in ["Ixx", "Iyy", "Izz"].iter().enumerate() {
            if let Some(v) = si(name) {
                m.inertia[(k, k)] = v;
            }
        }
        for (i, j, name) in [(0, 1, "Ixy"), (1, 2, "Iyz"), (2, 0, "Izx")] {
            if let Some(v) = si(name) {
                (m.inertia[(i, j)], m.inertia[(j, i)]) = (-v, -v);
            }
        }
        if let Some(v) = si("grav.acc.") {
            m.gravity = v;
        }
        if let Some(v) = si("density") {
            m.density = v;
        }
        m
    }
}

/// The total mass, the centre of gravity and the inertia about it (each item's own plus its mass
/// about the total centre of gravity, raised onto the triangle bound where it is just past it),
/// in the file's units.
fn totals(rows: &[[f64; 10]], warnings: &mut Vec<(usize, String)>) -> Result<(f64, Vector3<f64>, Matrix3<f64>)> {
    let total: f64 = rows.iter().map(|r| r[0]).sum();
    if rows.is_empty() || !(total > 0.0) {
        return Err(GeometryError::AvlMass { line: 0, message: format!("the total mass is {total}, not positive") });
    }
    let moment = rows.iter().fold(Vector3::zeros(), |s, r| s + r[0] * Vector3::new(r[1], r[2], r[3]));
    let cg = moment / total;
    let mut inertia = Matrix3::zeros();
    for r in rows {
        let d = Vector3::new(r[1], r[2], r[3]) - cg;
        let own = Matrix3::new(r[4], -r[7], -r[8], -r[7], r[5], -r[9], -r[8], -r[9], r[6]);
        inertia += own + r[0] * (Matrix3::identity() * d.norm_squared() - d * d.transpose());
    }
    Ok((total, cg, onto_the_triangle(inertia, warnings)?))
}

/// The total tensor, its two smaller principal moments raised onto the triangle bound where the
/// largest exceeds their sum by less than [`TRIANGLE_SLACK`] (with a warning); an error beyond.
fn onto_the_triangle(inertia: Matrix3<f64>, warnings: &mut Vec<(usize, String)>) -> Result<Matrix3<f64>> {
    let e = inertia.symmetric_eigen();
    let moments = [e.eigenvalues[0], e.eigenvalues[1], e.eigenvalues[2]];
    let excess = triangle_excess(moments);
    if excess <= 1e-12 {
        return Ok(inertia);
    }
    if excess > TRIANGLE_SLACK {
        return Err(GeometryError::AvlMass {
            line: 0,
            message: format!("the total inertia breaks the triangle inequality by {:.2} %", 100.0 * excess),
        });
    }
    let k = (0..3).fold(0, |k, i| if moments[i] > moments[k] { i } else { k });
    let scale = 1.0 + excess;
    let raised: Vec<f64> = (0..3).map(|i| if i == k { moments[i] } else { moments[i] * scale }).collect();
    warnings.push((
        0,
        format!(
            "the total inertia breaks the triangle inequality by {:.3} %: its two smaller moments raised onto it",
            100.0 * excess
        ),
    ));
    let d = Matrix3::from_diagonal(&Vector3::new(raised[0], raised[1], raised[2]));
    Ok(e.eigenvectors * d * e.eigenvectors.transpose())
}

/// The leading numbers of a line (up to a comment or the first word that is not a number).
fn numbers(line: &str) -> Vec<f64> {
    line.split_whitespace().map_while(|w| w.parse::<f64>().ok()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const FILE: &str = "\
# a test file
Lunit = 0.0254 m
Mtunit = 1 kg
Munit = 0.4536 kg
Tunit = 1.0 s
g   = 9.81
rho = 1.225
*   1.    1.    1.    1.    1.     1.    1.    1.    1.    1.
+   0.    0.    0.    0.    0.     0.    0.    0.    0.    0.
  2.0   10.0  0.0  1.0   0.5  0.6  0.7  0.0  0.1  0.0  ! wing
  1.0  -2.0   3.0  0.0   ! nose, lumped at z = 0
* 2.0
  0.5   4.0  -3.0  0.0
bad words here
";

    #[test]
    fn totals_and_units_follow_avl() {
        let m = AvlMass::parse(FILE).unwrap();
        // Masses 2 + 1 + 0.5·2 (the last row after the `*` line) = 4 Munit.
        assert_relative_eq!(m.mass, 4.0 * 0.4536, max_relative = 1e-12);
        let cg = (Vector3::new(20.0, 0.0, 2.0) + Vector3::new(-2.0, 3.0, 0.0) + Vector3::new(4.0, -3.0, 0.0)) / 4.0;
        assert_relative_eq!(m.cg_in_file_units(), cg, epsilon = 1e-12);
        // g and ρ in the units the lines name (m, kg, s), not in Lunit and Munit.
        assert_relative_eq!(m.gravity, 9.81, max_relative = 1e-12);
        assert_relative_eq!(m.density, 1.225, max_relative = 1e-12);
        // Ixz of the first item enters with a minus sign; parallel axes add m(d·d I − d dᵀ).
        let scale = 0.4536 * 0.0254 * 0.0254;
        let mut expected = Matrix3::new(0.5, 0.0, -0.1, 0.0, 0.6, 0.0, -0.1, 0.0, 0.7);
        for (mass, p) in [
            (2.0, Vector3::new(10.0, 0.0, 1.0)),
            (1.0, Vector3::new(-2.0, 3.0, 0.0)),
            (1.0, Vector3::new(4.0, -3.0, 0.0)),
        ] {
            let d: Vector3<f64> = p - cg;
            expected += mass * (Matrix3::identity() * d.norm_squared() - d * d.transpose());
        }
        assert_relative_eq!(m.inertia, expected * scale, max_relative = 1e-12);
        assert_eq!(m.ignored_lines, vec![3, 14]);
    }

    /// Units named in inches and feet put g and ρ in them, and scale the file's masses, lengths
    /// and inertias into SI; a line without a name names itself.
    #[test]
    fn g_and_rho_are_in_the_named_units() {
        let m = AvlMass::parse("Lunit = 1 in\nMunit = 1 lb\nTunit = 1 s\ng = 386.09\nrho = 4.43e-5\n1 0 0 0").unwrap();
        assert_relative_eq!(m.gravity, 386.09 * 0.0254, max_relative = 1e-12);
        assert_relative_eq!(m.density, 4.43e-5 * 0.453_592_37 / 0.0254f64.powi(3), max_relative = 1e-12);
        // The file's own units: one pound of mass is 0.4536 kg, a length of one is an inch.
        assert_relative_eq!(m.mass, 0.453_592_37, max_relative = 1e-12);
        assert_relative_eq!(m.length_unit, 0.0254, max_relative = 1e-12);
        let feet = AvlMass::parse("Lunit = 1.0 ft\nMunit = 1.0 slug\n0.1773 1 0 0 1.35 0.75 2.1").unwrap();
        assert_relative_eq!(feet.mass, 0.1773 * 14.593_902_9, max_relative = 1e-9);
        assert_relative_eq!(feet.cg.x, 0.3048, max_relative = 1e-12);
        assert_relative_eq!(feet.inertia[(0, 0)], 1.35 * 14.593_902_9 * 0.3048 * 0.3048, max_relative = 1e-9);
        let bare = AvlMass::parse("Lunit = 0.3048\ng = 32.2\n1 0 0 0").unwrap();
        assert_relative_eq!(bare.gravity, 32.2 * 0.3048, max_relative = 1e-12);
        assert!(matches!(AvlMass::parse("Lunit = 1 furlong\n1 0 0 0"), Err(GeometryError::AvlMass { line: 1, .. })));
    }

    /// A flat part rounded past the triangle inequality (Izz 0.2 % above Ixx + Iyy) is taken with a
    /// warning, as AVL takes it, and the total raised onto the bound; a total 5 % past it is
    /// refused; an item past it beside masses that make the total physical is taken.
    #[test]
    fn a_rounded_flat_part_is_taken() {
        let m = AvlMass::parse("1 0 0 0 1.0 2.0 3.006\n").unwrap();
        assert_eq!(m.warnings.len(), 2, "{:?}", m.warnings);
        assert_eq!(m.warnings[0].0, 1);
        let e = m.inertia.symmetric_eigenvalues();
        let (sum, largest) = (e.sum(), e.max());
        assert!(largest <= (sum - largest) * (1.0 + 1e-12), "{e}");
        assert!(matches!(AvlMass::parse("1 0 0 0 1.0 2.0 3.15\n"), Err(GeometryError::AvlMass { line: 0, .. })));
        let beside = AvlMass::parse("1 0 0 0 0.0 1.0 1.05\n1 0 2 0\n1 0 -2 0\n1 0 0 2\n1 0 0 -2\n").unwrap();
        assert_eq!(beside.warnings.len(), 1, "{:?}", beside.warnings);
    }

    #[test]
    fn bad_files_are_refused_with_their_line() {
        assert!(matches!(AvlMass::parse("Lunit = -1 m\n1 0 0 0"), Err(GeometryError::AvlMass { line: 1, .. })));
        assert!(matches!(AvlMass::parse("# nothing\n"), Err(GeometryError::AvlMass { line: 0, .. })));
        assert!(AvlMass::parse("-1 0 0 0\n").is_err());
        assert!(AvlMass::parse("*\n1 0 0 0").is_err());
    }
}
