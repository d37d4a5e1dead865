//! A screenshot as a colour-blind reader sees it: each pixel through
//! Machado et al.'s (2009) matrix at full severity (the palette's own test
//! uses the same: `src/app/color.rs`).
//!
//! ```text
//! cargo run --release --example cvd -- IN.png OUT.png [protanopia|deuteranopia|tritanopia]
//! ```
//! (deuteranopia when no deficiency is named).

use manipulab::app::color::{Cvd, simulate};

fn main() {
    if let Err(e) = run() {
        eprintln!("cvd: {e}");
        std::process::exit(2);
    }
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(input), Some(output)) = (args.first(), args.get(1)) else {
        return Err("usage: cvd IN.png OUT.png [protanopia|deuteranopia|tritanopia]".into());
    };
    let cvd = match args.get(2).map(String::as_str) {
        None | Some("deuteranopia") => Cvd::Deuteranopia,
        Some("protanopia") => Cvd::Protanopia,
        Some("tritanopia") => Cvd::Tritanopia,
        Some(other) => return Err(format!("unknown deficiency {other:?}")),
    };
    let mut img = image::open(input)
        .map_err(|e| format!("{input}: {e}"))?
        .to_rgba8();
    for p in img.pixels_mut() {
        let c = simulate(egui::Color32::from_rgb(p[0], p[1], p[2]), cvd);
        *p = image::Rgba([c.r(), c.g(), c.b(), p[3]]);
    }
    img.save(output).map_err(|e| format!("{output}: {e}"))
}
