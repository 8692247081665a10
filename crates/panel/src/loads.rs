//! Forces and moments, their coefficients in wind/stability and body axes, and stability derivatives:
//! the types every solver of this crate returns.

#[cfg(doc)]
use crate::flow::wind_direction;
use crate::flow::{lift_direction, FlowCondition};
use morph_geometry::axes::flip;
use morph_geometry::Reference;
use nalgebra::Vector3;

/// Force and moment coefficients in stability axes (the body axes turned by α about y, not by β):
/// drag along stability x, side force along y, lift along stability z; rolling and yawing moments
/// about stability x and z; pitching moment (AVL's `CD`, `CY`, `CL`, `Cl'`, `Cm`, `Cn'`). At a
/// sideslip the drag is thus not the force along the wind (whose share along y is in $C_Y$); the
/// Trefftz plane's drag is. Moments are about the reference point, positive right wing
/// down, nose up and nose right.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Coefficients {
    /// $C_L$.
    pub lift: f64,
    /// $C_D$, the force along stability x (aft).
    pub drag: f64,
    /// $C_Y$, the force along the y axis (positive to the right; body and stability axes share it,
    /// as AVL's $C_Y$).
    pub side: f64,
    /// $C_l$ (stability axes), per $q S b$.
    pub roll: f64,
    /// $C_m$, per $q S \bar c$.
    pub pitch: f64,
    /// $C_n$ (stability axes), per $q S b$.
    pub yaw: f64,
}

impl Coefficients {
    /// The six as an array $[C_L, C_D, C_Y, C_l, C_m, C_n]$ (the flight model's order,
    /// `morph_dynamics_core::coefficient::Load::ALL`).
    pub fn values(&self) -> [f64; 6] {
        [self.lift, self.drag, self.side, self.roll, self.pitch, self.yaw]
    }

    /// Every coefficient times `k`.
    pub fn scaled(self, k: f64) -> Self {
        Self {
            lift: k * self.lift,
            drag: k * self.drag,
            side: k * self.side,
            roll: k * self.roll,
            pitch: k * self.pitch,
            yaw: k * self.yaw,
        }
    }

    /// The sum of two sets of coefficients.
    pub fn plus(self, o: Self) -> Self {
        Self {
            lift: self.lift + o.lift,
            drag: self.drag + o.drag,
            side: self.side + o.side,
            roll: self.roll + o.roll,
            pitch: self.pitch + o.pitch,
            yaw: self.yaw + o.yaw,
        }
    }
}

/// The stability axes at given angles, or their derivatives with respect to one angle: the
/// directions of drag (stability x, aft), side force (y) and lift (stability z, up) in geometry
/// axes, and the stability x and z axes in body axes for the moments. AVL's (its `aero.f`):
/// $C_D = C_X\cos\alpha + C_Z\sin\alpha$, with no turn by β (so nothing here depends on β), the
/// three orthogonal at any sideslip and a force their weighted sum.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame {
    drag: Vector3<f64>,
    lift: Vector3<f64>,
    side: Vector3<f64>,
    /// Stability x and z axes, in body axes.
    x_s: Vector3<f64>,
    z_s: Vector3<f64>,
    /// 1 for the directions themselves, 0 for their derivatives (the pitch axis never turns).
    pitch: f64,
}

impl Frame {
    pub fn new(alpha: f64) -> Self {
        let (s, c) = alpha.sin_cos();
        Self {
            drag: Vector3::new(c, 0.0, s),
            lift: lift_direction(alpha),
            side: Vector3::y(),
            x_s: Vector3::new(c, 0.0, s),
            z_s: Vector3::new(-s, 0.0, c),
            pitch: 1.0,
        }
    }

    /// d/dα of every direction.
    pub fn d_alpha(alpha: f64) -> Self {
        let (sa, ca) = alpha.sin_cos();
        Self {
            drag: Vector3::new(-sa, 0.0, ca),
            lift: Vector3::new(-ca, 0.0, -sa),
            side: Vector3::zeros(),
            x_s: Vector3::new(-sa, 0.0, ca),
            z_s: Vector3::new(-ca, 0.0, -sa),
            pitch: 0.0,
        }
    }

    /// d/dα of the wind direction ([`wind_direction`]).
    pub fn d_alpha_wind(alpha: f64, beta: f64) -> Vector3<f64> {
        let (sa, ca) = alpha.sin_cos();
        Vector3::new(-sa, 0.0, ca) * beta.cos()
    }

    /// d/dβ of the wind direction.
    pub fn d_beta_wind(alpha: f64, beta: f64) -> Vector3<f64> {
        let (sa, ca) = alpha.sin_cos();
        let (sb, cb) = beta.sin_cos();
        Vector3::new(-ca * sb, -cb, -sa * sb)
    }

    /// Coefficients of a force and a moment (both geometry axes, moment about the reference).
    pub fn coefficients(
        &self,
        force: &Vector3<f64>,
        moment: &Vector3<f64>,
        q: f64,
        reference: &Reference,
    ) -> Coefficients {
        let qs = q * reference.area;
        let m = flip(*moment);
        Coefficients {
            lift: force.dot(&self.lift) / qs,
            drag: force.dot(&self.drag) / qs,
            side: force.dot(&self.side) / qs,
            roll: m.dot(&self.x_s) / (qs * reference.span),
            pitch: self.pitch * m.y / (qs * reference.chord),
            yaw: m.dot(&self.z_s) / (qs * reference.span),
        }
    }
}

/// Loads on the whole aircraft, a surface or a strip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Loads {
    /// Force in geometry axes (x aft, y right, z up), N.
    pub force: Vector3<f64>,
    /// Moment about the reference point in body axes (x forward, y right, z down), N·m.
    pub moment: Vector3<f64>,
    /// Coefficients in wind and stability axes.
    pub coefficients: Coefficients,
    /// Body-axis coefficients $(C_X, C_Y, C_Z)$ (x forward, z down) and moments $(C_l, C_m, C_n)$.
    pub body: [f64; 6],
}

impl Loads {
    /// Loads from a force and a moment (both geometry axes, moment about the reference point).
    pub fn new(force: Vector3<f64>, moment: Vector3<f64>, flow: &FlowCondition, reference: &Reference) -> Self {
        let q = flow.dynamic_pressure();
        let qs = q * reference.area;
        let (f, m) = (flip(force), flip(moment));
        Self {
            force,
            moment: m,
            coefficients: Frame::new(flow.alpha).coefficients(&force, &moment, q, reference),
            body: [
                f.x / qs,
                f.y / qs,
                f.z / qs,
                m.x / (qs * reference.span),
                m.y / (qs * reference.chord),
                m.z / (qs * reference.span),
            ],
        }
    }
}

/// Derivatives of the coefficients with respect to the flow variables, non-dimensionalised like AVL:
/// angles per radian, rates per $\hat p = pb/2V$, $\hat q = q\bar c/2V$, $\hat r = rb/2V$ about
/// stability axes, controls per radian.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StabilityDerivatives {
    /// $\partial C/\partial\alpha$ ($C_{L\alpha}$, $C_{m\alpha}$, …).
    pub alpha: Coefficients,
    /// $\partial C/\partial\beta$ ($C_{Y\beta}$, $C_{l\beta}$, $C_{n\beta}$, …).
    pub beta: Coefficients,
    /// $\partial C/\partial\hat p$ ($C_{lp}$, $C_{np}$, $C_{Yp}$, …).
    pub roll_rate: Coefficients,
    /// $\partial C/\partial\hat q$ ($C_{Lq}$, $C_{mq}$, …).
    pub pitch_rate: Coefficients,
    /// $\partial C/\partial\hat r$ ($C_{lr}$, $C_{nr}$, $C_{Yr}$, …).
    pub yaw_rate: Coefficients,
    /// $\partial C/\partial\delta$ for each control, in the geometry's order.
    pub controls: Vec<(String, Coefficients)>,
    /// $\partial C_{D,ff}/\partial\delta$, the Trefftz-plane drag's rate, for each control in the same
    /// order (empty where a solver does not give it).
    pub control_trefftz_drag: Vec<f64>,
    /// Neutral point $x_{np} = x_\text{ref} - \bar c\\,C_{m\alpha}/C_{L\alpha}$ (geometry axes, m);
    /// NaN where the lift does not respond to α ([`MIN_LIFT_SLOPE`]).
    pub neutral_point: f64,
    /// Static margin $-C_{m\alpha}/C_{L\alpha}$ about the reference point, fraction of the chord;
    /// NaN where the lift does not respond to α ([`MIN_LIFT_SLOPE`]).
    pub static_margin: f64,
}

/// One wake strip as the Trefftz plane sees it: its trailing-edge end points (the left one first,
/// in the order that makes a positive circulation lift a wing), where between them its normalwash
/// is taken, and its circulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrefftzStrip {
    /// Left end, geometry axes, m.
    pub left: Vector3<f64>,
    /// Right end, m.
    pub right: Vector3<f64>,
    /// Fraction of the way from the left end to the right end where the normalwash is evaluated
    /// (½, or the strip's control station).
    pub station: f64,
    /// Circulation, m²/s.
    pub circulation: f64,
}

/// Far-field coefficients from trailing vortices in the Trefftz plane (the body's y–z plane, the
/// trailing legs running along x), shared by both solvers:
/// induced drag $D_i = -\tfrac{\rho}{2}\sum_j G_j\\,w_j\\,\Delta s_j$, with $w_j$ the normal velocity at strip
/// $j$'s station induced by all the 2-D trailing vortices (strength $+G$ at each right end, $-G$ at each
/// left end, core `core`), and the force $\rho\\,\mathbf V_\infty\times\sum_j G_j\\,\Delta\mathbf s_j$ giving lift and
/// side force. Moments are not defined there (zero).
pub fn trefftz_plane(strips: &[TrefftzStrip], flow: &FlowCondition, reference: &Reference, core: f64) -> Coefficients {
    let circulation: Vec<f64> = strips.iter().map(|s| s.circulation).collect();
    let drag = trefftz_drag(strips, &circulation, &circulation, core) * flow.density;
    let span_vector: Vector3<f64> =
        strips.iter().map(|s| s.circulation * Vector3::new(0.0, s.right.y - s.left.y, s.right.z - s.left.z)).sum();
    let force = flow.density * flow.freestream().cross(&span_vector);
    let q = flow.dynamic_pressure();
    let mut c = Frame::new(flow.alpha).coefficients(&force, &Vector3::zeros(), q, reference);
    c.drag = drag / (q * reference.area);
    c
}

/// The Trefftz-plane drag per unit density of circulations `a` on the strips, in the wash of
/// circulations `b`: $-\tfrac12\sum_j a_j\\,w_j(b)\\,\Delta s_j$. With `a = b` it is the induced drag; its
/// rate with respect to a variable is `trefftz_drag(G, dG) + trefftz_drag(dG, G)`.
pub(crate) fn trefftz_drag(strips: &[TrefftzStrip], a: &[f64], b: &[f64], core: f64) -> f64 {
    type Point = nalgebra::Vector2<f64>;
    let project = |p: &Vector3<f64>| Point::new(p.y, p.z);
    let core2 = core * core;
    let kernel = |d: Point| Point::new(-d.y, d.x) / (2.0 * std::f64::consts::PI * (d.norm_squared() + core2));
    let ends: Vec<(Point, Point)> = strips.iter().map(|s| (project(&s.left), project(&s.right))).collect();
    let mut drag = 0.0;
    for (s, (&(l, r), &g)) in strips.iter().zip(ends.iter().zip(a)) {
        let (station, edge) = (l + (r - l) * s.station, r - l);
        let w: Point =
            ends.iter().zip(b).map(|(&(lm, rm), &gm)| gm * (kernel(station - rm) - kernel(station - lm))).sum();
        drag -= 0.5 * g * w.dot(&Point::new(-edge.y, edge.x));
    }
    drag
}

/// The smallest $|C_{L\alpha}|$, per radian, at which the neutral point and static margin are
/// defined: 1 % of thin-airfoil theory's $2\pi$. Below it (a wing edge-on to the flow, at
/// α = ±90°) the ratio $C_{m\alpha}/C_{L\alpha}$ is noise over nothing.
pub const MIN_LIFT_SLOPE: f64 = 0.02 * std::f64::consts::PI;

/// The static margin $-C_{m\alpha}/C_{L\alpha}$ of the α derivatives, NaN below [`MIN_LIFT_SLOPE`].
pub(crate) fn static_margin(alpha: &Coefficients) -> f64 {
    if alpha.lift.abs() >= MIN_LIFT_SLOPE {
        -alpha.pitch / alpha.lift
    } else {
        f64::NAN
    }
}
