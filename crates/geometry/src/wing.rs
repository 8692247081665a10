//! Wings as sections joined by straight (ruled) segments, and their planform properties.

use crate::airfoil::Airfoil;
use crate::error::{finite, positive, GeometryError, Result};
use crate::polar::SectionPolar;
use nalgebra::{Rotation3, Unit, Vector3};

/// A control surface carried by a section; a segment carries it when both its end sections do.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionControl {
    /// The control's name (e.g. `"elevator"`); deflections are addressed by it.
    pub name: String,
    /// Deflection of this surface per unit of the control variable.
    pub gain: f64,
    /// Hinge line position as a fraction of the chord; panels aft of it deflect.
    pub hinge: f64,
    /// Hinge axis; `None` takes the hinge line between the segment's end sections.
    pub axis: Option<Vector3<f64>>,
    /// Sign of the deflection on the mirrored half (+1 elevator, −1 aileron).
    pub duplicate_sign: f64,
}

/// One section of a wing: where its leading edge is, its chord, twist and shape.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// Leading-edge point (body axes: x aft, y right, z up as in AVL), metres.
    pub leading_edge: Vector3<f64>,
    /// Chord, metres.
    pub chord: f64,
    /// Incidence about the section's spanwise axis through the leading edge, radians, nose up positive.
    pub twist: f64,
    /// Section shape.
    pub airfoil: Airfoil,
    /// Control surfaces that start, continue or end at this section.
    pub controls: Vec<SectionControl>,
    /// The section's lift-slope factor (AVL's `CLAF`, 1 for thin-airfoil theory's 2π): AVL's
    /// placement moves each element's control point from its three-quarter point to
    /// $\tfrac14 + \tfrac12\,\mathrm{CLAF}$ of its chord, which scales its lift slope by it.
    pub claf: f64,
    /// The section's drag polar (AVL's typed `CDCL`, or a table over Reynolds number), if any: the
    /// lattice gives each strip the polar interpolated across the span
    /// ([`crate::StripPolar::between`]) and the solver its viscous force.
    pub polar: Option<SectionPolar>,
}

impl Section {
    /// A section with validated chord and finite position and twist.
    pub fn new(leading_edge: Vector3<f64>, chord: f64, twist: f64, airfoil: Airfoil) -> Result<Self> {
        for v in leading_edge.iter() {
            finite("section leading edge", *v)?;
        }
        Ok(Self {
            leading_edge,
            chord: positive("chord", chord)?,
            twist: finite("twist", twist)?,
            airfoil,
            controls: Vec::new(),
            claf: 1.0,
            polar: None,
        })
    }

    /// The section with a control surface added.
    pub fn with_control(mut self, control: SectionControl) -> Self {
        self.controls.push(control);
        self
    }

    /// The mirror image across the plane y = 0; control gains take their duplicate sign.
    pub fn mirrored(&self) -> Self {
        let mut s = self.clone();
        s.leading_edge.y = -s.leading_edge.y;
        for c in &mut s.controls {
            c.gain *= c.duplicate_sign;
            c.axis = c.axis.map(|a| Vector3::new(-a.x, a.y, -a.z));
        }
        s
    }
}

/// How the sections of a wing make its halves.
#[derive(Debug, Clone, PartialEq)]
pub enum Layout {
    /// The sections as given, nothing mirrored (a fin on the centreline, a single panel).
    Single,
    /// The sections (root to tip, y ≥ 0) and their mirror image across y = 0.
    Mirrored,
    /// The sections make the right half; these make the left half (root to tip, y ≤ 0).
    Independent(Vec<Section>),
}

/// A lifting surface described by sections joined by straight segments.
#[derive(Debug, Clone, PartialEq)]
pub struct Wing {
    /// The surface's name.
    pub name: String,
    sections: Vec<Section>,
    layout: Layout,
}

/// A chain of sections ordered along the span, with whether it is a mirror image.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// The sections, in the order that gives upward normals for a wing (increasing y).
    pub sections: Vec<Section>,
    /// True for the left half of a mirrored wing.
    pub is_image: bool,
    /// Where a half meets the other half at a shared root: the root's index in `sections` and the
    /// spanwise direction there, which bisects both halves' root segments so that their mean
    /// surfaces meet at the root instead of crossing (a cambered wing with dihedral).
    pub root: Option<(usize, Vector3<f64>)>,
}

impl Wing {
    /// A wing from its sections and layout; needs two sections per half.
    pub fn new(name: &str, sections: Vec<Section>, layout: Layout) -> Result<Self> {
        let wing = Self { name: name.to_string(), sections, layout };
        for half in wing.halves() {
            if half.sections.len() < 2 {
                return Err(GeometryError::TooFew { name: "sections per half", min: 2, found: half.sections.len() });
            }
            for (k, pair) in half.sections.windows(2).enumerate() {
                if spanwise_distance(&pair[0], &pair[1]) <= 1e-12 {
                    return Err(GeometryError::CoincidentSections {
                        surface: wing.name.clone(),
                        first: k,
                        second: k + 1,
                    });
                }
            }
        }
        let given = match &wing.layout {
            Layout::Independent(left) => vec![wing.sections.as_slice(), left.as_slice()],
            _ => vec![wing.sections.as_slice()],
        };
        for sections in given {
            for (k, w) in sections.windows(3).enumerate() {
                let (a, b) = (w[1].leading_edge - w[0].leading_edge, w[2].leading_edge - w[1].leading_edge);
                if a.y * b.y + a.z * b.z < 0.0 {
                    return Err(GeometryError::SectionsOutOfOrder { surface: wing.name.clone(), section: k + 1 });
                }
            }
        }
        if wing.is_mirrored() {
            // A twisted section of a steep half turns its chord line out of the half's side.
            let right = &wing.halves()[0];
            let scale = right.sections.iter().map(|s| s.chord).fold(0.0, f64::max);
            for (k, section) in right.sections.iter().enumerate() {
                let trailing = SectionFrame::of(right, k).point(section, [1.0, 0.0]);
                let y = section.leading_edge.y.min(trailing.y);
                if y < -1e-9 * scale {
                    return Err(GeometryError::CrossesSymmetryPlane { surface: wing.name.clone(), section: k, y });
                }
            }
        }
        Ok(wing)
    }

    /// The wing with every section's drag polar set to `polar` (both halves').
    pub fn with_polar(mut self, polar: Option<SectionPolar>) -> Self {
        for s in &mut self.sections {
            s.polar = polar.clone();
        }
        if let Layout::Independent(left) = &mut self.layout {
            for s in left {
                s.polar = polar.clone();
            }
        }
        self
    }

    /// The sections as given (the right half, or the whole surface for [`Layout::Single`]).
    pub fn sections(&self) -> &[Section] {
        &self.sections
    }

    /// How the halves are made.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// True when the left half is the mirror image of the right half.
    pub fn is_mirrored(&self) -> bool {
        matches!(self.layout, Layout::Mirrored)
    }

    /// Each half as a chain of sections. The right (or single) half comes first, in the order
    /// given; the left half follows, reordered from tip to root so that its spanwise direction,
    /// and so its normals, agree with the right half's.
    pub fn halves(&self) -> Vec<Chain> {
        let mut right = Chain { sections: self.sections.clone(), is_image: false, root: None };
        let (left, is_image): (Vec<Section>, bool) = match &self.layout {
            Layout::Single => return vec![right],
            Layout::Mirrored => (self.sections.iter().rev().map(Section::mirrored).collect(), true),
            Layout::Independent(left) => (left.iter().rev().cloned().collect(), false),
        };
        let mut left = Chain { sections: left, is_image, root: None };
        let last = left.sections.len().saturating_sub(1);
        if last >= 1
            && right.sections.len() >= 2
            && (right.sections[0].leading_edge - left.sections[last].leading_edge).norm() <= 1e-12
        {
            let span = spanwise_direction(&left.sections[last - 1], &left.sections[last])
                + spanwise_direction(&right.sections[0], &right.sections[1]);
            let span = span.normalize();
            right.root = Some((0, span));
            left.root = Some((last, span));
        }
        vec![right, left]
    }

    /// The halves joined into one chain from left tip to right tip when they share their root
    /// section (so a closed mesh has no seam there), or the halves as they are otherwise.
    pub fn chains(&self) -> Vec<Chain> {
        let halves = self.halves();
        if halves.len() == 2 {
            let (right, left) = (&halves[0].sections, &halves[1].sections);
            let (r, l) = (&right[0], &left[left.len() - 1]);
            let same_root = (r.leading_edge - l.leading_edge).norm() <= 1e-12
                && (r.chord - l.chord).abs() <= 1e-12
                && (r.twist - l.twist).abs() <= 1e-12
                && r.airfoil == l.airfoil;
            if same_root {
                let mut sections = left.clone();
                sections.extend_from_slice(&right[1..]);
                return vec![Chain { sections, is_image: false, root: None }];
            }
        }
        halves
    }

    /// Planform area: $\int c\\,ds$ with $s$ measured along the span in the y–z plane, m².
    pub fn area(&self) -> f64 {
        self.integrate(|c0, c1, _, _| 0.5 * (c0 + c1))
    }

    /// Span: the length of the surface along its span in the y–z plane (tip to tip), m.
    pub fn span(&self) -> f64 {
        self.integrate(|_, _, _, _| 1.0)
    }

    /// Aspect ratio $b^2 / S$.
    pub fn aspect_ratio(&self) -> f64 {
        self.span().powi(2) / self.area()
    }

    /// Taper ratio: tip chord over root chord of the right (or single) half.
    pub fn taper(&self) -> f64 {
        self.sections[self.sections.len() - 1].chord / self.sections[0].chord
    }

    /// Sweep of the line at chord fraction `fraction` over segment `segment` of the right half,
    /// radians, positive aft. `None` when there is no such segment.
    pub fn sweep(&self, segment: usize, fraction: f64) -> Option<f64> {
        let (a, b) = (self.sections.get(segment)?, self.sections.get(segment + 1)?);
        let dx = b.leading_edge.x + fraction * b.chord - a.leading_edge.x - fraction * a.chord;
        Some(dx.atan2(spanwise_distance(a, b)))
    }

    /// Mean aerodynamic chord $\bar c = \frac{1}{S}\int c^2\\,ds$ of the right (or single) half, and
    /// the leading-edge point of that chord.
    pub fn mean_aerodynamic_chord(&self) -> (f64, Vector3<f64>) {
        let mut area = 0.0;
        let mut c2 = 0.0;
        let mut moment = Vector3::zeros();
        for pair in self.sections.windows(2) {
            let (a, b) = (&pair[0], &pair[1]);
            let ds = spanwise_distance(a, b);
            let (c0, c1) = (a.chord, b.chord);
            area += 0.5 * (c0 + c1) * ds;
            c2 += ds * (c0 * c0 + c0 * c1 + c1 * c1) / 3.0;
            moment += (a.leading_edge * (2.0 * c0 + c1) + b.leading_edge * (c0 + 2.0 * c1)) * ds / 6.0;
        }
        (c2 / area, moment / area)
    }

    fn integrate(&self, f: impl Fn(f64, f64, &Section, &Section) -> f64) -> f64 {
        self.halves()
            .iter()
            .flat_map(|h| {
                h.sections
                    .windows(2)
                    .map(|p| f(p[0].chord, p[1].chord, &p[0], &p[1]) * spanwise_distance(&p[0], &p[1]))
                    .collect::<Vec<_>>()
            })
            .sum()
    }
}

/// Distance between two sections' leading edges projected on the y–z plane.
pub(crate) fn spanwise_distance(a: &Section, b: &Section) -> f64 {
    let d = b.leading_edge - a.leading_edge;
    d.y.hypot(d.z)
}

/// Unit direction from `a` to `b` in the y–z plane.
fn spanwise_direction(a: &Section, b: &Section) -> Vector3<f64> {
    let d = b.leading_edge - a.leading_edge;
    Vector3::new(0.0, d.y, d.z).normalize()
}

/// The local frame of a section in a chain: unit chord direction (twist applied) and unit
/// "up" direction (chord × spanwise), so that section coordinates map to body axes.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SectionFrame {
    pub chord: Vector3<f64>,
    pub up: Vector3<f64>,
}

impl SectionFrame {
    /// The frame of section `k` of a chain: its spanwise axis bisects the adjoining segments
    /// (projected on the y–z plane), so neighbouring segments share the section's points; at a
    /// root shared with the other half, it bisects the two halves' root segments.
    pub fn of(chain: &Chain, k: usize) -> Self {
        let sections = &chain.sections;
        let span = match chain.root {
            Some((root, span)) if root == k => Unit::new_normalize(span),
            _ => {
                let mut span = Vector3::zeros();
                if k > 0 {
                    span += spanwise_direction(&sections[k - 1], &sections[k]);
                }
                if k + 1 < sections.len() {
                    span += spanwise_direction(&sections[k], &sections[k + 1]);
                }
                Unit::new_normalize(span)
            }
        };
        let chord = Rotation3::from_axis_angle(&span, sections[k].twist) * Vector3::x();
        Self { chord, up: chord.cross(&span) }
    }

    /// Body-axis point of section coordinates `[x, z]` (chord-normalised) for a section.
    pub fn point(&self, section: &Section, xz: [f64; 2]) -> Vector3<f64> {
        section.leading_edge + section.chord * (xz[0] * self.chord + xz[1] * self.up)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn trapezoid(root: f64, tip: f64, semispan: f64, sweep_le: f64) -> Wing {
        let a = Section::new(Vector3::zeros(), root, 0.0, Airfoil::default()).unwrap();
        let le = Vector3::new(semispan * sweep_le.tan(), semispan, 0.0);
        let b = Section::new(le, tip, 0.0, Airfoil::default()).unwrap();
        Wing::new("w", vec![a, b], Layout::Mirrored).unwrap()
    }

    #[test]
    fn trapezoid_area_and_mac() {
        let (cr, ct, s) = (2.0, 1.0, 5.0);
        let w = trapezoid(cr, ct, s, 0.3);
        let lambda = ct / cr;
        assert_relative_eq!(w.area(), (cr + ct) * s, epsilon = 1e-12);
        assert_relative_eq!(w.span(), 2.0 * s, epsilon = 1e-12);
        assert_relative_eq!(w.aspect_ratio(), 4.0 * s * s / ((cr + ct) * s), epsilon = 1e-12);
        assert_relative_eq!(w.taper(), 0.5);
        let (mac, le) = w.mean_aerodynamic_chord();
        // Closed forms for a trapezoid: c̄ = (2/3) c_r (1 + λ + λ²)/(1 + λ), ȳ = (b/6)(1 + 2λ)/(1 + λ).
        assert_relative_eq!(mac, 2.0 / 3.0 * cr * (1.0 + lambda + lambda * lambda) / (1.0 + lambda), epsilon = 1e-12);
        let ybar = 2.0 * s / 6.0 * (1.0 + 2.0 * lambda) / (1.0 + lambda);
        assert_relative_eq!(le.y, ybar, epsilon = 1e-12);
        assert_relative_eq!(le.x, ybar * 0.3f64.tan(), epsilon = 1e-12);
        assert_relative_eq!(w.sweep(0, 0.0).unwrap(), 0.3, epsilon = 1e-12);
        assert!(w.sweep(1, 0.0).is_none());
    }

    #[test]
    fn mirrored_halves_join_at_root() {
        let w = trapezoid(1.0, 1.0, 2.0, 0.0);
        let halves = w.halves();
        assert_eq!(halves.len(), 2);
        assert!(halves[1].is_image);
        assert_relative_eq!(halves[1].sections[0].leading_edge.y, -2.0);
        let chains = w.chains();
        assert_eq!(chains.len(), 1);
        assert_eq!(chains[0].sections.len(), 3);
        assert!(chains[0].sections.windows(2).all(|p| p[1].leading_edge.y > p[0].leading_edge.y));
    }

    #[test]
    fn frames_point_up_on_both_halves() {
        let a = Section::new(Vector3::zeros(), 1.0, 0.0, Airfoil::default()).unwrap();
        let b = Section::new(Vector3::new(0.0, 2.0, 0.4), 1.0, 0.1, Airfoil::default()).unwrap();
        let w = Wing::new("w", vec![a, b], Layout::Mirrored).unwrap();
        let chain = &w.chains()[0];
        for k in 0..chain.sections.len() {
            let f = SectionFrame::of(chain, k);
            assert!(f.up.z > 0.9, "{k}: {:?}", f.up);
            assert_relative_eq!(f.chord.dot(&f.up), 0.0, epsilon = 1e-15);
        }
        // Positive twist puts the trailing edge down.
        assert!(SectionFrame::of(chain, 2).chord.z < 0.0);
        // Each half's root frame is the joined chain's: the halves' mean surfaces meet at y = 0.
        let halves = w.halves();
        let (right, left) = (SectionFrame::of(&halves[0], 0), SectionFrame::of(&halves[1], 1));
        let joined = SectionFrame::of(chain, 1);
        assert_relative_eq!(right.up, joined.up, epsilon = 1e-15);
        assert_relative_eq!(left.up, joined.up, epsilon = 1e-15);
        assert_relative_eq!(right.up.y, 0.0, epsilon = 1e-15);
    }

    #[test]
    fn rejects_degenerate_wings() {
        let a = Section::new(Vector3::zeros(), 1.0, 0.0, Airfoil::default()).unwrap();
        assert!(Wing::new("w", vec![a.clone()], Layout::Mirrored).is_err());
        assert!(Wing::new("w", vec![a.clone(), a], Layout::Mirrored).is_err());
        assert!(Section::new(Vector3::zeros(), 0.0, 0.0, Airfoil::default()).is_err());
        assert!(Section::new(Vector3::new(f64::NAN, 0.0, 0.0), 1.0, 0.0, Airfoil::default()).is_err());
    }
}
