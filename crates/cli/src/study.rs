//! `morph study`: the whole chain on any aircraft file: its database over the grid of its morph parameters, its
//! trim and modes at cruise in the default shape and at every corner of the morph space, and a
//! flight through a default morph.
//!
//! `morph study --aircraft FILE [--out DIR] [--method vlm|panel]`
//!
//! Writes to `DIR` (default `target/study`):
//! * `database.csv`: every coefficient at every grid node (`coefficient,<parameters>,value`);
//! * `trims.csv`: `shape,<parameters>,alpha_deg,elevator_deg,throttle,aileron_deg,rudder_deg,bank_deg`
//!   (the last three zero but for an asymmetric shape, trimmed in straight flight with every control);
//! * `modes.csv`: `shape,<parameters>,mode,re,im,wn_radps,zeta` (all eight roots of the rigid-body
//!   motion about the trim, named);
//! * `flight.csv`, `flight_longitudinal.png`, `flight_lateral.png`: the aircraft trimmed in its
//!   default shape, every parameter moving from its default to the far end of its range between
//!   t = 5 s and t = 15 s (smooth-step), flown open loop for 40 s.
//!
//! The file's schema is in `docs/aircraft-file.md`. A bad file or a default shape that cannot trim
//! is an error (exit code 2 from `morph`). The summary of each shape's trim and modes goes to stdout,
//! timings and the progress bar to stderr. Where the solver fails at some nodes (the panel method
//! refusing a wake through a surface, a derivative outside its physical bounds), the nodes it did
//! solve are written to `database_partial.csv` (`<parameters>,<coefficients>`, a row a node), each
//! failure is named, and nothing further is computed; where the flight fails, the files before it
//! stay written and the message says so.

use crate::{MethodArg, Result};
use clap::Args;
use morph_dynamics::control::level::level_flight;
use morph_dynamics::control::trim::{trim, TrimBounds, TrimTarget};
use morph_dynamics::dynamics::aero::TableAero;
use morph_dynamics::dynamics::definition;
use morph_dynamics::dynamics::morph::Morphing;
use morph_dynamics::dynamics::scenario::{fly, Scenario};
use morph_dynamics::dynamics::schedule::{Profile, Schedule};
use morph_dynamics::geometry::definition::AircraftDefinition;
use morph_dynamics::panel::flight::database::{self, DatabaseOptions, Method};
use morph_report::{line_plot, progress_bar, Series};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// `morph study`'s arguments.
#[derive(Debug, Clone, Args)]
#[command(about = "The whole chain on an aircraft file: database, trims and modes at every corner, a morph flight")]
pub struct StudyArgs {
    /// The aircraft file (JSON, docs/aircraft-file.md).
    #[arg(long, value_name = "FILE")]
    pub aircraft: PathBuf,
    /// The folder the files are written to.
    #[arg(long, short = 'o', value_name = "DIR", default_value = "target/study")]
    pub out: PathBuf,
    /// The solver of the database.
    #[arg(long, value_enum, default_value_t = MethodArg::Vlm)]
    pub method: MethodArg,
}

/// Runs the study.
pub fn run(args: &StudyArgs) -> Result<()> {
    let clock = Instant::now();
    let def = crate::database::read_aircraft(&args.aircraft)?;
    let out = args.out.clone();
    std::fs::create_dir_all(&out)?;
    let names = def.parameter_names();
    println!("{}: {} morph parameters ({}), controls {:?}", def.name, names.len(), names.join(", "), def.controls());

    // 1. The database.
    let grid = database::grid(&def)?;
    let bar = progress_bar(grid.node_count() as u64, "database");
    let options = DatabaseOptions::default().with_method(args.method.into());
    let started = Instant::now();
    let rows = database::node_rows(&def, &grid.node_states(), &options, &|_, _| bar.inc(1));
    bar.finish_and_clear();
    let failed = rows.iter().filter(|r| r.is_err()).count();
    if failed > 0 {
        partial_database(&def, &grid, &rows, &out)?;
        return Err(format!(
            "{failed} of {} nodes failed; the {} solved are written to {}, and nothing further is computed",
            grid.node_count(),
            grid.node_count() - failed,
            out.join("database_partial.csv").display()
        )
        .into());
    }
    let rows = rows.into_iter().collect::<std::result::Result<Vec<_>, _>>()?;
    let shard = database::Shard { nodes: 0..grid.node_count(), rows };
    let tables = database::merge(&def, &grid, &[shard])?;
    let solver = match Method::from(args.method) {
        Method::VortexLattice => "vortex lattice",
        Method::Panel => "source-doublet panel method (controls by the turned normals aft of each hinge)",
    };
    let header = format!(
        "Coefficients of {} over its morph grid ({} nodes), {solver}, about each shape's centre of gravity,\n\
         linearised at alpha = {:.1} deg; per radian, rates per pb/2V, qc/2V, rb/2V; reference: {:?}.",
        def.name,
        grid.node_count(),
        options.alpha.to_degrees(),
        def.reference
    );
    std::fs::write(out.join("database.csv"), tables.to_csv(&header))?;
    eprintln!("database: {} nodes in {:.2} s", grid.node_count(), started.elapsed().as_secs_f64());
    let default_state = definition::morph_state(&def, &[])?;
    let aero = TableAero::new(tables.clone(), reference(&tables, &default_state)?, &definition::constants(&def)?)?;

    // 2. Trims and modes at the default shape and every corner of the morph space.
    let target = |time: f64| TrimTarget {
        airspeed: def.cruise.speed,
        altitude: def.cruise.altitude,
        flight_path_angle: 0.0,
        time,
    };
    let parameter_columns = names.join(",");
    let mut trims =
        format!("shape,{parameter_columns},alpha_deg,elevator_deg,throttle,aileron_deg,rudder_deg,bank_deg\n");
    let mut modes_csv = format!("shape,{parameter_columns},mode,re,im,wn_radps,zeta\n");
    for (label, values) in shapes(&def) {
        let fixed = Morphing::fixed(morph_dynamics::dynamics::morph::MorphState::new(&values)?)?;
        let aircraft = definition::aircraft(&def, fixed, aero.clone())?;
        let cells: Vec<String> = values.iter().map(|v| format!("{v:.6}")).collect();
        let flight = match level_flight(&aircraft, &target(0.0), &TrimBounds::default(), None) {
            Ok(f) => f,
            Err(e) => {
                let _ = writeln!(trims, "{label},{},,,,,,", cells.join(","));
                println!("{label:>12}: no trim ({e})");
                continue;
            }
        };
        let (t, modes) = (&flight.trim, flight.modes);
        let (alpha, elevator) = (t.state[2].atan2(t.state[0]).to_degrees(), t.controls.elevator.to_degrees());
        let _ = writeln!(
            trims,
            "{label},{},{alpha:.4},{elevator:.4},{:.4},{:.4},{:.4},{:.4}",
            cells.join(","),
            t.controls.throttle,
            t.controls.aileron.to_degrees(),
            t.controls.rudder.to_degrees(),
            t.state[6].to_degrees()
        );
        let summary: Vec<String> = modes
            .iter()
            .filter(|m| m.eigenvalue.im >= 0.0)
            .map(|m| format!("{} {:.3}{:+.3}i", m.kind.name(), m.eigenvalue.re, m.eigenvalue.im))
            .collect();
        println!("{label:>12}: alpha {alpha:.2} deg, elevator {elevator:.2} deg; {}", summary.join(", "));
        for m in modes {
            for z in m.roots() {
                let _ = writeln!(
                    modes_csv,
                    "{label},{},{},{:.6},{:.6},{:.6},{:.6}",
                    cells.join(","),
                    m.kind.name(),
                    z.re,
                    z.im,
                    m.natural_frequency,
                    m.damping_ratio
                );
            }
        }
    }
    std::fs::write(out.join("trims.csv"), trims)?;
    std::fs::write(out.join("modes.csv"), modes_csv)?;

    // 3. The default morph, flown from the default shape's trim.
    let schedules = def
        .parameters
        .iter()
        .map(|p| {
            let far = if p.max - p.default >= p.default - p.min { p.max } else { p.min };
            Schedule::transition(p.default, far, 5.0, 15.0, Profile::Smoothstep)
        })
        .collect::<std::result::Result<Vec<_>, _>>()?;
    let aircraft = definition::aircraft(&def, Morphing::new(&schedules)?, aero)?;
    let start = trim(&aircraft, &target(0.0), &TrimBounds::default())
        .map_err(|e| format!("the default shape does not trim at cruise: {e}"))?;
    let scenario = Scenario { duration: 40.0, ..Scenario::default() };
    let history = fly(&aircraft, &start.state, &|_, _| Ok(start.controls), &scenario, &names).map_err(|e| {
        format!(
            "the default morph's flight stopped: {e} (database.csv, trims.csv and modes.csv are written in {})",
            out.display()
        )
    })?;
    history.write_csv(&out.join("flight.csv"))?;
    plot_flight(&out, &def, &history)?;
    let h = history.channel("h_m").unwrap_or_default();
    let lowest = h.iter().fold(f64::INFINITY, |a, b| a.min(*b)) - def.cruise.altitude;
    let highest = h.iter().fold(f64::NEG_INFINITY, |a, b| a.max(*b)) - def.cruise.altitude;
    println!("default morph flown open loop for 40 s: altitude within {lowest:+.1} m and {highest:+.1} m of cruise");
    eprintln!("wrote {} in {:.1} s", out.display(), clock.elapsed().as_secs_f64());
    Ok(())
}

/// The nodes solved when some failed: written to `database_partial.csv`
/// (`<parameters>,<coefficients>`, one row a node), each failure named on stderr.
fn partial_database(
    def: &AircraftDefinition,
    grid: &morph_dynamics::dynamics::table::Grid,
    rows: &[std::result::Result<Vec<f64>, morph_dynamics::panel::PanelError>],
    out: &Path,
) -> Result<()> {
    let keys = database::key_names(def, grid)?;
    let mut csv = format!("{},{}\n", def.parameter_names().join(","), keys.join(","));
    for (state, row) in grid.node_states().iter().zip(rows) {
        match row {
            Ok(values) => {
                let node: Vec<String> = state.values().iter().map(|v| format!("{v:.6}")).collect();
                let values: Vec<String> = values.iter().map(|v| format!("{v:.9e}")).collect();
                let _ = writeln!(csv, "{},{}", node.join(","), values.join(","));
            }
            Err(e) => eprintln!("morph study: {e}"),
        }
    }
    std::fs::write(out.join("database_partial.csv"), csv)?;
    Ok(())
}

/// Reference area, chord and span of the tables at a shape.
fn reference(
    tables: &morph_dynamics::dynamics::table::CoefficientTables,
    state: &morph_dynamics::dynamics::morph::MorphState,
) -> Result<[f64; 3]> {
    use morph_dynamics::dynamics::coefficient::Coefficient;
    use morph_dynamics::dynamics::table::Bounds;
    let at = |key| tables.at(&key, state, Bounds::Error);
    Ok([at(Coefficient::ReferenceArea)?, at(Coefficient::ReferenceChord)?, at(Coefficient::ReferenceSpan)?])
}

/// The shapes studied: the default, then every corner of the parameters' box (for up to four
/// parameters; beyond, each parameter at its ends with the others at their defaults).
fn shapes(def: &AircraftDefinition) -> Vec<(String, Vec<f64>)> {
    let defaults = def.defaults();
    let mut out = vec![("default".to_string(), defaults.clone())];
    let n = def.parameters.len();
    if n <= 4 {
        for corner in 0..1usize << n {
            let values = def
                .parameters
                .iter()
                .enumerate()
                .map(|(k, p)| if corner >> k & 1 == 1 { p.max } else { p.min })
                .collect();
            out.push((format!("corner{corner}"), values));
        }
    } else {
        for (k, p) in def.parameters.iter().enumerate() {
            for (end, v) in [("min", p.min), ("max", p.max)] {
                let mut values = defaults.clone();
                values[k] = v;
                out.push((format!("{}_{end}", p.name), values));
            }
        }
    }
    out
}

fn plot_flight(out: &Path, def: &AircraftDefinition, h: &morph_dynamics::dynamics::history::TimeHistory) -> Result<()> {
    let t = h.channel("t_s").unwrap_or_default();
    let series = |name: &str, label: &str, scale: f64, offset: f64| Series {
        label: label.to_string(),
        points: t.iter().zip(h.channel(name).unwrap_or_default()).map(|(t, v)| (*t, scale * v - offset)).collect(),
        dashed: false,
    };
    line_plot(
        &out.join("flight_longitudinal.png"),
        &format!("{}: default morph from t = 5 s to 15 s, open loop", def.name),
        "t (s)",
        "altitude change (m), airspeed change (m/s), alpha and theta (deg)",
        &[
            series("h_m", "altitude change (m)", 1.0, def.cruise.altitude),
            series("V_mps", "airspeed change (m/s)", 1.0, def.cruise.speed),
            series("alpha_rad", "alpha (deg)", 180.0 / std::f64::consts::PI, 0.0),
            series("theta_rad", "theta (deg)", 180.0 / std::f64::consts::PI, 0.0),
        ],
        true,
    )
    .map_err(|e| crate::Error::Figure(e.to_string()))?;
    line_plot(
        &out.join("flight_lateral.png"),
        &format!("{}: lateral motion through the default morph", def.name),
        "t (s)",
        "deg, deg/s",
        &[
            series("phi_rad", "bank (deg)", 180.0 / std::f64::consts::PI, 0.0),
            series("beta_rad", "sideslip (deg)", 180.0 / std::f64::consts::PI, 0.0),
            series("p_radps", "roll rate (deg/s)", 180.0 / std::f64::consts::PI, 0.0),
            series("r_radps", "yaw rate (deg/s)", 180.0 / std::f64::consts::PI, 0.0),
        ],
        true,
    )
    .map_err(|e| crate::Error::Figure(e.to_string()))?;
    Ok(())
}
