//! `labs`: the course's command line (the `labs-cli` crate) on this course's
//! table of labs (`src/lib.rs`).

fn main() -> std::process::ExitCode {
    labs_cli::main(labs::course())
}
