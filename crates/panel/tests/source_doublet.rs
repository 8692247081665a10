//! Validation of the source–doublet panel method.

use approx::assert_relative_eq;
use morph_geometry::{LiftingSurface, MorphParameters, Reference, Spacing, SurfaceMesh};
use morph_panel::source_doublet::{PanelMethod, PanelOptions};
use morph_panel::{FlowCondition, PanelError};
use nalgebra::Vector3;

fn sphere_error(rings: usize, sectors: usize) -> (usize, f64) {
    let mesh = SurfaceMesh::sphere(1.0, rings, sectors).unwrap();
    let reference = Reference { area: std::f64::consts::PI, chord: 2.0, span: 2.0, point: Vector3::zeros() };
    let model = PanelMethod::new(mesh, reference, PanelOptions::default()).unwrap();
    // The freestream along the mesh's polar axis (α = 90°): the poles, where the latitude-longitude
    // grid degenerates, sit at the stagnation points.
    let s = model.solve(&FlowCondition::new(10.0, std::f64::consts::FRAC_PI_2)).unwrap();
    let error = model
        .mesh()
        .panels
        .iter()
        .zip(&s.cp)
        .map(|(p, cp)| {
            let sin2 = p.centroid.normalize().cross(&Vector3::z()).norm_squared();
            (cp - (1.0 - 2.25 * sin2)).abs()
        })
        .fold(0.0, f64::max);
    (model.len(), error)
}

/// A sphere in uniform flow: C_p = 1 − (9/4) sin²θ (potential flow), within 1 % of the dynamic
/// pressure at about 2000 panels, converging at second order (128, 512, 2048 panels:
/// 0.053, 0.013, 0.0036).
#[test]
fn sphere_pressure() {
    let (n, error) = sphere_error(32, 64);
    assert!(n > 1900 && error < 0.01, "{n} panels: max |ΔCp| = {error}");
    let coarse = sphere_error(8, 16).1;
    let medium = sphere_error(16, 32).1;
    let order = (coarse / medium).log2().min((medium / error).log2()) / 1.0;
    assert!(order > 1.5, "{coarse} {medium} {error}: order {order}");
}

fn wing(section: (f64, f64, f64), nc: usize, ns: usize) -> PanelMethod {
    let (thickness, camber, camber_position) = section;
    let p = MorphParameters { camber, camber_position, ..MorphParameters::rectangular(5.0, 1.0, thickness) };
    let surface = LiftingSurface::new(p.wing("wing").unwrap(), nc, ns, Spacing::Cosine);
    let mesh = SurfaceMesh::closed(&[surface], 50.0).unwrap();
    PanelMethod::new(
        mesh,
        Reference { area: 5.0, chord: 1.0, span: 5.0, point: Vector3::new(0.25, 0.0, 0.0) },
        PanelOptions::default(),
    )
    .unwrap()
}

/// The slides' result: a symmetric section at α = 0 lifts nothing, a cambered one lifts.
#[test]
fn symmetric_and_cambered_sections() {
    let flow = FlowCondition::new(10.0, 0.0);
    let symmetric = wing((0.12, 0.0, 0.4), 12, 8).solve(&flow).unwrap();
    assert!(symmetric.total.coefficients.lift.abs() < 1e-8, "{}", symmetric.total.coefficients.lift);
    assert!(symmetric.trefftz.lift.abs() < 1e-8);
    let cambered = wing((0.12, 0.02, 0.4), 12, 8);
    let c = cambered.solve(&flow).unwrap();
    assert!(c.total.coefficients.lift > 0.05, "{}", c.total.coefficients.lift);
    // Consistent with the section's zero-lift angle (thin-airfoil theory: −2.1° for a 2412).
    let (_, d) = cambered.derivatives(&flow).unwrap();
    let zero_lift = -c.total.coefficients.lift / d.alpha.lift;
    assert!((zero_lift.to_degrees() + 2.1).abs() < 0.5, "zero-lift angle {}°", zero_lift.to_degrees());
}

/// For a thin section the far-field lift slope is the vortex lattice's on the same planform raised
/// by the section's thickness as potential flow raises a 2-D section's (within 1 %), and it rises
/// further with thickness.
#[test]
fn lift_slope_near_the_vortex_lattice_and_rising_with_thickness() {
    let alpha = 0.05;
    let flow = FlowCondition::new(10.0, alpha);
    let slope = |t: f64| wing((t, 0.0, 0.4), 12, 10).solve(&flow).unwrap().trefftz.lift / alpha;
    let (thin, thick) = (slope(0.04), slope(0.12));
    let p = MorphParameters::rectangular(5.0, 1.0, 0.0);
    let lattice =
        morph_geometry::Lattice::new(&[LiftingSurface::new(p.wing("w").unwrap(), 12, 10, Spacing::Cosine)]).unwrap();
    let reference = Reference { area: 5.0, chord: 1.0, span: 5.0, point: Vector3::zeros() };
    let vlm = morph_panel::VortexLattice::new(lattice, reference, Default::default())
        .unwrap()
        .derivatives(&flow)
        .unwrap()
        .1
        .alpha
        .lift;
    // Potential flow about a section of thickness t lifts 2π(1 + 0.77 t) per radian (Joukowski
    // sections); 4 % puts the thin wing 3.1 % above the lattice, measured 3.6 %.
    assert_relative_eq!(thin / vlm, 1.0 + 0.77 * 0.04, max_relative = 0.01);
    assert!(thick > thin, "{thick} vs {thin}");
}

/// Katz & Plotkin's rectangular wing of aspect ratio 10 at α = 5° (their thin-wing lattice result
/// C_L = 0.4486): with NACA 0012 sections the far-field lift is 0.443, 0.450 and 0.452 on 380, 1480
/// and 3180 panels, within 1 % of it and converging to a value about 1 % above, as 12 % thickness
/// raises the lift slope.
#[test]
fn katz_plotkin_aspect_ratio_ten() {
    let lift = |nc: usize, ns: usize| {
        let p = MorphParameters::rectangular(10.0, 1.0, 0.12);
        let mesh = SurfaceMesh::closed(&[LiftingSurface::new(p.wing("wing").unwrap(), nc, ns, Spacing::Cosine)], 100.0)
            .unwrap();
        let reference = Reference { area: 10.0, chord: 1.0, span: 10.0, point: Vector3::new(0.25, 0.0, 0.0) };
        PanelMethod::new(mesh, reference, PanelOptions::default())
            .unwrap()
            .solve(&FlowCondition::new(10.0, 5f64.to_radians()))
            .unwrap()
            .trefftz
            .lift
    };
    let (coarse, fine) = (lift(10, 9), lift(20, 18));
    assert_relative_eq!(fine, 0.4486, max_relative = 0.01);
    assert!((fine - 0.4486).abs() < (coarse - 0.4486).abs(), "{coarse} {fine}");
}

#[test]
fn open_meshes_are_rejected() {
    let mut mesh = SurfaceMesh::sphere(1.0, 6, 8).unwrap();
    mesh.panels.pop();
    let reference = Reference { area: 1.0, chord: 1.0, span: 1.0, point: Vector3::zeros() };
    assert!(matches!(PanelMethod::new(mesh, reference, PanelOptions::default()), Err(PanelError::OpenMesh)));
}

/// The symmetric/antisymmetric split of a mirrored mesh equals the whole solve, in a flow that is
/// not symmetric (sideslip and rates).
#[test]
fn symmetric_split_equals_full_solve() {
    let p = MorphParameters {
        thickness: 0.12,
        camber: 0.02,
        span: 3.0,
        root_chord: 1.0,
        tip_chord: 0.6,
        sweep: 0.2,
        dihedral: 0.1,
        ..Default::default()
    };
    let mesh =
        SurfaceMesh::closed(&[LiftingSurface::new(p.wing("wing").unwrap(), 8, 6, Spacing::Cosine)], 30.0).unwrap();
    let reference = Reference { area: 2.4, chord: 0.8, span: 3.0, point: Vector3::new(0.3, 0.0, 0.0) };
    let split = PanelMethod::new(mesh.clone(), reference, PanelOptions::default()).unwrap();
    let full = PanelMethod::new(mesh, reference, PanelOptions::default().with_symmetry(false)).unwrap();
    assert!(split.uses_symmetry() && !full.uses_symmetry());
    let flow = FlowCondition { beta: 0.05, rates: Vector3::new(0.3, -0.1, 0.2), ..FlowCondition::new(10.0, 0.06) };
    let (a, b) = (split.solve(&flow).unwrap(), full.solve(&flow).unwrap());
    for (x, y) in a.doublets.iter().zip(&b.doublets) {
        assert_relative_eq!(x, y, epsilon = 1e-10, max_relative = 1e-8);
    }
    assert_relative_eq!(a.total.coefficients.roll, b.total.coefficients.roll, epsilon = 1e-10, max_relative = 1e-8);
    assert!(a.total.coefficients.roll.abs() > 1e-4, "the flow is not symmetric");
}

/// A coarse closed mesh is reported with its counts; a fine one is not.
#[test]
fn coarse_meshes_are_reported() {
    let coarse = wing((0.12, 0.0, 0.0), 6, 3).resolution_warnings();
    assert!(coarse.iter().any(|w| w.what == "panels per side around the section" && w.found == 6), "{coarse:?}");
    assert!(coarse.iter().any(|w| w.what == "strips across the surface"), "{coarse:?}");
    assert!(wing((0.12, 0.0, 0.0), 12, 6).resolution_warnings().is_empty());
}

/// A thin (4 %) rectangular wing of aspect ratio 5 with a full-span flap and an aileron, both
/// hinged at 75 % chord, in the panel method and in the vortex lattice of the same planform.
fn flapped(thickness: f64, nc: usize, hinge: f64) -> (PanelMethod, morph_panel::VortexLattice) {
    use morph_geometry::{Section, SectionControl, Wing};
    let p = MorphParameters::rectangular(5.0, 1.0, thickness);
    let control = |name: &str, duplicate_sign: f64| SectionControl {
        name: name.into(),
        gain: 1.0,
        hinge,
        axis: None,
        duplicate_sign,
    };
    let with_controls = |wing: Wing| {
        let sections: Vec<Section> = wing
            .sections()
            .iter()
            .map(|s| s.clone().with_control(control("flap", 1.0)).with_control(control("aileron", -1.0)))
            .collect();
        Wing::new("wing", sections, morph_geometry::Layout::Mirrored).unwrap()
    };
    let reference = Reference { area: 5.0, chord: 1.0, span: 5.0, point: Vector3::new(0.25, 0.0, 0.0) };
    let thick = LiftingSurface::new(with_controls(p.wing("wing").unwrap()), nc, 12, Spacing::Cosine);
    let panels = PanelMethod::new(SurfaceMesh::closed(&[thick], 50.0).unwrap(), reference, PanelOptions::default());
    let thin = MorphParameters::rectangular(5.0, 1.0, 0.0);
    let flat = LiftingSurface::new(with_controls(thin.wing("wing").unwrap()), nc, 12, Spacing::Cosine);
    let lattice =
        morph_panel::VortexLattice::new(morph_geometry::Lattice::new(&[flat]).unwrap(), reference, Default::default());
    (panels.unwrap(), lattice.unwrap())
}

/// Control derivatives of the panel method against the vortex lattice's (both turn the normals
/// aft of the hinge; reference: the lattice, itself checked against AVL, whose flap effectiveness
/// here, 0.609, is thin-airfoil theory's 2-D value for a 25 % flap, 0.609). On a 12 % section the
/// panel method lifts about 10 % more per radian of α (thickness), and as much more per radian of
/// flap: the effectiveness CL_δ/CL_α agrees within 2 % (0.621 and 0.609), the flap's centre of pressure −Cm_δ/CL_δ
/// within 2 % of the chord (0.226 c against 0.242 c behind the quarter chord; the panels near the
/// hinge are 5 % of the chord), the aileron's Cl_δ/CL_α within 5 % with no lift (an antisymmetric deflection); the
/// lift is linear in the deflection.
#[test]
fn control_derivatives_near_the_vortex_lattice() {
    let (panels, lattice) = flapped(0.12, 16, 0.75);
    let flow = FlowCondition::new(10.0, 0.03);
    let (_, p) = panels.derivatives(&flow).unwrap();
    let (_, v) = lattice.derivatives(&flow).unwrap();
    let of = |d: &morph_panel::StabilityDerivatives, name: &str| d.controls.iter().find(|(n, _)| n == name).unwrap().1;
    let (pf, vf, pa, va) = (of(&p, "flap"), of(&v, "flap"), of(&p, "aileron"), of(&v, "aileron"));
    assert_relative_eq!(pf.lift / p.alpha.lift, vf.lift / v.alpha.lift, max_relative = 0.02);
    assert_relative_eq!(pf.pitch / pf.lift, vf.pitch / vf.lift, epsilon = 0.02);
    assert_relative_eq!(pa.roll / p.alpha.lift, va.roll / v.alpha.lift, max_relative = 0.05);
    assert!(pa.lift.abs() < 1e-6 * pf.lift.abs(), "{}", pa.lift);
    assert_eq!(p.control_trefftz_drag.len(), 2);
    // Linear in the deflection: 3° of flap adds the derivative's lift to 1 %.
    let lift = |delta: f64| {
        let mut f = flow.clone();
        f.controls.insert("flap".into(), delta);
        panels.solve(&f).unwrap().total.coefficients.lift
    };
    let delta = 3f64.to_radians();
    assert_relative_eq!(lift(delta) - lift(0.0), pf.lift * delta, max_relative = 0.01);
    let mut unknown = flow.clone();
    unknown.controls.insert("spoiler".into(), 0.1);
    assert!(matches!(panels.solve(&unknown), Err(PanelError::UnknownControl(_))));
}
