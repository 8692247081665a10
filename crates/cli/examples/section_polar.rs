//! `morph polar` under an example's name: `cargo run --release --example section_polar -- --naca
//! 2412 --re 1e6 [--ncrit 9] [--alpha-from -6 --alpha-to 12 --alpha-step 1] [--afile FILE.dat]
//! --out FILE.csv` takes the same arguments (`morph polar --help`).

fn main() -> std::process::ExitCode {
    let mut args: Vec<std::ffi::OsString> = std::env::args_os().collect();
    args.splice(0..1.min(args.len()), ["morph".into(), "polar".into()]);
    morph_cli::main_with(args)
}
