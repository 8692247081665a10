//! Modal analysis: eigenvalues, natural frequency, damping ratio, period and time to half (or
//! double) amplitude, and the modes named: short period and phugoid in a longitudinal system
//! ([`modes`]), dutch roll, roll subsidence and spiral in a lateral-directional one
//! ([`lateral_modes`]), and both in a coupled system whose states are named ([`modes_by_states`]),
//! each mode given to the motion its eigenvector lives in.

use crate::error::{ControlError, Result};
use nalgebra::{Complex, DMatrix, DVector};

/// What a mode is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum ModeKind {
    /// The faster longitudinal oscillatory pair.
    ShortPeriod,
    /// One of the two real roots a heavily damped short period has split into.
    ShortPeriodReal,
    /// The slower longitudinal oscillatory pair.
    Phugoid,
    /// The lateral-directional oscillatory pair.
    DutchRoll,
    /// The fast real lateral root: roll subsidence.
    Roll,
    /// The slow real lateral root (stable or not).
    Spiral,
    /// Any other oscillatory pair.
    Oscillatory,
    /// A real root away from the origin.
    Real,
    /// A root at the origin (to 1e-9 of the largest root): a neutral direction such as altitude.
    Neutral,
}

impl ModeKind {
    /// The mode's name in outputs: `short_period` (for either kind), `phugoid`, `dutch_roll`,
    /// `roll`, `spiral`, `oscillatory`, `real` or `neutral`.
    pub fn name(self) -> &'static str {
        match self {
            ModeKind::ShortPeriod | ModeKind::ShortPeriodReal => "short_period",
            ModeKind::Phugoid => "phugoid",
            ModeKind::DutchRoll => "dutch_roll",
            ModeKind::Roll => "roll",
            ModeKind::Spiral => "spiral",
            ModeKind::Oscillatory => "oscillatory",
            ModeKind::Real => "real",
            ModeKind::Neutral => "neutral",
        }
    }
}

/// One eigenvalue and its characteristics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    /// The eigenvalue, 1/s.
    pub eigenvalue: Complex<f64>,
    /// Natural frequency $\omega_n = |\lambda|$, rad/s.
    pub natural_frequency: f64,
    /// Damping ratio $\zeta = -\mathrm{Re}\\,\lambda / |\lambda|$ (1 for a stable real root, 0 at the origin).
    pub damping_ratio: f64,
    /// Period $2\pi/|\mathrm{Im}\\,\lambda|$, s (`None` for a real root).
    pub period: Option<f64>,
    /// Time to half amplitude $\ln 2/(-\mathrm{Re}\\,\lambda)$ for a stable root, or to double amplitude
    /// $\ln 2/\mathrm{Re}\\,\lambda$ for an unstable one, s (`None` on the imaginary axis).
    pub time_to_half_or_double: Option<f64>,
    /// Whether it grows.
    pub unstable: bool,
    /// What it is.
    pub kind: ModeKind,
}

impl Mode {
    /// Its roots: the eigenvalue, and for a complex pair (stored once, imaginary part positive)
    /// its conjugate too.
    pub fn roots(&self) -> Vec<Complex<f64>> {
        let e = self.eigenvalue;
        if e.im != 0.0 {
            vec![e, e.conj()]
        } else {
            vec![e]
        }
    }
}

impl std::fmt::Display for Mode {
    /// `short_period: -16.720 ± 15.046i /s (wn 22.49 rad/s, zeta 0.743)` for a pair,
    /// `roll: -18.228 /s (half in 0.038 s)` for a real root (`doubles in` where it grows).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let name = self.kind.name();
        let (re, im) = (self.eigenvalue.re, self.eigenvalue.im);
        if im != 0.0 {
            write!(
                f,
                "{name}: {re:.3} ± {:.3}i /s (wn {:.2} rad/s, zeta {:.3})",
                im.abs(),
                self.natural_frequency,
                self.damping_ratio
            )
        } else {
            write!(f, "{name}: {re:.3} /s")?;
            match self.time_to_half_or_double {
                Some(t) if self.unstable => write!(f, " (doubles in {t:.3} s)"),
                Some(t) => write!(f, " (half in {t:.3} s)"),
                None => Ok(()),
            }
        }
    }
}

/// Every mode of `a`, unnamed (real, oscillatory or neutral), sorted by natural frequency
/// (descending); each complex pair once, with its positive-imaginary member. A matrix that is not
/// square, or holds a non-finite entry (on which the eigenvalue iteration would never converge),
/// is refused.
pub fn eigen_modes(a: &DMatrix<f64>) -> Result<Vec<Mode>> {
    if a.nrows() != a.ncols() {
        return Err(ControlError::Dimension {
            what: "columns of the state matrix (square)",
            expected: a.nrows(),
            found: a.ncols(),
        });
    }
    if a.iter().any(|v| !v.is_finite()) {
        return Err(ControlError::NonFinite("state matrix"));
    }
    let eigenvalues = a.complex_eigenvalues();
    let scale = eigenvalues.iter().map(|e| e.norm()).fold(0.0, f64::max).max(1e-300);
    let mut modes: Vec<Mode> = eigenvalues
        .iter()
        .filter(|e| !(e.im < 0.0 && e.im.abs() > 1e-9 * scale))
        .map(|&e| {
            let e = if e.im.abs() <= 1e-9 * scale { Complex::new(e.re, 0.0) } else { e };
            let wn = e.norm();
            let neutral = wn <= 1e-9 * scale;
            let rate = e.re;
            Mode {
                eigenvalue: e,
                natural_frequency: wn,
                damping_ratio: if neutral { 0.0 } else { -rate / wn },
                period: (e.im != 0.0).then(|| 2.0 * std::f64::consts::PI / e.im.abs()),
                time_to_half_or_double: (rate.abs() > 1e-12 * scale).then(|| std::f64::consts::LN_2 / rate.abs()),
                unstable: rate > 1e-12 * scale,
                kind: if neutral {
                    ModeKind::Neutral
                } else if e.im != 0.0 {
                    ModeKind::Oscillatory
                } else {
                    ModeKind::Real
                },
            }
        })
        .collect();
    modes.sort_by(|a, b| b.natural_frequency.total_cmp(&a.natural_frequency));
    Ok(modes)
}

/// The modes of a longitudinal system `a`, sorted by natural frequency (descending), with the
/// fastest oscillatory pair named short period and the slowest phugoid. A lone pair below two
/// faster real roots is the phugoid, and those roots are the short period split by heavy damping
/// ([`ModeKind::ShortPeriodReal`]), so every mode is listed under its name.
pub fn modes(a: &DMatrix<f64>) -> Result<Vec<Mode>> {
    let mut modes = eigen_modes(a)?;
    name_longitudinal(&mut modes);
    Ok(modes)
}

/// The modes of a lateral-directional system `a` (sideslip or side velocity, roll and yaw rates,
/// bank, possibly heading), sorted by natural frequency: the fastest oscillatory pair is the dutch
/// roll, the fastest stable real root the roll subsidence and the slowest real root the spiral.
pub fn lateral_modes(a: &DMatrix<f64>) -> Result<Vec<Mode>> {
    let mut modes = eigen_modes(a)?;
    name_lateral(&mut modes);
    Ok(modes)
}

/// States that belong to the lateral-directional motion, by name.
pub const LATERAL_STATES: [&str; 9] = ["v", "beta", "p", "r", "phi", "psi", "y", "v_mps", "beta_rad"];

/// The modes of a system whose states are named (`states[i]` for row `i`): each mode goes to the
/// longitudinal or the lateral-directional motion by where its eigenvector lives (the share of its
/// squared norm on [`LATERAL_STATES`]), and each group is named as [`modes`] and
/// [`lateral_modes`] name theirs. Mode names do not swap when two roots of the groups cross.
pub fn modes_by_states(a: &DMatrix<f64>, states: &[&str]) -> Result<Vec<Mode>> {
    if states.len() != a.nrows() {
        return Err(ControlError::Dimension { what: "state names", expected: a.nrows(), found: states.len() });
    }
    let all = eigen_modes(a)?;
    let lateral: Vec<bool> = states.iter().map(|s| LATERAL_STATES.contains(s)).collect();
    let (mut lon, mut lat): (Vec<Mode>, Vec<Mode>) = all.into_iter().partition(|m| {
        let v = eigenvector(a, m.eigenvalue);
        let total: f64 = v.iter().map(|c| c.norm_sqr()).sum();
        let on_lateral: f64 = v.iter().zip(&lateral).filter(|(_, &l)| l).map(|(c, _)| c.norm_sqr()).sum();
        !(on_lateral > 0.5 * total)
    });
    name_longitudinal(&mut lon);
    name_lateral(&mut lat);
    lon.extend(lat);
    lon.sort_by(|a, b| b.natural_frequency.total_cmp(&a.natural_frequency));
    Ok(lon)
}

/// An eigenvector of `a` for eigenvalue `lambda`, by two steps of inverse iteration with a slightly
/// shifted eigenvalue.
fn eigenvector(a: &DMatrix<f64>, lambda: Complex<f64>) -> DVector<Complex<f64>> {
    let n = a.nrows();
    let shift = lambda + Complex::new(1e-10 * (1.0 + lambda.norm()), 1e-11 * (1.0 + lambda.norm()));
    let m = DMatrix::from_fn(n, n, |i, j| {
        Complex::new(a[(i, j)], 0.0) - if i == j { shift } else { Complex::new(0.0, 0.0) }
    });
    let lu = m.lu();
    let mut v = DVector::from_element(n, Complex::new(1.0, 0.0));
    for _ in 0..2 {
        match lu.solve(&v) {
            Some(next) if next.iter().all(|c| c.re.is_finite() && c.im.is_finite()) => {
                let norm = next.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt().max(1e-300);
                v = next / Complex::new(norm, 0.0);
            }
            _ => break,
        }
    }
    v
}

fn name_longitudinal(modes: &mut [Mode]) {
    let oscillatory: Vec<usize> = (0..modes.len()).filter(|&i| modes[i].kind == ModeKind::Oscillatory).collect();
    match oscillatory.as_slice() {
        [] => {}
        // One pair: a phugoid when two faster real roots are there (a short period split by heavy
        // damping), a short period otherwise.
        [only] => {
            let faster: Vec<usize> = (0..modes.len())
                .filter(|&i| {
                    modes[i].kind == ModeKind::Real && modes[i].natural_frequency > modes[*only].natural_frequency
                })
                .collect();
            if faster.len() >= 2 {
                modes[*only].kind = ModeKind::Phugoid;
                for &i in &faster[..2] {
                    modes[i].kind = ModeKind::ShortPeriodReal;
                }
            } else {
                modes[*only].kind = ModeKind::ShortPeriod;
            }
        }
        [first, .., last] => {
            modes[*first].kind = ModeKind::ShortPeriod;
            modes[*last].kind = ModeKind::Phugoid;
        }
    }
}

fn name_lateral(modes: &mut [Mode]) {
    if let Some(i) = (0..modes.len()).find(|&i| modes[i].kind == ModeKind::Oscillatory) {
        modes[i].kind = ModeKind::DutchRoll;
    }
    let real: Vec<usize> = (0..modes.len()).filter(|&i| modes[i].kind == ModeKind::Real).collect();
    match real.as_slice() {
        [] => {}
        // A lone real root: the roll subsidence if it is stable and not slow beside the dutch roll.
        [only] => {
            let dutch = modes.iter().find(|m| m.kind == ModeKind::DutchRoll).map_or(0.0, |m| m.natural_frequency);
            let m = &mut modes[*only];
            m.kind = if !m.unstable && m.natural_frequency > 0.2 * dutch { ModeKind::Roll } else { ModeKind::Spiral };
        }
        [.., slowest] => {
            if let Some(&fastest_stable) = real.iter().find(|&&i| !modes[i].unstable && i != *slowest) {
                modes[fastest_stable].kind = ModeKind::Roll;
            }
            modes[*slowest].kind = ModeKind::Spiral;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// A lateral-directional system of a light aircraft's kind (dimensional derivatives of the size
    /// Nelson gives for the Navion: Y_β = −45.72 ft/s², L_β = −15.97, L_p = −8.4, L_r = 2.19,
    /// N_β = 4.549, N_p = −0.349, N_r = −0.76 in 1/s² and 1/s, u₀ = 176 ft/s): states (β, p, r, φ).
    fn lateral() -> DMatrix<f64> {
        let (u0, g) = (176.0, 32.2);
        DMatrix::from_row_slice(
            4,
            4,
            &[-45.72 / u0, 0.0, -1.0, g / u0, -15.97, -8.4, 2.19, 0.0, 4.549, -0.349, -0.76, 0.0, 0.0, 1.0, 0.0, 0.0],
        )
    }

    /// A mode prints its name, eigenvalue and characteristics.
    #[test]
    fn modes_print_their_name_and_eigenvalue() {
        let m = lateral_modes(&lateral()).unwrap();
        let text: Vec<String> = m.iter().map(|x| x.to_string()).collect();
        assert!(text.iter().any(|t| t.starts_with("roll: -8.433 /s (half in 0.082 s)")), "{text:?}");
        assert!(
            text.iter().any(|t| t.starts_with("dutch_roll: -0.489 ± 2.346i /s (wn 2.40 rad/s, zeta 0.204)")),
            "{text:?}"
        );
    }

    #[test]
    fn lateral_modes_are_named() {
        let m = lateral_modes(&lateral()).unwrap();
        let find = |k: ModeKind| m.iter().find(|x| x.kind == k).unwrap().eigenvalue;
        // Its roots (an independent eigenvalue solver, LAPACK through NumPy): −8.4327,
        // −0.4894 ± 2.3464i, −0.00821.
        assert_relative_eq!(find(ModeKind::Roll).re, -8.4327, epsilon = 1e-3);
        assert_relative_eq!(find(ModeKind::DutchRoll).re, -0.4894, epsilon = 1e-3);
        assert_relative_eq!(find(ModeKind::DutchRoll).im, 2.3464, epsilon = 1e-3);
        assert_relative_eq!(find(ModeKind::Spiral).re, -0.00821, epsilon = 1e-4);
        // The longitudinal labeller on it would call the dutch roll a short period.
        assert!(modes(&lateral()).unwrap().iter().any(|x| x.kind == ModeKind::ShortPeriod));
    }

    /// A coupled system of named states: each mode goes to the motion its eigenvector lives in,
    /// even where a lateral root is faster than a longitudinal one.
    #[test]
    fn modes_by_states_name_both_motions() {
        let lon = crate::longitudinal::DimensionalDerivatives::navion().a_matrix();
        let nl = lon.nrows();
        let mut a = DMatrix::zeros(nl + 4, nl + 4);
        a.view_mut((0, 0), (nl, nl)).copy_from(&lon);
        a.view_mut((nl, nl), (4, 4)).copy_from(&lateral());
        // A weak coupling, as in a slightly asymmetric flight.
        a[(0, nl + 1)] = 1e-3;
        a[(nl + 2, 2)] = 1e-3;
        let mut names = vec!["u", "w", "q", "theta", "h"];
        names.truncate(nl);
        names.extend(["beta", "p", "r", "phi"]);
        let m = modes_by_states(&a, &names).unwrap();
        for kind in [ModeKind::ShortPeriod, ModeKind::Phugoid, ModeKind::DutchRoll, ModeKind::Roll, ModeKind::Spiral] {
            assert_eq!(m.iter().filter(|x| x.kind == kind).count(), 1, "{kind:?}: {m:#?}");
        }
        assert!(modes_by_states(&a, &names[1..]).is_err());
    }

    #[test]
    fn a_split_short_period_is_listed_by_name() {
        // Two real roots faster than the one oscillatory pair.
        let a = DMatrix::from_row_slice(
            4,
            4,
            &[-19.0, 0.0, 0.0, 0.0, 0.0, -11.5, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -0.25, -0.13],
        );
        let m = modes(&a).unwrap();
        assert_eq!(m.iter().filter(|x| x.kind == ModeKind::ShortPeriodReal).count(), 2);
        assert_eq!(m.iter().filter(|x| x.kind == ModeKind::Phugoid).count(), 1);
    }

    #[test]
    fn refuses_non_finite_and_non_square_matrices() {
        // A NaN once made the eigenvalue iteration run forever.
        let mut a = DMatrix::identity(3, 3);
        a[(1, 2)] = f64::NAN;
        assert!(matches!(modes(&a), Err(ControlError::NonFinite(_))));
        a[(1, 2)] = f64::INFINITY;
        assert!(matches!(modes(&a), Err(ControlError::NonFinite(_))));
        assert!(matches!(modes(&DMatrix::zeros(2, 3)), Err(ControlError::Dimension { .. })));
    }

    #[test]
    fn second_order_pairs_and_a_neutral_root() {
        // Two decoupled oscillators (ωn = 3, ζ = 0.5 and ωn = 0.2, ζ = 0.1) and an integrator.
        let block = |wn: f64, z: f64| [0.0, 1.0, -wn * wn, -2.0 * z * wn];
        let (s, p) = (block(3.0, 0.5), block(0.2, 0.1));
        let a = DMatrix::from_row_slice(
            5,
            5,
            &[
                s[0], s[1], 0.0, 0.0, 0.0, s[2], s[3], 0.0, 0.0, 0.0, 0.0, 0.0, p[0], p[1], 0.0, 0.0, 0.0, p[2], p[3],
                0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
            ],
        );
        let m = modes(&a).unwrap();
        assert_eq!(m.len(), 3);
        assert_eq!(m[0].kind, ModeKind::ShortPeriod);
        assert_relative_eq!(m[0].natural_frequency, 3.0, epsilon = 1e-10);
        assert_relative_eq!(m[0].damping_ratio, 0.5, epsilon = 1e-10);
        assert_eq!(m[1].kind, ModeKind::Phugoid);
        assert_relative_eq!(m[1].damping_ratio, 0.1, epsilon = 1e-10);
        assert_relative_eq!(m[1].time_to_half_or_double.unwrap(), std::f64::consts::LN_2 / 0.02, max_relative = 1e-9);
        assert_eq!(m[2].kind, ModeKind::Neutral);
        assert!(m[2].damping_ratio.is_finite() && m[2].period.is_none() && m[2].time_to_half_or_double.is_none());
    }
}
