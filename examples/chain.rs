//! The whole chain as a user writes it: an aircraft file, its database, the trim and modes at
//! cruise, an LQR on every control, and a flight that recovers from a disturbance under it.
//!
//! `cargo run --release --example chain -- [--aircraft FILE]` (default: the swept glider)
use morph_dynamics::control::{feedback::StateFeedback, level::level_flight, lqr::lqr, trim};
use morph_dynamics::dynamics::{aero::TableAero, definition, scenario};
use morph_dynamics::geometry::definition::AircraftDefinition;
use morph_dynamics::nalgebra::DMatrix;
use morph_dynamics::panel::flight::database::{self, DatabaseOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = match args.iter().position(|a| a == "--aircraft") {
        Some(k) => args.get(k + 1).ok_or("--aircraft needs a FILE")?.clone(),
        None => "examples/data/aircraft/swept_glider.json".to_string(),
    };
    let file = AircraftDefinition::from_json(&std::fs::read_to_string(&path)?)?;
    let tables = database::build(&file, &database::grid(&file)?, &DatabaseOptions::default(), &|_, _| {})?;
    let aircraft = definition::aircraft_at(&file, &[], TableAero::from_definition(&file, tables)?)?;
    let (speed, altitude) = (file.cruise.speed, file.cruise.altitude);
    let target = trim::TrimTarget { airspeed: speed, altitude, flight_path_angle: 0.0, time: 0.0 };
    let flight = level_flight(&aircraft, &target, &trim::TrimBounds::default(), None)?;
    println!("{flight}");
    // LQR on the eight rigid-body states and all four controls, unit weights.
    let model = &flight.state_space;
    let design = lqr(&model.a, &model.b, &DMatrix::identity(8, 8), &DMatrix::identity(4, 4))?;
    let slowest = design.closed_loop.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    println!("LQR: slowest closed-loop root {slowest:.3} /s");
    let law = StateFeedback::new(model, &design.gain, &flight.trim)?;
    // A gust: 2 m/s up and 10 deg/s of roll, then 20 s under the law.
    let mut start = flight.trim.state;
    (start[2], start[3]) = (start[2] + 2.0, start[3] + 10f64.to_radians());
    let run = scenario::Scenario { duration: 20.0, ..scenario::Scenario::default() };
    let history = scenario::fly(&aircraft, &start, &law.law(), &run, &file.parameter_names())?;
    let last = |name: &str| history.channel(name).and_then(|c| c.last().copied()).unwrap_or(f64::NAN);
    println!(
        "after 20 s: airspeed {:.2} m/s, bank {:.3} deg, altitude {:+.2} m from cruise",
        last("V_mps"),
        last("phi_rad").to_degrees(),
        last("h_m") - altitude
    );
    Ok(())
}
