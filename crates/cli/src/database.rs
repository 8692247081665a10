//! `morph database` and `morph merge`: an aircraft file's coefficient database, whole or one shard
//! of it, in the file format of [`morph_dynamics::panel::flight::shard_file`], and the shards of
//! one database merged into the whole file.
//!
//! ```text
//! morph database --aircraft FILE [--method vlm|panel] [--shard I --of N] --out FILE
//! morph merge SHARD... --out FILE
//! ```
//!
//! Shard `I` of `N` (0-based) holds a contiguous range of the grid's nodes; a Slurm job array runs
//! `--shard $SLURM_ARRAY_TASK_ID --of N`, and `morph merge shards/*.csv --out database.csv` checks
//! that the shards are of one aircraft definition, grid and solver and together hold every node
//! once, and writes the file that one `morph database` without `--shard` writes, byte for byte.

use crate::{write, MethodArg, Result};
use clap::Args;
use morph_dynamics::geometry::definition::AircraftDefinition;
use morph_dynamics::panel::flight::database::DatabaseOptions;
use morph_dynamics::panel::flight::shard_file::ShardFile;
use morph_report::progress_bar;
use std::path::{Path, PathBuf};

/// `morph database`'s arguments.
#[derive(Debug, Clone, Args)]
#[command(about = "An aircraft file's coefficient database, whole or one shard of it, to one CSV file")]
pub struct DatabaseArgs {
    /// The aircraft file (JSON, docs/aircraft-file.md).
    #[arg(long, value_name = "FILE")]
    pub aircraft: PathBuf,
    /// The solver.
    #[arg(long, value_enum, default_value_t = MethodArg::Vlm)]
    pub method: MethodArg,
    /// Which shard, 0-based (with --of).
    #[arg(long, value_name = "I", requires = "of")]
    pub shard: Option<usize>,
    /// How many shards the grid is cut into (with --shard).
    #[arg(long, value_name = "N", requires = "shard", value_parser = clap::value_parser!(u64).range(1..))]
    pub of: Option<u64>,
    /// The file written.
    #[arg(long, short = 'o', value_name = "FILE")]
    pub out: PathBuf,
}

/// `morph merge`'s arguments.
#[derive(Debug, Clone, Args)]
#[command(about = "Shards of one database (files of morph database --shard) into the whole file")]
pub struct MergeArgs {
    /// The shard files, in any order.
    #[arg(required = true, value_name = "SHARD")]
    pub shards: Vec<PathBuf>,
    /// The file written.
    #[arg(long, short = 'o', value_name = "FILE")]
    pub out: PathBuf,
}

/// Reads and checks an aircraft file, its warnings on stderr.
pub fn read_aircraft(path: &Path) -> Result<AircraftDefinition> {
    let file = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{file}: {e}"))?;
    let def = AircraftDefinition::from_json(&text).map_err(|e| format!("{file}: {e}"))?;
    for warning in def.warnings().map_err(|e| format!("{file}: {e}"))? {
        eprintln!("morph: warning: {file}: {warning}");
    }
    Ok(def)
}

/// Builds the database (or the shard) and writes its file.
pub fn run(args: &DatabaseArgs) -> Result<()> {
    let def = read_aircraft(&args.aircraft)?;
    let (index, count) = (args.shard.unwrap_or(0), args.of.map_or(1, |n| n as usize));
    if index >= count {
        return Err(format!("--shard {index} --of {count}: the shard is 0-based, below --of").into());
    }
    let options = DatabaseOptions::default().with_method(args.method.into());
    let bar = progress_bar(0, &format!("shard {index} of {count}"));
    let file = ShardFile::build(&def, &options, (index, count), &|done, total| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    })?;
    bar.finish_and_clear();
    write(&args.out, &file.to_text())
}

/// Merges the shards and writes the whole file.
pub fn merge(args: &MergeArgs) -> Result<()> {
    let files = args
        .shards
        .iter()
        .map(|p| {
            let text = std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?;
            ShardFile::parse(&text).map_err(|e| format!("{}: {e}", p.display()).into())
        })
        .collect::<Result<Vec<_>>>()?;
    write(&args.out, &ShardFile::merge(&files)?.to_text())
}
