//! Coefficient tables over N morph parameters: multilinear interpolation reproduces every function
//! that is linear in each parameter, does not depend on the order of the axes, and stays within
//! the values it interpolates.

use morph_dynamics_core::coefficient::{Coefficient, Load, Variable};
use morph_dynamics_core::morph::MorphState;
use morph_dynamics_core::table::{Axis, Bounds, CoefficientTables, Grid};
use proptest::prelude::*;

const F: Coefficient = Coefficient::of(Load::Lift, Variable::Constant);

/// Strictly increasing axis values: a start and positive steps.
fn axis_values() -> impl Strategy<Value = Vec<f64>> {
    (-2.0..2.0f64, prop::collection::vec(0.05..1.5f64, 1..4)).prop_map(|(start, steps)| {
        let mut v = vec![start];
        for s in steps {
            v.push(v[v.len() - 1] + s);
        }
        v
    })
}

/// A function linear in each of `n` parameters: a sum over every subset of the parameters of a
/// coefficient times their product.
fn multilinear(coefficients: &[f64], x: &[f64]) -> f64 {
    coefficients
        .iter()
        .enumerate()
        .map(|(subset, c)| {
            c * x.iter().enumerate().filter(|(k, _)| subset >> k & 1 == 1).map(|(_, v)| v).product::<f64>()
        })
        .sum()
}

fn tables_of(axes: &[Vec<f64>], f: &dyn Fn(&[f64]) -> f64) -> CoefficientTables {
    let grid =
        Grid::new(axes.iter().enumerate().map(|(k, v)| Axis::new(&format!("p{k}"), v.clone()).unwrap()).collect())
            .unwrap();
    let mut t = CoefficientTables::new(grid);
    let values = t.node_states().iter().map(|s| f(s.values())).collect();
    t.insert(F, values).unwrap();
    t
}

/// A point inside the grid, at fractions `u` of each axis's range.
fn inside(axes: &[Vec<f64>], u: &[f64]) -> Vec<f64> {
    axes.iter().zip(u).map(|(a, u)| a[0] + u * (a[a.len() - 1] - a[0])).collect()
}

proptest! {
    #[test]
    fn multilinear_functions_are_reproduced(
        axes in prop::collection::vec(axis_values(), 1..5),
        coefficients in prop::collection::vec(-3.0..3.0f64, 16),
        u in prop::collection::vec(0.0..1.0f64, 4),
    ) {
        let c = &coefficients[..1 << axes.len()];
        let t = tables_of(&axes, &|x| multilinear(c, x));
        let x = inside(&axes, &u);
        let got = t.at(&F, &MorphState::new(&x).unwrap(), Bounds::Error).unwrap();
        let scale = 1.0 + c.iter().map(|v| v.abs()).sum::<f64>() * 4f64.powi(axes.len() as i32);
        prop_assert!((got - multilinear(c, &x)).abs() <= 1e-12 * scale, "{got} vs {}", multilinear(c, &x));
    }

    #[test]
    fn the_order_of_the_axes_does_not_matter(
        axes in prop::collection::vec(axis_values(), 2..5),
        u in prop::collection::vec(0.0..1.0f64, 4),
    ) {
        // A function that is not multilinear, so the interpolation error is not zero.
        let f = |x: &[f64]| x.iter().enumerate().map(|(k, v)| (v * (k as f64 + 1.0)).sin()).product::<f64>();
        let reversed: Vec<Vec<f64>> = axes.iter().rev().cloned().collect();
        let (t, r) = (tables_of(&axes, &f), tables_of(&reversed, &|x: &[f64]| {
            let back: Vec<f64> = x.iter().rev().copied().collect();
            f(&back)
        }));
        let x = inside(&axes, &u);
        let x_reversed: Vec<f64> = x.iter().rev().copied().collect();
        let a = t.at(&F, &MorphState::new(&x).unwrap(), Bounds::Error).unwrap();
        let b = r.at(&F, &MorphState::new(&x_reversed).unwrap(), Bounds::Error).unwrap();
        prop_assert!((a - b).abs() <= 1e-13, "{a} vs {b}");
    }

    #[test]
    fn values_stay_within_the_tabulated_range_even_clamped(
        axes in prop::collection::vec(axis_values(), 1..4),
        x in prop::collection::vec(-5.0..5.0f64, 3),
    ) {
        let f = |x: &[f64]| x.iter().map(|v| (3.0 * v).cos()).sum::<f64>();
        let t = tables_of(&axes, &f);
        let values = t.values(&F).unwrap();
        let (lo, hi) = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(*v), h.max(*v)));
        let state = MorphState::new(&x[..axes.len()]).unwrap();
        let v = t.at(&F, &state, Bounds::Clamp).unwrap();
        prop_assert!(v >= lo - 1e-12 && v <= hi + 1e-12);
        let outside = x[..axes.len()].iter().zip(&axes).any(|(v, a)| *v < a[0] || *v > a[a.len() - 1]);
        prop_assert_eq!(t.at(&F, &state, Bounds::Error).is_err(), outside);
    }
}

/// A grid with no axes is one node: a rigid aircraft's constant coefficients.
#[test]
fn a_grid_without_axes_holds_constants() {
    let mut t = CoefficientTables::new(Grid::new(Vec::new()).unwrap());
    assert_eq!(t.node_count(), 1);
    t.insert(F, vec![0.42]).unwrap();
    approx::assert_relative_eq!(t.at(&F, &MorphState::default(), Bounds::Error).unwrap(), 0.42);
    assert!(t.at(&F, &MorphState::from([0.0]), Bounds::Error).is_err());
}
