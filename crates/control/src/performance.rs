//! Performance of an aircraft at one shape: trimmed drag, lift-to-drag ratio and power required
//! against airspeed, the minimum-drag and minimum-power speeds, the stall speed from its sections'
//! maximum lift, the climb rate its propulsion gives, and its range and endurance on its energy.
//!
//! Every point is a level trim ([`crate::trim::trim`]) of the full model, its drag from the table
//! model's drag tables ([`morph_dynamics_core::drag`]: induced drag, every strip's profile drag at
//! its own Reynolds number, the constant), so that the drag follows the speed and the lift
//! coefficient, not the linearisation of the coefficient tables.
//!
//! - Power required is the thrust power at the trim, $P = T V$ (the drag's, with the thrust's share
//!   of the lift at the angle of attack).
//! - The stall speed is the lowest at which no strip's lift coefficient exceeds the upper end of
//!   its section's attached polar at its Reynolds number ([`DragTables::stall_ratio`]); the
//!   minimum flying speed is that times a margin (1.2 by default, the usual $1.2V_s$).
//! - The climb rate is the excess power over the weight at full throttle, $(T_{max} - T)V/W$.
//! - A battery's endurance is $\eta E/P$ and its range $V$ times that; fuel's are Breguet's,
//!   $E = \frac{1}{c g}\frac{L}{D}\ln\frac{m_0}{m_0 - m_f}$ and $R = V E$, with $c$ the thrust-specific
//!   fuel consumption (kg/(N·s)).

use crate::error::{ControlError, Result};
use crate::trim::{trim, Trim, TrimBounds, TrimTarget};
use morph_dynamics_core::aero::{AeroInput, TableAero};
use morph_dynamics_core::aircraft::Aircraft;
use morph_dynamics_core::atmosphere::isa;
use morph_dynamics_core::coefficient::{Coefficient, Load, Variable};
use morph_dynamics_core::drag::{Air, DragBreakdown, DragTables};
use morph_dynamics_core::morph_geometry::definition::EnergyDefinition;
use nalgebra::Vector3;

/// One trimmed level-flight point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PerformancePoint {
    /// True airspeed, m/s.
    pub airspeed: f64,
    /// Altitude, m.
    pub altitude: f64,
    /// Lift coefficient.
    pub cl: f64,
    /// Drag coefficient.
    pub cd: f64,
    /// Its parts.
    pub drag: DragBreakdown,
    /// $C_L/C_D$.
    pub lift_to_drag: f64,
    /// Thrust at the trim, N.
    pub thrust: f64,
    /// Power required, $TV$, W.
    pub power: f64,
    /// Angle of attack, rad.
    pub alpha: f64,
    /// Elevator, rad.
    pub elevator: f64,
    /// Throttle, 0 to 1.
    pub throttle: f64,
    /// The largest ratio of a strip's $c_l$ to its section's attached maximum (`None` without
    /// tabulated polars); above 1 a section has stalled.
    pub stall_ratio: Option<f64>,
    /// Climb rate at full throttle, m/s (negative: it cannot hold this speed level).
    pub climb_rate: f64,
    /// Static margin, $-C_{m\alpha}/C_{L\alpha}$, in reference chords.
    pub static_margin: f64,
}

/// The drag tables of an aircraft's table model, or an error naming their absence.
fn drag_tables<'a>(aircraft: &Aircraft<&'a TableAero>) -> Result<&'a DragTables> {
    aircraft.aero.drag_tables().ok_or_else(|| {
        ControlError::Input("performance needs a table model with drag tables (TableAero::with_drag)".into())
    })
}

/// The aircraft's weight, N.
pub fn weight<A>(aircraft: &Aircraft<A>) -> f64 {
    aircraft.body.mass_state(0.0).mass * aircraft.gravity
}

/// The static margin $-C_{m\alpha}/C_{L\alpha}$ of a table model at the aircraft's shape.
pub fn static_margin(aircraft: &Aircraft<&TableAero>) -> Result<f64> {
    let morph = aircraft.morphing.at(0.0);
    let cla = aircraft.aero.coefficient(&Coefficient::of(Load::Lift, Variable::Alpha), &morph)?;
    let cma = aircraft.aero.coefficient(&Coefficient::of(Load::Pitch, Variable::Alpha), &morph)?;
    Ok(-cma / cla)
}

/// The trimmed level flight of `aircraft` (held at one shape, read at time 0) at `airspeed` and
/// `altitude`, within `bounds`.
pub fn point(
    aircraft: &Aircraft<&TableAero>,
    airspeed: f64,
    altitude: f64,
    bounds: &TrimBounds,
) -> Result<PerformancePoint> {
    Ok(trimmed_point(aircraft, airspeed, altitude, bounds)?.0)
}

/// [`point`] and the trim it is made of.
pub fn trimmed_point(
    aircraft: &Aircraft<&TableAero>,
    airspeed: f64,
    altitude: f64,
    bounds: &TrimBounds,
) -> Result<(PerformancePoint, Trim)> {
    let tables = drag_tables(aircraft)?;
    let target = TrimTarget { airspeed, altitude, flight_path_angle: 0.0, time: 0.0 };
    let t = trim(aircraft, &target, bounds)?;
    let atmosphere = isa(altitude)?;
    let morph = aircraft.morphing.at(0.0);
    let velocity = Vector3::new(t.state[0], t.state[1], t.state[2]);
    let input = AeroInput::from_velocity(&velocity, Vector3::zeros(), atmosphere.density, t.controls, morph)?;
    let [cl, cd, ..] = aircraft.aero.coefficients(&input)?;
    let air = Air { airspeed, density: atmosphere.density, viscosity: atmosphere.viscosity };
    let drag = tables.drag(&morph, t.alpha, t.controls.elevator, &air)?;
    let thrust = aircraft.propulsion.thrust(t.controls.throttle, airspeed);
    let full = aircraft.propulsion.thrust(1.0, airspeed);
    let point = PerformancePoint {
        airspeed,
        altitude,
        cl,
        cd,
        drag,
        lift_to_drag: cl / cd,
        thrust,
        power: thrust * airspeed,
        alpha: t.alpha,
        elevator: t.controls.elevator,
        throttle: t.controls.throttle,
        stall_ratio: tables.stall_ratio(&morph, t.alpha, t.controls.elevator, &air)?,
        climb_rate: (full - thrust) * airspeed / weight(aircraft),
        static_margin: static_margin(aircraft)?,
    };
    Ok((point, t))
}

/// The minimum of `f` over `[a, b]` by golden-section search to a relative width of 1e-4: its
/// place and value.
fn golden(mut a: f64, mut b: f64, f: &dyn Fn(f64) -> Result<f64>) -> Result<(f64, f64)> {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - r * (b - a), a + r * (b - a));
    let (mut fc, mut fd) = (f(c)?, f(d)?);
    while (b - a) > 1e-4 * b.abs().max(1e-9) {
        if fc < fd {
            (b, d, fd) = (d, c, fc);
            c = b - r * (b - a);
            fc = f(c)?;
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + r * (b - a);
            fd = f(d)?;
        }
    }
    let x = 0.5 * (a + b);
    Ok((x, f(x)?))
}

/// The speeds of least drag and least power within `[low, high]` m/s (each a golden-section
/// search, so the curve must have one minimum there): `(minimum-drag point, minimum-power point)`.
pub fn best_speeds(
    aircraft: &Aircraft<&TableAero>,
    altitude: f64,
    (low, high): (f64, f64),
    bounds: &TrimBounds,
) -> Result<(PerformancePoint, PerformancePoint)> {
    let drag = |v: f64| point(aircraft, v, altitude, bounds).map(|p| p.thrust);
    let power = |v: f64| point(aircraft, v, altitude, bounds).map(|p| p.power);
    let (v_drag, _) = golden(low, high, &drag)?;
    let (v_power, _) = golden(low, high, &power)?;
    Ok((point(aircraft, v_drag, altitude, bounds)?, point(aircraft, v_power, altitude, bounds)?))
}

/// The stall speed within `[low, high]` m/s, by bisection to 1 mm/s: the lowest speed that trims
/// with no strip beyond its section's maximum lift (with tabulated polars), or the lowest that
/// trims within the angle-of-attack bounds (without). An error if `high` itself does not.
pub fn stall_speed(
    aircraft: &Aircraft<&TableAero>,
    altitude: f64,
    (mut low, mut high): (f64, f64),
    bounds: &TrimBounds,
) -> Result<f64> {
    let flies = |v: f64| match point(aircraft, v, altitude, bounds) {
        Ok(p) => p.stall_ratio.is_none_or(|r| r <= 1.0),
        Err(_) => false,
    };
    if !flies(high) {
        return Err(ControlError::Input(format!("the aircraft does not fly unstalled at {high} m/s")));
    }
    if flies(low) {
        return Ok(low);
    }
    while high - low > 1e-3 {
        let mid = 0.5 * (low + high);
        if flies(mid) {
            high = mid;
        } else {
            low = mid;
        }
    }
    Ok(high)
}

/// Endurance (s) and range (m) at one flight point on the aircraft's energy, of mass `mass` (kg,
/// the fuel included): a battery's $\eta E/P$ and $V$ times it; fuel's Breguet with the point's
/// $L/D$.
pub fn endurance_and_range(energy: &EnergyDefinition, point: &PerformancePoint, mass: f64, gravity: f64) -> (f64, f64) {
    let endurance = match *energy {
        EnergyDefinition::Battery { energy, efficiency } => efficiency * energy / point.power,
        EnergyDefinition::Fuel { mass: fuel, tsfc } => {
            point.lift_to_drag / (tsfc * gravity) * (mass / (mass - fuel).max(f64::MIN_POSITIVE)).ln()
        }
    };
    (endurance, endurance * point.airspeed)
}

/// The energy (J, battery) or fuel (kg) a leg of `duration` seconds at `point` uses, climbing at
/// `climb_rate` m/s with weight `weight` N: the thrust power plus the climb's $W\dot h$, over the
/// efficiency chain; fuel at its specific consumption on that thrust.
pub fn leg_use(
    energy: &EnergyDefinition,
    point: &PerformancePoint,
    climb_rate: f64,
    weight: f64,
    duration: f64,
) -> f64 {
    let power = point.power + weight * climb_rate;
    match *energy {
        EnergyDefinition::Battery { efficiency, .. } => power / efficiency * duration,
        EnergyDefinition::Fuel { tsfc, .. } => tsfc * power / point.airspeed * duration,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Golden-section search finds a parabola's vertex.
    #[test]
    fn golden_section_finds_the_minimum() {
        let (x, fx) = golden(1.0, 10.0, &|v: f64| Ok((v - 3.7).powi(2) + 2.0)).unwrap();
        assert_relative_eq!(x, 3.7, epsilon = 1e-3);
        assert_relative_eq!(fx, 2.0, epsilon = 1e-6);
    }

    /// Breguet's endurance is L/D/(c g) ln(m0/m1); a battery's ηE/P.
    #[test]
    fn range_and_endurance_closed_forms() {
        let p = PerformancePoint {
            airspeed: 20.0,
            altitude: 0.0,
            cl: 0.5,
            cd: 0.05,
            drag: DragBreakdown::default(),
            lift_to_drag: 10.0,
            thrust: 2.0,
            power: 40.0,
            alpha: 0.0,
            elevator: 0.0,
            throttle: 0.5,
            stall_ratio: None,
            climb_rate: 0.0,
            static_margin: 0.1,
        };
        let (e, r) = endurance_and_range(&EnergyDefinition::Battery { energy: 1.0e5, efficiency: 0.5 }, &p, 2.0, 9.81);
        assert_relative_eq!(e, 1250.0);
        assert_relative_eq!(r, 25_000.0);
        let (e, _) = endurance_and_range(&EnergyDefinition::Fuel { mass: 0.5, tsfc: 1e-4 }, &p, 2.0, 9.81);
        assert_relative_eq!(e, 10.0 / (1e-4 * 9.81) * (2.0f64 / 1.5).ln());
    }
}
