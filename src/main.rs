//! The `rheodyn` command line; everything lives in [`rheodyn::cli`].

fn main() {
    std::process::exit(rheodyn::cli::main());
}
