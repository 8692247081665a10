//! Section polars, computed: the lift, profile drag and moment of a 2-D section against its angle
//! of attack at a Reynolds number, from an inviscid panel solution ([`inviscid`]) coupled with an
//! integral boundary layer ([`boundary_layer`]: Thwaites, Drela & Giles's $e^N$ transition, Head).
//!
//! The coupling is by transpiration: each panel blows the outward velocity
//! $d(u_e\delta^*)/ds$ of the layer's displacement, a straight wake along the free stream carries
//! the sources of its own (the wake layer's, from the two sides' state at the trailing edge), and
//! the inviscid flow is solved again with them, under-relaxed, until they change by less than
//! [`SectionOptions::tolerance`]. Transition is free for the first iterations and then held at
//! their mean, so that a transition point that hops between stations does not keep the coupling
//! from settling. The
//! displacement thins the effective camber near the trailing edge, which takes the lift slope
//! below the inviscid one as XFoil's does. The drag is Squire & Young's from the trailing-edge
//! state of both sides.
//!
//! Where the method stops being valid is data: every [`PolarPoint`] says whether it is
//! [`PolarPoint::valid`] (attached to the trailing edge and converged) and, if not, why
//! ([`Limit`]). A turbulent separation ahead of the trailing edge marks the approach to
//! $c_{l,max}$; the numbers there are not to be used.
//!
//! ```
//! use morph_geometry::{Airfoil, Naca4};
//! use morph_panel::section::{Section, SectionOptions};
//!
//! let naca = Airfoil::Naca4(Naca4::parse("2412")?);
//! let section = Section::new(&naca, SectionOptions::at_reynolds(1e6))?;
//! let point = section.point(4f64.to_radians());
//! assert!(point.valid && point.cl > 0.5 && point.cd > 0.004 && point.cd < 0.012);
//! # Ok::<(), morph_panel::PanelError>(())
//! ```

pub mod boundary_layer;
pub mod inviscid;

use crate::error::{PanelError, Result};
use boundary_layer::{march, Layer, Side};
use inviscid::Inviscid;
use morph_geometry::{Airfoil, Spacing};
use std::collections::HashMap;
use std::fmt::Write as _;
use std::sync::{Arc, Mutex};

/// A polar's point starts from its neighbour's transpiration within this angle, rad (2.5°).
pub const WARM_START: f64 = 2.5 * std::f64::consts::PI / 180.0;

/// The coupling's relaxation factor.
const RELAXATION: f64 = 0.3;
/// Iterations with free transition before it is held.
const FREE_ITERATIONS: usize = 10;
/// The same for a point started from its neighbour's transpiration.
const FREE_ITERATIONS_WARM: usize = 4;
/// The held transition point is the mean of this many of the free iterations' last.
const HELD_MEAN_OF: usize = 4;

/// The wake's length in chords, and its panels.
const WAKE_LENGTH: f64 = 1.0;
/// See [`WAKE_LENGTH`].
const WAKE_PANELS: usize = 30;

/// Passes of a three-point filter over each side's transpiration.
const SMOOTHING_PASSES: usize = 4;

/// How to solve a section.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct SectionOptions {
    /// Reynolds number on the chord.
    pub reynolds: f64,
    /// Transition criterion: the $e^N$ amplification at transition (9 for a quiet wind tunnel or
    /// free air, lower for a turbulent stream).
    pub ncrit: f64,
    /// Panels per side of the section (cosine-spaced).
    pub panels_per_side: usize,
    /// Coupling iterations at the most.
    pub iterations: usize,
    /// Convergence: the largest change of a panel's transpiration velocity (over the free
    /// stream's) between iterations.
    pub tolerance: f64,
}

impl SectionOptions {
    /// At Reynolds number `reynolds`, $N_{crit}$ 9, 60 panels a side.
    pub fn at_reynolds(reynolds: f64) -> Self {
        Self { reynolds, ncrit: 9.0, panels_per_side: 60, iterations: 80, tolerance: 2e-5 }
    }

    /// These options with another transition criterion.
    pub fn with_ncrit(self, ncrit: f64) -> Self {
        Self { ncrit, ..self }
    }

    fn check(&self) -> Result<()> {
        let bad = |s: String| Err(PanelError::Section(s));
        if !(self.reynolds.is_finite() && self.reynolds >= 1e4 && self.reynolds <= 1e9) {
            return bad(format!("Reynolds number {}: between 10⁴ and 10⁹", self.reynolds));
        }
        if !(self.ncrit.is_finite() && self.ncrit > 0.0 && self.ncrit <= 20.0) {
            return bad(format!("N_crit {}: above 0 and at most 20", self.ncrit));
        }
        if !(16..=2000).contains(&self.panels_per_side) || self.iterations == 0 || !(self.tolerance > 0.0) {
            return bad("16 to 2000 panels a side, at least one iteration, a positive tolerance".into());
        }
        Ok(())
    }
}

/// Why a point is not valid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Limit {
    /// The turbulent layer separates ahead of the trailing edge, at this chordwise position, on
    /// the upper (`true`) or lower side: past the attached range, towards $c_{l,max}$.
    Separation {
        /// Upper side.
        upper: bool,
        /// Chordwise position of separation.
        x: f64,
    },
    /// The coupling did not converge.
    NotConverged,
}

/// One point of a polar.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolarPoint {
    /// Angle of attack, rad.
    pub alpha: f64,
    /// Lift coefficient.
    pub cl: f64,
    /// Profile drag coefficient (Squire & Young).
    pub cd: f64,
    /// Quarter-chord moment coefficient, positive nose up.
    pub cm: f64,
    /// Transition on the upper side, chordwise position (1: laminar to the trailing edge).
    pub x_transition_upper: f64,
    /// Transition on the lower side.
    pub x_transition_lower: f64,
    /// Whether the point is in the method's range: attached to the trailing edge and converged.
    pub valid: bool,
    /// Why not, when it is not.
    pub limit: Option<Limit>,
}

/// A polar: the points of one section at one Reynolds number.
#[derive(Debug, Clone, PartialEq)]
pub struct Polar {
    /// Reynolds number.
    pub reynolds: f64,
    /// Transition criterion.
    pub ncrit: f64,
    /// The points, in the order of the angles asked for.
    pub points: Vec<PolarPoint>,
}

impl Polar {
    /// `alpha_deg,cl,cd,cm,x_tr_upper,x_tr_lower,valid` with a header line.
    pub fn to_csv(&self) -> String {
        self.csv(false)
    }

    /// The same with the Reynolds number in a column after the angle:
    /// `alpha_deg,Re,cl,cd,cm,x_tr_upper,x_tr_lower,valid`.
    pub fn to_csv_with_reynolds(&self) -> String {
        self.csv(true)
    }

    fn csv(&self, reynolds: bool) -> String {
        let re = if reynolds { "Re," } else { "" };
        let mut s = format!("alpha_deg,{re}cl,cd,cm,x_tr_upper,x_tr_lower,valid\n");
        for p in &self.points {
            let re = if reynolds { format!("{:.6e},", self.reynolds) } else { String::new() };
            let _ = writeln!(
                s,
                "{:.4},{re}{:.6},{:.6},{:.6},{:.4},{:.4},{}",
                p.alpha.to_degrees(),
                p.cl,
                p.cd,
                p.cm,
                p.x_transition_upper,
                p.x_transition_lower,
                p.valid
            );
        }
        s
    }
}

/// A section ready to solve at any angle of attack: its panels, factorised once.
#[derive(Debug, Clone)]
pub struct Section {
    inviscid: Inviscid,
    options: SectionOptions,
}

impl Section {
    /// The section of `airfoil` (chord 1), panelled with `options.panels_per_side` cosine-spaced
    /// panels a side.
    pub fn new(airfoil: &Airfoil, options: SectionOptions) -> Result<Self> {
        options.check()?;
        Self::from_points(&airfoil.coordinates(options.panels_per_side, Spacing::HalfCosine)?, options)
    }

    /// The section through `points` (chord 1, Selig order: trailing edge, upper surface, leading
    /// edge, lower surface, trailing edge).
    pub fn from_points(points: &[[f64; 2]], options: SectionOptions) -> Result<Self> {
        options.check()?;
        Ok(Self { inviscid: Inviscid::new(points)?, options })
    }

    /// The options.
    pub fn options(&self) -> &SectionOptions {
        &self.options
    }

    /// The inviscid lift, drag and moment at `alpha` (rad), without the boundary layer.
    pub fn inviscid(&self, alpha: f64) -> inviscid::SurfaceFlow {
        self.inviscid.solve(alpha, &[])
    }

    /// The point at angle of attack `alpha` (rad).
    pub fn point(&self, alpha: f64) -> PolarPoint {
        self.point_from(alpha, None).0
    }

    /// [`Self::point`] started from another point's transpiration (a neighbouring angle's), and
    /// the transpiration it ends with.
    fn point_from(&self, alpha: f64, start: Option<&Transpiration>) -> (PolarPoint, Transpiration) {
        let n = self.inviscid.len();
        // The wake along the free stream.
        let wake = &self.inviscid.wake(alpha, WAKE_LENGTH, WAKE_PANELS);
        let Transpiration { body: mut blowing, wake: mut sources } =
            start.cloned().unwrap_or_else(|| Transpiration { body: vec![0.0; n], wake: vec![0.0; WAKE_PANELS] });
        let mut converged = false;
        let mut state = None;
        // Transition free for the first iterations, then held at the mean of the last few (in arc
        // length from the stagnation point): a transition point that sits where the amplification
        // barely reaches N_crit hops between stations as the edge speed changes, and would keep
        // the coupling from settling.
        let mut free: Vec<[f64; 2]> = Vec::new();
        let mut forced: Option<[f64; 2]> = None;
        for iteration in 0..self.options.iterations {
            let flow = self.inviscid.solve_with_wake(alpha, &blowing, Some((wake, &sources)));
            if !flow.cl.is_finite() {
                break;
            }
            let split = self.sides(&flow.tangential);
            let (re, ncrit) = (self.options.reynolds, self.options.ncrit);
            let upper = march(&split.upper, re, ncrit, forced.map(|f| f[0]));
            let lower = march(&split.lower, re, ncrit, forced.map(|f| f[1]));
            if forced.is_none() {
                free.push([upper.s_transition, lower.s_transition]);
                let free_for = if start.is_some() { FREE_ITERATIONS_WARM } else { FREE_ITERATIONS };
                if iteration + 1 >= free_for {
                    let last = &free[free.len().saturating_sub(HELD_MEAN_OF)..];
                    let mean = |i: usize| last.iter().map(|t| t[i]).sum::<f64>() / last.len() as f64;
                    forced = Some([mean(0), mean(1)]);
                }
            }
            let at_te = |layer: &Layer| (layer.theta.last().copied().unwrap_or(0.0), layer.trailing_displacement());
            let ((tu, du), (tl, dl)) = (at_te(&upper), at_te(&lower));
            let (wake_theta, wake_h) = boundary_layer::march_wake(&wake.distance, &flow.wake_speed, tu + tl, du + dl);
            let target = self.transpiration(&split, &upper, &lower);
            // The wake's sources: the growth of its mass defect, from the two sides' at the edge.
            let ue_te = |side: &Side| side.ue.last().copied().unwrap_or(1.0);
            let m_te = ue_te(&split.upper) * du + ue_te(&split.lower) * dl;
            let m: Vec<f64> = (0..WAKE_PANELS).map(|k| flow.wake_speed[k] * wake_theta[k] * wake_h[k]).collect();
            let wake_target: Vec<f64> = (0..WAKE_PANELS)
                .map(|k| {
                    let (x0, m0) = if k == 0 { (0.0, m_te) } else { (wake.distance[k - 1], m[k - 1]) };
                    let (x1, m1) =
                        if k + 1 < WAKE_PANELS { (wake.distance[k + 1], m[k + 1]) } else { (wake.distance[k], m[k]) };
                    (m1 - m0) / (x1 - x0).max(1e-12)
                })
                .collect();
            let mut residual = 0.0f64;
            for (b, t) in blowing.iter_mut().chain(sources.iter_mut()).zip(target.iter().chain(&wake_target)) {
                residual = residual.max((t - *b).abs());
                *b += RELAXATION * (t - *b);
            }
            // Squire & Young from the trailing edge's state, each side's.
            let cd = upper.squire_young(ue_te(&split.upper)) + lower.squire_young(ue_te(&split.lower));
            state = Some((flow, upper, lower, cd));
            if forced.is_some() && residual < self.options.tolerance {
                converged = true;
                break;
            }
        }
        let end = Transpiration { body: blowing, wake: sources };
        let Some((flow, upper, lower, cd)) = state else {
            let flow = self.inviscid.solve(alpha, &[]);
            let point = PolarPoint {
                alpha,
                cl: flow.cl,
                cd: f64::NAN,
                cm: flow.cm,
                x_transition_upper: f64::NAN,
                x_transition_lower: f64::NAN,
                valid: false,
                limit: Some(Limit::NotConverged),
            };
            return (point, end);
        };
        // Separation within the last 2 % of the chord is the trailing edge's own.
        let separation = |layer: &Layer| layer.x_separation.filter(|x| *x < 0.98);
        let limit = match (separation(&upper), separation(&lower), converged) {
            (Some(x), _, _) => Some(Limit::Separation { upper: true, x }),
            (_, Some(x), _) => Some(Limit::Separation { upper: false, x }),
            (_, _, false) => Some(Limit::NotConverged),
            _ => None,
        };
        let point = PolarPoint {
            alpha,
            cl: flow.cl,
            cd,
            cm: flow.cm,
            x_transition_upper: upper.x_transition,
            x_transition_lower: lower.x_transition,
            valid: limit.is_none(),
            limit,
        };
        (point, end)
    }

    /// The polar at the angles `alphas` (rad).
    ///
    /// Each point starts from the transpiration of the one before it in `alphas` when that one
    /// converged within [`WARM_START`] of it (as XFoil's `ASEQ` does), so a polar swept in small
    /// steps costs a fraction of its points solved apart.
    pub fn polar(&self, alphas: &[f64]) -> Polar {
        let mut points = Vec::with_capacity(alphas.len());
        let mut last: Option<(f64, Transpiration, bool)> = None;
        for &alpha in alphas {
            let start = last.as_ref().filter(|(a, _, ok)| *ok && (alpha - a).abs() <= WARM_START).map(|(_, t, _)| t);
            let (point, end) = self.point_from(alpha, start);
            last = Some((alpha, end, point.limit != Some(Limit::NotConverged)));
            points.push(point);
        }
        Polar { reynolds: self.options.reynolds, ncrit: self.options.ncrit, points }
    }

    /// The polar at the angles `alphas` (rad, in any order), each solved in a sweep outward from
    /// the angle nearest zero, up and down, as XFoil's `ASEQ` sweeps are run, so that each starts
    /// from its neighbour's solution; the points in the order of `alphas`.
    pub fn sweep(&self, alphas: &[f64]) -> Polar {
        let mut order: Vec<usize> = (0..alphas.len()).collect();
        order.sort_by(|&a, &b| alphas[a].total_cmp(&alphas[b]));
        let split = order.partition_point(|&k| alphas[k] < 0.0);
        let (down, up) = order.split_at(split);
        let mut points = vec![None; alphas.len()];
        for run in [up.to_vec(), down.iter().rev().copied().collect()] {
            let angles: Vec<f64> = run.iter().map(|&k| alphas[k]).collect();
            for (k, p) in run.into_iter().zip(self.polar(&angles).points) {
                points[k] = Some(p);
            }
        }
        Polar {
            reynolds: self.options.reynolds,
            ncrit: self.options.ncrit,
            points: points.into_iter().flatten().collect(),
        }
    }

    /// The two sides from the stagnation point, where the tangential velocity (along the panels'
    /// Selig order) changes sign from negative (the upper side's flow runs against it) to positive.
    fn sides(&self, tangential: &[f64]) -> Split {
        let n = tangential.len();
        let mid = &self.inviscid.mid;
        // The crossing nearest the leading edge (smallest x) where the sign changes.
        let k = (0..n - 1)
            .filter(|&i| tangential[i] <= 0.0 && tangential[i + 1] > 0.0)
            .min_by(|&a, &b| mid[a][0].total_cmp(&mid[b][0]))
            .unwrap_or(n / 2 - 1);
        let gap = |i: usize, j: usize| (mid[i][0] - mid[j][0]).hypot(mid[i][1] - mid[j][1]);
        let f = tangential[k] / (tangential[k] - tangential[k + 1]);
        let d = gap(k, k + 1);
        let walk = |indices: Vec<usize>, start: f64| {
            let mut side = Side::default();
            let mut s = start;
            for (m, &i) in indices.iter().enumerate() {
                if m > 0 {
                    s += gap(indices[m - 1], i);
                }
                side.s.push(s);
                side.ue.push(tangential[i].abs());
                side.x.push(mid[i][0]);
            }
            side
        };
        let upper_panels: Vec<usize> = (0..=k).rev().collect();
        let lower_panels: Vec<usize> = (k + 1..n).collect();
        Split {
            upper: walk(upper_panels.clone(), f.clamp(0.0, 1.0) * d),
            lower: walk(lower_panels.clone(), (1.0 - f).clamp(0.0, 1.0) * d),
            upper_panels,
            lower_panels,
        }
    }

    /// The outward velocity each panel blows for the layers' displacement: $d(u_e\delta^*)/ds$
    /// along each side, zero mass defect at the stagnation point.
    fn transpiration(&self, split: &Split, upper: &Layer, lower: &Layer) -> Vec<f64> {
        let mut out = vec![0.0; self.inviscid.len()];
        for (side, layer, panels) in
            [(&split.upper, upper, &split.upper_panels), (&split.lower, lower, &split.lower_panels)]
        {
            let m: Vec<f64> = side.ue.iter().zip(layer.displacement()).map(|(u, d)| u * d).collect();
            let count = m.len();
            let mut blow: Vec<f64> = (0..count)
                .map(|j| {
                    let (s0, m0) = if j == 0 { (0.0, 0.0) } else { (side.s[j - 1], m[j - 1]) };
                    let (s1, m1) = if j + 1 < count { (side.s[j + 1], m[j + 1]) } else { (side.s[j], m[j]) };
                    (m1 - m0) / (s1 - s0).max(1e-12)
                })
                .collect();
            // The displacement's step at transition would blow a spike that pulls transition
            // upstream from iteration to iteration; spread it over its neighbours.
            for _ in 0..SMOOTHING_PASSES {
                let before = blow.clone();
                for j in 1..count.saturating_sub(1) {
                    blow[j] = 0.25 * before[j - 1] + 0.5 * before[j] + 0.25 * before[j + 1];
                }
            }
            for (&panel, b) in panels.iter().zip(blow) {
                out[panel] = b;
            }
        }
        out
    }
}

/// The transpiration velocities of a solution: on each section panel, and the wake's sources.
#[derive(Debug, Clone)]
struct Transpiration {
    body: Vec<f64>,
    wake: Vec<f64>,
}

/// The two sides of a section's surface flow, with the panel behind each station.
#[derive(Debug, Clone)]
struct Split {
    upper: Side,
    lower: Side,
    upper_panels: Vec<usize>,
    lower_panels: Vec<usize>,
}

/// Polars computed once per section shape, Reynolds number, transition criterion and angles, and
/// shared after: a database of many shapes that share sections does not solve them again.
#[derive(Debug, Default)]
pub struct PolarCache {
    polars: Mutex<HashMap<String, Arc<Polar>>>,
}

impl PolarCache {
    /// An empty cache.
    pub fn new() -> Self {
        Self::default()
    }

    /// The polar of `airfoil` with `options` at `alphas` (rad), solved on first use.
    pub fn polar(&self, airfoil: &Airfoil, options: SectionOptions, alphas: &[f64]) -> Result<Arc<Polar>> {
        // The key: the section's shape (its coordinates' debug form names every parameter), the
        // options and the angles, each number in shortest round-trip form.
        let key = format!("{airfoil:?}|{options:?}|{alphas:?}");
        if let Some(p) =
            self.polars.lock().map_err(|_| PanelError::Section("the polar cache is poisoned".into()))?.get(&key)
        {
            return Ok(p.clone());
        }
        let polar = Arc::new(Section::new(airfoil, options)?.polar(alphas));
        let mut polars = self.polars.lock().map_err(|_| PanelError::Section("the polar cache is poisoned".into()))?;
        Ok(polars.entry(key).or_insert(polar).clone())
    }

    /// How many polars are cached.
    pub fn len(&self) -> usize {
        self.polars.lock().map(|p| p.len()).unwrap_or(0)
    }

    /// Whether none is.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use morph_geometry::Naca4;

    /// The cache solves a shape once: the same polar comes back shared, another Reynolds number
    /// is another entry.
    #[test]
    fn the_cache_solves_each_polar_once() {
        let cache = PolarCache::new();
        let airfoil = Airfoil::Naca4(Naca4::parse("2412").unwrap());
        let alphas = [0.0, 0.05];
        let a = cache.polar(&airfoil, SectionOptions::at_reynolds(1e6), &alphas).unwrap();
        let b = cache.polar(&airfoil, SectionOptions::at_reynolds(1e6), &alphas).unwrap();
        assert!(Arc::ptr_eq(&a, &b));
        cache.polar(&airfoil, SectionOptions::at_reynolds(2e6), &alphas).unwrap();
        assert_eq!(cache.len(), 2);
        assert_eq!(a.points.len(), 2);
    }
}
