//! A flat rectangular wing in the unsteady vortex lattice (`morph_panel::unsteady`): started
//! impulsively at t = 0, and optionally pitching about a spanwise line or plunging.
//!
//! ```text
//! cargo run --release --example unsteady_wing -- --span B --chord C --alpha DEG --speed V \
//!     --chordwise N --spanwise M [--motion impulsive|pitch|plunge] \
//!     [--amplitude-deg A | --amplitude-chords H] [--reduced-frequency K] [--cycles N] \
//!     [--duration-chords S] [--pivot-chords X] --out FILE.csv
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
//! Bad arguments print the reason and exit with code 2: among them an attitude that reaches 90°
//! (α plus the pitch amplitude, or plus the plunge's induced angle atan 2kH), a reduced frequency
//! whose wake wavelength πc/k spans fewer than four chordwise panels (k > πN/4), and a run
//! without a step.

use morph_dynamics::geometry::Reference;
use morph_dynamics::panel::unsteady::{RigidMotion, SurfaceGrid, UnsteadyLattice, UvlmOptions};
use nalgebra::Vector3;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Impulsive,
    Pitch,
    Plunge,
}

struct Arguments {
    span: f64,
    chord: f64,
    alpha: f64,
    speed: f64,
    chordwise: usize,
    spanwise: usize,
    kind: Kind,
    amplitude_deg: Option<f64>,
    amplitude_chords: Option<f64>,
    reduced_frequency: f64,
    cycles: f64,
    duration_chords: f64,
    pivot: f64,
    out: PathBuf,
}

fn arguments() -> Result<Arguments, String> {
    let mut args = std::env::args().skip(1);
    let (mut span, mut chord, mut alpha, mut speed, mut chordwise, mut spanwise, mut out) =
        (None, None, None, None, None, None, None);
    let mut a = Arguments {
        span: 0.0,
        chord: 0.0,
        alpha: 0.0,
        speed: 0.0,
        chordwise: 0,
        spanwise: 0,
        kind: Kind::Impulsive,
        amplitude_deg: None,
        amplitude_chords: None,
        reduced_frequency: 0.1,
        cycles: 3.0,
        duration_chords: 20.0,
        pivot: 0.25,
        out: PathBuf::new(),
    };
    while let Some(arg) = args.next() {
        let mut value = || args.next().ok_or_else(|| format!("{arg} needs a value"));
        let number = |v: String| -> Result<f64, String> {
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("{arg} needs a finite number, not {v:?}"))
        };
        let count = |v: String| -> Result<usize, String> {
            v.parse::<usize>()
                .ok()
                .filter(|&n| n > 0)
                .ok_or_else(|| format!("{arg} needs a positive whole number, not {v:?}"))
        };
        match arg.as_str() {
            "--span" => span = Some(number(value()?)?),
            "--chord" => chord = Some(number(value()?)?),
            "--alpha" => alpha = Some(number(value()?)?),
            "--speed" => speed = Some(number(value()?)?),
            "--chordwise" => chordwise = Some(count(value()?)?),
            "--spanwise" => spanwise = Some(count(value()?)?),
            "--motion" => {
                a.kind = match value()?.as_str() {
                    "impulsive" => Kind::Impulsive,
                    "pitch" => Kind::Pitch,
                    "plunge" => Kind::Plunge,
                    other => return Err(format!("unknown motion {other:?} (impulsive, pitch or plunge)")),
                }
            }
            "--amplitude-deg" => a.amplitude_deg = Some(number(value()?)?),
            "--amplitude-chords" => a.amplitude_chords = Some(number(value()?)?),
            "--reduced-frequency" => a.reduced_frequency = number(value()?)?,
            "--cycles" => a.cycles = number(value()?)?,
            "--duration-chords" => a.duration_chords = number(value()?)?,
            "--pivot-chords" => a.pivot = number(value()?)?,
            "--out" => out = Some(PathBuf::from(value()?)),
            other => return Err(format!("unexpected argument {other:?}")),
        }
    }
    let need = |name: &str, v: Option<f64>| v.ok_or_else(|| format!("{name} is required"));
    a.span = need("--span", span)?;
    a.chord = need("--chord", chord)?;
    a.alpha = need("--alpha", alpha)?.to_radians();
    a.speed = need("--speed", speed)?;
    a.chordwise = chordwise.ok_or("--chordwise is required")?;
    a.spanwise = spanwise.ok_or("--spanwise is required")?;
    a.out = out.ok_or("--out is required")?;
    for (name, v) in [("--span", a.span), ("--chord", a.chord), ("--speed", a.speed)] {
        if v <= 0.0 {
            return Err(format!("{name} must be positive"));
        }
    }
    if a.amplitude_deg.is_some() && a.amplitude_chords.is_some() {
        return Err("give --amplitude-deg (pitch) or --amplitude-chords (plunge), not both".into());
    }
    match a.kind {
        Kind::Pitch if a.amplitude_chords.is_some() => return Err("--amplitude-chords is for plunge".into()),
        Kind::Plunge if a.amplitude_deg.is_some() => return Err("--amplitude-deg is for pitch".into()),
        _ => {}
    }
    if a.kind != Kind::Impulsive && !(a.reduced_frequency > 0.0 && a.cycles > 0.0) {
        return Err("--reduced-frequency and --cycles must be positive".into());
    }
    if a.kind == Kind::Impulsive && !(a.duration_chords > 0.0) {
        return Err("--duration-chords must be positive (an impulsive run needs at least one step)".into());
    }
    // The attitude stays below the vertical: α plus the pitch, or plus the plunge's induced angle
    // atan(ωh/V) = atan(2kH).
    let swing = match a.kind {
        Kind::Impulsive => 0.0,
        Kind::Pitch => a.amplitude_deg.unwrap_or(1.0).abs(),
        Kind::Plunge => (2.0 * a.reduced_frequency * a.amplitude_chords.unwrap_or(0.05)).abs().atan().to_degrees(),
    };
    if a.alpha.to_degrees().abs() + swing >= 90.0 {
        let swing = if swing < 1e6 { format!("{swing:.3}") } else { format!("{swing:.3e}") };
        return Err(format!(
            "--alpha {} with a swing of {swing}° reaches 90°: the attitude must stay below the vertical",
            a.alpha.to_degrees()
        ));
    }
    // The shed wake's wavelength, πc/k, must span at least four chordwise panels' lengths.
    let k_most = PI * a.chordwise as f64 / 4.0;
    if a.kind != Kind::Impulsive && a.reduced_frequency > k_most {
        return Err(format!(
            "--reduced-frequency {} puts fewer than four panels in the wake's wavelength πc/k: use at most \
             {k_most:.3} with {} chordwise panels, or more panels",
            a.reduced_frequency, a.chordwise
        ));
    }
    // One million steps or rings is far beyond what a run on one machine finishes.
    let rings = a.chordwise as f64 * 2.0 * a.spanwise as f64;
    if rings > 2.0e4 {
        return Err(format!("{rings} rings on the wing is more than this example runs (20 000)"));
    }
    Ok(a)
}

fn run() -> Result<(), String> {
    let a = arguments()?;
    let grid = SurfaceGrid::rectangular(a.span, a.chord, a.chordwise, 2 * a.spanwise).map_err(|e| e.to_string())?;
    let quarter = Vector3::new(0.25 * a.chord, 0.0, 0.0);
    let pivot = Vector3::new(a.pivot * a.chord, 0.0, 0.0);
    let mut motion = RigidMotion::new(vec![grid], a.alpha, pivot, quarter).map_err(|e| e.to_string())?;
    let omega = 2.0 * a.reduced_frequency * a.speed / a.chord;
    let panel_time = a.chord / (a.chordwise as f64 * a.speed);
    let (duration, step) = match a.kind {
        Kind::Impulsive => (a.duration_chords * a.chord / a.speed, panel_time),
        Kind::Pitch | Kind::Plunge => {
            let period = 2.0 * PI / omega;
            (a.cycles * period, panel_time.min(period / 32.0))
        }
    };
    motion = match a.kind {
        Kind::Impulsive => Ok(motion),
        Kind::Pitch => motion.with_pitch(a.amplitude_deg.unwrap_or(1.0).to_radians(), omega),
        Kind::Plunge => motion.with_plunge(a.amplitude_chords.unwrap_or(0.05) * a.chord, omega),
    }
    .map_err(|e| e.to_string())?;
    let steps = (duration / step).ceil();
    if steps > 1.0e5 {
        return Err(format!("{steps} steps is more than this example runs (100 000): shorten the run"));
    }
    let reference = Reference { area: a.span * a.chord, chord: a.chord, span: a.span, point: quarter };
    let options = UvlmOptions::new(a.speed).with_step(step);
    let mut wing = UnsteadyLattice::new(motion, reference, options).map_err(|e| e.to_string())?;
    let start = Instant::now();
    let history = wing.run_for(duration).map_err(|e| e.to_string())?;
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
    if let Some(dir) = a.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    std::fs::write(&a.out, csv).map_err(|e| format!("{}: {e}", a.out.display()))?;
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

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("unsteady_wing: {e}");
            ExitCode::from(2)
        }
    }
}
