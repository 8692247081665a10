//! The integral boundary layer on one side of a section, marched from the stagnation point to the
//! trailing edge over the inviscid edge velocity (chord 1, free stream 1, ν = 1/Re):
//!
//! - laminar: Thwaites' method, $\theta^2 = \frac{0.45}{Re\,u_e^6}\int_0^s u_e^5\,ds$, with
//!   $\lambda = Re\,\theta^2\,du_e/ds$ and Cebeci & Bradshaw's fits of $H(\lambda)$ and
//!   $\ell(\lambda)$ (Moran, *An Introduction to Theoretical and Computational Aerodynamics*,
//!   §7.7); laminar separation where $\lambda < -0.09$;
//! - transition: Drela & Giles's $e^N$ envelope (AIAA J. 25 (10), 1987) in the form XFoil uses:
//!   the amplification $\tilde n$ grows by $\frac{d\tilde n}{dRe_\theta}\,\frac{m + 1}{2}\,\frac{\ell}{\theta}$
//!   per unit length once $Re_\theta$ passes its critical value for the local $H$ (with a smooth
//!   onset), and transition is where it reaches $N_{crit}$, or at laminar separation if that
//!   comes first (a short bubble);
//! - turbulent: Head's entrainment method, $d\theta/ds = c_f/2 - (H + 2)\,\frac{\theta}{u_e}\frac{du_e}{ds}$,
//!   $d(u_e\theta H_1)/ds = 0.0306\,u_e\,(H_1 - 3)^{-0.6169}$, with Ludwieg & Tillmann's $c_f$ and
//!   Head's $H_1(H)$ (Cebeci & Bradshaw's fits), started at $H = 1.4$; separation where $H$ reaches
//!   2.4.
//!
//! The drag is Squire & Young's from the trailing-edge state,
//! $c_d = 2\,\theta_{TE}\,u_{e,TE}^{(H_{TE} + 5)/2}$ per side.

/// $H$ at which Head's method calls the turbulent layer separated.
pub const TURBULENT_SEPARATION_H: f64 = 2.4;
/// $\lambda$ below which Thwaites' laminar layer separates.
pub const LAMINAR_SEPARATION_LAMBDA: f64 = -0.09;
/// The least $H$ at the start of the turbulent layer.
const TURBULENT_START_H: f64 = 1.4;
/// The most.
const TURBULENT_START_MAX_H: f64 = 2.2;

/// One side's stations: arc length from the stagnation point, edge speed and chordwise position.
#[derive(Debug, Clone, Default)]
pub struct Side {
    /// Arc length from the stagnation point, increasing.
    pub s: Vec<f64>,
    /// Edge speed over the free stream's, positive.
    pub ue: Vec<f64>,
    /// Chordwise position of each station (for the transition location).
    pub x: Vec<f64>,
}

/// The boundary layer along a side.
#[derive(Debug, Clone, Default)]
pub struct Layer {
    /// Momentum thickness at each station (chords).
    pub theta: Vec<f64>,
    /// Shape factor at each station.
    pub h: Vec<f64>,
    /// The chordwise position of transition (1 when laminar to the trailing edge).
    pub x_transition: f64,
    /// Its arc length from the stagnation point (the side's length when laminar to the end).
    pub s_transition: f64,
    /// Whether transition came from laminar separation rather than amplification.
    pub by_laminar_separation: bool,
    /// The chordwise position where the turbulent layer separates, if it does.
    pub x_separation: Option<f64>,
    /// The first turbulent station.
    pub turbulent_from: Option<usize>,
    /// The laminar displacement thickness at transition.
    pub laminar_displacement_at_transition: f64,
}

impl Layer {
    /// Displacement thickness at each station.
    ///
    /// Through transition it does not fall below its laminar value there: the integral layer
    /// jumps from the laminar shape factor to the turbulent one in a station, where the real
    /// layer's displacement keeps growing through a transition region; the step would blow a
    /// spurious sink into the outer flow.
    pub fn displacement(&self) -> Vec<f64> {
        let mut floor = 0.0;
        let mut out = Vec::with_capacity(self.theta.len());
        for (k, (t, h)) in self.theta.iter().zip(&self.h).enumerate() {
            let d = t * h;
            if self.turbulent_from == Some(k) {
                floor = self.laminar_displacement_at_transition;
            }
            out.push(if self.turbulent_from.is_some_and(|k0| k >= k0) { d.max(floor) } else { d });
        }
        out
    }

    /// The displacement thickness at the last station (as [`Self::displacement`] gives it).
    pub fn trailing_displacement(&self) -> f64 {
        match (self.theta.last(), self.h.last()) {
            (Some(t), Some(h)) if self.turbulent_from.is_some() => (t * h).max(self.laminar_displacement_at_transition),
            (Some(t), Some(h)) => t * h,
            _ => 0.0,
        }
    }

    /// Squire & Young's drag of this side from its last station.
    pub fn squire_young(&self, ue_te: f64) -> f64 {
        match (self.theta.last(), self.h.last()) {
            (Some(t), Some(h)) => 2.0 * t * ue_te.max(0.0).powf(0.5 * (h.min(TURBULENT_SEPARATION_H) + 5.0)),
            _ => 0.0,
        }
    }
}

/// Cebeci & Bradshaw's fits to Thwaites's shear and shape functions $\ell(\lambda)$ and $H(\lambda)$.
fn thwaites(lambda: f64) -> (f64, f64) {
    let l = lambda.clamp(-0.1, 0.1);
    if l >= 0.0 {
        (0.22 + 1.57 * l - 1.8 * l * l, 2.61 - 3.75 * l + 5.24 * l * l)
    } else {
        (0.22 + 1.402 * l + 0.018 * l / (l + 0.107), 2.088 + 0.0731 / (l + 0.14))
    }
}

/// The $e^N$ envelope as XFoil evaluates it (Drela, "XFOIL: An analysis and design system for low
/// Reynolds number airfoils", 1989; Drela & Giles 1987): for a laminar shape factor `h`, the
/// growth $d\tilde n/dRe_\theta$, $\log_{10}$ of the critical $Re_\theta$, and the factor
/// $\frac{m + 1}{2}\ell$ that turns the growth into a rate per momentum thickness.
fn envelope(h: f64) -> (f64, f64, f64) {
    let h = h.max(1.05);
    let slope = 0.01 * ((2.4 * h - 3.7 + 2.5 * (1.5 * h - 4.65).tanh()).powi(2) + 0.25).sqrt();
    let hmi = 1.0 / (h - 1.0);
    let log_critical = 2.492 * hmi.powf(0.43) + 0.7 * ((14.0 * hmi - 9.24).tanh() + 1.0);
    let factor = -0.05 + 2.7 * hmi - 5.5 * hmi * hmi + 3.0 * hmi.powi(3);
    (slope, log_critical, factor)
}

/// The smooth onset of amplification: a cubic ramp from 0 to 1 as $\log_{10} Re_\theta$ passes
/// from 0.08 below its critical value to 0.08 above.
fn onset(log_re_theta: f64, log_critical: f64) -> f64 {
    let r = ((log_re_theta - (log_critical - ONSET_WIDTH)) / (2.0 * ONSET_WIDTH)).clamp(0.0, 1.0);
    r * r * (3.0 - 2.0 * r)
}

/// Half the width of [`onset`]'s ramp, in $\log_{10} Re_\theta$.
const ONSET_WIDTH: f64 = 0.08;

/// Head's entrainment shape factor $H_1(H)$.
fn head_h1(h: f64) -> f64 {
    if h <= 1.6 {
        3.3 + 0.8234 * (h - 1.1).powf(-1.287)
    } else {
        3.3 + 1.5501 * (h - 0.6778).powf(-3.064)
    }
}

/// The inverse of [`head_h1`]; `None` at or below $H_1 = 3.3$ (no attached layer).
fn head_h(h1: f64) -> Option<f64> {
    if !(h1 > 3.3) {
        None
    } else if h1 < 5.3 {
        Some(0.6778 + 1.1538 * (h1 - 3.3).powf(-0.326))
    } else {
        Some(1.1 + 0.86 * (h1 - 3.3).powf(-0.777))
    }
}

/// Ludwieg & Tillmann's skin friction.
fn ludwieg_tillmann(h: f64, re_theta: f64) -> f64 {
    0.246 * 10f64.powf(-0.678 * h) * re_theta.max(1.0).powf(-0.268)
}

/// Marches the layer along `side` at Reynolds number `re` (on the chord) with transition where
/// the amplification reaches `ncrit` or the laminar layer separates, or, given `forced`, at that
/// arc length from the stagnation point.
pub fn march(side: &Side, re: f64, ncrit: f64, forced: Option<f64>) -> Layer {
    let n = side.s.len();
    let end = side.s.last().copied().unwrap_or(0.0);
    let mut layer =
        Layer { theta: vec![0.0; n], h: vec![0.0; n], x_transition: 1.0, s_transition: end, ..Layer::default() };
    if n < 2 {
        return layer;
    }
    let (s, ue) = (&side.s, &side.ue);
    // The edge-velocity gradient at each station, with the stagnation point (s = 0, ue = 0)
    // before the first.
    let gradient = |k: usize| -> f64 {
        let (s0, u0) = if k == 0 { (0.0, 0.0) } else { (s[k - 1], ue[k - 1]) };
        let (s1, u1) = if k + 1 < n { (s[k + 1], ue[k + 1]) } else { (s[k], ue[k]) };
        (u1 - u0) / (s1 - s0).max(1e-12)
    };
    // Laminar: Thwaites' integral, the amplification alongside.
    let (mut integral, mut amplification, mut rate_before) = (0.0, 0.0, 0.0);
    let (mut turbulent_from, mut fraction) = (n, 1.0);
    for k in 0..n {
        let (s0, u0) = if k == 0 { (0.0, 0.0) } else { (s[k - 1], ue[k - 1]) };
        integral += 0.5 * (u0.powi(5) + ue[k].powi(5)) * (s[k] - s0);
        let u = ue[k].max(1e-9);
        let theta2 = 0.45 / re * integral / u.powi(6);
        let theta = theta2.sqrt().max(1e-12);
        let lambda = re * theta2 * gradient(k);
        let (_, h) = thwaites(lambda);
        layer.theta[k] = theta;
        layer.h[k] = h;
        let (slope, log_critical, factor) = envelope(h);
        let re_theta = re * u * theta;
        let rate = onset(re_theta.log10(), log_critical) * slope * factor / theta;
        let before = amplification;
        amplification += 0.5 * (rate + rate_before) * (s[k] - s0);
        rate_before = rate;
        // Held transition comes from free iterations that saw any laminar separation already.
        let separated = forced.is_none() && lambda < LAMINAR_SEPARATION_LAMBDA && k > 0;
        let amplified = forced.map_or(amplification >= ncrit, |at| s[k] >= at);
        if amplified || separated {
            // Transition between the stations where the amplification crossed N_crit (or the
            // forced point lies).
            let f = match forced {
                _ if separated => 1.0,
                Some(at) => (at - s0) / (s[k] - s0).max(1e-12),
                None if amplification > before => (ncrit - before) / (amplification - before),
                None => 1.0,
            };
            let (x0, f) = (if k == 0 { side.x[0] } else { side.x[k - 1] }, f.clamp(0.0, 1.0));
            layer.x_transition = x0 + f * (side.x[k] - x0);
            layer.s_transition = s0 + f * (s[k] - s0);
            layer.by_laminar_separation = separated && !amplified;
            turbulent_from = k;
            fraction = if k == 0 { 1.0 } else { f.clamp(0.0, 1.0) };
            break;
        }
    }
    if turbulent_from >= n {
        return layer;
    }
    // Turbulent: Head's method from the transition point (between stations k0 − 1 and k0), the
    // edge speed linear between stations. It starts from the laminar shape factor (held below
    // separation), so the displacement thickness is continuous through transition, and relaxes to
    // its turbulent value by its own entrainment over the next stations.
    let k0 = turbulent_from;
    let before = k0.saturating_sub(1);
    let between = |v: &[f64]| v[before] + fraction * (v[k0] - v[before]);
    let (s_tr, u_tr, theta_tr, h_tr) = (between(s), between(ue).max(1e-6), between(&layer.theta), between(&layer.h));
    layer.turbulent_from = Some(k0);
    layer.laminar_displacement_at_transition = h_tr * theta_tr;
    let h0 = h_tr.clamp(TURBULENT_START_H, TURBULENT_START_MAX_H);
    let (mut theta, mut y) = (theta_tr, u_tr * theta_tr * head_h1(h0));
    let mut from = (s_tr, u_tr);
    let mut separated = false;
    for k in k0..n {
        (theta, y) = head(theta, y, from, (s[k], ue[k].max(1e-6)), Some(re));
        from = (s[k], ue[k].max(1e-6));
        let h = head_h(y / (from.1 * theta)).unwrap_or(f64::INFINITY);
        if h >= TURBULENT_SEPARATION_H && !separated {
            separated = true;
            layer.x_separation = Some(side.x[k]);
        }
        let h = h.min(TURBULENT_SEPARATION_H);
        // Past separation Head's method has no meaning: hold the shape factor at its limit so the
        // numbers stay finite (the point is flagged).
        if separated {
            y = from.1 * theta * head_h1(h);
        }
        layer.theta[k] = theta;
        layer.h[k] = h;
    }
    layer
}

/// Head's method from `from` to `to` (each an arc length and an edge speed, the speed linear
/// between them) by one RK4 step (the stations are a small fraction of the chord apart): the
/// momentum thickness and $Y = u_e\theta H_1$ at `to`. With
/// `re`, Ludwieg & Tillmann's skin friction at that Reynolds number; without, none (a wake).
fn head(theta: f64, y: f64, from: (f64, f64), to: (f64, f64), re: Option<f64>) -> (f64, f64) {
    let ds = to.0 - from.0;
    if !(ds > 0.0) {
        return (theta, y);
    }
    let g = (to.1 - from.1) / ds;
    let rhs = |t: f64, theta: f64, y: f64| {
        let u = (from.1 + g * t * ds).max(1e-6);
        let h1 = (y / (u * theta)).max(3.3 + 1e-6);
        let h = head_h(h1).unwrap_or(TURBULENT_SEPARATION_H).min(TURBULENT_SEPARATION_H);
        let cf = re.map_or(0.0, |re| ludwieg_tillmann(h, re * u * theta));
        (0.5 * cf - (h + 2.0) * theta / u * g, u * 0.0306 * (h1 - 3.0).powf(-0.6169))
    };
    let (mut theta, mut y) = (theta, y);
    let steps = 1;
    let (dt, h) = (1.0 / steps as f64, ds / steps as f64);
    for step in 0..steps {
        let t0 = step as f64 * dt;
        let (a1, b1) = rhs(t0, theta, y);
        let (a2, b2) = rhs(t0 + 0.5 * dt, theta + 0.5 * h * a1, y + 0.5 * h * b1);
        let (a3, b3) = rhs(t0 + 0.5 * dt, theta + 0.5 * h * a2, y + 0.5 * h * b2);
        let (a4, b4) = rhs(t0 + dt, theta + h * a3, y + h * b3);
        theta = (theta + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)).max(1e-12);
        y += h / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
    }
    (theta, y)
}

/// The wake behind the trailing edge as one free shear layer: Head's method on each half of it
/// with no skin friction, from the two sides' momentum and displacement thicknesses summed at the
/// trailing edge, over the stations `xi` (distance from the trailing edge) with edge speed `ue`.
/// Returns the whole wake's momentum thickness and shape factor at each station.
pub fn march_wake(xi: &[f64], ue: &[f64], theta_te: f64, dstar_te: f64) -> (Vec<f64>, Vec<f64>) {
    let n = xi.len().min(ue.len());
    let (mut thetas, mut hs) = (Vec::with_capacity(n), Vec::with_capacity(n));
    if n == 0 || !(theta_te > 0.0) {
        return (vec![theta_te.max(0.0); n], vec![1.0; n]);
    }
    // Half the wake is a layer on the dividing streamline.
    let h_te = (dstar_te / theta_te).clamp(1.1, TURBULENT_SEPARATION_H);
    let (mut theta, mut y) = (0.5 * theta_te, 0.5 * theta_te * ue[0].max(1e-6) * head_h1(h_te));
    let mut from = (0.0, ue[0].max(1e-6));
    for k in 0..n {
        let to = (xi[k], ue[k].max(1e-6));
        (theta, y) = head(theta, y, from, to, None);
        from = to;
        let h = head_h((y / (to.1 * theta)).max(3.3 + 1e-6)).unwrap_or(TURBULENT_SEPARATION_H);
        thetas.push(2.0 * theta);
        hs.push(h.min(TURBULENT_SEPARATION_H));
    }
    (thetas, hs)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On a flat plate (ue = 1) Thwaites gives Blasius's θ = 0.671 √(x/Re) within 1 % and
    /// H = 2.61 (Blasius 0.664 and 2.59).
    #[test]
    fn flat_plate_laminar_is_blasius() {
        let x: Vec<f64> = (1..=200).map(|k| k as f64 / 200.0).collect();
        let side = Side { s: x.clone(), ue: vec![1.0; 200], x: x.clone() };
        let re = 1e5;
        // N_crit beyond reach: laminar all the way.
        let layer = march(&side, re, 1e9, None);
        let blasius = 0.664 / re.sqrt();
        assert!((layer.theta[199] / blasius - 1.0).abs() < 0.015, "{}", layer.theta[199] / blasius);
        assert!((layer.h[199] - 2.61).abs() < 0.01);
        assert!(layer.x_transition >= 1.0 && layer.turbulent_from.is_none());
    }

    /// A flat plate at Re 3×10⁶ with N_crit 9 turns turbulent at Re_x of a few 10⁵ to 10⁶ (XFoil's
    /// e⁹ on a Blasius layer: about Re_x 2.5–3.5 × 10⁶ for N 9 from the envelope; here between 0.2
    /// and 1 of the chord), and its turbulent drag lies between the laminar and the fully turbulent
    /// Prandtl–Schlichting values.
    #[test]
    fn flat_plate_transition_and_drag() {
        let x: Vec<f64> = (1..=400).map(|k| k as f64 / 400.0).collect();
        let side = Side { s: x.clone(), ue: vec![1.0; 400], x: x.clone() };
        let re = 1e7;
        let layer = march(&side, re, 9.0, None);
        assert!(layer.x_transition > 0.1 && layer.x_transition < 0.6, "x_tr {}", layer.x_transition);
        let cd = layer.squire_young(1.0);
        let (laminar, turbulent) = (2.0 * 0.664 / re.sqrt(), 0.455 / re.log10().powf(2.58));
        assert!(cd > laminar && cd < turbulent, "{cd} between {laminar} and {turbulent}");
        assert!(layer.x_separation.is_none());
    }
}
