//! The thesis study end to end on the default aircraft (the thesis MAV):
//!
//! 1. the 77-configuration aerodynamic database (sweep 0–30° by 5° × span change 0–100 % by 10 %)
//!    from this workspace's vortex-lattice solver, beside the thesis's SURFACES tables;
//! 2. trim, linearisation and modes of the four end configurations (the analogue of its Tables 3.1–3.4),
//!    longitudinal and lateral (`modes.csv`), and every mode across the grid (`modes_grid.csv`);
//! 3. open-loop span, sweep and combined morphs from the baseline trim, starting at t = 11 s and
//!    lasting 2, 4, 9, 18 and 36 s, 200 s runs (its Figures 3.2–3.16), with the frozen-time modes
//!    along each run, the trim family's beside them, and the frozen-time against the LTV model;
//! 4. the altitude-hold SAS engaged before, during and after a 9 s span morph and a 9 s sweep morph
//!    (its Figures 3.17–3.18), with a fixed, a gain-scheduled and an online-recomputed gain;
//! 5. the lateral hold (yaw damper and roll-attitude hold by LQR) at the four corners, and fixed
//!    against scheduled through a span morph.
//!
//! ```text
//! cargo run --release --example thesis_study [-- --out DIR] [--aero surfaces]
//! ```
//!
//! `--aero surfaces` flies the thesis's own tables instead of the database computed here.

mod common;

use common::{output_folder, Claims};
use morph_dynamics::control::frozen::{
    along_trajectory, modes_of_sequence, prediction_errors, rate_ratio, FrozenModes,
};
use morph_dynamics::control::lateral_hold::{LateralHold, LateralWeights, ScheduledLateralHold};
use morph_dynamics::control::linearize::{Scheme, StateSpace};
use morph_dynamics::control::longitudinal::linearize_longitudinal;
use morph_dynamics::control::modes::{lateral_modes, modes, Mode, ModeKind};
use morph_dynamics::control::place::Method;
use morph_dynamics::control::sas::{AltitudeHold, OnlineAltitudeHold, ScheduledAltitudeHold};
use morph_dynamics::control::six_dof::{linearize_six_dof, Positions};
use morph_dynamics::control::trim::{trim, Trim, TrimBounds, TrimTarget};
use morph_dynamics::dynamics::aero::{Controls, TableAero};
use morph_dynamics::dynamics::aircraft::{Aircraft, State};
use morph_dynamics::dynamics::builtin;
use morph_dynamics::dynamics::builtin::thesis_morph;
use morph_dynamics::dynamics::coefficient::{Coefficient, Load, Variable};
use morph_dynamics::dynamics::definition;
use morph_dynamics::dynamics::history::TimeHistory;
use morph_dynamics::dynamics::integrate::{rk4, Trajectory};
use morph_dynamics::dynamics::morph::MorphState;
use morph_dynamics::dynamics::morph::Morphing;
use morph_dynamics::dynamics::scenario::{self, ControlLaw, Scenario};
use morph_dynamics::dynamics::table::{Bounds, CoefficientTables};
use morph_dynamics::geometry::definition::AircraftDefinition;
use morph_dynamics::nalgebra::{Complex, DMatrix};
use morph_dynamics::panel::flight::database::{self, DatabaseOptions};
use morph_report::{line_plot, time_coloured_plot, Series, TimedSeries};
use std::error::Error;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// The default aircraft's cruise: 60 ft/s at 200 ft.
static CRUISE: std::sync::LazyLock<morph_dynamics::geometry::definition::CruiseDefinition> =
    std::sync::LazyLock::new(|| builtin::definition().cruise);

/// The thesis's morph grid (sweep 0–30° by 5°, span change 0–100 % by 10 %), the default
/// aircraft file's.
fn thesis_grid() -> Result<morph_dynamics::dynamics::table::Grid> {
    Ok(database::grid(&AircraftDefinition::thesis_mav())?)
}

const DURATIONS: [f64; 5] = [2.0, 4.0, 9.0, 18.0, 36.0];
const MORPH_START: f64 = 11.0;
const RUN_TIME: f64 = 200.0;
const STEP: f64 = 0.01;
const CHANNELS: [&str; 10] =
    ["t_s", "h_m", "V_mps", "alpha_rad", "q_radps", "theta_rad", "delta_e_rad", "thrust_N", "sweep_rad", "span_m"];
/// The library's flight channels behind the study's first nine ([`CHANNELS`]).
const PICKED: [&str; 9] =
    ["t_s", "h_m", "V_mps", "alpha_rad", "q_radps", "theta_rad", "elevator_rad", "thrust_N", "sweep"];
const FULL_SWEEP_DEG: f64 = 30.0;
/// The span change's place among the default aircraft's morph parameters (sweep, span).
const SPAN: usize = 1;

type Result<T> = std::result::Result<T, Box<dyn Error>>;

fn main() -> Result<()> {
    let clock = Instant::now();
    let out = output_folder("thesis_study")?;
    let use_surfaces = std::env::args().any(|a| a == "surfaces");

    // 1. The database, from the default aircraft's file; the thesis's model flies its thirteen
    // longitudinal tables (and constant lateral derivatives).
    let file = builtin::definition();
    let grid = thesis_grid()?;
    let bar = morph_report::progress_bar(grid.node_count() as u64, "database");
    let progress = |_done: usize, _total: usize| bar.inc(1);
    let ours = database::build(&file, &grid, &DatabaseOptions::default(), &progress)?
        .select(&morph_dynamics::dynamics::builtin::TABLES)?;
    bar.finish_and_clear();
    let provenance = "Longitudinal coefficients of the thesis MAV over its morph grid, computed by morph-panel's vortex lattice\n\
                      (example thesis_study; lattice 8 x 16 per wing half, 4 x 6 on the tails; about each configuration's cg,\n\
                      linearised at alpha = 2 deg; reference: the wing's own area, chord and span). Per radian; q per qc/2V.";
    std::fs::write(out.join("database.csv"), ours.to_thesis_csv(provenance)?)?;
    let surfaces = CoefficientTables::from_thesis_csv(builtin::SURFACES_CSV)?;
    write_comparison(&out, &ours, &surfaces)?;

    // 2. Trim, linearisation and modes of the end configurations.
    let aero = |tables: &CoefficientTables| -> Result<TableAero> {
        let a = builtin::aero()?;
        Ok(if tables.has(&Coefficient::of(Load::Drag, Variable::Constant)) {
            a.with_tables(tables.clone())?
        } else {
            a
        })
    };
    let (ours_aero, surfaces_aero) = (aero(&ours)?, aero(&surfaces)?);
    let mut modes_csv = String::from("aero,sweep_deg,span_pct,alpha_trim_deg,delta_e_trim_deg,throttle_trim,mode,re,im,wn_radps,zeta,period_s,t_half_or_double_s\n");
    for (name, table) in [("vlm", &ours_aero), ("surfaces", &surfaces_aero)] {
        for (sweep_deg, span) in [(0.0, 0.0), (0.0, 1.0), (FULL_SWEEP_DEG, 0.0), (FULL_SWEEP_DEG, 1.0)] {
            let state = MorphState::from([f64::to_radians(sweep_deg), span]);
            let aircraft = with_aero(&file, Morphing::fixed(state)?, table.clone())?;
            let t = trim(&aircraft, &cruise(0.0), &TrimBounds::default())?;
            let mut every = modes(&linearize_longitudinal(&aircraft, &t, 0.0)?.a)?;
            every.extend(lateral_modes_of(&aircraft, &t)?);
            for m in every {
                let _ = writeln!(
                    modes_csv,
                    "{name},{sweep_deg},{:.0},{:.4},{:.4},{:.4},{:?},{:.6},{:.6},{:.6},{:.6},{},{}",
                    span * 100.0,
                    t.alpha.to_degrees(),
                    t.controls.elevator.to_degrees(),
                    t.controls.throttle,
                    m.kind,
                    m.eigenvalue.re,
                    m.eigenvalue.im,
                    m.natural_frequency,
                    m.damping_ratio,
                    m.period.map_or(String::new(), |p| format!("{p:.4}")),
                    m.time_to_half_or_double.map_or(String::new(), |p| format!("{p:.4}")),
                );
            }
        }
    }
    std::fs::write(out.join("modes.csv"), &modes_csv)?;
    write_grid_modes(&out, &file, &ours_aero)?;

    // 3. Open-loop morphs.
    let table = if use_surfaces { surfaces_aero } else { ours_aero };
    let full_sweep = FULL_SWEEP_DEG.to_radians();
    let kinds: [(&str, f64, f64); 3] = [("span", 0.0, 1.0), ("sweep", full_sweep, 0.0), ("both", full_sweep, 1.0)];
    let mut summary = String::new();
    let (mut frozen_time, mut frozen_count) = (0.0, 0);
    let mut ltv_csv = String::from("morph,duration_s,rate_ratio_max,frozen_error,ltv_error\n");
    for (kind, sweep_to, span_to) in kinds {
        let mut histories = Vec::new();
        let mut frozen_runs = Vec::new();
        for duration in DURATIONS {
            let morphing = thesis_morph(sweep_to, span_to, MORPH_START, duration)?;
            let aircraft = with_aero(&file, morphing, table.clone())?;
            let initial = trim(&aircraft, &cruise(0.0), &TrimBounds::default())?;
            let (history, run) = fly_with_states(&file, &aircraft, &initial.state, &|_, _| Ok(initial.controls))?;
            history.write_csv(&out.join(format!("{kind}_T{duration:.0}.csv")))?;
            let started = Instant::now();
            let a = along_trajectory(&aircraft, &run.times, &run.states, &|_, _| initial.controls)?;
            let frozen = modes_of_sequence(&run.times, &a)?;
            frozen_time += started.elapsed().as_secs_f64();
            frozen_count += frozen.len();
            write_frozen(&out, kind, duration, &frozen)?;
            if (duration - 9.0).abs() < 1e-9 {
                let gap = write_frozen_vs_trim(&out, kind, &file, &table, &aircraft, &frozen)?;
                let _ = writeln!(
                    summary,
                    "{kind:>5}: frozen-time against trim-family short period over the 9 s morph: largest |Δλ| {gap:.3} 1/s"
                );
            }
            let (frozen_error, ltv_error) = perturbation_check(&aircraft, &run, &a, &initial.controls, duration)?;
            let ratio = rate_ratio(&frozen, &a).into_iter().fold(0.0, f64::max);
            let _ = writeln!(ltv_csv, "{kind},{duration:.0},{ratio:.6},{frozen_error:.6},{ltv_error:.6}");
            frozen_runs.push((duration, frozen));
            histories.push((duration, history));
        }
        plot_runs(&out, kind, &histories)?;
        plot_frozen(&out, kind, &frozen_runs)?;
        let (_, nine) = &histories[2];
        let h = nine.channel("h_m").unwrap_or_default();
        let alpha_excursion = |hist: &TimeHistory| {
            let a = hist.channel("alpha_rad").unwrap_or_default();
            a.iter().map(|x| (x - a[0]).abs()).fold(0.0, f64::max).to_degrees()
        };
        let _ = writeln!(
            summary,
            "{kind:>5}: altitude change at 200 s (9 s morph) {:+7.1} m; alpha excursion {:.2}° (2 s) vs {:.2}° (36 s)",
            h.last().copied().unwrap_or(0.0) - h[0],
            alpha_excursion(&histories[0].1),
            alpha_excursion(&histories[4].1),
        );
    }

    let _ = writeln!(
        summary,
        "frozen-time modes: {frozen_count} linearisations and eigendecompositions in {:.0} ms",
        frozen_time * 1e3
    );
    std::fs::write(out.join("ltv_check.csv"), &ltv_csv)?;
    write_ltv_table(&out, &ltv_csv)?;
    summary.push_str("frozen-time against LTV prediction of a perturbation (morph, duration, ‖Ȧ‖/|λ|min², errors):\n");
    for line in ltv_csv.lines().skip(1) {
        let _ = writeln!(summary, "  {line}");
    }

    // 4. The altitude-hold SAS, after versus during a 9 s morph, and fixed against scheduled.
    let mut claims = Claims::default();
    write_gain_grid(&out, &file, &table, &scheduled_sas(&file, &table, MORPH_START)?)?;
    for (kind, sweep_to, span_to) in &kinds[..2] {
        let morphing = thesis_morph(*sweep_to, *span_to, MORPH_START, 9.0)?;
        let aircraft = with_aero(&file, morphing, table.clone())?;
        let end = MORPH_START + 9.0;
        let initial = trim(&aircraft, &cruise(0.0), &TrimBounds::default())?;
        let target = trim(&aircraft, &cruise(end), &TrimBounds::default())?;
        let poles = sas_poles(&aircraft, &target, end)?;
        let mut runs = Vec::new();
        for (when, engage) in [("before", 0.0), ("after", end), ("during", MORPH_START)] {
            let sas = AltitudeHold::design(&aircraft, &target, end, &poles, Method::BassGura, engage)?;
            let history = fly(&file, &aircraft, &initial.state, &|t, x| Ok(sas.controls(t, x, &initial.controls)))?;
            history.write_csv(&out.join(format!("sas_{kind}_{when}.csv")))?;
            let h = history.channel("h_m").unwrap_or_default();
            let excursion = h.iter().map(|x| (x - CRUISE.altitude).abs()).fold(0.0, f64::max);
            let _ = writeln!(summary, "  SAS {kind} {when:>6}: largest altitude excursion {excursion:.2} m");
            claims.add(
                &format!("altitude hold, 9 s {kind} morph, engaged {when} it: largest excursion"),
                format!("{excursion:.2} m"),
            );
            runs.push((when, history));
        }
        // The same morph with the gain scheduled over the morph grid, against the fixed gain,
        // both engaged as the morph starts.
        let scheduled = scheduled_sas(&file, &table, MORPH_START)?;
        let fixed = AltitudeHold::design(&aircraft, &target, end, &poles, Method::BassGura, MORPH_START)?;
        let mut compared = Vec::new();
        let online = OnlineAltitudeHold::new(&aircraft, &scheduled, &sas_targets, Method::BassGura, 0.1)?;
        let fixed_law = |t: f64, x: &State| Ok(fixed.controls(t, x, &initial.controls));
        let scheduled_law = |t: f64, x: &State| scheduled.controls(t, x, aircraft.morphing.at(t), &initial.controls);
        let online_law = |t: f64, x: &State| online.controls(t, x, &initial.controls);
        let laws: [(&str, &ControlLaw); 3] =
            [("fixed", &fixed_law), ("scheduled", &scheduled_law), ("online", &online_law)];
        let started = Instant::now();
        fly(&file, &aircraft, &initial.state, &|_, _| Ok(initial.controls))?;
        let uncontrolled = started.elapsed().as_secs_f64();
        for (design, law) in laws {
            let started = Instant::now();
            let history = fly(&file, &aircraft, &initial.state, law)?;
            if design == "online" {
                let _ = writeln!(
                    summary,
                    "  SAS {kind} online: {} gain designs (integration and recording passes); the run took {:.1} × the uncontrolled run",
                    online.designs(),
                    started.elapsed().as_secs_f64() / uncontrolled
                );
            }
            history.write_csv(&out.join(format!("sas_{kind}_{design}.csv")))?;
            let h = history.channel("h_m").unwrap_or_default();
            let excursion = h.iter().map(|x| (x - CRUISE.altitude).abs()).fold(0.0, f64::max);
            let _ = writeln!(summary, "  SAS {kind} {design:>9} gain, engaged at the morph's start: largest altitude excursion {excursion:.2} m");
            claims.add(
                &format!("altitude hold, 9 s {kind} morph, {design} gain from its start: largest excursion"),
                format!("{excursion:.2} m"),
            );
            compared.push((design, history));
        }
        let series: Vec<Series> = compared
            .iter()
            .map(|(design, h)| Series { label: format!("{design} gain"), points: xy(h, "t_s", "h_m"), dashed: false })
            .collect();
        line_plot(
            &out.join(format!("sas_{kind}_fixed_vs_scheduled.png")),
            &format!("Altitude hold through a 9 s {kind} morph: fixed, scheduled and online gains"),
            "t (s)",
            "altitude (m)",
            &series,
            false,
        )?;
        let series: Vec<Series> = runs
            .iter()
            .map(|(when, h)| Series {
                label: format!("controller engaged {when} the morph"),
                points: xy(h, "t_s", "h_m"),
                dashed: false,
            })
            .collect();
        line_plot(
            &out.join(format!("sas_{kind}.png")),
            &format!("Altitude hold during {kind} morphing (9 s)"),
            "t (s)",
            "altitude (m)",
            &series,
            false,
        )?;
    }

    claims.write(&out)?;

    // 5. The lateral hold (yaw damper and roll-attitude hold, LQR) at the four corners, and fixed
    // against scheduled through a span morph.
    lateral_study(&out, &file, &table, &mut summary)?;

    println!(
        "thesis study ({} aerodynamics) in {:.1} s; files in {}",
        if use_surfaces { "SURFACES" } else { "vortex-lattice" },
        clock.elapsed().as_secs_f64(),
        out.display()
    );
    print!("{summary}");
    print!(
        "{}",
        modes_csv
            .lines()
            .filter(|l| l.contains("ShortPeriod") || l.contains("Phugoid") || l.starts_with("aero"))
            .collect::<Vec<_>>()
            .join("\n")
    );
    println!();
    Ok(())
}

fn cruise(time: f64) -> TrimTarget {
    TrimTarget { airspeed: CRUISE.speed, altitude: CRUISE.altitude, flight_path_angle: 0.0, time }
}

fn with_aero(
    file: &AircraftDefinition,
    morphing: Morphing,
    aero: TableAero,
) -> morph_dynamics::dynamics::Result<Aircraft<TableAero>> {
    definition::aircraft(file, morphing, aero.with_bounds(Bounds::Error))
}

/// The altitude hold designed at every point of the database's morph grid (each shape trimmed
/// at cruise, its own short period kept), engaged at `engage`.
fn scheduled_sas(file: &AircraftDefinition, table: &TableAero, engage: f64) -> Result<ScheduledAltitudeHold> {
    let grid = thesis_grid()?;
    let design = |s: MorphState| -> morph_dynamics::control::Result<AltitudeHold> {
        let a = with_aero(file, Morphing::fixed(s)?, table.clone())?;
        let t = trim(&a, &cruise(0.0), &TrimBounds::default())?;
        let poles = sas_poles(&a, &t, 0.0)?;
        AltitudeHold::design(&a, &t, 0.0, &poles, Method::BassGura, engage)
    };
    Ok(ScheduledAltitudeHold::design(&grid, engage, &design)?)
}

/// `sas_gains_grid.csv`: at every grid point the scheduled design's gain and the closed-loop
/// eigenvalues of the linear model under the scheduled gain and under the fixed gain (designed at
/// the baseline shape, 0° and 0 %).
fn write_gain_grid(
    out: &Path,
    file: &AircraftDefinition,
    table: &TableAero,
    scheduled: &ScheduledAltitudeHold,
) -> Result<()> {
    let mut csv = String::from("sweep_deg,span_pct,design,k_u,k_w,k_q,k_theta,k_h,re,im\n");
    let [sweeps, spans] = scheduled.grid().axes() else { return Err("a two-parameter grid".into()) };
    let fixed = scheduled.at_node(&[0, 0]).ok_or("empty grid")?.gain.clone();
    for (i, &sweep) in sweeps.values().iter().enumerate() {
        for (j, &span) in spans.values().iter().enumerate() {
            let node = scheduled.at_node(&[i, j]).ok_or("grid point")?;
            let a = with_aero(file, Morphing::fixed(MorphState::from([sweep, span]))?, table.clone())?;
            let model = linearize_longitudinal(&a, &node.target, 0.0)?;
            let b = model.input_column("elevator")?;
            for (design, gain) in [("scheduled", &node.gain), ("fixed", &fixed)] {
                let k: Vec<String> = gain.iter().map(|g| format!("{g:.6}")).collect();
                for e in (&model.a - &b * gain.transpose()).complex_eigenvalues().iter() {
                    let _ = writeln!(
                        csv,
                        "{:.0},{:.0},{design},{},{:.6},{:.6}",
                        sweep.to_degrees(),
                        span * 100.0,
                        k.join(","),
                        e.re,
                        e.im
                    );
                }
            }
        }
    }
    std::fs::write(out.join("sas_gains_grid.csv"), csv)?;
    Ok(())
}

/// Poles for the SAS: the open-loop short period kept, the phugoid moved to ζ = 0.7 at 0.8 rad/s,
/// the altitude root to −0.4 1/s.
fn sas_poles(
    aircraft: &Aircraft<TableAero>,
    target: &Trim,
    time: f64,
) -> morph_dynamics::control::Result<Vec<Complex<f64>>> {
    sas_targets(&linearize_longitudinal(aircraft, target, time)?)
}

/// [`sas_poles`] from a linear model.
fn sas_targets(model: &StateSpace) -> morph_dynamics::control::Result<Vec<Complex<f64>>> {
    let m = modes(&model.a)?;
    let short: Vec<Complex<f64>> = match m.iter().find(|x| x.kind == ModeKind::ShortPeriod) {
        Some(sp) => vec![sp.eigenvalue, sp.eigenvalue.conj()],
        None => m.iter().filter(|x| x.kind == ModeKind::ShortPeriodReal).map(|x| x.eigenvalue).collect(),
    };
    let (wn, zeta): (f64, f64) = (0.8, 0.7);
    let phugoid = Complex::new(-zeta * wn, wn * (1.0 - zeta * zeta).sqrt());
    Ok([short, vec![phugoid, phugoid.conj(), Complex::new(-0.4, 0.0)]].concat())
}

/// A 200 s run at 100 Hz (fixed-step RK4), recorded at 10 Hz in the study's channels.
fn fly(file: &AircraftDefinition, aircraft: &Aircraft<TableAero>, x0: &State, law: &ControlLaw) -> Result<TimeHistory> {
    Ok(fly_with_states(file, aircraft, x0, law)?.0)
}

/// A flight flown by the library's [`scenario::fly`] and recorded at 10 Hz in the study's channels
/// (the span in metres), with its states.
fn fly_with_states(
    file: &AircraftDefinition,
    aircraft: &Aircraft<TableAero>,
    x0: &State,
    law: &ControlLaw,
) -> Result<(TimeHistory, Trajectory<12>)> {
    let scenario = Scenario { start: 0.0, duration: RUN_TIME, step: STEP, record_every: 10 };
    let flown = scenario::fly(aircraft, x0, law, &scenario, &file.parameter_names())?;
    let column = |name: &str| flown.channel(name).ok_or_else(|| format!("the flight has no channel {name}"));
    let [states, picked] = [&scenario::CHANNELS[1..13], &PICKED[..]]
        .map(|names| names.iter().map(|n| column(n)).collect::<std::result::Result<Vec<_>, _>>());
    let (states, picked, span) = (states?, picked?, column("span")?);
    let mut history = TimeHistory::new(&CHANNELS);
    let mut run = Trajectory { times: Vec::new(), states: Vec::new() };
    for (i, t) in picked[0].iter().enumerate() {
        let sweep = picked[PICKED.len() - 1][i];
        let mut row: Vec<f64> = picked.iter().map(|c| c[i]).collect();
        row.push(file.reference_at(&[sweep, span[i]])?[2]);
        history.push(row)?;
        run.times.push(*t);
        run.states.push(State::from_iterator(states.iter().map(|c| c[i])));
    }
    Ok((history, run))
}

/// The frozen-time and LTV models' errors on a perturbation (Δw = 0.1 m/s) of a run from the
/// morph's start to 20 s after its end ([`prediction_errors`]).
fn perturbation_check(
    aircraft: &Aircraft<TableAero>,
    run: &Trajectory<12>,
    a: &[DMatrix<f64>],
    controls: &Controls,
    duration: f64,
) -> Result<(f64, f64)> {
    let start = run.times.iter().position(|&t| t >= MORPH_START - 1e-9).ok_or("the run starts after the morph")?;
    let end = run.times.iter().position(|&t| t >= MORPH_START + duration + 20.0).unwrap_or(run.times.len() - 1);
    let (times, states) = (&run.times[start..=end], &run.states[start..=end]);
    Ok(prediction_errors(aircraft, times, states, &a[start..=end], controls, 0.1, STEP, 10)?)
}

/// `ltv_check.md`: the LTV check as the docs' table (CI requires its rows in docs/validation.md).
fn write_ltv_table(out: &Path, csv: &str) -> Result<()> {
    let mut md = String::from(
        "| morph | duration | max ‖Ȧ‖/\\|λ\\|²min | frozen-time error | LTV error |\n|---|---|---|---|---|\n",
    );
    for line in csv.lines().skip(1) {
        let cells: Vec<&str> = line.split(',').collect();
        let number = |k: usize| cells.get(k).and_then(|c| c.parse::<f64>().ok()).unwrap_or(f64::NAN);
        let _ = writeln!(
            md,
            "| {} | {} s | {:.1} | {:.1} % | {:.2} % |",
            cells[0],
            cells.get(1).unwrap_or(&""),
            number(2),
            100.0 * number(3),
            100.0 * number(4)
        );
    }
    std::fs::write(out.join("ltv_check.md"), md)?;
    Ok(())
}

/// `frozen_modes_<kind>_T<duration>.csv`: the tracked frozen-time modes along a run.
fn write_frozen(out: &Path, kind: &str, duration: f64, frozen: &[FrozenModes]) -> Result<()> {
    let mut csv = String::from("t_s,mode,re,im,wn_radps,zeta\n");
    for f in frozen {
        for m in f.modes.iter().filter(|m| m.kind != ModeKind::Neutral) {
            let (e, wn, z) = (m.eigenvalue, m.natural_frequency, m.damping_ratio);
            let _ = writeln!(csv, "{:.2},{:?},{:.6},{:.6},{wn:.6},{z:.6}", f.time, m.kind, e.re, e.im);
        }
    }
    std::fs::write(out.join(format!("frozen_modes_{kind}_T{duration:.0}.csv")), csv)?;
    Ok(())
}

/// Root-locus figures of the frozen-time modes (real against imaginary part, one marker per morph
/// duration, coloured by time) and their frequency and damping against time.
fn plot_frozen(out: &Path, kind: &str, runs: &[(f64, Vec<FrozenModes>)]) -> Result<()> {
    for (named, title) in [(ModeKind::ShortPeriod, "short period"), (ModeKind::Phugoid, "phugoid")] {
        let mut locus = Vec::new();
        let (mut wn, mut zeta) = (Vec::new(), Vec::new());
        for (duration, frozen) in runs {
            let pick = |f: &FrozenModes| f.modes.iter().find(|m| m.kind == named).copied();
            let series = |points: Vec<(f64, f64)>| Series {
                label: format!("morph over {duration:.0} s"),
                points,
                dashed: false,
            };
            locus.push(TimedSeries {
                label: format!("morph over {duration:.0} s"),
                // From just before the morph to 60 s after its start, where the roots move most.
                points: frozen
                    .iter()
                    .filter(|f| f.time >= MORPH_START - 1.0 && f.time <= MORPH_START + 60.0)
                    .filter_map(|f| pick(f).map(|m| (m.eigenvalue.re, m.eigenvalue.im, f.time)))
                    .collect(),
            });
            wn.push(series(frozen.iter().filter_map(|f| pick(f).map(|m| (f.time, m.natural_frequency))).collect()));
            zeta.push(series(frozen.iter().filter_map(|f| pick(f).map(|m| (f.time, m.damping_ratio))).collect()));
        }
        let file = named_file(named);
        // Only the 2, 9 and 36 s morphs, so that the markers stay apart.
        let shown: Vec<TimedSeries> =
            locus.into_iter().enumerate().filter(|(k, _)| k % 2 == 0).map(|(_, s)| s).collect();
        time_coloured_plot(
            &out.join(format!("frozen_{kind}_{file}_locus.png")),
            &format!("Frozen-time {title} root during {kind} morphing (morph from t = 11 s)"),
            "real part (1/s)",
            "imaginary part (rad/s)",
            &shown,
        )?;
        line_plot(
            &out.join(format!("frozen_{kind}_{file}_frequency.png")),
            &format!("Frozen-time {title} natural frequency, {kind} morphing"),
            "t (s)",
            "natural frequency (rad/s)",
            &wn,
            false,
        )?;
        line_plot(
            &out.join(format!("frozen_{kind}_{file}_damping.png")),
            &format!("Frozen-time {title} damping ratio, {kind} morphing"),
            "t (s)",
            "damping ratio",
            &zeta,
            false,
        )?;
    }
    Ok(())
}

/// The lateral-directional modes of `aircraft` about `trim`: the (v, p, r, φ) block of the full
/// linear model.
fn lateral_modes_of(aircraft: &Aircraft<TableAero>, trim: &Trim) -> Result<Vec<Mode>> {
    let full = linearize_six_dof(aircraft, &trim.state, &trim.controls, 0.0, Positions::Dropped, Scheme::Central)?;
    Ok(lateral_modes(&full.select(&["v", "p", "r", "phi"], &["aileron", "rudder"])?.a)?)
}

/// `modes_grid.csv`: every longitudinal and lateral mode at every point of the morph grid.
fn write_grid_modes(out: &Path, file: &AircraftDefinition, table: &TableAero) -> Result<()> {
    let mut csv = String::from("sweep_deg,span_pct,mode,re,im,wn_radps,zeta\n");
    for shape in thesis_grid()?.node_states() {
        let [sweep, span] = *shape.values() else { return Err("the thesis grid has two axes".into()) };
        {
            let aircraft = with_aero(file, Morphing::fixed(shape)?, table.clone())?;
            let t = trim(&aircraft, &cruise(0.0), &TrimBounds::default())?;
            let mut every = modes(&linearize_longitudinal(&aircraft, &t, 0.0)?.a)?;
            every.extend(lateral_modes_of(&aircraft, &t)?);
            for m in every.iter().filter(|m| m.kind != ModeKind::Neutral) {
                let _ = writeln!(
                    csv,
                    "{:.2},{:.1},{:?},{:.6},{:.6},{:.6},{:.6}",
                    sweep.to_degrees(),
                    span * 100.0,
                    m.kind,
                    m.eigenvalue.re,
                    m.eigenvalue.im,
                    m.natural_frequency,
                    m.damping_ratio
                );
            }
        }
    }
    std::fs::write(out.join("modes_grid.csv"), csv)?;
    Ok(())
}

/// `frozen_vs_trim_<kind>_T9.csv`: at each second of the 9 s morph run, the frozen-time short
/// period and phugoid (linearised about the trajectory, with the morph's inertia rates) beside the
/// trim family's (linearised about the trim of the same shape held fixed). Returns the largest
/// short-period difference.
fn write_frozen_vs_trim(
    out: &Path,
    kind: &str,
    file: &AircraftDefinition,
    table: &TableAero,
    aircraft: &Aircraft<TableAero>,
    frozen: &[FrozenModes],
) -> Result<f64> {
    let mut csv = String::from("t_s,mode,frozen_re,frozen_im,trim_re,trim_im\n");
    let mut gap = 0.0f64;
    for f in frozen.iter().filter(|f| (f.time - f.time.round()).abs() < 1e-6 && f.time <= MORPH_START + 30.0) {
        let shape = aircraft.morphing.at(f.time);
        let fixed = with_aero(file, Morphing::fixed(shape)?, table.clone())?;
        let t = trim(&fixed, &cruise(0.0), &TrimBounds::default())?;
        let family = modes(&linearize_longitudinal(&fixed, &t, 0.0)?.a)?;
        for named in [ModeKind::ShortPeriod, ModeKind::Phugoid] {
            let (Some(a), Some(b)) =
                (f.modes.iter().find(|m| m.kind == named), family.iter().find(|m| m.kind == named))
            else {
                continue;
            };
            let (x, y) = (a.eigenvalue, b.eigenvalue);
            let _ = writeln!(csv, "{:.1},{named:?},{:.6},{:.6},{:.6},{:.6}", f.time, x.re, x.im, y.re, y.im);
            if named == ModeKind::ShortPeriod {
                gap = gap.max((x - y).norm());
            }
        }
    }
    std::fs::write(out.join(format!("frozen_vs_trim_{kind}_T9.csv")), csv)?;
    Ok(gap)
}

/// The lateral hold at the four corners of the morph space: `lateral_hold.csv` (gains and
/// closed-loop eigenvalues), the recovery from 10° of bank and 3 m/s of side velocity with and
/// without it (`lateral_recovery.csv`, `lateral_recovery.png`), and the same disturbance at the
/// start of a 9 s span morph with the gain designed at the initial shape against the gain
/// scheduled over the morph grid (`lateral_span_<fixed|scheduled>.csv`).
fn lateral_study(out: &Path, file: &AircraftDefinition, table: &TableAero, summary: &mut String) -> Result<()> {
    let weights = LateralWeights::default();
    let mut gains = String::from("sweep_deg,span_pct,k_aileron_v,k_aileron_p,k_aileron_r,k_aileron_phi,k_rudder_v,k_rudder_p,k_rudder_r,k_rudder_phi,closed_loop\n");
    let mut series = Vec::new();
    let mut recovery = Vec::new();
    let disturb = |x: &State| {
        let mut x = *x;
        x[6] = 10f64.to_radians();
        x[1] = 3.0;
        x
    };
    for (sweep_deg, span) in [(0.0, 0.0), (0.0, 1.0), (FULL_SWEEP_DEG, 0.0), (FULL_SWEEP_DEG, 1.0)] {
        let aircraft =
            with_aero(file, Morphing::fixed(MorphState::from([f64::to_radians(sweep_deg), span]))?, table.clone())?;
        let t = trim(&aircraft, &cruise(0.0), &TrimBounds::default())?;
        let hold = LateralHold::design(&aircraft, &t, 0.0, &weights, 0.0)?;
        let k = &hold.gain;
        let roots: Vec<String> = hold.closed_loop.iter().map(|l| format!("{:.4}{:+.4}i", l.re, l.im)).collect();
        let _ = writeln!(
            gains,
            "{sweep_deg},{:.0},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{}",
            span * 100.0,
            k[(0, 0)],
            k[(0, 1)],
            k[(0, 2)],
            k[(0, 3)],
            k[(1, 0)],
            k[(1, 1)],
            k[(1, 2)],
            k[(1, 3)],
            roots.join(" ")
        );
        let label = format!("{sweep_deg:.0}° / {:.0} %", span * 100.0);
        for (held, law) in [(false, None), (true, Some(&hold))] {
            let run = rk4(
                |time, x| {
                    aircraft.derivative(
                        time,
                        x,
                        &law.map_or(t.controls, |h: &LateralHold| h.controls(time, x, &t.controls)),
                    )
                },
                0.0,
                disturb(&t.state),
                30.0,
                STEP,
                10,
            )?;
            let bank: Vec<(f64, f64)> =
                run.times.iter().zip(&run.states).map(|(time, x)| (*time, x[6].to_degrees())).collect();
            let settle = bank.iter().rev().find(|p| p.1.abs() > 1.0).map_or(0.0, |p| p.0);
            let _ = writeln!(
                summary,
                "  lateral {} at {label}: bank within 1° from {settle:.1} s on (from 10° and 3 m/s of sideslip)",
                if held { "hold" } else { "free" }
            );
            series.push(Series {
                label: format!("{label}{}", if held { ", hold" } else { ", free" }),
                points: bank.clone(),
                dashed: !held,
            });
            recovery.push((
                format!("phi_deg_sweep{sweep_deg:.0}_span{:.0}_{}", span * 100.0, if held { "hold" } else { "free" }),
                bank,
            ));
        }
    }
    std::fs::write(out.join("lateral_hold.csv"), gains)?;
    let mut csv = String::from("t_s");
    for (name, _) in &recovery {
        let _ = write!(csv, ",{name}");
    }
    csv.push('\n');
    for i in 0..recovery[0].1.len() {
        let _ = write!(csv, "{:.2}", recovery[0].1[i].0);
        for (_, points) in &recovery {
            let _ = write!(csv, ",{:.6}", points[i].1);
        }
        csv.push('\n');
    }
    std::fs::write(out.join("lateral_recovery.csv"), csv)?;
    line_plot(
        &out.join("lateral_recovery.png"),
        "Recovery from 10° of bank and 3 m/s of sideslip: lateral hold (solid) and free (dashed)",
        "t (s)",
        "bank angle (deg)",
        &series,
        true,
    )?;

    // Through a 9 s span morph, disturbed as it starts.
    let aircraft = with_aero(file, thesis_morph(0.0, 1.0, MORPH_START, 9.0)?, table.clone())?;
    let initial = trim(&aircraft, &cruise(0.0), &TrimBounds::default())?;
    let fixed = LateralHold::design(&aircraft, &initial, 0.0, &weights, 0.0)?;
    let grid = thesis_grid()?;
    let design = |state: MorphState| -> morph_dynamics::control::Result<LateralHold> {
        let a = with_aero(file, Morphing::fixed(state)?, table.clone())?;
        let t = trim(&a, &cruise(0.0), &TrimBounds::default())?;
        LateralHold::design(&a, &t, 0.0, &weights, 0.0)
    };
    let scheduled = ScheduledLateralHold::design(&grid, 0.0, &design)?;
    let fixed_law = |time: f64, x: &State| Ok(fixed.controls(time, x, &initial.controls));
    let scheduled_law =
        |time: f64, x: &State| scheduled.controls(time, x, aircraft.morphing.at(time), &initial, &initial.controls);
    let laws: [(&str, &ControlLaw); 2] = [("fixed", &fixed_law), ("scheduled", &scheduled_law)];
    for (name, law) in laws {
        // Level flight at the trim until the morph starts: the run begins there, disturbed.
        let run = rk4(
            |time, x| aircraft.derivative(time, x, &law(time, x)?),
            MORPH_START,
            disturb(&initial.state),
            MORPH_START + 30.0,
            STEP,
            10,
        )?;
        let mut csv = String::from("t_s,phi_rad,v_mps,p_radps,r_radps,aileron_rad,rudder_rad,span\n");
        let mut settle = MORPH_START;
        for (time, x) in run.times.iter().zip(&run.states) {
            let c = law(*time, x)?;
            let _ = writeln!(
                csv,
                "{time:.2},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.4}",
                x[6],
                x[1],
                x[3],
                x[5],
                c.aileron,
                c.rudder,
                aircraft.morphing.at(*time)[SPAN]
            );
            if x[6].abs() > 1f64.to_radians() {
                settle = *time;
            }
        }
        std::fs::write(out.join(format!("lateral_span_{name}.csv")), csv)?;
        let _ = writeln!(
            summary,
            "  lateral hold, {name} gain, disturbed as a 9 s span morph starts: bank within 1° {:.2} s later",
            settle - MORPH_START
        );
    }
    Ok(())
}

fn named_file(kind: ModeKind) -> &'static str {
    match kind {
        ModeKind::ShortPeriod => "short_period",
        _ => "phugoid",
    }
}

fn xy(h: &TimeHistory, x: &str, y: &str) -> Vec<(f64, f64)> {
    h.channel(x).unwrap_or_default().into_iter().zip(h.channel(y).unwrap_or_default()).collect()
}

fn plot_runs(out: &Path, kind: &str, histories: &[(f64, TimeHistory)]) -> Result<()> {
    let quantities = [
        ("h_m", "altitude", "Altitude", "altitude (m)", 1.0),
        ("alpha_rad", "alpha", "Angle of attack", "angle of attack (deg)", 1f64.to_degrees()),
        ("V_mps", "airspeed", "Airspeed", "airspeed (m/s)", 1.0),
        ("q_radps", "pitch_rate", "Pitch rate", "pitch rate (deg/s)", 1f64.to_degrees()),
        ("theta_rad", "pitch", "Pitch angle", "pitch angle (deg)", 1f64.to_degrees()),
    ];
    let morph = match kind {
        "both" => "span and sweep",
        other => other,
    };
    for (channel, name, title, label, scale) in quantities {
        let series: Vec<Series> = histories
            .iter()
            .map(|(duration, h)| Series {
                label: format!("morph over {duration:.0} s"),
                points: xy(h, "t_s", channel).into_iter().map(|(t, v)| (t, v * scale)).collect(),
                dashed: false,
            })
            .collect();
        line_plot(
            &out.join(format!("{kind}_{name}.png")),
            &format!("{title}, {morph} morphing starting at t = 11 s (open loop)"),
            "t (s)",
            label,
            &series,
            false,
        )?;
    }
    Ok(())
}

/// A coefficient's symbol and its axis label with its unit.
fn describe(name: &str) -> (&'static str, String) {
    let (symbol, unit) = match name {
        "CL0" => ("C_L0", "–"),
        "CL_alpha" => ("C_Lα", "1/rad"),
        "CL_q" => ("C_Lq", "per q c/2V"),
        "CL_delta_elevator" => ("C_Lδe", "1/rad"),
        "CD_alpha" => ("C_Dα", "1/rad"),
        "Cm_alpha" => ("C_mα", "1/rad"),
        "Cm_q" => ("C_mq", "per q c/2V"),
        "Cm_delta_elevator" => ("C_mδe", "1/rad"),
        _ => ("coefficient", "–"),
    };
    (symbol, format!("{symbol} ({unit})"))
}

/// `database_vs_surfaces.csv` and one PNG per coefficient (trends against span and sweep).
fn write_comparison(out: &Path, ours: &CoefficientTables, surfaces: &CoefficientTables) -> Result<()> {
    let mut csv = String::from("coefficient,sweep_deg,span_pct,ours,surfaces,difference_pct\n");
    let [sweeps, spans] = surfaces.axes() else { return Err("the SURFACES tables have two axes".into()) };
    let (sweeps, spans) = (sweeps.values(), spans.values());
    // The thesis's Tables 2.2–2.9: the flown tables the SURFACES set has.
    for key in morph_dynamics::dynamics::builtin::TABLES.iter().filter(|k| surfaces.has(k)) {
        let name = &surfaces.name(key);
        for (i, sweep) in sweeps.iter().enumerate() {
            for (j, span) in spans.iter().enumerate() {
                let (a, b) =
                    (ours.node(key, &[i, j]).unwrap_or(f64::NAN), surfaces.node(key, &[i, j]).unwrap_or(f64::NAN));
                let _ = writeln!(
                    csv,
                    "{name},{:.0},{:.0},{a:.6},{b:.6},{:.2}",
                    sweep.to_degrees(),
                    span * 100.0,
                    100.0 * (a - b) / b.abs()
                );
            }
        }
        let mut by_span = Vec::new();
        for i in [0, 3, 6] {
            for (label, t, dashed) in [("ours", ours, false), ("SURFACES", surfaces, true)] {
                let points = spans
                    .iter()
                    .enumerate()
                    .map(|(j, s)| (s * 100.0, t.node(key, &[i, j]).unwrap_or(f64::NAN)))
                    .collect();
                by_span.push(Series {
                    label: format!("{label}, sweep {:.0}°", sweeps[i].to_degrees()),
                    points,
                    dashed,
                });
            }
        }
        let (symbol, axis) = describe(name);
        line_plot(
            &out.join(format!("{name}_vs_span.png")),
            &format!("{symbol} against span change: this workspace (solid) and SURFACES (dashed)"),
            "span change (%)",
            &axis,
            &by_span,
            true,
        )?;
        let mut by_sweep = Vec::new();
        for j in [0, 5, 10] {
            for (label, t, dashed) in [("ours", ours, false), ("SURFACES", surfaces, true)] {
                let points = sweeps
                    .iter()
                    .enumerate()
                    .map(|(i, s)| (s.to_degrees(), t.node(key, &[i, j]).unwrap_or(f64::NAN)))
                    .collect();
                by_sweep.push(Series { label: format!("{label}, span {:.0}%", spans[j] * 100.0), points, dashed });
            }
        }
        line_plot(
            &out.join(format!("{name}_vs_sweep.png")),
            &format!("{symbol} against sweep: this workspace (solid) and SURFACES (dashed)"),
            "sweep (deg)",
            &axis,
            &by_sweep,
            true,
        )?;
    }
    std::fs::write(out.join("database_vs_surfaces.csv"), csv)?;
    Ok(())
}
