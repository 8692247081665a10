//! Morphing as a time-varying system: the frozen-time modes along a simulated trajectory, the
//! eigenvalues of $A(t)$ at each instant (the linearisation about the trajectory's own state, not
//! about a trim, with the morph's time-varying inertia in it), and their tracking through the
//! morph so that a mode keeps its name when two roots cross; the linear time-varying (LTV) model
//! $\delta\dot x = A(t)\\,\delta x$ along the trajectory and its prediction of a perturbation against the
//! frozen-time one, $\delta x(t) = e^{A(t_0)(t - t_0)}\delta x_0$; and a measure of how fast the system
//! changes against how fast its modes are, $\lVert\dot A\rVert / |\lambda|_\text{min}^2$.

use crate::error::Result;
use crate::longitudinal::linearize_longitudinal_at;
use crate::modes::{modes, Mode, ModeKind};
use morph_dynamics_core::aero::{AeroModel, Controls};
use morph_dynamics_core::aircraft::{Aircraft, State};
use morph_dynamics_core::integrate::rk4;
use nalgebra::{DMatrix, DVector};

/// The frozen-time modes at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct FrozenModes {
    /// Time, s.
    pub time: f64,
    /// The modes of $A(t)$, named.
    pub modes: Vec<Mode>,
}

/// The longitudinal $A(t)$ (states u, w, q, θ, h) at each `(time, state)` of a trajectory flown
/// with the controls `controls(t, x)`.
pub fn along_trajectory<A: AeroModel>(
    aircraft: &Aircraft<A>,
    times: &[f64],
    states: &[State],
    controls: &dyn Fn(f64, &State) -> Controls,
) -> Result<Vec<DMatrix<f64>>> {
    times.iter().zip(states).map(|(&t, x)| Ok(linearize_longitudinal_at(aircraft, x, &controls(t, x), t)?.a)).collect()
}

/// The longitudinal frozen-time modes at each `(time, state)` of a trajectory flown with the
/// controls `controls(t, x)`, tracked continuously ([`track`]).
pub fn frozen_modes<A: AeroModel>(
    aircraft: &Aircraft<A>,
    times: &[f64],
    states: &[State],
    controls: &dyn Fn(f64, &State) -> Controls,
) -> Result<Vec<FrozenModes>> {
    modes_of_sequence(times, &along_trajectory(aircraft, times, states, controls)?)
}

/// The tracked modes of a sequence of state matrices.
pub fn modes_of_sequence(times: &[f64], a: &[DMatrix<f64>]) -> Result<Vec<FrozenModes>> {
    let frozen =
        times.iter().zip(a).map(|(&time, a)| Ok(FrozenModes { time, modes: modes(a)? })).collect::<Result<Vec<_>>>()?;
    Ok(track(frozen))
}

/// The LTV model's response to `dx0` at `times[0]`: over each interval the exponential of the
/// interval's mean state matrix (second-order Magnus), $\delta x_{k+1} = e^{\frac12(A_k + A_{k+1})\Delta t_k}\delta x_k$.
pub fn ltv_response(times: &[f64], a: &[DMatrix<f64>], dx0: &DVector<f64>) -> Vec<DVector<f64>> {
    let mut out = vec![dx0.clone()];
    for k in 1..times.len().min(a.len()) {
        let step = ((&a[k - 1] + &a[k]) * (0.5 * (times[k] - times[k - 1]))).exp();
        let next = step * &out[k - 1];
        out.push(next);
    }
    out
}

/// The frozen-time model's response to `dx0` at `times[0]`: $A(t_0)$ held, $e^{A(t_0)(t - t_0)}\delta x_0$.
pub fn frozen_response(times: &[f64], a0: &DMatrix<f64>, dx0: &DVector<f64>) -> Vec<DVector<f64>> {
    times.iter().map(|&t| (a0 * (t - times[0])).exp() * dx0).collect()
}

/// How well the frozen-time and the LTV models predict a perturbation of a run: the nonlinear
/// model is flown again from the run's first state with the body-axis $w$ raised by `dw`, m/s
/// (RK4 at `step`, recording every `record_every`-th step, as the run was made so that the two
/// share their times), and each model's prediction of the longitudinal perturbation
/// $(u, w, q, \theta, h)$ is compared with it on the pitch rate, the fastest and the most sensitive
/// to the changing model: $\lVert q_\text{model} - q\rVert_2 / \lVert q\rVert_2$ over the times. `a` holds
/// the longitudinal $A(t)$ along the run ([`along_trajectory`]). Returns (frozen, LTV).
#[allow(clippy::too_many_arguments)] // the run, its linearisations and the perturbation's integration
pub fn prediction_errors<A: AeroModel>(
    aircraft: &Aircraft<A>,
    times: &[f64],
    states: &[State],
    a: &[DMatrix<f64>],
    controls: &Controls,
    dw: f64,
    step: f64,
    record_every: usize,
) -> Result<(f64, f64)> {
    let (Some(&t0), Some(&t1), Some(first)) = (times.first(), times.last(), states.first()) else {
        return Ok((0.0, 0.0));
    };
    let mut x0 = *first;
    x0[2] += dw;
    let perturbed = rk4(|t, x| aircraft.derivative(t, x, controls), t0, x0, t1, step, record_every)?;
    let lon = |x: &State| DVector::from_vec(vec![x[0], x[2], x[4], x[7], -x[11]]);
    let truth: Vec<DVector<f64>> = perturbed.states.iter().zip(states).map(|(p, n)| lon(p) - lon(n)).collect();
    let relative = |predicted: &[DVector<f64>]| {
        let (e, s) = predicted
            .iter()
            .zip(&truth)
            .fold((0.0, 0.0), |(e, s), (p, t)| (e + (p[2] - t[2]).powi(2), s + t[2].powi(2)));
        (e / s).sqrt()
    };
    Ok((relative(&frozen_response(times, &a[0], &truth[0])), relative(&ltv_response(times, a, &truth[0]))))
}

/// How fast the system changes against how fast its modes are, at each instant:
/// $\lVert\dot A\rVert_F / |\lambda|_\text{min}^2$ with $\dot A$ by differences of the sequence and
/// $|\lambda|_\text{min}$ the slowest non-neutral mode's frequency. Well below 1, the frozen-time
/// picture holds; near 1 or above, the modes change within a period of the slowest.
pub fn rate_ratio(frozen: &[FrozenModes], a: &[DMatrix<f64>]) -> Vec<f64> {
    let n = frozen.len().min(a.len());
    (0..n)
        .map(|k| {
            let (i, j) = (k.saturating_sub(1), (k + 1).min(n - 1));
            if j == i {
                return 0.0;
            }
            let rate = (&a[j] - &a[i]).norm() / (frozen[j].time - frozen[i].time);
            let slowest = frozen[k]
                .modes
                .iter()
                .filter(|m| m.kind != ModeKind::Neutral)
                .map(|m| m.natural_frequency)
                .fold(f64::INFINITY, f64::min);
            rate / (slowest * slowest)
        })
        .collect()
}

/// Carries each mode's name along the sequence: every instant's roots are matched to the previous
/// instant's by nearest eigenvalue (pairs of least distance first), and a matched root takes the
/// previous root's name; a root with no partner (a pair splitting into two real roots) keeps the
/// name the instant's own naming gave it.
pub fn track(mut frozen: Vec<FrozenModes>) -> Vec<FrozenModes> {
    for k in 1..frozen.len() {
        let (before, after) = frozen.split_at_mut(k);
        let (previous, current) = (&before[k - 1].modes, &mut after[0].modes);
        let mut pairs: Vec<(f64, usize, usize)> = previous
            .iter()
            .enumerate()
            .flat_map(|(i, p)| {
                current.iter().enumerate().map(move |(j, c)| ((p.eigenvalue - c.eigenvalue).norm(), i, j))
            })
            .collect();
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (mut used_previous, mut used_current) = (vec![false; previous.len()], vec![false; current.len()]);
        for (_, i, j) in pairs {
            if !used_previous[i] && !used_current[j] {
                used_previous[i] = true;
                used_current[j] = true;
                current[j].kind = previous[i].kind;
            }
        }
    }
    frozen
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modes::{eigen_modes, ModeKind};
    use nalgebra::DMatrix;

    /// Two oscillators whose frequencies cross: the names follow the roots, not their order.
    #[test]
    fn names_follow_the_roots_through_a_crossing() {
        let system = |w1: f64, w2: f64| {
            let (a, b) = ([0.0, 1.0, -w1 * w1, -0.2 * w1], [0.0, 1.0, -w2 * w2, -0.1 * w2]);
            DMatrix::from_row_slice(
                4,
                4,
                &[a[0], a[1], 0.0, 0.0, a[2], a[3], 0.0, 0.0, 0.0, 0.0, b[0], b[1], 0.0, 0.0, b[2], b[3]],
            )
        };
        let frozen: Vec<FrozenModes> = (0..=20)
            .map(|k| {
                let s = f64::from(k) / 20.0;
                FrozenModes { time: s, modes: modes(&system(3.0 - 2.0 * s, 1.5)).unwrap() }
            })
            .collect();
        // Unaided, the naming swaps where the first oscillator falls below the second.
        let end = &frozen[20].modes;
        let fast_at_end = end.iter().find(|m| m.kind == ModeKind::ShortPeriod).unwrap();
        assert!((fast_at_end.natural_frequency - 1.5).abs() < 1e-9);
        let tracked = track(frozen);
        let named = tracked[20].modes.iter().find(|m| m.kind == ModeKind::ShortPeriod).unwrap();
        assert!((named.natural_frequency - 1.0).abs() < 1e-9, "{named:?}");
        assert_eq!(eigen_modes(&system(1.0, 1.5)).unwrap().len(), 2);
    }
}
