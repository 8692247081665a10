//! `morph payoff`: what morphing buys an aircraft. Its sections' computed polars, its trimmed
//! performance at fixed shapes, the best shape at every airspeed under its constraints, the best
//! single fixed shape for a mission, and the energy each uses over that mission.
//!
//! `morph payoff --aircraft FILE [--out DIR] [--speed-from V --speed-to V --speeds N] [--mission FILE] [--cd0 C]`
//!
//! Every surface of the file without a polar model whose section is at least 1 % thick at the
//! default shape is given a computed polar ([`morph_dynamics::geometry::definition::PolarModel::Computed`]);
//! the file's `cd0` (or `--cd0`) is added on top as the drag of what no surface's polar holds.
//! Writes to `DIR` (default `target/payoff`):
//! * `polars_<surface>.csv`: `alpha_deg,Re,cl,cd,cm,x_tr_upper,x_tr_lower,valid`, each computed
//!   polar of the default shape at every Reynolds number of its table;
//! * `performance_<shape>.csv`: `V,CL,CD,L_over_D,power_W,elevator_deg`, the level trims of a fixed
//!   shape at every speed it trims at with every section below its maximum lift (power required:
//!   the engine's limit is not applied); the shapes are `default`, `best_fixed` and each
//!   parameter at its `<name>_min` and `<name>_max` (the others at their defaults);
//! * `speeds.csv`: `shape,stall_speed,min_speed,min_drag_speed,min_drag_N,min_power_speed,min_power_W,max_climb_rate,max_climb_speed`,
//!   each of those shapes' stall speed (its first section at its attached maximum lift), minimum
//!   flying speed (1.2 times it), speeds of least drag and of least power above the stall, and best
//!   climb rate at full throttle over the schedule's speeds;
//! * `optimal_schedule.csv`: `V,<parameters>,CD,L_over_D,power_W,saving_percent,binding_constraint`,
//!   the best shape at each speed, its saving in power against the best fixed shape there, and the
//!   constraints and bounds it sits on (`;`-separated, `none`); `NaN` where no shape is feasible;
//! * `mission.csv`: `leg,V,altitude_m,duration_s,distance_m,climb_rate,power_morphing_W,power_fixed_W,use_morphing,use_fixed,unit,saving_percent`,
//!   each leg flown at its optimal shape and at the best fixed shape, the energy (J, battery or
//!   thrust work) or fuel (kg) each uses, and a `total` row;
//! * `range_endurance.csv` (with an `energy` model in the file): `shape,range_m,range_speed,endurance_s,endurance_speed`;
//! * `flight.csv`, `flight_fixed.csv`, `flight_energy.csv` (`case,thrust_work_J,battery_energy_J,saving_percent`),
//!   `flight.png`: a speed change from the loiter leg's speed to the dash leg's and back, flown in six
//!   degrees of freedom under the altitude hold and a speed loop, the shape following the measured
//!   airspeed through the optimal schedule, and at the best fixed shape
//!   ([`morph_dynamics::control::speed_change`]);
//! * `claims.md`: the drag breakdown at each leg's speed (optimal and best fixed), the mission's and
//!   the speed change's energy, as Markdown tables;
//! * `drag_polars.png`, `optimal_schedule.png`, `power.png`.
//!
//! The mission file is JSON, `{"legs": [{"name": "cruise", "speed": 18, "distance": 10000}, …]}`,
//! each leg with `speed` (m/s) and `duration` (s) or `distance` (m), optional `altitude` (m, the
//! cruise altitude by default) and `climb_rate` (m/s). Without one the mission is a climb of 120 m
//! at cruise speed, 10 km at 1.25 times it, half an hour's loiter at 0.8 times it and a 5 km dash at
//! 1.5 times it (a leg no shape can fly is an error). The best fixed shape minimises the mission's energy. The constraints are
//! [`Constraints::default`]: static margin at least 5 % of the chord, elevator within ±15°, every
//! section below its maximum lift, every unstable mode stabilisable by the holds.

use crate::{write, Result};
use clap::Args;
use morph_dynamics::control::optimal::{Constraints, Evaluation, OptimalShape, ShapeProblem};
use morph_dynamics::control::performance::{endurance_and_range, leg_use, weight, PerformancePoint};
use morph_dynamics::control::speed_change::{fly_speed_change, SpeedProfile};
use morph_dynamics::control::ControlError;
use morph_dynamics::dynamics::aero::TableAero;
use morph_dynamics::geometry::definition::{AircraftDefinition, ComputedPolar, EnergyDefinition, PolarModel};
use morph_dynamics::panel::flight::{database, drag, polars};
use morph_report::{line_plot, progress_bar, Series};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

/// `morph payoff`'s arguments.
#[derive(Debug, Clone, Args)]
#[command(about = "What morphing buys: section polars, performance, the best shape at every speed, a mission's energy")]
pub struct PayoffArgs {
    /// The aircraft file (JSON, docs/aircraft-file.md).
    #[arg(long, value_name = "FILE")]
    pub aircraft: PathBuf,
    /// The folder the files are written to.
    #[arg(long, short = 'o', value_name = "DIR", default_value = "target/payoff")]
    pub out: PathBuf,
    /// The lowest airspeed of the schedule, m/s (default 0.6 times cruise).
    #[arg(long, value_name = "V")]
    pub speed_from: Option<f64>,
    /// The highest, m/s (default twice cruise).
    #[arg(long, value_name = "V")]
    pub speed_to: Option<f64>,
    /// How many speeds, evenly spaced.
    #[arg(long, value_name = "N", default_value_t = 30)]
    pub speeds: usize,
    /// The mission's legs (JSON).
    #[arg(long, value_name = "FILE")]
    pub mission: Option<PathBuf>,
    /// The drag coefficient of what no surface's polar holds, in place of the file's `cd0`.
    #[arg(long, value_name = "C")]
    pub cd0: Option<f64>,
}

/// One leg of a mission.
#[derive(Debug, Clone, PartialEq)]
pub struct Leg {
    /// Its name.
    pub name: String,
    /// Airspeed, m/s.
    pub speed: f64,
    /// Duration, s.
    pub duration: f64,
    /// Altitude, m.
    pub altitude: f64,
    /// Climb rate, m/s.
    pub climb_rate: f64,
}

/// The legs of a mission file, or the default mission of `def`.
pub fn mission(path: Option<&Path>, def: &AircraftDefinition) -> Result<Vec<Leg>> {
    let cruise = def.cruise;
    let Some(path) = path else {
        let leg = |name: &str, speed: f64, duration: f64, climb_rate: f64| Leg {
            name: name.into(),
            speed,
            duration,
            altitude: cruise.altitude,
            climb_rate,
        };
        let v = cruise.speed;
        return Ok(vec![
            leg("climb", v, 120.0, 1.0),
            leg("cruise", 1.25 * v, 10_000.0 / (1.25 * v), 0.0),
            leg("loiter", 0.8 * v, 1800.0, 0.0),
            leg("dash", 1.5 * v, 5_000.0 / (1.5 * v), 0.0),
        ]);
    };
    let file = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{file}: {e}"))?;
    let value: serde_json::Value = serde_json::from_str(&text).map_err(|e| format!("{file}: {e}"))?;
    let legs = value.get("legs").and_then(|l| l.as_array()).ok_or_else(|| format!("{file}: no \"legs\" array"))?;
    legs.iter()
        .enumerate()
        .map(|(k, l)| {
            let number = |key: &str| l.get(key).and_then(serde_json::Value::as_f64);
            let name = l.get("name").and_then(|n| n.as_str()).map_or_else(|| format!("leg{k}"), str::to_string);
            let speed = number("speed").filter(|v| v.is_finite() && *v > 0.0);
            let speed = speed.ok_or_else(|| format!("{file}: legs[{k}] needs a positive \"speed\""))?;
            let duration = match (number("duration"), number("distance")) {
                (Some(t), None) if t.is_finite() && t > 0.0 => t,
                (None, Some(d)) if d.is_finite() && d > 0.0 => d / speed,
                _ => return Err(format!("{file}: legs[{k}] needs one positive \"duration\" or \"distance\"").into()),
            };
            let altitude = number("altitude").unwrap_or(cruise.altitude);
            let climb_rate = number("climb_rate").unwrap_or(0.0);
            if !(altitude.is_finite() && climb_rate.is_finite()) {
                return Err(format!("{file}: legs[{k}]: altitude and climb_rate must be finite").into());
            }
            Ok(Leg { name, speed, duration, altitude, climb_rate })
        })
        .collect()
}

/// The file with a computed polar on every surface that has no polar model and a section at least
/// [`polars::MIN_THICKNESS`] thick at the default shape, and `cd0` in place of its own; the names of
/// the surfaces given one.
pub fn with_polars(mut def: AircraftDefinition, cd0: Option<f64>) -> Result<(AircraftDefinition, Vec<String>)> {
    let names = def.parameter_names();
    let p = def.defaults();
    let mut added = Vec::new();
    for s in &mut def.surfaces {
        if s.polar.is_none() && s.shape.thickness.at(&names, &p) >= polars::MIN_THICKNESS {
            s.polar = Some(PolarModel::Computed { computed: ComputedPolar::default() });
            added.push(s.name.clone());
        }
    }
    if let Some(c) = cd0 {
        def.cd0 = c;
    }
    def.validate()?;
    Ok((def, added))
}

/// The table model the payoff flies: the definition's database over its grid with its drag
/// tables, interpolated smoothly between nodes ([`TableAero::smooth`]); `progress` is told of
/// each of the two builds' nodes.
pub fn model(def: &AircraftDefinition, progress: &(dyn Fn(usize, usize) + Sync)) -> Result<TableAero> {
    let grid = database::grid(def)?;
    let tables = database::build(def, &grid, &database::DatabaseOptions::default(), progress)?;
    let drag = drag::build(def, &grid, progress)?;
    Ok(TableAero::from_definition(def, tables)?.with_drag(Arc::new(drag)).smooth())
}

/// The shape of a schedule (speeds increasing, each with its parameter values) at `speed`: linear
/// between its speeds, its end shapes held beyond them.
pub fn interpolate_shape(schedule: &[(f64, Vec<f64>)], speed: f64) -> Vec<f64> {
    let k = schedule.partition_point(|(v, _)| *v <= speed);
    if k == 0 {
        return schedule[0].1.clone();
    }
    if k == schedule.len() {
        return schedule[k - 1].1.clone();
    }
    let ((v0, a), (v1, b)) = (&schedule[k - 1], &schedule[k]);
    let f = (speed - v0) / (v1 - v0);
    a.iter().zip(b).map(|(x, y)| x + (y - x) * f).collect()
}

/// A fixed shape's characteristic speeds as `speeds.csv`'s cells after its name: the stall speed
/// (searched from 0.3 times cruise up to cruise), the minimum flying speed (1.2 times it), the
/// speeds of least drag and least power between the stall speed and `range.1` with their drag and
/// power (either may lie below the minimum flying speed: the sections' margin is the pilot's), and
/// the best climb rate on the schedule's speeds (`climb`: rate and speed); `NaN` for what it does
/// not reach.
fn speeds_of(
    aircraft: &morph_dynamics::dynamics::aircraft::Aircraft<&TableAero>,
    cruise: morph_dynamics::geometry::definition::CruiseDefinition,
    range: (f64, f64),
    climb: (f64, f64),
) -> String {
    use morph_dynamics::control::performance::{best_speeds, stall_speed};
    let bounds = morph_dynamics::control::trim::TrimBounds::default();
    let stall = stall_speed(aircraft, cruise.altitude, (0.3 * cruise.speed, cruise.speed), &bounds).unwrap_or(f64::NAN);
    let low = if stall.is_finite() { stall.max(range.0) } else { range.0 };
    let [(vd, d), (vp, p)] = match best_speeds(aircraft, cruise.altitude, (low, range.1), &bounds) {
        Ok((a, b)) => [(a.airspeed, a.thrust), (b.airspeed, b.power)],
        Err(_) => [(f64::NAN, f64::NAN); 2],
    };
    format!("{stall:.4},{:.4},{vd:.4},{d:.5},{vp:.4},{p:.4},{:.4},{:.4}", 1.2 * stall, climb.0, climb.1)
}

/// A line plot of `series` written to `path`.
fn plot(path: &Path, title: &str, x: &str, y: &str, series: &[Series]) -> Result<()> {
    line_plot(path, title, x, y, series, false).map_err(|e| crate::Error::Figure(e.to_string()))
}

/// The worker threads the schedule's speeds share.
fn rayon_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// A file name's form of a surface or shape name.
fn file_name(name: &str) -> String {
    name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' { c } else { '_' }).collect()
}

/// Runs the study.
pub fn run(args: &PayoffArgs) -> Result<()> {
    let clock = Instant::now();
    let (def, added) = with_polars(crate::database::read_aircraft(&args.aircraft)?, args.cd0)?;
    if !added.is_empty() {
        eprintln!(
            "morph payoff: computed polars given to {}; cd0 {} is added on top (--cd0 to change)",
            added.join(", "),
            def.cd0
        );
    }
    let out = args.out.clone();
    std::fs::create_dir_all(&out)?;
    let v = def.cruise.speed;
    let (low, high) = (args.speed_from.unwrap_or(0.6 * v), args.speed_to.unwrap_or(2.0 * v));
    if !(low.is_finite() && high.is_finite() && low > 0.0 && high > low && args.speeds >= 2) {
        return Err(format!("speeds {low} to {high} m/s ({} of them): 0 < from < to, at least 2", args.speeds).into());
    }
    let speeds: Vec<f64> = (0..args.speeds).map(|k| low + (high - low) * k as f64 / (args.speeds - 1) as f64).collect();
    let legs = mission(args.mission.as_deref(), &def)?;

    // 1. The section polars of the default shape.
    let names = def.parameter_names();
    let defaults = def.defaults();
    let geometry = def.geometry(&defaults, def.centre_of_gravity(&defaults)?)?;
    for (surface, polars) in def.surfaces.iter().zip(polars::surface_polars(&def, &geometry, polars::shared_cache())?) {
        let Some(polars) = polars else { continue };
        // Each Reynolds number's rows under one header.
        let mut csv = String::new();
        for (k, polar) in polars.iter().enumerate() {
            let rows = polar.to_csv_with_reynolds();
            csv.push_str(if k == 0 { &rows } else { rows.split_once('\n').map_or("", |(_, r)| r) });
        }
        write(&out.join(format!("polars_{}.csv", file_name(&surface.name))), &csv)?;
    }

    // 2. The database and the drag tables.
    let grid = database::grid(&def)?;
    let bar = progress_bar(2 * grid.node_count() as u64, "database");
    let started = Instant::now();
    let aero = model(&def, &|_, _| bar.inc(1))?;
    bar.finish_and_clear();
    eprintln!("database and drag tables: {} nodes in {:.2} s", grid.node_count(), started.elapsed().as_secs_f64());
    let problem = ShapeProblem::new(&def, &aero, def.cruise.altitude, Constraints::default())?;

    // 3. The optimal schedule, and the best fixed shape for the mission.
    let started = Instant::now();
    let per_axis = 5;
    let results = problem.schedule(&speeds, per_axis);
    let why: Vec<String> = results
        .iter()
        .map(|r| match r {
            Err(ControlError::Infeasible { violated, .. }) => format!("no feasible shape ({})", violated.join(";")),
            Err(e) => format!("no feasible shape ({e})").replace(',', ";"),
            Ok(_) => String::new(),
        })
        .collect();
    let schedule: Vec<Option<OptimalShape>> = results.into_iter().map(|r| r.ok()).collect();
    let schedule_time = started.elapsed().as_secs_f64();
    let started = Instant::now();
    let weighted: Vec<(f64, f64)> = legs.iter().map(|l| (l.speed, l.duration)).collect();
    let fixed_at_legs = problem.best_fixed(&weighted, per_axis)?;
    let fixed = fixed_at_legs[0].values.clone();
    let fixed_time = started.elapsed().as_secs_f64();
    let evaluations: usize = schedule.iter().flatten().map(|o| o.evaluations).sum();
    eprintln!(
        "optimal schedule: {} speeds in {schedule_time:.2} s ({evaluations} shapes trimmed, {:.2} ms each on {} threads); best fixed shape in {fixed_time:.2} s",
        speeds.len(),
        1e3 * schedule_time * rayon_threads() as f64 / evaluations.max(1) as f64,
        rayon_threads()
    );
    let fixed_at: Vec<Evaluation> = speeds.iter().map(|&s| problem.evaluate(&fixed, s)).collect();
    let mut csv = format!("V,{},CD,L_over_D,power_W,saving_percent,binding_constraint\n", names.join(","));
    for (((s, opt), fx), why) in speeds.iter().zip(&schedule).zip(&fixed_at).zip(&why) {
        match opt {
            Some(o) => {
                let p = o.point();
                let saving = match fx.point.filter(|_| fx.feasible(1.0)) {
                    Some(f) => 100.0 * (f.power - p.power) / f.power,
                    None => f64::NAN,
                };
                let values: Vec<String> = o.evaluation.values.iter().map(|v| format!("{v:.6}")).collect();
                let binding = if o.binding.is_empty() { "none".to_string() } else { o.binding.join(";") };
                let _ = writeln!(
                    csv,
                    "{s:.4},{},{:.6},{:.4},{:.4},{saving:.3},{binding}",
                    values.join(","),
                    p.cd,
                    p.lift_to_drag,
                    p.power
                );
            }
            None => {
                let nan = vec!["NaN"; names.len()].join(",");
                let _ = writeln!(csv, "{s:.4},{nan},NaN,NaN,NaN,NaN,{why}");
            }
        }
    }
    write(&out.join("optimal_schedule.csv"), &csv)?;

    // 4. Fixed shapes' performance.
    let mut shapes: Vec<(String, Vec<f64>)> =
        vec![("default".into(), defaults.clone()), ("best_fixed".into(), fixed.clone())];
    for (k, p) in def.parameters.iter().enumerate() {
        for (end, value) in [("min", p.min), ("max", p.max)] {
            let mut values = defaults.clone();
            values[k] = value;
            shapes.push((format!("{}_{end}", p.name), values));
        }
    }
    let mut polar_series = Vec::new();
    let optimum_points: Vec<(f64, f64)> = schedule.iter().flatten().map(|o| (o.airspeed, o.point().power)).collect();
    let mut power_series = vec![Series { label: "morphing (optimal)".into(), points: optimum_points, dashed: false }];
    let mut summary = String::from(
        "shape,stall_speed,min_speed,min_drag_speed,min_drag_N,min_power_speed,min_power_W,max_climb_rate,max_climb_speed\n",
    );
    for (label, values) in &shapes {
        let mut csv = String::from("V,CL,CD,L_over_D,power_W,elevator_deg\n");
        let mut polar_points = Vec::new();
        let mut power_points = Vec::new();
        let mut climb = (f64::NAN, f64::NAN);
        for &s in &speeds {
            let e = problem.evaluate(values, s);
            // Trimmed with every section attached (the engine's limit aside: power required).
            let Some(p) = e.point.filter(|p| p.stall_ratio.is_none_or(|r| r <= 1.0)) else { continue };
            if !(p.climb_rate <= climb.0) {
                climb = (p.climb_rate, s);
            }
            let _ = writeln!(
                csv,
                "{s:.4},{:.6},{:.6},{:.4},{:.4},{:.4}",
                p.cl,
                p.cd,
                p.lift_to_drag,
                p.power,
                p.elevator.to_degrees()
            );
            polar_points.push((p.cd, p.cl));
            power_points.push((s, p.power));
        }
        write(&out.join(format!("performance_{}.csv", file_name(label))), &csv)?;
        let _ = writeln!(summary, "{label},{}", speeds_of(&problem.aircraft(values)?, def.cruise, (low, high), climb));
        polar_series.push(Series { label: label.clone(), points: polar_points, dashed: false });
        power_series.push(Series { label: label.clone(), points: power_points, dashed: false });
    }

    write(&out.join("speeds.csv"), &summary)?;

    // 5. The mission.
    let energy = def.energy.unwrap_or(EnergyDefinition::Battery { energy: 1.0, efficiency: 1.0 });
    let unit = match energy {
        EnergyDefinition::Battery { .. } => "J",
        EnergyDefinition::Fuel { .. } => "kg",
    };
    let mut csv = String::from(
        "leg,V,altitude_m,duration_s,distance_m,climb_rate,power_morphing_W,power_fixed_W,use_morphing,use_fixed,unit,saving_percent\n",
    );
    let (mut total_morphing, mut total_fixed, mut total_time, mut total_distance) = (0.0, 0.0, 0.0, 0.0);
    let mut claims = format!(
        "| aircraft | leg | V (m/s) | shape | {} | CD | CD induced | CD profile | CD constant | power (W) |\n|---|---|---|---|{}---|---|---|---|---|\n",
        names.join(" | "),
        "---|".repeat(names.len())
    );
    let claim = |claims: &mut String, leg: &Leg, label: &str, values: &[f64], p: &PerformancePoint| {
        let cells: Vec<String> = values.iter().map(|v| format!("{v:.3}")).collect();
        let _ = writeln!(
            claims,
            "| {} | {} | {:.2} | {label} | {} | {:.4} | {:.4} | {:.4} | {:.4} | {:.2} |",
            def.name,
            leg.name,
            leg.speed,
            cells.join(" | "),
            p.cd,
            p.drag.induced,
            p.drag.profile,
            p.drag.constant,
            p.power
        );
    };
    for (leg, fx) in legs.iter().zip(&fixed_at_legs) {
        let leg_problem = ShapeProblem::new(&def, &aero, leg.altitude, Constraints::default())?;
        let optimum = leg_problem.optimum(leg.speed, per_axis).map_err(|e| format!("mission leg {}: {e}", leg.name))?;
        let fixed_point = leg_problem.evaluate(&fx.values, leg.speed).point;
        let w = weight(&problem.aircraft(&optimum.evaluation.values)?);
        let used = leg_use(&energy, optimum.point(), leg.climb_rate, w, leg.duration);
        claim(&mut claims, leg, "optimal", &optimum.evaluation.values, optimum.point());
        let (fixed_power, fixed_used) = match fixed_point {
            Some(p) => {
                claim(&mut claims, leg, "best fixed", &fx.values, &p);
                (p.power, leg_use(&energy, &p, leg.climb_rate, w, leg.duration))
            }
            None => (f64::NAN, f64::NAN),
        };
        total_morphing += used;
        total_fixed += fixed_used;
        total_time += leg.duration;
        total_distance += leg.duration * leg.speed;
        let _ = writeln!(
            csv,
            "{},{:.4},{:.2},{:.2},{:.2},{:.4},{:.4},{fixed_power:.4},{used:.6e},{fixed_used:.6e},{unit},{:.3}",
            leg.name,
            leg.speed,
            leg.altitude,
            leg.duration,
            leg.duration * leg.speed,
            leg.climb_rate,
            optimum.point().power,
            100.0 * (fixed_used - used) / fixed_used
        );
    }
    let _ = writeln!(
        csv,
        "total,NaN,NaN,{total_time:.2},{total_distance:.2},NaN,NaN,NaN,{total_morphing:.6e},{total_fixed:.6e},{unit},{:.3}",
        100.0 * (total_fixed - total_morphing) / total_fixed
    );
    write(&out.join("mission.csv"), &csv)?;
    let _ = write!(
        claims,
        "\n| aircraft | mission (s) | morphing ({unit}) | best fixed ({unit}) | saving (%) |\n|---|---|---|---|---|\n| {} | {total_time:.0} | {total_morphing:.4e} | {total_fixed:.4e} | {:.2} |\n",
        def.name,
        100.0 * (total_fixed - total_morphing) / total_fixed
    );

    // 6. Range and endurance on the file's energy.
    if let Some(energy) = def.energy {
        let mass = problem.aircraft(&fixed)?.body.mass_state(0.0).mass;
        let gravity = problem.aircraft(&fixed)?.gravity;
        let best = |points: &[morph_dynamics::control::performance::PerformancePoint]| {
            let mut range = (0.0, f64::NAN);
            let mut endurance = (0.0, f64::NAN);
            for p in points {
                let (e, r) = endurance_and_range(&energy, p, mass, gravity);
                if r > range.0 {
                    range = (r, p.airspeed);
                }
                if e > endurance.0 {
                    endurance = (e, p.airspeed);
                }
            }
            (range, endurance)
        };
        let morphing: Vec<_> = schedule.iter().flatten().map(|o| *o.point()).collect();
        let fixed_points: Vec<_> = fixed_at.iter().filter(|e| e.feasible(1.0)).filter_map(|e| e.point).collect();
        let mut csv = String::from("shape,range_m,range_speed,endurance_s,endurance_speed\n");
        for (label, points) in [("morphing", &morphing), ("best_fixed", &fixed_points)] {
            let ((r, rv), (e, ev)) = best(points);
            let _ = writeln!(csv, "{label},{r:.1},{rv:.4},{e:.1},{ev:.4}");
        }
        write(&out.join("range_endurance.csv"), &csv)?;
    }

    // 7. The speed change flown: loiter to dash and back, the shape following the measured airspeed.
    let slowest = legs.iter().map(|l| l.speed).fold(f64::INFINITY, f64::min);
    let fastest = legs.iter().map(|l| l.speed).fold(0.0, f64::max);
    let by_name = |name: &str| legs.iter().find(|l| l.name == name).map(|l| l.speed);
    let (loiter, dash) = (by_name("loiter").unwrap_or(slowest), by_name("dash").unwrap_or(fastest));
    let profile = SpeedProfile {
        low: loiter,
        high: dash,
        start: 10.0,
        ramp: 60.0,
        hold: 60.0,
        duration: 240.0,
        altitude: def.cruise.altitude,
    };
    let scheduled: Vec<(f64, Vec<f64>)> =
        schedule.iter().flatten().map(|o| (o.airspeed, o.evaluation.values.clone())).collect();
    // The schedule's shape at a speed (the optimum solved there if no speed of the schedule flies).
    let optimal_shape = |speed: f64| -> morph_dynamics::control::Result<Vec<f64>> {
        match scheduled.len() {
            0 => Ok(problem.optimum(speed, per_axis)?.evaluation.values),
            _ => Ok(interpolate_shape(&scheduled, speed)),
        }
    };
    let mut flights = Vec::new();
    if dash > loiter {
        let started = Instant::now();
        let morphing = fly_speed_change(&def, &&aero, &optimal_shape, &profile)?;
        let fixed_flight = fly_speed_change(&def, &&aero, &|_| Ok(fixed.clone()), &profile)?;
        let flown = profile.duration * (morphing.iterations + fixed_flight.iterations) as f64;
        let wall = started.elapsed().as_secs_f64();
        eprintln!(
            "speed change {loiter:.1} to {dash:.1} m/s and back: {} and {} flights of {:.0} s in {wall:.2} s ({:.0} times real time)",
            morphing.iterations,
            fixed_flight.iterations,
            profile.duration,
            flown / wall
        );
        morphing.history.write_csv(&out.join("flight.csv"))?;
        fixed_flight.history.write_csv(&out.join("flight_fixed.csv"))?;
        let drawn = |h: &morph_dynamics::dynamics::history::TimeHistory, channel: &str| -> Vec<(f64, f64)> {
            let t = h.channel("t_s").unwrap_or_default();
            t.into_iter().zip(h.channel(channel).unwrap_or_default()).collect()
        };
        let series = vec![
            Series { label: "commanded".into(), points: drawn(&morphing.history, "V_command_mps"), dashed: true },
            Series { label: "morphing".into(), points: drawn(&morphing.history, "V_mps"), dashed: false },
            Series { label: "best fixed shape".into(), points: drawn(&fixed_flight.history, "V_mps"), dashed: false },
        ];
        plot(&out.join("flight.png"), &format!("{}: loiter to dash and back", def.name), "t (s)", "V (m/s)", &series)?;
        let efficiency = match def.energy {
            Some(EnergyDefinition::Battery { efficiency, .. }) => efficiency,
            _ => 1.0,
        };
        let mut csv = String::from("case,thrust_work_J,battery_energy_J,saving_percent\n");
        for (label, f) in [("morphing", &morphing), ("best_fixed", &fixed_flight)] {
            let saving = 100.0 * (fixed_flight.thrust_work - f.thrust_work) / fixed_flight.thrust_work;
            let _ = writeln!(csv, "{label},{:.4},{:.4},{saving:.3}", f.thrust_work, f.thrust_work / efficiency);
        }
        write(&out.join("flight_energy.csv"), &csv)?;
        let _ = write!(
            claims,
            "\n| aircraft | speed change (m/s) | morphing (J) | best fixed (J) | saving (%) |\n|---|---|---|---|---|\n| {} | {loiter:.2} to {dash:.2} | {:.1} | {:.1} | {:.2} |\n",
            def.name,
            morphing.thrust_work,
            fixed_flight.thrust_work,
            100.0 * (fixed_flight.thrust_work - morphing.thrust_work) / fixed_flight.thrust_work
        );
        flights.push((morphing.thrust_work, fixed_flight.thrust_work));
    }

    write(&out.join("claims.md"), &claims)?;

    // 8. Figures.
    plot(&out.join("drag_polars.png"), &format!("{}: trimmed drag polars", def.name), "CD", "CL", &polar_series)?;
    plot(&out.join("power.png"), &format!("{}: power required", def.name), "V (m/s)", "power (W)", &power_series)?;
    let schedule_series: Vec<Series> = def
        .parameters
        .iter()
        .enumerate()
        .map(|(k, p)| Series {
            label: format!("{} ({} to {})", p.name, p.min, p.max),
            points: schedule
                .iter()
                .flatten()
                .map(|o| (o.airspeed, (o.evaluation.values[k] - p.min) / (p.max - p.min)))
                .collect(),
            dashed: false,
        })
        .collect();
    plot(
        &out.join("optimal_schedule.png"),
        &format!("{}: the best shape at each speed", def.name),
        "V (m/s)",
        "parameter, fraction of its range",
        &schedule_series,
    )?;
    println!(
        "{}: mission {:.0} s, {:.0} m; morphing uses {total_morphing:.4e} {unit}, the best fixed shape {total_fixed:.4e} {unit} ({:+.2} %)",
        def.name,
        total_time,
        total_distance,
        100.0 * (total_fixed - total_morphing) / total_fixed
    );
    for (morphing, fixed) in flights {
        println!(
            "{}: speed change flown with the holds: thrust work {morphing:.1} J morphing, {fixed:.1} J fixed ({:+.2} %)",
            def.name,
            100.0 * (fixed - morphing) / fixed
        );
    }
    eprintln!("payoff: {:.1} s", clock.elapsed().as_secs_f64());
    Ok(())
}
