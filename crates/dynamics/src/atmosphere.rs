//! The International Standard Atmosphere up to 20 km (troposphere and the isothermal layer above).

use crate::error::{DynamicsError, Result};

/// Air properties at an altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Air {
    /// Temperature, K.
    pub temperature: f64,
    /// Pressure, Pa.
    pub pressure: f64,
    /// Density, kg/m³.
    pub density: f64,
    /// Speed of sound, m/s.
    pub speed_of_sound: f64,
    /// Dynamic viscosity, Pa·s (Sutherland's law, $\mu = 1.458\times10^{-6}\,T^{3/2}/(T + 110.4)$).
    pub viscosity: f64,
}

const T0: f64 = 288.15;
const P0: f64 = 101_325.0;
const LAPSE: f64 = 0.0065;
const R: f64 = 287.052_87;
const GAMMA: f64 = 1.4;
const TROPOPAUSE: f64 = 11_000.0;

/// ISA properties at geopotential `altitude` (m), valid from −1 km to 20 km.
#[inline]
pub fn isa(altitude: f64) -> Result<Air> {
    if !(altitude.is_finite() && (-1000.0..=20_000.0).contains(&altitude)) {
        return Err(DynamicsError::OutOfRange { name: "altitude", value: altitude, valid: "−1 km to 20 km" });
    }
    let g = crate::units::STANDARD_GRAVITY;
    let exponent = g / (R * LAPSE);
    let (temperature, pressure) = if altitude <= TROPOPAUSE {
        let t = T0 - LAPSE * altitude;
        (t, P0 * (t / T0).powf(exponent))
    } else {
        let t11 = T0 - LAPSE * TROPOPAUSE;
        let p11 = P0 * (t11 / T0).powf(exponent);
        (t11, p11 * (-g * (altitude - TROPOPAUSE) / (R * t11)).exp())
    };
    Ok(Air {
        temperature,
        pressure,
        density: pressure / (R * temperature),
        speed_of_sound: (GAMMA * R * temperature).sqrt(),
        viscosity: 1.458e-6 * temperature.powf(1.5) / (temperature + 110.4),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn standard_values() {
        // ISA tables: 1.2250 kg/m³ at sea level, 0.36391 at 11 km, 0.08803 at 20 km.
        assert_relative_eq!(isa(0.0).unwrap().density, 1.2250, max_relative = 1e-4);
        assert_relative_eq!(isa(11_000.0).unwrap().density, 0.36391, max_relative = 1e-3);
        assert_relative_eq!(isa(20_000.0).unwrap().density, 0.08803, max_relative = 2e-3);
        assert_relative_eq!(isa(0.0).unwrap().speed_of_sound, 340.294, max_relative = 1e-4);
        // ISA tables: 1.7894e-5 Pa·s at sea level, 1.4216e-5 at 11 km.
        assert_relative_eq!(isa(0.0).unwrap().viscosity, 1.7894e-5, max_relative = 1e-4);
        assert_relative_eq!(isa(11_000.0).unwrap().viscosity, 1.4216e-5, max_relative = 1e-3);
        assert!(isa(f64::NAN).is_err() && isa(30_000.0).is_err());
    }
}
