//! Reading AVL geometry files (`.avl`) as AVL's own reader (`ainput.f`) reads them.
//!
//! The header (title; Mach; `IYsym IZsym Zsym`; `Sref Cref Bref`; `Xref Yref Zref`; optional `CDp`)
//! is followed by `SURFACE` blocks with `Nchord Cspace [Nspan Sspace]` and the keywords
//! `COMPONENT`/`INDEX`, `YDUPLICATE`, `SCALE`, `TRANSLATE`, `ANGLE`, `NOWAKE`, `NOALBE`, `NOLOAD`,
//! and `SECTION`s with `Xle Yle Zle Chord Ainc [Nspan Sspace]`, `NACA`, `AFILE` (a quoted name
//! too), `AIRFOIL`, `CONTROL` (missing fields at AVL's defaults), `DESIGN`, `CLAF` and `CDCL`.
//! Keywords are recognised by their first four letters. As in AVL: a line starting with `!` or
//! `#` is a comment and `!` ends a line; numbers are separated by blanks or commas, and a line read
//! for a fixed count of numbers may carry words after them (`0.0   Mach`); a keyword AVL does not
//! know, or one out of place, is skipped with a warning ([`AvlGeometry::warnings`]); `CLAF` outside
//! (0, 2) is set to 1 with a warning. `NOLOAD` and `NOALBE` set the surface's
//! [`LiftingSurface::load`] and [`LiftingSurface::freestream_angles`], `CLAF` its sections'
//! [`Section::claf`]; `CDCL` and `DESIGN` are kept ([`AvlSurfaceOptions`]); `BODY` blocks become
//! slender bodies from their `BFILE` shapes ([`AvlGeometry::bodies`]). Angles in the file are degrees and are converted to
//! radians here; lengths keep the file's unit.

use crate::airfoil::{Airfoil, CoordinateAirfoil};
use crate::body::{BodyShape, SlenderBody};
use crate::error::{GeometryError, Result};
use crate::lattice::{Lattice, VortexPlacement};
use crate::naca::Naca4;
use crate::polar::{Cdcl, SectionPolar};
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
    /// Mach number: the default of a case (AVL 3.32's own `OPER` starts at 0 whatever the file
    /// says; its run cases and later versions take it), applied by the lattice's Prandtl–Glauert
    /// correction.
    pub mach: f64,
    /// Reference area, chord, span and moment reference point.
    pub reference: Reference,
    /// Profile drag coefficient added to the whole configuration.
    pub cdp: f64,
    /// `IYsym = 1`: the file gives one half of a configuration symmetric about y = 0 (its surfaces
    /// are imaged here; AVL solves the half, so its lateral results are zero).
    pub y_symmetric: bool,
    /// The lifting surfaces, mirrored where the file duplicates them.
    pub surfaces: Vec<LiftingSurface>,
    /// What the file says of each surface beyond its geometry, in the order of `surfaces`.
    pub surface_options: Vec<AvlSurfaceOptions>,
    /// The file's bodies (`BODY` with its `BFILE` shape), as source lines in AVL's placement
    /// ([`SlenderBody::from_avl_shape`]), with their images where the file duplicates them
    /// (`YDUPLICATE`, or `IYsym = 1`).
    pub bodies: Vec<SlenderBody>,
    /// Lines AVL would also skip or correct, with why (an unknown keyword, a misplaced one, a
    /// `CLAF` outside (0, 2)): the reader returns them, a program prints them.
    pub warnings: Vec<AvlWarning>,
}

/// A surface's settings from an AVL file beyond its shape.
#[derive(Debug, Clone, PartialEq)]
pub struct AvlSurfaceOptions {
    /// `NOLOAD` clears it: the surface's forces stay out of the totals.
    pub load: bool,
    /// `NOALBE` clears it: the surface does not see the freestream's α, β and the body rates.
    pub freestream_angles: bool,
    /// Each section's lift-slope factor (`CLAF`, 1 by default).
    pub claf: Vec<f64>,
    /// Each section's typed polar (`CDCL`: CL, CD at negative stall, minimum drag and positive
    /// stall), where given.
    pub cdcl: Vec<Option<[f64; 6]>>,
    /// Each section's design variables (`DESIGN`: name and gain); at their default (zero) they
    /// change nothing.
    pub designs: Vec<Vec<(String, f64)>>,
}

impl AvlSurfaceOptions {
    /// Whether every setting is AVL's default (nothing beyond the shape changes AVL's answer).
    pub fn is_default(&self) -> bool {
        self.load
            && self.freestream_angles
            && self.claf.iter().all(|c| (c - 1.0).abs() < 1e-12)
            && self.cdcl.iter().all(Option::is_none)
    }
}

/// A line of an AVL file that was skipped or corrected, as AVL does, with the reason.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AvlWarning {
    /// The 1-based line.
    pub line: usize,
    /// What was done and why.
    pub message: String,
}

impl std::fmt::Display for AvlWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "line {}: {}", self.line, self.message)
    }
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
        Parser { lines: logical_lines(text), at: 0, folder, warnings: Vec::new(), airfoils: Default::default() }
            .geometry()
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

/// The lines AVL reads, with their 1-based numbers: as AVL's `RDLINE`, a line whose first character
/// is `!` or `#` is a comment, a blank line is skipped, and a `!` ends a line.
fn logical_lines(text: &str) -> Vec<(usize, String)> {
    text.lines()
        .enumerate()
        .filter(|(_, line)| !line.starts_with(['!', '#']))
        .filter_map(|(i, line)| {
            let kept = line[..line.find('!').unwrap_or(line.len())].trim();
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
    /// The airfoil files read so far, by path and chord range (a file read once per parse).
    airfoils: std::collections::HashMap<(std::path::PathBuf, String), CoordinateAirfoil>,
    warnings: Vec<AvlWarning>,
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
    options: AvlSurfaceOptions,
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

    /// The next line's first `n` numbers, as Fortran's list-directed read takes them (AVL's
    /// `READ (LINE,*)`): blanks or commas between them, anything after them ignored.
    fn list(&mut self, what: &str, n: usize) -> Result<(usize, Vec<f64>)> {
        let (line, text) = self.next_line(what)?;
        Ok((line, list_numbers(line, &text, what, n)?))
    }

    /// The next line's numbers as AVL's `GETFLT` takes them: every item up to `most` must be a
    /// number, and at least `least` must be there.
    fn getflt(&mut self, what: &str, most: usize, least: usize) -> Result<(usize, Vec<f64>)> {
        let (line, text) = self.next_line(what)?;
        Ok((line, getflt(line, &text, what, most, least)?))
    }

    fn warn(&mut self, line: usize, message: impl Into<String>) {
        self.warnings.push(AvlWarning { line, message: message.into() });
    }

    fn geometry(mut self) -> Result<AvlGeometry> {
        let (_, title) = self.next_line("the title")?;
        let (_, mach) = self.list("Mach", 1)?;
        let (line, sym) = self.list("IYsym IZsym Zsym", 3)?;
        if sym[1] != 0.0 {
            return Err(error(line, "ground or free-surface images (IZsym ≠ 0) are not supported"));
        }
        if sym[0] < 0.0 {
            return Err(error(line, "antisymmetric flow about y = 0 (IYsym = −1) is not supported"));
        }
        let mirror_all = sym[0] > 0.0;
        let (_, r) = self.list("Sref Cref Bref", 3)?;
        // AVL takes a non-positive reference quantity as 1.
        let r: Vec<f64> = r.into_iter().map(|v| if v > 0.0 { v } else { 1.0 }).collect();
        let (_, p) = self.list("Xref Yref Zref", 3)?;
        // The profile drag line is optional: a line that is not a number is the first keyword.
        let mut cdp = 0.0;
        if let Some((line, text)) = self.lines.get(self.at).cloned() {
            if let Ok(v) = list_numbers(line, &text, "CDp", 1) {
                cdp = v[0];
                self.at += 1;
            }
        }
        let reference = Reference { area: r[0], chord: r[1], span: r[2], point: Vector3::new(p[0], p[1], p[2]) };
        let (mut surfaces, mut surface_options, mut bodies) = (Vec::new(), Vec::new(), Vec::new());
        let mut body_lines = Vec::new();
        while self.at < self.lines.len() {
            let (line, text) = self.next_line("a keyword")?;
            match keyword(&text).as_deref() {
                Some("SURF") => {
                    let (surface, options) = self.surface(line, mirror_all, surfaces.len())?;
                    surfaces.push(surface);
                    surface_options.push(options);
                }
                Some("BODY") => {
                    let new = self.body(line, mirror_all)?;
                    body_lines.extend(std::iter::repeat_n(line, new.len()));
                    bodies.extend(new);
                }
                Some("EOF") => break,
                _ => self.warn(line, format!("ignored (no surface or body is open): {text:?}")),
            }
        }
        if surfaces.is_empty() && bodies.is_empty() {
            return Err(error(self.lines.last().map_or(1, |l| l.0), "no SURFACE or BODY in the file"));
        }
        // A body wholly inside a surface's planform (within its radius of the surface's plane)
        // puts the surface's control points inside its source line's core.
        for surface in surfaces.iter().filter(|_| !bodies.is_empty()) {
            let Ok(lattice) = Lattice::with_placement(std::slice::from_ref(surface), VortexPlacement::Avl) else {
                continue;
            };
            for (body, line) in bodies.iter().zip(&body_lines) {
                if body.lies_within(&lattice) {
                    self.warn(
                        *line,
                        format!(
                            "BODY {:?} lies inside surface {:?}: the surface's lattice passes through it, and its answers there are not a body's",
                            body.name, surface.wing.name
                        ),
                    );
                }
            }
        }
        let warnings = self.warnings;
        Ok(AvlGeometry {
            title,
            mach: mach[0],
            reference,
            cdp,
            y_symmetric: mirror_all,
            surfaces,
            surface_options,
            bodies,
            warnings,
        })
    }

    /// A `BODY` block: its name, `Nbody Bspace`, and `YDUPLICATE`, `SCALE`, `TRANSLATE` and
    /// `BFILE` (the shape, which AVL requires); `BSEC` and `ANGLE`, which AVL 3.32 reads and does
    /// not use, are skipped with a warning. The body and, where duplicated, its image.
    fn body(&mut self, line: usize, mirror_all: bool) -> Result<Vec<SlenderBody>> {
        let (_, name) = self.next_line("the body name")?;
        let (counts_line, counts) = self.list("Nbody Bspace", 2)?;
        let count = (counts[0] + 0.001).floor();
        if !(2.0..1e5).contains(&count) {
            return Err(error(counts_line, format!("Nbody {} must be a whole number of at least 2", counts[0])));
        }
        let (mut scale, mut translate, mut duplicate, mut shape) =
            (Vector3::repeat(1.0), Vector3::zeros(), false, None);
        while let Some((at, text)) = self.lines.get(self.at).cloned() {
            let word = keyword(&text);
            if matches!(word.as_deref(), Some("SURF" | "BODY" | "EOF")) {
                break;
            }
            self.at += 1;
            match word.as_deref() {
                Some("YDUP") => {
                    let (value_line, y) = self.list("Ydupl", 1)?;
                    if y[0] != 0.0 {
                        return Err(error(value_line, "YDUPLICATE about a plane other than y = 0 is not supported"));
                    }
                    duplicate = true;
                }
                Some("SCAL") => scale = vector(self.list("Xscale Yscale Zscale", 3)?.1),
                Some("TRAN") => translate = vector(self.list("dX dY dZ", 3)?.1),
                Some("BFIL") => {
                    let (l, rest) = self.next_line("a body shape file name")?;
                    let (file, range) = file_name(l, &rest)?;
                    if !range.is_empty() {
                        self.warn(
                            l,
                            "the X1 X2 range after a BFILE name is not used (AVL 3.32 does not use it either)",
                        );
                    }
                    let path = self.folder.map_or_else(|| Path::new(&file).to_path_buf(), |f| f.join(&file));
                    let text =
                        std::fs::read_to_string(&path).map_err(|e| error(l, format!("{}: {e}", path.display())))?;
                    shape = Some(BodyShape::parse(&text).map_err(|e| error(l, format!("{}: {e}", path.display())))?);
                }
                Some(w @ ("BSEC" | "ANGL")) => {
                    let _ = self.next_line("the keyword's data")?;
                    self.warn(at, format!("{w}… on a body is not used, as AVL 3.32 does not use it: skipped"));
                }
                _ => self.warn(at, format!("ignored (not a keyword AVL knows in a body): {text:?}")),
            }
        }
        let shape = shape.ok_or_else(|| {
            error(line, format!("BODY {name:?} has no BFILE: AVL takes a body's shape from a BFILE only"))
        })?;
        let body = SlenderBody::from_avl_shape(&name, &shape, count as usize, counts[1], scale, translate)
            .map_err(|e| error(counts_line, e.to_string()))?;
        let mut bodies = vec![body];
        if duplicate || mirror_all {
            let image = bodies[0].mirrored(if duplicate { "(YDUP)" } else { "(image)" });
            if bodies[0].nodes.iter().all(|p| p.y.abs() < 1e-9 * (1.0 + bodies[0].length())) {
                self.warn(
                    line,
                    format!("BODY {name:?} lies on y = 0 and is also imaged there: counted twice, as AVL counts it"),
                );
            }
            bodies.push(image);
        }
        Ok(bodies)
    }

    fn surface(&mut self, line: usize, mirror_all: bool, index: usize) -> Result<(LiftingSurface, AvlSurfaceOptions)> {
        let (_, name) = self.next_line("the surface name")?;
        let (counts_line, counts) = self.getflt("Nchord Cspace [Nspan Sspace]", 4, 2)?;
        // AVL takes the integer part (plus a thousandth for rounding).
        let count = |v: f64| -> Result<usize> {
            let n = (v + 0.001).floor();
            if (1.0..1e6).contains(&n) {
                Ok(n as usize)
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
            options: AvlSurfaceOptions {
                load: true,
                freestream_angles: true,
                claf: Vec::new(),
                cdcl: Vec::new(),
                designs: Vec::new(),
            },
        };
        while let Some((line, text)) = self.lines.get(self.at).cloned() {
            let word = keyword(&text);
            if matches!(word.as_deref(), Some("SURF" | "BODY" | "EOF")) {
                break;
            }
            self.at += 1;
            match word.as_deref() {
                Some("COMP" | "INDE") => block.component = self.list("the component index", 1)?.1[0] as usize,
                Some("YDUP") => self.duplicate(line, mirror_all, &mut block)?,
                Some("SCAL") => block.scale = vector(self.list("Xscale Yscale Zscale", 3)?.1),
                Some("TRAN") => block.translate = vector(self.list("dX dY dZ", 3)?.1),
                Some("ANGL") => block.angle = self.list("dAinc", 1)?.1[0].to_radians(),
                Some("NOWA") => block.wake = false,
                Some("NOAL") => block.options.freestream_angles = false,
                Some("NOLO") => block.options.load = false,
                Some("SECT") => self.section(&mut block)?,
                Some(w @ ("NACA" | "AFIL" | "AIRF" | "CONT" | "DESI" | "CLAF" | "CDCL")) => {
                    if block.sections.is_empty() {
                        self.warn(line, format!("ignored (before any SECTION): {text:?}"));
                    } else {
                        let w = w.to_string();
                        self.section_keyword(&w, line, &text, &mut block)?;
                    }
                }
                _ => self.warn(line, format!("ignored (not a keyword AVL knows here): {text:?}")),
            }
        }
        block.build()
    }

    /// `YDUPLICATE`: the surface and its image across y = 0.
    fn duplicate(&mut self, line: usize, mirror_all: bool, block: &mut SurfaceBlock) -> Result<()> {
        let (value_line, y) = self.list("Ydupl", 1)?;
        if y[0] != 0.0 {
            return Err(error(value_line, "YDUPLICATE about a plane other than y = 0 is not supported"));
        }
        if mirror_all {
            // IYsym = 1 already images every surface; duplicating it too would put each half
            // on top of another.
            return Err(error(
                line,
                format!("surface {:?} has YDUPLICATE in a file with IYsym = 1, which images it already", block.name),
            ));
        }
        block.duplicate = true;
        Ok(())
    }

    /// A keyword that belongs to the last section: its airfoil (`NACA`, `AFILE`, `AIRFOIL`), a
    /// control, a design variable, its lift-slope factor or its polar.
    fn section_keyword(&mut self, word: &str, line: usize, text: &str, block: &mut SurfaceBlock) -> Result<()> {
        let k = block.sections.len() - 1;
        match word {
            "NACA" => {
                let (l, code) = self.next_line("a NACA designation")?;
                let digits = code.split_whitespace().next().unwrap_or_default();
                block.sections[k].0.airfoil = Naca4::parse(digits).map_err(|e| error(l, e.to_string()))?.into();
            }
            "AFIL" => {
                let (l, rest) = self.next_line("an airfoil file name")?;
                let (file, range) = file_name(l, &rest)?;
                let path = self.folder.map_or_else(|| Path::new(&file).to_path_buf(), |f| f.join(&file));
                let key = (path.clone(), range.clone());
                let airfoil = match self.airfoils.get(&key) {
                    Some(a) => a.clone(),
                    None => {
                        let text =
                            std::fs::read_to_string(&path).map_err(|e| error(l, format!("{}: {e}", path.display())))?;
                        let mut airfoil = CoordinateAirfoil::parse_dat(&text).map_err(|e| error(l, e.to_string()))?;
                        // `X1 X2`: the camber of that chord range taken as the section's, as AVL takes it.
                        if !range.is_empty() {
                            let x = list_numbers(l, &range, "X1 X2", 2)?;
                            airfoil = airfoil.with_chord_range(x[0], x[1]).map_err(|e| error(l, e.to_string()))?;
                        }
                        self.airfoils.insert(key, airfoil.clone());
                        airfoil
                    }
                };
                block.sections[k].0.airfoil = Airfoil::Coordinates(airfoil);
            }
            "AIRF" => {
                // The coordinates follow, one pair a line, up to the next line that is not one.
                let mut coordinates = vec![format!("{} inline", block.name)];
                while let Some((l, t)) = self.lines.get(self.at) {
                    if getflt(*l, t, "x y", 2, 2).is_err() {
                        break;
                    }
                    coordinates.push(t.replace(',', " "));
                    self.at += 1;
                }
                let airfoil =
                    CoordinateAirfoil::parse_dat(&coordinates.join("\n")).map_err(|e| error(line, e.to_string()))?;
                block.sections[k].0.airfoil = Airfoil::Coordinates(airfoil);
            }
            "CONT" => {
                let (l, text) = self.next_line("name gain Xhinge XYZhvec SgnDup")?;
                let (name, rest) = text.split_once(char::is_whitespace).unwrap_or((&text, ""));
                // AVL's defaults for what is left off: gain 1, hinge at the leading edge, the
                // hinge line's own axis, SgnDup 1.
                let v = getflt(l, rest, "gain Xhinge XYZhvec SgnDup", 6, 0)?;
                let at = |i: usize, default: f64| v.get(i).copied().unwrap_or(default);
                let axis = if v.len() >= 5 { Vector3::new(v[2], v[3], v[4]) } else { Vector3::zeros() };
                block.sections[k].0.controls.push(SectionControl {
                    name: name.to_string(),
                    gain: at(0, 1.0),
                    hinge: at(1, 0.0),
                    axis: (axis.norm() > 0.0).then_some(axis),
                    duplicate_sign: at(5, 1.0),
                });
            }
            "DESI" => {
                let (l, text) = self.next_line("name weight")?;
                let (name, rest) = text.split_once(char::is_whitespace).unwrap_or((&text, ""));
                let gain = getflt(l, rest, "the design variable's weight", 1, 0)?.first().copied().unwrap_or(1.0);
                block.options.designs[k].push((name.to_string(), gain));
            }
            "CLAF" => {
                let (l, v) = self.list("the lift-slope factor", 1)?;
                block.options.claf[k] = if v[0] > 0.0 && v[0] < 2.0 {
                    v[0]
                } else {
                    self.warn(l, format!("CLAF {} is outside 0..2: set to 1, as AVL does", v[0]));
                    1.0
                };
            }
            "CDCL" => {
                let (l, v) = self.list("CL1 CD1 CL2 CD2 CL3 CD3", 6)?;
                let values = [v[0], v[1], v[2], v[3], v[4], v[5]];
                if Cdcl::from_points(values).is_none() {
                    return Err(error(l, "the three CDCL lift coefficients must differ"));
                }
                block.options.cdcl[k] = Some(values);
            }
            _ => self.warn(line, format!("ignored: {text:?}")),
        }
        Ok(())
    }

    fn section(&mut self, block: &mut SurfaceBlock) -> Result<()> {
        let (line, v) = self.getflt("Xle Yle Zle Chord Ainc [Nspan Sspace]", 7, 5)?;
        let le = Vector3::new(v[0], v[1], v[2]).component_mul(&block.scale) + block.translate;
        let chord = v[3] * block.scale.x;
        let twist = v[4].to_radians() + block.angle;
        let section = Section::new(le, chord, twist, Airfoil::default()).map_err(|e| error(line, e.to_string()))?;
        let spanwise =
            if v.len() >= 7 { Some(((v[5] + 0.001).floor().max(1.0) as usize, spacing(line, v[6])?)) } else { None };
        block.sections.push((section, spanwise));
        block.section_lines.push(line);
        block.options.claf.push(1.0);
        block.options.cdcl.push(None);
        block.options.designs.push(Vec::new());
        Ok(())
    }
}

impl SurfaceBlock {
    fn build(self) -> Result<(LiftingSurface, AvlSurfaceOptions)> {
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
        let sections: Vec<Section> = self
            .sections
            .into_iter()
            .zip(self.options.claf.iter().zip(&self.options.cdcl))
            .map(|((s, _), (claf, cdcl))| Section {
                claf: *claf,
                polar: cdcl.and_then(Cdcl::from_points).map(SectionPolar::Typed),
                ..s
            })
            .collect();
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
        let surface = LiftingSurface {
            wing,
            chordwise: self.chordwise,
            chord_spacing: self.chord_spacing,
            spanwise,
            wake: self.wake,
            component: self.component,
            load: self.options.load,
            freestream_angles: self.options.freestream_angles,
        };
        Ok((surface, self.options))
    }
}

/// AVL's spacing parameter read on `line`.
fn spacing(line: usize, parameter: f64) -> Result<Spacing> {
    Spacing::from_avl(parameter).map_err(|e| error(line, e.to_string()))
}

fn vector(v: Vec<f64>) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}

/// The items of a line of numbers: separated by blanks or commas, as Fortran reads them.
fn items(text: &str) -> impl Iterator<Item = &str> {
    text.split(|c: char| c.is_whitespace() || c == ',').filter(|w| !w.is_empty())
}

/// One number as Fortran writes it (a `d` or `D` exponent too); finite.
fn number(line: usize, word: &str, what: &str) -> Result<f64> {
    let v = word
        .replace(['d', 'D'], "e")
        .parse::<f64>()
        .map_err(|_| error(line, format!("expected numbers ({what}), found {word:?}")))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(error(line, format!("non-finite number {v} ({what})")))
    }
}

/// The first `n` numbers of `text`, as a Fortran list-directed read takes them; the rest of the
/// line (words, comments) is ignored.
fn list_numbers(line: usize, text: &str, what: &str, n: usize) -> Result<Vec<f64>> {
    let values = items(text).take(n).map(|w| number(line, w, what)).collect::<Result<Vec<f64>>>()?;
    if values.len() < n {
        return Err(error(line, format!("expected {n} numbers ({what}), found {}", values.len())));
    }
    Ok(values)
}

/// The numbers of `text` as AVL's `GETFLT` takes them: up to `most` items, each a number, and at
/// least `least` of them.
fn getflt(line: usize, text: &str, what: &str, most: usize, least: usize) -> Result<Vec<f64>> {
    let values = items(text).take(most).map(|w| number(line, w, what)).collect::<Result<Vec<f64>>>()?;
    if values.len() < least {
        return Err(error(line, format!("expected {least} numbers ({what}), found {}", values.len())));
    }
    Ok(values)
}

/// A file name as AVL reads it, in double quotes (spaces allowed) or the first word, and what
/// follows it on the line (an `X1 X2` range).
fn file_name(line: usize, text: &str) -> Result<(String, String)> {
    match text.strip_prefix('"') {
        Some(rest) => rest
            .split_once('"')
            .map(|(name, after)| (name.to_string(), after.trim().to_string()))
            .ok_or_else(|| error(line, format!("bad quotes in the file name {text:?}"))),
        None => {
            let (name, after) = text.split_once(char::is_whitespace).unwrap_or((text, ""));
            Ok((name.to_string(), after.trim().to_string()))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// A folder holding the test plane's body shape `fuse.dat` (a spindle), written once.
    fn pod_folder() -> &'static Path {
        static FOLDER: std::sync::OnceLock<std::path::PathBuf> = std::sync::OnceLock::new();
        FOLDER.get_or_init(|| {
            let folder = std::env::temp_dir().join(format!("morph_geometry_avl_{}", std::process::id()));
            std::fs::create_dir_all(&folder).unwrap();
            // Tail to nose over the top, then back along the bottom.
            let point = |i: i32| {
                let x = 2.0 * f64::from(i.abs()) / 20.0;
                format!("{x} {}\n", 0.2f64.copysign(f64::from(i)) * (std::f64::consts::PI * x / 2.0).sin())
            };
            let text: String = std::iter::once("pod\n".to_string()).chain((-20..=20).rev().map(point)).collect();
            std::fs::write(folder.join("fuse.dat"), text).unwrap();
            folder
        })
    }

    const PLANE: &str = "Test plane\n#Mach\n0.0\n0 0 0.0\n4.0 1.0 4.0 ! Sref Cref Bref\n0.25 0 0\n0.01\n\
SURFACE\nWing\n8 1.0 12 -2.0\nYDUPLICATE\n0.0\nANGLE\n2.0\nSECTION\n0 0 0 1 0\nNACA\n2412\n\
CONTROL\naileron 1.0 0.75 0 0 0 -1\nSECTION\n0 2 0 1 0\nNACA\n2412\nCONTROL\naileron 1.0 0.75 0 0 0 -1\n\
BODY\nFuse\n12 1.0\nBFIL\nfuse.dat\n\
SURFACE\nFin\n4 1.0\nSECTION\n3 0 0 0.5 0 3 1.0\nSECTION\n3.2 0 0.8 0.4 0 \n";

    #[test]
    fn reads_header_surfaces_and_controls() {
        let g = AvlGeometry::parse(PLANE, Some(pod_folder())).unwrap();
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
        match AvlGeometry::parse(&broken, Some(pod_folder())) {
            Err(GeometryError::Avl { line, .. }) => assert_eq!(line, 22),
            other => panic!("{other:?}"),
        }
        // A keyword AVL does not know is skipped with a warning naming its line, as AVL does.
        let unknown = PLANE.replace("NOWAKE", "").replace("ANGLE\n2.0", "FROBNICATE");
        let g = AvlGeometry::parse(&unknown, Some(pod_folder())).unwrap();
        assert_eq!(g.warnings.len(), 1, "{:?}", g.warnings);
        assert_eq!(g.warnings[0].line, 13);
        assert!(g.warnings[0].message.contains("FROBNICATE"));
        assert!(AvlGeometry::parse("title\n0\n", Some(pod_folder())).is_err());
        assert!(AvlGeometry::parse(&PLANE.replace("0 0 0.0\n4.0", "0 1 0.0\n4.0"), Some(pod_folder())).is_err());
        // IYsym = 1 with a YDUPLICATE surface: refused, naming the surface and the line.
        match AvlGeometry::parse(&PLANE.replace("0 0 0.0\n4.0", "1 0 0.0\n4.0"), Some(pod_folder())) {
            Err(GeometryError::Avl { line: 11, message }) => assert!(message.contains("\"Wing\""), "{message}"),
            other => panic!("{other:?}"),
        }
    }

    /// A body wholly inside a wing's planform is read with a warning naming its line; a body the
    /// wing only meets (the test plane's pod, longer than the chord) is not.
    #[test]
    fn a_body_inside_a_wing_is_named() {
        let plain = AvlGeometry::parse(PLANE, Some(pod_folder())).unwrap();
        assert!(plain.warnings.iter().all(|w| !w.message.contains("lies inside")), "{:?}", plain.warnings);
        let big = PLANE
            .replace("SECTION\n0 0 0 1 0", "SECTION\n-1 0 0 4 0")
            .replace("SECTION\n0 2 0 1 0", "SECTION\n-1 2 0 4 0");
        let g = AvlGeometry::parse(&big, Some(pod_folder())).unwrap();
        let w = g.warnings.iter().find(|w| w.message.contains("lies inside")).expect("a warning");
        assert_eq!(w.line, 27, "{w}");
        assert!(w.message.contains("\"Fuse\"") && w.message.contains("\"Wing\""), "{w}");
    }

    /// A missing body shape file, a body without one, a shape whose outlines cross, and too few
    /// nodes are refused on their lines.
    #[test]
    fn bad_bodies_name_the_line() {
        let missing = PLANE.replace("BFIL\nfuse.dat", "BFIL\nnowhere.dat");
        assert!(matches!(AvlGeometry::parse(&missing, Some(pod_folder())), Err(GeometryError::Avl { line: 31, .. })));
        let without = PLANE.replace("BFIL\nfuse.dat\n", "");
        match AvlGeometry::parse(&without, Some(pod_folder())) {
            Err(GeometryError::Avl { line: 27, message }) => assert!(message.contains("BFILE"), "{message}"),
            other => panic!("{other:?}"),
        }
        let folder = pod_folder().join("crossing");
        std::fs::create_dir_all(&folder).unwrap();
        std::fs::write(folder.join("fuse.dat"), "x\n1 -0.1\n0.5 -0.2\n0 0\n0.5 0.2\n1 0.1\n").unwrap();
        match AvlGeometry::parse(PLANE, Some(&folder)) {
            Err(GeometryError::Avl { line: 31, message }) => assert!(message.contains("cross"), "{message}"),
            other => panic!("{other:?}"),
        }
        let one = PLANE.replace("Fuse\n12 1.0", "Fuse\n1 1.0");
        assert!(matches!(AvlGeometry::parse(&one, Some(pod_folder())), Err(GeometryError::Avl { line: 29, .. })));
    }

    /// Sections out of spanwise order (a third section back between the first two) are refused on
    /// the line of the section where the surface turns back, naming the surface; AVL gives NaN.
    #[test]
    fn sections_out_of_spanwise_order_are_refused() {
        let text = PLANE.replace(
            "CONTROL\naileron 1.0 0.75 0 0 0 -1\nBODY",
            "CONTROL\naileron 1.0 0.75 0 0 0 -1\nSECTION\n0 1 0 1 0\nBODY",
        );
        match AvlGeometry::parse(&text, Some(pod_folder())) {
            Err(GeometryError::Avl { line: 22, message }) => {
                assert!(message.contains("\"Wing\"") && message.contains("out of spanwise order"), "{message}")
            }
            other => panic!("{other:?}"),
        }
        // A section at its neighbour's spanwise station (zero-width strips, a non-finite Trefftz
        // plane) is refused on its own line.
        let same = PLANE.replace("SECTION\n0 2 0 1 0", "SECTION\n0.5 0 0 1 0");
        match AvlGeometry::parse(&same, Some(pod_folder())) {
            Err(GeometryError::Avl { line: 22, message }) => {
                assert!(message.contains("same spanwise station"), "{message}")
            }
            other => panic!("{other:?}"),
        }
        // The same sections in order are a wing.
        let ordered = text.replace("SECTION\n0 2 0 1 0", "SECTION\n0 0.5 0 1 0");
        assert!(AvlGeometry::parse(&ordered, Some(pod_folder())).is_ok());
    }

    /// What AVL's readers accept: words after the numbers of a header line, commas between
    /// numbers, a `d` exponent, a `DESIGN` with its `name weight` line, a `CONTROL` with five
    /// numbers (SgnDup 1), `CLAF` kept (or reset to 1 outside 0..2 with a warning), `NOLOAD` and
    /// `NOALBE` kept, an `END` line skipped with a warning, a quoted file name.
    #[test]
    fn reads_what_avl_reads() {
        let text = PLANE
            .replace("#Mach\n0.0\n", "0.0     Mach\n")
            .replace("4.0 1.0 4.0 ! Sref Cref Bref", "4.0, 1.0, 4.0d0   Sref Cref Bref")
            .replace("ANGLE\n2.0", "ANGLE\n2.0\nNOLOAD\nNOALBE")
            .replace(
                "CONTROL\naileron 1.0 0.75 0 0 0 -1\nSECTION\n0 2 0 1 0",
                "CONTROL\naileron 1.0 0.75 0 0 0 -1\nDESIGN\ntwist1 0.5\nCLAF\n1.1\nSECTION\n0 2 0 1 0",
            )
            .replace(
                "CONTROL\naileron 1.0 0.75 0 0 0 -1\nBODY",
                "CONTROL\naileron 1.0 0.75 0 0 0\nCLAF\n3.0\nEND\nBODY",
            );
        let g = AvlGeometry::parse(&text, Some(pod_folder())).unwrap();
        assert_relative_eq!(g.reference.span, 4.0);
        let o = &g.surface_options[0];
        assert!(!o.load && !o.freestream_angles && !o.is_default());
        assert_eq!(o.claf, [1.1, 1.0]);
        assert_eq!(o.designs[0], [("twist1".to_string(), 0.5)]);
        assert_relative_eq!(g.surfaces[0].wing.sections()[1].controls[0].duplicate_sign, 1.0);
        assert_eq!(g.bodies.len(), 1);
        assert_eq!(g.bodies[0].name, "Fuse");
        assert_eq!(g.bodies[0].nodes.len(), 12);
        let lines: Vec<usize> = g.warnings.iter().map(|w| w.line).collect();
        assert_eq!(lines.len(), 2, "{:?}", g.warnings);
        assert!(g.warnings[0].message.contains("CLAF 3") && g.warnings[1].message.contains("END"), "{:?}", g.warnings);
        assert_eq!(file_name(1, "\"my foil.dat\" 0 1").unwrap(), ("my foil.dat".to_string(), "0 1".to_string()));
        assert!(file_name(1, "\"broken").is_err());
        // Too few numbers, or a word among the numbers AVL reads, is still an error on its line.
        let short = PLANE.replace("0.25 0 0\n", "0.25 zero 0\n");
        assert!(matches!(AvlGeometry::parse(&short, Some(pod_folder())), Err(GeometryError::Avl { line: 6, .. })));
    }
}
