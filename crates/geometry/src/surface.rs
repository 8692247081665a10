//! Lifting surfaces ready to panel (a wing with its lattice counts and spacing) and the aircraft
//! they make, with its reference quantities.

use crate::error::{GeometryError, Result};
use crate::spacing::Spacing;
use crate::wing::{spanwise_distance, Chain, Section, Wing};

/// How a half of a surface is divided along its span.
#[derive(Debug, Clone, PartialEq)]
pub enum Spanwise {
    /// A count and spacing for each segment, root to tip (AVL's per-section `Nspan Sspace`).
    PerSegment(Vec<(usize, Spacing)>),
    /// A total count over the half, spaced by arc length; every section is kept as a station.
    Total {
        /// Strips per half.
        count: usize,
        /// Their distribution from root to tip.
        spacing: Spacing,
    },
}

impl Spanwise {
    /// Refuses a per-segment division without one count per segment.
    pub(crate) fn check_segments(&self, segments: usize) -> Result<()> {
        match self {
            Spanwise::PerSegment(counts) if counts.len() != segments => Err(GeometryError::TooFew {
                name: "spanwise counts (one per segment)",
                min: segments,
                found: counts.len(),
            }),
            _ => Ok(()),
        }
    }

    /// The same division described from the tip: per-segment counts in reverse order, and each
    /// spacing mirrored (AVL's sine and −sine swap; equal and cosine spacing are their own mirror).
    pub fn reversed(&self) -> Self {
        let flip = |s: Spacing| match s {
            Spacing::HalfCosine => Spacing::HalfSine,
            Spacing::HalfSine => Spacing::HalfCosine,
            Spacing::Blended(p) => Spacing::Blended(-p),
            other => other,
        };
        match self {
            Spanwise::PerSegment(counts) => {
                Spanwise::PerSegment(counts.iter().rev().map(|&(n, s)| (n, flip(s))).collect())
            }
            Spanwise::Total { count, spacing } => Spanwise::Total { count: *count, spacing: flip(*spacing) },
        }
    }
}

/// A wing and how to panel it.
#[derive(Debug, Clone, PartialEq)]
pub struct LiftingSurface {
    /// The wing.
    pub wing: Wing,
    /// Chordwise panels (lattice) or chordwise panels per side (closed mesh).
    pub chordwise: usize,
    /// Their distribution from leading to trailing edge.
    pub chord_spacing: Spacing,
    /// Spanwise strips per half.
    pub spanwise: Spanwise,
    /// Whether the surface sheds a wake (AVL's `NOWAKE` clears it).
    pub wake: bool,
    /// Component index: surfaces of one component see each other's full influence (AVL's `COMPONENT`).
    pub component: usize,
    /// Whether its loads count in the totals (AVL's `NOLOAD` clears it: a wind tunnel's walls).
    pub load: bool,
    /// Whether it sees the freestream's angles and the body rates (AVL's `NOALBE` clears it: it
    /// then feels only the other surfaces' induced flow).
    pub freestream_angles: bool,
}

impl LiftingSurface {
    /// A surface with `chordwise` cosine-spaced panels and `spanwise` strips per half.
    pub fn new(wing: Wing, chordwise: usize, spanwise: usize, span_spacing: Spacing) -> Self {
        Self {
            wing,
            chordwise,
            chord_spacing: Spacing::Cosine,
            spanwise: Spanwise::Total { count: spanwise, spacing: span_spacing },
            wake: true,
            component: 0,
            load: true,
            freestream_angles: true,
        }
    }

    /// The stations of one half (in the chain's own order) as (segment, fraction within it).
    pub(crate) fn stations(&self, chain: &Chain, root_first: bool) -> Result<Vec<(usize, f64)>> {
        let sections = &chain.sections;
        let mut lengths: Vec<f64> = sections.windows(2).map(|p| spanwise_distance(&p[0], &p[1])).collect();
        if !root_first {
            lengths.reverse();
        }
        let stations = root_to_tip_stations(&lengths, &self.spanwise)?;
        let n = lengths.len();
        Ok(if root_first {
            stations
        } else {
            stations.into_iter().rev().map(|(k, eta)| (n - 1 - k, 1.0 - eta)).collect()
        })
    }

    /// The number of panels a lattice of this surface has (chordwise × strips per half × halves),
    /// known before any is built; a closed mesh has twice as many.
    pub fn panel_count(&self) -> usize {
        let strips = match &self.spanwise {
            Spanwise::PerSegment(counts) => counts.iter().fold(0usize, |n, c| n.saturating_add(c.0)),
            Spanwise::Total { count, .. } => *count,
        };
        self.chordwise.saturating_mul(strips).saturating_mul(self.wing.halves().len())
    }

    /// Chordwise stations from 0 to 1.
    pub(crate) fn chord_stations(&self) -> Result<Vec<f64>> {
        self.chord_spacing.points(self.chordwise)
    }
}

/// The most panels a lattice or mesh is built with: ten million (about 2 GB of panels, and a dense
/// system far beyond any machine's memory).
pub const MAX_PANELS: usize = 10_000_000;

/// Refuses surfaces with more than [`MAX_PANELS`] panels in all (`per_panel` of them a lattice
/// panel: 1 for a lattice, 2 for a closed mesh) before anything is allocated.
pub(crate) fn check_panel_count(surfaces: &[LiftingSurface], per_panel: usize) -> Result<()> {
    let count = surfaces.iter().fold(0usize, |n, s| n.saturating_add(s.panel_count().saturating_mul(per_panel)));
    if count > MAX_PANELS {
        return Err(GeometryError::TooManyPanels { count, max: MAX_PANELS });
    }
    Ok(())
}

/// The distances from the root of every section, for segments of the given lengths.
pub(crate) fn section_breaks(lengths: &[f64]) -> Vec<f64> {
    std::iter::once(0.0)
        .chain(lengths.iter().scan(0.0, |s, l| {
            *s += l;
            Some(*s)
        }))
        .collect()
}

/// Stations from root to tip over segments of the given lengths.
fn root_to_tip_stations(lengths: &[f64], spanwise: &Spanwise) -> Result<Vec<(usize, f64)>> {
    let mut stations = vec![(0, 0.0)];
    spanwise.check_segments(lengths.len())?;
    match spanwise {
        Spanwise::PerSegment(counts) => {
            for (k, &(n, spacing)) in counts.iter().enumerate() {
                let points = spacing.points(n)?;
                stations.extend(points[1..].iter().map(|&eta| (k, eta)));
            }
        }
        Spanwise::Total { count, spacing } => {
            let breaks = section_breaks(lengths);
            let total = breaks[breaks.len() - 1];
            let points: Vec<f64> = spacing.points(*count)?.iter().map(|t| t * total).collect();
            // Keep an interior point unless a section break is closer than half its local interval.
            let mut positions: Vec<f64> = breaks.clone();
            for i in 1..points.len() - 1 {
                let half_interval = 0.5 * (points[i] - points[i - 1]).min(points[i + 1] - points[i]);
                if breaks.iter().all(|b| (b - points[i]).abs() > half_interval) {
                    positions.push(points[i]);
                }
            }
            positions.sort_by(f64::total_cmp);
            for &s in &positions[1..] {
                let k = (breaks.partition_point(|&b| b < s) - 1).min(lengths.len() - 1);
                stations.push((k, ((s - breaks[k]) / lengths[k]).clamp(0.0, 1.0)));
            }
        }
    }
    Ok(stations)
}

/// Reference quantities for coefficients: area, chord and span, and the moment reference point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// Reference area, m².
    pub area: f64,
    /// Reference chord, m.
    pub chord: f64,
    /// Reference span, m.
    pub span: f64,
    /// Moment reference point (usually the centre of gravity), m.
    pub point: nalgebra::Vector3<f64>,
}

/// The lifting surfaces of an aircraft and its reference quantities.
#[derive(Debug, Clone, PartialEq)]
pub struct Aircraft {
    /// A name for reports.
    pub name: String,
    /// Surfaces (wing, tails, fin).
    pub surfaces: Vec<LiftingSurface>,
    /// Reference quantities.
    pub reference: Reference,
}

impl Aircraft {
    /// An aircraft whose reference quantities are those of its first surface (area, mean
    /// aerodynamic chord, span) about the origin.
    pub fn from_surfaces(name: &str, surfaces: Vec<LiftingSurface>) -> Result<Self> {
        let first = surfaces.first().ok_or(GeometryError::TooFew { name: "surfaces", min: 1, found: 0 })?;
        let (chord, _) = first.wing.mean_aerodynamic_chord();
        let reference =
            Reference { area: first.wing.area(), chord, span: first.wing.span(), point: nalgebra::Vector3::zeros() };
        Ok(Self { name: name.to_string(), surfaces, reference })
    }
}

/// Linear interpolation between two sections' points at fraction `eta`.
pub(crate) fn lerp(a: nalgebra::Vector3<f64>, b: nalgebra::Vector3<f64>, eta: f64) -> nalgebra::Vector3<f64> {
    a + (b - a) * eta
}

/// Spanwise stations: (segment, fraction within it).
pub(crate) type Stations = Vec<(usize, f64)>;

/// The chains to panel with their stations, normalised so that every station but the first has
/// a fraction above zero (a station at a section break belongs to the segment before it).
/// With `join`, halves that share their root make one chain (for closed meshes).
pub(crate) fn chain_stations(surface: &LiftingSurface, join: bool) -> Result<Vec<(Chain, Stations)>> {
    let halves = surface.wing.halves();
    let mut per_half = Vec::with_capacity(halves.len());
    for (h, half) in halves.iter().enumerate() {
        per_half.push(normalise(surface.stations(half, h == 0)?));
    }
    let chains = surface.wing.chains();
    if join && chains.len() == 1 && halves.len() == 2 {
        // The joined chain is the left half (tip to root) followed by the right half.
        let offset = halves[1].sections.len() - 1;
        let mut stations = per_half[1].clone();
        stations.extend(per_half[0][1..].iter().map(|&(k, eta)| (k + offset, eta)));
        return Ok(vec![(chains.into_iter().next().expect("one chain"), stations)]);
    }
    Ok(halves.into_iter().zip(per_half).collect())
}

fn normalise(stations: Vec<(usize, f64)>) -> Vec<(usize, f64)> {
    stations
        .into_iter()
        .enumerate()
        .map(|(j, (k, eta))| if j > 0 && k > 0 && eta <= 0.0 { (k - 1, 1.0) } else { (k, eta) })
        .collect()
}

/// Mean-surface (or other section-coordinate) points of a chain at its stations: `curves[j][i]`
/// is the point of station `j` at section coordinate `shape(section, xi[i])`.
pub(crate) fn station_curves(
    chain: &Chain,
    stations: &[(usize, f64)],
    samples: usize,
    shape: impl Fn(&Section, usize) -> [f64; 2],
) -> Vec<Vec<nalgebra::Vector3<f64>>> {
    let sections = &chain.sections;
    let section_points: Vec<Vec<nalgebra::Vector3<f64>>> = (0..sections.len())
        .map(|k| {
            let frame = crate::wing::SectionFrame::of(chain, k);
            (0..samples).map(|i| frame.point(&sections[k], shape(&sections[k], i))).collect()
        })
        .collect();
    stations
        .iter()
        .map(|&(k, eta)| {
            let (a, b) = (&section_points[k], &section_points[k + 1]);
            a.iter().zip(b).map(|(&p, &q)| lerp(p, q, eta)).collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn total_stations_keep_section_breaks() {
        let s = root_to_tip_stations(&[1.0, 3.0], &Spanwise::Total { count: 8, spacing: Spacing::Uniform }).unwrap();
        assert_eq!(s.first(), Some(&(0, 0.0)));
        assert!(s.contains(&(0, 1.0)));
        assert_eq!(s.last(), Some(&(1, 1.0)));
        assert_eq!(s.len(), 9);
    }

    #[test]
    fn per_segment_counts() {
        let spanwise = Spanwise::PerSegment(vec![(2, Spacing::Uniform), (3, Spacing::Cosine)]);
        let s = root_to_tip_stations(&[1.0, 1.0], &spanwise).unwrap();
        assert_eq!(s.len(), 6);
        assert_relative_eq!(s[1].1, 0.5);
        let wrong = Spanwise::PerSegment(vec![(2, Spacing::Uniform)]);
        assert!(root_to_tip_stations(&[1.0, 1.0], &wrong).is_err());
    }
}
