//! `morph`: the command line of morph-dynamics (`morph --help`).

fn main() -> std::process::ExitCode {
    morph_cli::main_with(std::env::args_os())
}
