//! `morph polar`: a section's computed polar (the inviscid panel solution coupled with the
//! integral boundary layer, [`morph_dynamics::panel::section`]) as CSV.
//!
//! ```text
//! morph polar --naca 2412 --re 1e6 [--ncrit 9] [--alpha-from -6 --alpha-to 12 --alpha-step 1] --out FILE.csv
//! morph polar --afile FILE.dat --re 1e6 … --out FILE.csv
//! ```
//!
//! `--format json` writes the same rows as an array of objects.
//!
//! The CSV has `alpha_deg,cl,cd,cm,x_tr_upper,x_tr_lower,valid`: c_m about the quarter chord,
//! positive nose up; the transition points as fractions of the chord (1: laminar to the trailing
//! edge); `valid` false where the layer separates ahead of the trailing edge or the coupling does
//! not converge (the numbers there are not to be used). The angles are swept outward from the one
//! nearest zero, each point started from its neighbour's solution.

use crate::{input, Result};
use clap::Args;
use morph_dynamics::geometry::{Airfoil, CoordinateAirfoil, Naca4};
use morph_dynamics::panel::section::{Section, SectionOptions};
use std::path::PathBuf;

/// `morph polar`'s arguments.
#[derive(Debug, Clone, Args)]
#[command(
    about = "A section's polar from the panel method and boundary layer: alpha_deg,cl,cd,cm,x_tr_upper,x_tr_lower,valid"
)]
pub struct PolarArgs {
    /// A NACA 4-digit section, e.g. 2412.
    #[arg(long, value_name = "CODE", conflicts_with = "afile", required_unless_present = "afile")]
    pub naca: Option<String>,
    /// A coordinate file (Selig or Lednicer `.dat`).
    #[arg(long, value_name = "FILE.dat")]
    pub afile: Option<PathBuf>,
    /// Reynolds number on the chord.
    #[arg(long, value_name = "RE")]
    pub re: f64,
    /// Transition criterion N_crit of the e^N method.
    #[arg(long, value_name = "N", default_value_t = 9.0)]
    pub ncrit: f64,
    /// First angle of attack, degrees.
    #[arg(long, value_name = "DEG", default_value_t = -6.0, allow_negative_numbers = true)]
    pub alpha_from: f64,
    /// Last angle of attack, degrees.
    #[arg(long, value_name = "DEG", default_value_t = 12.0, allow_negative_numbers = true)]
    pub alpha_to: f64,
    /// Step, degrees.
    #[arg(long, value_name = "DEG", default_value_t = 1.0)]
    pub alpha_step: f64,
    /// The file written.
    #[arg(long, short = 'o', value_name = "FILE.csv")]
    pub out: PathBuf,
    /// The file's format.
    #[arg(long, value_enum, default_value_t = crate::Format::Csv)]
    pub format: crate::Format,
}

/// The angles from `from` to `to` by `step` (degrees), both ends included.
fn angles(from: f64, to: f64, step: f64) -> Result<Vec<f64>> {
    if !(from.is_finite() && to.is_finite() && step.is_finite() && step > 0.0 && to >= from) {
        return Err(format!(
            "--alpha-from {from} --alpha-to {to} --alpha-step {step}: finite, from ≤ to, a positive step"
        )
        .into());
    }
    let count = ((to - from) / step + 1e-9).floor() as usize + 1;
    if count > 10_000 {
        return Err(format!("{count} angles is more than this command solves (10 000)").into());
    }
    if !(from > -90.0 && to < 90.0) {
        return Err("the angles must lie between -90 and 90 degrees".into());
    }
    Ok((0..count).map(|k| from + k as f64 * step).collect())
}

/// Solves the polar and writes its CSV.
pub fn run(args: &PolarArgs) -> Result<()> {
    let airfoil = match (&args.naca, &args.afile) {
        (Some(code), _) => Airfoil::Naca4(Naca4::parse(code).map_err(|e| format!("--naca {code}: {e}"))?),
        (None, Some(path)) => {
            let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
            Airfoil::Coordinates(CoordinateAirfoil::parse_dat(&text).map_err(|e| format!("{}: {e}", path.display()))?)
        }
        (None, None) => return Err("give --naca CODE or --afile FILE.dat".into()),
    };
    let alphas = angles(args.alpha_from, args.alpha_to, args.alpha_step)?;
    let options = SectionOptions::at_reynolds(args.re).with_ncrit(args.ncrit);
    let section = Section::new(&airfoil, options).map_err(input)?;
    let radians: Vec<f64> = alphas.iter().map(|a| a.to_radians()).collect();
    crate::write(&args.out, &args.format.render(&section.sweep(&radians).to_csv()))
}
