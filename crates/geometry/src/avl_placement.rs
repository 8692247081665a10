//! AVL's placement of the lattice: vortices and control points on the chord surface (the planform
//! between the sections' leading edges, with chords along x), the section's incidence and camber
//! carried by the control points' normals, strips bounded by the even points of AVL's spanwise
//! spacing with their control stations on the odd points, and control surfaces acting on each
//! element in proportion to the part of its chord that lies behind the hinge.
//!
//! The facts follow Drela & Youngren's AVL 3.3 (the user primer and its routines `MAKESURF`,
//! `SDUPL`, `ENCALC`, `CSPACER` and `SPACER`); see `docs/theory.md`.

use crate::error::{GeometryError, Result};
use crate::lattice::{ControlPanel, LatticePanel};
use crate::polar::StripPolar;
use crate::spacing::{avl_chordwise, avl_control_points, avl_spanwise, ChordwisePoints};
use crate::surface::{section_breaks, LiftingSurface, Spanwise};
use crate::wing::{spanwise_distance, Section, SectionControl};
use nalgebra::Vector3;

/// One strip of a half, in the half's section order (edge 1 nearer the first section).
#[derive(Debug, Clone)]
pub(crate) struct AvlStrip {
    /// Panels, leading edge first.
    pub panels: Vec<LatticePanel>,
    /// The controls acting on them: (name, panel row, control panel with the row's index).
    pub controls: Vec<(String, ControlPanel)>,
    /// Leading edge and chord at the control station.
    pub leading_edge: Vector3<f64>,
    /// Chord at the control station.
    pub chord: f64,
    /// Width in the y–z plane.
    pub width: f64,
    /// Fraction across the strip, from edge 1, of the control station.
    pub station: f64,
    /// The drag polar at the control station.
    pub polar: Option<StripPolar>,
}

/// The strips of one chain of sections, in the chain's order (AVL's `MAKESURF`).
pub(crate) fn strips(surface: &LiftingSurface, sections: &[Section], spanwise: &Spanwise) -> Result<Vec<AvlStrip>> {
    let parameter = surface.chord_spacing.avl_parameter();
    let chord = avl_chordwise(surface.chordwise, parameter)?;
    let lengths: Vec<f64> = sections.windows(2).map(|p| spanwise_distance(&p[0], &p[1])).collect();
    let nodes = spanwise_nodes(&surface.wing.name, &lengths, spanwise)?;
    let mut out = Vec::new();
    for (k, segment) in nodes.iter().enumerate() {
        let (a, b) = (&sections[k], &sections[k + 1]);
        for strip in segment {
            out.push(strip_of(a, b, *strip, &chord, parameter));
        }
    }
    Ok(out)
}

/// The strips of each segment as fractions (edge 1, control station, edge 2) of that segment.
fn spanwise_nodes(name: &str, lengths: &[f64], spanwise: &Spanwise) -> Result<Vec<Vec<[f64; 3]>>> {
    let per_segment =
        |f: &[f64]| -> Vec<[f64; 3]> { (0..f.len() / 2).map(|i| [f[2 * i], f[2 * i + 1], f[2 * i + 2]]).collect() };
    spanwise.check_segments(lengths.len())?;
    match spanwise {
        Spanwise::PerSegment(counts) => {
            counts.iter().map(|&(n, s)| Ok(per_segment(&avl_spanwise(n, s.avl_parameter())?))).collect()
        }
        Spanwise::Total { count, spacing } => {
            // Nodes over the whole half, then moved so that a node falls on every interior section
            // (AVL's "fudge"), each stretch rescaled linearly between its end sections.
            let breaks = section_breaks(lengths);
            let total = breaks[breaks.len() - 1];
            let f: Vec<f64> = avl_spanwise(*count, spacing.avl_parameter())?.iter().map(|t| t * total).collect();
            let edges: Vec<f64> = f.iter().step_by(2).copied().collect();
            let mut at = vec![0; breaks.len()];
            *at.last_mut().expect("two sections") = edges.len() - 1;
            for s in 1..breaks.len() - 1 {
                at[s] = (0..edges.len())
                    .min_by(|&i, &j| (edges[i] - breaks[s]).abs().total_cmp(&(edges[j] - breaks[s]).abs()))
                    .expect("nodes");
            }
            let mut segments = Vec::with_capacity(lengths.len());
            for s in 0..lengths.len() {
                let (i0, i1) = (at[s], at[s + 1]);
                if i1 <= i0 {
                    return Err(GeometryError::SpanwiseNodes {
                        surface: name.to_string(),
                        section: s + 1,
                        count: *count,
                    });
                }
                let (e0, e1) = (edges[i0], edges[i1]);
                let scaled = |x: f64| (x - e0) / (e1 - e0);
                segments
                    .push((i0..i1).map(|i| [scaled(f[2 * i]), scaled(f[2 * i + 1]), scaled(f[2 * i + 2])]).collect());
            }
            Ok(segments)
        }
    }
}

/// One strip between sections `a` and `b` at segment fractions `[f1, fc, f2]`.
fn strip_of(
    a: &Section,
    b: &Section,
    [f1, fc, f2]: [f64; 3],
    chord: &ChordwisePoints,
    spacing_parameter: f64,
) -> AvlStrip {
    let le = |f: f64| a.leading_edge + (b.leading_edge - a.leading_edge) * f;
    let ch = |f: f64| a.chord + (b.chord - a.chord) * f;
    let (le1, le2, lec) = (le(f1), le(f2), le(fc));
    let (c1, c2, cc) = (ch(f1), ch(f2), ch(fc));
    // Incidence from the interpolated chord projections, as AVL sets it.
    let (sin, cos) = (
        a.chord * a.twist.sin() * (1.0 - fc) + b.chord * b.twist.sin() * fc,
        a.chord * a.twist.cos() * (1.0 - fc) + b.chord * b.twist.cos() * fc,
    );
    let incidence = sin.atan2(cos);
    let d = le2 - le1;
    let width = d.y.hypot(d.z);
    // Strip normal in the y–z plane (AVL's ES).
    let strip_normal = Vector3::new(0.0, -d.z, d.y) / width;
    let slope = |x: f64| {
        (1.0 - fc) * (a.chord / cc) * a.airfoil.mean_line_slope(x) + fc * (b.chord / cc) * b.airfoil.mean_line_slope(x)
    };
    let n = chord.vortices.len();
    // The strip's lift-slope factor, chord-weighted between the sections as AVL weights it.
    let claf = (1.0 - fc) * (a.chord / cc) * a.claf + fc * (b.chord / cc) * b.claf;
    let control_points = if (claf - 1.0).abs() > 1e-12 {
        std::borrow::Cow::Owned(avl_control_points(n, spacing_parameter, claf))
    } else {
        std::borrow::Cow::Borrowed(&chord.controls)
    };
    let at = |p: Vector3<f64>, c: f64, x: f64| p + Vector3::new(x * c, 0.0, 0.0);
    let panels: Vec<LatticePanel> = (0..n)
        .map(|i| {
            let (x0, x1) = (chord.edges[i], chord.edges[i + 1]);
            let corners = [at(le1, c1, x0), at(le2, c2, x0), at(le2, c2, x1), at(le1, c1, x1)];
            let bound = [at(le1, c1, chord.vortices[i]), at(le2, c2, chord.vortices[i])];
            let along = (bound[1] - bound[0]).normalize();
            let angle = incidence - slope(control_points[i]).atan();
            let camber_line = Vector3::new(angle.cos(), 0.0, 0.0) - strip_normal * angle.sin();
            let normal = camber_line.cross(&along).normalize();
            let area = 0.5 * (corners[2] - corners[0]).cross(&(corners[1] - corners[3])).norm();
            LatticePanel {
                corners,
                bound,
                control_point: at(lec, cc, control_points[i]),
                force_point: at(lec, cc, chord.vortices[i]),
                normal,
                area,
                surface: 0,
                strip: 0,
                row: i,
                mirror: None,
            }
        })
        .collect();
    let mut controls = Vec::new();
    for ca in &a.controls {
        let Some(cb) = b.controls.iter().find(|c| c.name == ca.name) else { continue };
        let gain = ca.gain * (1.0 - fc) + cb.gain * fc;
        let hinge = (a.chord * ca.hinge * (1.0 - fc) + b.chord * cb.hinge * fc) / cc;
        // A positive hinge fraction makes a trailing-edge surface, a negative one a leading-edge surface.
        let (start, end) = if hinge >= 0.0 { (hinge, 1.0) } else { (0.0, -hinge) };
        let axis = hinge_axis(a, b, ca, cb);
        for i in 0..n {
            let (x0, x1) = (chord.edges[i], chord.edges[i + 1]);
            let inside = |x: f64| ((x - x0) / (x1 - x0)).clamp(0.0, 1.0);
            let share = inside(end) - inside(start);
            if share > 0.0 {
                controls.push((ca.name.clone(), ControlPanel { panel: i, gain: gain * share, axis }));
            }
        }
    }
    let polar = StripPolar::between(a.polar.as_ref(), b.polar.as_ref(), fc);
    AvlStrip { panels, controls, leading_edge: lec, chord: cc, width, station: (fc - f1) / (f2 - f1), polar }
}

/// The hinge axis: the one given, or the hinge line between the sections' hinge points.
fn hinge_axis(a: &Section, b: &Section, ca: &SectionControl, cb: &SectionControl) -> Vector3<f64> {
    match ca.axis {
        Some(axis) if axis.norm() > 0.0 => axis.normalize(),
        _ => {
            let d = b.leading_edge - a.leading_edge;
            Vector3::new(d.x + (b.chord * cb.hinge).abs() - (a.chord * ca.hinge).abs(), d.y, d.z).normalize()
        }
    }
}

/// The mirror image across y = 0 of a half's strips (AVL's `SDUPL`): strips in reverse order with
/// edges swapped so that the bound vortices keep the sense of the original half's, and control
/// gains times their duplicate sign with the hinge axis mirrored.
pub(crate) fn mirrored(strips: &[AvlStrip], duplicate_sign: impl Fn(&str) -> f64) -> Vec<AvlStrip> {
    let reflect = |v: Vector3<f64>| Vector3::new(v.x, -v.y, v.z);
    strips
        .iter()
        .rev()
        .map(|s| {
            let panels = s
                .panels
                .iter()
                .map(|p| {
                    let [a, b, c, d] = p.corners.map(reflect);
                    LatticePanel {
                        corners: [b, a, d, c],
                        bound: [reflect(p.bound[1]), reflect(p.bound[0])],
                        control_point: reflect(p.control_point),
                        force_point: reflect(p.force_point),
                        normal: reflect(p.normal),
                        ..p.clone()
                    }
                })
                .collect();
            let controls = s
                .controls
                .iter()
                .map(|(name, c)| {
                    let axis = Vector3::new(-c.axis.x, c.axis.y, -c.axis.z);
                    (name.clone(), ControlPanel { gain: c.gain * duplicate_sign(name), axis, ..*c })
                })
                .collect();
            AvlStrip { panels, controls, leading_edge: reflect(s.leading_edge), station: 1.0 - s.station, ..s.clone() }
        })
        .collect()
}
