//! The slides' study: source–doublet aerodynamics for a wing and tail with a symmetric and with a
//! cambered wing section, trimmed in pitch (zero tail incidence, no elevator), and a longitudinal
//! shape change flown with the slides' longitudinal model and its time-varying pitch inertia
//! ($I_{yy}\dot q = M_A - \dot I_{yy}q$), beside the same run with the inertia held.
//!
//! ```text
//! cargo run --release --example slides_longitudinal [-- --out DIR]
//! ```

mod common;

use common::{output_folder, Claims};
use morph_dynamics::dynamics::aero::{Controls, TableAero};
use morph_dynamics::dynamics::aircraft::Propulsion;
use morph_dynamics::dynamics::atmosphere::isa;
use morph_dynamics::dynamics::body::{Body, Motion, Part};
use morph_dynamics::dynamics::coefficient::{Coefficient, Load, Variable};
use morph_dynamics::dynamics::history::TimeHistory;
use morph_dynamics::dynamics::integrate::rk4;
use morph_dynamics::dynamics::longitudinal::{Longitudinal, LongitudinalState};
use morph_dynamics::dynamics::morph::Morphing;
use morph_dynamics::dynamics::schedule::{Profile, Schedule};
use morph_dynamics::dynamics::table::{CoefficientTables, Grid};
use morph_dynamics::dynamics::units::STANDARD_GRAVITY;
use morph_dynamics::geometry::{
    Layout, LiftingSurface, MorphParameters, Naca4, Reference, Section, Spacing, SurfaceMesh, Wing,
};
use morph_dynamics::nalgebra::{Matrix3, Vector3};
use morph_dynamics::panel::source_doublet::{PanelMethod, PanelOptions};
use morph_dynamics::panel::FlowCondition;
use morph_report::{line_plot, Series};

type Result<T> = std::result::Result<T, Box<dyn std::error::Error>>;

const MASS: f64 = 1.0;
const ALTITUDE: f64 = 100.0;

/// The wing (span 1.5 m, chord 0.3 m, `section`) and a NACA 0009 tail 0.75 m behind it.
fn aircraft(section: &str) -> Result<(PanelMethod, Reference)> {
    let p = Naca4::parse(section)?;
    let wing = MorphParameters {
        thickness: p.thickness(),
        camber: p.camber(),
        camber_position: p.camber_position().max(0.1),
        span: 1.5,
        root_chord: 0.3,
        tip_chord: 0.3,
        ..MorphParameters::default()
    }
    .wing("wing")?;
    let tail_section = Naca4::parse("0009")?;
    // Raised 0.1 m so that the wing's flat wake passes below it, not through it.
    let tail_at = |y: f64| Section::new(Vector3::new(0.075 + 0.75 - 0.0375, y, 0.1), 0.15, 0.0, tail_section.into());
    let tail = Wing::new("tail", vec![tail_at(0.0)?, tail_at(0.25)?], Layout::Mirrored)?;
    // Centre of gravity at 10 % of the wing chord: statically stable with the tail.
    let reference = Reference { area: wing.area(), chord: 0.3, span: 1.5, point: Vector3::new(0.03, 0.0, 0.0) };
    let surfaces =
        [LiftingSurface::new(wing, 14, 10, Spacing::Cosine), LiftingSurface::new(tail, 8, 4, Spacing::Cosine)];
    let mesh = SurfaceMesh::closed(&surfaces, 30.0)?;
    Ok((PanelMethod::new(mesh, reference, PanelOptions::default())?, reference))
}

fn main() -> Result<()> {
    let out = output_folder("slides_longitudinal")?;
    let rho = isa(ALTITUDE)?.density;
    println!("{:>9} {:>9} {:>8} {:>8} {:>9} {:>9}", "section", "α_trim°", "CL", "Cm0", "Cmα", "V_trim");
    let mut cambered = None;
    let mut claims = Claims::default();
    for section in ["0012", "2412"] {
        let (model, reference) = aircraft(section)?;
        let (s, d) = model.derivatives(&FlowCondition::new(20.0, 0.0))?;
        let (cl0, cm0) = (s.trefftz.lift, s.total.coefficients.pitch);
        let alpha_trim = -cm0 / d.alpha.pitch;
        let cl_trim = cl0 + d.alpha.lift * alpha_trim;
        let speed = if cl_trim > 1e-6 {
            (2.0 * MASS * STANDARD_GRAVITY / (rho * reference.area * cl_trim)).sqrt()
        } else {
            f64::NAN
        };
        println!(
            "{section:>9} {:>9.3} {cl_trim:>8.4} {cm0:>8.4} {:>9.4} {speed:>9.2}",
            alpha_trim.to_degrees(),
            d.alpha.pitch
        );
        claims.add(&format!("panel method, NACA {section} wing and tail: trimmed C_L"), format!("{cl_trim:.4}"));
        if section == "2412" {
            cambered = Some((s, d, reference, alpha_trim, speed));
        }
    }
    println!("(the symmetric section trims at nearly zero lift, the raised tail breaking the up–down symmetry; the cambered one trims lifting)");

    // A longitudinal shape change on the cambered aircraft: two 0.1 kg masses slide 0.15 m fore and
    // aft from t = 2 s to 5 s (the centre of gravity stays put), raising I_yy.
    let (s, d, reference, alpha_trim, speed) = cambered.ok_or("no cambered case")?;
    // The aircraft does not morph: no grid axes, every coefficient a constant.
    let tables = CoefficientTables::new(Grid::new(Vec::new())?);
    let cd0 = 0.02;
    let c = Coefficient::of;
    let constants = [
        (c(Load::Lift, Variable::Constant), s.trefftz.lift),
        (c(Load::Lift, Variable::Alpha), d.alpha.lift),
        (c(Load::Lift, Variable::PitchRate), d.pitch_rate.lift),
        (c(Load::Drag, Variable::Constant), cd0),
        (
            c(Load::Drag, Variable::Alpha),
            2.0 * (s.trefftz.lift + d.alpha.lift * alpha_trim) * d.alpha.lift
                / (std::f64::consts::PI * reference.span.powi(2) / reference.area * 0.9),
        ),
        (c(Load::Pitch, Variable::Constant), s.total.coefficients.pitch),
        (c(Load::Pitch, Variable::Alpha), d.alpha.pitch),
        (c(Load::Pitch, Variable::PitchRate), d.pitch_rate.pitch),
    ];
    let aero = TableAero::new(tables, [reference.area, reference.chord, reference.span], &constants)?;
    let drag = 0.5 * rho * speed * speed * reference.area * (cd0 + 0.01);
    let propulsion = Propulsion { static_thrust: drag, thrust_per_speed: 0.0 };
    let body = |moving: bool| -> Result<Body> {
        let schedule = if moving {
            Schedule::transition(0.0, 0.15, 2.0, 5.0, Profile::Smoothstep)?
        } else {
            Schedule::constant(0.0)?
        };
        let slide = |name: &str, side: f64| {
            Part::point(
                name,
                0.1,
                Motion::Slide {
                    base: Vector3::new(side * 0.1, 0.0, 0.0),
                    direction: Vector3::new(side, 0.0, 0.0),
                    schedule,
                },
            )
        };
        Ok(Body::new(vec![
            Part {
                name: "airframe".into(),
                mass: MASS - 0.2,
                inertia: Matrix3::from_diagonal(&Vector3::new(0.02, 0.015, 0.034)),
                motion: Motion::Fixed(Vector3::zeros()),
            },
            slide("front mass", 1.0),
            slide("rear mass", -1.0),
        ])?)
    };
    // Start 10 % slow, so that a phugoid is under way (q ≠ 0) when the shape changes.
    let x0 = LongitudinalState::new(
        0.9 * speed * alpha_trim.cos(),
        0.9 * speed * alpha_trim.sin(),
        0.0,
        alpha_trim,
        ALTITUDE,
    );
    let controls = Controls { throttle: 1.0, ..Controls::default() };
    let mut series = Vec::new();
    for (label, moving) in [("I_yy(t) with the −İ_yy q term", true), ("I_yy held", false)] {
        let model = Longitudinal {
            body: body(moving)?,
            aero: aero.clone(),
            propulsion,
            morphing: Morphing::fixed(Default::default())?,
            gravity: STANDARD_GRAVITY,
        };
        let run = rk4(|t, x| model.derivative(t, x, &controls).map(|d| d.0), 0.0, x0, 20.0, 0.002, 10)?;
        let mut history = TimeHistory::new(&["t_s", "u_mps", "w_mps", "q_radps", "theta_rad", "h_m", "Iyy_kgm2"]);
        for (t, x) in run.times.iter().zip(&run.states) {
            history.push(vec![*t, x[0], x[1], x[2], x[3], x[4], model.body.mass_state(*t).inertia[(1, 1)]])?;
        }
        let name = if moving { "morphing" } else { "held" };
        history.write_csv(&out.join(format!("shape_change_{name}.csv")))?;
        series.push(Series {
            label: label.into(),
            points: run.times.iter().zip(&run.states).map(|(t, x)| (*t, x[2].to_degrees())).collect(),
            dashed: !moving,
        });
    }
    let difference = series[0].points.iter().zip(&series[1].points).map(|(a, b)| (a.1 - b.1).abs()).fold(0.0, f64::max);
    println!("largest pitch-rate difference made by the time-varying inertia: {difference:.4} deg/s");
    claims.add("largest pitch-rate change by the sliding masses' −İ_yy q", format!("{difference:.3} °/s"));
    claims.write(&out)?;
    line_plot(
        &out.join("pitch_rate.png"),
        "Pitch rate through a longitudinal shape change (t = 2–5 s)",
        "t (s)",
        "q (deg/s)",
        &series,
        false,
    )?;
    println!("files in {}", out.display());
    Ok(())
}
