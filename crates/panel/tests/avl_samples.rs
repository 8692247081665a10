//! AVL's own 30 sample files (`tests/data/avl_samples`, from AVL 3.32's `runs/` folder, GPL-2.0,
//! with AVL's results made by `make_reference.sh` there) through the reader and the vortex lattice.
//!
//! Every file reads. Every quantity AVL prints at α = 3°, β = 2° and at α = 6°, β = −4° is compared
//! with the lattice in AVL's placement, within 1 % of AVL's value or 0.002 absolute where
//! |AVL| < 0.2. What AVL models and this solver does not yet (`CDCL`; the 737's `NOWAKE` plates) moves some files' numbers: the counts of quantities within the tolerance per file are
//! **regression checks** recorded from this code (`AGREEMENT`), so that a change that loses
//! agreement fails, and one that gains it is recorded here and in `docs/validation.md`.

use morph_geometry::AvlGeometry;
use morph_panel::{against_avl_print, Agreement};
use std::path::{Path, PathBuf};

fn folder() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/avl_samples")
}

/// The two conditions of the reference prints, degrees.
const CONDITIONS: [(f64, f64); 2] = [(3.0, 2.0), (6.0, -4.0)];

/// The conditions of the half models (`IYsym = 1`): without sideslip, since at β ≠ 0 AVL's half
/// model is a half wing in sideslip beside a mirror wall (its image sees the mirrored
/// freestream), not an aircraft in sideslip.
const HALF_MODEL_CONDITIONS: [(f64, f64); 2] = [(3.0, 0.0), (6.0, 0.0)];

/// One file against AVL at both conditions.
fn agreement(name: &str) -> Agreement {
    let geometry = AvlGeometry::read(&folder().join(format!("{name}.avl"))).unwrap();
    let mut total = Agreement::default();
    let conditions = if geometry.y_symmetric { HALF_MODEL_CONDITIONS } else { CONDITIONS };
    for (alpha, beta) in conditions {
        let print = std::fs::read_to_string(folder().join(format!("{name}_alpha{alpha}_beta{beta}.txt"))).unwrap();
        total.add(against_avl_print(&geometry, &print).unwrap());
    }
    total
}

/// Every sample file reads; those with bodies say so, those with keywords AVL skips warn.
#[test]
fn every_sample_file_reads() {
    let mut names: Vec<String> = std::fs::read_dir(folder())
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().to_str()?.strip_suffix(".avl").map(str::to_string))
        .collect();
    names.sort();
    assert_eq!(names.len(), 30, "{names:?}");
    for name in &names {
        let g = AvlGeometry::read(&folder().join(format!("{name}.avl"))).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(g.surfaces.len(), g.surface_options.len());
        if ["bd", "bd2", "sub", "supra", "supraf"].contains(&name.as_str()) {
            assert!(!g.bodies.is_empty(), "{name} has a body");
        }
    }
    let sample = AvlGeometry::read(&folder().join("sample.avl")).unwrap();
    assert!(sample.warnings.iter().any(|w| w.message.contains("END")), "{:?}", sample.warnings);
}

/// Regression check: quantities within 1 % (or 0.002 below 0.2) of AVL per file, of those
/// compared, recorded from this code. `supraf` is a body alone.
const AGREEMENT: [(&str, usize, usize); 30] = [
    ("al", 100, 100),
    ("allegro", 100, 100),
    ("asond", 112, 112),
    ("b737", 133, 136),
    ("bd", 100, 100),
    ("bd2", 100, 100),
    ("d81", 136, 136),
    ("d81t", 136, 136),
    ("ellip", 44, 44),
    ("ellip2", 28, 28),
    ("h", 88, 88),
    ("h6", 76, 76),
    ("hershey", 87, 88),
    ("longwing", 14, 14),
    ("ow", 75, 75),
    ("plane", 112, 112),
    ("sample", 76, 76),
    ("square", 76, 76),
    ("sub", 100, 100),
    ("supergee", 124, 124),
    ("supra", 124, 124),
    ("supraf", 74, 74),
    ("supra0", 124, 124),
    ("test", 124, 124),
    ("testcd", 26, 26),
    ("testdes", 26, 26),
    ("ttest", 124, 124),
    ("vanilla", 124, 124),
    ("vanilla2", 124, 124),
    ("wing", 100, 100),
];

#[test]
fn the_lattice_against_avl_on_its_samples() {
    let mut failures = Vec::new();
    let (mut within, mut compared) = (0, 0);
    for (name, recorded, count) in AGREEMENT {
        let a = agreement(name);
        // `PROBE=1` prints each file's count and what lies outside (for recording a gain).
        if std::env::var("PROBE").is_ok() {
            eprintln!("{name}: {} of {}: {:?}", a.within, a.compared, a.outside);
        }
        if a.within < recorded || a.compared != count {
            failures.push(format!("{name}: {} of {} within, recorded {recorded} of {count}", a.within, a.compared));
        }
        within += a.within;
        compared += a.compared;
    }
    assert!(failures.is_empty(), "{failures:#?}");
    assert_eq!((within, compared), (2787, 2791), "the totals of AGREEMENT");
}

/// Regression check: AVL's own prints at Mach 0.3 and 0.6 on the 737 and 0.5 on the square wing
/// (`NAME_machM_alphaA_betaB.txt`, made by `make_reference.sh` through AVL's `MN`), quantities
/// within 1 % or 0.002 of AVL's, recorded from this code, beside the same files at Mach 0
/// (b737 133 of 136, square 76 of 76).
const MACH_AGREEMENT: [(&str, &str, usize, usize); 3] =
    [("b737", "0.3", 133, 136), ("b737", "0.6", 132, 136), ("square", "0.5", 76, 76)];

#[test]
fn prandtl_glauert_against_avl() {
    let mut failures = Vec::new();
    for (name, mach, recorded, count) in MACH_AGREEMENT {
        let geometry = AvlGeometry::read(&folder().join(format!("{name}.avl"))).unwrap();
        let mut a = Agreement::default();
        for (alpha, beta) in CONDITIONS {
            let file = folder().join(format!("{name}_mach{mach}_alpha{alpha}_beta{beta}.txt"));
            a.add(against_avl_print(&geometry, &std::fs::read_to_string(file).unwrap()).unwrap());
        }
        if std::env::var("PROBE").is_ok() {
            eprintln!("{name} at {mach}: {} of {}: {:?}", a.within, a.compared, a.outside);
        }
        if a.within < recorded || a.compared != count {
            failures.push(format!(
                "{name} at {mach}: {} of {} within, recorded {recorded} of {count}",
                a.within, a.compared
            ));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// `CLAF` moves each element's control point to 1/4 + CLAF/2 of its chord, as AVL does: on a wing
/// of aspect ratio 50 with one chordwise element the lift slope grows by the factor, less the
/// finite span's share (lifting-line theory: CLAF (1 + 2/A)/(1 + 2 CLAF/A) = 1.0958 for 1.1),
/// within 0.5 %.
#[test]
fn claf_scales_the_lift_slope() {
    let file = |claf: &str| {
        format!(
            "AR 50\n0\n0 0 0\n50 1 50\n0.25 0 0\nSURFACE\nWing\n1 0 40 0\nYDUPLICATE\n0\n\
             SECTION\n0 0 0 1 0\n{claf}SECTION\n0 25 0 1 0\n{claf}"
        )
    };
    let slope = |claf: &str| {
        let g = AvlGeometry::parse(&file(claf), None).unwrap();
        let model =
            morph_panel::VortexLattice::new(g.lattice().unwrap(), g.reference, morph_panel::VlmOptions::avl()).unwrap();
        model.derivatives(&morph_panel::FlowCondition::new(1.0, 0.05)).unwrap().1.alpha.lift
    };
    let ratio = slope("CLAF\n1.1\n") / slope("");
    let lifting_line = 1.1 * (1.0 + 2.0 / 50.0) / (1.0 + 2.2 / 50.0);
    assert!((ratio / lifting_line - 1.0).abs() < 0.005, "{ratio} against {lifting_line}");
}

/// The rows of an AVL strip table (`FS`): j, Yle, Chord, Area, c cl, ai, cl_norm, cl, cd, cdv,
/// cm_c/4, cm_LE, C.P.x/c.
fn avl_strip_rows(file: &str) -> Vec<Vec<f64>> {
    std::fs::read_to_string(folder().join(file))
        .unwrap()
        .lines()
        .filter_map(|l| l.split_whitespace().map(|w| w.parse::<f64>().ok()).collect::<Option<Vec<f64>>>())
        .filter(|v| v.len() == 13)
        .collect()
}

/// The strip loads beside AVL's strip table (`FS`) of `vanilla.avl` at α = 3°, strip by strip
/// (matched by spanwise station, chord and area): c·cl and cl within 0.5 % or 0.002, cd within
/// 0.001, the quarter-chord moment within 2 % or 0.002 (here the legs' forces are taken at the
/// bound vortex, which AVL's table does not do).
#[test]
fn strip_loads_are_avls() {
    let geometry = AvlGeometry::read(&folder().join("vanilla.avl")).unwrap();
    let model = morph_panel::VortexLattice::new(
        geometry.lattice().unwrap(),
        geometry.reference,
        morph_panel::VlmOptions::avl(),
    )
    .unwrap();
    let s = model.solve(&morph_panel::FlowCondition::new(1.0, 3f64.to_radians())).unwrap();
    let rows = avl_strip_rows("vanilla_strips_alpha3.txt");
    assert_eq!(rows.len(), s.strips.len());
    let near = |a: f64, b: f64, relative: f64, absolute: f64| (a - b).abs() <= (relative * b.abs()).max(absolute);
    for r in &rows {
        let ours = s
            .strips
            .iter()
            .min_by(|a, b| {
                let d = |x: &&morph_panel::StripLoad| {
                    (x.position.y - r[1]).abs() + (x.chord - r[2]).abs() + (x.chord * x.width - r[3]).abs()
                };
                d(a).total_cmp(&d(b))
            })
            .unwrap();
        let what = format!("strip {} (y {}, chord {})", r[0], r[1], r[2]);
        assert!(near(ours.ccl, r[4], 0.005, 0.002), "{what}: c cl {} against {}", ours.ccl, r[4]);
        assert!(near(ours.cl, r[7], 0.005, 0.002), "{what}: cl {} against {}", ours.cl, r[7]);
        assert!(near(ours.cd, r[8], 0.0, 0.001), "{what}: cd {} against {}", ours.cd, r[8]);
        assert!(near(ours.cm, r[10], 0.02, 0.002), "{what}: cm {} against {}", ours.cm, r[10]);
    }
}

/// The viscous strip drag of `testcd.avl`'s typed polar (`CDCL`) beside AVL's strip table at
/// α = 3° (`testcd_strips_alpha3.txt`): each strip's cdv within 0.2 % of AVL's, its cl within
/// 0.5 % or 0.002, and the totals' CDvis within 0.2 %.
#[test]
fn viscous_strip_drag_is_avls() {
    let geometry = AvlGeometry::read(&folder().join("testcd.avl")).unwrap();
    let model = morph_panel::avl_model(&geometry, geometry.reference, 0.0).unwrap();
    let s = model.solve(&morph_panel::FlowCondition::new(1.0, 3f64.to_radians())).unwrap();
    let rows = avl_strip_rows("testcd_strips_alpha3.txt");
    assert_eq!(rows.len(), 10);
    for r in &rows {
        let ours = s
            .strips
            .iter()
            .filter(|x| x.position.y > 0.0)
            .min_by(|a, b| (a.position.y - r[1]).abs().total_cmp(&(b.position.y - r[1]).abs()));
        let ours = ours.unwrap();
        assert!((ours.cdv / r[9] - 1.0).abs() < 0.002, "strip {}: cdv {} against {}", r[0], ours.cdv, r[9]);
        assert!(
            (ours.cl - r[7]).abs() <= (0.005 * r[7].abs()).max(0.002),
            "strip {}: cl {} against {}",
            r[0],
            ours.cl,
            r[7]
        );
    }
    let print = std::fs::read_to_string(folder().join("testcd_alpha3_beta0.txt")).unwrap();
    let cdvis = morph_geometry::read_avl_print(&print).0.into_iter().find(|(k, _)| k == "CDvis").unwrap().1;
    assert!((s.viscous_drag / cdvis - 1.0).abs() < 0.002, "CDvis {} against {cdvis}", s.viscous_drag);
}

/// AVL's solution of a run case: its name, α and β (deg), CL, and each control (deg).
type AvlRunSolution = (String, f64, f64, f64, Vec<(String, f64)>);

/// AVL's solutions of a run file's cases.
fn avl_run_solutions(name: &str) -> Vec<AvlRunSolution> {
    let text = std::fs::read_to_string(folder().join(format!("{name}_run.txt"))).unwrap();
    let mut out = Vec::new();
    for block in text.split("Vortex Lattice Output -- Total Forces").skip(1) {
        let value = |key: &str| {
            block
                .split_whitespace()
                .collect::<Vec<_>>()
                .windows(3)
                .find(|w| w[0] == key && w[1] == "=")
                .and_then(|w| w[2].parse::<f64>().ok())
                .unwrap()
        };
        let case = block.lines().find_map(|l| l.trim().strip_prefix("Run case:")).unwrap().trim().to_string();
        let controls = block
            .lines()
            .filter_map(|l| {
                let (n, v) = l.split_once('=')?;
                let n = n.trim();
                (!n.contains(' ') && !n.is_empty() && l.starts_with("   ") && !l.contains("tot"))
                    .then(|| Some((n.to_string(), v.trim().parse::<f64>().ok()?)))
                    .flatten()
            })
            .collect();
        out.push((case, value("Alpha"), value("Beta"), value("CLtot"), controls));
    }
    out
}

/// AVL's run cases of its sample files (`NAME.run`, solved by AVL into `NAME_run.txt`), solved here
/// about each case's centre of gravity, case by case: CL within 0.5 %, and α, β and every control
/// within 0.02°, as the run-case work asks: every case of the nine files (vanilla up to 20° of
/// sideslip, bd's banked turns to 60°, the body sailplanes with their pods).
#[test]
fn run_cases_are_avls() {
    let (angle, control) = (0.02, 0.02);
    for name in ["plane", "supergee", "test", "ttest", "vanilla", "supra0", "bd", "bd2", "supra"] {
        let geometry = AvlGeometry::read(&folder().join(format!("{name}.avl"))).unwrap();
        let text = std::fs::read_to_string(folder().join(format!("{name}.run"))).unwrap();
        let cases = morph_geometry::parse_run_cases(&text).unwrap();
        let avl = avl_run_solutions(name);
        assert_eq!(cases.len(), avl.len(), "{name}");
        for (case, (case_name, alpha, beta, cl, controls)) in cases.iter().zip(&avl) {
            let ours = morph_panel::avl_run::solve_avl_run_case(&geometry, case)
                .unwrap_or_else(|e| panic!("{name} {case_name}: {e}"));
            let what = format!("{name} case {} ({case_name})", case.number);
            let c = ours.solution.total.coefficients.lift;
            assert!((c - cl).abs() <= 0.005 * cl.abs().max(0.01), "{what}: CL {c} against {cl}");
            assert!(
                (ours.flow.alpha.to_degrees() - alpha).abs() <= angle,
                "{what}: α {} against {alpha}",
                ours.flow.alpha.to_degrees()
            );
            assert!(
                (ours.flow.beta.to_degrees() - beta).abs() <= angle,
                "{what}: β {} against {beta}",
                ours.flow.beta.to_degrees()
            );
            for (control_name, value) in controls {
                let o = ours.flow.controls.get(control_name).copied().unwrap_or(0.0).to_degrees();
                assert!((o - value).abs() <= control, "{what}: {control_name} {o} against {value}");
            }
        }
    }
}
