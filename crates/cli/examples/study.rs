//! `morph study` under its earlier example name: `cargo run --release --example study -- …` takes the
//! same arguments (`morph study --help`).

fn main() -> std::process::ExitCode {
    let mut args: Vec<std::ffi::OsString> = std::env::args_os().collect();
    args.splice(0..1.min(args.len()), ["morph".into(), "study".into()]);
    morph_cli::main_with(args)
}
