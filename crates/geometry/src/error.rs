//! The error type of the geometry crate.

use thiserror::Error;

/// Everything that can go wrong while describing, building or panelling a geometry.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum GeometryError {
    /// A NACA designation did not have four digits after an optional `NACA` prefix.
    #[error("NACA designation {code:?} must have 4 digits, found {found}")]
    NacaLength {
        /// The text given.
        code: String,
        /// How many characters remained after the prefix.
        found: usize,
    },
    /// A NACA designation held a character that is not a digit.
    #[error("NACA designation {code:?} holds the non-digit {character:?}")]
    NacaNonDigit {
        /// The text given.
        code: String,
        /// The offending character.
        character: char,
    },
    /// Camber was given without the chordwise location of its maximum.
    #[error("camber {camber} given without the location of maximum camber")]
    CamberWithoutLocation {
        /// The maximum camber as a fraction of the chord.
        camber: f64,
    },
    /// A section of zero thickness was asked to make a closed surface.
    #[error("section {name:?} has zero thickness, so it cannot make a closed surface")]
    ZeroThickness {
        /// The section's name.
        name: String,
    },
    /// An aircraft definition with a field that is missing, malformed or out of range.
    #[error("aircraft definition, {field}: {reason}")]
    Definition {
        /// The field (a path such as `surfaces[0].shape.span`, or a file position).
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// A parameter was outside its valid range (or not finite).
    #[error("{name} = {value} is outside its valid range ({valid})")]
    OutOfRange {
        /// The parameter's name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The valid range, in words.
        valid: &'static str,
    },
    /// A count (of points, panels, sections) was too small.
    #[error("{name} must be at least {min}, found {found}")]
    TooFew {
        /// What was counted.
        name: &'static str,
        /// The smallest acceptable count.
        min: usize,
        /// The count given.
        found: usize,
    },
    /// Airfoil coordinates could not be understood.
    #[error("airfoil coordinates, line {line}: {message}")]
    Coordinates {
        /// The 1-based line number in the coordinate text.
        line: usize,
        /// What was wrong.
        message: String,
    },
    /// A panel has (nearly) zero area or coincident corners.
    #[error("panel {panel} of surface {surface:?} is degenerate (area {area:e})")]
    DegeneratePanel {
        /// The surface's name.
        surface: String,
        /// The panel's index within the surface.
        panel: usize,
        /// Its area.
        area: f64,
    },
    /// A panel's corners cross over each other.
    #[error("panel {panel} of surface {surface:?} is self-intersecting")]
    SelfIntersectingPanel {
        /// The surface's name.
        surface: String,
        /// The panel's index within the surface.
        panel: usize,
    },
    /// A section of a mirrored wing reaches across the plane of symmetry into its mirror image
    /// (its twist turns its chord line through y = 0).
    #[error("section {section} of {surface:?} crosses the plane of symmetry (its chord line reaches y = {y})")]
    CrossesSymmetryPlane {
        /// The surface's name.
        surface: String,
        /// The section's index.
        section: usize,
        /// The most negative y its chord line reaches, m.
        y: f64,
    },
    /// A wing's sections are out of spanwise order: the surface turns back on itself at a section
    /// (its segments either side point more than 90° apart in the y–z plane).
    #[error("section {section} of {surface:?} turns the surface back on itself (sections out of spanwise order: its segments either side point more than 90° apart in y–z)")]
    SectionsOutOfOrder {
        /// The surface's name.
        surface: String,
        /// The index, as given, of the section where it turns back.
        section: usize,
    },
    /// Two consecutive sections of a wing coincide in the spanwise plane.
    #[error("sections {first} and {second} of {surface:?} are at the same spanwise station")]
    CoincidentSections {
        /// The surface's name.
        surface: String,
        /// The first section's index.
        first: usize,
        /// The second section's index.
        second: usize,
    },
    /// A surface's total spanwise count is too small for AVL's placement to put a strip edge on
    /// every interior section.
    #[error("surface {surface:?}: {count} strips cannot put a strip edge on section {section} and its neighbours; give more strips or a count per section")]
    SpanwiseNodes {
        /// The surface's name.
        surface: String,
        /// The section (1-based from the root) that shares its nearest strip edge with another.
        section: usize,
        /// The strips asked for.
        count: usize,
    },
    /// The surfaces ask for more panels than the library builds.
    #[error("the surfaces ask for {count} panels, more than the {max} this library builds")]
    TooManyPanels {
        /// Panels asked for.
        count: usize,
        /// The most built.
        max: usize,
    },
    /// An AVL geometry file could not be read.
    #[error("AVL file, line {line}: {message}")]
    Avl {
        /// The 1-based line number.
        line: usize,
        /// What was wrong.
        message: String,
    },
    /// An AVL mass file could not be read.
    #[error("AVL mass file, line {line}: {message}")]
    AvlMass {
        /// The 1-based line number (0 for the file as a whole).
        line: usize,
        /// What was wrong.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{path}: {message}")]
    Io {
        /// The file's path.
        path: String,
        /// The operating system's message.
        message: String,
    },
}

/// The result type of the geometry crate.
pub type Result<T, E = GeometryError> = std::result::Result<T, E>;

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(GeometryError::OutOfRange { name, value, valid: "finite and > 0" })
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(GeometryError::OutOfRange { name, value, valid: "finite" })
    }
}

/// Checks that an angle is finite and strictly inside (−90°, 90°).
pub(crate) fn angle_below_right(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value.abs() < std::f64::consts::FRAC_PI_2 - 1e-9 {
        Ok(value)
    } else {
        Err(GeometryError::OutOfRange { name, value, valid: "finite, |angle| < 90°" })
    }
}
