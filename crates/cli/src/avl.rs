//! `morph avl`: runs an AVL geometry file through the vortex-lattice solver, in AVL's placement and with its core
//! and trailing-leg forces (`AvlGeometry::lattice`, `VlmOptions::avl`), and prints one JSON object:
//! the totals `CL`, `CD` (with the file's `CDp`), `CDi`, `CDp`, `CY`, and the stability-axis moments
//! `Cl`, `Cm`, `Cn` (AVL's `Cl'tot`, `Cmtot`, `Cn'tot`); the Trefftz plane's `CDff`, `CLff`, `CYff`
//! and `e`; every derivative AVL prints, named like AVL's (`CLa`, `CYa`, `Cla`, `Cma`, `Cna`,
//! `CLb` … `Cnb`, `CLp` … `Cnr`), rates per AVL's normalised rates; `Xnp`; and for each control
//! `CL_<name>`, `CY_<name>`, `Cl_<name>`, `Cm_<name>`, `Cn_<name>` and `CDff_<name>`, **per radian**.
//! Reference quantities and point come from the file, as AVL uses them.
//! `--method panel` runs the source–doublet panel method instead, on closed meshes built from the
//! sections' `NACA`/`AFILE` shapes (every surface needs a thick section), printing the keys that apply;
//! its controls turn the normals of the panels aft of each hinge, upper and lower. Its `CYp` includes the suction on the wing tips' side faces,
//! which grows with lift and which a lattice of zero thickness does not have.
//!
//! ```text
//! morph avl FILE.avl [--alpha DEG] [--beta DEG] [--method vlm|panel] [--strips]
//! morph avl FILE.avl --run FILE.run [--case N]
//! morph avl FILE.avl --mass FILE.mass --velocity V --modes \
//!     [--apparent-mass | --apparent-mass-as-avl] [--elevator NAME]
//! morph avl FILE.avl --mass FILE.mass --run FILE.run [--case N] --modes \
//!     [--apparent-mass-as-avl]
//! ```
//!
//! `--mach M` sets the Mach number of the Prandtl–Glauert correction (default: the file's; AVL
//! 3.32's own `OPER` starts at 0 whatever the file says). A file's bodies are modelled as AVL models
//! them and reported under `bodies` (each one's share of the loads); its `CDCL` polars give the
//! strips' viscous drag (`CDvis`).
//!
//! With `--modes` it trims level flight (flight-path angle 0) at the airspeed `V`, m/s, with the
//! elevator (the control named by `--elevator`, or the first whose name contains "elev"), using
//! the lattice's quasi-steady loads and the rigid body of the mass file
//! (`panel::flight::avl::avl_aircraft` trimmed and analysed by `control::level::level_flight`), and prints `alpha_deg`, `elevator_deg`, `CL` and `modes`: every
//! eigenvalue of the linear model in 1/s as `{"name", "re", "im"}` (both members of a complex
//! pair), named `short_period`, `phugoid`, `dutch_roll`, `roll`, `spiral`, or `real` and
//! `oscillatory` where no name fits. `--apparent-mass` adds the surfaces' flat-plate apparent mass
//! and inertia (the full matrix about the centre of gravity); `--apparent-mass-as-avl` adds AVL's
//! block-diagonal version of it, as AVL's `MODE` does. The module's documentation says what
//! differs from AVL. With `--run FILE.run [--case N]` instead of `--velocity`, the modes are those
//! about run case N (default 1) as AVL's `MODE` takes it: the case solved and linearised as it
//! stands (its lift need not carry the weight), at its velocity, elevation and bank, with the
//! case's own mass and inertia.
//!
//! A file that cannot be read gives the reason (with its line), and `morph avl` exits with code 2.

use crate::{input, MethodArg, Result};
use clap::Args;
use morph_dynamics::control::level::{level_flight, modes_about};
use morph_dynamics::control::modes::ModeKind;
use morph_dynamics::control::trim::{TrimBounds, TrimTarget};
use morph_dynamics::dynamics::aero::AeroInput;
use morph_dynamics::dynamics::morph::MorphState;
use morph_dynamics::geometry::{parse_run_cases, AvlGeometry, AvlMass, SurfaceMesh};
use morph_dynamics::panel::avl_names::{five, with_avl_profile_drag, with_avl_profile_drag_slope};
use morph_dynamics::panel::avl_run::solve_avl_run_case;
use morph_dynamics::panel::flight::avl::{
    apparent_mass, avl_aircraft, run_case_state, ApparentMass, TRIM_ALPHA, TRIM_ELEVATOR,
};
use morph_dynamics::panel::source_doublet::{PanelMethod, PanelOptions};
use morph_dynamics::panel::{avl_model, FlowCondition, ResolutionWarning, StabilityDerivatives, MAX_MACH};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// `morph avl`'s arguments.
#[derive(Debug, Clone, Args)]
#[command(about = "An AVL geometry file through the vortex lattice or the panel method: one JSON object on stdout")]
pub struct AvlArgs {
    /// The AVL geometry file.
    pub file: PathBuf,
    /// Angle of attack, degrees.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, value_name = "DEG")]
    pub alpha: f64,
    /// Sideslip, degrees.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, value_name = "DEG")]
    pub beta: f64,
    /// The solver.
    #[arg(long, value_enum, default_value_t = MethodArg::Vlm)]
    pub method: MethodArg,
    /// Mach number of the Prandtl–Glauert correction (default: the file's).
    #[arg(long, value_name = "M")]
    pub mach: Option<f64>,
    /// Print AVL's strip table (`strips`) too.
    #[arg(long)]
    pub strips: bool,
    /// An AVL run file: its cases solved to their constraints (or, with --modes, the case's modes).
    #[arg(long, value_name = "FILE.run")]
    pub run: Option<PathBuf>,
    /// The run case (1, 2, …; default: every case, or 1 with --modes).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub case: Option<u64>,
    /// An AVL mass file (for --modes).
    #[arg(long, value_name = "FILE.mass")]
    pub mass: Option<PathBuf>,
    /// Airspeed of the level-flight trim, m/s (for --modes).
    #[arg(long, value_name = "V")]
    pub velocity: Option<f64>,
    /// Trim level flight (or take the run case) and print the modes' eigenvalues.
    #[arg(long)]
    pub modes: bool,
    /// Add the surfaces' flat-plate apparent mass and inertia (with --modes).
    #[arg(long, conflicts_with = "apparent_mass_as_avl")]
    pub apparent_mass: bool,
    /// Add AVL's block-diagonal apparent mass, as AVL's MODE does (with --modes).
    #[arg(long)]
    pub apparent_mass_as_avl: bool,
    /// The trim's elevator (default: the first control whose name contains "elev").
    #[arg(long, value_name = "NAME")]
    pub elevator: Option<String>,
}

impl AvlArgs {
    /// The file at α = β = 0 by the vortex lattice, every other option at its default.
    pub fn file(path: impl Into<PathBuf>) -> Self {
        Self {
            file: path.into(),
            alpha: 0.0,
            beta: 0.0,
            method: MethodArg::Vlm,
            mach: None,
            strips: false,
            run: None,
            case: None,
            mass: None,
            velocity: None,
            modes: false,
            apparent_mass: false,
            apparent_mass_as_avl: false,
            elevator: None,
        }
    }

    fn apparent_mass_model(&self) -> Option<ApparentMass> {
        match (self.apparent_mass, self.apparent_mass_as_avl) {
            (true, _) => Some(ApparentMass::FlatPlate),
            (_, true) => Some(ApparentMass::Avl),
            _ => None,
        }
    }
}

/// The case `args` names, as one JSON object (an array of them for a run file's cases): the
/// module's keys, AVL's names.
pub fn case(args: &AvlArgs) -> Result<String> {
    if args.modes && (args.mass.is_none() || (args.velocity.is_none() && args.run.is_none())) {
        return Err("--modes needs --mass FILE.mass and --velocity V (or --run FILE.run [--case N])".into());
    }
    if args.modes && args.method == MethodArg::Panel {
        return Err("--modes runs the vortex lattice only".into());
    }
    for (name, v) in [("--alpha", args.alpha), ("--beta", args.beta)] {
        if !v.is_finite() {
            return Err(format!("{name} {v}: a finite number of degrees").into());
        }
    }
    let (alpha, beta) = (args.alpha.to_radians(), args.beta.to_radians());
    let case = args.case.map(|n| n as usize);
    let mut geometry = AvlGeometry::read(&args.file).map_err(|e| format!("{}: {e}", args.file.display()))?;
    // The case's Mach: `--mach`, else the file's (AVL 3.32's OPER starts at 0 whatever the file says).
    geometry.mach = args.mach.unwrap_or(geometry.mach);
    if !(0.0..=MAX_MACH).contains(&geometry.mach) {
        return Err(format!("Mach {} is outside 0 … {MAX_MACH} (Prandtl–Glauert is subsonic)", geometry.mach).into());
    }
    warn_of_the_file(&args.file, &geometry);
    if geometry.surfaces.is_empty() && (args.method == MethodArg::Panel || args.modes) {
        return Err(format!(
            "{}: a file of bodies alone runs with the vortex lattice's body model only",
            args.file.display()
        )
        .into());
    }
    let start = Instant::now();
    let flow = FlowCondition { beta, ..FlowCondition::new(1.0, alpha) };
    if args.method == MethodArg::Panel {
        return panel(&geometry, &flow, start);
    }
    if let (true, Some(file), Some(run)) = (args.modes, &args.mass, &args.run) {
        return modes_at_run_case(&geometry, file, run, case.unwrap_or(1), args);
    }
    if let Some(run) = &args.run {
        return run_cases(&geometry, run, case);
    }
    if let (true, Some(file), Some(velocity)) = (args.modes, &args.mass, args.velocity) {
        return modes(&geometry, file, velocity, args);
    }
    let model = avl_model(&geometry, geometry.reference, geometry.mach).map_err(input)?;
    warn(&geometry, &model.resolution_warnings());
    let (s, mut d) = model.derivatives(&flow).map_err(input)?;
    with_avl_profile_drag_slope(&mut d, geometry.cdp, flow.beta);
    let solve_ms = start.elapsed().as_secs_f64() * 1e3;
    let c = s.total.coefficients;
    let with = with_avl_profile_drag(c, geometry.cdp, flow.beta);
    let mut fields = named(&[
        ("CL", c.lift),
        ("CD", with.drag),
        ("CDi", c.drag),
        ("CDp", geometry.cdp),
        ("CDff", s.trefftz.drag),
        ("CY", with.side),
        ("Cl", c.roll),
        ("Cm", c.pitch),
        ("Cn", c.yaw),
        ("CLff", s.trefftz.lift),
        ("CYff", s.trefftz.side),
        ("e", s.span_efficiency),
        ("Mach", geometry.mach),
    ]);
    fields.extend(derivative_fields(&d));
    fields.push(("n_vortices".into(), model.len() as f64));
    fields.push(("solve_ms".into(), solve_ms));
    let mut out = json(&fields);
    if !geometry.bodies.is_empty() {
        out.pop();
        out.push_str(&format!(", \"bodies\": {}}}", body_table(&geometry, &s.bodies)));
    }
    if args.strips {
        out.pop();
        out.push_str(&format!(", \"strips\": {}}}", strip_table(&geometry, &s.strips)));
    }
    Ok(out)
}

/// AVL's run cases of `file` (all, or case `only`), each solved to its constraints as AVL's `X`
/// solves it: a JSON array of the converged states with every coefficient.
fn run_cases(geometry: &AvlGeometry, file: &Path, only: Option<usize>) -> Result<String> {
    let text = std::fs::read_to_string(file).map_err(|e| format!("{}: {e}", file.display()))?;
    let cases = parse_run_cases(&text).map_err(|e| format!("{}: {e}", file.display()))?;
    if let Some(n) = only.filter(|n| !cases.iter().any(|c| c.number == *n)) {
        return Err(format!("{}: no run case {n} (the file has {})", file.display(), cases.len()).into());
    }
    let mut out = Vec::new();
    for case in cases.iter().filter(|c| only.is_none_or(|n| c.number == n)) {
        let r = solve_avl_run_case(geometry, case).map_err(input)?;
        let c = r.solution.total.coefficients;
        let cdo = case.parameter("CDo").unwrap_or(geometry.cdp);
        let with = with_avl_profile_drag(c, cdo, r.flow.beta);
        let mut fields = named(&[
            ("case", case.number as f64),
            ("alpha_deg", r.flow.alpha.to_degrees()),
            ("beta_deg", r.flow.beta.to_degrees()),
            ("pb/2V", r.rates[0]),
            ("qc/2V", r.rates[1]),
            ("rb/2V", r.rates[2]),
            ("CL", c.lift),
            ("CD", with.drag),
            ("CDi", c.drag),
            ("CDff", r.solution.trefftz.drag),
            ("CY", with.side),
            ("Cl", c.roll),
            ("Cm", c.pitch),
            ("Cn", c.yaw),
            ("Mach", case.parameter("Mach").unwrap_or(geometry.mach)),
            ("iterations", r.iterations as f64),
        ]);
        for (name, deflection) in &r.flow.controls {
            fields.push((format!("{name}_deg"), deflection.to_degrees()));
        }
        let mut object = json(&fields);
        object.insert_str(1, &format!("\"name\": {:?}, ", case.name));
        out.push(object);
    }
    Ok(format!("[{}]", out.join(", ")))
}

/// Each body's share of the loads (AVL's `FB`): its name, length and volume (the file's lengths),
/// and its CL, CD, CY and stability-axis Cl, Cm, Cn.
fn body_table(geometry: &AvlGeometry, loads: &[morph_dynamics::panel::Loads]) -> String {
    let rows: Vec<String> = geometry
        .bodies
        .iter()
        .zip(loads)
        .map(|(b, l)| {
            let c = l.coefficients;
            let mut fields = named(&[
                ("length", b.length()),
                ("volume", b.volume()),
                ("CL", c.lift),
                ("CD", c.drag),
                ("CY", c.side),
                ("Cl", c.roll),
                ("Cm", c.pitch),
                ("Cn", c.yaw),
            ]);
            fields.insert(0, ("name".into(), f64::NAN));
            json(&fields).replacen("\"name\": null", &format!("\"name\": {:?}", b.name), 1)
        })
        .collect();
    format!("[{}]", rows.join(", "))
}

/// AVL's strip table (its `FS`): each strip's surface, leading-edge y and z, chord and area (in
/// the file's lengths), c·cl, cl, cd and cm about its quarter chord.
fn strip_table(geometry: &AvlGeometry, strips: &[morph_dynamics::panel::StripLoad]) -> String {
    let rows: Vec<String> = strips
        .iter()
        .map(|s| {
            let name = geometry.surfaces.get(s.surface).map_or("?", |g| g.wing.name.as_str());
            let number = |v: f64| if v.is_finite() { format!("{v}") } else { "null".into() };
            format!(
                "{{\"surface\": {name:?}, \"y\": {}, \"z\": {}, \"chord\": {}, \"area\": {}, \"c_cl\": {}, \"cl\": {}, \"cd\": {}, \"cm_c4\": {}}}",
                number(s.position.y),
                number(s.position.z),
                number(s.chord),
                number(s.chord * s.width),
                number(s.ccl),
                number(s.cl),
                number(s.cd),
                number(s.cm)
            )
        })
        .collect();
    format!("[{}]", rows.join(", "))
}

/// The modes about run case `number` of `run` as AVL's `MODE` takes them: the case solved and
/// linearised as it stands, at its velocity, elevation and bank, with its own mass properties.
fn modes_at_run_case(geometry: &AvlGeometry, file: &Path, run: &Path, number: usize, args: &AvlArgs) -> Result<String> {
    let text = std::fs::read_to_string(run).map_err(|e| format!("{}: {e}", run.display()))?;
    let cases = parse_run_cases(&text).map_err(|e| format!("{}: {e}", run.display()))?;
    let case = cases
        .iter()
        .find(|c| c.number == number)
        .ok_or_else(|| format!("{}: no run case {number} (the file has {})", run.display(), cases.len()))?;
    let mass = AvlMass::read(file).map_err(|e| format!("{}: {e}", file.display()))?.as_in_run_case(case);
    let aircraft = avl_aircraft(geometry, &mass, args.elevator.as_deref()).map_err(input)?;
    let (state, controls) = run_case_state(geometry, &aircraft, case).map_err(input)?;
    let added = args.apparent_mass_model().map(|model| apparent_mass(&aircraft.aero, &mass, model));
    let (_, modes) = modes_about(&aircraft, &state, &controls, 0.0, added.as_ref()).map_err(input)?;
    let velocity = state.fixed_rows::<3>(0).norm();
    Ok(format!(
        "{{\"case\": {number}, \"alpha_deg\": {}, \"elevator_deg\": {}, \"elevator\": \"{}\", \"velocity\": {velocity}, \"modes\": [{}]}}",
        state[2].atan2(state[0]).to_degrees(),
        controls.elevator.to_degrees(),
        aircraft.aero.elevator().replace('"', "'"),
        mode_entries(&modes)
    ))
}

/// Each mode's eigenvalues as JSON objects, both members of a complex pair.
fn mode_entries(modes: &[morph_dynamics::control::modes::Mode]) -> String {
    let mut entries = Vec::new();
    for m in modes {
        // The contract names a root at the origin `real` too.
        let name = if m.kind == ModeKind::Neutral { "real" } else { m.kind.name() };
        for z in m.roots() {
            entries.push(format!("{{\"name\": \"{name}\", \"re\": {}, \"im\": {}}}", z.re, z.im));
        }
    }
    entries.join(", ")
}

/// Level-flight trim and modes.
fn modes(geometry: &AvlGeometry, file: &Path, velocity: f64, args: &AvlArgs) -> Result<String> {
    let mass = AvlMass::read(file).map_err(|e| format!("{}: {e}", file.display()))?;
    for line in &mass.ignored_lines {
        eprintln!("morph avl: warning: {}: line {line} ignored (not a setting or a row of numbers)", file.display());
    }
    for (line, warning) in &mass.warnings {
        let at = if *line == 0 { "the totals".to_string() } else { format!("line {line}") };
        eprintln!("morph avl: warning: {}: {at}: {warning}", file.display());
    }
    if !(velocity.is_finite() && velocity > 0.0) {
        return Err(format!("--velocity {velocity}: a finite, positive airspeed in m/s").into());
    }
    let aircraft = avl_aircraft(geometry, &mass, args.elevator.as_deref()).map_err(input)?;
    let mut bounds = TrimBounds::default();
    (bounds.alpha, bounds.elevator) = (TRIM_ALPHA, TRIM_ELEVATOR);
    let target = TrimTarget { airspeed: velocity, altitude: 0.0, flight_path_angle: 0.0, time: 0.0 };
    let added = args.apparent_mass_model().map(|model| apparent_mass(&aircraft.aero, &mass, model));
    let flight = level_flight(&aircraft, &target, &bounds, added.as_ref()).map_err(input)?;
    let t = &flight.trim;
    let input = AeroInput::from_velocity(
        &morph_dynamics::nalgebra::Vector3::new(t.state[0], t.state[1], t.state[2]),
        morph_dynamics::nalgebra::Vector3::zeros(),
        mass.density,
        t.controls,
        MorphState::default(),
    )
    .map_err(input)?;
    let lift_coefficient = aircraft.aero.lift_coefficient(&input).map_err(crate::input)?;
    Ok(format!(
        "{{\"alpha_deg\": {}, \"elevator_deg\": {}, \"CL\": {}, \"elevator\": \"{}\", \"velocity\": {velocity}, \"modes\": [{}]}}",
        flight.trim.alpha.to_degrees(),
        flight.trim.controls.elevator.to_degrees(),
        lift_coefficient,
        aircraft.aero.elevator().replace('"', "'"),
        mode_entries(&flight.modes)
    ))
}

/// The same case by the source–doublet panel method.
fn panel(geometry: &AvlGeometry, flow: &FlowCondition, start: Instant) -> Result<String> {
    if geometry.mach != 0.0 {
        eprintln!("morph avl: warning: the panel method is incompressible: Mach {} is not applied", geometry.mach);
    }
    if !geometry.bodies.is_empty() || geometry.surface_options.iter().any(|o| o.cdcl.iter().any(Option::is_some)) {
        eprintln!("morph avl: warning: the panel method models neither the file's bodies nor its CDCL polars");
    }
    let mesh = SurfaceMesh::closed(&geometry.surfaces, 50.0 * geometry.reference.span)
        .map_err(|e| format!("panel method: {e}"))?;
    let model = PanelMethod::new(mesh, geometry.reference, PanelOptions::default()).map_err(input)?;
    warn(geometry, &model.resolution_warnings());
    let (s, d) = model.derivatives(flow).map_err(input)?;
    let solve_ms = start.elapsed().as_secs_f64() * 1e3;
    let c = s.total.coefficients;
    let aspect = geometry.reference.span.powi(2) / geometry.reference.area;
    let mut fields = named(&[
        ("CL", c.lift),
        ("CLff", s.trefftz.lift),
        ("CD", s.trefftz.drag + geometry.cdp),
        ("CDff", s.trefftz.drag),
        ("CD_pressure", c.drag),
        ("CY", c.side),
        ("Cl", c.roll),
        ("Cm", c.pitch),
        ("Cn", c.yaw),
        ("e", s.trefftz.lift.powi(2) / (std::f64::consts::PI * aspect * s.trefftz.drag)),
    ]);
    fields.extend(derivative_fields(&d));
    fields.push(("n_panels".into(), model.len() as f64));
    fields.push(("solve_ms".into(), solve_ms));
    Ok(json(&fields))
}

/// The stability derivatives (per radian, rates per AVL's normalised rates) and the neutral point,
/// with `CL_`, `Cm_`, `Cl_` and `Cn_` for each control.
fn derivative_fields(d: &StabilityDerivatives) -> Vec<(String, f64)> {
    // AVL's names: the force or moment, then the variable (a, b, p, q, r).
    let columns = [("a", &d.alpha), ("b", &d.beta), ("p", &d.roll_rate), ("q", &d.pitch_rate), ("r", &d.yaw_rate)];
    let mut fields = Vec::new();
    for (variable, c) in columns {
        for (name, value) in five(c) {
            fields.push((format!("{name}{variable}"), value));
        }
    }
    if !d.neutral_point.is_finite() {
        eprintln!(
            "morph avl: warning: Xnp is undefined (|CLa| = {:.3e} /rad is below {:.3} /rad): printed as null",
            d.alpha.lift.abs(),
            morph_dynamics::panel::loads::MIN_LIFT_SLOPE
        );
    }
    fields.push(("Xnp".into(), d.neutral_point));
    for (k, (name, control)) in d.controls.iter().enumerate() {
        for (coefficient, value) in five(control) {
            fields.push((format!("{coefficient}_{name}"), value));
        }
        if let Some(drag) = d.control_trefftz_drag.get(k) {
            fields.push((format!("CDff_{name}"), *drag));
        }
    }
    fields
}

/// The reader's warnings on stderr.
fn warn_of_the_file(file: &Path, geometry: &AvlGeometry) {
    let name = file.display();
    for w in &geometry.warnings {
        eprintln!("morph avl: warning: {name}: {w}");
    }
}

/// The resolution warnings on stderr, naming each surface.
fn warn(geometry: &AvlGeometry, warnings: &[ResolutionWarning]) {
    for w in warnings {
        let name = geometry.surfaces.get(w.surface).map_or("?", |s| s.wing.name.as_str());
        eprintln!("morph avl: warning: {name:?}: {w}");
    }
}

/// Fields with owned names.
fn named(fields: &[(&str, f64)]) -> Vec<(String, f64)> {
    fields.iter().map(|&(k, v)| (k.to_string(), v)).collect()
}

/// One JSON object; non-finite numbers become null.
fn json(fields: &[(String, f64)]) -> String {
    let body: Vec<String> = fields
        .iter()
        .map(|(k, v)| format!("\"{k}\": {}", if v.is_finite() { format!("{v}") } else { "null".into() }))
        .collect();
    format!("{{{}}}", body.join(", "))
}
