//! Two-dimensional unsteady thin-aerofoil theory, the limit the unsteady lattice approaches as
//! the aspect ratio grows: Wagner's indicial lift, Theodorsen's harmonic lift and Garrick's thrust
//! of a plunging plate.

use nalgebra::Complex;
use std::f64::consts::PI;

/// Wagner's function $\phi(s)$, the circulatory lift after an impulsive start as a share of its
/// steady value, at $s$ semichords of travel ($s = 2Vt/c$), in R. T. Jones's approximation
/// $1 - 0.165\\,e^{-0.0455 s} - 0.335\\,e^{-0.3 s}$ (within 1 % of the exact function for $s > 0$).
pub fn wagner(s: f64) -> f64 {
    1.0 - 0.165 * (-0.0455 * s).exp() - 0.335 * (-0.3 * s).exp()
}

/// Theodorsen's function $C(k) = H_1^{(2)}(k) / \left(H_1^{(2)}(k) + i H_0^{(2)}(k)\right)$ at the
/// reduced frequency $k = \omega c / (2V) > 0$, from Bessel functions by quadrature (to about 1e-8).
pub fn theodorsen(k: f64) -> Complex<f64> {
    let hankel = |n: u32| Complex::new(bessel_j(n, k), -bessel_y(n, k));
    let h1 = hankel(1);
    let h0 = hankel(0);
    let i = Complex::<f64>::i();
    h1 / (h1 + i * h0)
}

/// Theodorsen's lift coefficient, as a complex amplitude of $e^{i\omega t}$, of a flat plate
/// pitching by $\theta_0 e^{i\omega t}$ about the point `pivot` chords aft of the leading edge and
/// plunging (up) by $h_0 e^{i\omega t}$ chords, at reduced frequency `k`: the circulatory part
/// $2\pi C(k)\\,[\theta - \dot h + (3/4 - x_p)\\,\dot\theta]$ and the apparent-mass part, in chords and
/// chord-transit times.
pub fn theodorsen_lift(k: f64, theta0: f64, h0: f64, pivot: f64) -> Complex<f64> {
    // In semichords b, semichord times τ = Vt/b and Theodorsen's a (the pivot aft of mid-chord in
    // semichords), CL = π(h'' + θ' − aθ'') + 2πC(k)(h' + θ + (1/2 − a)θ') with h down, d/dτ = ik.
    let a = 2.0 * pivot - 1.0;
    let d = Complex::new(0.0, k);
    let theta = Complex::new(theta0, 0.0);
    let h = Complex::new(-2.0 * h0, 0.0);
    let apparent = PI * (d * d * h + d * theta - a * d * d * theta);
    let circulatory = 2.0 * PI * theodorsen(k) * (d * h + theta + (0.5 - a) * d * theta);
    apparent + circulatory
}

/// Garrick's mean thrust coefficient (on the chord) of a flat plate plunging harmonically by
/// `h0` chords at reduced frequency `k` (I. E. Garrick, NACA Report 567, 1936): its leading-edge
/// suction, $4\pi k^2 h_0^2 \left(F^2 + G^2\right)$ with $C(k) = F + iG$. The quasi-steady suction
/// $2\pi\alpha^2$ of the plunge's induced angle $\alpha = \dot h/V$, averaged over a period and
/// reduced by the wake's $|C(k)|^2$.
pub fn garrick_thrust(k: f64, h0: f64) -> f64 {
    4.0 * PI * k * k * h0 * h0 * theodorsen(k).norm_sqr()
}

/// $J_n(x)$ by the trapezoidal rule over a full period of Bessel's integral (exponentially accurate).
fn bessel_j(n: u32, x: f64) -> f64 {
    const POINTS: usize = 128;
    let h = 2.0 * PI / POINTS as f64;
    (0..POINTS).map(|i| (n as f64 * i as f64 * h - x * (i as f64 * h).sin()).cos()).sum::<f64>() / POINTS as f64
}

/// $Y_n(x)$, $x > 0$, by Simpson's rule on its integral representation.
fn bessel_y(n: u32, x: f64) -> f64 {
    let nf = n as f64;
    let first = simpson(|t| (x * t.sin() - nf * t).sin(), 0.0, PI, 2000) / PI;
    let sign = if n.is_multiple_of(2) { 1.0 } else { -1.0 };
    // The integrand decays like exp(nt − x sinh t): stop where it is below 1e-16 of its peak.
    let mut end: f64 = 1.0;
    while x * end.sinh() - nf * end < 40.0 {
        end += 0.5;
    }
    let second = simpson(|t| ((nf * t).exp() + sign * (-nf * t).exp()) * (-x * t.sinh()).exp(), 0.0, end, 8000) / PI;
    first - second
}

fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, intervals: usize) -> f64 {
    let h = (b - a) / intervals as f64;
    let inner: f64 = (1..intervals).map(|i| f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 }).sum();
    (f(a) + f(b) + inner) * h / 3.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bessel_functions_match_tables() {
        // Abramowitz & Stegun, Table 9.1.
        assert!((bessel_j(0, 1.0) - 0.765_197_686_6).abs() < 1e-9);
        assert!((bessel_j(1, 1.0) - 0.440_050_585_7).abs() < 1e-9);
        assert!((bessel_y(0, 1.0) - 0.088_256_964_2).abs() < 1e-7);
        assert!((bessel_y(1, 1.0) + 0.781_212_821_3).abs() < 1e-7);
    }

    #[test]
    fn theodorsen_function_matches_its_tables() {
        // Bisplinghoff, Ashley & Halfman's table of F + iG.
        let c = theodorsen(0.1);
        assert!((c.re - 0.8319).abs() < 2e-4 && (c.im + 0.1723).abs() < 2e-4, "{c}");
        let c = theodorsen(0.5);
        assert!((c.re - 0.5979).abs() < 2e-4 && (c.im + 0.1507).abs() < 2e-4, "{c}");
        // The limits: quasi-steady at k → 0, one half at k → ∞.
        assert!((theodorsen(1e-3).re - 1.0).abs() < 0.01);
        assert!((theodorsen(50.0).re - 0.5).abs() < 0.01);
    }

    #[test]
    fn garrick_thrust_is_the_mean_quasi_steady_suction_at_low_frequency() {
        // As k → 0, C → 1: the mean of 2π(2k h0 sin ωt)² is 4π k² h0².
        let (k, h0) = (1e-4, 0.1);
        approx::assert_relative_eq!(garrick_thrust(k, h0), 4.0 * PI * k * k * h0 * h0, max_relative = 1e-3);
        // At k = 0.5, F = 0.5979 and G = −0.1507 (Theodorsen's table).
        approx::assert_relative_eq!(
            garrick_thrust(0.5, 1.0),
            PI * (0.5979f64.powi(2) + 0.1507f64.powi(2)),
            max_relative = 1e-3
        );
    }

    #[test]
    fn quasi_steady_pitch_lift_is_two_pi_theta() {
        let cl = theodorsen_lift(1e-4, 0.01, 0.0, 0.25);
        assert!((cl.re - 2.0 * PI * 0.01).abs() < 1e-4 && cl.im.abs() < 1e-4);
        // Wagner's function runs from one half to one.
        assert!((wagner(0.0) - 0.5).abs() < 1e-12 && (wagner(1e4) - 1.0).abs() < 1e-12);
    }
}
