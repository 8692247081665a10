//! A free wake's cost against its size: a flat rectangular wing of 16 chordwise × 64-per-half
//! spanwise panels (span 8 chords, α = 5°, started impulsively, the step c/(16V)) whose wake rolls
//! up, timed step by step.
//!
//! ```text
//! cargo run --release -p morph-dynamics-cli --example free_wake_scaling -- \
//!     [--steps 2000] [--wake-tree 0.15] [--roll-up-tree 1.0] [--out DIR]
//! ```
//!
//! Writes `DIR/steps.csv` (`step,wake_rings,step_s,elapsed_s,CL,CDi`) and
//! `DIR/time_per_step.png` (a step's wall time against the wake rings, beside the line
//! a·N log N fitted to the second half of the run), and prints the whole run's wall time and the
//! log–log slope of a step's time against the wake rings over the second half.

use morph_dynamics::geometry::Reference;
use morph_dynamics::panel::unsteady::{RigidMotion, SurfaceGrid, UnsteadyLattice, UvlmOptions, WakeModel};
use morph_report::{line_plot, Series};
use nalgebra::Vector3;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (mut steps, mut wake_tree, mut roll_up, mut out) =
        (2000usize, 0.15, 1.0, PathBuf::from("target/free_wake_scaling"));
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        let mut value = || args.next().ok_or_else(|| format!("{flag} needs a value"));
        match flag.as_str() {
            "--steps" => steps = value()?.parse()?,
            "--wake-tree" => wake_tree = value()?.parse()?,
            "--roll-up-tree" => roll_up = value()?.parse()?,
            "--out" => out = value()?.into(),
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    let (span, chord, speed, chordwise, per_half) = (8.0, 1.0, 1.0, 16, 64);
    let grid = SurfaceGrid::rectangular(span, chord, chordwise, 2 * per_half)?;
    let quarter = Vector3::new(0.25 * chord, 0.0, 0.0);
    let motion = RigidMotion::new(vec![grid], 5f64.to_radians(), quarter, quarter)?;
    let reference = Reference { area: span * chord, chord, span, point: quarter };
    let options = UvlmOptions::new(speed)
        .with_step(chord / (chordwise as f64 * speed))
        .with_wake(WakeModel::Free)
        .with_wake_tree(wake_tree)
        .with_roll_up_tree(roll_up);
    let mut wing = UnsteadyLattice::new(motion, reference, options)?;
    std::fs::create_dir_all(&out)?;
    let mut csv = String::from("step,wake_rings,step_s,elapsed_s,CL,CDi\n");
    let mut timed = Vec::with_capacity(steps);
    let start = Instant::now();
    for step in 1..=steps {
        let begun = Instant::now();
        let loads = wing.advance()?;
        let seconds = begun.elapsed().as_secs_f64();
        let rings = wing.wake_rings();
        let c = &loads.loads.coefficients;
        writeln!(csv, "{step},{rings},{seconds:.6},{:.3},{:.8},{:.8}", start.elapsed().as_secs_f64(), c.lift, c.drag)?;
        timed.push((rings as f64, seconds));
    }
    let wall = start.elapsed().as_secs_f64();
    std::fs::write(out.join("steps.csv"), csv)?;

    // The second half: a·N log N by least squares, and the slope of log t against log N.
    let half = &timed[timed.len() / 2..];
    let nlogn = |n: f64| n * n.max(2.0).ln();
    let a =
        half.iter().map(|&(n, t)| t * nlogn(n)).sum::<f64>() / half.iter().map(|&(n, _)| nlogn(n).powi(2)).sum::<f64>();
    let (lx, ly): (Vec<f64>, Vec<f64>) = half.iter().map(|&(n, t)| (n.ln(), t.ln())).unzip();
    let (mx, my) = (lx.iter().sum::<f64>() / lx.len() as f64, ly.iter().sum::<f64>() / ly.len() as f64);
    let slope = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum::<f64>()
        / lx.iter().map(|x| (x - mx).powi(2)).sum::<f64>();
    let series = [
        Series { label: "a step, s".into(), points: timed[1..].to_vec(), dashed: false },
        Series {
            label: format!("{a:.3e} · N ln N (fitted to the second half)"),
            points: timed[1..].iter().map(|&(n, _)| (n, a * nlogn(n))).collect(),
            dashed: true,
        },
    ];
    line_plot(
        &out.join("time_per_step.png"),
        "Free wake: a step's wall time against the wake's size",
        "wake rings N",
        "wall time of a step, s",
        &series,
        false,
    )?;
    println!(
        "{steps} steps in {wall:.1} s wall time; {} rings, {} wake rings at the end; second half: slope of log t against log N {slope:.2}, a step {:.3}–{:.3} s",
        wing.rings(),
        wing.wake_rings(),
        half.iter().map(|p| p.1).fold(f64::INFINITY, f64::min),
        half.iter().map(|p| p.1).fold(0.0, f64::max)
    );
    Ok(())
}
