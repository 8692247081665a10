//! Rigid bodies with moving parts: their mass state in body axes and the equations of motion about a
//! body-fixed reference point $O$.
//!
//! With the first moment $\mathbf S = \sum m_i\boldsymbol\rho_i = m\\,\mathbf r_{cg}$, the inertia
//! $I_O$ (the parts' own inertias included), the relative angular momentum
//! $\mathbf h = \sum m_i\\,\boldsymbol\rho_i\times\dot{\boldsymbol\rho}_i + \sum_k J_k\boldsymbol\Omega_k$ and
//! $\mathbf a_O = \dot{\mathbf v}_O + \boldsymbol\omega\times\mathbf v_O$ (dots are body-axis derivatives):
//! $$\mathbf F = m\\,\mathbf a_O + \dot{\boldsymbol\omega}\times\mathbf S + \boldsymbol\omega\times(\boldsymbol\omega\times\mathbf S) + 2\boldsymbol\omega\times\dot{\mathbf S} + \ddot{\mathbf S},$$
//! $$\mathbf M_O = I_O\dot{\boldsymbol\omega} + \dot I_O\boldsymbol\omega + \boldsymbol\omega\times I_O\boldsymbol\omega + \dot{\mathbf h} + \boldsymbol\omega\times\mathbf h + \mathbf S\times\mathbf a_O,$$
//! solved together as one 6 × 6 system for $(\dot{\mathbf v}_O, \dot{\boldsymbol\omega})$
//! ([`MassState::accelerations`]). Henry & Pines's moment equations (their Eq. 5,
//! $\mathbf M = I\dot{\boldsymbol\omega} + \dot I\boldsymbol\omega + \boldsymbol\omega\times I\boldsymbol\omega$
//! about a fixed centre of gravity) are the special case $\mathbf S = 0$, $\mathbf h = 0$
//! ([`MassState::plain_accelerations`]).

use crate::error::{finite, positive, DynamicsError, Result};
use crate::schedule::{Sample, Schedule};
use nalgebra::{Matrix3, Matrix6, Rotation3, Unit, Vector3, Vector6};

/// The mass distribution of a body with moving parts at one instant, in body axes about `O`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassState {
    /// Total mass, kg.
    pub mass: f64,
    /// First moment $\mathbf S = m\\,\mathbf r_{cg}$, kg·m.
    pub first_moment: Vector3<f64>,
    /// $\dot{\mathbf S}$, kg·m/s.
    pub first_moment_rate: Vector3<f64>,
    /// $\ddot{\mathbf S}$, kg·m/s².
    pub first_moment_acceleration: Vector3<f64>,
    /// Inertia about O, kg·m².
    pub inertia: Matrix3<f64>,
    /// $\dot I_O$, kg·m²/s.
    pub inertia_rate: Matrix3<f64>,
    /// Relative angular momentum $\mathbf h$, kg·m²/s.
    pub relative_momentum: Vector3<f64>,
    /// $\dot{\mathbf h}$, kg·m²/s².
    pub relative_momentum_rate: Vector3<f64>,
}

impl MassState {
    /// A rigid body without moving parts.
    pub fn rigid(mass: f64, cg: Vector3<f64>, inertia_cg: Matrix3<f64>) -> Self {
        Self {
            mass,
            first_moment: mass * cg,
            first_moment_rate: Vector3::zeros(),
            first_moment_acceleration: Vector3::zeros(),
            inertia: inertia_cg + point_inertia(mass, cg),
            inertia_rate: Matrix3::zeros(),
            relative_momentum: Vector3::zeros(),
            relative_momentum_rate: Vector3::zeros(),
        }
    }

    /// The centre of gravity, m.
    #[inline]
    pub fn cg(&self) -> Vector3<f64> {
        self.first_moment / self.mass
    }

    /// $(\dot{\mathbf v}_O, \dot{\boldsymbol\omega})$ from the force and the moment about O (body axes).
    ///
    /// The 6 × 6 mass matrix $\begin{bmatrix} mE & -[\mathbf S]_\times\\ [\mathbf S]_\times & I_O\end{bmatrix}$ is
    /// symmetric positive definite. When the centre of gravity is near O, $\dot{\mathbf v}_O$ is
    /// eliminated first: the Schur complement $I_O + [\mathbf S]_\times^2/m = I_{cg}$ gives
    /// $\dot{\boldsymbol\omega} = I_{cg}^{-1}(\mathbf m - \mathbf S\times\mathbf f/m)$ and
    /// $\dot{\mathbf v}_O = (\mathbf f + \mathbf S\times\dot{\boldsymbol\omega})/m$; otherwise (or for a badly
    /// conditioned $I_{cg}$) the whole system is factorised.
    #[inline]
    pub fn accelerations(
        &self,
        v: &Vector3<f64>,
        w: &Vector3<f64>,
        force: &Vector3<f64>,
        moment: &Vector3<f64>,
    ) -> Result<(Vector3<f64>, Vector3<f64>)> {
        let (m, s, i) = (self.mass, self.first_moment, self.inertia);
        let skew = s.cross_matrix();
        let wv = w.cross(v);
        let f = force
            - m * wv
            - w.cross(&w.cross(&s))
            - 2.0 * w.cross(&self.first_moment_rate)
            - self.first_moment_acceleration;
        let h = self.relative_momentum;
        let mo = moment
            - self.inertia_rate * w
            - w.cross(&(i * w))
            - self.relative_momentum_rate
            - w.cross(&h)
            - s.cross(&wv);
        // With the centre of gravity near O, eliminate v̇: the Schur complement I_O + [S]ײ/m is the
        // inertia about the centre of gravity, and the 3 × 3 solve is cheap and well conditioned.
        if s.norm_squared() / m <= 0.25 * i.trace() {
            let c = i + skew * skew / m;
            // The symmetric 3 × 3 inverse by cofactors, when well conditioned (its determinant not
            // small against the product of the diagonal, which bounds it for a positive definite
            // matrix).
            let cofactor = [
                c[(1, 1)] * c[(2, 2)] - c[(1, 2)] * c[(1, 2)],
                c[(0, 2)] * c[(1, 2)] - c[(0, 1)] * c[(2, 2)],
                c[(0, 1)] * c[(1, 2)] - c[(0, 2)] * c[(1, 1)],
                c[(0, 0)] * c[(2, 2)] - c[(0, 2)] * c[(0, 2)],
                c[(0, 1)] * c[(0, 2)] - c[(0, 0)] * c[(1, 2)],
                c[(0, 0)] * c[(1, 1)] - c[(0, 1)] * c[(0, 1)],
            ];
            let det = c[(0, 0)] * cofactor[0] + c[(0, 1)] * cofactor[1] + c[(0, 2)] * cofactor[2];
            if det > 1e-2 * c[(0, 0)] * c[(1, 1)] * c[(2, 2)] && c[(0, 0)] > 0.0 && c[(1, 1)] > 0.0 && c[(2, 2)] > 0.0 {
                let [a, b, d, e, g, h] = cofactor;
                let adjugate = Matrix3::new(a, b, d, b, e, g, d, g, h);
                let wdot = adjugate * (mo - s.cross(&f) / m) / det;
                return Ok(((f + s.cross(&wdot)) / m, wdot));
            }
        }
        let mut a = Matrix6::zeros();
        a.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * m));
        a.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-skew));
        a.fixed_view_mut::<3, 3>(3, 0).copy_from(&skew);
        a.fixed_view_mut::<3, 3>(3, 3).copy_from(&i);
        let b = Vector6::new(f.x, f.y, f.z, mo.x, mo.y, mo.z);
        // The mass matrix is symmetric positive definite (it is the kinetic energy's quadratic form).
        let x = a.cholesky().ok_or(DynamicsError::SingularMassMatrix)?.solve(&b);
        Ok((x.fixed_rows::<3>(0).into(), x.fixed_rows::<3>(3).into()))
    }

    /// The same with Henry & Pines's moment equation (their Eq. 5) about a centre of gravity taken as
    /// fixed at O: $\dot{\mathbf v} = \mathbf F/m - \boldsymbol\omega\times\mathbf v$,
    /// $I\dot{\boldsymbol\omega} = \mathbf M - \dot I\boldsymbol\omega - \boldsymbol\omega\times I\boldsymbol\omega$.
    /// It ignores the motion of the centre of gravity and the parts' relative momentum.
    pub fn plain_accelerations(
        &self,
        v: &Vector3<f64>,
        w: &Vector3<f64>,
        force: &Vector3<f64>,
        moment: &Vector3<f64>,
    ) -> Result<(Vector3<f64>, Vector3<f64>)> {
        let i = self.inertia;
        let rhs = moment - self.inertia_rate * w - w.cross(&(i * w));
        let wdot = i.lu().solve(&rhs).ok_or(DynamicsError::SingularMassMatrix)?;
        Ok((force / self.mass - w.cross(v), wdot))
    }

    /// Angular momentum about O in body axes, $\mathbf S\times\mathbf v_O + I_O\boldsymbol\omega + \mathbf h$.
    pub fn angular_momentum(&self, v: &Vector3<f64>, w: &Vector3<f64>) -> Vector3<f64> {
        self.first_moment.cross(v) + self.inertia * w + self.relative_momentum
    }

    /// Linear momentum in body axes, $m\mathbf v_O + \boldsymbol\omega\times\mathbf S + \dot{\mathbf S}$.
    pub fn linear_momentum(&self, v: &Vector3<f64>, w: &Vector3<f64>) -> Vector3<f64> {
        self.mass * v + w.cross(&self.first_moment) + self.first_moment_rate
    }
}

/// Henry & Pines's Eq. 18, the morphing terms of a half-wing section of mass `section_mass` whose
/// centre of gravity is at $y_0 + \delta y$ on the y axis through the aircraft's fixed cg, extending at
/// $\dot{\delta y}$: $(\Delta L, \Delta M, \Delta N) = (2 m_s (y_0+\delta y)\dot{\delta y}\\,p,\ 0,\ 2 m_s (y_0+\delta y)\dot{\delta y}\\,r)$.
pub fn henry_pines_terms(section_mass: f64, y0: f64, dy: f64, dy_rate: f64, rates: &Vector3<f64>) -> Vector3<f64> {
    let k = 2.0 * section_mass * (y0 + dy) * dy_rate;
    Vector3::new(k * rates.x, 0.0, k * rates.z)
}

/// $m(|\mathbf r|^2E - \mathbf r\mathbf r^\mathsf T)$.
pub fn point_inertia(mass: f64, r: Vector3<f64>) -> Matrix3<f64> {
    mass * (Matrix3::identity() * r.norm_squared() - r * r.transpose())
}

/// Checks a symmetric inertia tensor: positive definite, with every principal moment no larger
/// than the sum of the other two (the triangle inequality every real body satisfies).
pub fn check_inertia(part: &str, inertia: &Matrix3<f64>) -> Result<()> {
    let fail = |reason| Err(DynamicsError::Inertia { part: part.to_string(), reason });
    if inertia.iter().any(|x| !x.is_finite()) {
        return fail("non-finite entries");
    }
    if (inertia - inertia.transpose()).norm() > 1e-12 * inertia.norm().max(1e-300) {
        return fail("not symmetric");
    }
    let e = inertia.symmetric_eigenvalues();
    if e.iter().any(|&x| x < 0.0) {
        return fail("not positive semi-definite");
    }
    let sum = e.sum();
    if e.iter().any(|&x| x > 0.5 * sum * (1.0 + 1e-12)) {
        return fail("a principal moment exceeds the sum of the other two");
    }
    Ok(())
}

/// How a part's centre moves relative to the body.
// A moving part's schedules can be paths of many segments (a kilobyte each); the parts are few,
// built once and read in place, so the fixed variant's spare room costs nothing that matters.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum Motion {
    /// Fixed at a point, m.
    Fixed(Vector3<f64>),
    /// At `base + direction · s(t)`: a sliding tray, a telescoping wing section.
    Slide {
        /// Position when the schedule's value is zero, m.
        base: Vector3<f64>,
        /// Displacement per unit of the schedule.
        direction: Vector3<f64>,
        /// The schedule.
        schedule: Schedule,
    },
    /// Turned by the angle θ(t) about `axis` through `pivot`; the part's own axes turn with it.
    /// Its centre is at `arm + slide·s(t)` in the turning frame, so a wing section can telescope
    /// along a spar that pivots (`slide` zero for a plain pivot).
    Pivot {
        /// The pivot, m.
        pivot: Vector3<f64>,
        /// The centre relative to the pivot at θ = 0 and s = 0, m.
        arm: Vector3<f64>,
        /// The rotation axis (normalised here).
        axis: Vector3<f64>,
        /// The angle's schedule, rad.
        schedule: Schedule,
        /// Displacement of the centre along the turning arm per unit of `extension`.
        slide: Vector3<f64>,
        /// The extension's schedule.
        extension: Schedule,
    },
}

/// A part of the body: a mass with its own inertia about its centre, and its motion.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// A name for errors and reports.
    pub name: String,
    /// Mass, kg.
    pub mass: f64,
    /// Own inertia about its centre, body axes at zero angle, kg·m².
    pub inertia: Matrix3<f64>,
    /// Its motion.
    pub motion: Motion,
}

impl Part {
    /// A point mass.
    pub fn point(name: &str, mass: f64, motion: Motion) -> Self {
        Self { name: name.to_string(), mass, inertia: Matrix3::zeros(), motion }
    }
}

/// A body made of parts, some moving.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Body {
    parts: Vec<Part>,
    memo: Memo,
}

/// The last two mass states computed, by time: a Runge–Kutta step asks for the same times more
/// than once (its two midpoint stages, and the end of one step is the start of the next).
///
/// It also keeps the last state at rest (no schedule moving) with its schedules' values: between
/// morphs the mass state does not change, whatever the time.
type Memo = crate::memo::Memo<MemoEntries>;

#[derive(Default)]
struct MemoEntries {
    recent: [Option<(f64, MassState)>; 2],
    /// The entry of `recent` the next new time replaces (the older one).
    older: usize,
    rest: Option<(Vec<f64>, MassState)>,
    values: Vec<f64>,
}

/// A part's kinematics relative to the body at an instant.
struct PartState {
    position: Vector3<f64>,
    velocity: Vector3<f64>,
    acceleration: Vector3<f64>,
    inertia: Matrix3<f64>,
    inertia_rate: Matrix3<f64>,
    spin: Vector3<f64>,
    spin_rate: Vector3<f64>,
}

impl Body {
    /// A body from its parts: masses positive, own inertias physical, motions finite.
    pub fn new(parts: Vec<Part>) -> Result<Self> {
        if parts.is_empty() {
            return Err(DynamicsError::OutOfRange { name: "number of parts", value: 0.0, valid: "at least one" });
        }
        for p in &parts {
            positive("part mass", p.mass)?;
            check_inertia(&p.name, &p.inertia)?;
            let vectors: Vec<Vector3<f64>> = match &p.motion {
                Motion::Fixed(r) => vec![*r],
                Motion::Slide { base, direction, .. } => vec![*base, *direction],
                Motion::Pivot { pivot, arm, axis, slide, .. } => {
                    positive("pivot axis length", axis.norm())?;
                    vec![*pivot, *arm, *axis, *slide]
                }
            };
            for v in vectors.iter().flat_map(|v| v.iter()) {
                finite("part position", *v)?;
            }
        }
        Ok(Self { parts, memo: Memo::default() })
    }

    /// The parts.
    pub fn parts(&self) -> &[Part] {
        &self.parts
    }

    fn part_state(part: &Part, t: f64) -> PartState {
        let fixed = |position: Vector3<f64>, velocity, acceleration| PartState {
            position,
            velocity,
            acceleration,
            inertia: part.inertia,
            inertia_rate: Matrix3::zeros(),
            spin: Vector3::zeros(),
            spin_rate: Vector3::zeros(),
        };
        match &part.motion {
            Motion::Fixed(r) => fixed(*r, Vector3::zeros(), Vector3::zeros()),
            Motion::Slide { base, direction, schedule } => {
                let Sample { value, rate, acceleration } = schedule.at(t);
                fixed(base + direction * value, direction * rate, direction * acceleration)
            }
            Motion::Pivot { pivot, arm, axis, schedule, slide, extension } => {
                let Sample { value, rate, acceleration } = schedule.at(t);
                let e = extension.at(t);
                let a = Unit::new_normalize(*axis);
                let rotation = Rotation3::from_axis_angle(&a, value).into_inner();
                let (arm, arm_rate, arm_acceleration) =
                    (rotation * (arm + slide * e.value), rotation * slide * e.rate, rotation * slide * e.acceleration);
                let a = a.into_inner();
                let inertia = rotation * part.inertia * rotation.transpose();
                let skew = a.cross_matrix();
                PartState {
                    position: pivot + arm,
                    velocity: rate * a.cross(&arm) + arm_rate,
                    acceleration: acceleration * a.cross(&arm)
                        + rate * rate * a.cross(&a.cross(&arm))
                        + 2.0 * rate * a.cross(&arm_rate)
                        + arm_acceleration,
                    inertia,
                    inertia_rate: rate * (skew * inertia - inertia * skew),
                    spin: rate * a,
                    spin_rate: acceleration * a,
                }
            }
        }
    }

    /// The mass state at time `t`, about the body-axis origin.
    #[inline]
    pub fn mass_state(&self, t: f64) -> MassState {
        // A busy memo (another thread) is passed by, not waited for.
        self.memo.try_with(|memo| self.remembered_mass_state(memo, t)).unwrap_or_else(|| self.compute_mass_state(t))
    }

    /// [`Self::mass_state`] through the memo.
    #[inline]
    fn remembered_mass_state(&self, memo: &mut MemoEntries, t: f64) -> MassState {
        if let Some((_, m)) = memo.recent.iter().flatten().find(|(time, _)| time.to_bits() == t.to_bits()) {
            return *m;
        }
        let mut values = std::mem::take(&mut memo.values);
        let at_rest = self.schedule_values(t, &mut values);
        let m = match &memo.rest {
            Some((v, m)) if at_rest && *v == values => *m,
            _ => {
                let m = self.compute_mass_state(t);
                if at_rest {
                    memo.rest = Some((values.clone(), m));
                }
                m
            }
        };
        memo.values = values;
        let older = memo.older;
        memo.recent[older] = Some((t, m));
        memo.older = 1 - older;
        m
    }

    /// Every schedule's value at `t` into `values`; whether all of them are at rest.
    fn schedule_values(&self, t: f64, values: &mut Vec<f64>) -> bool {
        values.clear();
        let mut rest = true;
        for part in &self.parts {
            let schedules: &[&Schedule] = match &part.motion {
                Motion::Fixed(_) => &[],
                Motion::Slide { schedule, .. } => &[schedule],
                Motion::Pivot { schedule, extension, .. } => &[schedule, extension],
            };
            for s in schedules {
                let sample = s.at(t);
                rest &= sample.rate == 0.0 && sample.acceleration == 0.0;
                values.push(sample.value);
            }
        }
        rest
    }

    fn compute_mass_state(&self, t: f64) -> MassState {
        let mut m = MassState {
            mass: 0.0,
            first_moment: Vector3::zeros(),
            first_moment_rate: Vector3::zeros(),
            first_moment_acceleration: Vector3::zeros(),
            inertia: Matrix3::zeros(),
            inertia_rate: Matrix3::zeros(),
            relative_momentum: Vector3::zeros(),
            relative_momentum_rate: Vector3::zeros(),
        };
        for part in &self.parts {
            let s = Self::part_state(part, t);
            let (mass, r, v) = (part.mass, s.position, s.velocity);
            m.mass += mass;
            m.first_moment += mass * r;
            m.first_moment_rate += mass * v;
            m.first_moment_acceleration += mass * s.acceleration;
            m.inertia += s.inertia + point_inertia(mass, r);
            m.inertia_rate +=
                s.inertia_rate + mass * (Matrix3::identity() * 2.0 * r.dot(&v) - v * r.transpose() - r * v.transpose());
            m.relative_momentum += mass * r.cross(&v) + s.inertia * s.spin;
            m.relative_momentum_rate +=
                mass * r.cross(&s.acceleration) + s.inertia_rate * s.spin + s.inertia * s.spin_rate;
        }
        m
    }

    /// Each part's mass and its centre's position, velocity and acceleration relative to the body.
    pub fn part_motions(&self, t: f64) -> Vec<PartMotion> {
        self.parts
            .iter()
            .map(|part| {
                let s = Self::part_state(part, t);
                PartMotion { mass: part.mass, position: s.position, velocity: s.velocity, acceleration: s.acceleration }
            })
            .collect()
    }

    /// Inertial accelerations of every part's centre in body axes, given the body's motion — the
    /// brute-force check of the equations of motion:
    /// $\mathbf a_i = \mathbf a_O + \dot{\boldsymbol\omega}\times\boldsymbol\rho_i + \boldsymbol\omega\times(\boldsymbol\omega\times\boldsymbol\rho_i) + 2\boldsymbol\omega\times\dot{\boldsymbol\rho}_i + \ddot{\boldsymbol\rho}_i$.
    pub fn part_accelerations(
        &self,
        t: f64,
        v: &Vector3<f64>,
        w: &Vector3<f64>,
        vdot: &Vector3<f64>,
        wdot: &Vector3<f64>,
    ) -> Vec<Vector3<f64>> {
        let a_o = vdot + w.cross(v);
        self.part_motions(t)
            .iter()
            .map(|p| {
                let r = p.position;
                a_o + wdot.cross(&r) + w.cross(&w.cross(&r)) + 2.0 * w.cross(&p.velocity) + p.acceleration
            })
            .collect()
    }
}

/// A part's centre relative to the body at an instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PartMotion {
    /// Mass, kg.
    pub mass: f64,
    /// Position, m.
    pub position: Vector3<f64>,
    /// Velocity relative to the body, m/s.
    pub velocity: Vector3<f64>,
    /// Acceleration relative to the body, m/s².
    pub acceleration: Vector3<f64>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn inertia_checks() {
        assert!(check_inertia("ok", &Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0))).is_ok());
        assert!(check_inertia("neg", &Matrix3::from_diagonal(&Vector3::new(-1.0, 2.0, 3.0))).is_err());
        assert!(check_inertia("triangle", &Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 3.0))).is_err());
        let mut asym = Matrix3::identity();
        asym[(0, 1)] = 0.1;
        assert!(check_inertia("asym", &asym).is_err());
        assert!(Body::new(vec![Part::point("p", -1.0, Motion::Fixed(Vector3::zeros()))]).is_err());
    }

    #[test]
    fn rigid_body_reduces_to_euler_equations() {
        let i = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 2.5));
        let m = MassState::rigid(3.0, Vector3::zeros(), i);
        let (v, w) = (Vector3::new(10.0, 0.5, 1.0), Vector3::new(0.1, -0.2, 0.3));
        let (f, mo) = (Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.3, 0.2, 0.1));
        let (vdot, wdot) = m.accelerations(&v, &w, &f, &mo).unwrap();
        assert_relative_eq!(vdot, f / 3.0 - w.cross(&v), epsilon = 1e-14);
        assert_relative_eq!(i * wdot + w.cross(&(i * w)), mo, epsilon = 1e-14);
    }
}
