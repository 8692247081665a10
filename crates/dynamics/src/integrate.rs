//! Time integrators: fixed-step classical Runge–Kutta (order 4) and the adaptive Dormand–Prince
//! 5(4) pair with error control and dense output.
//!
//! A system is any `FnMut(t, &x) -> Result<ẋ>` on a fixed-size state. A step whose state or
//! derivative is not finite stops the run with [`DynamicsError::NonFinite`], naming the time and
//! the last good state.

use crate::error::{DynamicsError, Result};
use nalgebra::SVector;

/// A time history: the times and the states at them.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory<const N: usize> {
    /// Times, s.
    pub times: Vec<f64>,
    /// States.
    pub states: Vec<SVector<f64, N>>,
}

fn check<const N: usize>(what: &'static str, time: f64, x: &SVector<f64, N>, last: &SVector<f64, N>) -> Result<()> {
    if x.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(DynamicsError::NonFinite { what, time, state: last.iter().copied().collect() })
    }
}

/// Integrates from `t0` to `t1` with fixed steps of at most `step` (the last one shortened to land
/// on `t1`), recording every `record_every`-th step.
pub fn rk4<const N: usize, F>(
    mut f: F,
    t0: f64,
    x0: SVector<f64, N>,
    t1: f64,
    step: f64,
    record_every: usize,
) -> Result<Trajectory<N>>
where
    F: FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>>,
{
    crate::error::positive("step", step)?;
    if !(t1 >= t0) {
        return Err(DynamicsError::Backwards { start: t0, end: t1 });
    }
    let steps = ((t1 - t0) / step).ceil().max(1.0) as usize;
    let h = (t1 - t0) / steps as f64;
    let mut out = Trajectory { times: vec![t0], states: vec![x0] };
    let (mut t, mut x) = (t0, x0);
    check("initial state", t, &x, &x)?;
    for k in 1..=steps {
        // The end time is computed once, so the next step starts at exactly the time this one
        // ended (a model may cache by time).
        let t_next = t0 + k as f64 * h;
        let (step, middle) = (t_next - t, t + 0.5 * (t_next - t));
        let k1 = f(t, &x)?;
        check("derivative", t, &k1, &x)?;
        let k2 = f(middle, &(x + k1 * (0.5 * step)))?;
        let k3 = f(middle, &(x + k2 * (0.5 * step)))?;
        let k4 = f(t_next, &(x + k3 * step))?;
        let next = x + (k1 + 2.0 * k2 + 2.0 * k3 + k4) * (step / 6.0);
        t = t_next;
        check("state", t, &next, &x)?;
        x = next;
        if k % record_every.max(1) == 0 || k == steps {
            out.times.push(t);
            out.states.push(x);
        }
    }
    Ok(out)
}

/// Tolerances and limits of [`dormand_prince`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance.
    pub relative: f64,
    /// Absolute tolerance.
    pub absolute: f64,
    /// Largest step, s.
    pub max_step: f64,
    /// Smallest step before the run gives up, s.
    pub min_step: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self { relative: 1e-8, absolute: 1e-10, max_step: f64::INFINITY, min_step: 1e-12 }
    }
}

// Dormand & Prince (1980), RK5(4)7M.
const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];
/// Fifth-order weights minus the embedded fourth-order weights.
const E: [f64; 7] =
    [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];

/// Coefficients of the fourth-order continuous extension of the pair (Hairer, Nørsett & Wanner,
/// *Solving Ordinary Differential Equations I*, the `DOPRI5` dense output).
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// One accepted step, kept for dense output: $y(t + \theta h) = r_1 + \theta(r_2 + (1-\theta)(r_3 + \theta(r_4 + (1-\theta) r_5)))$.
#[derive(Debug, Clone, Copy)]
struct Segment<const N: usize> {
    t: f64,
    h: f64,
    r: [SVector<f64, N>; 5],
}

impl<const N: usize> Segment<N> {
    fn new(t: f64, h: f64, x0: &SVector<f64, N>, x1: &SVector<f64, N>, k: &[SVector<f64, N>; 7]) -> Self {
        let r2 = x1 - x0;
        let r3 = k[0] * h - r2;
        let r4 = r2 - k[6] * h - r3;
        let mut r5 = SVector::<f64, N>::zeros();
        for (kj, dj) in k.iter().zip(D) {
            r5 += kj * (dj * h);
        }
        Self { t, h, r: [*x0, r2, r3, r4, r5] }
    }

    fn at(&self, t: f64) -> SVector<f64, N> {
        let s = (t - self.t) / self.h;
        let [r1, r2, r3, r4, r5] = &self.r;
        r1 + (r2 + (r3 + (r4 + r5 * (1.0 - s)) * s) * (1.0 - s)) * s
    }
}

/// Integrates adaptively from `t0` to `t1`, returning the states at the requested `outputs`
/// times (dense output; each must lie in `[t0, t1]`, in increasing order).
pub fn dormand_prince<const N: usize, F>(
    mut f: F,
    t0: f64,
    x0: SVector<f64, N>,
    t1: f64,
    outputs: &[f64],
    tol: Tolerances,
) -> Result<Trajectory<N>>
where
    F: FnMut(f64, &SVector<f64, N>) -> Result<SVector<f64, N>>,
{
    if !(t1 >= t0) {
        return Err(DynamicsError::Backwards { start: t0, end: t1 });
    }
    if outputs.windows(2).any(|w| w[1] < w[0]) || outputs.iter().any(|&t| !(t0..=t1).contains(&t)) {
        return Err(DynamicsError::OutOfRange {
            name: "output time",
            value: f64::NAN,
            valid: "increasing, within [t0, t1]",
        });
    }
    check("initial state", t0, &x0, &x0)?;
    let mut out = Trajectory { times: Vec::with_capacity(outputs.len()), states: Vec::with_capacity(outputs.len()) };
    let mut next_output = 0;
    let (mut t, mut x) = (t0, x0);
    let mut fx = f(t, &x)?;
    check("derivative", t, &fx, &x)?;
    let scale =
        |x: &SVector<f64, N>, y: &SVector<f64, N>, i: usize| tol.absolute + tol.relative * x[i].abs().max(y[i].abs());
    let mut h = {
        let d0 = (0..N).map(|i| (x[i] / scale(&x, &x, i)).powi(2)).sum::<f64>().sqrt();
        let d1 = (0..N).map(|i| (fx[i] / scale(&x, &x, i)).powi(2)).sum::<f64>().sqrt();
        let guess = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
        guess.min(tol.max_step).min((t1 - t0).max(1e-12))
    };
    while next_output < outputs.len() && outputs[next_output] <= t0 {
        out.times.push(outputs[next_output]);
        out.states.push(x0);
        next_output += 1;
    }
    while t < t1 {
        h = h.min(t1 - t).min(tol.max_step);
        if h < tol.min_step {
            return Err(DynamicsError::StepTooSmall { time: t, step: h });
        }
        let mut k = [fx; 7];
        // The last stage is taken at the fifth-order solution (first same as last), so its state
        // is the step's result.
        let mut next = x;
        for s in 1..7 {
            let mut xs = x;
            for (j, kj) in k.iter().enumerate().take(s) {
                if A[s][j] != 0.0 {
                    xs += kj * (A[s][j] * h);
                }
            }
            k[s] = f(t + C[s] * h, &xs)?;
            if k[s].iter().any(|v| !v.is_finite()) {
                k[s] = SVector::repeat(f64::NAN);
                break;
            }
            next = xs;
        }
        let mut error = SVector::<f64, N>::zeros();
        for (j, kj) in k.iter().enumerate() {
            error += kj * (E[j] * h);
        }
        let norm = (0..N).map(|i| (error[i] / scale(&x, &next, i)).powi(2)).sum::<f64>().sqrt() / (N as f64).sqrt();
        if !norm.is_finite() {
            h *= 0.2;
            if h < tol.min_step {
                return Err(DynamicsError::NonFinite { what: "state", time: t, state: x.iter().copied().collect() });
            }
            continue;
        }
        if norm <= 1.0 {
            let segment = Segment::new(t, h, &x, &next, &k);
            while next_output < outputs.len() && outputs[next_output] <= t + h {
                out.times.push(outputs[next_output]);
                out.states.push(segment.at(outputs[next_output]));
                next_output += 1;
            }
            t += h;
            x = next;
            fx = k[6];
        }
        h *= (0.9 * norm.max(1e-10).powf(-0.2)).clamp(0.2, 5.0);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    /// The harmonic oscillator x'' = −x: x = cos t.
    fn oscillator(_: f64, x: &Vector2<f64>) -> Result<Vector2<f64>> {
        Ok(Vector2::new(x[1], -x[0]))
    }

    #[test]
    fn rk4_has_order_four() {
        let error = |h: f64| {
            (rk4(oscillator, 0.0, Vector2::new(1.0, 0.0), 10.0, h, 1_000_000).unwrap().states.last().unwrap()[0]
                - 10f64.cos())
            .abs()
        };
        let order = (error(0.1) / error(0.05)).log2();
        assert!((order - 4.0).abs() < 0.15, "observed order {order}");
    }

    #[test]
    fn dormand_prince_meets_its_tolerance() {
        let outputs: Vec<f64> = (0..=20).map(|i| f64::from(i) * 0.5).collect();
        for rtol in [1e-6, 1e-9] {
            let tol = Tolerances { relative: rtol, absolute: rtol, ..Default::default() };
            let run = dormand_prince(oscillator, 0.0, Vector2::new(1.0, 0.0), 10.0, &outputs, tol).unwrap();
            for (t, x) in run.times.iter().zip(&run.states) {
                assert!((x[0] - t.cos()).abs() < 100.0 * rtol, "t = {t}: {}", x[0] - t.cos());
            }
        }
    }

    #[test]
    fn blow_up_is_a_typed_error() {
        let explode = |_: f64, x: &Vector2<f64>| Ok(Vector2::new(x[0] * x[0], 0.0));
        let err = rk4(explode, 0.0, Vector2::new(1.0, 0.0), 2.0, 0.01, 1).unwrap_err();
        assert!(matches!(err, DynamicsError::NonFinite { time, .. } if time > 0.9 && time < 1.1), "{err:?}");
        let err = dormand_prince(explode, 0.0, Vector2::new(1.0, 0.0), 2.0, &[], Tolerances::default()).unwrap_err();
        assert!(matches!(err, DynamicsError::NonFinite { .. } | DynamicsError::StepTooSmall { .. }), "{err:?}");
        assert!(rk4(oscillator, 1.0, Vector2::zeros(), 0.0, 0.1, 1).is_err());
    }
}
