//! `morph payoff` under its example name: `cargo run --release --example morph_payoff -- --aircraft
//! FILE [--out DIR]` takes the same arguments (`morph payoff --help`).

fn main() -> std::process::ExitCode {
    let mut args: Vec<std::ffi::OsString> = std::env::args_os().collect();
    args.splice(0..1.min(args.len()), ["morph".into(), "payoff".into()]);
    morph_cli::main_with(args)
}
