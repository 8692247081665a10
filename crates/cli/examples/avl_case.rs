//! `morph avl` under its earlier example name: `cargo run --release --example avl_case -- …` takes the
//! same arguments (`morph avl --help`).

fn main() -> std::process::ExitCode {
    let mut args: Vec<std::ffi::OsString> = std::env::args_os().collect();
    args.splice(0..1.min(args.len()), ["morph".into(), "avl".into()]);
    morph_cli::main_with(args)
}
