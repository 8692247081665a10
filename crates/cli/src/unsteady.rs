//! `morph unsteady`: a flat rectangular wing in the unsteady vortex lattice (`morph_panel::unsteady`): started
//! impulsively at t = 0, and optionally pitching about a spanwise line or plunging.
//!
//! ```text
//! morph unsteady --span B --chord C --alpha DEG --speed V \
//!     --chordwise N --spanwise M [--motion impulsive|pitch|plunge] \
//!     [--amplitude-deg A | --amplitude-chords H] [--reduced-frequency K] [--cycles N] \
//!     [--duration-chords S] [--pivot-chords X] [--free-wake] [--wake-tree THETA] \
//!     [--roll-up-tree THETA] --out FILE.csv
//! ```
//!
//! `--spanwise` counts panels per half span. `pitch` turns the wing about the line `X` chords aft
//! of the leading edge (default 0.25) by θ(t) = A sin(ωt) on top of α (A default 1°), `plunge`
//! moves it up by h(t) = H c sin(ωt) (H default 0.05), with ω = 2kV/c (k default 0.1), for
//! `--cycles` periods (default 3). An impulsive run lasts `--duration-chords` chords of travel
//! (default 20). The step is the time the air takes to cross a panel, and at most a 32nd of a
//! period. The CSV has `t_s,s_chords,alpha_deg,CL,CDi,Cm`: s_chords = Vt/c, alpha_deg the wing's
//! pitch attitude α + θ(t), the coefficients on the wing's area and chord, Cm about the quarter
//! chord, positive nose up. The wall time and the numbers of rings and wake rings go to stderr.
//! Bad arguments are refused with the reason (exit code 2 from `morph`): among them an attitude that reaches 90°
//! (α plus the pitch amplitude, or plus the plunge's induced angle atan 2kH), a reduced frequency
//! whose wake wavelength πc/k spans fewer than four chordwise panels (k > πN/4), and a run
//! without a step.

use crate::{input, Result};
use clap::{Args, ValueEnum};
use morph_dynamics::geometry::Reference;
use morph_dynamics::panel::unsteady::{RigidMotion, SurfaceGrid, UnsteadyLattice, UvlmOptions, WakeModel};
use nalgebra::Vector3;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// The wing's motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Motion {
    /// Started impulsively at t = 0 and held.
    Impulsive,
    /// Harmonic pitch about the pivot.
    Pitch,
    /// Harmonic plunge.
    Plunge,
}

/// `morph unsteady`'s arguments (lengths in m, speeds in m/s, angles in degrees).
#[derive(Debug, Clone, Args)]
#[command(about = "A flat rectangular wing in the unsteady vortex lattice: impulsive start, harmonic pitch or plunge")]
pub struct UnsteadyArgs {
    /// Span, m.
    #[arg(long, value_name = "B")]
    pub span: f64,
    /// Chord, m.
    #[arg(long, value_name = "C")]
    pub chord: f64,
    /// Angle of attack, degrees.
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub alpha: f64,
    /// Airspeed, m/s.
    #[arg(long, value_name = "V")]
    pub speed: f64,
    /// Chordwise rings.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub chordwise: u64,
    /// Spanwise rings per half span.
    #[arg(long, value_name = "M", value_parser = clap::value_parser!(u64).range(1..))]
    pub spanwise: u64,
    /// The motion.
    #[arg(long, value_enum, default_value_t = Motion::Impulsive)]
    pub motion: Motion,
    /// Pitch amplitude, degrees (default 1).
    #[arg(long, value_name = "A", allow_negative_numbers = true, conflicts_with = "amplitude_chords")]
    pub amplitude_deg: Option<f64>,
    /// Plunge amplitude, chords (default 0.05).
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    pub amplitude_chords: Option<f64>,
    /// Reduced frequency k = ωc/2V.
    #[arg(long, value_name = "K", default_value_t = 0.1)]
    pub reduced_frequency: f64,
    /// Periods of a pitch or plunge.
    #[arg(long, value_name = "N", default_value_t = 3.0)]
    pub cycles: f64,
    /// Chords of travel of an impulsive run.
    #[arg(long, value_name = "S", default_value_t = 20.0)]
    pub duration_chords: f64,
    /// The pitch axis, chords aft of the leading edge.
    #[arg(long = "pivot-chords", value_name = "X", default_value_t = 0.25, allow_negative_numbers = true)]
    pub pivot: f64,
    /// The wake's far field by a Barnes–Hut tree opened at this angle θ (0 to 1; a pitching
    /// wing's lift within about 1e-3 of its peak at 0.1, 1e-4 at 0.05); every segment directly
    /// without it.
    #[arg(long, value_name = "THETA")]
    pub wake_tree: Option<f64>,
    /// A free wake's roll-up (the velocity at the wake's own vertices) by a tree opened at this
    /// angle (0 to 1); `--wake-tree`'s angle without it.
    #[arg(long, value_name = "THETA")]
    pub roll_up_tree: Option<f64>,
    /// Let the wake roll up, each vertex moving with the local velocity (a free wake), instead
    /// of with the freestream.
    #[arg(long)]
    pub free_wake: bool,
    /// The file written.
    #[arg(long, short = 'o', value_name = "FILE.csv")]
    pub out: PathBuf,
    /// The file's format (`json`: an array of objects, one a step).
    #[arg(long, value_enum, default_value_t = crate::Format::Csv)]
    pub format: crate::Format,
}

/// The arguments checked, α in radians.
fn checked(args: &UnsteadyArgs) -> Result<UnsteadyArgs> {
    let mut a = args.clone();
    for (name, v) in [
        ("--span", a.span),
        ("--chord", a.chord),
        ("--alpha", a.alpha),
        ("--speed", a.speed),
        ("--reduced-frequency", a.reduced_frequency),
        ("--cycles", a.cycles),
        ("--duration-chords", a.duration_chords),
        ("--pivot-chords", a.pivot),
        ("--amplitude-deg", a.amplitude_deg.unwrap_or(0.0)),
        ("--amplitude-chords", a.amplitude_chords.unwrap_or(0.0)),
    ] {
        if !v.is_finite() {
            return Err(format!("{name} needs a finite number, not {v}").into());
        }
    }
    a.alpha = a.alpha.to_radians();
    for (name, v) in [("--span", a.span), ("--chord", a.chord), ("--speed", a.speed)] {
        if v <= 0.0 {
            return Err(format!("{name} must be positive").into());
        }
    }
    if a.amplitude_deg.is_some() && a.amplitude_chords.is_some() {
        return Err("give --amplitude-deg (pitch) or --amplitude-chords (plunge), not both".into());
    }
    match a.motion {
        Motion::Pitch if a.amplitude_chords.is_some() => return Err("--amplitude-chords is for plunge".into()),
        Motion::Plunge if a.amplitude_deg.is_some() => return Err("--amplitude-deg is for pitch".into()),
        _ => {}
    }
    if a.motion != Motion::Impulsive && !(a.reduced_frequency > 0.0 && a.cycles > 0.0) {
        return Err("--reduced-frequency and --cycles must be positive".into());
    }
    if a.motion == Motion::Impulsive && !(a.duration_chords > 0.0) {
        return Err("--duration-chords must be positive (an impulsive run needs at least one step)".into());
    }
    // The attitude stays below the vertical: α plus the pitch, or plus the plunge's induced angle
    // atan(ωh/V) = atan(2kH).
    let swing = match a.motion {
        Motion::Impulsive => 0.0,
        Motion::Pitch => a.amplitude_deg.unwrap_or(1.0).abs(),
        Motion::Plunge => (2.0 * a.reduced_frequency * a.amplitude_chords.unwrap_or(0.05)).abs().atan().to_degrees(),
    };
    if a.alpha.to_degrees().abs() + swing >= 90.0 {
        let swing = if swing < 1e6 { format!("{swing:.3}") } else { format!("{swing:.3e}") };
        return Err(format!(
            "--alpha {} with a swing of {swing}° reaches 90°: the attitude must stay below the vertical",
            a.alpha.to_degrees()
        )
        .into());
    }
    // The shed wake's wavelength, πc/k, must span at least four chordwise panels' lengths.
    let k_most = PI * a.chordwise as f64 / 4.0;
    if a.motion != Motion::Impulsive && a.reduced_frequency > k_most {
        return Err(format!(
            "--reduced-frequency {} puts fewer than four panels in the wake's wavelength πc/k: use at most \
             {k_most:.3} with {} chordwise panels, or more panels",
            a.reduced_frequency, a.chordwise
        )
        .into());
    }
    // One million steps or rings is far beyond what a run on one machine finishes.
    let rings = a.chordwise as f64 * 2.0 * a.spanwise as f64;
    if rings > 2.0e4 {
        return Err(format!("{rings} rings on the wing is more than this command runs (20 000)").into());
    }
    Ok(a)
}

/// Runs the wing and writes its CSV.
pub fn run(args: &UnsteadyArgs) -> Result<()> {
    let a = checked(args)?;
    let grid =
        SurfaceGrid::rectangular(a.span, a.chord, a.chordwise as usize, 2 * a.spanwise as usize).map_err(input)?;
    let quarter = Vector3::new(0.25 * a.chord, 0.0, 0.0);
    let pivot = Vector3::new(a.pivot * a.chord, 0.0, 0.0);
    let mut motion = RigidMotion::new(vec![grid], a.alpha, pivot, quarter).map_err(input)?;
    let omega = 2.0 * a.reduced_frequency * a.speed / a.chord;
    let panel_time = a.chord / (a.chordwise as f64 * a.speed);
    let (duration, step) = match a.motion {
        Motion::Impulsive => (a.duration_chords * a.chord / a.speed, panel_time),
        Motion::Pitch | Motion::Plunge => {
            let period = 2.0 * PI / omega;
            (a.cycles * period, panel_time.min(period / 32.0))
        }
    };
    motion = match a.motion {
        Motion::Impulsive => Ok(motion),
        Motion::Pitch => motion.with_pitch(a.amplitude_deg.unwrap_or(1.0).to_radians(), omega),
        Motion::Plunge => motion.with_plunge(a.amplitude_chords.unwrap_or(0.05) * a.chord, omega),
    }
    .map_err(input)?;
    let steps = (duration / step).ceil();
    if steps > 1.0e5 {
        return Err(format!("{steps} steps is more than this command runs (100 000): shorten the run").into());
    }
    let reference = Reference { area: a.span * a.chord, chord: a.chord, span: a.span, point: quarter };
    let mut options = UvlmOptions::new(a.speed).with_step(step);
    if let Some(theta) = a.wake_tree {
        options = options.with_wake_tree(theta);
    }
    if let Some(theta) = a.roll_up_tree {
        options = options.with_roll_up_tree(theta);
    }
    if a.free_wake {
        options = options.with_wake(WakeModel::Free);
    }
    let mut wing = UnsteadyLattice::new(motion, reference, options).map_err(input)?;
    let start = Instant::now();
    // run_for's steps, one at a time for the progress bar.
    let count = wing.steps_until(duration).map_err(input)? as u64;
    let bar = morph_report::progress_bar(count, "unsteady lattice");
    let history = (0..count)
        .map(|_| {
            bar.inc(1);
            wing.advance()
        })
        .collect::<std::result::Result<Vec<_>, _>>()
        .map_err(input)?;
    bar.finish_and_clear();
    let wall = start.elapsed();

    let mut csv = String::from("t_s,s_chords,alpha_deg,CL,CDi,Cm\n");
    for h in &history {
        let attitude = a.alpha + wing.motion().pitch(h.time).0;
        let c = &h.loads.coefficients;
        let _ = writeln!(
            csv,
            "{:.6},{:.6},{:.6},{:.8},{:.8},{:.8}",
            h.time,
            a.speed * h.time / a.chord,
            attitude.to_degrees(),
            c.lift,
            c.drag,
            c.pitch
        );
    }
    crate::write(&a.out, &a.format.render(&csv))?;
    eprintln!(
        "{} steps in {:.3} s wall time; {} rings, {} wake rings; wrote {}",
        history.len(),
        wall.as_secs_f64(),
        wing.rings(),
        wing.wake_rings(),
        a.out.display()
    );
    Ok(())
}
