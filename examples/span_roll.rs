//! Henry & Pines's study on the default aircraft: roll by span morphing against roll by ailerons.
//!
//! The vortex lattice gives the roll control power of extending one wing tip, $L_{\delta y}$, and the
//! roll damping $C_{lp}$ of the telescoping wing at each extension (beside Henry & Pines's estimate
//! $C_{lp} = -\frac{C_{L\alpha}}{12}\frac{1+3\lambda}{1+\lambda}$); the one-degree-of-freedom models
//! $I_x\dot p = L_{\delta y}\delta y + (L_p - n_0)p$ and $I_x\dot p = L_{\delta_a}\delta_a + L_pp$ (with the
//! ailerons sized to the same moment, their Eq. 46) give time constants, steady rates and time
//! histories; the span model is also integrated with $\delta y(t)$ and $n_0(t)$ varying through the
//! extension. Then the same comparison in the full six-degree-of-freedom model from the cruise trim:
//! the default aircraft's file with its left half on a span parameter of its own and ailerons, its
//! right tip extended on its own schedule (its inertial terms, Henry & Pines's $\Delta L$ and $n_0$
//! among them, from the moving parts; every load of each asymmetric shape from the lattice of that
//! shape, through a database over both tips) against the ailerons ramped to the same rolling moment
//! (`roll_6dof.csv`, `roll_6dof.png`).
//!
//! ```text
//! cargo run --release --example span_roll [-- --out DIR]
//! ```

mod common;

use common::{output_folder, Claims};
use morph_dynamics::control::trim::{trim, TrimBounds, TrimTarget};
use morph_dynamics::dynamics::aero::{Controls, TableAero};
use morph_dynamics::dynamics::builtin;
use morph_dynamics::dynamics::coefficient::{Coefficient, Load, Variable};
use morph_dynamics::dynamics::definition;
use morph_dynamics::dynamics::history::TimeHistory;
use morph_dynamics::dynamics::integrate::rk4;
use morph_dynamics::dynamics::morph::MorphState;
use morph_dynamics::dynamics::morph::Morphing;
use morph_dynamics::dynamics::roll::{
    dimensional_roll_damping, roll_damping_coefficient, span_rate_damping, RollModel,
};
use morph_dynamics::dynamics::schedule::Schedule;
use morph_dynamics::dynamics::table::{Axis, Grid};
use morph_dynamics::geometry::definition::{AircraftDefinition, ControlDefinition};
use morph_dynamics::geometry::{Airfoil, Lattice, LiftingSurface, Naca4, Reference, Spacing, TelescopingWing};
use morph_dynamics::nalgebra::{Vector1, Vector3};
use morph_dynamics::panel::flight::database::{self, DatabaseOptions};
use morph_dynamics::panel::{FlowCondition, VlmOptions, VortexLattice};
use morph_report::{line_plot, Series};

/// The default aircraft's cruise: 60 ft/s at 200 ft.
static CRUISE: std::sync::LazyLock<morph_dynamics::geometry::definition::CruiseDefinition> =
    std::sync::LazyLock::new(|| builtin::definition().cruise);

type Result<T> = std::result::Result<T, Box<dyn std::error::Error>>;

/// The default aircraft's wing and tip sections, read from its file.
struct Mav {
    file: AircraftDefinition,
    chord: f64,
    semispan: f64,
    /// The extension of each tip at full span change, m.
    extension: f64,
    tip_section_mass: f64,
}

impl Mav {
    fn new() -> Result<Self> {
        let file = builtin::definition();
        let [_, chord, span] = definition::default_reference(&file)?;
        let extended = file.geometry(&[0.0, 1.0], Vector3::zeros())?.reference.span;
        let tip = file.mass.iter().find(|m| m.name == "right tip section").ok_or("no right tip section")?;
        Ok(Self { chord, semispan: 0.5 * span, extension: 0.5 * (extended - span), tip_section_mass: tip.mass, file })
    }

    /// The default aircraft with its left wing half and tip section on a morph parameter of their
    /// own, `left_span` (its last): span morphing used asymmetrically, as a roll control; and with
    /// ailerons to compare it with.
    fn asymmetric(&self) -> Result<AircraftDefinition> {
        let mut file = self.file.with_left_half_on("wing", "span", "left_span", &["left tip section"])?;
        let wing = file.surfaces.iter_mut().find(|s| s.name == "wing").ok_or("no wing")?;
        // Ailerons on the outer 40 % of each half, so that the lattice gives their rolling and
        // (adverse) yawing moments as it gives the extended tip's.
        wing.controls.push(ControlDefinition {
            name: "aileron".into(),
            from: 0.6,
            to: 1.0,
            hinge: 0.75,
            gain: 1.0,
            duplicate_sign: -1.0,
        });
        file.validate()?;
        Ok(file)
    }
}

/// The telescoping wing's rolling-moment coefficient and derivatives at extensions (right, left).
fn solve(mav: &Mav, right: f64, left: f64, alpha: f64) -> Result<(f64, f64, f64, Reference)> {
    let wing = TelescopingWing {
        root_chord: mav.chord,
        inner_tip_chord: mav.chord,
        inner_semispan: mav.semispan,
        extension_right: right,
        extension_left: left,
        sweep: 0.0,
        airfoil: Airfoil::Naca4(Naca4::parse("2412")?),
    }
    .build("wing")?;
    // Coefficients on the baseline wing's reference, so that moments compare across extensions.
    let reference = Reference {
        area: 2.0 * mav.semispan * mav.chord,
        chord: mav.chord,
        span: 2.0 * mav.semispan,
        point: Default::default(),
    };
    let model = VortexLattice::new(
        Lattice::new(&[LiftingSurface::new(wing, 6, 16, Spacing::Cosine)])?,
        reference,
        VlmOptions::default(),
    )?;
    let (s, d) = model.derivatives(&FlowCondition::new(CRUISE.speed, alpha))?;
    Ok((s.total.coefficients.roll, d.roll_rate.roll, d.alpha.lift, reference))
}

fn main() -> Result<()> {
    let out = output_folder("span_roll")?;
    let mav = Mav::new()?;
    let alpha = 3f64.to_radians();
    let rho = morph_dynamics::dynamics::atmosphere::isa(CRUISE.altitude)?.density;
    let q = 0.5 * rho * CRUISE.speed * CRUISE.speed;

    // C_lp against span (symmetric extension) beside Henry & Pines's estimate.
    let mut clp_history = TimeHistory::new(&["extension_m", "Clp_vlm", "Clp_henry_pines"]);
    let (mut ours, mut theirs) = (Vec::new(), Vec::new());
    for k in 0..=6 {
        let e = mav.extension * f64::from(k) / 6.0;
        let (_, clp, cla, r) = solve(&mav, e, e, alpha)?;
        // Both on the baseline wing's reference (area, span), as the lattice reports it: the
        // estimate is made with the extended wing's own lift slope and span, then rescaled by
        // S b² (∝ b³ at constant chord).
        let ratio = 2.0 * (mav.semispan + e) / r.span;
        let estimate = roll_damping_coefficient(cla / ratio, 1.0)? * ratio.powi(3);
        clp_history.push(vec![e, clp, estimate])?;
        ours.push((e * 100.0, clp));
        theirs.push((e * 100.0, estimate));
    }
    clp_history.write_csv(&out.join("clp.csv"))?;
    line_plot(
        &out.join("clp.png"),
        "Roll damping against extension",
        "extension of each tip (cm)",
        "C_lp (baseline S and b)",
        &[
            Series { label: "vortex lattice".into(), points: ours, dashed: false },
            Series { label: "Henry & Pines estimate".into(), points: theirs, dashed: true },
        ],
        false,
    )?;

    // Roll control power of extending the right tip (N·m per m) and the roll damping (N·m·s).
    let dy = mav.extension;
    let (cl_extended, clp, _, r) = solve(&mav, dy, 0.0, alpha)?;
    let (cl_base, ..) = solve(&mav, 0.0, 0.0, alpha)?;
    // A longer right wing lifts more on the right: it rolls the aircraft left (negative).
    let l_dy = (cl_extended - cl_base) * q * r.area * r.span / dy;
    let l_p = dimensional_roll_damping(clp, q, r.area, r.span, CRUISE.speed);
    let inertia =
        definition::body(&mav.file, &Morphing::fixed(MorphState::from([0.0, 0.0]))?)?.mass_state(0.0).inertia[(0, 0)];
    let (section, y0, duration) = (mav.tip_section_mass, mav.semispan - 0.5 * mav.extension, 0.5);
    let rate = dy / duration;
    let span_model = RollModel::span(inertia, l_dy, dy, l_p, section, y0, rate)?;
    let aileron_model = RollModel::aileron(inertia, l_dy * dy / 0.1, 0.1, l_p)?;
    println!(
        "I_x = {inertia:.4} kg m², L_dy = {l_dy:.3} N m/m, L_p = {l_p:.4} N m s, n0 = {:.5} N m s",
        span_rate_damping(section, y0, dy, rate)
    );
    println!(
        "span morphing: tau = {:.4} s, steady roll rate {:.3} rad/s",
        span_model.time_constant(),
        span_model.steady_rate()
    );
    println!(
        "ailerons:      tau = {:.4} s, steady roll rate {:.3} rad/s",
        aileron_model.time_constant(),
        aileron_model.steady_rate()
    );
    let mut claims = Claims::default();
    claims.add("roll control power of one tip, L_δy", format!("{l_dy:.1} N·m/m"));
    claims.add("roll damping, L_p", format!("{l_p:.3} N·m·s"));
    claims.add(
        "span-rate damping n0, full extension in 0.5 s",
        format!("{:.3} N·m·s", span_rate_damping(section, y0, dy, rate)),
    );
    claims.add(
        "time constant, span morphing and ailerons",
        format!("{:.4} s and {:.4} s", span_model.time_constant(), aileron_model.time_constant()),
    );
    claims.add(
        "steady roll rate, span morphing and ailerons",
        format!("{:.3} rad/s and {:.3} rad/s", span_model.steady_rate(), aileron_model.steady_rate()),
    );

    // The span model with δy(t) and n0(t) varying through the extension, beside both closed forms.
    let schedule = Schedule::ramp(0.0, dy, 0.0, duration)?;
    let varying = |t: f64, p: &Vector1<f64>| {
        let s = schedule.at(t);
        Ok(Vector1::new((l_dy * s.value + (l_p - span_rate_damping(section, y0, s.value, s.rate)) * p[0]) / inertia))
    };
    let run = rk4(varying, 0.0, Vector1::new(0.0), 3.0, 1e-3, 10)?;
    let mut history = TimeHistory::new(&["t_s", "p_span_closed_form", "p_span_varying", "p_aileron"]);
    for (t, p) in run.times.iter().zip(&run.states) {
        history.push(vec![*t, span_model.rate(0.0, *t), p[0], aileron_model.rate(0.0, *t)])?;
    }
    history.write_csv(&out.join("roll.csv"))?;
    let series = |name: &str, column: &str, dashed: bool| Series {
        label: name.into(),
        points: history
            .channel("t_s")
            .unwrap_or_default()
            .into_iter()
            .zip(history.channel(column).unwrap_or_default())
            .collect(),
        dashed,
    };
    line_plot(
        &out.join("roll.png"),
        "Roll rate: span morphing against ailerons",
        "t (s)",
        "p (rad/s)",
        &[
            series("span, closed form", "p_span_closed_form", false),
            series("span, δy(t) and n0(t)", "p_span_varying", true),
            series("ailerons", "p_aileron", false),
        ],
        false,
    )?;
    six_dof(&out, &mav, duration, &mut claims)?;
    claims.write(&out)?;
    println!("files in {}", out.display());
    Ok(())
}

/// Roll by extending the right tip against roll by ailerons giving the same rolling moment, in the
/// full six-degree-of-freedom model from the cruise trim, both ramped in over `duration`. Both fly
/// the vortex-lattice database of the asymmetric aircraft: the lateral derivatives, the ailerons'
/// rolling and yawing moments, and the loads of each asymmetric shape from the lattice of that
/// shape, whole.
fn six_dof(out: &std::path::Path, mav: &Mav, duration: f64, claims: &mut Claims) -> Result<()> {
    let file = mav.asymmetric()?;
    // Sweep held at 0 (its axis spans the file's range), each tip over 0, ½ and 1.
    let axes = file.parameters.iter().map(|p| {
        let values = if p.name == "sweep" { vec![p.min, p.max] } else { vec![0.0, 0.5, 1.0] };
        Axis::new(&p.name, values)
    });
    let grid = Grid::new(axes.collect::<std::result::Result<_, _>>()?)?;
    let tables = database::build(&file, &grid, &DatabaseOptions::default(), &|_, _| {})?;
    let baseline = MorphState::from([0.0, 0.0, 0.0]);
    let aero = TableAero::from_definition(&file, tables)?;
    let right = Schedule::ramp(0.0, 1.0, 0.0, duration)?;
    let morphing_aircraft =
        definition::aircraft(&file, Morphing::from([Schedule::STILL, right, Schedule::STILL]), aero.clone())?;
    let conventional = definition::aircraft(&file, Morphing::fixed(baseline)?, aero)?;
    let target = TrimTarget { airspeed: CRUISE.speed, altitude: CRUISE.altitude, flight_path_angle: 0.0, time: 0.0 };
    let trimmed = trim(&conventional, &target, &TrimBounds::default())?;
    // Ailerons sized to the full extension's rolling moment at the trim (each shape's coefficient
    // on its own reference), ramped in as the tip extends.
    let roll = |state: MorphState| -> Result<f64> {
        let c = |per| conventional.aero.coefficient(&Coefficient::of(Load::Roll, per), &state);
        let [area, _, span] = conventional.aero.reference_at(&state)?;
        Ok((c(Variable::Constant)? + c(Variable::Alpha)? * trimmed.alpha) * area * span)
    };
    let [area, _, span] = conventional.aero.reference_at(&baseline)?;
    let extended = (roll(MorphState::from([0.0, 1.0, 0.0]))? - roll(baseline)?) / (area * span);
    let aileron =
        extended / conventional.aero.coefficient(&Coefficient::of(Load::Roll, Variable::Control(1)), &baseline)?;
    // The roll damping L_p = C_lp q S b²/2V of each shape: the longer half damps more.
    let q = 0.5 * morph_dynamics::dynamics::atmosphere::isa(CRUISE.altitude)?.density * CRUISE.speed.powi(2);
    let damping = |state: MorphState| -> Result<f64> {
        let [area, _, span] = conventional.aero.reference_at(&state)?;
        let clp = conventional.aero.coefficient(&Coefficient::of(Load::Roll, Variable::RollRate), &state)?;
        Ok(clp * q * area * span * span / (2.0 * CRUISE.speed))
    };
    println!(
        "the lattice of the asymmetric aircraft: extending the right tip adds C_l = {extended:.5} at the trim's α \
         ({:.3} N m/m on the baseline reference)",
        extended * q * area * span / mav.extension
    );
    let (damped, more_damped) = (damping(baseline)?, damping(MorphState::from([0.0, 1.0, 0.0]))?);
    println!("roll damping L_p: {damped:.4} N m s at the baseline, {more_damped:.4} N m s with the right tip extended");
    claims.add("6-DOF: C_l of the right tip extended, at the trim's α", format!("{extended:.4}"));
    claims.add(
        "6-DOF: the same per metre on the baseline reference",
        format!("{:.1} N·m/m", extended * q * area * span / mav.extension),
    );
    claims.add("6-DOF: aileron of the same moment", format!("{:.1}°", aileron.to_degrees()));
    claims.add(
        "6-DOF: roll damping L_p, baseline and right tip extended",
        format!("{damped:.2} and {more_damped:.2} N·m·s"),
    );
    let ramp = Schedule::ramp(0.0, aileron, 0.0, duration)?;
    let span_run =
        rk4(|t, x| morphing_aircraft.derivative(t, x, &trimmed.controls), 0.0, trimmed.state, 1.5, 1e-3, 10)?;
    let aileron_run = rk4(
        |t, x| conventional.derivative(t, x, &Controls { aileron: ramp.at(t).value, ..trimmed.controls }),
        0.0,
        trimmed.state,
        1.5,
        1e-3,
        10,
    )?;
    let mut history = TimeHistory::new(&["t_s", "p_span_radps", "p_aileron_radps", "phi_span_rad", "phi_aileron_rad"]);
    for ((t, a), b) in span_run.times.iter().zip(&span_run.states).zip(&aileron_run.states) {
        history.push(vec![*t, a[3], b[3], a[6], b[6]])?;
    }
    history.write_csv(&out.join("roll_6dof.csv"))?;
    let channel = |name: &str| {
        history.channel("t_s").unwrap_or_default().into_iter().zip(history.channel(name).unwrap_or_default()).collect()
    };
    line_plot(
        &out.join("roll_6dof.png"),
        "Roll rate in the full 6-DOF: right tip extended against ailerons of the same moment",
        "t (s)",
        "p (rad/s)",
        &[
            Series {
                label: "right tip extended (moving parts)".into(),
                points: channel("p_span_radps"),
                dashed: false,
            },
            Series { label: "ailerons".into(), points: channel("p_aileron_radps"), dashed: true },
        ],
        false,
    )?;
    let last = |x: &[morph_dynamics::dynamics::aircraft::State]| x.last().map_or(0.0, |s| s[6]);
    claims.add(
        "6-DOF: bank after 1.5 s, extending tip and ailerons",
        format!("{:.0}° and {:.0}°", last(&span_run.states).to_degrees(), last(&aileron_run.states).to_degrees()),
    );
    println!(
        "full 6-DOF, 1.5 s: bank {:.2}° by the extending tip, {:.2}° by ailerons of {:.2}°",
        last(&span_run.states).to_degrees(),
        last(&aileron_run.states).to_degrees(),
        aileron.to_degrees()
    );
    Ok(())
}
