//! The `graspless` binary: [`graspless_cli::run`] on the process's arguments.

use std::io::Write;

fn main() {
    let out = graspless_cli::run(std::env::args_os());
    let mut stdout = std::io::stdout().lock();
    if let Err(e) = stdout
        .write_all(out.stdout.as_bytes())
        .and_then(|()| stdout.flush())
    {
        // A closed pipe (`graspless ... | head`) is not an error.
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            eprintln!("graspless: cannot write output: {e}");
            std::process::exit(2);
        }
    }
    eprint!("{}", out.stderr);
    std::process::exit(out.code);
}
