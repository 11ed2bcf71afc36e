//! The `graspd` command line: `serve`, `evaluate`, `search`.
fn main() {
    eprintln!("graspd: not yet built");
    std::process::exit(2);
}
