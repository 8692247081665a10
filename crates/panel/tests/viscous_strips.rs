//! The lattice's profile drag from computed section polars, strip by strip: a rectangular NACA
//! 2412 wing of aspect ratio 20 at a chord Reynolds number of 10⁶, against XFoil 6.97's 2-D drag
//! of the same section (`tests/data/xfoil/naca2412_re1e6.txt`), its Reynolds-number trend, and
//! the exactness of its rates.

use approx::assert_relative_eq;
use morph_geometry::definition::{AircraftDefinition, ComputedPolar, LatticeDensity, PolarModel, SurfaceDefinition};
use morph_geometry::{Lattice, MorphParameters};
use morph_panel::flight::polars;
use morph_panel::{FlowCondition, VlmOptions, VortexLattice, SEA_LEVEL_DENSITY, SEA_LEVEL_VISCOSITY};
use nalgebra::Vector3;

const CHORD: f64 = 0.2;

/// The speed at which the chord's Reynolds number is `re` in sea-level air.
fn speed(re: f64) -> f64 {
    re * SEA_LEVEL_VISCOSITY / (SEA_LEVEL_DENSITY * CHORD)
}

fn wing(reynolds: Vec<f64>) -> VortexLattice {
    let mut p = MorphParameters::rectangular(20.0 * CHORD, CHORD, 0.12);
    p.camber = 0.02;
    p.camber_position = 0.4;
    let mut surface = SurfaceDefinition::wing("wing", p);
    surface.lattice = LatticeDensity { chordwise: 8, spanwise: 30 };
    surface.polar = Some(PolarModel::Computed { computed: ComputedPolar { reynolds, ..ComputedPolar::default() } });
    let definition = AircraftDefinition { surfaces: vec![surface], ..AircraftDefinition::default() };
    let geometry = polars::geometry(&definition, &[], Vector3::new(0.05, 0.0, 0.0)).unwrap();
    VortexLattice::new(Lattice::new(&geometry.surfaces).unwrap(), geometry.reference, VlmOptions::default()).unwrap()
}

/// XFoil's c_d at `cl`, linear between its points (Re 10⁶, N_crit 9).
fn xfoil_cd(cl: f64) -> f64 {
    let path = format!("{}/tests/data/xfoil/naca2412_re1e6.txt", env!("CARGO_MANIFEST_DIR"));
    let mut rows: Vec<[f64; 2]> = std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter_map(|l| {
            let v: Vec<f64> = l.split_whitespace().filter_map(|w| w.parse().ok()).collect();
            (v.len() == 7 && l.trim_start().starts_with(|c: char| c == '-' || c.is_ascii_digit())).then(|| [v[1], v[2]])
        })
        .collect();
    rows.sort_by(|a, b| a[0].total_cmp(&b[0]));
    let k = rows.partition_point(|r| r[0] <= cl);
    let (a, b) = (rows[k - 1], rows[k]);
    a[1] + (b[1] - a[1]) * (cl - a[0]) / (b[0] - a[0])
}

/// At α = 2° (C_L ≈ 0.4, the strips' c_l from 0.3 at the tips to 0.45 inboard) the wing's
/// viscous drag coefficient is the area-weighted mean of its strips' section drags; every strip's
/// is its table's at its own c_l and Re, and the whole is within 12 % of XFoil's 2-D c_d at the
/// wing's C_L (the section solver's band against XFoil is 10 % at this Re, and the drag bucket is
/// nearly flat across the strips' range of c_l).
#[test]
fn a_long_wings_profile_drag_is_its_sections() {
    let lattice = wing(vec![1e6]);
    let v = speed(1e6);
    let s = lattice.solve(&FlowCondition::new(v, 2f64.to_radians())).unwrap();
    let cl = s.total.coefficients.lift;
    assert!((0.3..0.5).contains(&cl), "C_L {cl}");
    let area: f64 = s.strips.iter().map(|k| k.chord * k.width).sum();
    let mean: f64 = s.strips.iter().map(|k| k.cdv * k.chord * k.width).sum::<f64>() / area;
    assert_relative_eq!(s.viscous_drag, mean, max_relative = 1e-9);
    let strip = &lattice.lattice().strips;
    for (k, load) in s.strips.iter().enumerate() {
        let re = SEA_LEVEL_DENSITY * v * load.chord / SEA_LEVEL_VISCOSITY;
        let (cd, _) = strip[k].polar.as_ref().unwrap().drag(load.cl, re);
        assert_relative_eq!(load.cdv, cd, max_relative = 1e-9);
    }
    let reference = xfoil_cd(cl);
    assert!((s.viscous_drag / reference - 1.0).abs() < 0.12, "CDv {} against XFoil's {reference}", s.viscous_drag);
}

/// At twice the speed (Re 2×10⁶) the profile drag falls, by less than a laminar plate's
/// $Re^{-1/2}$ and more than nothing (a turbulent plate's $Re^{-1/5}$ lies between).
#[test]
fn profile_drag_falls_with_reynolds_number() {
    let lattice = wing(vec![5e5, 1e6, 2e6, 4e6]);
    let drag = |re: f64| lattice.solve(&FlowCondition::new(speed(re), 2f64.to_radians())).unwrap().viscous_drag;
    let ratio = drag(2e6) / drag(1e6);
    assert!(ratio > 2f64.powf(-0.5) && ratio < 0.98, "ratio {ratio}");
}

/// The viscous drag's α rate is the solutions' central difference (the Reynolds number does not
/// move with α).
#[test]
fn its_alpha_rate_is_exact() {
    let lattice = wing(vec![1e6]);
    let flow = |a: f64| FlowCondition::new(speed(1e6), a);
    let a = 3f64.to_radians();
    let (_, d) = lattice.derivatives(&flow(a)).unwrap();
    let h = 1e-5;
    let cd = |a: f64| lattice.solve(&flow(a)).unwrap().total.coefficients.drag;
    assert_relative_eq!(d.alpha.drag, (cd(a + h) - cd(a - h)) / (2.0 * h), max_relative = 1e-5);
}
