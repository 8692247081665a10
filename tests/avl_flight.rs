//! Level flight and modes of an aircraft from AVL geometry and mass files (`panel::flight` with
//! `control::level`, composed as the `avl_case` example does): the trim
//! balances every force and moment, the modes are all there and named, they agree with the
//! classical approximations from the model's own derivatives, and the mass file's units do not
//! change them.

use morph_dynamics::control::level::{level_flight, modes_about, LevelFlight};
use morph_dynamics::control::modes::ModeKind;
use morph_dynamics::control::trim::{TrimBounds, TrimTarget};
use morph_dynamics::dynamics::aero::AeroInput;
use morph_dynamics::dynamics::morph::MorphState;
use morph_dynamics::geometry::{AvlGeometry, AvlMass};
use morph_dynamics::nalgebra::Vector3;
use morph_dynamics::panel::flight::avl::{
    apparent_mass, avl_aircraft, run_case_state, ApparentMass, TRIM_ALPHA, TRIM_ELEVATOR,
};
use std::path::Path;

const MASS: &str = "\
Lunit = 1.0 m
Munit = 1.0 kg
Tunit = 1.0 s
g   = 9.81
rho = 1.225
0.45   0.09    0.0    0.0     0.040   0.004   0.044  0    0    0
0.30  -0.05    0.0    0.0     0.0002  0.002   0.002  0    0    0
0.10   0.45    0.0    0.05    0.0     0.004   0.004  0    0    0
0.05   0.90    0.0    0.23    0.0012  0.0003  0.0015 0    0    0
";

fn geometry() -> AvlGeometry {
    AvlGeometry::read(&Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/data/plane.avl")).unwrap()
}

/// What the composition gives: the flight, and the lift coefficient at its trim.
struct Flight {
    flight: LevelFlight,
    lift_coefficient: f64,
}

impl std::ops::Deref for Flight {
    type Target = LevelFlight;
    fn deref(&self) -> &LevelFlight {
        &self.flight
    }
}

#[derive(Default)]
struct Options {
    elevator: Option<String>,
    apparent_mass: Option<ApparentMass>,
}

/// Level flight at `airspeed` of the plane with the mass file `mass`, as `avl_case --modes` runs it.
fn level(mass: &AvlMass, airspeed: f64, options: &Options) -> Result<Flight, String> {
    level_of(&geometry(), mass, airspeed, options)
}

/// Level flight at `airspeed` of any AVL geometry with the mass file `mass`.
fn level_of(geometry: &AvlGeometry, mass: &AvlMass, airspeed: f64, options: &Options) -> Result<Flight, String> {
    let aircraft = avl_aircraft(geometry, mass, options.elevator.as_deref()).map_err(|e| e.to_string())?;
    let mut bounds = TrimBounds::default();
    (bounds.alpha, bounds.elevator) = (TRIM_ALPHA, TRIM_ELEVATOR);
    let target = TrimTarget { airspeed, altitude: 0.0, flight_path_angle: 0.0, time: 0.0 };
    let added = options.apparent_mass.map(|model| apparent_mass(&aircraft.aero, mass, model));
    let flight = level_flight(&aircraft, &target, &bounds, added.as_ref()).map_err(|e| e.to_string())?;
    let t = &flight.trim;
    let input = AeroInput::from_velocity(
        &Vector3::new(t.state[0], t.state[1], t.state[2]),
        Vector3::zeros(),
        mass.density,
        t.controls,
        MorphState::default(),
    )
    .map_err(|e| e.to_string())?;
    let lift_coefficient = aircraft.aero.lift_coefficient(&input).map_err(|e| e.to_string())?;
    Ok(Flight { flight, lift_coefficient })
}

fn flight(mass: &str, options: &Options) -> Flight {
    level(&AvlMass::parse(mass).unwrap(), 12.0, options).unwrap()
}

fn root(f: &Flight, kind: ModeKind) -> morph_dynamics::Complex<f64> {
    f.modes.iter().find(|m| m.kind == kind).unwrap_or_else(|| panic!("no {kind:?} in {:?}", f.modes)).eigenvalue
}

#[test]
fn trim_balances_the_aircraft_and_every_mode_is_named() {
    let f = flight(MASS, &Options::default());
    // Level flight: u̇ = ẇ = q̇ = 0 to the trim's tolerance, lift near the weight (thrust along the
    // body axis carries a share sin α of the drag).
    assert!(f.trim.residuals.iter().all(|r| r.abs() < 1e-8), "{:?}", f.trim.residuals);
    let weight_cl = 0.9 * 9.81 / (0.5 * 1.225 * 144.0 * 0.325);
    assert!((f.lift_coefficient / weight_cl - 1.0).abs() < 0.01, "{} {weight_cl}", f.lift_coefficient);
    assert!((f.trim.theta - f.trim.alpha).abs() < 1e-12);
    // Eight states: two longitudinal pairs, the dutch roll pair, roll and spiral.
    let kinds: Vec<ModeKind> = f.modes.iter().map(|m| m.kind).collect();
    for kind in [ModeKind::ShortPeriod, ModeKind::Phugoid, ModeKind::DutchRoll, ModeKind::Roll, ModeKind::Spiral] {
        assert_eq!(kinds.iter().filter(|&&k| k == kind).count(), 1, "{kinds:?}");
    }
    let roots: usize = f.modes.iter().map(|m| if m.eigenvalue.im != 0.0 { 2 } else { 1 }).sum();
    assert_eq!(roots, 8);
}

#[test]
fn modes_agree_with_the_classical_approximations_of_the_model_itself() {
    // From the linear model's own entries (body axes, states u v w p q r φ θ):
    // short period from the (w, q) block; roll subsidence L_p; dutch roll from the (v, r) block.
    let f = flight(MASS, &Options::default());
    let a = &f.state_space.a;
    let block = |i: usize, j: usize| nalgebra::Matrix2::new(a[(i, i)], a[(i, j)], a[(j, i)], a[(j, j)]);
    let eig = |m: nalgebra::Matrix2<f64>| {
        let (t, d) = (m.trace(), m.determinant());
        let disc = morph_dynamics::Complex::new(t * t / 4.0 - d, 0.0).sqrt();
        morph_dynamics::Complex::new(t / 2.0, 0.0) + disc
    };
    let short = root(&f, ModeKind::ShortPeriod);
    let approx = eig(block(2, 4));
    // The two-state approximations hold to within 10 % for a statically stable aircraft.
    assert!((short.norm() / approx.norm() - 1.0).abs() < 0.1, "{short} {approx}");
    let roll = root(&f, ModeKind::Roll);
    assert!((roll.re / a[(3, 3)] - 1.0).abs() < 0.15, "{roll} {}", a[(3, 3)]);
    let dutch = root(&f, ModeKind::DutchRoll);
    let approx = eig(block(1, 5));
    assert!((dutch.norm() / approx.norm() - 1.0).abs() < 0.15, "{dutch} {approx}");
    // Stable short period, roll and dutch roll; a slowly decaying phugoid.
    assert!(short.re < 0.0 && roll.re < 0.0 && dutch.re < 0.0 && root(&f, ModeKind::Phugoid).re < 0.0);
}

#[test]
fn the_mass_files_units_do_not_change_the_modes() {
    // The same aircraft with masses in pounds (Munit = 0.45359237 kg): masses and inertias
    // divided by Munit; ρ stays in the units the lines name (kg/m³), as AVL's documentation says.
    let munit = 0.453_592_37;
    let mut text = format!("Lunit = 1.0 m\nMunit = {munit} kg\nTunit = 1.0 s\ng = 9.81\nrho = 1.225\n");
    for line in MASS.lines().skip(5) {
        let v: Vec<f64> = line.split_whitespace().map(|w| w.parse().unwrap()).collect();
        let scaled: Vec<String> = v
            .iter()
            .enumerate()
            .map(|(k, x)| if k == 0 || k >= 4 { (x / munit).to_string() } else { x.to_string() })
            .collect();
        text += &format!("{}\n", scaled.join(" "));
    }
    let (si, pounds) = (flight(MASS, &Options::default()), flight(&text, &Options::default()));
    for (a, b) in si.modes.iter().zip(&pounds.modes) {
        assert!((a.eigenvalue - b.eigenvalue).norm() < 1e-6 * (1.0 + a.eigenvalue.norm()));
    }
}

#[test]
fn apparent_mass_slows_the_roll_and_the_short_period() {
    let plain = flight(MASS, &Options::default());
    let added = flight(MASS, &Options { apparent_mass: Some(ApparentMass::FlatPlate), ..Options::default() });
    // The air moved with the surfaces adds inertia: the damped roots come closer to the origin.
    assert!(root(&added, ModeKind::Roll).re.abs() < root(&plain, ModeKind::Roll).re.abs());
    assert!(root(&added, ModeKind::ShortPeriod).norm() < root(&plain, ModeKind::ShortPeriod).norm());
}

#[test]
fn bad_cases_are_refused() {
    let mass = AvlMass::parse(MASS).unwrap();
    let options = Options::default();
    assert!(level(&mass, 0.0, &options).is_err());
    assert!(level(&mass, f64::NAN, &options).is_err());
    let other = Options { elevator: Some("no such control".into()), ..Options::default() };
    assert!(level(&mass, 12.0, &other).is_err());
    // Too slow to lift the weight within the angle-of-attack range: a trim failure, not a panic.
    assert!(level(&mass, 2.0, &options).is_err());
}

/// AVL's MODE on the same files (`tests/data/avl_modes_plane.csv`: AVL 3.40, level flight path):
/// without apparent mass every root within 3 % of the nearest of AVL's — measured, the short
/// period, roll and dutch roll within 0.02 %, the phugoid 0.4 %, the spiral 1.6 % (the smallest root,
/// a difference of balances) — and the trim's α and elevator within 0.3 %; with AVL's apparent mass
/// (`ApparentMass::Avl` against AVL's own), the short period, roll and dutch roll within 0.5 %
/// (measured 0.1 %, 0.33 %, 0.2 %) and the others within 5 %.
#[test]
fn the_modes_are_avls() {
    for (label, model, tolerance) in [("none", None, 5e-4), ("avl", Some(ApparentMass::Avl), 5e-3)] {
        against_avl(label, model, tolerance);
    }
}

fn against_avl(label: &'static str, model: Option<ApparentMass>, tolerance: f64) {
    let reference: Vec<(String, String, f64, f64)> = include_str!("data/avl_modes_plane.csv")
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("apparent_mass,"))
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            (c[0].to_string(), c[1].to_string(), c[2].parse().unwrap(), c[3].parse().unwrap())
        })
        .collect();
    let avl = |quantity: &'static str| reference.iter().filter(move |r| r.0 == label && r.1 == quantity);
    let f = flight(MASS, &Options { apparent_mass: model, ..Options::default() });
    let close = |ours: f64, theirs: f64, tolerance: f64| {
        assert!((ours - theirs).abs() <= tolerance * theirs.abs(), "{ours} against AVL's {theirs}");
    };
    close(f.trim.alpha.to_degrees(), avl("alpha_deg").next().unwrap().2, 3e-3);
    close(f.trim.controls.elevator.to_degrees(), avl("elevator_deg").next().unwrap().2, 3e-3);
    let roots: Vec<morph_dynamics::Complex<f64>> =
        avl("eigenvalue").map(|r| morph_dynamics::Complex::new(r.2, r.3)).collect();
    assert_eq!(roots.len(), 5);
    for m in &f.modes {
        let nearest =
            roots.iter().min_by(|a, b| (*a - m.eigenvalue).norm().total_cmp(&(*b - m.eigenvalue).norm())).unwrap();
        let tolerance = match m.kind {
            ModeKind::ShortPeriod | ModeKind::Roll | ModeKind::DutchRoll => tolerance,
            _ if model.is_some() => 0.05,
            _ => 0.03,
        };
        assert!(
            (nearest - m.eigenvalue).norm() <= tolerance * nearest.norm(),
            "{:?} {} against AVL's {nearest}",
            m.kind,
            m.eigenvalue
        );
    }
}

/// AVL's sample sailplanes with their mass files (AVL 3.32's `runs/`, where g and ρ are in the
/// units the `Lunit` lines name, and a row's comment holds "="): every one trims in level flight
/// at its run file's first velocity and has all its modes.
#[test]
fn avl_sample_sailplanes_trim_and_have_avls_modes() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/panel/tests/data/avl_samples");
    // The first run case's velocity, in SI from its unit.
    let velocity = |name: &str| -> f64 {
        let run = std::fs::read_to_string(folder.join(format!("{name}.run"))).unwrap();
        morph_dynamics::geometry::parse_run_cases(&run).unwrap()[0].parameter_si("velocity").unwrap()
    };
    let options = Options { apparent_mass: Some(ApparentMass::Avl), ..Options::default() };
    for name in ["bd", "bd2", "supra", "supra0", "supergee"] {
        let geometry = AvlGeometry::read(&folder.join(format!("{name}.avl"))).unwrap();
        let mass = AvlMass::read(&folder.join(format!("{name}.mass"))).unwrap();
        assert!((mass.gravity - 9.81).abs() < 0.005 && (mass.density - 1.225).abs() < 0.001, "{name}");
        let f = level_of(&geometry, &mass, velocity(name), &options).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(f.trim.residuals.iter().all(|r| r.abs() < 1e-8), "{name}: {:?}", f.trim.residuals);
        for kind in [ModeKind::ShortPeriod, ModeKind::Phugoid, ModeKind::DutchRoll, ModeKind::Roll, ModeKind::Spiral] {
            assert!(f.modes.iter().any(|m| m.kind == kind), "{name}: no {kind:?} in {:?}", f.modes);
        }
    }
}

/// AVL 3.32's `MODE` eigenvalues of its samples with a mass and a run file (`NAME_mode.eig`, made by
/// `make_reference.sh`: run case 1 of each run file), beside the modes about the same run case (`run_case_state`: the case
/// solved on the lattice and linearised as it stands, at its velocity and elevation, with AVL's
/// apparent mass, the case's own mass and inertia as AVL's `MODE` takes them): short period, roll
/// and dutch roll within 0.5 % (measured: 0.33 % at most), the phugoid and the spiral within 10 % or
/// 5·10⁻⁴ /s (measured: 7.7 % and 0.0004 /s at most). (The body sailplanes bd, bd2
/// and supra with their pods; supergee and supra0 without; plane in feet and slugs.)
#[test]
fn avl_sample_modes_at_their_run_cases() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/panel/tests/data/avl_samples");
    for name in ["bd", "bd2", "plane", "supergee", "supra", "supra0"] {
        let geometry = AvlGeometry::read(&folder.join(format!("{name}.avl"))).unwrap();
        let run = std::fs::read_to_string(folder.join(format!("{name}.run"))).unwrap();
        let case = &morph_dynamics::geometry::parse_run_cases(&run).unwrap()[0];
        let mass = AvlMass::read(&folder.join(format!("{name}.mass"))).unwrap().as_in_run_case(case);
        let aircraft = avl_aircraft(&geometry, &mass, None).unwrap();
        let (state, controls) = run_case_state(&geometry, &aircraft, case).unwrap();
        let added = apparent_mass(&aircraft.aero, &mass, ApparentMass::Avl);
        let (_, modes) = modes_about(&aircraft, &state, &controls, 0.0, Some(&added)).unwrap();
        let eig = std::fs::read_to_string(folder.join(format!("{name}_mode.eig"))).unwrap();
        let avl: Vec<morph_dynamics::Complex<f64>> = eig
            .lines()
            .filter_map(|l| {
                let v: Vec<f64> = l.split_whitespace().filter_map(|w| w.parse().ok()).collect();
                (v.len() == 3 && (v[0] - 1.0).abs() < 1e-9 && v[2] >= 0.0)
                    .then(|| morph_dynamics::Complex::new(v[1], v[2]))
            })
            .collect();
        assert_eq!(avl.len(), 5, "{name}: {avl:?}");
        for (kind, tolerance) in [
            (ModeKind::ShortPeriod, 0.005),
            (ModeKind::Roll, 0.005),
            (ModeKind::DutchRoll, 0.005),
            (ModeKind::Phugoid, 0.10),
            (ModeKind::Spiral, 0.10),
        ] {
            let ours =
                modes.iter().find(|m| m.kind == kind).unwrap_or_else(|| panic!("{name}: no {kind:?}")).eigenvalue;
            let ours = if ours.im < 0.0 { ours.conj() } else { ours };
            // AVL's file does not name its roots: the nearest is this mode's.
            let reference = *avl.iter().min_by(|a, b| (*a - ours).norm().total_cmp(&(*b - ours).norm())).unwrap();
            // A near-neutral root (supergee's spiral, 210 s to half) is held to 5·10⁻⁴ /s.
            assert!(
                (ours - reference).norm() <= (tolerance * reference.norm()).max(5e-4),
                "{name} {kind:?}: {ours} against AVL's {reference}"
            );
        }
    }
}
