//! The built-in default aircraft: the thesis's variable-sweep, variable-span MAV, read from its
//! embedded aircraft file ([`AircraftDefinition::thesis_mav`], `crates/geometry/data/thesis_mav.json`)
//! and flying the thesis's published SURFACES tables (its Tables 2.2–2.9).
//!
//! The thesis gives its geometry (wing area 3.5 ft², chord 1 ft, span 3.5 ft to 4.1 ft; T-tail),
//! its flight condition (about 60 ft/s at 200 ft) and its SURFACES tables, but not its mass,
//! inertia, zero-lift drag, zero-α pitching moment, lateral derivatives or thrust. The file's
//! values for those are:
//!
//! * **mass 2.0 kg**, the weight the wing carries at 60 ft/s and 200 ft with $C_L \approx 0.30$ (a
//!   mid-range MAV loading of 6.2 kg/m²): airframe (fuselage, tails, motor, electronics) 0.9 kg
//!   0.26 m behind the wing's root quarter chord; two wing halves of 0.2 kg that pivot there; two
//!   telescoping tip sections of 0.05 kg that slide out 0.3 ft along the pivoting spars; and a
//!   0.6 kg battery and servo tray 0.25 m ahead of the pivot that slides 0.3 m aft as the wing sweeps
//!   to 30°, as the thesis's slider rail does, to follow the neutral point. With the vortex-lattice
//!   neutral points this gives a static margin of about 10 % unswept and 15 % at 30° (the thesis
//!   keeps it "under or around 15 %");
//! * **inertia** from those components (the airframe's own that of a slender body 1 m long, the
//!   wing parts' those of thin plates);
//! * **$C_{D0} = 0.03$** (fuselage, tails and skin friction at a Reynolds number of about 3·10⁵);
//! * **$C_{m0} = 0.02$**, which trims the baseline with almost no elevator;
//! * the **lateral derivatives** of the baseline geometry's vortex lattice (example `avl_case` on
//!   the MAV's AVL description), constant over the morph space as the thesis's model has them;
//! * **thrust** 8 N static at full throttle, constant with airspeed.
//!
//! ```
//! use morph_dynamics_core::aero::Controls;
//! use morph_dynamics_core::aircraft::State;
//! use morph_dynamics_core::builtin;
//! use morph_dynamics_core::definition;
//! use morph_dynamics_core::schedule::Schedule;
//!
//! // The default aircraft extending its span from t = 11 s to t = 20 s.
//! let file = builtin::definition();
//! let morphing = definition::morphing(&file, &[("span", Schedule::ramp(0.0, 1.0, 11.0, 20.0)?)])?;
//! let aircraft = builtin::aircraft(morphing)?;
//! let mut x = State::zeros();
//! x[0] = file.cruise.speed;
//! x[11] = -file.cruise.altitude;
//! let dx = aircraft.derivative(15.0, &x, &Controls { throttle: 0.3, ..Controls::default() })?;
//! assert!(dx.iter().all(|v| v.is_finite()));
//! # Ok::<(), morph_dynamics_core::DynamicsError>(())
//! ```

use crate::aero::TableAero;
use crate::aircraft::Aircraft;
use crate::coefficient::{Coefficient, Load, Variable};
use crate::definition;
use crate::error::Result;
use crate::morph::Morphing;
use crate::schedule::Schedule;
use crate::table::CoefficientTables;
use morph_geometry::definition::AircraftDefinition;

/// The thesis's SURFACES tables (Tables 2.2–2.9): sweep 0–30° by 5° (rows), span change 0–100 % by
/// 10 % (columns), transcribed with the rows and columns labelled as the printed values show.
pub const SURFACES_CSV: &str = include_str!("../data/thesis_surfaces_tables.csv");

/// The tables the thesis's model flies: its Tables 2.2–2.9 (the elevator is control 0), $C_{D0}$,
/// $C_{m0}$ and the reference area, chord and span. Where a table set lacks $C_{D0}$ and $C_{m0}$
/// (SURFACES does), the file's constants stand in, as for the lateral derivatives.
pub const TABLES: [Coefficient; 13] = [
    Coefficient::of(Load::Lift, Variable::Constant),
    Coefficient::of(Load::Lift, Variable::Alpha),
    Coefficient::of(Load::Lift, Variable::PitchRate),
    Coefficient::of(Load::Lift, Variable::Control(0)),
    Coefficient::of(Load::Drag, Variable::Constant),
    Coefficient::of(Load::Drag, Variable::Alpha),
    Coefficient::of(Load::Pitch, Variable::Constant),
    Coefficient::of(Load::Pitch, Variable::Alpha),
    Coefficient::of(Load::Pitch, Variable::PitchRate),
    Coefficient::of(Load::Pitch, Variable::Control(0)),
    Coefficient::ReferenceArea,
    Coefficient::ReferenceChord,
    Coefficient::ReferenceSpan,
];

/// The default aircraft's definition (its morph parameters `sweep`, rad, and `span`, the
/// fraction of the full extension).
pub fn definition() -> AircraftDefinition {
    AircraftDefinition::thesis_mav()
}

/// The SURFACES tables with the file's reference area, chord and span at every node.
pub fn surfaces_tables() -> Result<CoefficientTables> {
    surfaces_of(&definition())
}

fn surfaces_of(file: &AircraftDefinition) -> Result<CoefficientTables> {
    definition::with_reference(file, CoefficientTables::from_thesis_csv(SURFACES_CSV)?)
}

/// Table aerodynamics of `tables` (on the default aircraft's morph parameters) with the file's
/// constants where they give none, and its default shape's reference where they lack one.
pub fn aero_of(tables: CoefficientTables) -> Result<TableAero> {
    table_aero(&definition(), tables)
}

fn table_aero(file: &AircraftDefinition, tables: CoefficientTables) -> Result<TableAero> {
    TableAero::from_definition(file, tables)
}

/// The SURFACES table aerodynamics ([`surfaces_tables`], [`aero_of`]).
pub fn aero() -> Result<TableAero> {
    aero_of(surfaces_tables()?)
}

/// The six-degree-of-freedom default aircraft flying `morphing` (one schedule per parameter, in
/// the file's order) on the SURFACES tables.
pub fn aircraft(morphing: Morphing) -> Result<Aircraft<TableAero>> {
    let file = definition();
    definition::aircraft(&file, morphing, table_aero(&file, surfaces_of(&file)?)?)
}

/// The thesis's open-loop morphs of the default aircraft (its Figures 3.2–3.16): each of sweep,
/// rad, and span change, fraction, that moves ramps linearly from 0 to its end value over
/// `duration` seconds from `start`; one whose end value is 0 stays at 0.
pub fn thesis_morph(sweep_to: f64, span_to: f64, start: f64, duration: f64) -> Result<Morphing> {
    let schedule = |to: f64| {
        if to == 0.0 {
            Schedule::constant(0.0)
        } else {
            Schedule::ramp(0.0, to, start, start + duration)
        }
    };
    Ok(Morphing::from([schedule(sweep_to)?, schedule(span_to)?]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::morph::MorphState;
    use approx::assert_relative_eq;

    #[test]
    fn mass_cg_and_reference_move_with_the_morph() {
        let file = definition();
        let body = |sweep: f64, span: f64| {
            definition::body(&file, &Morphing::fixed(MorphState::from([sweep, span])).unwrap()).unwrap().mass_state(0.0)
        };
        let base = body(0.0, 0.0);
        assert_relative_eq!(base.mass, 2.0, epsilon = 1e-12);
        assert_relative_eq!(base.cg().norm(), 0.0, epsilon = 1e-15);
        // Sweeping moves the centre of gravity aft (the tray and the wing halves).
        assert!(body(30f64.to_radians(), 0.0).cg().x < base.cg().x - 0.05);
        let extended = body(0.0, 1.0);
        assert!(extended.inertia[(0, 0)] > base.inertia[(0, 0)]);
        assert_relative_eq!(extended.inertia[(1, 1)], base.inertia[(1, 1)], epsilon = 1e-12);
        let aero = aero().unwrap();
        let [s, _, b] = aero.reference_at(&MorphState::from([0.0, 1.0])).unwrap();
        let foot = crate::units::FOOT;
        assert_relative_eq!(b / foot, 4.1, epsilon = 1e-12);
        assert_relative_eq!(s / (foot * foot), 4.1, epsilon = 1e-12);
    }

    #[test]
    fn the_file_supplies_what_the_tables_lack() {
        let aero = aero().unwrap();
        let m = MorphState::from([0.2, 0.4]);
        let c = |load, per| aero.coefficient(&Coefficient::of(load, per), &m).unwrap();
        assert_relative_eq!(c(Load::Drag, Variable::Constant), 0.03);
        assert_relative_eq!(c(Load::Pitch, Variable::Constant), 0.02);
        assert_relative_eq!(c(Load::Yaw, Variable::Beta), 0.2);
        assert_relative_eq!(c(Load::Roll, Variable::Control(1)), 0.15);
        // The tables' own values: Table 2.3's C_Lα at the baseline.
        assert_relative_eq!(
            aero.coefficient(&Coefficient::of(Load::Lift, Variable::Alpha), &MorphState::from([0.0, 0.0])).unwrap(),
            3.962
        );
    }
}
