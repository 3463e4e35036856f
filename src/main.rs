//! The `rheodyn` command line (SPEC §6): a thin shell over the library, with its own module
//! tree ([`cli`]) — argument parsing, progress bars, signals, messages and exit statuses.

mod cli;

fn main() {
    std::process::exit(cli::main());
}
