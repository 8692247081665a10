//! The flow basis ([`FlowBasis`]) against the lattice's own solve: the same near-field loads to
//! rounding at any flow, with deflections other than the basis's, with the surfaces moving, on
//! AVL's sample files (NOWAKE, NOALBE, NOLOAD surfaces, linear controls, Prandtl–Glauert) and on
//! the default aircraft.

use morph_geometry::definition::AircraftDefinition;
use morph_geometry::{AvlGeometry, Lattice, LiftingSurface, MorphParameters, Spacing};
use morph_panel::avl_model::avl_model;
use morph_panel::flight::polars::geometry;
use morph_panel::surface_motion::SurfaceMotion;
use morph_panel::vortex_lattice::FlowBasis;
use morph_panel::{FlowCondition, Loads, VlmOptions, VortexLattice};
use nalgebra::Vector3;
use proptest::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

/// The largest difference of the coefficients, body-axis and wind-axis, against the full solve.
fn difference(fast: &Loads, full: &Loads) -> f64 {
    let (a, b) = (fast.coefficients.values(), full.coefficients.values());
    let wind = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    fast.body.iter().zip(&full.body).map(|(x, y)| (x - y).abs()).fold(wind, f64::max)
}

/// The default aircraft's lattice at a shape, and its motion at the given rates.
fn thesis_mav(values: [f64; 2], rates: [f64; 2]) -> (VortexLattice, SurfaceMotion) {
    let file = AircraftDefinition::thesis_mav();
    let cg = file.centre_of_gravity(&values).unwrap();
    let lattice_at = |p: &[f64]| Ok(Lattice::new(&geometry(&file, p, cg)?.surfaces)?);
    let shape = geometry(&file, &values, cg).unwrap();
    let model = VortexLattice::new(lattice_at(&values).unwrap(), shape.reference, VlmOptions::default()).unwrap();
    (model, SurfaceMotion::of_shape_change(lattice_at, &values, &rates).unwrap())
}

fn flow(speed: f64, alpha: f64, beta: f64, rates: [f64; 3], density: f64, elevator: f64) -> FlowCondition {
    FlowCondition {
        beta,
        rates: Vector3::from(rates),
        density,
        controls: BTreeMap::from([("elevator".to_string(), elevator)]),
        ..FlowCondition::new(speed, alpha)
    }
}

/// On the default aircraft sweeping and stretching, at a deflection other than the basis's and
/// at the basis's: within 10⁻¹² of every coefficient (they are of order 0.01 to 1; the two sums
/// differ by rounding only).
#[test]
fn the_default_aircraft_morphing_gives_its_solves() {
    let (model, motion) = thesis_mav([0.3, 0.4], [0.26, 0.5]);
    let model = Arc::new(model);
    let held = BTreeMap::from([("elevator".to_string(), -0.01)]);
    let basis = FlowBasis::new(model.clone(), &held, Some(motion.clone())).unwrap();
    assert!(basis.is_quadratic());
    for f in [
        flow(18.0, 0.05, 0.0, [0.0; 3], 1.2, -0.01),
        flow(14.0, -0.1, 0.08, [0.4, -0.3, 0.2], 0.9, 0.0),
        flow(25.0, 0.2, -0.05, [-1.0, 0.5, 0.1], 1.225, 0.15),
    ] {
        let (fast, full) = (basis.loads(&f).unwrap(), model.solve_moving(&f, &motion).unwrap().total);
        assert!(difference(&fast, &full) < 1e-12, "{f:?}: {fast:?} against {full:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    /// Any flow and deflection on the default aircraft: the basis's loads are the solve's.
    #[test]
    fn any_flow_gives_the_solve(
        speed in 5.0..60.0f64, alpha in -0.3..0.3f64, beta in -0.2..0.2f64,
        p in -2.0..2.0f64, q in -1.0..1.0f64, r in -1.0..1.0f64,
        density in 0.3..1.3f64, elevator in -0.3..0.3f64,
    ) {
        use std::sync::OnceLock;
        static SHAPE: OnceLock<(Arc<VortexLattice>, SurfaceMotion, FlowBasis)> = OnceLock::new();
        let (model, motion, basis) = SHAPE.get_or_init(|| {
            let (model, motion) = thesis_mav([0.1, 0.7], [-0.3, 0.2]);
            let model = Arc::new(model);
            let basis = FlowBasis::new(model.clone(), &BTreeMap::new(), Some(motion.clone())).unwrap();
            (model, motion, basis)
        });
        let f = flow(speed, alpha, beta, [p, q, r], density, elevator);
        let (fast, full) = (basis.loads(&f).unwrap(), model.solve_moving(&f, motion).unwrap().total);
        prop_assert!(difference(&fast, &full) < 1e-12, "{:?} against {:?}", fast, full);
    }
}

/// AVL's sample files in AVL's placement, each at two flows with every control deflected:
/// the basis gives the solve's loads (quadratic where the file has no body and no polar, in full
/// otherwise).
#[test]
fn avl_samples_give_their_solves() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/avl_samples");
    let mut quadratic = 0;
    for name in ["b737", "vanilla", "plane", "allegro", "supra", "hershey", "ow", "testcd", "bd", "d81t"] {
        let g = AvlGeometry::read(&folder.join(format!("{name}.avl"))).unwrap();
        if g.surfaces.is_empty() {
            continue;
        }
        let model = Arc::new(avl_model(&g, g.reference, if name == "b737" { 0.6 } else { 0.0 }).unwrap());
        let controls: Vec<String> = model.lattice().controls.iter().map(|c| c.name.clone()).collect();
        let basis = FlowBasis::new(model.clone(), &BTreeMap::new(), None).unwrap();
        quadratic += usize::from(basis.is_quadratic());
        for (k, (alpha, beta)) in [(0.05, 0.03), (0.1, -0.07)].into_iter().enumerate() {
            let deflections =
                controls.iter().enumerate().map(|(i, c)| (c.clone(), 0.02 * (i + k) as f64 - 0.03)).collect();
            let f = FlowCondition {
                beta,
                rates: Vector3::new(0.1, -0.05, 0.02),
                controls: deflections,
                ..FlowCondition::new(20.0, alpha)
            };
            let (fast, full) = (basis.loads(&f).unwrap(), model.solve(&f).unwrap().total);
            assert!(difference(&fast, &full) < 1e-11, "{name} {f:?}: {fast:?} against {full:?}");
        }
    }
    assert!(quadratic >= 6, "{quadratic} of the files are quadratic");
}

/// The basis refuses what the solve refuses: an unknown control, a motion of another lattice,
/// a flow that is not finite.
#[test]
fn the_basis_refuses_what_the_solve_refuses() {
    let (model, motion) = thesis_mav([0.3, 0.4], [0.26, 0.5]);
    let model = Arc::new(model);
    let unknown = BTreeMap::from([("flap".to_string(), 0.1)]);
    assert!(FlowBasis::new(model.clone(), &unknown, None).is_err());
    let wing = MorphParameters::rectangular(5.0, 1.0, 0.12).wing("wing").unwrap();
    let wrong = SurfaceMotion::still(&Lattice::new(&[LiftingSurface::new(wing, 2, 4, Spacing::Cosine)]).unwrap());
    assert!(FlowBasis::new(model.clone(), &BTreeMap::new(), Some(wrong)).is_err());
    let basis = FlowBasis::new(model, &BTreeMap::new(), Some(motion)).unwrap();
    assert!(basis.loads(&FlowCondition::new(f64::NAN, 0.0)).is_err());
    assert!(basis.loads(&FlowCondition { controls: unknown, ..FlowCondition::new(10.0, 0.0) }).is_err());
}

/// A model of bodies alone (AVL's `supraf`) keeps its (empty) force-point influence, and its
/// basis solves each flow in full: the solve's loads exactly.
#[test]
fn bodies_alone_keep_an_empty_influence() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/avl_samples");
    let g = AvlGeometry::read(&folder.join("supraf.avl")).unwrap();
    let options = VlmOptions::avl().with_stored_force_influence(true);
    let model = Arc::new(VortexLattice::of_bodies(&g.bodies, g.reference, options).unwrap());
    let basis = FlowBasis::new(model.clone(), &BTreeMap::new(), None).unwrap();
    assert!(!basis.is_quadratic());
    let f = FlowCondition { beta: 0.04, ..FlowCondition::new(20.0, 0.06) };
    assert_eq!(basis.loads(&f).unwrap(), model.solve(&f).unwrap().total);
}
