//! The default aircraft: the thesis's variable-sweep, variable-span MAV in SI units.
//!
//! The thesis gives its geometry (wing area 3.5 ft², chord 1 ft, span 3.5 ft to 4.1 ft; T-tail),
//! its flight condition (about 60 ft/s at 200 ft) and its SURFACES coefficient tables, but not its
//! mass, inertia, zero-lift drag, zero-α pitching moment or thrust. The values chosen here, every one
//! a field of [`ThesisMav`], are:
//!
//! * **mass 2.0 kg**: the weight that the wing carries at 60 ft/s and 200 ft with $C_L \approx 0.30$,
//!   a mid-range MAV loading of 6.2 kg/m² — airframe (fuselage, tails, motor, electronics) 0.9 kg
//!   0.26 m behind the wing's root quarter chord; two wing halves of 0.2 kg that pivot there;
//!   two telescoping tip sections of 0.05 kg that slide out 0.3 ft along the pivoting spars; and a
//!   0.6 kg battery and servo tray 0.25 m ahead of the pivot that slides 0.3 m aft as the wing sweeps
//!   to 30°, as the thesis's slider rail does, to follow the neutral point. With the vortex-lattice
//!   neutral points this gives a static margin of about 10 % unswept and 15 % at 30° (the thesis
//!   keeps it "under or around 15 %");
//! * **inertia** from those components (the airframe's own inertia that of a slender body 1 m long);
//! * **$C_{D0} = 0.03$** (fuselage, tails and skin friction at a Reynolds number of about 3·10⁵);
//! * **$C_{m0} = 0.02$**, which trims the baseline with almost no elevator;
//! * **thrust** 8 N static at full throttle, constant with airspeed.
//!
//! The lateral derivatives are the vortex-lattice values of the baseline geometry
//! (`morph-panel`, example `avl_case` on the MAV's AVL description).

use crate::aero::{LateralDerivatives, TableAero};
use crate::aircraft::{Aircraft, InertiaModel, Propulsion};
use crate::body::{Body, Motion, Part};
use crate::coefficient::{Coefficient, Load, Variable};
use crate::error::{DynamicsError, Result};
use crate::morph::{MorphState, Morphing};
use crate::schedule::Schedule;
use crate::table::CoefficientTables;
use crate::units::{FOOT, STANDARD_GRAVITY};
use nalgebra::{Matrix3, Vector3};

/// The thesis MAV's parameters (SI; positions in body axes x forward, y right, z down, from the
/// wing's root quarter chord, the pivot). The body built from them has its origin at the baseline
/// centre of gravity.
#[derive(Debug, Clone, PartialEq)]
pub struct ThesisMav {
    /// Airframe mass, kg.
    pub airframe_mass: f64,
    /// Airframe centre, m.
    pub airframe_cg: Vector3<f64>,
    /// Airframe's own inertia about its centre, kg·m².
    pub airframe_inertia: Matrix3<f64>,
    /// Mass of each pivoting wing half, kg.
    pub wing_half_mass: f64,
    /// Mass of each telescoping tip section, kg.
    pub tip_section_mass: f64,
    /// Battery and servo tray mass, kg.
    pub tray_mass: f64,
    /// Tray centre at zero sweep, m.
    pub tray_position: Vector3<f64>,
    /// Tray travel aft per radian of sweep, m/rad.
    pub tray_travel: f64,
    /// Wing chord, m.
    pub chord: f64,
    /// Baseline semispan, m.
    pub semispan: f64,
    /// Extension of each half at 100 % span change, m.
    pub extension: f64,
    /// Zero-lift drag coefficient.
    pub cd0: f64,
    /// Pitching moment coefficient at zero α, q and δe.
    pub cm0: f64,
    /// Propulsion.
    pub propulsion: Propulsion,
    /// Lateral derivatives.
    pub lateral: LateralDerivatives,
}

impl Default for ThesisMav {
    fn default() -> Self {
        let length: f64 = 1.0;
        let airframe_mass = 0.9;
        Self {
            airframe_mass,
            airframe_cg: Vector3::new(-0.26, 0.0, 0.02),
            airframe_inertia: Matrix3::from_diagonal(&Vector3::new(
                0.004,
                airframe_mass * length * length / 12.0,
                airframe_mass * length * length / 12.0 + 0.002,
            )),
            wing_half_mass: 0.2,
            tip_section_mass: 0.05,
            tray_mass: 0.6,
            tray_position: Vector3::new(0.25, 0.0, 0.03),
            tray_travel: 0.3 / 30f64.to_radians(),
            chord: FOOT,
            semispan: 1.75 * FOOT,
            extension: 0.3 * FOOT,
            cd0: 0.03,
            cm0: 0.02,
            propulsion: Propulsion { static_thrust: 8.0, thrust_per_speed: 0.0 },
            lateral: LateralDerivatives {
                cy_beta: -0.26,
                cl_beta: -0.031,
                cn_beta: 0.20,
                cl_p: -0.32,
                cn_p: -0.035,
                cl_r: 0.12,
                cn_r: -0.32,
                cl_aileron: 0.15,
                cn_rudder: -0.06,
                cy_rudder: 0.15,
            },
        }
    }
}

/// A thin plate's own inertia: `length` along x, `width` along y.
fn plate(mass: f64, length: f64, width: f64) -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(width * width, length * length, length * length + width * width))
        * (mass / 12.0)
}

impl ThesisMav {
    /// The index of the sweep (rad) among the morph parameters.
    pub const SWEEP: usize = 0;
    /// The index of the span change (fraction of the full extension) among the morph parameters.
    pub const SPAN: usize = 1;

    /// The morph state of a sweep (rad) and span change (fraction).
    pub fn morph(sweep: f64, span: f64) -> MorphState {
        MorphState::from([sweep, span])
    }

    /// The sweep and span change of a morph state; an error for a state of another dimension.
    pub fn parameters(state: &MorphState) -> Result<(f64, f64)> {
        match state.values() {
            [sweep, span] => Ok((*sweep, *span)),
            other => Err(DynamicsError::MorphDimension { expected: 2, found: other.len() }),
        }
    }

    /// The morph schedules of a sweep and a span change.
    pub fn morphing(sweep: Schedule, span: Schedule) -> Morphing {
        Morphing::from([sweep, span])
    }

    /// The body (its parts moving with the morph schedules), with its origin at the centre of
    /// gravity of the baseline (unswept, unextended) state.
    pub fn body(&self, morphing: &Morphing) -> Result<Body> {
        let [sweep, span] = [Self::SWEEP, Self::SPAN]
            .map(|k| morphing.schedule(k).ok_or(DynamicsError::MorphDimension { expected: 2, found: morphing.len() }));
        let span = span?;
        Body::new(self.parts(sweep?, [span, span], self.baseline_cg()?)?)
    }

    /// The body with its tip sections extended on their own schedules, right and left (span
    /// morphing used asymmetrically, as a roll control), about the baseline centre of gravity.
    pub fn asymmetric_body(&self, sweep: Schedule, right: Schedule, left: Schedule) -> Result<Body> {
        Body::new(self.parts(sweep, [right, left], self.baseline_cg()?)?)
    }

    /// The baseline centre of gravity (the body origin) from the pivot, body axes, m.
    pub fn baseline_cg(&self) -> Result<Vector3<f64>> {
        let still = Schedule::constant(0.0)?;
        let baseline = Body::new(self.parts(still, [still, still], Vector3::zeros())?)?;
        Ok(baseline.mass_state(0.0).cg())
    }

    /// The parts, positioned relative to `origin` (from the pivot), swept by `sweep` with the right
    /// and left tip sections extended by `spans`.
    fn parts(&self, sweep: Schedule, spans: [Schedule; 2], origin: Vector3<f64>) -> Result<Vec<Part>> {
        let pivot = -origin;
        let mut parts = vec![
            Part {
                name: "airframe".into(),
                mass: self.airframe_mass,
                inertia: self.airframe_inertia,
                motion: Motion::Fixed(self.airframe_cg + pivot),
            },
            Part {
                name: "battery and servo tray".into(),
                mass: self.tray_mass,
                inertia: Matrix3::from_diagonal(&Vector3::new(2e-4, 4e-4, 4e-4)),
                motion: Motion::Slide {
                    base: self.tray_position + pivot,
                    direction: Vector3::new(-self.tray_travel, 0.0, 0.0),
                    schedule: sweep,
                },
            },
        ];
        let still = Schedule::constant(0.0)?;
        for (side, span) in [(1.0, spans[0]), (-1.0, spans[1])] {
            // Sweeping turns the right half about +z (down) and the left about −z.
            let axis = Vector3::new(0.0, 0.0, side);
            parts.push(Part {
                name: if side > 0.0 { "right wing half" } else { "left wing half" }.into(),
                mass: self.wing_half_mass,
                inertia: plate(self.wing_half_mass, self.chord, self.semispan),
                motion: Motion::Pivot {
                    pivot,
                    arm: Vector3::new(-0.25 * self.chord, side * 0.5 * self.semispan, 0.0),
                    axis,
                    schedule: sweep,
                    slide: Vector3::zeros(),
                    extension: still,
                },
            });
            parts.push(Part {
                name: if side > 0.0 { "right tip section" } else { "left tip section" }.into(),
                mass: self.tip_section_mass,
                inertia: plate(self.tip_section_mass, self.chord, self.extension),
                motion: Motion::Pivot {
                    pivot,
                    arm: Vector3::new(-0.25 * self.chord, side * (self.semispan - 0.5 * self.extension), 0.0),
                    axis,
                    schedule: sweep,
                    slide: Vector3::new(0.0, side * self.extension, 0.0),
                    extension: span,
                },
            });
        }
        Ok(parts)
    }

    /// The reference area, chord and span of the wing at a morph state: streamwise sections on
    /// spars of length $l = l_0 + \Delta l\\,s$ swept by Λ give $b = 2l\cos\Lambda$ and $S = c\\,b$.
    pub fn reference(&self, morph: &MorphState) -> [f64; 3] {
        let (sweep, span) = (morph.get(Self::SWEEP).unwrap_or(0.0), morph.get(Self::SPAN).unwrap_or(0.0));
        let span = 2.0 * (self.semispan + self.extension * span) * sweep.cos();
        [self.chord * span, self.chord, span]
    }

    /// The SURFACES tables with the reference quantities added at every node.
    pub fn aero(&self) -> Result<TableAero> {
        let mut tables = CoefficientTables::thesis();
        let nodes = tables.node_states();
        for (k, key) in [Coefficient::ReferenceArea, Coefficient::ReferenceChord, Coefficient::ReferenceSpan]
            .into_iter()
            .enumerate()
        {
            tables.insert(key, nodes.iter().map(|m| self.reference(m)[k]).collect())?;
        }
        TableAero::new(tables, self.reference(&Self::morph(0.0, 0.0)), &self.constants())
    }

    /// The coefficients the tables do not hold: $C_{D0}$, $C_{m0}$ and the lateral derivatives.
    pub fn constants(&self) -> Vec<(Coefficient, f64)> {
        let mut c = vec![
            (Coefficient::of(Load::Drag, Variable::Constant), self.cd0),
            (Coefficient::of(Load::Pitch, Variable::Constant), self.cm0),
        ];
        c.extend(self.lateral.constants());
        c
    }

    /// The six-degree-of-freedom aircraft with table aerodynamics.
    pub fn aircraft(&self, morphing: Morphing) -> Result<Aircraft<TableAero>> {
        Ok(Aircraft {
            body: self.body(&morphing)?,
            aero: self.aero()?,
            propulsion: self.propulsion,
            morphing,
            gravity: STANDARD_GRAVITY,
            inertia_model: InertiaModel::MovingParts,
        })
    }
}

/// The tables the thesis's model flies: its Tables 2.2–2.9 (the elevator is control 0), $C_{D0}$,
/// $C_{m0}$ and the reference area, chord and span; [`ThesisMav::aero`] supplies $C_{D0}$ and
/// $C_{m0}$ as constants where a table set lacks them, and the lateral derivatives.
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

/// The thesis's flight condition: 60 ft/s at 200 ft.
pub const CRUISE_SPEED: f64 = 60.0 * FOOT;
/// The thesis's altitude, m.
pub const CRUISE_ALTITUDE: f64 = 200.0 * FOOT;

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn mass_and_cg_move_with_the_morph() {
        let mav = ThesisMav::default();
        let body = |sweep: f64, span: f64| {
            mav.body(&Morphing::fixed(MorphState::from([sweep, span])).unwrap()).unwrap().mass_state(0.0)
        };
        let base = body(0.0, 0.0);
        assert_relative_eq!(base.mass, 2.0, epsilon = 1e-12);
        assert_relative_eq!(base.cg().norm(), 0.0, epsilon = 1e-15);
        let swept = body(30f64.to_radians(), 0.0);
        // Sweeping moves the centre of gravity aft (the tray and the wing halves).
        assert!(swept.cg().x < base.cg().x - 0.05);
        let extended = body(0.0, 1.0);
        assert!(extended.inertia[(0, 0)] > base.inertia[(0, 0)]);
        assert_relative_eq!(extended.inertia[(1, 1)], base.inertia[(1, 1)], epsilon = 1e-12);
        let [s, _, b] = mav.reference(&MorphState::from([0.0, 1.0]));
        assert_relative_eq!(b / FOOT, 4.1, epsilon = 1e-12);
        assert_relative_eq!(s / (FOOT * FOOT), 4.1, epsilon = 1e-12);
    }
}
