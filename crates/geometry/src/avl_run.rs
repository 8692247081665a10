//! AVL run-case files (`.run`): each case's name, its constraints — one line per variable,
//! `variable -> constraint = value` — and its parameters (`name = value unit`), as AVL's `CASE`
//! command reads them.
//!
//! Variables are `alpha`, `beta`, `pb/2V`, `qc/2V`, `rb/2V` and the controls by name; a
//! constraint is a variable's own value (`alpha`, `beta`, the rates, a control), or `CL`, `CY`,
//! `Cl roll mom`, `Cm pitchmom`, `Cn yaw mom` (AVL's stability-axis rolling and yawing moments).
//! Angles are degrees in the file and radians here; the rates are AVL's stability-axis
//! $p'b/2V$, $qc/2V$, $r'b/2V$.

use crate::error::{GeometryError, Result};
use std::collections::BTreeMap;

/// What a constraint holds to its value.
#[derive(Debug, Clone, PartialEq)]
pub enum Constraint {
    /// Angle of attack, rad.
    Alpha,
    /// Sideslip, rad.
    Beta,
    /// Stability-axis roll rate $p'b/2V$.
    RollRate,
    /// Pitch rate $qc/2V$.
    PitchRate,
    /// Stability-axis yaw rate $r'b/2V$.
    YawRate,
    /// Lift coefficient.
    Lift,
    /// Side-force coefficient.
    Side,
    /// Stability-axis rolling moment $C_l'$.
    Roll,
    /// Pitching moment $C_m$.
    Pitch,
    /// Stability-axis yawing moment $C_n'$.
    Yaw,
    /// A control's deflection, rad.
    Control(String),
}

/// One run case.
#[derive(Debug, Clone, PartialEq)]
pub struct RunCase {
    /// Its number in the file (1-based) and name.
    pub number: usize,
    /// Its name.
    pub name: String,
    /// Each variable (`alpha`, `beta`, `pb/2V`, `qc/2V`, `rb/2V` or a control's name) with what
    /// it is solved for and the value (angles in rad).
    pub constraints: Vec<(String, Constraint, f64)>,
    /// The parameters as written (`velocity`, `density`, `CDo`, `Mach`, `bank`, …): value and unit.
    pub parameters: BTreeMap<String, (f64, String)>,
}

impl RunCase {
    /// A parameter's value, if the case gives it.
    pub fn parameter(&self, name: &str) -> Option<f64> {
        self.parameters.get(name).map(|p| p.0)
    }

    /// A parameter in SI units, from the unit written after it (`m/s`, `ft/s`, `kg/m^3`,
    /// `slug/ft^3`, `m/s^2`, `kg-m^2`, …: lengths, masses and times as a mass file names them).
    /// `None` if the case lacks it or its unit is not one of those.
    pub fn parameter_si(&self, name: &str) -> Option<f64> {
        let (value, unit) = self.parameters.get(name)?;
        Some(value * unit_factor(unit)?)
    }
}

/// The SI factor of a compound unit such as `kg/m^3` or `kg-m^2`: factors joined by `-` or `*`
/// multiply, those after a `/` divide, and `^n` raises one to a power. A blank unit is 1.
fn unit_factor(unit: &str) -> Option<f64> {
    let unit = unit.trim();
    if unit.is_empty() {
        return Some(1.0);
    }
    let mut parts = unit.split('/');
    let term = |text: &str| -> Option<f64> {
        text.split(['-', '*']).filter(|t| !t.is_empty()).try_fold(1.0, |acc, t| {
            let (base, power) = t.split_once('^').map_or((t, 1), |(b, p)| (b, p.parse::<i32>().unwrap_or(0)));
            (power != 0).then_some(())?;
            Some(acc * crate::avl_mass::si_factor(base)?.powi(power))
        })
    };
    let mut factor = term(parts.next()?)?;
    for p in parts {
        factor /= term(p)?;
    }
    Some(factor)
}

/// Reads the cases of a run file.
pub fn parse_run_cases(text: &str) -> Result<Vec<RunCase>> {
    let mut cases: Vec<RunCase> = Vec::new();
    for (index, line) in text.lines().enumerate() {
        let line_no = index + 1;
        let bad = |message: String| GeometryError::Avl { line: line_no, message };
        let trimmed = line.trim();
        if let Some(rest) = trimmed.strip_prefix("Run case") {
            let (number, name) =
                rest.split_once(':').ok_or_else(|| bad(format!("a run case without its name: {trimmed:?}")))?;
            let number = number.trim().parse().map_err(|_| bad(format!("a run case's number: {number:?}")))?;
            cases.push(RunCase {
                number,
                name: name.trim().to_string(),
                constraints: Vec::new(),
                parameters: BTreeMap::new(),
            });
            continue;
        }
        let Some(case) = cases.last_mut() else { continue };
        if let Some((variable, rest)) = trimmed.split_once("->") {
            let (constraint, value) =
                rest.split_once('=').ok_or_else(|| bad(format!("a constraint without \"=\": {trimmed:?}")))?;
            let value: f64 = value
                .split_whitespace()
                .next()
                .and_then(|v| v.parse().ok())
                .filter(|v: &f64| v.is_finite())
                .ok_or_else(|| bad(format!("a constraint's value: {value:?}")))?;
            let constraint = constraint.split_whitespace().collect::<Vec<_>>().join(" ");
            let angle = value.to_radians();
            let (constraint, value) = match constraint.as_str() {
                "alpha" => (Constraint::Alpha, angle),
                "beta" => (Constraint::Beta, angle),
                "pb/2V" => (Constraint::RollRate, value),
                "qc/2V" => (Constraint::PitchRate, value),
                "rb/2V" => (Constraint::YawRate, value),
                "CL" => (Constraint::Lift, value),
                "CY" => (Constraint::Side, value),
                "Cl roll mom" => (Constraint::Roll, value),
                "Cm pitchmom" => (Constraint::Pitch, value),
                "Cn yaw mom" => (Constraint::Yaw, value),
                control => (Constraint::Control(control.to_string()), angle),
            };
            case.constraints.push((variable.trim().to_string(), constraint, value));
        } else if let Some((name, rest)) = trimmed.split_once('=') {
            let mut words = rest.split_whitespace();
            let value = words.next().and_then(|v| v.parse::<f64>().ok());
            if let Some(value) = value {
                case.parameters.insert(name.trim().to_string(), (value, words.collect::<Vec<_>>().join(" ")));
            }
        }
    }
    if cases.is_empty() {
        return Err(GeometryError::Avl { line: 0, message: "no run case in the file".into() });
    }
    Ok(cases)
}

#[cfg(test)]
mod tests {
    use super::*;

    const RUN: &str = "\n ---------------------------------------------\n Run case  1:  0 deg. bank\n\n\
 alpha        ->  CL          =  0.700000\n beta         ->  Cl roll mom =   0.00000\n\
 pb/2V        ->  pb/2V       =   0.00000\n qc/2V        ->  qc/2V       =   0.117765E-02\n\
 rb/2V        ->  rb/2V       =   0.00000\n elevator     ->  Cm pitchmom =   0.00000\n\
 flap         ->  flap        =   5.00000\n\n alpha     =   2.68832     deg\n velocity  =   5.64806     m/s\n\
 CDo       =  0.170000E-01\n\n Run case  2:  level\n alpha        ->  alpha       =   3.0\n";

    #[test]
    fn reads_cases_constraints_and_parameters() {
        let cases = parse_run_cases(RUN).unwrap();
        assert_eq!(cases.len(), 2);
        let c = &cases[0];
        assert_eq!((c.number, c.name.as_str()), (1, "0 deg. bank"));
        assert_eq!(c.constraints.len(), 7);
        assert_eq!(c.constraints[0], ("alpha".to_string(), Constraint::Lift, 0.7));
        assert_eq!(c.constraints[1].1, Constraint::Roll);
        assert!((c.constraints[3].2 - 0.117765e-2).abs() < 1e-15);
        assert_eq!(c.constraints[6].1, Constraint::Control("flap".into()));
        assert!((c.constraints[6].2 - 5f64.to_radians()).abs() < 1e-15);
        assert!((c.parameter("velocity").unwrap() - 5.64806).abs() < 1e-12);
        assert_eq!(c.parameters["velocity"].1, "m/s");
        assert!((c.parameter_si("velocity").unwrap() - 5.64806).abs() < 1e-12);
        assert!((unit_factor("ft/s").unwrap() - 0.3048).abs() < 1e-15);
        assert!((unit_factor("slug/ft^3").unwrap() - 14.593_902_9 / 0.3048f64.powi(3)).abs() < 1e-9);
        assert!((unit_factor("kg-m^2").unwrap() - 1.0).abs() < 1e-15);
        assert!(unit_factor("furlong/fortnight").is_none());
        assert!((cases[1].constraints[0].2 - 3f64.to_radians()).abs() < 1e-15);
        assert!(parse_run_cases("nothing here").is_err());
        assert!(parse_run_cases(" Run case  1: x\n alpha -> CL = junk\n").is_err());
    }
}
