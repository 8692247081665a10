//! Helpers shared by the examples: the output folder, the JSON command-line convention, the numbers the docs state (`claims.md`), and the sphere's closed form.

#![allow(dead_code)]

use morph_dynamics::nalgebra::Vector3;
use morph_dynamics::panel::PanelMethod;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// `--out DIR` if given, else `target/<example>/`; created if missing.
pub fn output_folder(example: &str) -> std::io::Result<PathBuf> {
    let args: Vec<String> = std::env::args().collect();
    let out = args
        .iter()
        .position(|a| a == "--out")
        .and_then(|i| args.get(i + 1))
        .map_or_else(|| PathBuf::from("target").join(example), PathBuf::from);
    std::fs::create_dir_all(&out)?;
    Ok(out)
}

/// The numbers a study's docs state, as the rows of a Markdown table `| claim | value |` written to
/// `claims.md` in its output folder: CI requires every row to stand in `docs/validation.md`
/// (`.ci/check_rows.py`), so a number that moves fails it until the docs say the new one.
#[derive(Debug, Default)]
pub struct Claims {
    rows: Vec<(String, String)>,
}

impl Claims {
    /// A claim and its value as the docs print it.
    pub fn add(&mut self, claim: &str, value: String) {
        self.rows.push((claim.to_string(), value));
    }

    /// Writes `claims.md` into `out`.
    pub fn write(&self, out: &Path) -> std::io::Result<()> {
        let mut text = String::from("| claim | value |\n|---|---|\n");
        for (claim, value) in &self.rows {
            text.push_str(&format!("| {claim} | {value} |\n"));
        }
        std::fs::write(out.join("claims.md"), text)
    }
}

/// Prints the JSON a command-line example made, or its error on stderr with exit code 2.
pub fn print_json(example: &str, result: Result<String, String>) -> ExitCode {
    match result {
        Ok(json) => {
            println!("{json}");
            ExitCode::SUCCESS
        }
        Err(message) => {
            eprintln!("{example}: {message}");
            ExitCode::from(2)
        }
    }
}

/// The largest |C_p − (1 − 9/4 sin²θ)| over a unit sphere's panels with the freestream along z
/// (θ from the z axis): the potential-flow solution the panel method should reproduce.
pub fn sphere_cp_error(model: &PanelMethod, cp: &[f64]) -> f64 {
    let exact = |centroid: &Vector3<f64>| 1.0 - 2.25 * centroid.normalize().cross(&Vector3::z()).norm_squared();
    model.mesh().panels.iter().zip(cp).map(|(p, cp)| (cp - exact(&p.centroid)).abs()).fold(0.0, f64::max)
}
