//! The Rust side of the Python package's overhead measurement (`python/benches/overhead.py` runs
//! the Python side of the same calls): `morph avl`'s case on AVL's 737 sample (1505 vortices, α =
//! 3°) and a 200 s flight of the default aircraft through its span morph at 100 Hz, each timed
//! over repeated calls; prints the median wall time of each in seconds, one `name seconds` line.

use morph_dynamics::control::trim::{trim, TrimBounds, TrimTarget};
use morph_dynamics::dynamics::aero::TableAero;
use morph_dynamics::dynamics::definition;
use morph_dynamics::dynamics::morph::Morphing;
use morph_dynamics::dynamics::scenario::{fly, Scenario};
use morph_dynamics::dynamics::schedule::{Profile, Schedule};
use morph_dynamics::geometry::definition::AircraftDefinition;
use morph_dynamics::panel::flight::database::{self, DatabaseOptions};
use std::time::Instant;

fn median(mut f: impl FnMut(), runs: usize) -> f64 {
    f();
    let mut times: Vec<f64> = (0..runs)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[runs / 2]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../panel/tests/data/avl_samples/b737.avl");
    let args = morph_cli::avl::AvlArgs { alpha: 3.0, ..morph_cli::avl::AvlArgs::file(file) };
    println!("avl_case {:.6}", median(|| drop(morph_cli::avl::case(&args).unwrap()), 21));

    let def = AircraftDefinition::thesis_mav();
    let tables = database::build(&def, &database::grid(&def)?, &DatabaseOptions::default(), &|_, _| {})?;
    let aero = TableAero::from_definition(&def, tables)?;
    let start = definition::aircraft_at(&def, &[], aero.clone())?;
    let target =
        TrimTarget { airspeed: def.cruise.speed, altitude: def.cruise.altitude, flight_path_angle: 0.0, time: 0.0 };
    let t = trim(&start, &target, &TrimBounds::default())?;
    let span = Schedule::transition(0.0, 1.0, 5.0, 15.0, Profile::Smoothstep)?;
    let aircraft = definition::aircraft(&def, Morphing::new(&[Schedule::constant(0.0)?, span])?, aero)?;
    let scenario = Scenario { duration: 200.0, step: 0.01, record_every: 10, ..Scenario::default() };
    let names = def.parameter_names();
    let seconds = median(|| drop(fly(&aircraft, &t.state, &|_, _| Ok(t.controls), &scenario, &names).unwrap()), 11);
    println!("simulate_200s {seconds:.6}");
    Ok(())
}
