//! `morph unsteady` under its earlier example name: `cargo run --release --example unsteady_wing -- …` takes the
//! same arguments (`morph unsteady --help`).

fn main() -> std::process::ExitCode {
    let mut args: Vec<std::ffi::OsString> = std::env::args_os().collect();
    args.splice(0..1.min(args.len()), ["morph".into(), "unsteady".into()]);
    morph_cli::main_with(args)
}
