//! Flight from an aircraft definition ([`morph_geometry::definition`]): its body of moving parts
//! tied to the same morph schedules as its aerodynamics, its propulsion, and the six-degree-of-
//! freedom aircraft, with the geometry's axes (x aft, z up) turned into the body's (x forward,
//! z down) by [`morph_geometry::axes`].

use crate::aero::{AeroModel, CHANNELS};
use crate::aircraft::{Aircraft, InertiaModel, Propulsion};
use crate::body::{Body, Motion, Part};
use crate::coefficient::{Coefficient, Load, Variable};
use crate::error::{DynamicsError, Result};
use crate::morph::{MorphState, Morphing};
use crate::schedule::Schedule;
use crate::table::CoefficientTables;
use crate::units::STANDARD_GRAVITY;
use morph_geometry::axes::flip as to_body;
use morph_geometry::definition::AircraftDefinition;
use nalgebra::{Matrix3, Vector3};

/// The morph state of parameter values given by name, the others at their defaults; an error for
/// a name the definition does not have.
pub fn morph_state(definition: &AircraftDefinition, values: &[(&str, f64)]) -> Result<MorphState> {
    let mut p = definition.defaults();
    for (name, v) in values {
        p[index(definition, name)?] = *v;
    }
    MorphState::new(&p)
}

/// Schedules given by parameter name, the other parameters held at their defaults.
pub fn morphing(definition: &AircraftDefinition, schedules: &[(&str, Schedule)]) -> Result<Morphing> {
    let mut all = definition.defaults().into_iter().map(Schedule::constant).collect::<Result<Vec<_>>>()?;
    for (name, s) in schedules {
        all[index(definition, name)?] = *s;
    }
    Morphing::new(&all)
}

fn index(definition: &AircraftDefinition, name: &str) -> Result<usize> {
    definition
        .parameters
        .iter()
        .position(|p| p.name == name)
        .ok_or_else(|| DynamicsError::UnknownParameter(name.to_string()))
}

/// The body of the definition's masses, each sliding with its parameter's schedule in `morphing`,
/// with its origin at the centre of gravity of the default shape (body axes).
pub fn body(definition: &AircraftDefinition, morphing: &Morphing) -> Result<Body> {
    if morphing.len() != definition.parameters.len() {
        return Err(DynamicsError::MorphDimension { expected: definition.parameters.len(), found: morphing.len() });
    }
    let names = definition.parameter_names();
    let zero = vec![0.0; names.len()];
    let origin = definition.centre_of_gravity(&definition.defaults())?;
    let parts = definition
        .mass
        .iter()
        .map(|m| {
            let schedule = |k: usize| {
                morphing
                    .schedule(k)
                    .ok_or(DynamicsError::MorphDimension { expected: names.len(), found: morphing.len() })
            };
            let motion = match (&m.pivot, m.travel(&names)) {
                (None, None) => Motion::Fixed(to_body(m.position_at(&names, &zero) - origin)),
                (None, Some((k, per))) => Motion::Slide {
                    base: to_body(m.position_at(&names, &zero) - origin),
                    direction: to_body(per),
                    schedule: schedule(k)?,
                },
                (Some(pivot), slide) => {
                    let point = Vector3::from(pivot.point);
                    let unturned = Vector3::from_iterator(m.position.iter().map(|v| v.at(&names, &zero)));
                    let base = pivot.angle.at(&names, &zero);
                    let angle = match pivot.angle.slopes().next() {
                        None => Schedule::constant(base)?,
                        Some((name, slope)) => {
                            let k = names.iter().position(|n| n == name).ok_or(DynamicsError::MorphDimension {
                                expected: names.len(),
                                found: morphing.len(),
                            })?;
                            schedule(k)?.affine(base, slope)?
                        }
                    };
                    let (extension, per) = match slide {
                        Some((k, per)) => (schedule(k)?, per),
                        None => (Schedule::STILL, Vector3::zeros()),
                    };
                    Motion::Pivot {
                        pivot: to_body(point - origin),
                        arm: to_body(unturned - point),
                        axis: to_body(Vector3::from(pivot.axis)),
                        schedule: angle,
                        slide: to_body(per),
                        extension,
                    }
                }
            };
            // Principal moments about axes the turn to body axes keeps (a half-turn about y); a
            // pivoting part's turn with its angle is the body's business.
            let inertia = Matrix3::from_diagonal(&Vector3::from(m.inertia));
            Ok(Part { name: m.name.clone(), mass: m.mass, inertia, motion })
        })
        .collect::<Result<Vec<_>>>()?;
    Body::new(parts)
}

/// The centre of gravity at a morph state relative to that of the default shape, body axes.
pub fn cg_offset(definition: &AircraftDefinition, state: &MorphState) -> Result<Vector3<f64>> {
    let cg = definition.centre_of_gravity(state.values())?;
    Ok(to_body(cg - definition.centre_of_gravity(&definition.defaults())?))
}

/// The coefficients a table model of the definition takes where its tables give none
/// ([`crate::aero::TableAero::new`]'s constants): the profile drag as $C_{D0}$ and the file's
/// `coefficients` by name, their controls among the primary channels ([`CHANNELS`]). An error
/// names a coefficient that is not one.
pub fn constants(definition: &AircraftDefinition) -> Result<Vec<(Coefficient, f64)>> {
    let mut out = vec![(Coefficient::of(Load::Drag, Variable::Constant), definition.cd0)];
    for (name, value) in &definition.coefficients {
        let key =
            Coefficient::parse(name, &CHANNELS).filter(|k| matches!(k, Coefficient::Load { .. })).ok_or_else(|| {
                morph_geometry::GeometryError::Definition {
                    field: format!("coefficients.{name}"),
                    reason: format!(
                        "not a load coefficient of 1, α, β, p, q, r or a primary channel ({})",
                        CHANNELS.join(", ")
                    ),
                }
            })?;
        match out.iter_mut().find(|(k, _)| *k == key) {
            Some(slot) => slot.1 = *value,
            None => out.push((key, *value)),
        }
    }
    Ok(out)
}

/// `tables` with the definition's reference area, chord and span (`S_ref`, `c_ref`, `b_ref`) at
/// every node of their grid, for tables that lack them (measured, or another tool's, on the
/// definition's morph parameters).
pub fn with_reference(definition: &AircraftDefinition, mut tables: CoefficientTables) -> Result<CoefficientTables> {
    let names = definition.parameter_names();
    let axes: Vec<String> = tables.axes().iter().map(|a| a.name().to_string()).collect();
    if axes != names {
        return Err(DynamicsError::TableAxes { found: axes, expected: names });
    }
    let references =
        tables.node_states().iter().map(|m| definition.reference_at(m.values())).collect::<Result<Vec<_>, _>>()?;
    for (k, key) in
        [Coefficient::ReferenceArea, Coefficient::ReferenceChord, Coefficient::ReferenceSpan].into_iter().enumerate()
    {
        tables.insert(key, references.iter().map(|r| r[k]).collect())?;
    }
    Ok(tables)
}

/// The reference area, chord and span of the definition's default shape.
pub fn default_reference(definition: &AircraftDefinition) -> Result<[f64; 3]> {
    Ok(definition.reference_at(&definition.defaults())?)
}

/// The definition's propulsion.
pub fn propulsion(definition: &AircraftDefinition) -> Propulsion {
    let p = definition.propulsion;
    Propulsion { static_thrust: p.static_thrust, thrust_per_speed: p.thrust_per_speed }
}

/// The six-degree-of-freedom aircraft of the definition flying `morphing`, with `aero` (moments
/// about the centre of gravity of the current shape, as the definition's databases give them).
pub fn aircraft<A: AeroModel>(definition: &AircraftDefinition, morphing: Morphing, aero: A) -> Result<Aircraft<A>> {
    Ok(Aircraft {
        body: body(definition, &morphing)?,
        aero,
        propulsion: propulsion(definition),
        morphing,
        gravity: STANDARD_GRAVITY,
        inertia_model: InertiaModel::MovingParts,
    })
}

/// The aircraft held at one shape: the parameters given by name at their values, the others at
/// their defaults (no morphing in flight).
pub fn aircraft_at<A: AeroModel>(
    definition: &AircraftDefinition,
    values: &[(&str, f64)],
    aero: A,
) -> Result<Aircraft<A>> {
    aircraft(definition, Morphing::fixed(morph_state(definition, values)?)?, aero)
}

#[cfg(test)]
mod tests {
    use super::*;
    use morph_geometry::definition::{MassDefinition, MorphParameter, SurfaceDefinition, Value};
    use morph_geometry::MorphParameters;

    fn slider() -> AircraftDefinition {
        AircraftDefinition {
            name: "slider".into(),
            parameters: vec![MorphParameter::new("sweep", 0.0, 0.5, 0.0)],
            surfaces: vec![SurfaceDefinition::wing("wing", MorphParameters::rectangular(1.0, 0.2, 0.12))],
            mass: vec![
                MassDefinition {
                    name: "frame".into(),
                    mass: 1.0,
                    position: [Value::Fixed(0.1), 0.0.into(), 0.0.into()],
                    inertia: [0.01, 0.02, 0.03],
                    pivot: None,
                },
                MassDefinition {
                    name: "battery".into(),
                    mass: 0.5,
                    position: [Value::linear(0.0, &[("sweep", 0.4)]), 0.0.into(), 0.0.into()],
                    inertia: [0.0; 3],
                    pivot: None,
                },
            ],
            ..AircraftDefinition::default()
        }
    }

    /// The file's coefficients become table-model constants by name, over the profile drag; a name
    /// that is no load coefficient, or a control that is no primary channel, names its field.
    #[test]
    fn coefficients_by_name_and_bad_names() {
        let mut d = slider();
        d.cd0 = 0.02;
        d.coefficients.insert("Cm0".into(), 0.01);
        d.coefficients.insert("Cn_delta_rudder".into(), -0.05);
        let c = constants(&d).unwrap();
        assert!(c.contains(&(Coefficient::of(Load::Drag, Variable::Constant), 0.02)));
        assert!(c.contains(&(Coefficient::of(Load::Pitch, Variable::Constant), 0.01)));
        assert!(c.contains(&(Coefficient::of(Load::Yaw, Variable::Control(2)), -0.05)));
        for bad in ["Cx_beta", "Cl_delta_flap", "S_ref"] {
            let mut d = slider();
            d.coefficients.insert(bad.into(), 0.1);
            match constants(&d) {
                Err(DynamicsError::Geometry(morph_geometry::GeometryError::Definition { field, .. })) => {
                    assert_eq!(field, format!("coefficients.{bad}"));
                }
                other => panic!("{bad}: {other:?}"),
            }
        }
    }

    /// The battery's travel comes from the same schedule as the morph: its centre moves aft (body −x)
    /// by 0.4 m per unit of the parameter, and its velocity is the schedule's rate times that.
    #[test]
    fn moving_masses_follow_the_morph_schedule() {
        let d = slider();
        let m = morphing(&d, &[("sweep", Schedule::ramp(0.0, 0.5, 1.0, 2.0).unwrap())]).unwrap();
        let b = body(&d, &m).unwrap();
        let at_rest = b.mass_state(0.0).cg();
        assert!(at_rest.norm() < 1e-12, "origin at the default shape's cg");
        let later = b.mass_state(3.0).cg();
        assert!((later.x - (-0.4 * 0.5 * 0.5 / 1.5)).abs() < 1e-12);
        let motions = b.part_motions(1.5);
        assert!((motions[1].velocity.x - (-0.4 * 0.5)).abs() < 1e-12);
        assert!((cg_offset(&d, &MorphState::from([0.5])).unwrap() - later).norm() < 1e-12);
        assert!(morphing(&d, &[("span", Schedule::constant(0.0).unwrap())]).is_err());
    }
}
