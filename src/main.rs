//! The `manipulab` binary: the desktop app (no arguments, or `app`) and the
//! command line (`index`, `gmi`, `plan`).

#[cfg(not(target_arch = "wasm32"))]
mod cli;

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    use clap::Parser as _;
    use clap::error::ErrorKind;
    use std::io::Write as _;

    let parsed = match cli::Cli::try_parse() {
        Ok(c) => c,
        Err(e) => match e.kind() {
            ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => e.exit(),
            _ => {
                // One line that names the bad value; clap's usage hints stay out.
                // (The first paragraph, joined: "required arguments were not
                // provided: --pose <X,Y,Z>".)
                let text = e.to_string();
                let line: Vec<&str> = text
                    .lines()
                    .take_while(|l| !l.trim().is_empty())
                    .map(str::trim)
                    .collect();
                eprintln!("{}", line.join(" "));
                std::process::exit(2);
            }
        },
    };
    #[cfg(feature = "app")]
    if let Some(file) = parsed.app() {
        let initial = file.map(|path| {
            let parsed = std::fs::read_to_string(path)
                .map_err(|e| e.to_string())
                .and_then(|text| manipulab::app::parse_state(&text));
            parsed.unwrap_or_else(|e| {
                eprintln!("error: settings file {}: {e}", path.display());
                std::process::exit(2);
            })
        });
        if let Err(e) = manipulab::app::run_native(initial) {
            eprintln!("error: could not open the app: {e}");
            std::process::exit(1);
        }
        return;
    }
    match cli::run(parsed) {
        Ok(out) => {
            let mut stdout = std::io::stdout().lock();
            // A closed pipe (`| head`) is not an error worth a panic.
            let _ = stdout.write_all(out.as_bytes());
        }
        Err(f) => {
            eprintln!("error: {}", f.message);
            std::process::exit(f.code);
        }
    }
}

#[cfg(target_arch = "wasm32")]
fn main() {}
