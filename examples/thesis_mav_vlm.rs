//! The thesis MAV by the vortex-lattice solver at the baseline and the four end configurations
//! (sweep 0/30° × span change 0/100 %), beside the SURFACES values of the thesis's Tables 2.2–2.9.
//! A comparison, not a pass/fail test: the thesis does not give its section, lattice, centre of
//! gravity or reference quantities, so the moment coefficients depend on the choice made here (the
//! centre of gravity fixed where the baseline has the SURFACES static margin of 8 %, and the wing's
//! own area, chord and span as reference).
//!
//! ```text
//! cargo run --release --example thesis_mav_vlm
//! ```

use morph_dynamics::dynamics::builtin;
use morph_dynamics::dynamics::coefficient::{Coefficient, Load, Variable};
use morph_dynamics::dynamics::morph::MorphState;
use morph_dynamics::dynamics::table::Bounds;
use morph_dynamics::geometry::definition::AircraftDefinition;
use morph_dynamics::geometry::Lattice;
use morph_dynamics::nalgebra::Vector3;
use morph_dynamics::panel::{Coefficients, FlowCondition, StabilityDerivatives, VlmOptions, VortexLattice};

type Result<T> = std::result::Result<T, Box<dyn std::error::Error>>;

/// The zero-α coefficients and the derivatives of the default aircraft's file at sweep (rad) and
/// span change (fraction), about `cg_x` (m aft of the wing's root leading edge).
fn solve(file: &AircraftDefinition, sweep: f64, span: f64, cg_x: f64) -> Result<(Coefficients, StabilityDerivatives)> {
    let aircraft = file.geometry(&[sweep, span], Vector3::new(cg_x, 0.0, 0.0))?;
    let model = VortexLattice::new(Lattice::new(&aircraft.surfaces)?, aircraft.reference, VlmOptions::default())?;
    let zero = model.solve(&FlowCondition::new(18.0, 0.0))?.total.coefficients;
    let (_, d) = model.derivatives(&FlowCondition::new(18.0, 2f64.to_radians()))?;
    Ok((zero, d))
}

fn main() -> Result<()> {
    let file = builtin::definition();
    let surfaces = builtin::surfaces_tables()?;
    // Place the centre of gravity 8 % of the chord ahead of the baseline's neutral point.
    let (_, d0) = solve(&file, 0.0, 0.0, 0.0)?;
    let chord = file.reference_at(&[0.0, 0.0])?[1];
    let cg_x = d0.neutral_point - 0.08 * chord;
    println!("centre of gravity x = {cg_x:.4} m (8 % static margin at the baseline)\n");
    println!("{:>6} {:>5} {:>18} {:>10} {:>10} {:>8}", "sweep", "span", "coeff", "ours", "SURFACES", "diff_%");
    let of = Coefficient::of;
    for (sweep_deg, span_pct) in [(0u32, 0u32), (0, 100), (30, 0), (30, 100), (15, 50)] {
        let (sweep, span) = (f64::from(sweep_deg).to_radians(), f64::from(span_pct) / 100.0);
        let (zero, d) = solve(&file, sweep, span, cg_x)?;
        let elevator = d.controls.iter().find(|(n, _)| n == "elevator").ok_or("the file has no elevator")?.1;
        let rows = [
            (of(Load::Lift, Variable::Constant), zero.lift),
            (of(Load::Lift, Variable::Alpha), d.alpha.lift),
            (of(Load::Lift, Variable::PitchRate), d.pitch_rate.lift),
            (of(Load::Lift, Variable::Control(0)), elevator.lift),
            (of(Load::Drag, Variable::Alpha), d.alpha.drag),
            (of(Load::Pitch, Variable::Alpha), d.alpha.pitch),
            (of(Load::Pitch, Variable::PitchRate), d.pitch_rate.pitch),
            (of(Load::Pitch, Variable::Control(0)), elevator.pitch),
        ];
        let state = MorphState::new(&[sweep, span])?;
        for (key, ours) in rows {
            // A table SURFACES lacks is an error, not a blank row.
            let theirs = surfaces.at(&key, &state, Bounds::Error)?;
            let name = surfaces.name(&key);
            println!(
                "{sweep_deg:>6} {span_pct:>5} {name:>18} {ours:>10.4} {theirs:>10.4} {:>8.1}",
                100.0 * (ours - theirs) / theirs.abs()
            );
        }
        println!();
    }
    Ok(())
}
