//! Nelson's Navion (*Flight Stability and Automatic Control*, 2nd ed., Example 5.3: the lateral
//! motion at 176 ft/s at sea level, 2750 lb, $I_x$ = 1048 and $I_z$ = 3530 slug·ft²). Its
//! dimensional stability derivatives, in stability axes, give the book's roots: roll −8.435 /s,
//! spiral −0.0088 /s, dutch roll −0.487 ± 2.335i /s. Two checks: the book's four-state matrix
//! through the mode naming, and an aircraft with the same derivatives flown by the full
//! six-degree-of-freedom model, trimmed and linearised by central differences.

use approx::assert_relative_eq;
use morph_control::level::level_flight;
use morph_control::modes::{lateral_modes, Mode, ModeKind};
use morph_control::trim::{TrimBounds, TrimTarget};
use morph_dynamics_core::aero::TableAero;
use morph_dynamics_core::aircraft::{Aircraft, InertiaModel, Propulsion};
use morph_dynamics_core::atmosphere::isa;
use morph_dynamics_core::body::{Body, Motion, Part};
use morph_dynamics_core::coefficient::{Coefficient, Load, Variable};
use morph_dynamics_core::morph::Morphing;
use morph_dynamics_core::table::{CoefficientTables, Grid};
use morph_dynamics_core::units::{FOOT, POUND_FORCE, SLUG_FOOT2, STANDARD_GRAVITY};
use nalgebra::{DMatrix, Matrix3, Vector3};

/// Flight speed, ft/s.
const U0: f64 = 176.0;
/// The book's $Y_v = Y_\beta/u_0$, 1/s, and its $g/u_0$ with g = 32.2 ft/s².
const Y_V: f64 = -0.254;
/// $L_\beta$, 1/s², $L_p$ and $L_r$, 1/s.
const L: [f64; 3] = [-15.982, -8.402, 2.193];
/// $N_\beta$, 1/s², $N_p$ and $N_r$, 1/s.
const N: [f64; 3] = [4.495, -0.3498, -0.7605];

/// The book's roots: roll, spiral, dutch roll (real and imaginary parts), and half a unit of
/// each one's last printed digit.
const BOOK: [(f64, f64); 4] = [(-8.435, 5e-4), (-0.0088, 5e-5), (-0.487, 5e-4), (2.335, 5e-4)];

fn find(modes: &[Mode], kind: ModeKind) -> &Mode {
    let found: Vec<&Mode> = modes.iter().filter(|m| m.kind == kind).collect();
    assert_eq!(found.len(), 1, "{kind:?} in {modes:?}");
    found[0]
}

/// The roots a set of modes gives, in the order of [`BOOK`].
fn roots(modes: &[Mode]) -> [f64; 4] {
    let dutch = find(modes, ModeKind::DutchRoll).eigenvalue;
    [find(modes, ModeKind::Roll).eigenvalue.re, find(modes, ModeKind::Spiral).eigenvalue.re, dutch.re, dutch.im]
}

/// The roots of the book's state matrix on (β, p, r, φ), with `g_over_u0` (1/s) its gravity term.
fn book_roots(g_over_u0: f64) -> [f64; 4] {
    #[rustfmt::skip]
    let a = DMatrix::from_row_slice(4, 4, &[
        Y_V, 0.0, -1.0, g_over_u0,
        L[0], L[1], L[2], 0.0,
        N[0], N[1], N[2], 0.0,
        0.0, 1.0, 0.0, 0.0,
    ]);
    roots(&lateral_modes(&a).unwrap())
}

/// The book's state matrix on (β, p, r, φ) has its printed roots to the printed digits, and the
/// modes are named roll, spiral and dutch roll.
#[test]
fn the_books_matrix_gives_the_books_roots() {
    for (ours, (book, half)) in book_roots(32.2 / U0).into_iter().zip(BOOK) {
        assert!((ours - book).abs() <= half, "{ours} against the book's {book}");
    }
}

/// A rigid aircraft whose coefficients give the book's dimensional derivatives (stability axes
/// equal body axes: the lift at zero α carries the weight), trimmed in level flight at 176 ft/s at
/// sea level and linearised in full: its lateral roots are those of the book's matrix (with the
/// standard gravity, 32.174 ft/s², for the book's 32.2) to 1e-6, the central differences' error.
#[test]
fn the_six_degree_of_freedom_model_gives_the_books_roots() {
    let (s, b, c) = (184.0 * FOOT * FOOT, 33.4 * FOOT, 5.7 * FOOT);
    let (u0, mass) = (U0 * FOOT, 2750.0 * POUND_FORCE / STANDARD_GRAVITY);
    let (ix, iy, iz) = (1048.0 * SLUG_FOOT2, 3000.0 * SLUG_FOOT2, 3530.0 * SLUG_FOOT2);
    let q = 0.5 * isa(0.0).unwrap().density * u0 * u0;
    // Dimensional derivatives to coefficients: Y_v = C_Yβ qS/(m u0), L_β = C_lβ qSb/I_x,
    // L_p = C_lp qSb²/(2 u0 I_x), and likewise.
    let roll = |d: [f64; 3], i: f64| {
        [d[0] * i / (q * s * b), d[1] * 2.0 * u0 * i / (q * s * b * b), d[2] * 2.0 * u0 * i / (q * s * b * b)]
    };
    let (l, n) = (roll(L, ix), roll(N, iz));
    // The model's side force is along body y, the book's stability-axis C_Yβ as printed.
    let cd = 0.05;
    let of = Coefficient::of;
    let constants = [
        (of(Load::Lift, Variable::Constant), mass * STANDARD_GRAVITY / (q * s)),
        (of(Load::Lift, Variable::Alpha), 4.44),
        (of(Load::Drag, Variable::Constant), cd),
        (of(Load::Pitch, Variable::Alpha), -0.683),
        (of(Load::Pitch, Variable::PitchRate), -9.96),
        (of(Load::Pitch, Variable::Control(0)), -0.923),
        (of(Load::Side, Variable::Beta), Y_V * mass * u0 / (q * s)),
        (of(Load::Roll, Variable::Beta), l[0]),
        (of(Load::Roll, Variable::RollRate), l[1]),
        (of(Load::Roll, Variable::YawRate), l[2]),
        (of(Load::Yaw, Variable::Beta), n[0]),
        (of(Load::Yaw, Variable::RollRate), n[1]),
        (of(Load::Yaw, Variable::YawRate), n[2]),
    ];
    let tables = CoefficientTables::new(Grid::new(vec![]).unwrap());
    let aero = TableAero::new(tables, [s, c, b], &constants).unwrap();
    let body = Body::new(vec![Part {
        name: "Navion".into(),
        mass,
        inertia: Matrix3::from_diagonal(&Vector3::new(ix, iy, iz)),
        motion: Motion::Fixed(Vector3::zeros()),
    }])
    .unwrap();
    let aircraft = Aircraft {
        body,
        aero,
        propulsion: Propulsion { static_thrust: 0.3 * mass * STANDARD_GRAVITY, thrust_per_speed: 0.0 },
        morphing: Morphing::new(&[]).unwrap(),
        gravity: STANDARD_GRAVITY,
        inertia_model: InertiaModel::Plain,
    };
    let target = TrimTarget { airspeed: u0, altitude: 0.0, flight_path_angle: 0.0, time: 0.0 };
    let level = level_flight(&aircraft, &target, &TrimBounds::default(), None).unwrap();
    assert!(level.trim.alpha.abs() < 1e-9, "trim α {}", level.trim.alpha);
    let book = book_roots(STANDARD_GRAVITY / u0);
    for (x, y) in roots(&level.modes).into_iter().zip(book) {
        assert_relative_eq!(x, y, max_relative = 1e-6);
    }
}
