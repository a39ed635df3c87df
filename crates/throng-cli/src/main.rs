//! The `throng` binary: see the `throng_cli` library for what each command does.

fn main() {
    std::process::exit(throng_cli::cli::main_with(std::env::args_os()));
}
