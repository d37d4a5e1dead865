//! The `manipulab` binary: the desktop app (no arguments, or `app`) and the
//! command line (`index`, `gmi`, `atlas`, `plan`), whose whole logic is
//! [`manipulab_cli::execute`].

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    use manipulab_cli::{Invocation, execute};
    use std::io::Write as _;

    match execute(std::env::args_os()) {
        Invocation::Done(out) => {
            // A closed pipe (`| head`) is not an error worth a panic.
            let _ = std::io::stdout().lock().write_all(out.stdout.as_bytes());
            let _ = std::io::stderr().lock().write_all(out.stderr.as_bytes());
            std::process::exit(out.code);
        }
        Invocation::App(args) => app(&args),
    }
}

#[cfg(all(not(target_arch = "wasm32"), feature = "app"))]
fn app(args: &manipulab_cli::AppArgs) {
    let initial = args.settings.as_deref().map(|path| {
        // Bounded (a device reports no size and never ends), and strict:
        // a key the state has not is an error, not ignored.
        let parsed = manipulab::textfile::read_bounded(path, manipulab::app::MAX_STATE_BYTES)
            .and_then(|text| manipulab::app::parse_state_strict(&text));
        parsed.unwrap_or_else(|e| {
            eprintln!("error: settings file {}: {e}", path.display());
            std::process::exit(2);
        })
    });
    let tour = args.tour.as_ref().map(|file| {
        let tour = match file {
            None => manipulab::app::tour::builtin(),
            Some(path) => manipulab::app::tour::read(path),
        };
        let step = args.tour_step.map_or(0, |n| n as usize - 1);
        match tour {
            Ok(t) => (t, step),
            Err(e) => {
                eprintln!("error: {e}");
                std::process::exit(2);
            }
        }
    });
    // A mechanism file, checked before any window: one line naming the
    // file and the line when it cannot be used.
    let mechanism = args.mechanism.as_deref().map(|path| {
        let name = path.display().to_string();
        let text = manipulab::textfile::read_bounded(path, manipulab::described::MAX_FILE)
            .map_err(|e| format!("{name}: {e}"))
            .and_then(|text| {
                manipulab::described::Described::from_text(&text, &name)
                    .map(|_| text)
                    .map_err(|e| e.to_string())
            });
        match text {
            Ok(t) => (name, t),
            Err(e) => {
                eprintln!("error: --mechanism: {e}");
                std::process::exit(2);
            }
        }
    });
    if let Some(why) = manipulab_cli::no_display(|k| std::env::var_os(k)) {
        eprintln!("error: {why}");
        std::process::exit(1);
    }
    if let Err(e) = manipulab::app::run_native(initial, tour, mechanism) {
        eprintln!(
            "error: could not open the app: {}",
            manipulab_cli::app_error(&e.to_string())
        );
        std::process::exit(1);
    }
}

#[cfg(all(not(target_arch = "wasm32"), not(feature = "app")))]
fn app(_args: &manipulab_cli::AppArgs) {
    eprintln!("error: this build has no app (built without the `app` feature)");
    std::process::exit(2);
}

#[cfg(target_arch = "wasm32")]
fn main() {}
