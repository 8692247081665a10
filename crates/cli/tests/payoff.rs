//! `morph payoff` on the swept glider (`examples/data/aircraft/swept_glider.json`, computed polars
//! on its three surfaces, `cd0` 0.01): the optimiser against a brute-force grid of the morph space,
//! and the files the command writes.

use morph_cli::payoff::{model, with_polars};
use morph_dynamics::control::optimal::{Constraints, ShapeProblem};
use std::path::Path;

fn glider() -> morph_dynamics::geometry::definition::AircraftDefinition {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/data/aircraft/swept_glider.json");
    let def = morph_cli::database::read_aircraft(&path).unwrap();
    with_polars(def, Some(0.01)).unwrap().0
}

/// At a loiter, a cruise and a fast speed the optimum (Nelder–Mead from a 5-point grid a
/// parameter) is feasible and no worse than the best feasible point of a 9 × 9 × 9 brute-force
/// grid of span, sweep and dihedral (to 10⁻⁶ of the thrust: the search's own tolerance).
#[test]
fn the_optimum_beats_a_brute_force_grid() {
    let def = glider();
    let aero = model(&def, &|_, _| {}).unwrap();
    let problem = ShapeProblem::new(&def, &aero, def.cruise.altitude, Constraints::default()).unwrap();
    for speed in [12.7, 16.0, 22.0] {
        let optimum = problem.optimum(speed, 5).unwrap();
        assert!(optimum.evaluation.feasible(1.0), "{speed} m/s: {:?}", optimum.evaluation.violations);
        let brute = problem.brute_force(speed, 9).unwrap();
        let (ours, best) = (optimum.point().thrust, brute.point.unwrap().thrust);
        assert!(ours <= best * (1.0 + 1e-6), "{speed} m/s: optimum {ours} N against the grid's {best} N");
    }
}

/// The files and their columns, on a copy of the glider with a battery and a two-leg mission: the
/// speeds in their classical order (stall below least power below least drag), range and endurance
/// that morphing does not lose, and no saving below zero against the best fixed shape.
#[test]
fn payoff_writes_its_files() {
    let out = std::env::temp_dir().join(format!("morph_payoff_{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/data/aircraft/swept_glider.json");
    let mut file: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(source).unwrap()).unwrap();
    file["energy"] = serde_json::json!({"battery": {"energy": 87_900.0, "efficiency": 0.5}});
    let aircraft = out.join("glider.json");
    std::fs::write(&aircraft, file.to_string()).unwrap();
    let mission = out.join("mission.json");
    let legs = r#"{"legs": [{"name": "loiter", "speed": 12.8, "duration": 600}, {"name": "dash", "speed": 20, "distance": 4000}]}"#;
    std::fs::write(&mission, legs).unwrap();
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_morph"))
        .args(["payoff", "--aircraft", &aircraft.display().to_string(), "--cd0", "0.01", "--speeds", "6"])
        .args(["--speed-from", "11", "--speed-to", "24", "--mission", &mission.display().to_string()])
        .args(["-o", &out.display().to_string()])
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let text = |f: &str| std::fs::read_to_string(out.join(f)).unwrap();
    let header = |f: &str| text(f).lines().next().unwrap().to_string();
    assert_eq!(header("polars_wing.csv"), "alpha_deg,Re,cl,cd,cm,x_tr_upper,x_tr_lower,valid");
    assert_eq!(header("performance_default.csv"), "V,CL,CD,L_over_D,power_W,elevator_deg");
    assert_eq!(
        header("optimal_schedule.csv"),
        "V,span,sweep,dihedral,CD,L_over_D,power_W,saving_percent,binding_constraint"
    );
    assert!(header("mission.csv").starts_with("leg,V,altitude_m,duration_s,distance_m"));
    assert_eq!(text("mission.csv").lines().count(), 4, "two legs and the total");
    let schedule = text("optimal_schedule.csv");
    assert_eq!(schedule.lines().count(), 7);
    for f in ["performance_best_fixed.csv", "performance_span_max.csv", "flight.csv", "flight_energy.csv"] {
        assert!(out.join(f).exists(), "{f}");
    }
    for f in ["drag_polars.png", "power.png", "optimal_schedule.png", "flight.png"] {
        assert!(out.join(f).exists(), "{f}");
    }
    for line in schedule.lines().skip(1) {
        let saving: f64 = line.split(',').nth(7).unwrap().parse().unwrap();
        assert!(saving.is_nan() || saving > -1e-6, "{line}");
    }
    let speeds = text("speeds.csv");
    let default: Vec<f64> = speeds
        .lines()
        .find(|l| l.starts_with("default,"))
        .unwrap()
        .split(',')
        .skip(1)
        .map(|c| c.parse().unwrap())
        .collect();
    let (stall, min_drag, min_power) = (default[0], default[2], default[4]);
    assert!(stall > 5.0 && stall <= min_power && min_power < min_drag, "{speeds}");
    let range = text("range_endurance.csv");
    let cells = |shape: &str| -> Vec<f64> {
        range.lines().find(|l| l.starts_with(shape)).unwrap().split(',').skip(1).map(|c| c.parse().unwrap()).collect()
    };
    let (morphing, fixed) = (cells("morphing"), cells("best_fixed"));
    assert!(morphing[0] >= fixed[0] * (1.0 - 1e-9) && morphing[2] >= fixed[2] * (1.0 - 1e-9), "{range}");
    assert!(fixed[0] > 1e4 && fixed[2] > 600.0, "{range}");
}
