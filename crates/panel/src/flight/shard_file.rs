//! A database, whole or one shard of it, as one text file: what `morph database` writes, `morph
//! merge` reads, and a cluster's tasks pass back.
//!
//! The file is CSV with a header of `#` lines, so `pandas.read_csv(path, comment="#")` reads its
//! rows:
//!
//! ```text
//! # morph-dynamics database, format 1
//! # aircraft: swept glider
//! # definition: 23c5741d6595d03f
//! # grid: ce1c0762c901a3ad (27 nodes: span 3, sweep 3, dihedral 3)
//! # options: 32cf32a6da8adfc1 (vlm, alpha 0.03490658503988659 rad, mach 0.0)
//! # nodes: 9 to 18 of 27
//! node,span,sweep,dihedral,CL0,CL_alpha,…
//! 9,5e-1,0e0,0e0,1.8398027720289817e-1,5.304446274811977e0,…
//! ```
//!
//! - `definition`, `grid` and `options` are fingerprints (64-bit FNV-1a, as 16 hexadecimal digits)
//!   of the aircraft definition as parsed (whitespace and key order in its file do not count), of
//!   the grid's axes and values, and of the [`DatabaseOptions`]: [`ShardFile::merge`] refuses
//!   shards whose fingerprints differ, and [`ShardFile::tables`] a definition that is not the
//!   file's. They detect a mix-up, not tampering.
//! - `nodes: a to b of n`: the file holds the grid's nodes `a..b` (row-major, the last parameter
//!   fastest) of `n`; a whole database is `0 to n of n`.
//! - One row a node: its number, its parameter values, then every coefficient in the order of
//!   [`database::keys`], named as [`CoefficientTables::name`] names them (SI, per radian, rates
//!   per $pb/2V$, $qc/2V$, $rb/2V$).
//! - Numbers are written in the shortest form that reads back to the same `f64` (`{:e}`), so a
//!   database merged from shards is the same file, byte for byte, as the one built whole.

use super::database::{self, DatabaseOptions, Method, Shard};
use crate::error::{PanelError, Result};
use morph_dynamics_core::table::{CoefficientTables, Grid};
use morph_geometry::definition::AircraftDefinition;
use std::fmt::Write as _;

/// The first line of every file.
pub const FORMAT: &str = "morph-dynamics database, format 1";

/// One database file: a shard's rows with what they were built from.
#[derive(Debug, Clone, PartialEq)]
pub struct ShardFile {
    /// The aircraft's name (for the reader; the fingerprint is what is checked).
    pub aircraft: String,
    /// Fingerprint of the aircraft definition ([`fingerprint`]).
    pub definition: String,
    /// Fingerprint of the grid, with its description (`27 nodes: span 3, …`).
    pub grid: String,
    /// Fingerprint of the build options, with their description.
    pub options: String,
    /// Nodes in the whole grid.
    pub total: usize,
    /// The morph parameters' names, the grid's axes in order.
    pub parameters: Vec<String>,
    /// The coefficients' names, in the order of [`database::keys`].
    pub keys: Vec<String>,
    /// The parameter values of each of the shard's nodes.
    pub states: Vec<Vec<f64>>,
    /// The nodes and their coefficients.
    pub shard: Shard,
}

/// 64-bit FNV-1a of `text`, as 16 hexadecimal digits.
fn fnv1a(text: &str) -> String {
    let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3));
    format!("{hash:016x}")
}

/// The fingerprint of a definition: of its parsed form (every value, in shortest round-trip
/// form), so the same aircraft written with other whitespace or key order has the same one.
pub fn fingerprint(definition: &AircraftDefinition) -> String {
    fnv1a(&format!("{definition:?}"))
}

fn grid_line(grid: &Grid) -> String {
    let axes: Vec<String> = grid.axes().iter().map(|a| format!("{} {}", a.name(), a.values().len())).collect();
    let values: Vec<String> = grid.axes().iter().map(|a| format!("{}={:?}", a.name(), a.values())).collect();
    format!("{} ({} nodes: {})", fnv1a(&values.join(";")), grid.node_count(), axes.join(", "))
}

fn options_line(options: &DatabaseOptions) -> String {
    let method = match options.method {
        Method::VortexLattice => "vlm",
        Method::Panel => "panel",
    };
    format!("{} ({method}, alpha {:?} rad, mach {:?})", fnv1a(&format!("{options:?}")), options.alpha, options.mach)
}

/// The first word of a fingerprint line (the hash without its description).
fn hash(line: &str) -> &str {
    line.split_whitespace().next().unwrap_or("")
}

fn bad(problem: String) -> PanelError {
    PanelError::Database(problem)
}

impl ShardFile {
    /// The file of `shard` of the database of `definition` over `grid` built with `options`.
    pub fn new(definition: &AircraftDefinition, grid: &Grid, options: &DatabaseOptions, shard: Shard) -> Result<Self> {
        let total = grid.node_count();
        if shard.nodes.end > total || shard.rows.len() != shard.nodes.len() {
            return Err(bad(format!("a shard of nodes {:?} for a grid of {total}", shard.nodes)));
        }
        let keys = database::key_names(definition, grid)?;
        if shard.rows.iter().any(|r| r.len() != keys.len()) {
            return Err(bad(format!("a shard's rows need {} coefficients", keys.len())));
        }
        let states = grid.node_states()[shard.nodes.clone()].iter().map(|s| s.values().to_vec()).collect();
        Ok(Self {
            aircraft: definition.name.clone(),
            definition: fingerprint(definition),
            grid: grid_line(grid),
            options: options_line(options),
            total,
            parameters: grid.axes().iter().map(|a| a.name().to_string()).collect(),
            keys,
            states,
            shard,
        })
    }

    /// Shard `index` of `count` (0-based) of the database of `definition`, solved in parallel;
    /// `(0, 1)` is the whole database. `progress` as [`database::build_shard`]'s.
    pub fn build(
        definition: &AircraftDefinition,
        options: &DatabaseOptions,
        (index, count): (usize, usize),
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<Self> {
        let grid = database::grid(definition)?;
        let shard = database::build_shard(definition, &grid, options, (index, count), progress)?;
        Self::new(definition, &grid, options, shard)
    }

    /// Whether the file holds every node of its grid.
    pub fn is_complete(&self) -> bool {
        self.shard.nodes == (0..self.total)
    }

    /// The file's text (the module's format).
    pub fn to_text(&self) -> String {
        let mut s = format!("# {FORMAT}\n");
        // A name is one line of the header.
        let name = self.aircraft.replace(['\n', '\r'], " ");
        let _ = writeln!(s, "# aircraft: {name}");
        let _ = writeln!(s, "# definition: {}", self.definition);
        let _ = writeln!(s, "# grid: {}", self.grid);
        let _ = writeln!(s, "# options: {}", self.options);
        let _ = writeln!(s, "# nodes: {} to {} of {}", self.shard.nodes.start, self.shard.nodes.end, self.total);
        let _ = writeln!(s, "node,{},{}", self.parameters.join(","), self.keys.join(","));
        for ((node, state), row) in self.shard.nodes.clone().zip(&self.states).zip(&self.shard.rows) {
            s.push_str(&node.to_string());
            for v in state.iter().chain(row) {
                let _ = write!(s, ",{v:e}");
            }
            s.push('\n');
        }
        s
    }

    /// Reads [`Self::to_text`]'s form; a line that breaks it is named.
    pub fn parse(text: &str) -> Result<Self> {
        let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim_end()));
        let (_, first) = lines.next().ok_or_else(|| bad("an empty file".into()))?;
        if first != format!("# {FORMAT}") {
            return Err(bad(format!("line 1: {first:?} is not `# {FORMAT}`: not a database file of this version")));
        }
        let mut field = |key: &str| -> Result<String> {
            let (n, line) = lines.next().ok_or_else(|| bad(format!("the file ends before its `# {key}:` line")))?;
            line.strip_prefix("# ")
                .and_then(|l| l.strip_prefix(key))
                .and_then(|l| l.strip_prefix(": "))
                .map(str::to_string)
                .ok_or_else(|| bad(format!("line {n}: expected `# {key}: …`, found {line:?}")))
        };
        let aircraft = field("aircraft")?;
        let definition = field("definition")?;
        let grid = field("grid")?;
        let options = field("options")?;
        let nodes = field("nodes")?;
        let range: Vec<usize> = nodes
            .split(|c: char| !c.is_ascii_digit())
            .filter(|w| !w.is_empty())
            .map(|w| w.parse().map_err(|_| bad(format!("line 6: {w:?} is not a node number"))))
            .collect::<Result<_>>()?;
        let [start, end, total] = range[..] else {
            return Err(bad(format!("line 6: `nodes: {nodes}` is not `nodes: A to B of N`")));
        };
        if start > end || end > total || nodes != format!("{start} to {end} of {total}") {
            return Err(bad(format!("line 6: `nodes: {nodes}` is not `nodes: A to B of N` with A ≤ B ≤ N")));
        }
        let (n, header) = lines.next().ok_or_else(|| bad("the file ends before its column header".into()))?;
        let columns: Vec<&str> = header.split(',').collect();
        if columns.first() != Some(&"node") {
            return Err(bad(format!("line {n}: the column header must start with `node`")));
        }
        let width = grid
            .split(": ")
            .nth(1)
            .map(|axes| axes.trim_end_matches(')').split(", ").count())
            .ok_or_else(|| bad(format!("line 4: `grid: {grid}` does not list its axes")))?;
        if columns.len() < 1 + width {
            return Err(bad(format!("line {n}: {} columns for {width} parameters", columns.len())));
        }
        let parameters: Vec<String> = columns[1..=width].iter().map(|c| c.to_string()).collect();
        let keys: Vec<String> = columns[1 + width..].iter().map(|c| c.to_string()).collect();
        let (mut states, mut rows) = (Vec::with_capacity(end - start), Vec::with_capacity(end - start));
        for (expected, (n, line)) in (start..end).zip(lines.by_ref()) {
            let cells: Vec<&str> = line.split(',').collect();
            if cells.len() != columns.len() || cells[0] != expected.to_string() {
                return Err(bad(format!("line {n}: expected node {expected} with {} columns", columns.len())));
            }
            let values = cells[1..]
                .iter()
                .map(|c| c.parse::<f64>().map_err(|_| bad(format!("line {n}: {c:?} is not a number"))))
                .collect::<Result<Vec<f64>>>()?;
            states.push(values[..width].to_vec());
            rows.push(values[width..].to_vec());
        }
        if rows.len() != end - start {
            return Err(bad(format!("the file holds {} of its {} nodes", rows.len(), end - start)));
        }
        if let Some((n, line)) = lines.find(|(_, l)| !l.is_empty()) {
            return Err(bad(format!("line {n}: {line:?} after the file's last node")));
        }
        Ok(Self {
            aircraft,
            definition,
            grid,
            options,
            total,
            parameters,
            keys,
            states,
            shard: Shard { nodes: start..end, rows },
        })
    }

    /// The whole database from shards of it: refuses shards of another aircraft definition, grid
    /// or build options, and any node given twice or in no shard.
    pub fn merge(files: &[ShardFile]) -> Result<ShardFile> {
        let first = files.first().ok_or_else(|| bad("no shards to merge".into()))?;
        for (k, f) in files.iter().enumerate() {
            let mismatch = [
                ("aircraft definition", &f.definition, &first.definition),
                ("grid", &f.grid, &first.grid),
                ("build options", &f.options, &first.options),
            ]
            .into_iter()
            .find(|(_, a, b)| hash(a) != hash(b));
            if let Some((what, a, b)) = mismatch {
                return Err(bad(format!("shard {} is of another {what} ({a}) than shard 1 ({b})", k + 1)));
            }
            if f.total != first.total || f.parameters != first.parameters || f.keys != first.keys {
                return Err(bad(format!("shard {} has other columns or another node count than shard 1", k + 1)));
            }
        }
        let mut order: Vec<&ShardFile> = files.iter().collect();
        order.sort_by_key(|f| f.shard.nodes.start);
        let mut next = 0;
        for f in &order {
            if f.shard.nodes.start < next {
                return Err(bad(format!("node {} is in two shards", f.shard.nodes.start)));
            }
            if f.shard.nodes.start > next {
                return Err(bad(format!("node {next} is in no shard")));
            }
            next = f.shard.nodes.end;
        }
        if next != first.total {
            return Err(bad(format!("node {next} is in no shard")));
        }
        Ok(ShardFile {
            states: order.iter().flat_map(|f| f.states.iter().cloned()).collect(),
            shard: Shard {
                nodes: 0..first.total,
                rows: order.iter().flat_map(|f| f.shard.rows.iter().cloned()).collect(),
            },
            ..first.clone()
        })
    }

    /// The tables of a whole database of `definition`, refused if the file is of another
    /// definition or grid, or is not whole.
    pub fn tables(&self, definition: &AircraftDefinition) -> Result<CoefficientTables> {
        let grid = database::grid(definition)?;
        if self.definition != fingerprint(definition) || hash(&self.grid) != hash(&grid_line(&grid)) {
            return Err(bad(format!("the database file is of another aircraft or grid than {:?}", definition.name)));
        }
        if !self.is_complete() {
            return Err(bad(format!(
                "the database file holds nodes {:?} of {}: merge its shards first",
                self.shard.nodes, self.total
            )));
        }
        database::merge(definition, &grid, std::slice::from_ref(&self.shard))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The default aircraft on a grid of 3 × 2 nodes.
    fn wing() -> AircraftDefinition {
        let mut def = AircraftDefinition::thesis_mav();
        def.parameters[0].grid = 3;
        def.parameters[1].grid = 2;
        def
    }

    /// A database in three shards merges to the file built whole, byte for byte, and each file
    /// reads back to itself.
    #[test]
    fn shards_merge_to_the_whole_file() {
        let def = wing();
        let options = DatabaseOptions::default();
        let whole = ShardFile::build(&def, &options, (0, 1), &|_, _| {}).unwrap();
        let shards: Vec<ShardFile> =
            (0..3).map(|i| ShardFile::build(&def, &options, (i, 3), &|_, _| {}).unwrap()).collect();
        for f in &shards {
            assert_eq!(ShardFile::parse(&f.to_text()).unwrap(), *f);
        }
        let reversed: Vec<ShardFile> = shards.iter().rev().cloned().collect();
        assert_eq!(ShardFile::merge(&reversed).unwrap().to_text(), whole.to_text());
        assert!(whole.tables(&def).is_ok());
    }

    /// Shards of another grid or options, a missing or doubled node, and a mangled file are refused.
    #[test]
    fn mismatched_shards_are_refused() {
        let def = wing();
        let options = DatabaseOptions::default();
        let a = ShardFile::build(&def, &options, (0, 2), &|_, _| {}).unwrap();
        let b = ShardFile::build(&def, &options, (1, 2), &|_, _| {}).unwrap();
        let mut other = def.clone();
        other.parameters[1].grid = 3;
        let c = ShardFile::build(&other, &options, (1, 2), &|_, _| {}).unwrap();
        assert!(ShardFile::merge(&[a.clone(), c]).unwrap_err().to_string().contains("another aircraft definition"));
        let d = ShardFile::build(&def, &options.clone().with_mach(0.3), (1, 2), &|_, _| {}).unwrap();
        assert!(ShardFile::merge(&[a.clone(), d]).unwrap_err().to_string().contains("build options"));
        assert!(ShardFile::merge(std::slice::from_ref(&a)).unwrap_err().to_string().contains("in no shard"));
        assert!(ShardFile::merge(&[a.clone(), a.clone(), b]).unwrap_err().to_string().contains("two shards"));
        assert!(a.tables(&def).unwrap_err().to_string().contains("merge its shards"));
        let text = a.to_text();
        assert!(ShardFile::parse(&text.replace("format 1", "format 2")).is_err());
        assert!(ShardFile::parse(&text[..text.len() - 20]).is_err());
        assert!(ShardFile::parse(&text.replacen(",", ",x", 3)).is_err());
    }
}
