//! An aircraft definition: lifting surfaces, controls, mass layout and propulsion as functions of
//! N named morph parameters, the one description the aerodynamic and the flight-dynamic sides
//! both read; it loads from and saves to JSON files with the `serde` feature (the schema is in
//! `docs/aircraft-file.md`).
//!
//! Every shape freedom of a surface (the slides' eight — thickness, camber, camber position,
//! span, root chord, tip chord, sweep, dihedral — and twist) and every moving mass's travel is a
//! [`Value`]: a constant, or a base plus a slope per morph parameter. Positions are in the
//! geometry's axes (x aft, y right, z up, metres), angles in radians.
//!
//! ```
//! use morph_geometry::definition::{AircraftDefinition, MorphParameter, SurfaceDefinition, Value};
//! use morph_geometry::MorphParameters;
//!
//! let mut wing = SurfaceDefinition::wing("wing", MorphParameters::rectangular(1.2, 0.2, 0.12));
//! wing.shape.sweep = Value::linear(0.0, &[("sweep", 1.0)]);
//! let aircraft = AircraftDefinition {
//!     parameters: vec![MorphParameter::new("sweep", 0.0, 0.5, 0.0)],
//!     surfaces: vec![wing],
//!     ..AircraftDefinition::default()
//! };
//! let swept = aircraft.geometry(&[0.5], nalgebra::Vector3::zeros())?;
//! assert!(swept.surfaces[0].wing.sweep(0, 0.25).unwrap() > 0.4);
//! # Ok::<(), morph_geometry::GeometryError>(())
//! ```

use crate::airfoil::Airfoil;
use crate::error::{GeometryError, Result};
use crate::morph::MorphParameters;
use crate::polar::{Cdcl, SectionPolar};
use crate::spacing::Spacing;
use crate::surface::{Aircraft, LiftingSurface, Reference};
use crate::wing::{Layout, Section, SectionControl, Wing};
use nalgebra::Vector3;
use std::collections::BTreeMap;

/// How many times off the reference dimensions a length may be before
/// [`AircraftDefinition::warnings`] names it.
pub const SUSPICIOUS_RATIO: f64 = 1e3;

/// A quantity of the morph parameters: a constant, or a base plus a slope per parameter plus a
/// piecewise-linear table per parameter,
/// $v = v_0 + \sum_k s_k p_k + \sum_j T_j(p_j)$. In a file, a number or
/// `{"base": v0, "per": {"name": s}, "tables": {"name": [[p, t], ...]}}` (`per` and `tables`
/// optional). A table interpolates linearly between its points (at least two, increasing in the
/// parameter) and holds its end values beyond them: enough for a cosine, a telescoping stop, a
/// camber that follows a flap schedule.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(untagged))]
pub enum Value {
    /// A constant.
    Fixed(f64),
    /// A base value, a slope per named parameter and a table per named parameter.
    Linear {
        /// The value with every parameter zero (the tables' values added).
        base: f64,
        /// The change per unit of each named parameter.
        #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "BTreeMap::is_empty"))]
        per: BTreeMap<String, f64>,
        /// A piecewise-linear term per named parameter: `(parameter value, term)` points.
        #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "BTreeMap::is_empty"))]
        tables: BTreeMap<String, Vec<[f64; 2]>>,
    },
}

impl Default for Value {
    fn default() -> Self {
        Value::Fixed(0.0)
    }
}

impl From<f64> for Value {
    fn from(v: f64) -> Self {
        Value::Fixed(v)
    }
}

/// A piecewise-linear table's value at `x`, its end values held beyond its ends.
fn interpolate(points: &[[f64; 2]], x: f64) -> f64 {
    let (Some(first), Some(last)) = (points.first(), points.last()) else { return 0.0 };
    if x <= first[0] {
        return first[1];
    }
    if x >= last[0] {
        return last[1];
    }
    let k = points.partition_point(|p| p[0] <= x).clamp(1, points.len() - 1);
    let ([x0, y0], [x1, y1]) = (points[k - 1], points[k]);
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

impl Value {
    /// `base` plus the slopes `per` (parameter name, change per unit).
    pub fn linear(base: f64, per: &[(&str, f64)]) -> Self {
        Value::Linear { base, per: per.iter().map(|(n, s)| (n.to_string(), *s)).collect(), tables: BTreeMap::new() }
    }

    /// `base` plus a piecewise-linear table of one parameter (`(parameter value, term)` points).
    pub fn table(base: f64, parameter: &str, points: &[[f64; 2]]) -> Self {
        Value::Linear {
            base,
            per: BTreeMap::new(),
            tables: std::iter::once((parameter.to_string(), points.to_vec())).collect(),
        }
    }

    /// The value at the parameter values `p` (in the order of `names`); unknown names are the
    /// validation's business ([`AircraftDefinition::validate`]) and count as zero here.
    pub fn at(&self, names: &[String], p: &[f64]) -> f64 {
        match self {
            Value::Fixed(v) => *v,
            Value::Linear { base, per, tables } => {
                let of = |n: &String| names.iter().position(|m| m == n).and_then(|k| p.get(k)).copied();
                base + per.iter().filter_map(|(n, s)| of(n).map(|v| s * v)).sum::<f64>()
                    + tables.iter().filter_map(|(n, t)| of(n).map(|v| interpolate(t, v))).sum::<f64>()
            }
        }
    }

    /// The parameters it depends on linearly, with their slopes.
    pub fn slopes(&self) -> impl Iterator<Item = (&str, f64)> {
        let per = match self {
            Value::Fixed(_) => None,
            Value::Linear { per, .. } => Some(per),
        };
        per.into_iter().flatten().map(|(n, s)| (n.as_str(), *s))
    }

    /// Whether it has a table (is not linear in the parameters).
    pub fn has_tables(&self) -> bool {
        matches!(self, Value::Linear { tables, .. } if !tables.is_empty())
    }

    /// The same value with its slope and table on parameter `from` (if any) on parameter `to`
    /// instead.
    pub fn moved_to(&self, from: &str, to: &str) -> Self {
        let mut v = self.clone();
        if let Value::Linear { per, tables, .. } = &mut v {
            if let Some(slope) = per.remove(from) {
                *per.entry(to.to_string()).or_insert(0.0) += slope;
            }
            if let Some(table) = tables.remove(from) {
                tables.insert(to.to_string(), table);
            }
        }
        v
    }

    fn check(&self, field: &str, names: &[String]) -> Result<()> {
        let (base, per, tables) = match self {
            Value::Fixed(v) => (*v, None, None),
            Value::Linear { base, per, tables } => (*base, Some(per), Some(tables)),
        };
        if !base.is_finite() {
            return Err(invalid(field, "is not a finite number"));
        }
        let known = |name: &String, what: &str| {
            if names.contains(name) {
                Ok(())
            } else {
                Err(invalid(&format!("{field}.{what}.{name}"), "names no morph parameter"))
            }
        };
        for (name, slope) in per.into_iter().flatten() {
            known(name, "per")?;
            if !slope.is_finite() {
                return Err(invalid(&format!("{field}.per.{name}"), "is not a finite number"));
            }
        }
        for (name, points) in tables.into_iter().flatten() {
            known(name, "tables")?;
            let increasing = points.windows(2).all(|w| w[1][0] > w[0][0]);
            if points.len() < 2 || !increasing || points.iter().flatten().any(|v| !v.is_finite()) {
                return Err(invalid(
                    &format!("{field}.tables.{name}"),
                    "needs two or more finite [parameter, value] points in increasing parameter",
                ));
            }
        }
        Ok(())
    }
}

/// A named morph parameter: its range and its value when nothing moves it.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct MorphParameter {
    /// Its name, by which values and schedules refer to it.
    pub name: String,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// The value of the unmorphed aircraft.
    pub default: f64,
    /// Grid points from `min` to `max` for databases (at least 2).
    #[cfg_attr(feature = "serde", serde(default = "default_grid"))]
    pub grid: usize,
}

fn default_grid() -> usize {
    3
}

impl MorphParameter {
    /// A parameter over `[min, max]` with its default, on a three-point grid.
    pub fn new(name: &str, min: f64, max: f64, default: f64) -> Self {
        Self { name: name.to_string(), min, max, default, grid: default_grid() }
    }

    /// The grid's values, evenly spaced from `min` to `max`.
    pub fn grid_values(&self) -> Vec<f64> {
        let n = self.grid.max(2);
        (0..n).map(|i| self.min + (self.max - self.min) * i as f64 / (n - 1) as f64).collect()
    }
}

/// A control surface on a lifting surface: the strips between two fractions of the semispan,
/// aft of a hinge line.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ControlDefinition {
    /// The control's name (its channel: `elevator`, `aileron`, `rudder` fly today).
    pub name: String,
    /// Inboard end, fraction of the semispan from the root.
    pub from: f64,
    /// Outboard end, fraction of the semispan.
    pub to: f64,
    /// Hinge line, fraction of the chord.
    pub hinge: f64,
    /// Deflection per unit of the control (1 unless the surface is geared).
    #[cfg_attr(feature = "serde", serde(default = "one"))]
    pub gain: f64,
    /// Sign on the mirrored half: +1 moves both halves alike (elevator), −1 oppositely (aileron).
    #[cfg_attr(feature = "serde", serde(default = "one"))]
    pub duplicate_sign: f64,
}

#[cfg(feature = "serde")]
fn one() -> f64 {
    1.0
}

/// Lattice density of a surface.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct LatticeDensity {
    /// Chordwise panels (cosine spaced).
    pub chordwise: usize,
    /// Spanwise strips per half (cosine spaced).
    pub spanwise: usize,
}

impl Default for LatticeDensity {
    fn default() -> Self {
        Self { chordwise: 6, spanwise: 12 }
    }
}

/// One lifting surface: a straight-tapered panel whose every shape freedom is a [`Value`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct SurfaceDefinition {
    /// Its name.
    pub name: String,
    /// Leading edge of the root section, geometry axes, m (each coordinate a value).
    pub origin: [Value; 3],
    /// The shape: `span` tip to tip for a mirrored surface, root to tip for a fin.
    pub shape: ShapeDefinition,
    /// A fin: one half standing up from the root (span along +z), not mirrored.
    #[cfg_attr(feature = "serde", serde(default))]
    pub vertical: bool,
    /// Halves that pivot about their root quarter-chord point with their sections kept
    /// streamwise: `span` is then measured along the quarter-chord line, so that sweeping shortens
    /// the projected span by $\cos\Lambda$ (the thesis MAV's mechanism).
    #[cfg_attr(feature = "serde", serde(default))]
    pub pivoting: bool,
    /// Its control surfaces.
    #[cfg_attr(feature = "serde", serde(default))]
    pub controls: Vec<ControlDefinition>,
    /// Its lattice.
    #[cfg_attr(feature = "serde", serde(default))]
    pub lattice: LatticeDensity,
    /// The left half's shape, where it morphs apart from the right (asymmetric morphing as a
    /// control: one tip extended, one half swept or raised); `shape` is then the right half's and
    /// each `span` is twice its half's. The halves must share their root section (root chord and
    /// section), and the lattice, database and panel method see the asymmetric shape whole.
    #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "Option::is_none"))]
    pub left: Option<ShapeDefinition>,
    /// The sections' drag polar ([`PolarModel`]): typed as AVL's `CDCL`, or computed by the
    /// section solver. The lattice then gives each strip its viscous drag at its own lift
    /// coefficient (and Reynolds number), in the loads and the database; the flight model's `cd0`
    /// is added on top of it, so let `cd0` hold only what no surface's polar does (a fuselage).
    #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "Option::is_none"))]
    pub polar: Option<PolarModel>,
    /// A fold: the part of each half outboard of a span station turned rigidly about a hinge line
    /// (a folding tip, a gull wing), so that the folded panel keeps its length. `shape.dihedral`
    /// is the projected-span dihedral of the whole half and stays as it is.
    #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "Option::is_none"))]
    pub fold: Option<FoldDefinition>,
    /// Cranks: span stations where the planform breaks, each with its chord and the sweep and
    /// dihedral of the panel outboard of it, so that one surface is several straight-tapered
    /// panels (a cranked or gull wing, a planform with a chord break). `shape`'s sweep and
    /// dihedral are then the inboard panel's, its root and tip chords the ends'.
    #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "Vec::is_empty"))]
    pub cranks: Vec<CrankDefinition>,
}

/// A surface's section polar model. In a file, six numbers for a typed polar, or
/// `{"computed": {"ncrit": 9, "reynolds": [1e5, 3e5, 1e6]}}` (both fields optional).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(untagged))]
pub enum PolarModel {
    /// AVL's `CDCL`: $c_l$ and $c_d$ at the point before negative stall, at minimum drag and before
    /// positive stall ([`Cdcl`]), the same at every Reynolds number.
    Typed([f64; 6]),
    /// Computed from the surface's section at each shape by a 2-D viscous section solver (the
    /// panel crate's `section` module), tabulated over Reynolds number ([`crate::PolarTable`]).
    /// The geometry leaves these sections without a polar; the solver's side attaches the table.
    Computed {
        /// The solver's settings.
        computed: ComputedPolar,
    },
}

/// The settings of a computed section polar ([`PolarModel::Computed`]).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ComputedPolar {
    /// The e^N transition criterion's critical amplification.
    #[cfg_attr(feature = "serde", serde(default = "ComputedPolar::default_ncrit"))]
    pub ncrit: f64,
    /// The chord Reynolds numbers to tabulate at, increasing; empty for the default set
    /// ([`ComputedPolar::reynolds_at`]).
    #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "Vec::is_empty"))]
    pub reynolds: Vec<f64>,
}

impl Default for ComputedPolar {
    fn default() -> Self {
        Self { ncrit: Self::default_ncrit(), reynolds: Vec::new() }
    }
}

impl ComputedPolar {
    /// Free-flight turbulence, XFoil's default.
    fn default_ncrit() -> f64 {
        9.0
    }

    /// The Reynolds numbers to tabulate at for a surface whose chords reach `reynolds` at the
    /// cruise speed: the file's, or by default ×¼, ×½, ×1, ×2 and ×4 of it (a speed range
    /// from a quarter to four times cruise, or the span's chord variation), none below 3×10⁴,
    /// where a laminar section's boundary layer separates before it transitions.
    pub fn reynolds_at(&self, reynolds: f64) -> Vec<f64> {
        if !self.reynolds.is_empty() {
            return self.reynolds.clone();
        }
        let mut out: Vec<f64> = [0.25, 0.5, 1.0, 2.0, 4.0].iter().map(|k| (k * reynolds).max(3e4)).collect();
        out.dedup();
        out
    }
}

/// A break in a surface's planform ([`SurfaceDefinition::cranks`]).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct CrankDefinition {
    /// The station, a fraction of the half's projected span (`0 < at < 1`, increasing along the
    /// list).
    pub at: f64,
    /// The chord there, m.
    pub chord: Value,
    /// Quarter-chord sweep of the panel outboard, rad (default: the panel inboard's).
    #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "Option::is_none"))]
    pub sweep: Option<Value>,
    /// Projected-span dihedral of the panel outboard, rad (default: the panel inboard's; ignored
    /// for a fin).
    #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "Option::is_none"))]
    pub dihedral: Option<Value>,
}

/// A hinge that turns the outer part of a surface's half ([`SurfaceDefinition::fold`]).
///
/// The sections outboard of the station turn about the hinge line with the panel; their chords
/// stay streamwise (along x), which is the rigid turn for a hinge along x (a streamwise fold
/// line, the usual one) and keeps the sections' incidence for any other. The left half folds
/// as the mirror image of the right. Masses on the folding part turn with it through their own
/// `pivot` (the same point, axis and angle).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct FoldDefinition {
    /// The hinge's span station, a fraction of the half (`0 <= at < 1`): sections outboard of it
    /// turn, and a section is put there.
    pub at: f64,
    /// Two points of the hinge line, geometry axes, m, right half (default: the line along x
    /// through the leading edge at the station); the turn is right-handed about the first to
    /// the second.
    #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "Option::is_none"))]
    pub hinge: Option<[[f64; 3]; 2]>,
    /// The fold angle, rad: positive raises the tip of the right half about a hinge along +x.
    pub angle: Value,
}

/// The shape freedoms of a surface, each a [`Value`] (the fields of [`MorphParameters`]).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ShapeDefinition {
    /// Maximum thickness, fraction of the chord.
    pub thickness: Value,
    /// Maximum camber, fraction of the chord.
    #[cfg_attr(feature = "serde", serde(default))]
    pub camber: Value,
    /// Location of maximum camber, fraction of the chord.
    #[cfg_attr(feature = "serde", serde(default = "camber_position"))]
    pub camber_position: Value,
    /// Span, m.
    pub span: Value,
    /// Root chord, m.
    pub root_chord: Value,
    /// Tip chord, m.
    pub tip_chord: Value,
    /// Quarter-chord sweep, rad.
    #[cfg_attr(feature = "serde", serde(default))]
    pub sweep: Value,
    /// Dihedral, rad (ignored for a fin).
    #[cfg_attr(feature = "serde", serde(default))]
    pub dihedral: Value,
    /// Tip twist relative to the root, rad.
    #[cfg_attr(feature = "serde", serde(default))]
    pub twist: Value,
}

#[cfg(feature = "serde")]
fn camber_position() -> Value {
    Value::Fixed(0.4)
}

impl ShapeDefinition {
    /// The fixed shape of `p`.
    pub fn fixed(p: MorphParameters) -> Self {
        Self {
            thickness: p.thickness.into(),
            camber: p.camber.into(),
            camber_position: p.camber_position.into(),
            span: p.span.into(),
            root_chord: p.root_chord.into(),
            tip_chord: p.tip_chord.into(),
            sweep: p.sweep.into(),
            dihedral: p.dihedral.into(),
            twist: p.twist.into(),
        }
    }

    /// The shape at the parameter values `p`.
    pub fn at(&self, names: &[String], p: &[f64]) -> MorphParameters {
        let v = |x: &Value| x.at(names, p);
        MorphParameters {
            thickness: v(&self.thickness),
            camber: v(&self.camber),
            camber_position: v(&self.camber_position),
            span: v(&self.span),
            root_chord: v(&self.root_chord),
            tip_chord: v(&self.tip_chord),
            sweep: v(&self.sweep),
            dihedral: v(&self.dihedral),
            twist: v(&self.twist),
        }
    }

    fn values_mut(&mut self) -> [&mut Value; 9] {
        [
            &mut self.thickness,
            &mut self.camber,
            &mut self.camber_position,
            &mut self.span,
            &mut self.root_chord,
            &mut self.tip_chord,
            &mut self.sweep,
            &mut self.dihedral,
            &mut self.twist,
        ]
    }

    fn values(&self) -> [(&'static str, &Value); 9] {
        [
            ("thickness", &self.thickness),
            ("camber", &self.camber),
            ("camber_position", &self.camber_position),
            ("span", &self.span),
            ("root_chord", &self.root_chord),
            ("tip_chord", &self.tip_chord),
            ("sweep", &self.sweep),
            ("dihedral", &self.dihedral),
            ("twist", &self.twist),
        ]
    }
}

impl SurfaceDefinition {
    /// A mirrored wing of fixed shape `p` with its root leading edge at the origin.
    pub fn wing(name: &str, p: MorphParameters) -> Self {
        Self {
            name: name.to_string(),
            origin: Default::default(),
            shape: ShapeDefinition::fixed(p),
            vertical: false,
            pivoting: false,
            controls: Vec::new(),
            lattice: LatticeDensity::default(),
            left: None,
            polar: None,
            fold: None,
            cranks: Vec::new(),
        }
    }

    /// `wing` with `chordwise` cosine-spaced panels and `spanwise` strips per half: cosine spaced
    /// over the half for a plain panel; for one cut at control ends, shared among its segments in
    /// proportion to their spans (at least one each), cosine spaced within each.
    pub fn panelled(wing: Wing, chordwise: usize, spanwise: usize) -> LiftingSurface {
        let sections = wing.sections();
        if sections.len() <= 2 {
            return LiftingSurface::new(wing, chordwise, spanwise, Spacing::Cosine);
        }
        let lengths: Vec<f64> = sections.windows(2).map(|w| crate::wing::spanwise_distance(&w[0], &w[1])).collect();
        let total: f64 = lengths.iter().sum();
        let strips = spanwise.max(lengths.len());
        // Largest remainders, after one strip for every segment.
        let spare = (strips - lengths.len()) as f64;
        let shares: Vec<f64> = lengths.iter().map(|l| spare * l / total).collect();
        let mut counts: Vec<usize> = shares.iter().map(|s| 1 + s.floor() as usize).collect();
        let mut order: Vec<usize> = (0..counts.len()).collect();
        order.sort_by(|&a, &b| (shares[b] - shares[b].floor()).total_cmp(&(shares[a] - shares[a].floor())));
        let mut left = strips - counts.iter().sum::<usize>();
        for k in order {
            if left == 0 {
                break;
            }
            counts[k] += 1;
            left -= 1;
        }
        let mut surface = LiftingSurface::new(wing, chordwise, spanwise, Spacing::Cosine);
        surface.spanwise =
            crate::surface::Spanwise::PerSegment(counts.into_iter().map(|n| (n, Spacing::Cosine)).collect());
        surface
    }

    /// The wing at the parameter values `p`, sections at the control surfaces' ends.
    pub fn build(&self, names: &[String], p: &[f64]) -> Result<Wing> {
        let right = self.half(self.shape.at(names, p), names, p)?;
        let layout = match &self.left {
            _ if self.vertical => Layout::Single,
            None => Layout::Mirrored,
            Some(left) => {
                // The left half: the right half's construction of its own shape, mirrored (which
                // turns its controls by their duplicate sign).
                let left: Vec<Section> =
                    self.half(left.at(names, p), names, p)?.iter().map(Section::mirrored).collect();
                let (r, l) = (&right[0], &left[0]);
                let shared = (r.leading_edge - l.leading_edge).norm() <= 1e-12
                    && (r.chord - l.chord).abs() <= 1e-12
                    && r.airfoil == l.airfoil;
                if !shared {
                    return Err(invalid(
                        &format!("{}.left", self.name),
                        "the halves must share their root section (root_chord, thickness, camber, camber_position)",
                    ));
                }
                Layout::Independent(left)
            }
        };
        Wing::new(&self.name, right, layout)
    }

    /// The right half (or the fin) of `shape`, root to tip, sections at the control surfaces' ends.
    fn half(&self, mut shape: MorphParameters, names: &[String], p: &[f64]) -> Result<Vec<Section>> {
        if self.pivoting {
            shape.span *= shape.sweep.cos();
        }
        let origin = Vector3::from_iterator(self.origin.iter().map(|v| v.at(names, p)));
        // A fin is one half: build the mirrored planform of twice its span and keep the right half.
        let planform =
            if self.vertical { MorphParameters { dihedral: 0.0, span: 2.0 * shape.span, ..shape } } else { shape };
        let two = planform.wing(&self.name)?;
        let [root, tip] = two.sections() else {
            return Err(invalid(&self.name, "a straight-tapered surface has two sections"));
        };
        // The fin stands up: its spanwise axis turns from +y to +z.
        let place = |le: Vector3<f64>| {
            let le = if self.vertical { Vector3::new(le.x, 0.0, le.y) } else { le };
            le + origin
        };
        let stations = self.planform(&planform, [root, tip], names, p)?;
        let mut cuts: Vec<f64> = stations.iter().map(|s| s.0).collect();
        for c in &self.controls {
            cuts.extend([c.from, c.to]);
        }
        cuts.extend(self.fold.as_ref().map(|f| f.at));
        cuts.sort_by(f64::total_cmp);
        cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        let airfoil = Airfoil::Naca4(planform.section()?);
        let polar = match &self.polar {
            None | Some(PolarModel::Computed { .. }) => None,
            Some(PolarModel::Typed(points)) => {
                Some(SectionPolar::Typed(Cdcl::from_points(*points).ok_or_else(|| {
                    invalid(&format!("{}.polar", self.name), "three finite (cl, cd) points with distinct cl are needed")
                })?))
            }
        };
        let mut sections = Vec::with_capacity(cuts.len());
        // Leading edge and chord along the panel holding a station; twist linear over the half.
        let along = |eta: f64| {
            let k = stations.partition_point(|s| s.0 <= eta).clamp(1, stations.len() - 1);
            let ((e0, le0, c0), (e1, le1, c1)) = (stations[k - 1], stations[k]);
            let f = (eta - e0) / (e1 - e0);
            (le0 + (le1 - le0) * f, c0 + (c1 - c0) * f)
        };
        for &eta in &cuts {
            let (le, chord) = along(eta);
            let twist = root.twist + (tip.twist - root.twist) * eta;
            let mut section =
                Section { polar: polar.clone(), ..Section::new(place(le), chord, twist, airfoil.clone())? };
            for c in self.controls.iter().filter(|c| c.from - 1e-12 <= eta && eta <= c.to + 1e-12) {
                section = section.with_control(SectionControl {
                    name: c.name.clone(),
                    gain: c.gain,
                    hinge: c.hinge,
                    axis: None,
                    duplicate_sign: c.duplicate_sign,
                });
            }
            sections.push(section);
        }
        if let Some(fold) = &self.fold {
            let (point, axis) = match fold.hinge {
                Some([a, b]) => (Vector3::from(a), Vector3::from(b) - Vector3::from(a)),
                None => (place(along(fold.at).0), Vector3::x()),
            };
            let turn =
                nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), fold.angle.at(names, p));
            for (section, &eta) in sections.iter_mut().zip(&cuts) {
                if eta > fold.at + 1e-12 {
                    section.leading_edge = point + turn * (section.leading_edge - point);
                }
            }
        }
        Ok(sections)
    }
}

impl SurfaceDefinition {
    /// The right half's planform stations `(span fraction, leading edge, chord)` before it is
    /// placed: the root and tip of the straight-tapered `planform`, with the cranks between. Each
    /// panel's quarter-chord line runs at its sweep and dihedral over its share of the projected
    /// span.
    fn planform(
        &self,
        planform: &MorphParameters,
        [root, tip]: [&Section; 2],
        names: &[String],
        p: &[f64],
    ) -> Result<Vec<(f64, Vector3<f64>, f64)>> {
        let ends = |s: &Section, eta: f64| (eta, s.leading_edge, s.chord);
        if self.cranks.is_empty() {
            return Ok(vec![ends(root, 0.0), ends(tip, 1.0)]);
        }
        let semispan = 0.5 * planform.span;
        let (mut sweep, mut dihedral) = (planform.sweep, planform.dihedral);
        let mut quarter = root.leading_edge + Vector3::x() * (0.25 * root.chord);
        let mut stations = vec![ends(root, 0.0)];
        let breaks = self.cranks.iter().map(|c| (c.at, c.chord.at(names, p))).chain([(1.0, tip.chord)]);
        for (k, (eta, chord)) in breaks.enumerate() {
            let dy = (eta - stations[k].0) * semispan;
            quarter += Vector3::new(dy * sweep.tan(), dy, dy * dihedral.tan());
            let chord = crate::error::positive("crank chord", chord)?;
            stations.push((eta, quarter - Vector3::x() * (0.25 * chord), chord));
            if let Some(crank) = self.cranks.get(k) {
                let value = |v: &Option<Value>, current: f64, name| {
                    v.as_ref().map_or(Ok(current), |v| crate::error::angle_below_right(name, v.at(names, p)))
                };
                sweep = value(&crank.sweep, sweep, "crank sweep")?;
                dihedral = if self.vertical { 0.0 } else { value(&crank.dihedral, dihedral, "crank dihedral")? };
            }
        }
        Ok(stations)
    }
}

/// A mass of the layout: a point or a body with its own inertia, fixed or sliding with a morph
/// parameter.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct MassDefinition {
    /// Its name.
    pub name: String,
    /// Mass, kg.
    pub mass: f64,
    /// Centre, geometry axes, m, each coordinate a [`Value`] (a part that slides with a parameter
    /// has slopes; one parameter per part).
    pub position: [Value; 3],
    /// Own principal moments about its centre, geometry axes (Ixx, Iyy, Izz), kg·m².
    #[cfg_attr(feature = "serde", serde(default))]
    pub inertia: [f64; 3],
    /// A part that turns: its centre (and its own axes) turned about this pivot by an angle that
    /// is a value of one parameter (a wing half that sweeps). `position` is then where it is at
    /// zero angle, and may still slide with another parameter along the turning arm.
    #[cfg_attr(feature = "serde", serde(default))]
    pub pivot: Option<PivotDefinition>,
}

/// A pivot a mass turns about.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct PivotDefinition {
    /// The pivot point, geometry axes, m.
    pub point: [f64; 3],
    /// The rotation axis (normalised on use), geometry axes.
    pub axis: [f64; 3],
    /// The angle, rad: a value of at most one parameter.
    pub angle: Value,
}

impl PivotDefinition {
    /// The rotation at the parameter values `p`.
    pub fn rotation(&self, names: &[String], p: &[f64]) -> nalgebra::Rotation3<f64> {
        let axis = nalgebra::Unit::new_normalize(Vector3::from(self.axis));
        nalgebra::Rotation3::from_axis_angle(&axis, self.angle.at(names, p))
    }
}

impl MassDefinition {
    /// Its centre at the parameter values `p`.
    pub fn position_at(&self, names: &[String], p: &[f64]) -> Vector3<f64> {
        let unturned = Vector3::from_iterator(self.position.iter().map(|v| v.at(names, p)));
        match &self.pivot {
            None => unturned,
            Some(pivot) => {
                let point = Vector3::from(pivot.point);
                point + pivot.rotation(names, p) * (unturned - point)
            }
        }
    }

    /// The parameter its (unturned) centre slides with and the travel per unit of it, if it slides.
    pub fn travel(&self, names: &[String]) -> Option<(usize, Vector3<f64>)> {
        let mut moving = None;
        for (axis, v) in self.position.iter().enumerate() {
            for (name, slope) in v.slopes() {
                let k = names.iter().position(|n| n == name)?;
                let (_, d) = moving.get_or_insert((k, Vector3::zeros()));
                d[axis] += slope;
            }
        }
        moving
    }
}

/// Thrust along the body x axis through the centre of gravity, $T = \delta_T\max(T_0 + T_V V, 0)$.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct PropulsionDefinition {
    /// Full-throttle static thrust, N.
    pub static_thrust: f64,
    /// Change of full-throttle thrust with airspeed, N/(m/s).
    #[cfg_attr(feature = "serde", serde(default))]
    pub thrust_per_speed: f64,
}

/// The energy an aircraft carries, for its range and endurance. In a file,
/// `{"battery": {"energy": 1.8e5, "efficiency": 0.6}}` or `{"fuel": {"mass": 0.3, "tsfc": 3e-5}}`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case", deny_unknown_fields))]
pub enum EnergyDefinition {
    /// A battery: the power it delivers times the efficiency chain (motor, controller,
    /// propeller) is the flight's power $DV$.
    Battery {
        /// Usable energy, J (3600 J per W·h).
        energy: f64,
        /// Battery-to-thrust-power efficiency, from 0 to 1.
        efficiency: f64,
    },
    /// Fuel burnt at a thrust-specific rate (Breguet's model).
    Fuel {
        /// Usable fuel mass, kg, included in the mass layout.
        mass: f64,
        /// Thrust-specific fuel consumption, kg/(N·s).
        tsfc: f64,
    },
}

/// Where the reference area, chord and span come from.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(untagged))]
pub enum ReferenceDefinition {
    /// A surface's own area, mean aerodynamic chord and span at each shape.
    Surface {
        /// The surface's name.
        surface: String,
    },
    /// Fixed values.
    Fixed {
        /// Area, m².
        area: f64,
        /// Chord, m.
        chord: f64,
        /// Span, m.
        span: f64,
    },
}

impl Default for ReferenceDefinition {
    fn default() -> Self {
        ReferenceDefinition::Surface { surface: "wing".into() }
    }
}

/// The flight condition a study trims at.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct CruiseDefinition {
    /// True airspeed, m/s.
    pub speed: f64,
    /// Altitude, m.
    pub altitude: f64,
}

impl Default for CruiseDefinition {
    fn default() -> Self {
        Self { speed: 15.0, altitude: 100.0 }
    }
}

/// An aircraft: its morph parameters and everything that depends on them.
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct AircraftDefinition {
    /// A name for reports.
    pub name: String,
    /// The morph parameters, in the order of morph states and table axes.
    #[cfg_attr(feature = "serde", serde(default))]
    pub parameters: Vec<MorphParameter>,
    /// Lifting surfaces.
    pub surfaces: Vec<SurfaceDefinition>,
    /// Reference quantities.
    #[cfg_attr(feature = "serde", serde(default))]
    pub reference: ReferenceDefinition,
    /// The mass layout.
    #[cfg_attr(feature = "serde", serde(default))]
    pub mass: Vec<MassDefinition>,
    /// Propulsion.
    #[cfg_attr(feature = "serde", serde(default))]
    pub propulsion: PropulsionDefinition,
    /// The energy on board, for range and endurance.
    #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "Option::is_none"))]
    pub energy: Option<EnergyDefinition>,
    /// Profile (zero-lift) drag coefficient added to the solver's induced drag.
    #[cfg_attr(feature = "serde", serde(default))]
    pub cd0: f64,
    /// The cruise condition.
    #[cfg_attr(feature = "serde", serde(default))]
    pub cruise: CruiseDefinition,
    /// Coefficients by name (`Cm0`, `Cl_beta`, `Cn_delta_rudder`) that a table model takes where
    /// its tables give none: measured values, or another tool's, beside tables that lack them (the
    /// thesis's SURFACES tables are longitudinal only). A database built from the definition
    /// tabulates its own, which take precedence.
    #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "BTreeMap::is_empty"))]
    pub coefficients: BTreeMap<String, f64>,
}

/// The thesis MAV's aircraft file ([`AircraftDefinition::thesis_mav`]).
pub const THESIS_MAV_JSON: &str = include_str!("../data/thesis_mav.json");

fn invalid(field: &str, reason: &str) -> GeometryError {
    GeometryError::Definition { field: field.to_string(), reason: reason.to_string() }
}

impl AircraftDefinition {
    /// The parameters' names, in order.
    pub fn parameter_names(&self) -> Vec<String> {
        self.parameters.iter().map(|p| p.name.clone()).collect()
    }

    /// The parameters' default values.
    pub fn defaults(&self) -> Vec<f64> {
        self.parameters.iter().map(|p| p.default).collect()
    }

    /// Checks every field, naming the first that is wrong and why.
    pub fn validate(&self) -> Result<()> {
        let names = self.parameter_names();
        self.validate_parameters(&names)?;
        self.validate_surfaces(&names)?;
        self.validate_reference()?;
        self.validate_masses(&names)?;
        self.validate_flight()
    }

    fn validate_parameters(&self, names: &[String]) -> Result<()> {
        for (i, p) in self.parameters.iter().enumerate() {
            let field = format!("parameters[{i}]");
            if p.name.is_empty() || names.iter().filter(|n| **n == p.name).count() > 1 {
                return Err(invalid(&format!("{field}.name"), "must be a unique, non-empty name"));
            }
            if !(p.min.is_finite() && p.max.is_finite() && p.max > p.min) {
                return Err(invalid(&field, "needs finite min < max"));
            }
            if !(p.default >= p.min && p.default <= p.max) {
                return Err(invalid(&format!("{field}.default"), "lies outside [min, max]"));
            }
            if p.grid < 2 || p.grid > 1000 {
                return Err(invalid(&format!("{field}.grid"), "needs 2 to 1000 points"));
            }
        }
        if names.len() > 8 {
            return Err(invalid("parameters", "holds more than 8 morph parameters"));
        }
        Ok(())
    }

    fn validate_surfaces(&self, names: &[String]) -> Result<()> {
        if self.surfaces.is_empty() {
            return Err(invalid("surfaces", "needs at least one surface"));
        }
        for (i, s) in self.surfaces.iter().enumerate() {
            let field = format!("surfaces[{i}]");
            for (k, v) in s.origin.iter().enumerate() {
                v.check(&format!("{field}.origin[{k}]"), names)?;
            }
            for (name, v) in s.shape.values() {
                v.check(&format!("{field}.shape.{name}"), names)?;
            }
            if let Some(left) = &s.left {
                if s.vertical {
                    return Err(invalid(&format!("{field}.left"), "a fin has one half"));
                }
                for (name, v) in left.values() {
                    v.check(&format!("{field}.left.{name}"), names)?;
                }
            }
            for (k, c) in s.controls.iter().enumerate() {
                let f = format!("{field}.controls[{k}]");
                if !(0.0..=1.0).contains(&c.from) || !(0.0..=1.0).contains(&c.to) || !(c.to > c.from) {
                    return Err(invalid(&f, "needs 0 <= from < to <= 1"));
                }
                if !(c.hinge > 0.0 && c.hinge < 1.0) {
                    return Err(invalid(&format!("{f}.hinge"), "must lie strictly between 0 and 1"));
                }
                if !c.gain.is_finite() || !c.duplicate_sign.is_finite() || c.name.is_empty() {
                    return Err(invalid(&f, "needs a name and finite gain and duplicate_sign"));
                }
                // The same control twice over one stretch of span: its deflections would add.
                if let Some((j, d)) =
                    s.controls[..k].iter().enumerate().find(|(_, d)| d.name == c.name && d.from < c.to && c.from < d.to)
                {
                    return Err(invalid(
                        &f,
                        &format!(
                            "{:?} over {}–{} overlaps {field}.controls[{j}], the same control over {}–{}: their deflections would add (rename one, or let their spans meet)",
                            c.name, c.from, c.to, d.from, d.to
                        ),
                    ));
                }
            }
            for (k, crank) in s.cranks.iter().enumerate() {
                let f = format!("{field}.cranks[{k}]");
                crank.chord.check(&format!("{f}.chord"), names)?;
                for (name, v) in [("sweep", &crank.sweep), ("dihedral", &crank.dihedral)] {
                    if let Some(v) = v {
                        v.check(&format!("{f}.{name}"), names)?;
                    }
                }
                let previous = if k == 0 { 0.0 } else { s.cranks[k - 1].at };
                if !(crank.at > previous && crank.at < 1.0) {
                    return Err(invalid(&format!("{f}.at"), "needs 0 < at < 1, increasing along the cranks"));
                }
            }
            if s.pivoting && !s.cranks.is_empty() {
                return Err(invalid(&format!("{field}.cranks"), "a pivoting surface is one straight panel"));
            }
            if let Some(fold) = &s.fold {
                let f = format!("{field}.fold");
                fold.angle.check(&format!("{f}.angle"), names)?;
                if !(0.0..1.0).contains(&fold.at) {
                    return Err(invalid(&format!("{f}.at"), "needs 0 <= at < 1"));
                }
                if let Some([a, b]) = fold.hinge {
                    let finite = a.iter().chain(&b).all(|v| v.is_finite());
                    if !finite || !((Vector3::from(b) - Vector3::from(a)).norm() > 1e-9) {
                        return Err(invalid(&format!("{f}.hinge"), "needs two finite, distinct points"));
                    }
                }
            }
            if s.lattice.chordwise == 0 || s.lattice.spanwise == 0 || s.lattice.chordwise * s.lattice.spanwise > 100_000
            {
                return Err(invalid(&format!("{field}.lattice"), "needs 1 to 100 000 panels per half"));
            }
            // Every shape in the morph space must build: try the corners of the parameters' box.
            for corner in 0..1usize << names.len() {
                let p: Vec<f64> = self
                    .parameters
                    .iter()
                    .enumerate()
                    .map(|(k, q)| if corner >> k & 1 == 1 { q.max } else { q.min })
                    .collect();
                s.build(names, &p).map_err(|e| invalid(&field, &format!("at the parameters {p:?}: {e}")))?;
            }
        }
        Ok(())
    }

    fn validate_reference(&self) -> Result<()> {
        match &self.reference {
            ReferenceDefinition::Surface { surface } => {
                if !self.surfaces.iter().any(|s| s.name == *surface) {
                    return Err(invalid("reference.surface", "names no surface"));
                }
            }
            ReferenceDefinition::Fixed { area, chord, span } => {
                if [area, chord, span].iter().any(|v| !(v.is_finite() && **v > 0.0)) {
                    return Err(invalid("reference", "needs positive area, chord and span"));
                }
            }
        }
        Ok(())
    }

    fn validate_masses(&self, names: &[String]) -> Result<()> {
        for (i, m) in self.mass.iter().enumerate() {
            let field = format!("mass[{i}]");
            if !(m.mass.is_finite() && m.mass > 0.0) {
                return Err(invalid(&format!("{field}.mass"), "must be positive"));
            }
            for (k, v) in m.position.iter().enumerate() {
                v.check(&format!("{field}.position[{k}]"), names)?;
            }
            // The flight model moves a part with its parameter's schedule, linearly.
            let tabled =
                m.position.iter().any(Value::has_tables) || m.pivot.as_ref().is_some_and(|p| p.angle.has_tables());
            if tabled {
                return Err(invalid(&field, "a mass moves linearly with one parameter: tables are for shapes"));
            }
            let moving: std::collections::BTreeSet<&str> =
                m.position.iter().flat_map(|v| v.slopes().map(|(n, _)| n)).collect();
            if moving.len() > 1 {
                return Err(invalid(&format!("{field}.position"), "moves with more than one parameter"));
            }
            if let Some(pivot) = &m.pivot {
                pivot.angle.check(&format!("{field}.pivot.angle"), names)?;
                if pivot.angle.slopes().count() > 1 {
                    return Err(invalid(&format!("{field}.pivot.angle"), "depends on more than one parameter"));
                }
                let axis = Vector3::from(pivot.axis);
                if !(axis.norm() > 1e-9) || pivot.point.iter().chain(&pivot.axis).any(|v| !v.is_finite()) {
                    return Err(invalid(&format!("{field}.pivot"), "needs a finite point and a non-zero axis"));
                }
            }
            let [a, b, c] = m.inertia;
            // A plate's moments sit on the triangle inequality's edge: allow its rounding.
            let over = |x: f64, y: f64, z: f64| x > (y + z) * (1.0 + 1e-12);
            if m.inertia.iter().any(|v| !(v.is_finite() && *v >= 0.0))
                || over(a, b, c)
                || over(b, a, c)
                || over(c, a, b)
            {
                return Err(invalid(
                    &format!("{field}.inertia"),
                    "must be non-negative and obey the triangle inequality",
                ));
            }
        }
        if self.mass.is_empty() {
            return Err(invalid("mass", "needs at least one mass"));
        }
        Ok(())
    }

    /// Propulsion, profile drag, cruise and the constant coefficients.
    fn validate_flight(&self) -> Result<()> {
        let p = self.propulsion;
        if !(p.static_thrust.is_finite() && p.static_thrust >= 0.0 && p.thrust_per_speed.is_finite()) {
            return Err(invalid("propulsion", "needs finite, non-negative static thrust"));
        }
        if !(self.cd0.is_finite() && self.cd0 >= 0.0) {
            return Err(invalid("cd0", "must be finite and non-negative"));
        }
        if !(self.cruise.speed.is_finite() && self.cruise.speed > 0.0 && self.cruise.altitude.is_finite()) {
            return Err(invalid("cruise", "needs a positive speed and a finite altitude"));
        }
        if let Some((name, _)) = self.coefficients.iter().find(|(_, v)| !v.is_finite()) {
            return Err(invalid(&format!("coefficients.{name}"), "must be finite"));
        }
        match self.energy {
            Some(EnergyDefinition::Battery { energy, efficiency })
                if !(energy.is_finite() && energy > 0.0 && efficiency > 0.0 && efficiency <= 1.0) =>
            {
                Err(invalid("energy.battery", "needs a positive energy and an efficiency in (0, 1]"))
            }
            Some(EnergyDefinition::Fuel { mass, tsfc })
                if !(mass.is_finite() && mass > 0.0 && tsfc.is_finite() && tsfc > 0.0) =>
            {
                Err(invalid("energy.fuel", "needs a positive fuel mass and specific consumption"))
            }
            _ => Ok(()),
        }
    }

    /// What is legal but suspicious in a valid definition, as sentences naming the field: at the
    /// default shape, a mass more than [`SUSPICIOUS_RATIO`] reference spans from the origin of
    /// the file's axes, or a surface whose span or mean chord is that many times larger or smaller
    /// than the reference's (a unit slip: millimetres for metres, a number a thousand times off).
    pub fn warnings(&self) -> Result<Vec<String>> {
        let p = self.defaults();
        let names = self.parameter_names();
        let [_, chord, span] = self.reference_at(&p)?;
        let off = |x: f64, of: f64| !(x <= SUSPICIOUS_RATIO * of && x * SUSPICIOUS_RATIO >= of);
        let length = |x: f64| if (1e-3..1e4).contains(&x) { format!("{x:.4} m") } else { format!("{x:.3e} m") };
        let mut warnings = Vec::new();
        for (i, m) in self.mass.iter().enumerate() {
            let d = m.position_at(&names, &p).norm();
            if d > SUSPICIOUS_RATIO * span {
                warnings.push(format!(
                    "mass[{i}] ({:?}) lies {} from the origin, against a reference span of {}",
                    m.name,
                    length(d),
                    length(span)
                ));
            }
        }
        // One control name on several surfaces: one deflection drives them all (a split elevator
        // on two tail halves is meant so; an aileron on the wing and the tail is a slip).
        for control in self.controls() {
            let on: Vec<String> = self
                .surfaces
                .iter()
                .enumerate()
                .filter(|(_, s)| s.controls.iter().any(|c| c.name == control))
                .map(|(i, s)| format!("surfaces[{i}] ({:?})", s.name))
                .collect();
            if on.len() > 1 {
                warnings.push(format!(
                    "control {control:?} acts on {}: one deflection drives them all, their effects added",
                    on.join(" and ")
                ));
            }
        }
        for (i, s) in self.geometry(&p, Vector3::zeros())?.surfaces.iter().enumerate() {
            let (c, b) = (s.wing.mean_aerodynamic_chord().0, s.wing.span());
            if off(c, chord) || off(b, span) {
                warnings.push(format!(
                    "surfaces[{i}] ({:?}) has a span of {} and a mean chord of {}, against the reference's {} and {}",
                    s.wing.name,
                    length(b),
                    length(c),
                    length(span),
                    length(chord)
                ));
            }
        }
        Ok(warnings)
    }

    /// The parameter values checked against the parameters: one per parameter, inside its range.
    pub fn check_values(&self, p: &[f64]) -> Result<()> {
        if p.len() != self.parameters.len() {
            return Err(invalid(
                "morph state",
                &format!("has {} values for {} parameters", p.len(), self.parameters.len()),
            ));
        }
        for (q, v) in self.parameters.iter().zip(p) {
            let tolerance = 1e-9 * (q.max - q.min);
            if !(*v >= q.min - tolerance && *v <= q.max + tolerance) {
                return Err(invalid(&q.name, &format!("value {v} lies outside [{}, {}]", q.min, q.max)));
            }
        }
        Ok(())
    }

    /// The centre of gravity at the parameter values `p`, geometry axes, m.
    pub fn centre_of_gravity(&self, p: &[f64]) -> Result<Vector3<f64>> {
        let names = self.parameter_names();
        let total: f64 = self.mass.iter().map(|m| m.mass).sum();
        if !(total > 0.0) {
            return Err(invalid("mass", "needs at least one positive mass"));
        }
        Ok(self.mass.iter().map(|m| m.position_at(&names, p) * m.mass).sum::<Vector3<f64>>() / total)
    }

    /// The lifting surfaces at the parameter values `p`, with the reference quantities of the
    /// definition about `reference_point` (geometry axes).
    pub fn geometry(&self, p: &[f64], reference_point: Vector3<f64>) -> Result<Aircraft> {
        let names = self.parameter_names();
        let surfaces = self
            .surfaces
            .iter()
            .map(|s| Ok(SurfaceDefinition::panelled(s.build(&names, p)?, s.lattice.chordwise, s.lattice.spanwise)))
            .collect::<Result<Vec<_>>>()?;
        let [area, chord, span] = self.reference_at(p)?;
        let reference = Reference { area, chord, span, point: reference_point };
        Ok(Aircraft { name: self.name.clone(), surfaces, reference })
    }

    /// The reference area, chord and span at the parameter values `p`: the fixed ones, or the
    /// named surface's area, mean aerodynamic chord and span (tip to tip in the y–z plane).
    pub fn reference_at(&self, p: &[f64]) -> Result<[f64; 3]> {
        match &self.reference {
            ReferenceDefinition::Fixed { area, chord, span } => Ok([*area, *chord, *span]),
            ReferenceDefinition::Surface { surface } => {
                let s = self
                    .surfaces
                    .iter()
                    .find(|s| s.name == *surface)
                    .ok_or_else(|| invalid("reference.surface", "names no surface"))?;
                let wing = s.build(&self.parameter_names(), p)?;
                Ok([wing.area(), wing.mean_aerodynamic_chord().0, wing.span()])
            }
        }
    }

    /// The definition with the left half of `surface` morphing on a new parameter `left` (range
    /// 0 to 1, default 0) where its right half follows `parameter`: every shape freedom of the left
    /// half, and every mass named in `left_masses`, takes its slope on `parameter` onto `left`. The
    /// morph is then asymmetric (span morphing as a roll control); with `left` equal to
    /// `parameter` the shape is the original one.
    pub fn with_left_half_on(&self, surface: &str, parameter: &str, left: &str, left_masses: &[&str]) -> Result<Self> {
        let mut d = self.clone();
        let range = d.parameters.iter().find(|p| p.name == parameter).map(|p| (p.min, p.max, p.default));
        let (min, max, default) =
            range.ok_or_else(|| invalid("parameters", &format!("has no parameter {parameter:?}")))?;
        d.parameters.push(MorphParameter::new(left, min, max, default));
        let s = d
            .surfaces
            .iter_mut()
            .find(|s| s.name == surface)
            .ok_or_else(|| invalid("surfaces", &format!("has no surface {surface:?}")))?;
        let mut half = s.left.clone().unwrap_or_else(|| s.shape.clone());
        for v in half.values_mut() {
            *v = v.moved_to(parameter, left);
        }
        s.left = Some(half);
        for name in left_masses {
            let m = d
                .mass
                .iter_mut()
                .find(|m| m.name == *name)
                .ok_or_else(|| invalid("mass", &format!("has no mass {name:?}")))?;
            m.position = m.position.clone().map(|v| v.moved_to(parameter, left));
        }
        d.validate()?;
        Ok(d)
    }

    /// The control names of every surface, in order of first appearance.
    pub fn controls(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for c in self.surfaces.iter().flat_map(|s| &s.controls) {
            if !out.contains(&c.name) {
                out.push(c.name.clone());
            }
        }
        out
    }

    /// The default aircraft: the thesis's variable-sweep, variable-span MAV (its file,
    /// `data/thesis_mav.json` in this crate, embedded).
    #[cfg(feature = "serde")]
    pub fn thesis_mav() -> Self {
        Self::from_json(THESIS_MAV_JSON).expect("the shipped thesis MAV file is valid")
    }

    /// Reads a definition from JSON and validates it; errors name the field and the reason.
    #[cfg(feature = "serde")]
    pub fn from_json(text: &str) -> Result<Self> {
        let mut json = serde_json::Deserializer::from_str(text);
        let d: Self = serde_path_to_error::deserialize(&mut json).map_err(|e| {
            let (path, inner) = (e.path().to_string(), e.inner());
            GeometryError::Definition {
                field: format!("{path} (line {}, column {})", inner.line(), inner.column()),
                reason: inner.to_string(),
            }
        })?;
        json.end().map_err(|e| GeometryError::Definition {
            field: format!("line {}, column {}", e.line(), e.column()),
            reason: format!("{e} after the definition"),
        })?;
        d.validate()?;
        Ok(d)
    }

    /// The definition as pretty-printed JSON ([`Self::from_json`] reads it back).
    #[cfg(feature = "serde")]
    pub fn to_json(&self) -> Result<String> {
        serde_json::to_string_pretty(self)
            .map_err(|e| GeometryError::Definition { field: "definition".into(), reason: e.to_string() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(n: &[&str]) -> Vec<String> {
        n.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn values_are_linear_in_the_named_parameters() {
        let v = Value::linear(1.0, &[("a", 2.0), ("c", -1.0)]);
        let n = names(&["a", "b", "c"]);
        assert!((v.at(&n, &[0.5, 7.0, 3.0]) - (1.0 + 1.0 - 3.0)).abs() < 1e-15);
        assert!(v.check("v", &n).is_ok());
        assert!(
            matches!(v.check("v", &names(&["a"])), Err(GeometryError::Definition { field, .. }) if field == "v.per.c")
        );
    }

    /// A table interpolates between its points and holds its ends; tables add to the linear
    /// part; a table out of order, or on an unknown parameter, is refused naming it.
    #[test]
    fn tables_interpolate_hold_their_ends_and_add() {
        let n = names(&["fold", "span"]);
        let cosine: Vec<[f64; 2]> =
            (0..=16).map(|k| f64::from(k) * std::f64::consts::FRAC_PI_2 / 16.0).map(|x| [x, x.cos()]).collect();
        let mut v = Value::table(0.5, "fold", &cosine);
        if let Value::Linear { per, .. } = &mut v {
            per.insert("span".into(), 0.2);
        }
        v.check("v", &n).unwrap();
        // Linear interpolation of the cosine on 16 intervals: within h²/8 = 1.2e-3.
        for x in [0.0, 0.3, 0.77, 1.2, 1.5] {
            assert!((v.at(&n, &[x, 1.0]) - (0.7 + f64::cos(x))).abs() < 1.2e-3, "{x}");
        }
        assert!((v.at(&n, &[cosine[3][0], 0.0]) - (0.5 + cosine[3][1])).abs() < 1e-15);
        assert!((v.at(&n, &[-1.0, 0.0]) - 1.5).abs() < 1e-15 && (v.at(&n, &[3.0, 0.0]) - 0.5).abs() < 1e-12);
        let backwards = Value::table(0.0, "fold", &[[1.0, 0.0], [0.0, 1.0]]);
        assert!(
            matches!(backwards.check("v", &n), Err(GeometryError::Definition { field, .. }) if field == "v.tables.fold")
        );
        let unknown = Value::table(0.0, "twist", &[[0.0, 0.0], [1.0, 1.0]]);
        assert!(
            matches!(unknown.check("v", &n), Err(GeometryError::Definition { field, .. }) if field == "v.tables.twist")
        );
        assert!(!Value::linear(1.0, &[("fold", 1.0)]).has_tables() && v.has_tables());
        // A mass slides linearly: a table on its position is refused naming it.
        let mut def = AircraftDefinition::thesis_mav();
        let name = def.parameters[0].name.clone();
        def.mass[0].position[0] = Value::table(0.1, &name, &[[0.0, 0.0], [1.0, 0.1]]);
        assert!(matches!(def.validate(), Err(GeometryError::Definition { field, .. }) if field == "mass[0]"));
    }

    /// A file's value with a table reads back as written.
    #[cfg(feature = "serde")]
    #[test]
    fn a_table_reads_from_a_file() {
        let v: Value = serde_json::from_str(r#"{"base": 1.0, "tables": {"fold": [[0, 0], [1, -0.5]]}}"#).unwrap();
        assert_eq!(v, Value::table(1.0, "fold", &[[0.0, 0.0], [1.0, -0.5]]));
        let plain: Value = serde_json::from_str(r#"{"base": 1.0, "per": {"fold": 2}}"#).unwrap();
        assert_eq!(plain, Value::linear(1.0, &[("fold", 2.0)]));
        assert_eq!(serde_json::from_str::<Value>(&serde_json::to_string(&v).unwrap()).unwrap(), v);
    }

    #[test]
    fn controls_cut_the_surface_at_their_ends() {
        let mut wing = SurfaceDefinition::wing("wing", MorphParameters::rectangular(2.0, 0.3, 0.12));
        wing.controls.push(ControlDefinition {
            name: "aileron".into(),
            from: 0.6,
            to: 1.0,
            hinge: 0.75,
            gain: 1.0,
            duplicate_sign: -1.0,
        });
        let w = wing.build(&[], &[]).unwrap();
        assert_eq!(w.sections().len(), 3);
        assert!((w.sections()[1].leading_edge.y - 0.6).abs() < 1e-12);
        assert_eq!(w.sections()[1].controls.len(), 1);
        assert!(w.sections()[0].controls.is_empty());
    }

    /// The same control twice over one stretch of a surface is refused naming both; the same
    /// control on two surfaces is warned of, naming both.
    #[cfg(feature = "serde")]
    #[test]
    fn duplicate_controls_are_named() {
        let mut def = AircraftDefinition::thesis_mav();
        let elevator = def.surfaces.iter().position(|s| s.controls.iter().any(|c| c.name == "elevator")).unwrap();
        let mut twice = def.clone();
        let first = twice.surfaces[elevator].controls.iter().find(|c| c.name == "elevator").unwrap().clone();
        twice.surfaces[elevator].controls.push(first);
        match twice.validate() {
            Err(GeometryError::Definition { field, reason }) => {
                assert!(field.starts_with(&format!("surfaces[{elevator}].controls[")), "{field}");
                assert!(reason.contains("overlaps") && reason.contains("elevator"), "{reason}");
            }
            other => panic!("{other:?}"),
        }
        let wing = (0..def.surfaces.len()).find(|&i| i != elevator).unwrap();
        let mut copy = def.surfaces[elevator].controls.iter().find(|c| c.name == "elevator").unwrap().clone();
        (copy.from, copy.to) = (0.0, 0.3);
        def.surfaces[wing].controls.push(copy);
        def.validate().unwrap();
        let warnings = def.warnings().unwrap();
        assert!(warnings.iter().any(|w| w.contains("\"elevator\" acts on") && w.contains(" and ")), "{warnings:?}");
    }

    /// A surface's polar reaches every section, and so every strip of its lattice; a polar whose
    /// lifts coincide is refused naming the surface.
    #[test]
    fn a_surface_polar_reaches_every_strip() {
        let mut wing = SurfaceDefinition::wing("wing", MorphParameters::rectangular(2.0, 0.3, 0.12));
        wing.polar = Some(PolarModel::Typed([-0.4, 0.02, 0.2, 0.01, 1.2, 0.03]));
        let w = wing.build(&[], &[]).unwrap();
        assert!(w
            .sections()
            .iter()
            .all(|s| matches!(&s.polar, Some(SectionPolar::Typed(p)) if (p.minimum[1] - 0.01).abs() < 1e-15)));
        let lattice = crate::lattice::Lattice::new(&[LiftingSurface::new(w, 4, 6, Spacing::Cosine)]).unwrap();
        assert!(lattice.strips.iter().all(|s| s.polar.is_some()));
        wing.polar = Some(PolarModel::Typed([0.2, 0.02, 0.2, 0.01, 1.2, 0.03]));
        assert!(matches!(wing.build(&[], &[]), Err(GeometryError::Definition { field, .. }) if field == "wing.polar"));
    }

    #[test]
    fn a_fin_stands_up() {
        let mut fin = SurfaceDefinition::wing("fin", MorphParameters::rectangular(0.3, 0.2, 0.09));
        fin.vertical = true;
        let w = fin.build(&[], &[]).unwrap();
        assert!(!w.is_mirrored());
        assert!((w.sections()[1].leading_edge.z - 0.3).abs() < 1e-12 && w.sections()[1].leading_edge.y.abs() < 1e-12);
    }

    /// A crank breaks the planform: the chord there, the outboard panel's sweep and dihedral
    /// from it, each panel's quarter-chord line straight; the area is the two trapezoids'.
    #[test]
    fn a_crank_breaks_the_planform() {
        let mut wing = SurfaceDefinition::wing(
            "wing",
            MorphParameters { tip_chord: 0.2, ..MorphParameters::rectangular(4.0, 0.6, 0.12) },
        );
        wing.cranks.push(CrankDefinition {
            at: 0.5,
            chord: Value::linear(0.4, &[("chord", 0.1)]),
            sweep: Some(Value::Fixed(0.5)),
            dihedral: Some(Value::Fixed(0.2)),
        });
        let names = vec!["chord".to_string()];
        let w = wing.build(&names, &[0.0]).unwrap();
        let [root, crank, tip] = w.sections() else { panic!("{} sections", w.sections().len()) };
        assert!(
            (crank.chord - 0.4).abs() < 1e-15 && (crank.leading_edge - Vector3::new(0.05, 1.0, 0.0)).norm() < 1e-12
        );
        let quarter = |s: &Section| s.leading_edge + Vector3::x() * (0.25 * s.chord);
        let expected = quarter(crank) + Vector3::new(0.5f64.tan(), 1.0, 0.2f64.tan());
        assert!((quarter(tip) - expected).norm() < 1e-12 && (quarter(root).x - 0.15).abs() < 1e-15);
        assert!((w.area() - 2.0 * (0.5 * (0.6 + 0.4) * 1.0 + 0.5 * (0.4 + 0.2) * (1.0 / 0.2f64.cos()))).abs() < 1e-12);
        assert!((wing.build(&names, &[1.0]).unwrap().sections()[1].chord - 0.5).abs() < 1e-15);
        (wing.cranks[0].at, wing.cranks[0].chord) = (1.0, Value::Fixed(0.3));
        let mut def = AircraftDefinition::thesis_mav();
        def.surfaces[0].pivoting = false;
        def.surfaces[0].cranks = wing.cranks.clone();
        assert!(
            matches!(def.validate(), Err(GeometryError::Definition { field, .. }) if field == "surfaces[0].cranks[0].at")
        );
    }

    /// A fold turns the outer part about its hinge and keeps its length: at 90° about the default
    /// streamwise hinge the tip stands straight up above the hinge station, the left half's down
    /// side mirrored; about a hinge line given by two points, the turned sections keep their
    /// distance from that line.
    #[test]
    fn a_fold_turns_the_outer_part_and_keeps_its_length() {
        let mut wing = SurfaceDefinition::wing("wing", MorphParameters::rectangular(2.0, 0.3, 0.12));
        let names = vec!["fold".to_string()];
        wing.fold = Some(FoldDefinition { at: 0.6, hinge: None, angle: Value::linear(0.0, &[("fold", 1.0)]) });
        let length =
            |w: &Wing| w.sections().windows(2).map(|p| (p[1].leading_edge - p[0].leading_edge).norm()).sum::<f64>();
        for angle in [0.0, 0.4, 1.2, std::f64::consts::FRAC_PI_2] {
            let w = wing.build(&names, &[angle]).unwrap();
            assert!((length(&w) - 1.0).abs() < 1e-12, "{angle}: {}", length(&w));
            let tip = w.sections().last().unwrap().leading_edge;
            assert!((tip.y - (0.6 + 0.4 * angle.cos())).abs() < 1e-12 && (tip.z - 0.4 * angle.sin()).abs() < 1e-12);
        }
        let mut skew = wing.clone();
        let (a, b) = (Vector3::new(0.0, 0.6, 0.0), Vector3::new(0.3, 0.7, 0.0));
        skew.fold = Some(FoldDefinition { at: 0.6, hinge: Some([a.into(), b.into()]), angle: Value::Fixed(0.5) });
        let (flat, turned) = (wing.build(&names, &[0.0]).unwrap(), skew.build(&names, &[0.0]).unwrap());
        let axis = (b - a).normalize();
        let distance = |p: Vector3<f64>| (p - a - axis * (p - a).dot(&axis)).norm();
        let (f, t) = (flat.sections().last().unwrap().leading_edge, turned.sections().last().unwrap().leading_edge);
        assert!((distance(f) - distance(t)).abs() < 1e-12 && t.z > 0.1);
    }
}
