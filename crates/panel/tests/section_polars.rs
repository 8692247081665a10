//! The section solver against XFoil 6.97's polars of the same sections (`tests/data/xfoil/`, made
//! by `make_polars.sh` there): NACA 0012, 2412 and 4412 at Re 2×10⁵, 10⁶ and 3×10⁶, N_crit 9,
//! free transition, α from −6° to 12°.

use morph_geometry::{Airfoil, CoordinateAirfoil, Naca4};
use morph_panel::section::{Limit, Section, SectionOptions};
use proptest::prelude::*;

/// XFoil's rows: alpha (deg), cl, cd, cdp, cm, x_tr top, x_tr bottom.
fn xfoil(naca: &str, re: &str) -> Vec<[f64; 7]> {
    let path = format!("{}/tests/data/xfoil/naca{naca}_re{re}.txt", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).unwrap();
    let mut rows: Vec<[f64; 7]> = text
        .lines()
        .filter_map(|l| {
            let v: Vec<f64> = l.split_whitespace().filter_map(|w| w.parse().ok()).collect();
            let numeric = l.trim_start().starts_with(|c: char| c == '-' || c.is_ascii_digit());
            (v.len() == 7 && numeric).then(|| [v[0], v[1], v[2], v[3], v[4], v[5], v[6]])
        })
        .collect();
    rows.sort_by(|a, b| a[0].total_cmp(&b[0]));
    rows.dedup_by(|a, b| (a[0] - b[0]).abs() < 1e-9);
    rows
}

fn naca(code: &str) -> Airfoil {
    Airfoil::Naca4(Naca4::parse(code).unwrap())
}

/// Our polar at XFoil's angles (degrees), swept up from 0° and down from 0° as XFoil's was.
fn ours(code: &str, re: f64, angles: &[f64]) -> Vec<morph_panel::section::PolarPoint> {
    let section = Section::new(&naca(code), SectionOptions::at_reynolds(re)).unwrap();
    section.sweep(&angles.iter().map(|a| a.to_radians()).collect::<Vec<_>>()).points
}

const CASES: [(&str, &str, f64); 6] = [
    ("0012", "1e6", 1e6),
    ("0012", "3e6", 3e6),
    ("2412", "1e6", 1e6),
    ("2412", "3e6", 3e6),
    ("4412", "1e6", 1e6),
    ("4412", "3e6", 3e6),
];

/// Profile drag over the attached range (XFoil's |c_l| ≤ 0.8, our point valid) at Re ≥ 10⁶: 66
/// points. Validation: at least 95 % of them within 10 % of XFoil's, and every one within 13 % (the
/// two beyond 10 % are the NACA 2412 at Re 3×10⁶ and 2–3°, +10.6 % and +12.2 %, where our lower
/// side's transition comes about a tenth of the chord ahead of XFoil's). Regression (this code's numbers, in
/// `docs/validation.md`): the largest error of each case, to 0.3 percentage points.
#[test]
fn profile_drag_is_xfoils_over_the_attached_range() {
    let documented = [4.1, 7.4, 8.0, 12.2, 9.7, 7.6];
    let (mut count, mut within_ten) = (0, 0);
    for ((code, re_name, re), largest) in CASES.into_iter().zip(documented) {
        let rows = xfoil(code, re_name);
        let points = ours(code, re, &rows.iter().map(|r| r[0]).collect::<Vec<_>>());
        let mut worst = 0.0f64;
        for (row, p) in rows.iter().zip(&points) {
            if row[1].abs() > 0.8 || !p.valid {
                continue;
            }
            let error = 100.0 * (p.cd / row[2] - 1.0);
            assert!(
                error.abs() <= 13.0,
                "NACA {code} Re {re_name} α {}: cd {} against XFoil's {}",
                row[0],
                p.cd,
                row[2]
            );
            worst = worst.max(error.abs());
            count += 1;
            within_ten += usize::from(error.abs() <= 10.0);
        }
        assert!(
            (worst - largest).abs() < 0.3,
            "NACA {code} Re {re_name}: largest cd error {worst:.1} %, documented {largest}"
        );
    }
    assert_eq!(count, 66, "attached points compared");
    assert!(within_ten as f64 >= 0.95 * count as f64, "{within_ten} of {count} within 10 %");
}

/// The lift slope between −2° and 2° within 3 % of XFoil's at Re ≥ 10⁶ (validation); the
/// documented errors, to 0.2 percentage points (regression).
#[test]
fn lift_slope_is_xfoils() {
    let documented = [-1.9, -0.3, 0.6, -0.6, -2.9, -1.7];
    for ((code, re_name, re), doc) in CASES.into_iter().zip(documented) {
        let rows = xfoil(code, re_name);
        let at = |a: f64| rows.iter().find(|r| (r[0] - a).abs() < 1e-9).unwrap();
        let xfoil_slope = (at(2.0)[1] - at(-2.0)[1]) / 4.0;
        let p = ours(code, re, &[-2.0, 2.0]);
        assert!(p.iter().all(|q| q.valid));
        let slope = (p[1].cl - p[0].cl) / 4.0;
        let error = 100.0 * (slope / xfoil_slope - 1.0);
        assert!(error.abs() <= 3.0, "NACA {code} Re {re_name}: cl_α {slope:.4}/deg against XFoil's {xfoil_slope:.4}");
        assert!((error - doc).abs() < 0.2, "NACA {code} Re {re_name}: cl_α error {error:.2} %, documented {doc}");
    }
}

/// Transition moves forward as the Reynolds number grows, on both sides, as XFoil's does; at
/// zero lift of the symmetric section it lies within 0.07 chord of XFoil's at Re ≥ 10⁶ (0.033 and
/// 0.056 ahead).
#[test]
fn transition_moves_forward_with_reynolds() {
    for (code, alpha) in [("0012", 0.0), ("2412", 2.0), ("4412", 4.0)] {
        let (mut last, mut first): (Option<(f64, f64)>, Option<f64>) = (None, None);
        for (re_name, re) in [("2e5", 2e5), ("1e6", 1e6), ("3e6", 3e6)] {
            let row = *xfoil(code, re_name).iter().find(|r| (r[0] - alpha).abs() < 1e-9).unwrap();
            let p = ours(code, re, &[alpha])[0];
            // Never behind the lower Reynolds number's (a laminar separation can hold it in place
            // between two of them), and ahead of it from 2×10⁵ to 3×10⁶.
            if let Some((upper, lower)) = last {
                assert!(
                    p.x_transition_upper <= upper + 1e-3 && p.x_transition_lower <= lower + 1e-3,
                    "NACA {code} at Re {re_name}"
                );
            }
            if re_name == "2e5" {
                first = Some(p.x_transition_upper);
            }
            if re_name == "3e6" {
                assert!(p.x_transition_upper < first.unwrap() - 0.05, "NACA {code}: upper transition at Re 3e6");
            }
            last = Some((p.x_transition_upper, p.x_transition_lower));
            if code == "0012" && re >= 1e6 {
                assert!((p.x_transition_upper - row[5]).abs() < 0.07, "{} against {}", p.x_transition_upper, row[5]);
            }
        }
    }
}

/// Past the attached range the point says so: the NACA 4412 at 12° and Re 10⁶ separates on its
/// upper side, and a point's numbers are finite whenever it is valid.
#[test]
fn separation_is_reported_not_hidden() {
    let section = Section::new(&naca("4412"), SectionOptions::at_reynolds(1e6)).unwrap();
    let p = section.point(12f64.to_radians());
    assert!(!p.valid);
    assert!(
        matches!(p.limit, Some(Limit::Separation { upper: true, .. }) | Some(Limit::NotConverged)),
        "{:?}",
        p.limit
    );
    let attached = section.point(2f64.to_radians());
    assert!(attached.valid && attached.limit.is_none());
}

/// A coordinate section (the NACA 2412 written as a `.dat` file and read back) gives the NACA
/// section's polar point.
#[test]
fn coordinate_sections_solve_like_their_naca_shape() {
    let airfoil = naca("2412");
    let text = airfoil.to_selig(80, morph_geometry::Spacing::Cosine).unwrap();
    let read = Airfoil::Coordinates(CoordinateAirfoil::parse_dat(&text).unwrap());
    let options = SectionOptions::at_reynolds(1e6);
    let (a, b) = (Section::new(&airfoil, options).unwrap(), Section::new(&read, options).unwrap());
    let (p, q) = (a.point(3f64.to_radians()), b.point(3f64.to_radians()));
    assert!((p.cl / q.cl - 1.0).abs() < 0.01 && (p.cd / q.cd - 1.0).abs() < 0.03, "{p:?} against {q:?}");
}

/// Bad options are errors, not panics.
#[test]
fn bad_options_are_errors() {
    for re in [f64::NAN, -1.0, 10.0, 1e12] {
        assert!(Section::new(&naca("0012"), SectionOptions::at_reynolds(re)).is_err());
    }
    assert!(Section::new(&naca("0012"), SectionOptions::at_reynolds(1e6).with_ncrit(0.0)).is_err());
    assert!(Section::from_points(&[[1.0, 0.0], [0.0, 0.0], [1.0, 0.0]], SectionOptions::at_reynolds(1e6)).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    /// Any NACA 4-digit shape a morph produces, at any Reynolds number and angle: no panic, and a
    /// valid point has finite lift and moment and a positive drag below 0.1.
    #[test]
    fn any_section_solves_or_says_why_not(
        camber in 0.0f64..0.07, position in 0.2f64..0.7, thickness in 0.06f64..0.22,
        re in 1e5f64..1e7, alpha in -12.0f64..16.0,
    ) {
        let airfoil = Airfoil::Naca4(Naca4::new(camber, position, thickness).unwrap());
        let section = Section::new(&airfoil, SectionOptions::at_reynolds(re)).unwrap();
        let p = section.point(alpha.to_radians());
        if p.valid {
            prop_assert!(p.cl.is_finite() && p.cm.is_finite());
            prop_assert!(p.cd > 0.0 && p.cd < 0.1, "cd {}", p.cd);
            prop_assert!((0.0..=1.0).contains(&p.x_transition_upper) && (0.0..=1.0).contains(&p.x_transition_lower));
        }
    }
}
