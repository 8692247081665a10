//! Reading AVL geometry files (`.avl`).
//!
//! The header (title; Mach; `IYsym IZsym Zsym`; `Sref Cref Bref`; `Xref Yref Zref`; optional `CDp`)
//! is followed by `SURFACE` blocks with `Nchord Cspace [Nspan Sspace]` and the keywords
//! `COMPONENT`/`INDEX`, `YDUPLICATE`, `SCALE`, `TRANSLATE`, `ANGLE`, `NOWAKE`, and `SECTION`s with
//! `Xle Yle Zle Chord Ainc [Nspan Sspace]`, `NACA`, `AFILE`, `AIRFOIL` and `CONTROL`. Keywords are
//! recognised by their first four letters, as AVL does; text after `#` or `!` is a comment.
//! `BODY` blocks are skipped (this crate models lifting surfaces only); `NOALBE`, `NOLOAD`,
//! `CLAF`, `CDCL` and `DESIGN` are accepted and ignored. Angles in the file are degrees and are
//! converted to radians here; lengths keep the file's unit.

use crate::airfoil::{Airfoil, CoordinateAirfoil};
use crate::error::{GeometryError, Result};
use crate::lattice::{Lattice, VortexPlacement};
use crate::naca::Naca4;
use crate::spacing::Spacing;
use crate::surface::{LiftingSurface, Reference, Spanwise};
use crate::wing::{Layout, Section, SectionControl, Wing};
use nalgebra::Vector3;
use std::path::Path;

/// The contents of an AVL geometry file.
#[derive(Debug, Clone, PartialEq)]
pub struct AvlGeometry {
    /// The title line.
    pub title: String,
    /// Mach number (kept for reference; the solvers here are incompressible).
    pub mach: f64,
    /// Reference area, chord, span and moment reference point.
    pub reference: Reference,
    /// Profile drag coefficient added to the whole configuration.
    pub cdp: f64,
    /// The lifting surfaces, mirrored where the file duplicates them.
    pub surfaces: Vec<LiftingSurface>,
}

impl AvlGeometry {
    /// Reads a file; `AFILE` paths are taken relative to the file's folder.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| GeometryError::Io { path: path.display().to_string(), message: e.to_string() })?;
        Self::parse(&text, path.parent())
    }

    /// The file's vortex lattice in AVL's placement ([`VortexPlacement::Avl`]).
    pub fn lattice(&self) -> Result<Lattice> {
        Lattice::with_placement(&self.surfaces, VortexPlacement::Avl)
    }

    /// Parses the text of a file; `AFILE` paths are taken relative to `folder` when given.
    pub fn parse(text: &str, folder: Option<&Path>) -> Result<Self> {
        Parser { lines: logical_lines(text), at: 0, folder }.geometry()
    }
}

/// The `name = value` pairs of an AVL results print (the `FT` and `ST` listings), in the order
/// printed, with the names of the controls of its control-derivative columns (`d1`, `d2`, …) in
/// order. AVL prints control derivatives per degree; the values are returned as printed.
pub fn read_avl_print(text: &str) -> (Vec<(String, f64)>, Vec<String>) {
    let words: Vec<&str> = text.split_whitespace().collect();
    let values = words
        .windows(3)
        .filter(|w| w[1] == "=")
        .filter_map(|w| w[2].parse::<f64>().ok().map(|v| (w[0].to_string(), v)))
        .collect();
    // A control column's heading is its name followed by `d<k>` alone on a line.
    let controls = text
        .lines()
        .filter_map(|l| match l.split_whitespace().collect::<Vec<_>>()[..] {
            [name, d] if d.starts_with('d') && d[1..].parse::<usize>().is_ok() => Some(name.to_string()),
            _ => None,
        })
        .collect();
    (values, controls)
}

/// Non-blank lines with comments removed, with their 1-based line numbers.
fn logical_lines(text: &str) -> Vec<(usize, String)> {
    text.lines()
        .enumerate()
        .filter_map(|(i, line)| {
            let cut = line.find(['#', '!']).unwrap_or(line.len());
            let kept = line[..cut].trim();
            (!kept.is_empty()).then(|| (i + 1, kept.to_string()))
        })
        .collect()
}

fn error(line: usize, message: impl Into<String>) -> GeometryError {
    GeometryError::Avl { line, message: message.into() }
}

fn keyword(line: &str) -> Option<String> {
    let word = line.split_whitespace().next()?;
    if word.chars().next()?.is_ascii_alphabetic() {
        Some(word.chars().take(4).collect::<String>().to_ascii_uppercase())
    } else {
        None
    }
}

struct Parser<'a> {
    lines: Vec<(usize, String)>,
    at: usize,
    folder: Option<&'a Path>,
}

/// A surface as read, before its sections become a wing.
struct SurfaceBlock {
    line: usize,
    name: String,
    chordwise: usize,
    chord_spacing: Spacing,
    spanwise: Option<(usize, Spacing)>,
    component: usize,
    duplicate: bool,
    scale: Vector3<f64>,
    translate: Vector3<f64>,
    angle: f64,
    wake: bool,
    sections: Vec<(Section, Option<(usize, Spacing)>)>,
    /// The line of each section.
    section_lines: Vec<usize>,
}

impl Parser<'_> {
    fn next_line(&mut self, what: &str) -> Result<(usize, String)> {
        let last = self.lines.last().map_or(1, |l| l.0);
        let line = self
            .lines
            .get(self.at)
            .cloned()
            .ok_or_else(|| error(last, format!("file ends where {what} was expected")))?;
        self.at += 1;
        Ok(line)
    }

    fn numbers(&mut self, what: &str, min: usize) -> Result<(usize, Vec<f64>)> {
        let (line, text) = self.next_line(what)?;
        let values = parse_numbers(line, &text, what, min)?;
        Ok((line, values))
    }

    fn geometry(mut self) -> Result<AvlGeometry> {
        let (_, title) = self.next_line("the title")?;
        let (_, mach) = self.numbers("Mach", 1)?;
        let (line, sym) = self.numbers("IYsym IZsym Zsym", 3)?;
        if sym[1] != 0.0 {
            return Err(error(line, "ground or free-surface images (IZsym ≠ 0) are not supported"));
        }
        if sym[0] < 0.0 {
            return Err(error(line, "antisymmetric flow about y = 0 (IYsym = −1) is not supported"));
        }
        let mirror_all = sym[0] > 0.0;
        let (_, r) = self.numbers("Sref Cref Bref", 3)?;
        let (_, p) = self.numbers("Xref Yref Zref", 3)?;
        let mut cdp = 0.0;
        if let Some((line, text)) = self.lines.get(self.at).cloned() {
            if keyword(&text).is_none() {
                cdp = parse_numbers(line, &text, "CDp", 1)?[0];
                self.at += 1;
            }
        }
        let reference = Reference { area: r[0], chord: r[1], span: r[2], point: Vector3::new(p[0], p[1], p[2]) };
        let mut surfaces = Vec::new();
        while self.at < self.lines.len() {
            let (line, text) = self.next_line("a keyword")?;
            match keyword(&text).as_deref() {
                Some("SURF") => surfaces.push(self.surface(line, mirror_all, surfaces.len())?),
                Some("BODY") => self.skip_body()?,
                _ => return Err(error(line, format!("expected SURFACE or BODY, found {text:?}"))),
            }
        }
        if surfaces.is_empty() {
            return Err(error(self.lines.last().map_or(1, |l| l.0), "no SURFACE in the file"));
        }
        Ok(AvlGeometry { title, mach: mach[0], reference, cdp, surfaces })
    }

    fn skip_body(&mut self) -> Result<()> {
        while let Some((_, text)) = self.lines.get(self.at) {
            if matches!(keyword(text).as_deref(), Some("SURF" | "BODY")) {
                break;
            }
            self.at += 1;
        }
        Ok(())
    }

    fn surface(&mut self, line: usize, mirror_all: bool, index: usize) -> Result<LiftingSurface> {
        let (_, name) = self.next_line("the surface name")?;
        let (counts_line, counts) = self.numbers("Nchord Cspace [Nspan Sspace]", 2)?;
        let count = |v: f64| -> Result<usize> {
            if v.fract() == 0.0 && v >= 1.0 {
                Ok(v as usize)
            } else {
                Err(error(counts_line, format!("panel count {v} is not a positive whole number")))
            }
        };
        let mut block = SurfaceBlock {
            line,
            name,
            chordwise: count(counts[0])?,
            chord_spacing: spacing(counts_line, counts[1])?,
            spanwise: if counts.len() >= 4 {
                Some((count(counts[2])?, spacing(counts_line, counts[3])?))
            } else {
                None
            },
            component: index,
            duplicate: mirror_all,
            scale: Vector3::repeat(1.0),
            translate: Vector3::zeros(),
            angle: 0.0,
            wake: true,
            sections: Vec::new(),
            section_lines: Vec::new(),
        };
        while let Some((line, text)) = self.lines.get(self.at).cloned() {
            let Some(word) = keyword(&text) else {
                return Err(error(line, format!("expected a keyword, found {text:?}")));
            };
            if matches!(word.as_str(), "SURF" | "BODY") {
                break;
            }
            self.at += 1;
            match word.as_str() {
                "COMP" | "INDE" => block.component = self.numbers("the component index", 1)?.1[0] as usize,
                "YDUP" => {
                    let (value_line, y) = self.numbers("Ydupl", 1)?;
                    if y[0] != 0.0 {
                        return Err(error(value_line, "YDUPLICATE about a plane other than y = 0 is not supported"));
                    }
                    if mirror_all {
                        // IYsym = 1 already images every surface; duplicating it too would put
                        // each half on top of another.
                        return Err(error(
                            line,
                            format!(
                                "surface {:?} has YDUPLICATE in a file with IYsym = 1, which images it already",
                                block.name
                            ),
                        ));
                    }
                    block.duplicate = true;
                }
                "SCAL" => block.scale = vector(self.numbers("Xscale Yscale Zscale", 3)?.1),
                "TRAN" => block.translate = vector(self.numbers("dX dY dZ", 3)?.1),
                "ANGL" => block.angle = self.numbers("dAinc", 1)?.1[0].to_radians(),
                "NOWA" => block.wake = false,
                "NOAL" | "NOLO" => {}
                "CLAF" | "CDCL" => {
                    self.numbers("section polar data", 1)?;
                }
                "SECT" => self.section(&mut block)?,
                "NACA" | "AFIL" | "AIRF" | "CONT" | "DESI" => self.section_keyword(&word, line, &mut block)?,
                _ => return Err(error(line, format!("unknown keyword {text:?}"))),
            }
        }
        block.build()
    }

    /// A keyword that belongs to the last section: its airfoil (`NACA`, `AFILE`, `AIRFOIL`), a
    /// control, or a design variable.
    fn section_keyword(&mut self, word: &str, line: usize, block: &mut SurfaceBlock) -> Result<()> {
        let section = block.sections.last_mut().ok_or_else(|| error(line, format!("{word} before any SECTION")))?;
        match word {
            "NACA" => {
                let (l, code) = self.next_line("a NACA designation")?;
                section.0.airfoil = Naca4::parse(&code).map_err(|e| error(l, e.to_string()))?.into();
            }
            "AFIL" => {
                let (l, file) = self.next_line("an airfoil file name")?;
                let path = self.folder.map_or_else(|| Path::new(&file).to_path_buf(), |f| f.join(&file));
                let text = std::fs::read_to_string(&path).map_err(|e| error(l, format!("{}: {e}", path.display())))?;
                let airfoil = CoordinateAirfoil::parse_dat(&text).map_err(|e| error(l, e.to_string()))?;
                section.0.airfoil = Airfoil::Coordinates(airfoil);
            }
            "AIRF" => {
                let mut coordinates = vec![format!("{} inline", block.name)];
                while let Some((_, t)) = self.lines.get(self.at) {
                    if keyword(t).is_some() {
                        break;
                    }
                    coordinates.push(t.clone());
                    self.at += 1;
                }
                let airfoil =
                    CoordinateAirfoil::parse_dat(&coordinates.join("\n")).map_err(|e| error(line, e.to_string()))?;
                section.0.airfoil = Airfoil::Coordinates(airfoil);
            }
            "CONT" => {
                let (l, text) = self.next_line("name gain Xhinge XYZhvec SgnDup")?;
                let mut words = text.split_whitespace();
                let name = words.next().unwrap_or_default().to_string();
                let rest: Vec<&str> = words.collect();
                let v = parse_numbers(l, &rest.join(" "), "gain Xhinge XYZhvec SgnDup", 6)?;
                let axis = Vector3::new(v[2], v[3], v[4]);
                section.0.controls.push(SectionControl {
                    name,
                    gain: v[0],
                    hinge: v[1],
                    axis: (axis.norm() > 0.0).then_some(axis),
                    duplicate_sign: v[5],
                });
            }
            _ => {}
        }
        Ok(())
    }

    fn section(&mut self, block: &mut SurfaceBlock) -> Result<()> {
        let (line, v) = self.numbers("Xle Yle Zle Chord Ainc [Nspan Sspace]", 5)?;
        let le = Vector3::new(v[0], v[1], v[2]).component_mul(&block.scale) + block.translate;
        let chord = v[3] * block.scale.x;
        let twist = v[4].to_radians() + block.angle;
        let section = Section::new(le, chord, twist, Airfoil::default()).map_err(|e| error(line, e.to_string()))?;
        let spanwise = if v.len() >= 7 { Some((v[5].max(1.0) as usize, spacing(line, v[6])?)) } else { None };
        block.sections.push((section, spanwise));
        block.section_lines.push(line);
        Ok(())
    }
}

impl SurfaceBlock {
    fn build(self) -> Result<LiftingSurface> {
        let line = self.line;
        let spanwise = match self.spanwise {
            Some((count, spacing)) => Spanwise::Total { count, spacing },
            None => {
                let counts = self.sections[..self.sections.len().saturating_sub(1)]
                    .iter()
                    .map(|(_, s)| {
                        s.ok_or_else(|| {
                            error(
                                line,
                                format!("surface {:?} gives Nspan neither for itself nor for every section", self.name),
                            )
                        })
                    })
                    .collect::<Result<Vec<_>>>()?;
                Spanwise::PerSegment(counts)
            }
        };
        let sections: Vec<Section> = self.sections.into_iter().map(|(s, _)| s).collect();
        let layout = if self.duplicate { Layout::Mirrored } else { Layout::Single };
        if self.duplicate && sections.iter().any(|s| s.leading_edge.y < -1e-12) {
            return Err(error(line, format!("duplicated surface {:?} has sections at y < 0", self.name)));
        }
        let wing = Wing::new(&self.name, sections, layout).map_err(|e| {
            // A fault at a section is reported on its own line.
            let at = match &e {
                GeometryError::SectionsOutOfOrder { section, .. }
                | GeometryError::CoincidentSections { second: section, .. } => {
                    self.section_lines.get(*section).copied()
                }
                _ => None,
            };
            error(at.unwrap_or(line), e.to_string())
        })?;
        Ok(LiftingSurface {
            wing,
            chordwise: self.chordwise,
            chord_spacing: self.chord_spacing,
            spanwise,
            wake: self.wake,
            component: self.component,
        })
    }
}

/// AVL's spacing parameter read on `line`.
fn spacing(line: usize, parameter: f64) -> Result<Spacing> {
    Spacing::from_avl(parameter).map_err(|e| error(line, e.to_string()))
}

fn vector(v: Vec<f64>) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}

fn parse_numbers(line: usize, text: &str, what: &str, min: usize) -> Result<Vec<f64>> {
    let values: Vec<f64> = text
        .split_whitespace()
        .map(|w| w.parse::<f64>().map_err(|_| error(line, format!("expected numbers ({what}), found {w:?}"))))
        .collect::<Result<_>>()?;
    if values.len() < min {
        return Err(error(line, format!("expected {min} numbers ({what}), found {}", values.len())));
    }
    if let Some(v) = values.iter().find(|v| !v.is_finite()) {
        return Err(error(line, format!("non-finite number {v} ({what})")));
    }
    Ok(values)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const PLANE: &str = "Test plane\n#Mach\n0.0\n0 0 0.0\n4.0 1.0 4.0 ! Sref Cref Bref\n0.25 0 0\n0.01\n\
SURFACE\nWing\n8 1.0 12 -2.0\nYDUPLICATE\n0.0\nANGLE\n2.0\nSECTION\n0 0 0 1 0\nNACA\n2412\n\
CONTROL\naileron 1.0 0.75 0 0 0 -1\nSECTION\n0 2 0 1 0\nNACA\n2412\nCONTROL\naileron 1.0 0.75 0 0 0 -1\n\
BODY\nFuse\n12 1.0\nBFIL\nfuse.dat\n\
SURFACE\nFin\n4 1.0\nSECTION\n3 0 0 0.5 0 3 1.0\nSECTION\n3.2 0 0.8 0.4 0 \n";

    #[test]
    fn reads_header_surfaces_and_controls() {
        let g = AvlGeometry::parse(PLANE, None).unwrap();
        assert_eq!(g.title, "Test plane");
        assert_relative_eq!(g.reference.area, 4.0);
        assert_relative_eq!(g.reference.point.x, 0.25);
        assert_relative_eq!(g.cdp, 0.01);
        assert_eq!(g.surfaces.len(), 2);
        let wing = &g.surfaces[0];
        assert!(wing.wing.is_mirrored());
        assert_relative_eq!(wing.wing.sections()[0].twist, 2f64.to_radians());
        assert_eq!(wing.wing.sections()[1].controls[0].name, "aileron");
        assert_eq!(wing.spanwise, Spanwise::Total { count: 12, spacing: Spacing::HalfSine });
        let fin = &g.surfaces[1];
        assert!(!fin.wing.is_mirrored());
        assert_eq!(fin.spanwise, Spanwise::PerSegment(vec![(3, Spacing::Cosine)]));
        let lattice = crate::lattice::Lattice::new(&g.surfaces).unwrap();
        assert_eq!(lattice.len(), 8 * 24 + 4 * 3);
        assert_eq!(lattice.controls[0].panels.len(), 2 * 12 * 3);
    }

    #[test]
    fn errors_name_the_line() {
        let broken = PLANE.replace("0 2 0 1 0", "0 2 zero 1 0");
        match AvlGeometry::parse(&broken, None) {
            Err(GeometryError::Avl { line, .. }) => assert_eq!(line, 22),
            other => panic!("{other:?}"),
        }
        let unknown = PLANE.replace("NOWAKE", "").replace("ANGLE\n2.0", "FROBNICATE");
        assert!(matches!(AvlGeometry::parse(&unknown, None), Err(GeometryError::Avl { line: 13, .. })));
        assert!(AvlGeometry::parse("title\n0\n", None).is_err());
        assert!(AvlGeometry::parse(&PLANE.replace("0 0 0.0\n4.0", "0 1 0.0\n4.0"), None).is_err());
        // IYsym = 1 with a YDUPLICATE surface: refused, naming the surface and the line.
        match AvlGeometry::parse(&PLANE.replace("0 0 0.0\n4.0", "1 0 0.0\n4.0"), None) {
            Err(GeometryError::Avl { line: 11, message }) => assert!(message.contains("\"Wing\""), "{message}"),
            other => panic!("{other:?}"),
        }
    }

    /// Sections out of spanwise order (a third section back between the first two) are refused on
    /// the line of the section where the surface turns back, naming the surface; AVL gives NaN.
    #[test]
    fn sections_out_of_spanwise_order_are_refused() {
        let text = PLANE.replace(
            "CONTROL\naileron 1.0 0.75 0 0 0 -1\nBODY",
            "CONTROL\naileron 1.0 0.75 0 0 0 -1\nSECTION\n0 1 0 1 0\nBODY",
        );
        match AvlGeometry::parse(&text, None) {
            Err(GeometryError::Avl { line: 22, message }) => {
                assert!(message.contains("\"Wing\"") && message.contains("out of spanwise order"), "{message}")
            }
            other => panic!("{other:?}"),
        }
        // A section at its neighbour's spanwise station (zero-width strips, a non-finite Trefftz
        // plane) is refused on its own line.
        let same = PLANE.replace("SECTION\n0 2 0 1 0", "SECTION\n0.5 0 0 1 0");
        match AvlGeometry::parse(&same, None) {
            Err(GeometryError::Avl { line: 22, message }) => {
                assert!(message.contains("same spanwise station"), "{message}")
            }
            other => panic!("{other:?}"),
        }
        // The same sections in order are a wing.
        let ordered = text.replace("SECTION\n0 2 0 1 0", "SECTION\n0 0.5 0 1 0");
        assert!(AvlGeometry::parse(&ordered, None).is_ok());
    }
}
