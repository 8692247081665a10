//! The one adapter between the solvers and the flight model (see the [module](super)).
//!
//! - [`flow`]: a flight model's [`AeroInput`] as a solver's [`FlowCondition`] (the body rates and
//!   flow angles carry over, the surface channels become controls by name);
//! - [`loads`]: a solver's [`Coefficients`] as the flight model's body-axis [`AeroLoads`], through
//!   the flight model's own [`loads_from_coefficients`], so that a table, a live solver and an AVL
//!   file give the same force for the same coefficients;
//! - [`with_profile_drag`]: a constant profile drag along the relative wind, which at a sideslip
//!   has a share along body y;
//! - [`aero_error`]: a solver's error as the flight model's, kept as its typed source.

use crate::error::PanelError;
use crate::flow::FlowCondition;
use crate::loads::Coefficients;
use morph_dynamics_core::aero::{loads_from_coefficients, AeroInput, AeroLoads, CHANNELS};
use morph_dynamics_core::DynamicsError;
use std::sync::Arc;

/// The solver's flow for a flight-model input: its airspeed, angles, body rates and density,
/// with surface channel `k` ([`morph_dynamics_core::aero::Controls::surface`]) deflecting the
/// control `channels[k]` (an empty name drives nothing). The rates are multiplied by
/// `length_unit`, the metres per unit of the solver's lengths, so that $\Omega\times r$ keeps its
/// value on a geometry given in other units (1 for SI).
pub fn flow(input: &AeroInput, channels: &[String], length_unit: f64) -> FlowCondition {
    let mut flow = FlowCondition {
        airspeed: input.airspeed,
        alpha: input.alpha,
        beta: input.beta,
        rates: input.rates * length_unit,
        density: input.density,
        ..FlowCondition::default()
    };
    for (k, name) in channels.iter().enumerate() {
        let deflection = input.controls.surface(k);
        if !name.is_empty() && deflection != 0.0 {
            flow.controls.insert(name.clone(), deflection);
        }
    }
    flow
}

/// The surface channels of a set of controls: the primary channels ([`CHANNELS`]) by name (empty
/// where the controls lack one), then the other controls in their order; an error beyond the
/// flight model's channels.
pub fn channels(controls: &[String]) -> Result<Vec<String>, PanelError> {
    let mut channels: Vec<String> =
        CHANNELS.iter().map(|c| if controls.iter().any(|n| n == c) { c.to_string() } else { String::new() }).collect();
    channels.extend(controls.iter().filter(|c| !CHANNELS.contains(&c.as_str())).cloned());
    if channels.len() > morph_dynamics_core::aero::Controls::SURFACES {
        return Err(PanelError::Dynamics(DynamicsError::TooManyChannels {
            found: channels.len(),
            most: morph_dynamics_core::aero::Controls::SURFACES,
        }));
    }
    Ok(channels)
}

/// The body-axis loads of coefficients on the reference area, chord and span `reference` (SI),
/// at the input's dynamic pressure and flow directions, about the solver's reference point.
pub fn loads(input: &AeroInput, reference: [f64; 3], c: &Coefficients) -> AeroLoads {
    loads_from_coefficients(input, reference, c.values())
}

/// The coefficients with a profile drag $C_{D_0}$ added along the relative wind at sideslip
/// `beta`: the stability-axis $C_D$ grows by $C_{D_0}\cos\beta$ and $C_Y$, the force along body y,
/// by $-C_{D_0}\sin\beta$ (the wind's components). Its derivative per β at β = 0 is
/// [`profile_drag_per_beta`].
pub fn with_profile_drag(c: Coefficients, cd0: f64, beta: f64) -> Coefficients {
    let (sb, cb) = beta.sin_cos();
    Coefficients { drag: c.drag + cd0 * cb, side: c.side - cd0 * sb, ..c }
}

/// $\partial C_Y/\partial\beta$ of a profile drag $C_{D_0}$ along the wind at β = 0:
/// $-C_{D_0}$ ([`with_profile_drag`]); a table of the flight model stores it in $C_{Y\beta}$.
pub fn profile_drag_per_beta(cd0: f64) -> f64 {
    -cd0
}

/// A solver's error as the flight model's, with the typed error as its source.
pub fn aero_error(e: PanelError) -> DynamicsError {
    DynamicsError::Aerodynamics(Arc::new(e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use morph_dynamics_core::aero::Controls;
    use morph_dynamics_core::morph::MorphState;
    use nalgebra::Vector3;

    #[test]
    fn profile_drag_lies_along_the_wind() {
        let velocity = Vector3::new(20.0, 2.5, 1.8);
        let input =
            AeroInput::from_velocity(&velocity, Vector3::zeros(), 1.1, Controls::default(), MorphState::from([0.0]))
                .unwrap();
        let none = Coefficients::default();
        let f = loads(&input, [2.0, 0.5, 4.0], &with_profile_drag(none, 0.03, input.beta)).force;
        let qs = input.dynamic_pressure() * 2.0;
        assert_relative_eq!(f, -velocity.normalize() * 0.03 * qs, epsilon = 1e-12);
        let h = 1e-6;
        let side = |b: f64| with_profile_drag(none, 0.03, b).side;
        assert_relative_eq!((side(h) - side(-h)) / (2.0 * h), profile_drag_per_beta(0.03), epsilon = 1e-9);
    }

    #[test]
    fn channels_and_the_flow_they_drive() {
        let controls = ["flap".to_string(), "elevator".to_string()];
        let c = channels(&controls).unwrap();
        assert_eq!(c, ["elevator", "", "", "flap"]);
        let mut input = AeroInput::from_velocity(
            &Vector3::new(10.0, 0.0, 1.0),
            Vector3::new(0.1, 0.2, 0.3),
            1.2,
            Controls { elevator: 0.1, aileron: 0.2, other: [0.3, 0.0, 0.0, 0.0], ..Controls::default() },
            MorphState::from([0.0]),
        )
        .unwrap();
        input.time = 1.0;
        let flow = flow(&input, &c, 2.0);
        assert_eq!(flow.controls.len(), 2);
        assert_relative_eq!(flow.controls["elevator"], 0.1);
        assert_relative_eq!(flow.controls["flap"], 0.3);
        assert_relative_eq!(flow.rates, Vector3::new(0.2, 0.4, 0.6));
        let many: Vec<String> = (0..8).map(|k| format!("c{k}")).collect();
        assert!(channels(&many).is_err());
    }
}
