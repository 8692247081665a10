//! The yaw damper and roll-attitude hold (LQR on the lateral block) at every corner of the thesis
//! MAV's morph space, and scheduled over the morph grid.

use morph_control::lateral_hold::{LateralHold, LateralWeights, ScheduledLateralHold};
use morph_control::modes::{lateral_modes, ModeKind};
use morph_control::trim::{trim, Trim, TrimBounds, TrimTarget};
use morph_dynamics_core::aero::TableAero;
use morph_dynamics_core::aircraft::Aircraft;
use morph_dynamics_core::builtin;
use morph_dynamics_core::integrate::rk4;
use morph_dynamics_core::morph::{MorphState, Morphing};
use morph_dynamics_core::table::Grid;

/// The default aircraft's cruise: 60 ft/s at 200 ft.
static CRUISE: std::sync::LazyLock<morph_dynamics_core::morph_geometry::definition::CruiseDefinition> =
    std::sync::LazyLock::new(|| builtin::definition().cruise);

const FULL_SWEEP: f64 = std::f64::consts::PI / 6.0;
const CORNERS: [(f64, f64); 4] = [(0.0, 0.0), (0.0, 1.0), (FULL_SWEEP, 0.0), (FULL_SWEEP, 1.0)];

fn fixed(sweep: f64, span: f64) -> Aircraft<TableAero> {
    builtin::aircraft(Morphing::fixed(MorphState::from([sweep, span])).unwrap()).unwrap()
}

fn cruise(a: &Aircraft<TableAero>) -> Trim {
    let target = TrimTarget { airspeed: CRUISE.speed, altitude: CRUISE.altitude, flight_path_angle: 0.0, time: 0.0 };
    trim(a, &target, &TrimBounds::default()).unwrap()
}

/// The largest bank, rad, and side velocity, m/s, from `from` seconds to the end of a 30 s flight
/// that starts banked 10° with 3 m/s of side velocity, with or without the lateral hold.
fn recovery(a: &Aircraft<TableAero>, t: &Trim, hold: Option<&LateralHold>, from: f64) -> (f64, f64) {
    let mut x = t.state;
    x[6] = 10f64.to_radians();
    x[1] = 3.0;
    let run = rk4(
        |time, s| a.derivative(time, s, &hold.map_or(t.controls, |h| h.controls(time, s, &t.controls))),
        0.0,
        x,
        30.0,
        0.01,
        10,
    )
    .unwrap();
    let (mut bank, mut side) = (0.0f64, 0.0f64);
    for (time, s) in run.times.iter().zip(&run.states) {
        if *time >= from {
            bank = bank.max(s[6].abs());
            side = side.max(s[1].abs());
        }
    }
    (bank, side)
}

#[test]
fn the_hold_damps_the_dutch_roll_and_levels_the_wings_at_every_corner() {
    for (sweep, span) in CORNERS {
        let a = fixed(sweep, span);
        let t = cruise(&a);
        let hold = LateralHold::design(&a, &t, 0.0, &LateralWeights::default(), 0.0).unwrap();
        let open = lateral_modes(&hold.model.a).unwrap();
        let dutch = open.iter().find(|m| m.kind == ModeKind::DutchRoll).expect("an open-loop dutch roll");
        // Every closed-loop root is stable, and the slowest is faster than the open loop's spiral.
        assert!(hold.closed_loop.iter().all(|l| l.re < -0.05), "{sweep} {span}: {:?}", hold.closed_loop);
        let damping = |l: &nalgebra::Complex<f64>| -l.re / l.norm();
        let closed_dutch = hold.closed_loop.iter().filter(|l| l.im > 0.0).map(damping).fold(1.0, f64::min);
        assert!(closed_dutch > dutch.damping_ratio, "{sweep} {span}: {closed_dutch} vs {}", dutch.damping_ratio);
        // From 10° of bank and 3 m/s of sideslip, the held aircraft stays within 1° of level from
        // 0.5 s on (docs/validation.md: 0.3–0.4 s), and within 0.5° and 0.1 m/s over the last
        // 10 s of 30; the free one is not.
        let (early, _) = recovery(&a, &t, Some(&hold), 0.5);
        assert!(early < 1f64.to_radians(), "{sweep} {span}: {early} after 0.5 s");
        let (bank, side) = recovery(&a, &t, Some(&hold), 20.0);
        assert!(bank < 0.5f64.to_radians() && side < 0.1, "{sweep} {span}: {bank} {side}");
        let (free_bank, _) = recovery(&a, &t, None, 20.0);
        assert!(free_bank > 2.0 * bank.max(0.5f64.to_radians()), "{sweep} {span}: {free_bank}");
    }
}

#[test]
fn the_scheduled_hold_is_each_design_at_its_grid_point() {
    let sweeps = [0.0, FULL_SWEEP];
    let spans = [0.0, 0.5, 1.0];
    let design = |state: MorphState| {
        let a = fixed(state[0], state[1]);
        LateralHold::design(&a, &cruise(&a), 0.0, &LateralWeights::default(), 0.0)
    };
    let grid = Grid::sweep_span(sweeps.to_vec(), spans.to_vec()).unwrap();
    let scheduled = ScheduledLateralHold::design(&grid, 0.0, &design).unwrap();
    for (i, &sweep) in sweeps.iter().enumerate() {
        for (j, &span) in spans.iter().enumerate() {
            let node = scheduled.at_node(&[i, j]).unwrap();
            assert!((scheduled.gain(MorphState::from([sweep, span])).unwrap() - &node.gain).amax() < 1e-12);
        }
    }
    // Midway between two points the gain is their mean.
    let mid = scheduled.gain(MorphState::from([0.0, 0.25])).unwrap();
    assert!(scheduled.gain(MorphState::from([0.0])).is_err());
    let mean = (&scheduled.at_node(&[0, 0]).unwrap().gain + &scheduled.at_node(&[0, 1]).unwrap().gain) * 0.5;
    assert!((mid - mean).amax() < 1e-12);
    assert!(Grid::sweep_span(vec![0.0], spans.to_vec()).is_err());
}
