//! The `morph` binary as a user runs it: results on stdout or in files, exit code 2 with one line
//! on bad input, and shards that merge to the database built whole.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn morph(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_morph")).args(args).output().expect("morph runs")
}

fn root(path: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(path).display().to_string()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("morph_cli_{}_{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `morph avl` prints the library's JSON, the same to the last digit.
#[test]
fn avl_prints_the_library_json() {
    let file = root("examples/data/plane.avl");
    let out = morph(&["avl", &file, "--alpha", "3", "--beta", "-2"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let args = morph_cli::avl::AvlArgs { alpha: 3.0, beta: -2.0, ..morph_cli::avl::AvlArgs::file(&file) };
    let printed: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let mut library: serde_json::Value = serde_json::from_str(&morph_cli::avl::case(&args).unwrap()).unwrap();
    // The wall time is the one key that differs between two runs.
    library["solve_ms"] = printed["solve_ms"].clone();
    assert_eq!(printed, library);
    assert!(printed["CLa"].as_f64().unwrap() > 3.0);
}

/// Bad input exits with code 2 and one line on stderr; --help exits 0.
#[test]
fn bad_input_exits_with_code_two_and_one_line() {
    let plane = root("examples/data/plane.avl");
    for args in [
        vec!["avl", "no_such_file.avl"],
        vec!["avl", plane.as_str(), "--alpha", "x"],
        vec!["avl", plane.as_str(), "--method", "cfd"],
        vec!["avl", plane.as_str(), "--modes"],
        vec!["study", "--aircraft", plane.as_str()],
        vec!["database", "--aircraft", "missing.json", "--out", "x.csv"],
        vec!["merge", plane.as_str(), "--out", "x.csv"],
        vec!["unsteady", "--span", "8", "--chord", "1", "--alpha", "5", "--speed", "10", "--chordwise", "0"],
        vec!["polar", "--naca", "2412", "--re", "nan", "--out", "x.csv"],
        vec!["polar", "--naca", "24x2", "--re", "1e6", "--out", "x.csv"],
        vec!["polar", "--re", "1e6", "--out", "x.csv"],
        vec!["nonsense"],
    ] {
        let out = morph(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
        assert!(stderr.starts_with("morph"), "{stderr}");
        assert!(out.stdout.is_empty(), "{args:?}");
    }
    for sub in ["avl", "study", "database", "merge", "unsteady", "polar"] {
        let out = morph(&[sub, "--help"]);
        assert!(out.status.success() && !out.stdout.is_empty(), "{sub} --help");
    }
}

/// Three shards merged in any order are the whole database's file, byte for byte; a shard of
/// another aircraft is refused by name.
#[test]
fn shards_merge_to_the_whole_database() {
    let dir = scratch("shards");
    let aircraft = root("examples/data/aircraft/swept_glider.json");
    let path = |name: &str| dir.join(name).display().to_string();
    assert!(morph(&["database", "--aircraft", &aircraft, "--out", &path("whole.csv")]).status.success());
    for i in 0..3 {
        let i = i.to_string();
        let out = morph(&["database", "--aircraft", &aircraft, "--shard", &i, "--of", "3", "--out", &path(&i)]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    }
    let out = morph(&["merge", &path("2"), &path("0"), &path("1"), "-o", &path("merged.csv")]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let whole = std::fs::read(path("whole.csv")).unwrap();
    assert_eq!(std::fs::read(path("merged.csv")).unwrap(), whole);
    // The folding tip's shard beside the glider's.
    let other = root("examples/data/aircraft/folding_tip.json");
    assert!(morph(&["database", "--aircraft", &other, "--shard", "2", "--of", "3", "-o", &path("x")]).status.success());
    let out = morph(&["merge", &path("0"), &path("1"), &path("x"), "-o", &path("bad.csv")]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("another aircraft definition"));
    // A missing shard.
    let out = morph(&["merge", &path("0"), &path("2"), "-o", &path("bad.csv")]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("in no shard"));
}

/// `morph unsteady` writes its CSV with the documented header.
#[test]
fn unsteady_writes_its_csv() {
    let out_file = scratch("unsteady").join("pitch.csv");
    let out = morph(&[
        "unsteady",
        "--span",
        "10",
        "--chord",
        "1",
        "--alpha",
        "2",
        "--speed",
        "10",
        "--chordwise",
        "4",
        "--spanwise",
        "4",
        "--motion",
        "pitch",
        "--cycles",
        "1",
        "--out",
        &out_file.display().to_string(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let csv = std::fs::read_to_string(&out_file).unwrap();
    assert_eq!(csv.lines().next(), Some("t_s,s_chords,alpha_deg,CL,CDi,Cm"));
    assert!(csv.lines().count() > 32);
}

/// The header `docs/cluster.md` shows is the one `morph database` writes for the glider's shard 1
/// of 3 (the fingerprints included), and so is its first row's start.
#[test]
fn the_documented_header_is_the_written_one() {
    let out = scratch("docs").join("s1.csv");
    let aircraft = root("examples/data/aircraft/swept_glider.json");
    let run =
        morph(&["database", "--aircraft", &aircraft, "--shard", "1", "--of", "3", "-o", &out.display().to_string()]);
    assert!(run.status.success());
    let written = std::fs::read_to_string(&out).unwrap();
    let docs = std::fs::read_to_string(root("docs/cluster.md")).unwrap();
    for line in written.lines().take(6) {
        assert!(docs.contains(line), "docs/cluster.md lacks {line:?}");
    }
    let row = written.lines().nth(7).unwrap();
    let start: String = row.split(',').take(6).collect::<Vec<_>>().join(",");
    assert!(docs.contains(&start), "docs/cluster.md lacks the row {start:?}");
}

/// `morph polar` writes the documented columns, one row an angle, valid in the attached range.
#[test]
fn polar_writes_its_csv() {
    let out_file = scratch("polar").join("polar.csv");
    let out = morph(&[
        "polar",
        "--naca",
        "2412",
        "--re",
        "1e6",
        "--alpha-from",
        "-2",
        "--alpha-to",
        "4",
        "--out",
        &out_file.display().to_string(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let csv = std::fs::read_to_string(&out_file).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("alpha_deg,cl,cd,cm,x_tr_upper,x_tr_lower,valid"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 7);
    assert!(rows.iter().all(|r| r.len() == 7 && r[6] == "true"));
}

/// `--format json` writes the CSV's rows as objects keyed by its columns, the same numbers.
#[test]
fn tabular_output_as_json() {
    let dir = scratch("json");
    let (csv, json) = (dir.join("p.csv"), dir.join("p.json"));
    for (path, format) in [(&csv, "csv"), (&json, "json")] {
        let out = morph(&[
            "polar",
            "--naca",
            "0012",
            "--re",
            "3e6",
            "--alpha-from",
            "0",
            "--alpha-to",
            "2",
            "--format",
            format,
            "-o",
            &path.display().to_string(),
        ]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    }
    let rows: Vec<serde_json::Value> = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(rows.len(), lines.len() - 1);
    let names: Vec<&str> = lines[0].split(',').collect();
    for (row, line) in rows.iter().zip(&lines[1..]) {
        for (name, cell) in names.iter().zip(line.split(',')) {
            match cell {
                "true" | "false" => assert_eq!(row[name].as_bool(), Some(cell == "true")),
                _ => assert_eq!(row[name].as_f64(), cell.parse::<f64>().ok(), "{name}"),
            }
        }
    }
}
