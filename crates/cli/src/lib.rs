//! The `morph` command line: each subcommand is a module here, with its arguments (a `clap`
//! struct) and a function that does the work and returns its output, so that the binary, the
//! workspace's examples and the Python package run the same code.
//!
//! ```text
//! morph avl FILE.avl [--alpha DEG] [--beta DEG] [--method vlm|panel] [--mass F --velocity V --modes] [--run F.run]
//! morph study --aircraft FILE [--out DIR] [--method vlm|panel]
//! morph database --aircraft FILE [--method vlm|panel] [--shard I --of N] --out FILE
//! morph merge SHARD... --out FILE
//! morph unsteady --span B --chord C --alpha DEG --speed V --chordwise N --spanwise M [--motion …] --out FILE.csv
//! morph payoff --aircraft FILE [--out DIR] [--speed-from V --speed-to V --speeds N] [--mission F.json] [--cd0 C]
//! morph polar --naca 2412 --re 1e6 [--ncrit 9] [--alpha-from -6 --alpha-to 12 --alpha-step 1] [--afile F.dat] --out FILE.csv
//! ```
//!
//! Results go to stdout (or the files named by `--out`), warnings and progress bars to stderr (bars
//! only when it is a terminal). Bad input prints one line, `morph <command>: <reason>`, and exits
//! with code 2; `--help` on every subcommand says the rest.
//!
//! ```
//! let json = morph_cli::avl::case(&morph_cli::avl::AvlArgs::file("../../examples/data/plane.avl"))?;
//! let value: serde_json::Value = serde_json::from_str(&json)?;
//! assert!(value["CLa"].as_f64().unwrap() > 3.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod avl;
pub mod database;
pub mod payoff;
pub mod polar;
pub mod study;
pub mod unsteady;

use clap::{Parser, Subcommand};
use std::ffi::OsString;
use std::process::ExitCode;

/// What a command could not do: the reason, in one line, for the user.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input: a file that cannot be read or parsed, an option out of range, a case that does
    /// not solve.
    #[error("{0}")]
    Input(String),
    /// Reading or writing a file failed.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// The geometry refused the input.
    #[error(transparent)]
    Geometry(#[from] morph_dynamics::geometry::GeometryError),
    /// A solver refused the input.
    #[error(transparent)]
    Panel(#[from] morph_dynamics::panel::PanelError),
    /// The flight model refused the input.
    #[error(transparent)]
    Dynamics(#[from] morph_dynamics::dynamics::DynamicsError),
    /// A figure could not be drawn.
    #[error("figure: {0}")]
    Figure(String),
    /// Trim, linearisation or control design failed.
    #[error(transparent)]
    Control(#[from] morph_dynamics::control::ControlError),
}

impl From<String> for Error {
    fn from(message: String) -> Self {
        Error::Input(message)
    }
}

impl From<&str> for Error {
    fn from(message: &str) -> Self {
        Error::Input(message.to_string())
    }
}

/// The commands' result.
pub type Result<T> = std::result::Result<T, Error>;

/// Writes `text` to `path`, making its folder.
pub(crate) fn write(path: &std::path::Path, text: &str) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()).into())
}

/// `--format csv|json` of a command whose output is a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Format {
    /// A header line of column names, then a line a row.
    #[default]
    Csv,
    /// An array of objects, one a row, keyed by the column names.
    Json,
}

impl Format {
    /// `csv` (a header line, then rows) in this format: unchanged as CSV; as JSON, numbers where
    /// a cell reads as a finite one, `true`/`false`, `null` for a non-finite number, else a string.
    pub fn render(self, csv: &str) -> String {
        if self == Format::Csv {
            return csv.to_string();
        }
        let mut lines = csv.lines();
        let names: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
        let cell = |c: &str| match c {
            "true" | "false" => c.to_string(),
            _ => match c.parse::<f64>() {
                // Re-written in Rust's shortest round-trip form, which is always a JSON number.
                Ok(v) if v.is_finite() => format!("{v:?}"),
                Ok(_) => "null".to_string(),
                Err(_) => format!("{c:?}"),
            },
        };
        let rows: Vec<String> = lines
            .map(|l| {
                let fields: Vec<String> =
                    names.iter().zip(l.split(',')).map(|(n, c)| format!("{n:?}: {}", cell(c))).collect();
                format!("{{{}}}", fields.join(", "))
            })
            .collect();
        format!("[{}]\n", rows.join(",\n "))
    }
}

/// A library error as a command's.
pub(crate) fn input(e: impl std::fmt::Display) -> Error {
    Error::Input(e.to_string())
}

/// Aerodynamics and flight dynamics of morphing aircraft.
#[derive(Debug, Parser)]
#[command(name = "morph", version, about, propagate_version = true)]
pub struct Cli {
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// An AVL geometry file through the vortex lattice or the panel method: JSON on stdout.
    Avl(avl::AvlArgs),
    /// The whole chain on an aircraft file: database, trims, modes, a morph flight.
    Study(study::StudyArgs),
    /// An aircraft file's coefficient database, whole or one shard of it, to one file.
    Database(database::DatabaseArgs),
    /// Shards of one database into the whole file.
    Merge(database::MergeArgs),
    /// A rectangular wing in the unsteady vortex lattice: impulsive start, pitch or plunge.
    Unsteady(unsteady::UnsteadyArgs),
    /// A section's polar: the panel method coupled with an integral boundary layer.
    Polar(polar::PolarArgs),
    /// What morphing buys: section polars, performance, the best shape at every speed, a mission.
    Payoff(payoff::PayoffArgs),
}

impl Command {
    /// The subcommand's name, as typed.
    pub fn name(&self) -> &'static str {
        match self {
            Command::Avl(_) => "avl",
            Command::Study(_) => "study",
            Command::Database(_) => "database",
            Command::Merge(_) => "merge",
            Command::Unsteady(_) => "unsteady",
            Command::Polar(_) => "polar",
            Command::Payoff(_) => "payoff",
        }
    }

    /// Runs the command: its results on stdout or in its files.
    pub fn run(&self) -> Result<()> {
        match self {
            Command::Avl(a) => {
                println!("{}", avl::case(a)?);
                Ok(())
            }
            Command::Study(a) => study::run(a),
            Command::Database(a) => database::run(a),
            Command::Merge(a) => database::merge(a),
            Command::Unsteady(a) => unsteady::run(a),
            Command::Polar(a) => polar::run(a),
            Command::Payoff(a) => payoff::run(a),
        }
    }
}

/// Parses `args` (the program's name first) and runs the command: exit code 0 on success, 2 with
/// one line on stderr on bad input (clap's own for `--help` and `--version`).
pub fn main_with<I, T>(args: I) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                let _ = e.print();
                return ExitCode::from(2);
            }
            // clap's message up to its usage, in one line, without its "error: " (the usage and
            // tip are what --help says).
            let text = e.render().to_string();
            let message: Vec<&str> = text
                .lines()
                .take_while(|l| !l.is_empty() && !l.starts_with("Usage:"))
                .map(|l| l.trim().trim_start_matches("error: "))
                .collect();
            eprintln!("morph: {} (see --help)", message.join(" "));
            return ExitCode::from(2);
        }
    };
    match cli.command.run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("morph {}: {e}", cli.command.name());
            ExitCode::from(2)
        }
    }
}

/// `--method vlm|panel`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum MethodArg {
    /// The vortex lattice.
    #[default]
    Vlm,
    /// The source–doublet panel method.
    Panel,
}

impl std::str::FromStr for MethodArg {
    type Err = Error;
    /// `vlm` or `panel`, as `--method` takes it.
    fn from_str(name: &str) -> Result<Self> {
        <Self as clap::ValueEnum>::from_str(name, false)
            .map_err(|_| Error::Input(format!("method {name:?}: \"vlm\" or \"panel\"")))
    }
}

impl From<MethodArg> for morph_dynamics::panel::flight::database::Method {
    fn from(m: MethodArg) -> Self {
        match m {
            MethodArg::Vlm => Self::VortexLattice,
            MethodArg::Panel => Self::Panel,
        }
    }
}
