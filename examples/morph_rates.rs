//! How fast may a wing change shape before quasi-steady tables stop describing it? The default
//! aircraft's span, sweep and combined morphs over 2, 4, 9, 18 and 36 s, three ways:
//!
//! 1. **Tables**: the lattice database of the aircraft's file over its morph grid, interpolated.
//! 2. **The lattice in the loop**: the same lattice solved for the shape of the moment at 50 Hz,
//!    with the moving surfaces' velocity in the flow (`panel::flight::in_the_loop`).
//! 3. **The unsteady lattice** of the wing with its shed wake, morphing at the trim attitude
//!    (`panel::flight::morphing::MorphingMotion`), against the steady lattice of the same wing at each
//!    instant, frozen and with its surfaces' motion.
//!
//! At the start shape's trim (fixed α and elevator) it records the lift and pitching-moment
//! coefficients through each morph from all three, fits the unsteady lattice's departure from the
//! frozen shape as a first-order lag of each coefficient (C(t) ≈ C_frozen(t − τ)), and flies
//! the six-degree-of-freedom aircraft open-loop through each morph on the tables, on the lattice
//! in the loop, and (for the 2 s and 4 s morphs) on the lattice in the loop with the unsteady
//! lattice of the wing coupled (`panel::flight::coupled`).
//!
//! ```text
//! cargo run --release --example morph_rates [-- --out DIR]
//! ```
//!
//! Writes `coefficients_<morph>_T<s>.csv` (t_s, morph_fraction, CL and Cm from the tables, the
//! lattice in the loop, and the wing's frozen, moving and unsteady lattices),
//! `flight_<morph>_T<s>.csv` (t_s, then altitude change, pitch and angle of attack on the tables,
//! in the loop, on the lagged tables and coupled: `dh_tables_m,theta_tables_deg,alpha_tables_deg,
//! dh_loop_m,…,dh_lagged_m,…,dh_unsteady_m,theta_unsteady_deg,alpha_unsteady_deg`, the last three
//! empty where not flown),
//! `transient_fit.csv` (per morph and duration: reduced frequency, the lags τ of CL and Cm, the
//! largest departures from quasi-steady as a share of the morph's change, the flights' largest
//! differences, and how far the tables' flight moves with the lags put back by
//! `dynamics::lag::MorphLag`), and `wing_lift_<morph>.png`, `altitude_<morph>.png`.

mod common;

use common::{output_folder, Claims};
use morph_dynamics::control::trim::{trim, Trim, TrimBounds, TrimTarget};
use morph_dynamics::dynamics::aero::{AeroInput, AeroModel, TableAero};
use morph_dynamics::dynamics::aircraft::{Aircraft, State};
use morph_dynamics::dynamics::atmosphere::isa;
use morph_dynamics::dynamics::builtin;
use morph_dynamics::dynamics::builtin::thesis_morph;
use morph_dynamics::dynamics::definition;
use morph_dynamics::dynamics::lag::{fit_lag, LagFit, LagSample, MorphLag};
use morph_dynamics::dynamics::morph::Morphing;
use morph_dynamics::dynamics::scenario::{self, Scenario};
use morph_dynamics::geometry::definition::AircraftDefinition;
use morph_dynamics::geometry::Reference;
use morph_dynamics::nalgebra::Vector3;
use morph_dynamics::panel::flight::coupled::{CouplingOptions, UnsteadyInTheLoop};
use morph_dynamics::panel::flight::database::{self, DatabaseOptions};
use morph_dynamics::panel::flight::in_the_loop::{LatticeInTheLoop, LoopOptions};
use morph_dynamics::panel::flight::morphing::MorphingMotion;
use morph_dynamics::panel::unsteady::{UnsteadyLattice, UvlmOptions};
use morph_dynamics::panel::{FlowCondition, SurfaceMotion, VlmOptions, VortexCore, VortexLattice};
use morph_report::{line_plot, Series};
use rayon::prelude::*;
use std::error::Error;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

type Result<T> = std::result::Result<T, Box<dyn Error>>;

const DURATIONS: [f64; 5] = [2.0, 4.0, 9.0, 18.0, 36.0];
/// The morph starts once the unsteady lattice's wake is longer than the wake it keeps.
const MORPH_START: f64 = 1.0;
/// Flight after the morph, s.
const SETTLE: f64 = 5.0;
const STEP: f64 = 0.01;
/// The unsteady lattice's step (2.4 chords of travel at cruise) and the wake rows it keeps (48
/// chords): at these morphs' reduced frequencies, 0.013 and below, the wake's lag is resolved by
/// steps far shorter than the morph.
const UVLM_STEP: f64 = 0.04;
const WAKE_ROWS: usize = 20;
/// The morphs this fast or faster are flown with the unsteady lattice coupled as well, s.
const UNSTEADY_FLIGHTS_UP_TO: f64 = 4.0;
/// The steady lattices and the tables are sampled every this many unsteady steps.
const SAMPLE_EVERY: usize = 2;
const FULL_SWEEP_DEG: f64 = 30.0;

fn main() -> Result<()> {
    let clock = Instant::now();
    let out = output_folder("morph_rates")?;
    let file = builtin::definition();
    let grid = database::grid(&file)?;
    let tables = database::build(&file, &grid, &DatabaseOptions::default(), &|_, _| ())?;
    let table = TableAero::from_definition(&file, tables)?;
    let target =
        TrimTarget { airspeed: file.cruise.speed, altitude: file.cruise.altitude, flight_path_angle: 0.0, time: 0.0 };
    let full_sweep = FULL_SWEEP_DEG.to_radians();
    let kinds: [(&str, f64, f64); 3] = [("span", 0.0, 1.0), ("sweep", full_sweep, 0.0), ("both", full_sweep, 1.0)];
    let mut fit = String::from(
        "morph,duration_s,reduced_frequency,tau_CL_s,tau_Cm_s,tau_CL_motion_only_s,tau_Cm_motion_only_s,\
         unsteady_CL_departure_pct,unsteady_Cm_departure_pct,loop_vs_tables_CL_pct,loop_vs_tables_Cm_pct,\
         flight_altitude_difference_m,flight_pitch_difference_deg,lag_altitude_effect_m,lag_pitch_effect_deg,\
         unsteady_flight_altitude_difference_m,unsteady_flight_pitch_difference_deg\n",
    );
    let mut summary = String::new();
    // The fifteen cases side by side (each solve is too small to fill both cores alone).
    let cases: Vec<(&str, f64, f64, f64)> =
        kinds.iter().flat_map(|&(k, sw, sp)| DURATIONS.map(|d| (k, sw, sp, d))).collect();
    let results: Vec<std::result::Result<Case, String>> = cases
        .par_iter()
        .map(|&(kind, sweep_to, span_to, duration)| {
            run_case(&file, &table, &target, kind, sweep_to, span_to, duration).map_err(|e| e.to_string())
        })
        .collect();
    let results = results.into_iter().collect::<std::result::Result<Vec<_>, _>>()?;
    let mut claims = Claims::default();
    for (kind, _, _) in kinds {
        let (mut wing_lift, mut altitude) = (Vec::new(), Vec::new());
        let mut measured: Vec<Measured> = Vec::new();
        for case in results.iter().filter(|c| c.kind == kind) {
            let Case { duration, rows, flights, lags, k, .. } = case;
            let duration = *duration;
            write_rows(&out.join(format!("coefficients_{kind}_T{duration:.0}.csv")), rows)?;
            let (loop_cl, loop_cm) = loop_departure(rows);
            write_flights(&out.join(format!("flight_{kind}_T{duration:.0}.csv")), flights)?;
            let most = |a: fn(&FlightRow) -> Option<f64>| flights.iter().filter_map(a).fold(0.0, f64::max);
            let dh = most(|f| Some((f.tables[0] - f.in_the_loop[0]).abs()));
            let dtheta = most(|f| Some((f.tables[1] - f.in_the_loop[1]).abs()));
            let dh_lag = most(|f| Some((f.lagged[0] - f.tables[0]).abs()));
            let dtheta_lag = most(|f| Some((f.lagged[1] - f.tables[1]).abs()));
            let coupled = flights.iter().all(|f| f.unsteady.is_some());
            let dh_unsteady = most(|f| f.unsteady.map(|u| (u[0] - f.in_the_loop[0]).abs()));
            let dtheta_unsteady = most(|f| f.unsteady.map(|u| (u[1] - f.in_the_loop[1]).abs()));
            let unsteady_columns =
                if coupled { format!("{dh_unsteady:.4},{dtheta_unsteady:.4}") } else { String::from(",") };
            let _ = writeln!(
                fit,
                "{kind},{duration:.0},{k:.6},{:.5},{:.5},{:.5},{:.5},{:.3},{:.3},{:.3},{:.3},{dh:.4},{dtheta:.4},{dh_lag:.4},{dtheta_lag:.4},{unsteady_columns}",
                lags.cl,
                lags.cm,
                lags.cl_motion,
                lags.cm_motion,
                lags.cl_departure,
                lags.cm_departure,
                loop_cl,
                loop_cm
            );
            measured.push(Measured {
                lags: [lags.cl, lags.cl_motion, lags.cm],
                departures: [lags.cl_departure, lags.cm_departure],
                flight: [dh, dtheta],
                lag_effect: [dh_lag, dtheta_lag],
                coupled: coupled.then_some([dh_unsteady, dtheta_unsteady]),
            });
            let coupled_note = if coupled {
                format!("; the coupled unsteady lattice differs from the loop by {dh_unsteady:.3} m, {dtheta_unsteady:.3} deg")
            } else {
                String::new()
            };
            let _ = writeln!(
                summary,
                "{kind:>5} over {duration:>4.0} s (k = {k:.4}): tau_CL {:+.4} s, tau_Cm {:+.4} s; unsteady departs {:.2} % (CL) {:.2} % (Cm) of the change; \
                 loop vs tables {:.2} % / {:.2} %; flights differ by {dh:.3} m, {dtheta:.3} deg; the lag moves the tables' flight {dh_lag:.3} m, {dtheta_lag:.3} deg{coupled_note}",
                lags.cl, lags.cm, lags.cl_departure, lags.cm_departure, loop_cl, loop_cm
            );
            let label = format!("over {duration:.0} s");
            wing_lift.push(Series {
                label: label.clone(),
                points: rows
                    .iter()
                    .map(|r| ((r.t - MORPH_START) / duration, r.unsteady[0] - r.frozen[0] - lags.static_cl(r)))
                    .collect(),
                dashed: false,
            });
            altitude.push(Series {
                label: format!("{label}, lattice in the loop"),
                points: flights.iter().map(|f| (f.t, f.in_the_loop[0])).collect(),
                dashed: false,
            });
            altitude.push(Series {
                label: format!("{label}, tables"),
                points: flights.iter().map(|f| (f.t, f.tables[0])).collect(),
                dashed: true,
            });
        }
        add_claims(&mut claims, kind, &measured);
        line_plot(
            &out.join(format!("wing_lift_{kind}.png")),
            &format!("{kind} morph: the unsteady wing's lift above the frozen shape's, static part removed"),
            "time since the morph's start / its duration",
            "ΔC_L (unsteady − frozen)",
            &wing_lift,
            false,
        )?;
        line_plot(
            &out.join(format!("altitude_{kind}.png")),
            &format!("{kind} morph, open loop: altitude change"),
            "t, s",
            "Δh, m",
            &altitude,
            true,
        )?;
    }
    std::fs::write(out.join("transient_fit.csv"), &fit)?;
    claims.write(&out)?;
    print!("{summary}");
    println!("wrote {} in {:.1} s", out.display(), clock.elapsed().as_secs_f64());
    Ok(())
}

/// One morph's results.
struct Case {
    kind: &'static str,
    duration: f64,
    rows: Vec<Row>,
    flights: Vec<FlightRow>,
    lags: Lags,
    /// The morph's reduced frequency πc/(2VT).
    k: f64,
}

fn run_case(
    file: &AircraftDefinition,
    table: &TableAero,
    target: &TrimTarget,
    kind: &'static str,
    sweep_to: f64,
    span_to: f64,
    duration: f64,
) -> Result<Case> {
    let morphing = thesis_morph(sweep_to, span_to, MORPH_START, duration)?;
    let tables_aircraft = definition::aircraft(file, morphing, table.clone())?;
    let trimmed = trim(&tables_aircraft, target, &TrimBounds::default())?;
    let loop_aero = LatticeInTheLoop::new(file, morphing, LoopOptions::default())?;
    let rows = coefficients(file, morphing, &tables_aircraft, &loop_aero, &trimmed, duration)?;
    let c = file.reference_at(&file.defaults())?[1];
    let k = std::f64::consts::PI * c / (2.0 * file.cruise.speed * duration);
    let lags = Lags::of(&rows)?;
    let flights = fly_all(file, morphing, &tables_aircraft, &trimmed, duration, target, &lags)?;
    Ok(Case { kind, duration, rows, flights, lags, k })
}

/// One sample at the fixed trim flight: [CL, Cm] from each model.
struct Row {
    t: f64,
    fraction: f64,
    tables: [f64; 2],
    in_the_loop: [f64; 2],
    frozen: [f64; 2],
    moving: [f64; 2],
    unsteady: [f64; 2],
}

/// The coefficients through the morph at the start shape's trim, every unsteady step.
fn coefficients(
    file: &AircraftDefinition,
    morphing: Morphing,
    aircraft: &Aircraft<TableAero>,
    loop_aero: &LatticeInTheLoop,
    trimmed: &Trim,
    duration: f64,
) -> Result<Vec<Row>> {
    let speed = file.cruise.speed;
    let density = isa(file.cruise.altitude)?.density;
    let start = file.defaults();
    let [area, chord, span] = file.reference_at(&start)?;
    let cg0 = file.centre_of_gravity(&start)?;
    let reference = Reference { area, chord, span, point: cg0 };
    let motion = MorphingMotion::new(file, morphing, &["wing"], trimmed.alpha)?;
    let options = UvlmOptions::new(speed).with_density(density).with_step(UVLM_STEP).with_max_wake_rows(WAKE_ROWS);
    let mut wing = UnsteadyLattice::new(motion.clone(), reference, options.with_core(VortexCore::DEFAULT))?;
    let history = wing.run_for(MORPH_START + duration + 0.5)?;
    let end = MORPH_START + duration;
    let mut rows = Vec::new();
    for h in history.iter().filter(|h| h.time >= MORPH_START - 0.2).step_by(SAMPLE_EVERY) {
        let t = h.time;
        let morph = morphing.at(t);
        let p = morph.values();
        let velocity = speed * Vector3::new(trimmed.alpha.cos(), 0.0, trimmed.alpha.sin());
        let mut input = AeroInput::from_velocity(&velocity, Vector3::zeros(), density, trimmed.controls, morph)?;
        input.time = t;
        let qs = input.dynamic_pressure();
        let table = aircraft.aero.coefficients(&input)?;
        let loads = loop_aero.loads(&input)?;
        let [s_now, c_now, _] = file.reference_at(p)?;
        let (sa, ca) = trimmed.alpha.sin_cos();
        let in_the_loop =
            [(loads.force.x * sa - loads.force.z * ca) / (qs * s_now), loads.moment.y / (qs * s_now * c_now)];
        // The wing's steady lattice at this shape (its moment about this shape's cg), frozen and
        // with the surfaces' velocities, on the unsteady lattice's reference.
        let cg = file.centre_of_gravity(p)?;
        let wing_lattice = |q: &[f64]| motion.lattice(q, cg);
        let surface_motion = SurfaceMotion::of_shape_change(wing_lattice, p, morphing.rates_at(t).values())?;
        let r = Reference { point: cg, ..reference };
        let steady = VortexLattice::new(wing_lattice(p)?, r, VlmOptions::default().with_core(VortexCore::DEFAULT))?;
        let flow = FlowCondition { density, ..FlowCondition::new(speed, trimmed.alpha) };
        let pair = |c: &morph_dynamics::panel::Coefficients| [c.lift, c.pitch];
        let frozen = pair(&steady.solve(&flow)?.total.coefficients);
        let moving = pair(&steady.solve_moving(&flow, &surface_motion)?.total.coefficients);
        rows.push(Row {
            t,
            fraction: ((t - MORPH_START) / duration).clamp(0.0, 1.0),
            tables: [table[0], table[4]],
            in_the_loop,
            frozen,
            moving,
            unsteady: pair(&h.loads.coefficients),
        });
        if t > end + 0.5 {
            break;
        }
    }
    Ok(rows)
}

fn write_rows(path: &Path, rows: &[Row]) -> Result<()> {
    let mut csv = String::from(
        "t_s,morph_fraction,CL_tables,Cm_tables,CL_loop,Cm_loop,CL_wing_frozen,Cm_wing_frozen,CL_wing_moving,Cm_wing_moving,CL_wing_unsteady,Cm_wing_unsteady\n",
    );
    for r in rows {
        let _ = write!(csv, "{:.4},{:.6}", r.t, r.fraction);
        for v in r.tables.iter().chain(&r.in_the_loop).chain(&r.frozen).chain(&r.moving).chain(&r.unsteady) {
            let _ = write!(csv, ",{v:.8}");
        }
        csv.push('\n');
    }
    Ok(std::fs::write(path, csv)?)
}

/// One morph's numbers at one duration, for the claims.
struct Measured {
    /// τ of C_L, of which the surfaces' velocity, τ of C_m, s.
    lags: [f64; 3],
    /// The unsteady wing's departures (C_L, C_m), % of the change.
    departures: [f64; 2],
    /// The lattice in the loop's flight against the tables' (altitude m, pitch °).
    flight: [f64; 2],
    /// The lag's effect on the tables' flight (altitude m, pitch °).
    lag_effect: [f64; 2],
    /// The coupled unsteady flight against the lattice in the loop, where flown.
    coupled: Option<[f64; 2]>,
}

/// Two significant digits, as the docs print shares and small lengths.
fn two_digits(x: f64) -> String {
    let decimals = if x.abs() > 0.0 { (1 - x.abs().log10().floor() as i32).max(0) as usize } else { 2 };
    format!("{x:.decimals$}")
}

/// The range of a quantity over the durations, "a to b" (or one value where they agree).
fn range(values: impl Iterator<Item = f64>, decimals: usize) -> String {
    let v: Vec<f64> = values.collect();
    let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| (l.min(*x), h.max(*x)));
    let (lo, hi) = (format!("{lo:+.decimals$}"), format!("{hi:+.decimals$}"));
    if lo == hi {
        lo
    } else {
        format!("{lo} to {hi}")
    }
}

/// The docs' rows of one morph: its lags over every duration, its departures at 2, 9 and 36 s,
/// and the flights' differences.
fn add_claims(claims: &mut Claims, kind: &str, m: &[Measured]) {
    let lag = |k: usize, decimals| range(m.iter().map(|x| x.lags[k]), decimals);
    claims.add(&format!("{kind}: τ of C_L, s"), lag(0, 4));
    claims.add(&format!("{kind}: of which the surfaces' velocity, s"), lag(1, 4));
    claims.add(&format!("{kind}: τ of C_m, s"), lag(2, 3));
    let at = |k: usize| [0, 2, 4].map(|i| two_digits(m[i].departures[k])).join(", ");
    claims.add(&format!("{kind}: C_L departure at T = 2, 9, 36 s"), format!("{} %", at(0)));
    claims.add(&format!("{kind}: C_m departure at T = 2, 9, 36 s"), format!("{} %", at(1)));
    let most = |f: fn(&Measured) -> f64| m.iter().map(f).fold(0.0, f64::max);
    claims.add(
        &format!("{kind}: the lag's effect on the tables' flight, at most"),
        format!("{} m and {}°", two_digits(most(|x| x.lag_effect[0])), two_digits(most(|x| x.lag_effect[1]))),
    );
    claims.add(
        &format!("{kind}: lattice in the loop against tables in flight, at most"),
        format!("{} m and {}°", two_digits(most(|x| x.flight[0])), two_digits(most(|x| x.flight[1]))),
    );
    let coupled: Vec<[f64; 2]> = m.iter().filter_map(|x| x.coupled).collect();
    if !coupled.is_empty() {
        let span = |k: usize| {
            let (lo, hi) = coupled.iter().fold((f64::INFINITY, 0.0f64), |(l, h), c| (l.min(c[k]), h.max(c[k])));
            let (lo, hi) = (two_digits(lo), two_digits(hi));
            if lo == hi {
                lo
            } else {
                format!("{lo}–{hi}")
            }
        };
        claims.add(
            &format!("{kind}: coupled unsteady flight against the lattice in the loop (2 s and 4 s morphs)"),
            format!("{} m and {}°", span(0), span(1)),
        );
    }
}

/// The first-order lags that fit the unsteady (and the moving quasi-steady) wing against the
/// frozen one, and the unsteady wing's largest departure as a share of the morph's change.
///
/// The departure $C - C_\text{frozen}$ has a static part, the small difference between the
/// unsteady lattice's converged wake and the steady lattice's, which changes with the shape: it is
/// taken from the still shapes before and after the morph ($a$, and $a + b$ at its end, linear in
/// the morph's progress $f$ between). The lag is the least-squares fit of the rest,
/// $C - C_\text{frozen} - a - b f \approx -\tau\,\dot C_\text{frozen}$, over the samples.
struct Lags {
    cl: f64,
    cm: f64,
    cl_motion: f64,
    cm_motion: f64,
    cl_departure: f64,
    cm_departure: f64,
    /// The lift's fit, for its static part.
    static_lift: LagFit,
}

impl Lags {
    fn of(rows: &[Row]) -> Result<Self> {
        // The lag of one coefficient of one model against the frozen wing (`dynamics::lag`).
        let fit = |k: usize, model: fn(&Row) -> f64| {
            let samples: Vec<LagSample> = rows
                .iter()
                .map(|r| LagSample { time: r.t, progress: r.fraction, quasi_steady: r.frozen[k], value: model(r) })
                .collect();
            fit_lag(&samples)
        };
        let departure = |k: usize, fit: &LagFit| {
            let values = rows.iter().map(|r| r.frozen[k]);
            let change = values.clone().fold(f64::NEG_INFINITY, f64::max) - values.fold(f64::INFINITY, f64::min);
            let most = rows
                .iter()
                .map(|r| (r.unsteady[k] - r.frozen[k] - fit.static_part(r.fraction)).abs())
                .fold(0.0, f64::max);
            100.0 * most / change.max(1e-12)
        };
        let (lift, moment) = (fit(0, |r| r.unsteady[0])?, fit(1, |r| r.unsteady[1])?);
        Ok(Self {
            cl: lift.lag,
            cm: moment.lag,
            cl_motion: fit(0, |r| r.moving[0])?.lag,
            cm_motion: fit(1, |r| r.moving[1])?.lag,
            cl_departure: departure(0, &lift),
            cm_departure: departure(1, &moment),
            static_lift: lift,
        })
    }

    /// The static part of the lift's departure at a sample.
    fn static_cl(&self, r: &Row) -> f64 {
        self.static_lift.static_part(r.fraction)
    }
}

/// The lattice in the loop's largest difference from the tables through the morph, beyond their
/// difference at the start, as a share of the tables' change (CL, Cm), in percent.
fn loop_departure(rows: &[Row]) -> (f64, f64) {
    let share = |k: usize| {
        let values = rows.iter().map(|r| r.tables[k]);
        let change = values.clone().fold(f64::NEG_INFINITY, f64::max) - values.fold(f64::INFINITY, f64::min);
        // The difference at the start shape (the tables' linearisation in α) taken out.
        let base = rows[0].in_the_loop[k] - rows[0].tables[k];
        let most = rows.iter().map(|r| (r.in_the_loop[k] - r.tables[k] - base).abs()).fold(0.0, f64::max);
        100.0 * most / change.max(1e-12)
    };
    (share(0), share(1))
}

/// One flight sample: t, then (Δh, θ, α) on the tables, in the loop, on the tables with the
/// fitted lags, and with the unsteady lattice coupled (for the fast morphs), degrees for the angles.
struct FlightRow {
    t: f64,
    tables: [f64; 3],
    in_the_loop: [f64; 3],
    /// On the tables with the fitted lags ([`MorphLag`]).
    lagged: [f64; 3],
    unsteady: Option<[f64; 3]>,
}

/// The models flown open-loop from their own trims through the morph and after it: the tables,
/// the lattice in the loop, and for morphs of [`UNSTEADY_FLIGHTS_UP_TO`] seconds or less the
/// lattice in the loop with the unsteady lattice of the wing coupled.
fn fly_all(
    file: &AircraftDefinition,
    morphing: Morphing,
    tables_aircraft: &Aircraft<TableAero>,
    tables_trim: &Trim,
    duration: f64,
    target: &TrimTarget,
    lags: &Lags,
) -> Result<Vec<FlightRow>> {
    type History = morph_dynamics::dynamics::history::TimeHistory;
    let scenario = Scenario { start: 0.0, duration: MORPH_START + duration + SETTLE, step: STEP, record_every: 10 };
    let names = file.parameter_names();
    let fly = |aircraft: &dyn Fn(&State, &scenario::ControlLaw) -> Result<History>, trimmed: &Trim| {
        let controls = trimmed.controls;
        aircraft(&trimmed.state, &move |_, _| Ok(controls))
    };
    let on_tables = fly(&|x, law| Ok(scenario::fly(tables_aircraft, x, law, &scenario, &names)?), tables_trim)?;
    // The tables with the fitted lags put back (forces at the lift's lag, moments at the moment's).
    let lagged_aero = MorphLag::new(tables_aircraft.aero.clone(), morphing, lags.cl, lags.cm)?;
    let lagged_aircraft = definition::aircraft(file, morphing, lagged_aero)?;
    let lagged = fly(&|x, law| Ok(scenario::fly(&lagged_aircraft, x, law, &scenario, &names)?), tables_trim)?;
    let loop_aircraft =
        definition::aircraft(file, morphing, LatticeInTheLoop::new(file, morphing, LoopOptions::default())?)?;
    let loop_trim = trim(&loop_aircraft, target, &TrimBounds::default())?;
    let in_the_loop = fly(&|x, law| Ok(scenario::fly(&loop_aircraft, x, law, &scenario, &names)?), &loop_trim)?;
    let unsteady = if duration <= UNSTEADY_FLIGHTS_UP_TO {
        // From the lattice in the loop's trim: the coupled model adds nothing in steady flight.
        let x = &loop_trim.state;
        let velocity = Vector3::new(x[0], x[1], x[2]);
        let density = isa(file.cruise.altitude)?.density;
        let start =
            AeroInput::from_velocity(&velocity, Vector3::zeros(), density, loop_trim.controls, morphing.at(0.0))?;
        let aero = UnsteadyInTheLoop::new(file, morphing, LoopOptions::default(), CouplingOptions::default(), &start)?;
        let aircraft = definition::aircraft(file, morphing, aero)?;
        Some(fly(&|x, law| Ok(scenario::fly(&aircraft, x, law, &scenario, &names)?), &loop_trim)?)
    } else {
        None
    };
    let columns = |h: &History| -> Result<[Vec<f64>; 4]> {
        let c = |n: &str| h.channel(n).ok_or_else(|| format!("no channel {n}"));
        Ok([c("t_s")?, c("h_m")?, c("theta_rad")?, c("alpha_rad")?])
    };
    let sample = |c: &[Vec<f64>; 4], i: usize| [c[1][i] - c[1][0], c[2][i].to_degrees(), c[3][i].to_degrees()];
    let (tables, looped, lagged) = (columns(&on_tables)?, columns(&in_the_loop)?, columns(&lagged)?);
    let unsteady = unsteady.as_ref().map(columns).transpose()?;
    Ok((0..tables[0].len())
        .map(|i| FlightRow {
            t: tables[0][i],
            tables: sample(&tables, i),
            in_the_loop: sample(&looped, i),
            lagged: sample(&lagged, i),
            unsteady: unsteady.as_ref().map(|u| sample(u, i)),
        })
        .collect())
}

fn write_flights(path: &Path, rows: &[FlightRow]) -> Result<()> {
    let mut csv = String::from(
        "t_s,dh_tables_m,theta_tables_deg,alpha_tables_deg,dh_loop_m,theta_loop_deg,alpha_loop_deg,\
         dh_lagged_m,theta_lagged_deg,alpha_lagged_deg,dh_unsteady_m,theta_unsteady_deg,alpha_unsteady_deg\n",
    );
    for r in rows {
        let _ = write!(csv, "{:.2}", r.t);
        for v in r.tables.iter().chain(&r.in_the_loop).chain(&r.lagged) {
            let _ = write!(csv, ",{v:.5}");
        }
        match r.unsteady {
            Some(u) => {
                for v in u {
                    let _ = write!(csv, ",{v:.5}");
                }
            }
            None => csv.push_str(",,,"),
        }
        csv.push('\n');
    }
    Ok(std::fs::write(path, csv)?)
}
