//! The vortex lattice's results under the names AVL prints them with (its `FT` and `ST`
//! listings), for comparing with AVL: totals (`CLtot`, `CDtot`, `CDvis`, `CDind`, `CYtot`, `Cl'tot`, `Cmtot`,
//! `Cn'tot`), the Trefftz plane (`CLff`, `CDff`, `CYff`, `e`), the derivatives `CLa` … `Cnr` (the
//! force or moment, then the variable a, b, p, q, r) and, for control `k` (1-based), `CLd<k>` …
//! `Cnd<k>` and `CDffd<k>` **per degree**, their moments in body axes, as AVL prints them; `Xnp`.

use crate::avl_model::avl_model;
use crate::error::Result;
use crate::flow::FlowCondition;
use crate::loads::{Coefficients, StabilityDerivatives};
use crate::vortex_lattice::VlmSolution;
use morph_geometry::{read_avl_print, AvlGeometry};

/// Every quantity of an AVL print, from a solution and its derivatives at angle of attack `alpha`
/// (rad). AVL prints the control columns' rolling and yawing moments in body axes, even in its
/// stability-axis listing (its `ST` and `SB` give the same control columns): they are turned
/// here from the stability axes the derivatives are in.
pub fn avl_quantities(s: &VlmSolution, d: &StabilityDerivatives, alpha: f64) -> Vec<(String, f64)> {
    let c = s.total.coefficients;
    let mut v: Vec<(String, f64)> = [
        ("CLtot", c.lift),
        ("CDtot", c.drag),
        ("CDvis", s.viscous_drag),
        ("CDind", c.drag - s.viscous_drag),
        ("CYtot", c.side),
        ("Cl'tot", c.roll),
        ("Cmtot", c.pitch),
        ("Cn'tot", c.yaw),
        ("CLff", s.trefftz.lift),
        ("CDff", s.trefftz.drag),
        ("CYff", s.trefftz.side),
        ("e", s.span_efficiency),
    ]
    .into_iter()
    .map(|(k, x)| (k.to_string(), x))
    .collect();
    let columns = [("a", d.alpha), ("b", d.beta), ("p", d.roll_rate), ("q", d.pitch_rate), ("r", d.yaw_rate)];
    for (suffix, column) in columns {
        v.extend(five(&column).map(|(name, x)| (format!("{name}{suffix}"), x)));
    }
    let per_degree = std::f64::consts::PI / 180.0;
    let (sa, ca) = alpha.sin_cos();
    for (k, (_, control)) in d.controls.iter().enumerate() {
        let body = Coefficients {
            roll: control.roll * ca - control.yaw * sa,
            yaw: control.roll * sa + control.yaw * ca,
            ..*control
        };
        v.extend(five(&body).map(|(name, x)| (format!("{name}d{}", k + 1), x * per_degree)));
        if let Some(drag) = d.control_trefftz_drag.get(k) {
            v.push((format!("CDffd{}", k + 1), drag * per_degree));
        }
    }
    v.push(("Xnp".into(), d.neutral_point));
    v
}

/// The five coefficients AVL gives derivatives of, under its names.
pub fn five(c: &Coefficients) -> [(&'static str, f64); 5] {
    [("CL", c.lift), ("CY", c.side), ("Cl", c.roll), ("Cm", c.pitch), ("Cn", c.yaw)]
}

/// How a set of quantities compares with an AVL print: within 1 % of AVL's value, or 0.002
/// absolute where |AVL| < 0.2 (the issue-level tolerance for AVL's sample files).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Agreement {
    /// Quantities within the tolerance.
    pub within: usize,
    /// Quantities compared (those AVL prints, finite).
    pub compared: usize,
    /// Those outside it: name, AVL's value, ours.
    pub outside: Vec<(String, f64, f64)>,
}

impl Agreement {
    /// Adds another comparison's counts.
    pub fn add(&mut self, other: Agreement) {
        self.within += other.within;
        self.compared += other.compared;
        self.outside.extend(other.outside);
    }
}

/// Compares `ours` (as [`avl_quantities`] names them) with the `name = value` pairs of an AVL
/// print; with `longitudinal_only` (a file with `IYsym = 1`, where AVL solves one half) only the
/// symmetric motion's quantities ([`is_longitudinal`]).
pub fn compare_with_avl(avl: &[(String, f64)], ours: &[(String, f64)], longitudinal_only: bool) -> Agreement {
    let mut a = Agreement::default();
    for (name, value) in ours {
        let Some(&(_, reference)) = avl.iter().find(|(n, v)| n == name && v.is_finite()) else { continue };
        if longitudinal_only && !is_longitudinal(name) {
            continue;
        }
        a.compared += 1;
        let tolerance = if reference.abs() < 0.2 { 0.002 } else { 0.01 * reference.abs() };
        if (value - reference).abs() <= tolerance {
            a.within += 1;
        } else {
            a.outside.push((name.clone(), reference, *value));
        }
    }
    a
}

/// Whether an AVL quantity belongs to the symmetric motion: lift, drag and pitching moment and
/// their α, q and control derivatives, the viscous and induced drag, the Trefftz plane's lift and drag, e
/// and the neutral point.
pub fn is_longitudinal(name: &str) -> bool {
    let force = ["CL", "CD", "Cm"].iter().any(|f| name.starts_with(f));
    let variable = name.ends_with("tot") || name.ends_with('a') || name.ends_with('q') || name.contains('d');
    (force && variable) || ["CLff", "CDff", "CDvis", "CDind", "e", "Xnp"].contains(&name)
}

/// The model of an AVL file ([`avl_model`]) at the α, β and Mach of AVL's own print of a case,
/// under AVL's names, with the file's `CDp` added as AVL adds it (to `CDtot`, and along the wind
/// to the side force), beside that print.
pub fn against_avl_print(geometry: &AvlGeometry, print: &str) -> Result<Agreement> {
    let (avl, _) = read_avl_print(print);
    let given = |name: &str| avl.iter().find(|(n, _)| n == name).map_or(0.0, |(_, v)| *v);
    let (alpha, beta) = (given("Alpha").to_radians(), given("Beta").to_radians());
    let model = avl_model(geometry, geometry.reference, given("Mach"))?;
    let (s, mut d) = model.derivatives(&FlowCondition { beta, ..FlowCondition::new(1.0, alpha) })?;
    with_avl_profile_drag_slope(&mut d, geometry.cdp, beta);
    let mut ours = avl_quantities(&s, &d, alpha);
    let with = with_avl_profile_drag(s.total.coefficients, geometry.cdp, beta);
    for (k, v) in &mut ours {
        match k.as_str() {
            "CDtot" => *v = with.drag,
            // AVL counts its CDp in CDvis.
            "CDvis" => *v += geometry.cdp,
            "CYtot" => *v = with.side,
            _ => {}
        }
    }
    Ok(compare_with_avl(&avl, &ours, geometry.y_symmetric))
}

/// The coefficients with a profile drag `cdp` as AVL adds its `CDp` (`aero.f`): the whole of it
/// to `CDtot`, and along the wind to the body forces, so that `CYtot` gains −CDp sin β. (The
/// flight model's own stability-axis sum takes CDp cos β along x: [`crate::flight::adapter`].)
pub fn with_avl_profile_drag(c: Coefficients, cdp: f64, beta: f64) -> Coefficients {
    Coefficients { drag: c.drag + cdp, side: c.side - cdp * beta.sin(), ..c }
}

/// The derivatives with the profile drag `cdp` as AVL adds it: the side force's share
/// −CDp sin β gives $C_{Yeta}$ its −CDp cos β (AVL's `CYTOT_U`); the rest do not move.
pub fn with_avl_profile_drag_slope(d: &mut StabilityDerivatives, cdp: f64, beta: f64) {
    d.beta.side -= cdp * beta.cos();
}
