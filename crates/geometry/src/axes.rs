//! The two sets of axes the workspace speaks: the geometry's (AVL's: x aft, y right, z up), in
//! which every shape, lattice and mesh is given, and flight mechanics' body axes (x forward,
//! y right, z down), in which the flight model's state, forces and moments are. One is the other
//! turned half a revolution about y, so a vector changes by negating its x and z components, and a
//! tensor by the same turn on both sides. These two functions are the only place that turn is
//! written.

use nalgebra::{Matrix3, Vector3};

/// A vector in the other set of axes: geometry to body axes, or body to geometry axes (the turn
/// is its own inverse).
#[inline]
pub fn flip(v: Vector3<f64>) -> Vector3<f64> {
    Vector3::new(-v.x, v.y, -v.z)
}

/// A second-order tensor (an inertia) in the other set of axes: $T I T$ with
/// $T = \operatorname{diag}(-1, 1, -1)$, which negates the xy and yz products and keeps the rest.
pub fn flip_tensor(i: &Matrix3<f64>) -> Matrix3<f64> {
    let t = Matrix3::from_diagonal(&Vector3::new(-1.0, 1.0, -1.0));
    t * i * t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_turn_is_its_own_inverse_and_keeps_lengths_and_products() {
        let v = Vector3::new(0.3, -1.2, 2.5);
        assert_eq!(flip(flip(v)), v);
        assert!((flip(v).norm() - v.norm()).abs() < 1e-15);
        // A proper rotation: cross products turn with the vectors.
        let w = Vector3::new(-0.7, 0.4, 0.1);
        assert!((flip(v.cross(&w)) - flip(v).cross(&flip(w))).norm() < 1e-15);
        let i = Matrix3::new(2.0, -0.1, 0.3, -0.1, 3.0, 0.2, 0.3, 0.2, 4.0);
        assert_eq!(flip_tensor(&flip_tensor(&i)), i);
        // The tensor turns as the vectors it acts on.
        assert!((flip_tensor(&i) * flip(w) - flip(i * w)).norm() < 1e-15);
    }
}
