//! The panel method on folded and rolled wings: smooth in the angle, the vortex lattice's
//! metamorphic relation for a rolled wing, and refusals where its flat wake or two surfaces would
//! make the solution meaningless.

use morph_dynamics_core::coefficient::{Coefficient, Load, Variable};
use morph_geometry::definition::AircraftDefinition;
use morph_geometry::wing::Layout;
use morph_geometry::{Airfoil, LiftingSurface, Naca4, Reference, Section, Spacing, SurfaceMesh, Wing};
use morph_panel::flight::database::{self, DatabaseOptions, Method};
use morph_panel::source_doublet::{PanelMethod, PanelOptions};
use morph_panel::{FlowCondition, PanelError};
use nalgebra::Vector3;

/// A rectangular half of semispan `s` and unit chord from `root`, rolled up by `dihedral` about
/// its root chord (the panel keeps its length).
fn half(root: Vector3<f64>, s: f64, dihedral: f64, thickness: f64) -> Vec<Section> {
    let airfoil = Airfoil::Naca4(Naca4::new(0.0, 0.4, thickness).unwrap());
    let tip = root + Vector3::new(0.0, s * dihedral.cos(), s * dihedral.sin());
    vec![Section::new(root, 1.0, 0.0, airfoil.clone()).unwrap(), Section::new(tip, 1.0, 0.0, airfoil).unwrap()]
}

fn reference() -> Reference {
    Reference { area: 6.0, chord: 1.0, span: 6.0, point: Vector3::new(0.25, 0.0, 0.0) }
}

fn model(surfaces: Vec<LiftingSurface>) -> Result<PanelMethod, PanelError> {
    PanelMethod::new(SurfaceMesh::closed(&surfaces, 60.0)?, reference(), PanelOptions::default())
}

fn lift_slope(dihedral: f64, thickness: f64) -> f64 {
    let wing = Wing::new("wing", half(Vector3::zeros(), 3.0, dihedral, thickness), Layout::Mirrored).unwrap();
    let m = model(vec![LiftingSurface::new(wing, 10, 8, Spacing::Cosine)]).unwrap();
    m.derivatives(&FlowCondition::new(1.0, 0.05)).unwrap().1.alpha.lift
}

/// Rolling each half up by Γ turns the normal velocity and the lift by cos Γ each, so
/// C_Lα / cos²Γ stays the flat wing's but for the halves' mutual influence, which grows with Γ
/// (measured: +1.2 % at 5° and +2.7 % at 10° at 6 % thickness, +1.0 % and +2.0 % at 15 %; the
/// lattice gives up to 2.6 % at 15°): within 2 % to 5° and 3 % at 10°, thin and thick; and C_Lα is smooth in Γ every degree from 0 to 60° (its second difference within
/// 0.5 % of its value: a spike at one angle, as a wake or mirror image meeting panels would give,
/// is tens of per cent).
#[test]
fn a_rolled_wing_keeps_its_lift_slope_over_cos_squared_and_is_smooth_in_the_angle() {
    for thickness in [0.06, 0.15] {
        let flat = lift_slope(0.0, thickness);
        for degrees in [5.0f64, 10.0] {
            let g = degrees.to_radians();
            let ratio = lift_slope(g, thickness) / (flat * g.cos().powi(2));
            let tolerance = if degrees <= 5.0 { 0.02 } else { 0.03 };
            assert!((ratio - 1.0).abs() < tolerance, "t/c {thickness}, Γ = {degrees}°: {ratio}");
        }
    }
    let slopes: Vec<f64> = (0..=60).map(|d| lift_slope(f64::from(d).to_radians(), 0.12)).collect();
    for (k, w) in slopes.windows(3).enumerate() {
        let curvature = (w[0] - 2.0 * w[1] + w[2]).abs() / w[1];
        assert!(curvature < 5e-3, "Γ = {}°: C_Lα {:?}, second difference {curvature}", k + 1, w);
    }
}

fn tail(z: f64) -> LiftingSurface {
    let airfoil = Airfoil::Naca4(Naca4::new(0.0, 0.4, 0.09).unwrap());
    let section = |y: f64| Section::new(Vector3::new(4.0, y, z), 0.6, 0.0, airfoil.clone()).unwrap();
    LiftingSurface::new(
        Wing::new("tail", vec![section(0.0), section(1.0)], Layout::Mirrored).unwrap(),
        8,
        4,
        Spacing::Cosine,
    )
}

fn flat_wing(dihedral: f64) -> LiftingSurface {
    let wing = Wing::new("wing", half(Vector3::zeros(), 3.0, dihedral, 0.12), Layout::Mirrored).unwrap();
    LiftingSurface::new(wing, 8, 6, Spacing::Cosine)
}

/// A wing's flat wake through a tail (in the wing's plane, or crossed by a wing with dihedral
/// whose wake rises through it) is refused naming both: the tail's constant interior potential
/// cannot hold across the wake's jump, and the lift slope it gave spiked from 5 to 116 /rad at
/// particular angles. The same tail well above the wake solves.
#[test]
fn a_wake_through_a_tail_is_refused_naming_both() {
    for (z, dihedral) in [(0.0, 0.0), (0.3, 10f64.to_radians())] {
        match model(vec![flat_wing(dihedral), tail(z)]) {
            Err(PanelError::WakeThroughSurface { wake, surface }) => {
                assert_eq!((wake.as_str(), surface.as_str()), ("wing", "tail"))
            }
            other => panic!("tail at z = {z}, Γ = {dihedral}: {:?}", other.err()),
        }
    }
    let clear = model(vec![flat_wing(0.0), tail(0.6)]).unwrap();
    assert!(clear.derivatives(&FlowCondition::new(1.0, 0.05)).unwrap().1.alpha.lift > 0.0);
}

/// Two surfaces meeting at a fold (the outer panel's root section on the inner panel's tip) and
/// a fin standing inside a tail are refused naming both.
#[test]
fn surfaces_that_share_a_face_or_overlap_are_refused_naming_both() {
    let inner = Wing::new("inner", half(Vector3::zeros(), 1.5, 0.0, 0.12), Layout::Mirrored).unwrap();
    let outer = Wing::new("outer", half(Vector3::new(0.0, 1.5, 0.0), 1.5, 0.5, 0.12), Layout::Mirrored).unwrap();
    let surfaces =
        vec![LiftingSurface::new(inner, 8, 4, Spacing::Cosine), LiftingSurface::new(outer, 8, 4, Spacing::Cosine)];
    match model(surfaces) {
        Err(PanelError::SurfacesOverlap { first, second }) => {
            assert_eq!((first.as_str(), second.as_str()), ("inner", "outer"))
        }
        other => panic!("{:?}", other.err()),
    }
    let airfoil = Airfoil::Naca4(Naca4::new(0.0, 0.4, 0.09).unwrap());
    let fin_section = |z: f64| Section::new(Vector3::new(4.0, 0.0, z), 0.6, 0.0, airfoil.clone()).unwrap();
    let fin = Wing::new("fin", vec![fin_section(0.3), fin_section(1.0)], Layout::Single).unwrap();
    match model(vec![tail(0.3), LiftingSurface::new(fin, 8, 4, Spacing::Cosine)]) {
        Err(PanelError::SurfacesOverlap { first, second }) => {
            assert_eq!((first.as_str(), second.as_str()), ("tail", "fin"))
        }
        other => panic!("{:?}", other.err()),
    }
}

/// Strip theory's roll damping of the definition's wing at parameters `p`, up to its constant:
/// $\int c\,a^2\,ds$ with $a$ each strip's moment arm about the roll axis through the centre of
/// gravity for its own normal force ($a = y n_z - z n_y$), the rate's normal velocity being $p\,a$.
fn strip_roll_damping(definition: &AircraftDefinition, p: &[f64]) -> f64 {
    let cg = definition.centre_of_gravity(p).unwrap();
    let wing = definition.surfaces[0].build(&definition.parameter_names(), p).unwrap();
    let mut total = 0.0;
    for half in wing.halves() {
        for pair in half.sections.windows(2) {
            let (a, b) = (&pair[0], &pair[1]);
            let d = b.leading_edge - a.leading_edge;
            let (width, n) = (d.y.hypot(d.z), Vector3::new(0.0, -d.z, d.y) / d.y.hypot(d.z));
            let steps = 200;
            for k in 0..steps {
                let f = (f64::from(k) + 0.5) / f64::from(steps);
                let r = a.leading_edge + d * f - cg;
                let arm = r.y * n.z - r.z * n.y;
                total += (a.chord + (b.chord - a.chord) * f) * arm * arm * width / f64::from(steps);
            }
        }
    }
    total
}

/// The folding-tip file (`examples/data/aircraft/folding_tip.json`, a fold about a streamwise
/// hinge at 60 % of the half, 0 to 90°) through both solvers at every grid node: the roll damping
/// falls with the fold as strip theory predicts (its ratio to the unfolded wing's within 0.05 of
/// strip theory's 0.857, 0.545, 0.302 at 30°, 60°, 90°: the lattice gives 0.873, 0.578, 0.315),
/// and the panel method's wing derivatives (C_Lα, Cl_p, C_Lq) lie within 10 % of the lattice's
/// (the thickness effect: 5–9 %).
#[test]
fn a_folding_tip_loses_roll_damping_as_strip_theory_predicts() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/data/aircraft/folding_tip.json");
    let definition = AircraftDefinition::from_json(&std::fs::read_to_string(path).unwrap()).unwrap();
    let grid = database::grid(&definition).unwrap();
    let build =
        |method| database::build(&definition, &grid, &DatabaseOptions::default().with_method(method), &|_, _| {});
    let (lattice, panel) = (build(Method::VortexLattice).unwrap(), build(Method::Panel).unwrap());
    let value = |tables: &morph_dynamics_core::table::CoefficientTables, load, variable, node: usize| {
        tables.values(&Coefficient::of(load, variable)).unwrap()[node]
    };
    let nodes: Vec<Vec<f64>> = grid.node_states().iter().map(|s| s.values().to_vec()).collect();
    let clp = |tables, node| value(tables, Load::Roll, Variable::RollRate, node);
    let (flat, flat_strip) = (clp(&lattice, 0), strip_roll_damping(&definition, &nodes[0]));
    let mut last = f64::INFINITY;
    for (k, node) in nodes.iter().enumerate() {
        let (ratio, strip) = (clp(&lattice, k) / flat, strip_roll_damping(&definition, node) / flat_strip);
        assert!(
            ratio < last && (ratio - strip).abs() < 0.05,
            "fold {:.3}: Cl_p ratio {ratio}, strip theory {strip}",
            node[0]
        );
        last = ratio;
        for (load, variable) in
            [(Load::Lift, Variable::Alpha), (Load::Roll, Variable::RollRate), (Load::Lift, Variable::PitchRate)]
        {
            let (v, p) = (value(&lattice, load, variable, k), value(&panel, load, variable, k));
            assert!((p / v - 1.0).abs() < 0.10, "fold {:.3}: {load:?}/{variable:?}: lattice {v}, panel {p}", node[0]);
        }
    }
}

/// A rectangular wing of span 4 and unit chord, 12 % thick, folded about a streamwise hinge at
/// `at` of each half by `angle`, with `dihedral` (projected-span) on the whole half, as an aircraft
/// file builds it, for the lattice (`chordwise` × `spanwise` per half) or the panel method
/// (three times that chordwise, twice spanwise).
fn folded(at: f64, angle: f64, dihedral: f64, chordwise: usize, spanwise: usize) -> (f64, f64, f64, f64) {
    use morph_geometry::definition::{FoldDefinition, SurfaceDefinition, Value};
    use morph_geometry::{Lattice, MorphParameters};
    let mut surface =
        SurfaceDefinition::wing("wing", MorphParameters { dihedral, ..MorphParameters::rectangular(4.0, 1.0, 0.12) });
    surface.fold = Some(FoldDefinition { at, hinge: None, angle: Value::Fixed(angle) });
    let wing = surface.build(&[], &[]).unwrap();
    let reference = Reference { area: 4.0, chord: 1.0, span: 4.0, point: Vector3::new(0.25, 0.0, 0.0) };
    let flow = FlowCondition::new(1.0, 0.05);
    let lattice = morph_panel::VortexLattice::new(
        Lattice::new(&[SurfaceDefinition::panelled(wing.clone(), chordwise, spanwise)]).unwrap(),
        reference,
        morph_panel::VlmOptions::default(),
    )
    .unwrap();
    let (_, l) = lattice.derivatives(&flow).unwrap();
    let mesh = SurfaceMesh::closed(&[SurfaceDefinition::panelled(wing, 3 * chordwise, 2 * spanwise)], 80.0).unwrap();
    let (_, p) = PanelMethod::new(mesh, reference, PanelOptions::default()).unwrap().derivatives(&flow).unwrap();
    (l.alpha.lift, p.alpha.lift, l.roll_rate.roll, p.roll_rate.roll)
}

/// Folding the outer 40 % of each half every degree from 0 to 60°: the panel method's C_Lα and
/// Cl_p are smooth in the angle (second difference within 0.5 % of the value) and above the
/// lattice's by the thickness effect: C_Lα by 8–10 % (within 12 %), Cl_p by 9 % flat rising to
/// 16 % at 40–50° of fold (within 18 %).
#[test]
fn a_fold_is_smooth_every_degree_and_near_the_lattice() {
    let sweep: Vec<_> = (0..=60).map(|d| folded(0.6, f64::from(d).to_radians(), 0.0, 6, 12)).collect();
    for (k, w) in sweep.windows(3).enumerate() {
        for (name, pick) in [("C_Lα", 1), ("Cl_p", 3)] {
            let v = |x: &(f64, f64, f64, f64)| [x.0, x.1, x.2, x.3][pick];
            let curvature = (v(&w[0]) - 2.0 * v(&w[1]) + v(&w[2])).abs() / v(&w[1]).abs();
            assert!(curvature < 5e-3, "fold {}°: {name} second difference {curvature}", k + 1);
        }
    }
    for (d, (cl, cp, rl, rp)) in sweep.iter().enumerate() {
        assert!((1.0..1.12).contains(&(cp / cl)) && (1.0..1.18).contains(&(rp / rl)), "fold {d}°: {cl} {cp} {rl} {rp}");
    }
}

/// A gull wing (each half raised 15° and its outer 60 % folded back down to level) converges to
/// the lattice within the thickness effect: the panel method's C_Lα and Cl_p over the lattice's
/// fall as both meshes double (1.13 to 1.06 and 1.14 to 1.05), to within 8 %; and a tip folded to 90° is a winglet:
/// the wing lifts like its inner part with an end plate (C_Lα between that of the inner 60 % alone
/// and 1.3 times it), not like the whole span.
#[test]
fn a_gull_wing_converges_to_the_lattice_and_a_folded_tip_is_a_winglet() {
    let gull = |n: usize| folded(0.4, -15f64.to_radians(), 15f64.to_radians(), 4 * n, 8 * n);
    let (coarse, fine) = (gull(1), gull(2));
    // Measured: 1.132 and 1.136 on the coarse meshes, 1.065 and 1.052 on the fine.
    assert!(coarse.1 / coarse.0 > fine.1 / fine.0 && coarse.3 / coarse.2 > fine.3 / fine.2);
    for ratio in [fine.1 / fine.0, fine.3 / fine.2] {
        assert!((1.0..1.08).contains(&ratio), "panel over lattice {ratio}");
    }
    let winglet = folded(0.6, std::f64::consts::FRAC_PI_2, 0.0, 4, 8).1;
    let whole = folded(0.6, 0.0, 0.0, 4, 8).1;
    // The inner 60 % alone: a wing of span 2.4 on the same reference area.
    let inner = {
        use morph_geometry::definition::SurfaceDefinition;
        use morph_geometry::MorphParameters;
        let wing =
            SurfaceDefinition::wing("wing", MorphParameters::rectangular(2.4, 1.0, 0.12)).build(&[], &[]).unwrap();
        let mesh = SurfaceMesh::closed(&[SurfaceDefinition::panelled(wing, 12, 10)], 80.0).unwrap();
        let reference = Reference { area: 4.0, chord: 1.0, span: 4.0, point: Vector3::new(0.25, 0.0, 0.0) };
        PanelMethod::new(mesh, reference, PanelOptions::default())
            .unwrap()
            .derivatives(&FlowCondition::new(1.0, 0.05))
            .unwrap()
            .1
            .alpha
            .lift
    };
    assert!(
        winglet > inner && winglet < 1.3 * inner && winglet < 0.9 * whole,
        "winglet {winglet}, inner {inner}, whole {whole}"
    );
}
