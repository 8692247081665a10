//! Aerodynamic models behind one trait: forces and moments from the flow state, the controls and the
//! morph state.

use crate::coefficient::{Coefficient, Load, Variable};
use crate::drag::{Air as DragAir, DragTables};
use crate::error::{DynamicsError, Result};
use crate::morph::MorphState;
use crate::table::{Bounds, Cell, CoefficientTables, Packed};
use nalgebra::Vector3;
use std::sync::Arc;

/// The primary control surfaces' channel names, in the order [`Controls::surface`] indexes them
/// and [`Variable::Control`] indices of a model's constants refer to. Trim and the stability
/// augmentation act on these; further surfaces are [`Controls::other`].
pub const CHANNELS: [&str; 3] = ["elevator", "aileron", "rudder"];

/// The most surface channels beyond the primary three ([`CHANNELS`]) a flight model flies: a flap,
/// spoilers, a second elevator.
pub const OTHER_CHANNELS: usize = 4;
const _: () = assert!(OTHER_CHANNELS == 4, "Controls::other is written out as [f64; 4]");

/// Control positions. The surfaces are channels: the primary three by field, the others in
/// [`Controls::other`] in the order the aerodynamic model names them ([`TableAero::channels`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Controls {
    /// Elevator, rad (trailing edge down positive).
    pub elevator: f64,
    /// Throttle, 0 to 1.
    pub throttle: f64,
    /// Aileron, rad, in the sign convention of the aerodynamic model's derivatives (for a
    /// database of a definition, AVL's: the right trailing edge down positive, which rolls left).
    pub aileron: f64,
    /// Rudder, rad.
    pub rudder: f64,
    /// Further surface channels, rad (AVL's sign convention: trailing edge down positive). The
    /// length is [`OTHER_CHANNELS`], written out: a constant here trips the compiler (rustc 1.95
    /// ICE on struct-update syntax in closures across crates).
    pub other: [f64; 4],
}

impl Controls {
    /// The number of surface channels: the primary three and the others.
    pub const SURFACES: usize = CHANNELS.len() + OTHER_CHANNELS;

    /// The deflection of surface channel `k`, rad: [`CHANNELS`] first, then [`Controls::other`];
    /// 0 past the last.
    #[inline]
    pub fn surface(&self, k: usize) -> f64 {
        match k {
            0 => self.elevator,
            1 => self.aileron,
            2 => self.rudder,
            _ => self.other.get(k - CHANNELS.len()).copied().unwrap_or(0.0),
        }
    }

    /// Sets surface channel `k` (numbered as [`Controls::surface`] reads them); an error past the
    /// last.
    pub fn set_surface(&mut self, k: usize, deflection: f64) -> Result<()> {
        let slot = match k {
            0 => &mut self.elevator,
            1 => &mut self.aileron,
            2 => &mut self.rudder,
            _ => self
                .other
                .get_mut(k - CHANNELS.len())
                .ok_or(DynamicsError::TooManyChannels { found: k + 1, most: Self::SURFACES })?,
        };
        *slot = deflection;
        Ok(())
    }
}

/// What an aerodynamic model sees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AeroInput {
    /// Airspeed, m/s.
    pub airspeed: f64,
    /// Angle of attack, rad.
    pub alpha: f64,
    /// Sideslip, rad.
    pub beta: f64,
    /// Body rates (p, q, r), rad/s.
    pub rates: Vector3<f64>,
    /// Air density, kg/m³.
    pub density: f64,
    /// Controls.
    pub controls: Controls,
    /// Morph state.
    pub morph: MorphState,
    /// The body-axis air velocity the angles were taken from, m/s: loads are resolved with its
    /// direction, so the two must agree ([`AeroInput::from_velocity`] fills both).
    pub velocity: Vector3<f64>,
    /// The time, s, for models whose shape or surroundings have schedules of their own (an
    /// asymmetric morph, a gust); the aircraft's equations set it, [`AeroInput::from_velocity`]
    /// leaves it at 0.
    pub time: f64,
}

/// Airspeed and flow angles $(V, \alpha, \beta)$ of a body-axis air velocity $(u, v, w)$:
/// $\alpha = \operatorname{atan2}(w, u)$ (the slides' "tan α = u/w" is the reciprocal and wrong),
/// $\beta = \arcsin(v/V)$; an error below 1 µm/s, where the angles mean nothing.
#[inline]
pub fn flow_angles(velocity: &Vector3<f64>) -> Result<(f64, f64, f64)> {
    let airspeed = velocity.norm();
    if !(airspeed > 1e-6) {
        return Err(DynamicsError::NoAirspeed { airspeed });
    }
    Ok((airspeed, velocity.z.atan2(velocity.x), (velocity.y / airspeed).clamp(-1.0, 1.0).asin()))
}

impl AeroInput {
    /// The input for a body-axis air velocity, its angles from [`flow_angles`].
    #[inline]
    pub fn from_velocity(
        velocity: &Vector3<f64>,
        rates: Vector3<f64>,
        density: f64,
        controls: Controls,
        morph: MorphState,
    ) -> Result<Self> {
        let (airspeed, alpha, beta) = flow_angles(velocity)?;
        Ok(Self { airspeed, alpha, beta, rates, density, controls, morph, velocity: *velocity, time: 0.0 })
    }

    /// Dynamic pressure, Pa.
    #[inline]
    pub fn dynamic_pressure(&self) -> f64 {
        0.5 * self.density * self.airspeed * self.airspeed
    }
}

/// Aerodynamic force and moment in body axes (x forward, y right, z down).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AeroLoads {
    /// Force, N.
    pub force: Vector3<f64>,
    /// Moment about the model's reference point, N·m.
    pub moment: Vector3<f64>,
}

/// A source of aerodynamic loads.
pub trait AeroModel {
    /// Loads at the given flow, controls and morph state, with the moment about the model's
    /// reference point (for table models, the centre of gravity the tables were made about).
    fn loads(&self, input: &AeroInput) -> Result<AeroLoads>;
}

/// A borrowed model is a model: many aircraft (one a shape) can fly one set of tables.
impl<A: AeroModel + ?Sized> AeroModel for &A {
    #[inline]
    fn loads(&self, input: &AeroInput) -> Result<AeroLoads> {
        (**self).loads(input)
    }
}

/// sin α and cos α of the input's velocity itself, without transcendental functions.
#[inline(always)]
#[allow(clippy::imprecise_flops)] // hypot's care for overflow costs more than the whole kernel here
fn sin_cos_alpha(input: &AeroInput) -> (f64, f64) {
    let v = &input.velocity;
    let uw = (v.x * v.x + v.z * v.z).sqrt();
    if uw > 0.0 {
        (v.z / uw, v.x / uw)
    } else {
        input.alpha.sin_cos()
    }
}

/// Body-axis force and moment from the coefficients $[C_L, C_D, C_Y, C_l, C_m, C_n]$ in the
/// convention of [`Load`]: the force's components along the stability axes (the body axes
/// turned by α about y), $\mathbf F/qS = -C_D\,\hat x_s + C_Y\,\hat y - C_L\,\hat z_s$, and the
/// moments about them. This is AVL's convention and the solvers': a solver's coefficients give
/// back its body force exactly at any sideslip.
#[inline]
pub fn loads_from_coefficients(input: &AeroInput, reference: [f64; 3], c: [f64; 6]) -> AeroLoads {
    let [area, chord, span] = reference;
    let qs = input.dynamic_pressure() * area;
    let [cl, cd, cy, roll, pitch, yaw] = c;
    let (sa, ca) = sin_cos_alpha(input);
    let (lift, drag) = (cl * qs, cd * qs);
    let force = Vector3::new(-drag * ca + lift * sa, cy * qs, -drag * sa - lift * ca);
    let (l_s, n_s) = (roll * qs * span, yaw * qs * span);
    let moment = Vector3::new(l_s * ca - n_s * sa, pitch * qs * chord, l_s * sa + n_s * ca);
    AeroLoads { force, moment }
}

/// Table aerodynamics, linear in the flow angles, the non-dimensional rates and the controls with
/// coefficients interpolated over the morph grid: for each load
/// $C_\bullet = C_{\bullet 0} + C_{\bullet\alpha}\alpha + C_{\bullet\beta}\beta +
/// C_{\bullet p}\hat p + C_{\bullet q}\hat q + C_{\bullet r}\hat r +
/// \sum_k C_{\bullet\delta_k}\delta_k$ with
/// $\hat q = q\bar c/2V$, $\hat p = p_s b/2V$, $\hat r = r_s b/2V$, the roll and yaw rates about the
/// stability axes (the derivatives' axes in AVL and the stability-derivative literature:
/// $p_s = p\cos\alpha + r\sin\alpha$, $r_s = -p\sin\alpha + r\cos\alpha$). The thesis's model is the case of
/// longitudinal tables (its $C_D = C_{D0} + C_{D\alpha}\alpha$) and constant lateral derivatives
/// ([`crate::builtin`]).
///
/// Each coefficient comes from its table when there is one, else from the constants given, else it
/// is zero; $C_{L\alpha}$ and $C_{m\alpha}$ must be given one way or the other. The reference area,
/// chord and span come from the `S_ref`, `c_ref`, `b_ref` tables or the constant reference. Table
/// control derivatives are matched to the primary channels ([`CHANNELS`]) by name; the tables'
/// other controls (up to [`OTHER_CHANNELS`]) are flown by [`Controls::other`] in the order
/// [`TableAero::channels`] names them.
#[derive(Debug, Clone, PartialEq)]
pub struct TableAero {
    tables: CoefficientTables,
    bounds: Bounds,
    reference: [f64; 3],
    constants: Vec<(Coefficient, f64)>,
    /// Every coefficient at every node, dense: the tables' values over the constants.
    packed: Packed,
    /// The controls beyond the primary channels, in the order of [`Controls::other`], and their
    /// derivatives of the six loads at every node ([`OTHERS`] values, absent without such controls).
    others: Vec<String>,
    others_packed: Option<Packed>,
    /// The drag at every speed, replacing the tables' linear drag ([`TableAero::with_drag`]).
    drag: Option<Arc<DragTables>>,
    /// Whether between nodes the tables are interpolated smoothly ([`TableAero::smooth`]).
    smooth: bool,
}

/// Where a morph state lies in the tables: its multilinear cell, or its smooth weights.
enum Place {
    Cell(Cell),
    Smooth(Vec<(usize, f64)>),
}

impl Place {
    #[inline]
    fn values<const N: usize>(&self, packed: &Packed) -> [f64; N] {
        match self {
            Place::Cell(cell) => packed.at(cell),
            Place::Smooth(w) => packed.weighted(w),
        }
    }
}

/// The derivatives of the six loads per each of the [`OTHER_CHANNELS`].
const OTHERS: usize = 6 * OTHER_CHANNELS;

/// The number of variables a coefficient can multiply: one, five flow variables, the surface
/// channels.
const VARIABLES: usize = 6 + CHANNELS.len();

/// Every coefficient of one evaluation: $S$, $\bar c$, $b$, then for each variable (in the order
/// of [`slot`]) its coefficient in each of the six loads, so that the loads are summed side by side.
type Dense = [f64; DENSE];
const DENSE: usize = 3 + 6 * VARIABLES;

/// The position of a variable in the variables vector, the controls by channel index.
fn slot(per: Variable) -> usize {
    match per {
        Variable::Constant => 0,
        Variable::Alpha => 1,
        Variable::Beta => 2,
        Variable::RollRate => 3,
        Variable::PitchRate => 4,
        Variable::YawRate => 5,
        Variable::Control(k) => 6 + k,
    }
}

/// The dense position of a load's coefficient per a variable slot.
#[inline]
fn dense(load: Load, variable: usize) -> usize {
    3 + 6 * variable + load.index()
}

const REFERENCES: [Coefficient; 3] =
    [Coefficient::ReferenceArea, Coefficient::ReferenceChord, Coefficient::ReferenceSpan];

impl TableAero {
    /// Table aerodynamics of an aircraft definition's database: its default shape's reference
    /// quantities ([`crate::definition::default_reference`]) and its constants
    /// ([`crate::definition::constants`]: the profile drag, the file's coefficients) where the
    /// tables give none.
    pub fn from_definition(
        definition: &morph_geometry::definition::AircraftDefinition,
        tables: CoefficientTables,
    ) -> Result<Self> {
        use crate::definition::{constants, default_reference};
        Self::new(tables, default_reference(definition)?, &constants(definition)?)
    }

    /// Table aerodynamics from `tables`, with the constant `reference` (area, chord, span) and the
    /// `constants` (their controls by [`CHANNELS`] index) used where no table gives them.
    pub fn new(tables: CoefficientTables, reference: [f64; 3], constants: &[(Coefficient, f64)]) -> Result<Self> {
        let (packed, others, others_packed) = Self::layout(&tables, reference, constants)?;
        Ok(Self {
            tables,
            bounds: Bounds::Error,
            reference,
            constants: constants.to_vec(),
            packed,
            others,
            others_packed,
            drag: None,
            smooth: false,
        })
    }

    /// The same interpolating between nodes with the grid's smooth (C¹ cubic Hermite) weights
    /// ([`crate::table::Grid::smooth_weights`]) instead of multilinearly: for a search over the
    /// shape (the best shape at a speed, [`crate::drag`]), whose optimum a multilinear
    /// interpolant's kinks at the nodes would draw onto them. On the nodes both are the tables.
    pub fn smooth(self) -> Self {
        Self { smooth: true, ..self }
    }

    /// Where `morph` lies, by this model's interpolation.
    #[inline]
    fn place(&self, morph: &MorphState) -> Result<Place> {
        Ok(if self.smooth {
            Place::Smooth(self.tables.grid().smooth_weights(morph, self.bounds)?)
        } else {
            Place::Cell(self.tables.cell(morph, self.bounds)?)
        })
    }

    /// The same with its drag coefficient taken from `drag` ([`crate::drag`]: the induced drag's
    /// quadratic in α and the elevator, the strips' profile drag at the flight's Reynolds numbers,
    /// the constant) in place of the tables' drag, which is linear in α and the controls about
    /// one linearisation: for flight across a speed range. The elevator is the pitch control δ;
    /// the viscosity is the tables' ([`DragTables::viscosity`]).
    pub fn with_drag(self, drag: Arc<DragTables>) -> Self {
        Self { drag: Some(drag), ..self }
    }

    /// The drag tables that replace the tables' drag, if any.
    pub fn drag_tables(&self) -> Option<&DragTables> {
        self.drag.as_deref()
    }

    fn layout(
        tables: &CoefficientTables,
        reference: [f64; 3],
        constants: &[(Coefficient, f64)],
    ) -> Result<(Packed, Vec<String>, Option<Packed>)> {
        // The table behind each dense slot, if one is.
        let mut keys: [Option<Coefficient>; DENSE] = [None; DENSE];
        let mut other_keys: [Option<Coefficient>; OTHERS] = [None; OTHERS];
        let mut others: Vec<String> = Vec::new();
        for (k, key) in REFERENCES.iter().enumerate() {
            if tables.has(key) {
                keys[k] = Some(*key);
            }
        }
        for key in tables.keys() {
            let Coefficient::Load { load, per } = *key else { continue };
            let slot = match per {
                Variable::Control(k) => {
                    let name = &tables.controls()[k];
                    match CHANNELS.iter().position(|c| c == name) {
                        Some(channel) => &mut keys[dense(load, slot(Variable::Control(channel)))],
                        None => {
                            // Another surface (a flap): a channel of its own, in order of appearance.
                            let j = others.iter().position(|o| o == name).unwrap_or_else(|| {
                                others.push(name.clone());
                                others.len() - 1
                            });
                            if j >= OTHER_CHANNELS {
                                return Err(DynamicsError::TooManyChannels {
                                    found: CHANNELS.len() + j + 1,
                                    most: Controls::SURFACES,
                                });
                            }
                            &mut other_keys[6 * j + load.index()]
                        }
                    }
                }
                per => &mut keys[dense(load, slot(per))],
            };
            if slot.replace(*key).is_some() {
                return Err(DynamicsError::MissingTable {
                    name: format!("one table per channel ({})", tables.name(key)),
                });
            }
        }
        let others_packed = (!others.is_empty()).then(|| tables.pack(&other_keys, &[0.0; OTHERS]));
        // The constants where no table gives a slot.
        let mut base = [0.0; DENSE];
        base[..3].copy_from_slice(&reference);
        for (key, value) in constants {
            let Coefficient::Load { load, per } = *key else { continue };
            if slot(per) >= VARIABLES {
                return Err(DynamicsError::MissingTable { name: format!("surface channel of {key}") });
            }
            let at = dense(load, slot(per));
            if keys[at].is_none() {
                base[at] = crate::error::finite("table-model constant", *value)?;
            }
        }
        for load in [Load::Lift, Load::Pitch] {
            let at = dense(load, slot(Variable::Alpha));
            if keys[at].is_none() && base[at] == 0.0 {
                return Err(DynamicsError::MissingTable { name: Coefficient::of(load, Variable::Alpha).to_string() });
            }
        }
        Ok((tables.pack(&keys, &base), others, others_packed))
    }

    /// The same with other tables.
    pub fn with_tables(self, tables: CoefficientTables) -> Result<Self> {
        let (packed, others, others_packed) = Self::layout(&tables, self.reference, &self.constants)?;
        Ok(Self { tables, packed, others, others_packed, ..self })
    }

    /// The surface channels this model flies, in the order [`Controls::surface`] numbers them:
    /// [`CHANNELS`], then the tables' other controls ([`Controls::other`]).
    pub fn channels(&self) -> impl Iterator<Item = &str> {
        CHANNELS.iter().copied().chain(self.others.iter().map(String::as_str))
    }

    /// The [`Controls::surface`] number of the channel named `name`, if the model flies it.
    pub fn channel(&self, name: &str) -> Option<usize> {
        self.channels().position(|c| c == name)
    }

    /// The same with another out-of-grid rule.
    pub fn with_bounds(mut self, bounds: Bounds) -> Self {
        self.bounds = bounds;
        self
    }

    /// The tables.
    pub fn tables(&self) -> &CoefficientTables {
        &self.tables
    }

    /// The out-of-grid rule.
    pub fn bounds(&self) -> Bounds {
        self.bounds
    }

    /// Every coefficient at a morph state.
    #[inline]
    fn interpolate(&self, morph: &MorphState) -> Result<Dense> {
        Ok(self.place(morph)?.values(&self.packed))
    }

    /// Reference area, chord and span at a morph state.
    pub fn reference_at(&self, morph: &MorphState) -> Result<[f64; 3]> {
        let d = self.interpolate(morph)?;
        Ok([d[0], d[1], d[2]])
    }

    /// A coefficient at a morph state (its control by [`CHANNELS`] index): its table, its constant,
    /// or zero.
    pub fn coefficient(&self, key: &Coefficient, morph: &MorphState) -> Result<f64> {
        let d = self.interpolate(morph)?;
        Ok(match *key {
            Coefficient::ReferenceArea => d[0],
            Coefficient::ReferenceChord => d[1],
            Coefficient::ReferenceSpan => d[2],
            Coefficient::Load { load, per } => match (slot(per), &self.others_packed) {
                (s, _) if s < VARIABLES => d[dense(load, s)],
                (s, Some(others)) if s < VARIABLES + OTHER_CHANNELS => {
                    self.place(morph)?.values::<OTHERS>(others)[6 * (s - VARIABLES) + load.index()]
                }
                _ => 0.0,
            },
        })
    }

    /// The six coefficients $[C_L, C_D, C_Y, C_l, C_m, C_n]$ at an input.
    pub fn coefficients(&self, i: &AeroInput) -> Result<[f64; 6]> {
        Ok(self.evaluate(i)?.1)
    }

    /// The reference area, chord and span and the six coefficients at an input: on a node (between
    /// morphs, mostly) from the node's own values, not a copy.
    #[inline(always)]
    fn evaluate(&self, i: &AeroInput) -> Result<([f64; 3], [f64; 6])> {
        let place = self.place(&i.morph)?;
        let interpolated: Dense;
        let on_node = match &place {
            Place::Cell(cell) => cell.node(),
            Place::Smooth(_) => None,
        };
        let d: &Dense = match on_node {
            Some(n) => self.packed.node(n),
            None => {
                interpolated = place.values(&self.packed);
                &interpolated
            }
        };
        let mut c = coefficients_of(i, d);
        self.add_others(&mut c, &i.controls, &place);
        if let Some(drag) = &self.drag {
            let air = DragAir { airspeed: i.airspeed, density: i.density, viscosity: drag.viscosity() };
            let (alpha, delta) = (i.alpha, i.controls.surface(0));
            c[Load::Drag.index()] = match &place {
                // The same grid's smooth weights serve the drag too.
                Place::Smooth(w) if drag.grid() == self.tables.grid() => drag.drag_weighted(w, alpha, delta, &air),
                _ => drag.drag_within(self.bounds, &i.morph, alpha, delta, &air)?,
            }
            .total();
        }
        Ok(([d[0], d[1], d[2]], c))
    }

    /// Adds the other channels' contributions (none for most aircraft: one branch).
    #[inline]
    fn add_others(&self, c: &mut [f64; 6], controls: &Controls, place: &Place) {
        let Some(others) = &self.others_packed else { return };
        let d = place.values::<OTHERS>(others);
        for (row, x) in d.as_chunks::<6>().0.iter().zip(controls.other) {
            for (o, v) in c.iter_mut().zip(row) {
                *o += v * x;
            }
        }
    }
}

/// The six coefficients from every coefficient `d`: each load's sum over the variables in order.
#[inline(always)]
fn coefficients_of(i: &AeroInput, d: &Dense) -> [f64; 6] {
    let (chord, span) = (d[1], d[2]);
    let q_hat = i.rates.y * chord / (2.0 * i.airspeed);
    // Roll and yaw rates about the stability axes (the body axes turned by α about y), as the
    // solvers and AVL take their derivatives: p_s = p cos α + r sin α, r_s = −p sin α + r cos α.
    let (sa, ca) = sin_cos_alpha(i);
    let (p_s, r_s) = (i.rates.x * ca + i.rates.z * sa, -i.rates.x * sa + i.rates.z * ca);
    let (p_hat, r_hat) = (p_s * span / (2.0 * i.airspeed), r_s * span / (2.0 * i.airspeed));
    let c = &i.controls;
    let variables: [f64; VARIABLES] =
        [1.0, i.alpha, i.beta, p_hat, q_hat, r_hat, c.surface(0), c.surface(1), c.surface(2)];
    let loads: &[[f64; 6]; VARIABLES] = d[3..].as_chunks::<6>().0.try_into().expect("DENSE = 3 + 6 VARIABLES");
    let mut out = [0.0; 6];
    for (row, x) in loads.iter().zip(variables) {
        for (o, c) in out.iter_mut().zip(row) {
            *o += c * x;
        }
    }
    out
}

impl AeroModel for TableAero {
    #[inline]
    fn loads(&self, input: &AeroInput) -> Result<AeroLoads> {
        let (reference, c) = self.evaluate(input)?;
        Ok(loads_from_coefficients(input, reference, c))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Rigid tables with lift and pitch slopes and a lift derivative for each of `controls`.
    fn with_controls(controls: &[&str]) -> Result<TableAero> {
        let grid = crate::table::Grid::new(vec![])?;
        let mut tables =
            CoefficientTables::new(grid).with_controls(controls.iter().map(|c| c.to_string()).collect())?;
        tables.insert(Coefficient::of(Load::Lift, Variable::Alpha), vec![5.0])?;
        tables.insert(Coefficient::of(Load::Pitch, Variable::Alpha), vec![-1.0])?;
        for k in 0..controls.len() {
            tables.insert(Coefficient::of(Load::Lift, Variable::Control(k)), vec![0.1 * (k + 1) as f64])?;
        }
        TableAero::new(tables, [1.0; 3], &[])
    }

    #[test]
    fn other_channels_fly_in_order_and_too_many_are_refused() {
        let aero = with_controls(&["flap", "elevator", "spoiler"]).unwrap();
        assert_eq!(aero.channels().collect::<Vec<_>>(), ["elevator", "aileron", "rudder", "flap", "spoiler"]);
        let mut controls = Controls::default();
        controls.set_surface(aero.channel("spoiler").unwrap(), 0.5).unwrap();
        controls.set_surface(aero.channel("elevator").unwrap(), 1.0).unwrap();
        assert_relative_eq!(
            Vector3::new(controls.other[0], controls.other[1], controls.other[3]),
            Vector3::new(0.0, 0.5, 0.0)
        );
        let input = AeroInput::from_velocity(
            &Vector3::new(10.0, 0.0, 0.0),
            Vector3::zeros(),
            1.2,
            controls,
            MorphState::default(),
        )
        .unwrap();
        // Spoiler 0.3 × 0.5 and elevator 0.2 × 1.
        assert_relative_eq!(aero.coefficients(&input).unwrap()[0], 0.15 + 0.2, epsilon = 1e-15);
        assert!(controls.set_surface(Controls::SURFACES, 0.1).is_err());
        let five = with_controls(&["a", "b", "c", "d", "e"]);
        assert!(matches!(five, Err(DynamicsError::TooManyChannels { found: 8, most: 7 })), "{five:?}");
    }

    /// At a sideslip the loads' projections on the stability axes are the coefficients given: the
    /// drag along stability x and the side force along body y, as the solvers and AVL give them.
    #[test]
    fn coefficients_are_projections_at_a_sideslip() {
        let velocity = Vector3::new(15.0, 3.0, 1.5);
        let input =
            AeroInput::from_velocity(&velocity, Vector3::zeros(), 1.2, Controls::default(), MorphState::from([0.0]))
                .unwrap();
        let c = [0.6, 0.04, -0.1, 0.01, -0.02, 0.03];
        let loads = loads_from_coefficients(&input, [1.0, 1.0, 1.0], c);
        let qs = input.dynamic_pressure();
        let (sa, ca) = input.alpha.sin_cos();
        let up = Vector3::new(sa, 0.0, -ca);
        assert_relative_eq!(-loads.force.dot(&Vector3::new(ca, 0.0, sa)) / qs, c[1], epsilon = 1e-14);
        assert_relative_eq!(loads.force.y / qs, c[2], epsilon = 1e-14);
        assert_relative_eq!(loads.force.dot(&up) / qs, c[0], epsilon = 1e-14);
        // Stability-axis moments: roll about (cos α, 0, sin α), yaw about (−sin α, 0, cos α).
        assert_relative_eq!(loads.moment.dot(&Vector3::new(ca, 0.0, sa)) / qs, c[3], epsilon = 1e-14);
        assert_relative_eq!(loads.moment.y / qs, c[4], epsilon = 1e-14);
        assert_relative_eq!(loads.moment.dot(&Vector3::new(-sa, 0.0, ca)) / qs, c[5], epsilon = 1e-14);
    }

    #[test]
    fn lift_and_drag_in_body_axes() {
        let input = AeroInput::from_velocity(
            &Vector3::new(10.0, 0.0, 1.0),
            Vector3::zeros(),
            1.2,
            Controls::default(),
            MorphState::from([0.0, 0.0]),
        )
        .unwrap();
        let loads = loads_from_coefficients(&input, [1.0, 1.0, 1.0], [0.5, 0.05, 0.0, 0.0, 0.0, 0.0]);
        let q = input.dynamic_pressure();
        let v = Vector3::new(10.0, 0.0, 1.0).normalize();
        // Drag opposes the velocity, lift is normal to it and upward (−z).
        assert_relative_eq!(loads.force.dot(&v), -0.05 * q, epsilon = 1e-12);
        let up = Vector3::new(v.z, 0.0, -v.x);
        assert_relative_eq!(loads.force.dot(&up), 0.5 * q, epsilon = 1e-12);
        assert!(AeroInput::from_velocity(
            &Vector3::zeros(),
            Vector3::zeros(),
            1.2,
            Controls::default(),
            MorphState::from([0.0, 0.0])
        )
        .is_err());
    }
}
