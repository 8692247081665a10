//! Recomputes the workspace's quantitative validations and prints them as the Markdown rows of
//! `docs/validation.md` (quantity, reference, ours, error), on the tests' own cases (the same
//! lattices, placements and options). CI compares every row with the docs (`.ci/check_rows.py`):
//! a number that moves fails it until the docs say the new one.
//!
//! ```text
//! cargo run --release --example validation_report
//! ```

use morph_dynamics::control::longitudinal::DimensionalDerivatives;
use morph_dynamics::control::modes::{modes, ModeKind};
use morph_dynamics::control::trim::{trim, TrimBounds, TrimTarget};
use morph_dynamics::dynamics::builtin;
use morph_dynamics::dynamics::morph::MorphState;
use morph_dynamics::dynamics::morph::Morphing;
use morph_dynamics::geometry::{
    read_avl_print, Airfoil, AvlGeometry, Lattice, Layout, LiftingSurface, MorphParameters, Naca4, Reference, Section,
    Spacing, Spanwise, SurfaceMesh, TrailingEdge, VortexPlacement, Wing,
};
use morph_dynamics::nalgebra::Vector3;
use morph_dynamics::panel::panel_influence::PanelFrame;
use morph_dynamics::panel::source_doublet::{PanelMethod, PanelOptions};
use morph_dynamics::panel::{avl_quantities, FlowCondition, VlmOptions, VortexLattice};
use std::error::Error;
use std::f64::consts::PI;

/// The default aircraft's cruise: 60 ft/s at 200 ft.
static CRUISE: std::sync::LazyLock<morph_dynamics::geometry::definition::CruiseDefinition> =
    std::sync::LazyLock::new(|| builtin::definition().cruise);

mod common;

type Result<T> = std::result::Result<T, Box<dyn Error>>;

fn row(quantity: &str, reference: &str, ours: String, error: String) {
    println!("| {quantity} | {reference} | {ours} | {error} |");
}

fn flat_wing(
    aspect: f64,
    sweep: f64,
    nc: usize,
    ns: usize,
    spacing: Spacing,
    placement: VortexPlacement,
) -> Result<VortexLattice> {
    let p = MorphParameters { sweep, ..MorphParameters::rectangular(aspect, 1.0, 0.12) };
    let mut s = LiftingSurface::new(p.wing("wing")?, nc, ns, spacing);
    s.chord_spacing = if nc == 1 { Spacing::Uniform } else { Spacing::Cosine };
    let reference = Reference { area: aspect, chord: 1.0, span: aspect, point: Vector3::zeros() };
    // The tests' lattice: the default options in either placement.
    Ok(VortexLattice::new(Lattice::with_placement(&[s], placement)?, reference, VlmOptions::default())?)
}

fn main() -> Result<()> {
    println!("| quantity | reference | ours | error |\n|---|---|---|---|");
    // Geometry.
    let naca = Naca4::parse("0012")?.with_trailing_edge(TrailingEdge::Open);
    row(
        "NACA 0012 half-thickness at x = 0.3",
        "0.06002 (closed form)",
        format!("{:.6}", naca.half_thickness(0.3)),
        format!("{:.1e}", (naca.half_thickness(0.3) - 0.06002).abs()),
    );
    let t = 0.12;
    let exact = 20.0 * t * (0.2969 * 2.0 / 3.0 - 0.126 / 2.0 - 0.3516 / 3.0 + 0.2843 / 4.0 - 0.1036 / 5.0);
    let volumes: Vec<f64> = [8, 16, 32]
        .iter()
        .map(|&n| {
            let p = MorphParameters::rectangular(2.0, 1.0, t);
            SurfaceMesh::closed(&[LiftingSurface::new(p.wing("w").unwrap(), n, 4, Spacing::Cosine)], 10.0)
                .unwrap()
                .volume()
        })
        .collect();
    let errors: Vec<f64> = volumes.iter().map(|v| (v / exact - 1.0).abs()).collect();
    row(
        "closed-mesh volume of a NACA 0012 wing, 8/16/32 panels per side",
        &format!("{exact:.6} m³ (section-area integral)"),
        format!("{:.6}", volumes[2]),
        format!(
            "{:.1e} / {:.1e} / {:.1e} (order {:.2})",
            errors[0],
            errors[1],
            errors[2],
            (errors[1] / errors[2]).log2()
        ),
    );
    // Bertin & Smith Example 7.2.
    let m = flat_wing(5.0, 45f64.to_radians(), 1, 4, Spacing::Uniform, VortexPlacement::Avl)?;
    let (speed, alpha) = (10.0, 1f64.to_radians());
    let s = m.solve(&FlowCondition::new(speed, alpha))?;
    row(
        "Bertin & Smith Ex. 7.2: C_Lα, AR 5, Λ = 45°, 1 × 4 horseshoes",
        "3.443 /rad",
        format!("{:.4}", s.trefftz.lift / alpha),
        format!("{:.2} %", 100.0 * (s.trefftz.lift / alpha / 3.443 - 1.0)),
    );
    let g: Vec<f64> = s.gamma[..4].iter().map(|g| g / (4.0 * PI * 5.0 * speed * alpha)).collect();
    let published = [0.0273, 0.0287, 0.0286, 0.0250];
    let worst = g.iter().zip(published).map(|(g, p)| (g - p).abs()).fold(0.0, f64::max);
    row(
        "Bertin & Smith Ex. 7.2: Γ/(4πbU∞α), root to tip",
        "0.0273, 0.0287, 0.0286, 0.0250",
        g.iter().map(|g| format!("{g:.5}")).collect::<Vec<_>>().join(", "),
        format!("{worst:.1e} at most"),
    );
    // Rectangular wings, in both placements.
    for (placement, label) in [(VortexPlacement::MeanSurface, "mean surface"), (VortexPlacement::Avl, "AVL placement")]
    {
        for aspect in [3.5, 5.0, 10.0] {
            let slopes: Vec<f64> = [(2, 8), (4, 16), (8, 32)]
                .iter()
                .map(|&(nc, ns)| {
                    flat_wing(aspect, 0.0, nc, ns, Spacing::Cosine, placement)
                        .unwrap()
                        .derivatives(&FlowCondition::new(10.0, 0.05))
                        .unwrap()
                        .1
                        .alpha
                        .lift
                })
                .collect();
            let h = 2.0 * PI * aspect / (2.0 + (aspect * aspect + 4.0).sqrt());
            let order = ((slopes[0] - slopes[1]) / (slopes[1] - slopes[2])).log2();
            row(
                &format!("rectangular flat wing AR {aspect}, {label}: C_Lα, 2×8 / 4×16 / 8×32 per half"),
                &format!("Helmbold {h:.4} (upper bound)"),
                format!("{:.4} / {:.4} / {:.4}", slopes[0], slopes[1], slopes[2]),
                format!("{:.1} % below; observed order {order:.2}", 100.0 * (1.0 - slopes[2] / h)),
            );
        }
    }
    // Elliptic wing.
    for n in [25u32, 50, 100] {
        let (semispan, root) = (4.0, 1.0);
        let sections: Vec<Section> = (0..=n)
            .map(|k| {
                let y = semispan * (PI / 2.0 * f64::from(k) / f64::from(n)).sin();
                let c = (root * (1.0 - (y / semispan).powi(2)).max(0.0).sqrt()).max(1e-3 * root);
                Section::new(Vector3::new(0.25 * (root - c), y, 0.0), c, 0.0, Airfoil::default()).unwrap()
            })
            .collect();
        let wing = Wing::new("ellipse", sections, Layout::Mirrored)?;
        let area = wing.area();
        let mut surface = LiftingSurface::new(wing, 2, 0, Spacing::Uniform);
        surface.spanwise = Spanwise::PerSegment(vec![(1, Spacing::Uniform); n as usize]);
        let reference = Reference { area, chord: root, span: 2.0 * semispan, point: Vector3::zeros() };
        for (placement, label) in
            [(VortexPlacement::MeanSurface, "mean surface"), (VortexPlacement::Avl, "AVL placement")]
        {
            let lattice = Lattice::with_placement(std::slice::from_ref(&surface), placement)?;
            let s = VortexLattice::new(lattice, reference, VlmOptions::default())?
                .solve(&FlowCondition::new(10.0, 0.08))?;
            row(
                &format!("elliptic wing, {n} strips per half, {label}: span efficiency"),
                "1 (elliptic loading)",
                format!(
                    "{:.4} (near-field C_D/C_D,ff = {:.4})",
                    s.span_efficiency,
                    s.total.coefficients.drag / s.trefftz.drag
                ),
                format!("{:.2} %", 100.0 * (s.span_efficiency - 1.0)),
            );
        }
    }
    // Source–doublet panel method.
    let square = PanelFrame::new(
        &[
            Vector3::new(-0.5, -0.5, 0.0),
            Vector3::new(0.5, -0.5, 0.0),
            Vector3::new(0.5, 0.5, 0.0),
            Vector3::new(-0.5, 0.5, 0.0),
        ],
        Vector3::zeros(),
        Vector3::z(),
        1.0,
    );
    let (source, doublet) = square.potentials(&Vector3::new(0.0, 0.0, 1.0), f64::INFINITY).ok_or("on an edge")?;
    row(
        "unit square panel at (0, 0, 1): source potential",
        "−0.0738955 (Katz & Plotkin, Program 12)",
        format!("{source:.7}"),
        format!("{:.1e}", (source + 0.0738955).abs()),
    );
    row(
        "unit square panel at (0, 0, 1): doublet potential",
        "−0.0640943 (same; same sign convention)",
        format!("{doublet:.7}"),
        format!("{:.1e}", (doublet + 0.0640943).abs()),
    );
    for (rings, sectors) in [(8, 16), (16, 32), (32, 64)] {
        let mesh = SurfaceMesh::sphere(1.0, rings, sectors)?;
        let model = PanelMethod::new(
            mesh,
            Reference { area: PI, chord: 2.0, span: 2.0, point: Vector3::zeros() },
            PanelOptions::default(),
        )?;
        let s = model.solve(&FlowCondition::new(1.0, PI / 2.0))?;
        let error = common::sphere_cp_error(&model, &s.cp);
        row(
            &format!("sphere, {} panels: max |ΔC_p|", model.len()),
            "1 − (9/4) sin²θ (potential flow)",
            format!("{error:.4}"),
            "—".into(),
        );
    }
    for (nc, ns) in [(10, 9), (20, 18), (30, 26)] {
        let p = MorphParameters::rectangular(10.0, 1.0, 0.12);
        let mesh = SurfaceMesh::closed(&[LiftingSurface::new(p.wing("wing")?, nc, ns, Spacing::Cosine)], 100.0)?;
        let model = PanelMethod::new(
            mesh,
            Reference { area: 10.0, chord: 1.0, span: 10.0, point: Vector3::new(0.25, 0.0, 0.0) },
            PanelOptions::default(),
        )?;
        let s = model.solve(&FlowCondition::new(10.0, 5f64.to_radians()))?;
        row(
            &format!("AR 10 rectangular wing, NACA 0012, α = 5°, {} panels: C_L (far field / pressure)", model.len()),
            "0.4486 (Katz & Plotkin's thin-wing lattice)",
            format!("{:.4} / {:.4}", s.trefftz.lift, s.total.coefficients.lift),
            format!("{:+.2} %", 100.0 * (s.trefftz.lift / 0.4486 - 1.0)),
        );
    }
    for (label, m) in [("NACA 0012", 0.0), ("NACA 2412", 0.02)] {
        let p = MorphParameters { camber: m, ..MorphParameters::rectangular(5.0, 1.0, 0.12) };
        let mesh = SurfaceMesh::closed(&[LiftingSurface::new(p.wing("wing")?, 12, 8, Spacing::Cosine)], 50.0)?;
        let model = PanelMethod::new(
            mesh,
            Reference { area: 5.0, chord: 1.0, span: 5.0, point: Vector3::new(0.25, 0.0, 0.0) },
            PanelOptions::default(),
        )?;
        let (s, d) = model.derivatives(&FlowCondition::new(10.0, 0.0))?;
        row(
            &format!("{label} wing, AR 5, α = 0: C_L and zero-lift angle"),
            "0 / 0° (symmetric); > 0 / −2.1° thin-airfoil (2412)",
            format!(
                "{:.4} / {:.2}°",
                s.total.coefficients.lift,
                (-s.total.coefficients.lift / d.alpha.lift).to_degrees()
            ),
            "—".into(),
        );
    }
    // Navion.
    let d = DimensionalDerivatives::navion();
    let modes_navion = modes(&d.a_matrix())?;
    for (kind, published) in [(ModeKind::ShortPeriod, "−2.51 ± 2.59i"), (ModeKind::Phugoid, "−0.017 ± 0.213i")] {
        let e = modes_navion.iter().find(|m| m.kind == kind).map(|m| m.eigenvalue).unwrap_or_default();
        row(
            &format!("Nelson Ex. 4.2 (Navion): {kind:?} root"),
            published,
            format!("{:.4} ± {:.4}i", e.re, e.im),
            "derivatives rounded in the book".into(),
        );
    }
    // Trims.
    let mut worst: f64 = 0.0;
    for (sweep, span) in [(0.0, 0.0), (0.0, 1.0), (30.0, 0.0), (30.0, 1.0)] {
        let a = builtin::aircraft(Morphing::fixed(MorphState::from([f64::to_radians(sweep), span]))?)?;
        let t = trim(
            &a,
            &TrimTarget { airspeed: CRUISE.speed, altitude: CRUISE.altitude, flight_path_angle: 0.0, time: 0.0 },
            &TrimBounds::default(),
        )?;
        worst = t.residuals.iter().fold(worst, |w, r| w.max(r.abs()));
    }
    row(
        "thesis MAV trims, four end configurations: largest residual",
        "< 1e-10 required",
        // The residual itself is rounding (a few 1e-15, machine-dependent): its bound is the result.
        if worst < 1e-12 { "< 1e-12".into() } else { format!("{worst:.1e}") },
        "—".into(),
    );
    avl_tables()?;
    avl_samples()
}

/// The vortex lattice beside AVL 3.32's own prints of the public files in
/// `crates/panel/tests/data/avl` (every quantity of each print), as further Markdown tables.
fn avl_tables() -> Result<()> {
    let folder = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/panel/tests/data/avl");
    // Compared, within 0.5 %, within 1 %, and the rest below 10⁻³ within 5·10⁻⁵.
    let mut counts = [0usize; 4];
    for (file, alpha) in
        [("dihedral_4412", 0.0), ("dihedral_4412", 4.0), ("wing_tail_elevator", 0.0), ("wing_tail_elevator", 4.0)]
    {
        let geometry = AvlGeometry::read(&folder.join(format!("{file}.avl")))?;
        let text = std::fs::read_to_string(folder.join(format!("{file}_alpha{alpha}_beta2.txt")))?;
        let (avl, _) = read_avl_print(&text);
        let model = VortexLattice::new(geometry.lattice()?, geometry.reference, VlmOptions::avl())?;
        let flow = FlowCondition { beta: 2f64.to_radians(), ..FlowCondition::new(1.0, f64::to_radians(alpha)) };
        let (s, d) = model.derivatives(&flow)?;
        println!(
            "\n`{file}.avl`, α = {alpha}°, β = 2° ({} vortices; controls per degree, as AVL prints them)\n",
            model.len()
        );
        println!("| quantity | AVL | ours | difference |\n|---|---|---|---|");
        // These files have no polar: CDvis is zero in both and not listed.
        for (name, value) in avl_quantities(&s, &d, flow.alpha).into_iter().filter(|(k, _)| k != "CDvis") {
            let Some(&(_, reference)) = avl.iter().find(|(k, _)| *k == name) else { continue };
            let error = (value - reference).abs();
            counts[0] += 1;
            counts[1] += usize::from(error <= 0.005 * reference.abs());
            counts[2] += usize::from(error <= 0.01 * reference.abs());
            counts[3] += usize::from(error > 0.01 * reference.abs() && reference.abs() < 1e-3 && error <= 5e-5);
            let difference = if reference.abs() < 0.4 {
                format!("{:+.1e}", value - reference)
            } else {
                format!("{:+.2} %", 100.0 * (value / reference - 1.0))
            };
            println!("| {name} | {reference} | {value:.6} | {difference} |");
        }
    }
    println!(
        "\n| the four prints | compared | within 0.5 % | within 1 % | the rest below 10⁻³, within 5·10⁻⁵ |\n|---|---|---|---|---|\n| all | {} | {} | {} | {} |",
        counts[0], counts[1], counts[2], counts[3]
    );
    Ok(())
}

/// AVL's 30 sample files: per file, the quantities AVL prints at α = 3°, β = 2° and α = 6°,
/// β = −4° (the half models at β = 0) that the lattice gives within 1 % (0.002 below 0.2), and
/// what of AVL's model the file uses; then AVL's prints at other Mach numbers
/// (`crates/panel/tests/avl_samples.rs` holds the same counts).
fn avl_samples() -> Result<()> {
    let folder = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/panel/tests/data/avl_samples");
    let mut names: Vec<String> = std::fs::read_dir(&folder)?
        .filter_map(|e| e.ok()?.file_name().to_str()?.strip_suffix(".avl").map(str::to_string))
        .collect();
    names.sort();
    let agreement = |geometry: &AvlGeometry, prints: &[String]| -> Result<morph_dynamics::panel::Agreement> {
        let mut a = morph_dynamics::panel::Agreement::default();
        for print in prints {
            a.add(morph_dynamics::panel::against_avl_print(geometry, &std::fs::read_to_string(folder.join(print))?)?);
        }
        Ok(a)
    };
    println!("\n| sample file | within 1 % or 0.002 | compared | uses |\n|---|---|---|---|");
    let (mut within, mut compared) = (0, 0);
    for name in names {
        let geometry = AvlGeometry::read(&folder.join(format!("{name}.avl")))?;
        let mut uses: Vec<String> = Vec::new();
        if !geometry.bodies.is_empty() {
            uses.push("BODY".into());
        }
        if geometry.surface_options.iter().any(|o| o.cdcl.iter().any(Option::is_some)) {
            uses.push("CDCL".into());
        }
        if geometry.y_symmetric {
            uses.push("IYsym = 1 (longitudinal, β = 0)".into());
        }
        if geometry.surfaces.is_empty() {
            uses.push("a body alone".into());
        }
        let conditions: [(f64, f64); 2] =
            if geometry.y_symmetric { [(3.0, 0.0), (6.0, 0.0)] } else { [(3.0, 2.0), (6.0, -4.0)] };
        let prints: Vec<String> = conditions.iter().map(|(a, b)| format!("{name}_alpha{a}_beta{b}.txt")).collect();
        let a = agreement(&geometry, &prints)?;
        within += a.within;
        compared += a.compared;
        let uses = if uses.is_empty() { "—".to_string() } else { uses.join(", ") };
        println!("| {name} | {} | {} | {uses} |", a.within, a.compared);
    }
    println!("| all | {within} ({:.1} %) | {compared} | |", 100.0 * within as f64 / compared as f64);
    println!("\n| sample file at Mach | within 1 % or 0.002 | compared |\n|---|---|---|");
    for (name, mach) in [("b737", "0.3"), ("b737", "0.6"), ("square", "0.5")] {
        let geometry = AvlGeometry::read(&folder.join(format!("{name}.avl")))?;
        let prints: Vec<String> =
            ["alpha3_beta2", "alpha6_beta-4"].iter().map(|c| format!("{name}_mach{mach}_{c}.txt")).collect();
        let a = agreement(&geometry, &prints)?;
        println!("| {name} at {mach} | {} | {} |", a.within, a.compared);
    }
    Ok(())
}
