//! The guided tour: a sequence of steps, each a short text and a state of
//! the app, for walking an audience through the paper's argument.
//!
//! A tour is one JSON file (the built-in one is `assets/tour.json`; a
//! lecturer loads their own with `manipulab app --tour FILE` or the page's
//! `?tour=URL`):
//!
//! ```json
//! { "title": "…",
//!   "steps": [ { "title": "…", "text": "…",
//!                "preset": "Table3",
//!                "mechanism": "3rpr.toml",
//!                "state": { "mode": "Explore", "settings": { … } },
//!                "run_plan": false } ] }
//! ```
//!
//! A step's `state` has the shape of the app's whole state (what a shared
//! link holds), with any field left out: each step starts from the
//! defaults (the `preset`'s settings, when it names one) and takes what
//! the step gives over them, so a step looks the same whichever step came
//! before. `mechanism` opens one of the bundled mechanism files
//! (assets/mechanisms/, by file name) before the step's state; a state may
//! also carry a file's whole text in `settings.files`. The UI scale is the
//! presenter's and is never taken from a step.
//! `run_plan` starts the step's plan in the background worker when the
//! step is entered. A misspelt field is an error that names it, not a
//! silently ignored key.

use serde::Deserialize;
use serde_json::Value;

use super::State;
use super::model::{Preset, Settings};

/// The built-in tour.
pub const BUILTIN: &str = include_str!("../../assets/tour.json");

/// Longest tour file read: 1 MB.
pub const MAX_BYTES: usize = 1_000_000;
/// Most steps in a tour.
pub const MAX_STEPS: usize = 200;
/// Longest step title, in characters.
pub const MAX_TITLE: usize = 120;
/// Longest step text, in characters.
pub const MAX_TEXT: usize = 2000;

/// A tour: its title and steps (at least one).
#[derive(Clone, Debug, PartialEq)]
pub struct Tour {
    /// The tour's title.
    pub title: String,
    /// The steps, in order.
    pub steps: Vec<Step>,
}

/// One step of a tour.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// A few words.
    pub title: String,
    /// Two or three sentences.
    pub text: String,
    /// The app's whole state at this step.
    pub state: State,
    /// Start the step's plan in the worker when the step is entered.
    pub run_plan: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TourFile {
    #[serde(default)]
    title: String,
    steps: Vec<StepFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StepFile {
    title: String,
    text: String,
    #[serde(default)]
    preset: Option<String>,
    #[serde(default)]
    mechanism: Option<String>,
    #[serde(default)]
    state: Value,
    #[serde(default)]
    run_plan: bool,
}

/// The presets a step may name, by the names a tour file uses.
pub const PRESETS: [(&str, Preset); 5] = [
    ("Table3", Preset::Table3),
    ("Fig4Low", Preset::Fig4Low),
    ("Fig4High", Preset::Fig4High),
    ("Sec83N0", Preset::Sec83N0),
    ("Sec83N1", Preset::Sec83N1),
];

/// Read a tour from its JSON text.
///
/// # Errors
/// Too long, not JSON, no steps or too many, a title or text too long, an
/// unknown preset, a state that does not load, or a field the state does
/// not have: one line, naming the step.
pub fn parse(text: &str) -> Result<Tour, String> {
    let one = |s: &str| crate::error::one_line(s, 200);
    if text.len() > MAX_BYTES {
        return Err(format!(
            "the tour is {} bytes, at most {MAX_BYTES}",
            text.len()
        ));
    }
    let value: Value = serde_json::from_str(text).map_err(|e| one(&e.to_string()))?;
    if !value.is_object() {
        return Err("a tour is a JSON object: {\"title\": …, \"steps\": […]}".into());
    }
    let file: TourFile = serde_json::from_value(value).map_err(|e| one(&e.to_string()))?;
    if file.steps.is_empty() || file.steps.len() > MAX_STEPS {
        return Err(format!(
            "a tour has 1 to {MAX_STEPS} steps, this one {}",
            file.steps.len()
        ));
    }
    if file.title.chars().count() > MAX_TITLE {
        return Err(format!(
            "the tour's title is longer than {MAX_TITLE} characters"
        ));
    }
    let steps = file
        .steps
        .into_iter()
        .enumerate()
        .map(|(k, s)| step(s).map_err(|e| one(&format!("step {}: {e}", k + 1))))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Tour {
        title: file.title,
        steps,
    })
}

fn step(s: StepFile) -> Result<Step, String> {
    if s.title.trim().is_empty() || s.title.chars().count() > MAX_TITLE {
        return Err(format!("a title has 1 to {MAX_TITLE} characters"));
    }
    if s.text.chars().count() > MAX_TEXT {
        return Err(format!("the text is longer than {MAX_TEXT} characters"));
    }
    let mut base = State::default();
    if let Some(name) = &s.preset {
        let (_, p) = PRESETS.iter().find(|(n, _)| n == name).ok_or_else(|| {
            let names: Vec<&str> = PRESETS.iter().map(|(n, _)| *n).collect();
            format!("unknown preset {name:?} (one of {})", names.join(", "))
        })?;
        let mut settings = Settings::default();
        p.apply(&mut settings);
        base.settings = settings;
    }
    if let Some(name) = &s.mechanism {
        let examples = super::mechanism_file::EXAMPLES;
        let (file, text) = examples.iter().find(|(n, _)| n == name).ok_or_else(|| {
            let names: Vec<&str> = examples.iter().map(|(n, _)| *n).collect();
            format!("unknown mechanism {name:?} (one of {})", names.join(", "))
        })?;
        base.settings.add_file(file, text)?;
    }
    let mut merged = serde_json::to_value(&base).map_err(|e| e.to_string())?;
    match s.state {
        Value::Null => {}
        Value::Object(_) => merge(&mut merged, s.state),
        _ => return Err("its state is not a JSON object".into()),
    }
    let state =
        super::state::read_value(&merged, super::state::Keys::Refuse).map_err(|e| match e {
            super::state::ReadError::Invalid(e) => e,
            super::state::ReadError::UnknownKey(path) => format!("the state has no field {path}"),
        })?;
    Ok(Step {
        title: s.title,
        text: s.text,
        state,
        run_plan: s.run_plan,
    })
}

/// `over` merged into `base`: objects field by field, arrays of objects
/// item by item, anything else replaced.
fn merge(base: &mut Value, over: Value) {
    match (base, over) {
        (Value::Object(b), Value::Object(o)) => {
            for (k, v) in o {
                match b.get_mut(&k) {
                    Some(slot) => merge(slot, v),
                    None => {
                        b.insert(k, v);
                    }
                }
            }
        }
        // Arrays of objects item by item (a step sets the pose of the
        // mechanism file its `mechanism` opened, and keeps its text).
        (Value::Array(b), Value::Array(o))
            if b.iter().chain(&o).all(Value::is_object) && o.len() >= b.len() =>
        {
            for (k, v) in o.into_iter().enumerate() {
                match b.get_mut(k) {
                    Some(slot) => merge(slot, v),
                    None => b.push(v),
                }
            }
        }
        (slot, v) => *slot = v,
    }
}

/// Read a tour file.
///
/// # Errors
/// The file cannot be read, or is not a tour (see [`parse`]): one line
/// that names the file.
#[cfg(not(target_arch = "wasm32"))]
pub fn read(path: &std::path::Path) -> Result<Tour, String> {
    crate::textfile::read_bounded(path, MAX_BYTES)
        .and_then(|text| parse(&text))
        .map_err(|e| format!("tour file {}: {e}", path.display()))
}

/// The built-in tour.
///
/// # Errors
/// None in a release (the file is checked by the tests); a broken edit of
/// `assets/tour.json` says what is wrong.
pub fn builtin() -> Result<Tour, String> {
    parse(BUILTIN).map_err(|e| format!("the built-in tour (assets/tour.json): {e}"))
}

/// A step (1-based) named by a page's fragment, `#tour=N`.
pub fn step_from_fragment(hash: &str) -> Option<usize> {
    let n = hash
        .strip_prefix('#')
        .unwrap_or(hash)
        .strip_prefix("tour=")?;
    n.parse::<usize>().ok().filter(|&n| n >= 1)
}

/// The step file of a view (for a lecturer writing a tour): the state
/// without the UI scale and the theme, which are the presenter's.
pub fn step_json(title: &str, text: &str, state: &State) -> String {
    let mut v = serde_json::to_value(state).unwrap_or_default();
    if let Value::Object(o) = &mut v {
        o.remove("ui_scale");
        o.remove("theme");
    }
    let step = serde_json::json!({ "title": title, "text": text, "state": v });
    serde_json::to_string_pretty(&step).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::Mode;
    use crate::app::model::Shown;
    use crate::robots::rpc3::Actuation;

    #[test]
    fn the_builtin_tour_loads_and_covers_the_paper() {
        let t = builtin().unwrap();
        assert!(t.steps.len() >= 9, "{}", t.steps.len());
        for s in &t.steps {
            // A sentence ends in ". " before a capital ("eq. 3.1" does not).
            let b = s.text.as_bytes();
            let sentences = 1 + b
                .windows(3)
                .filter(|w| w[0] == b'.' && w[1] == b' ' && w[2].is_ascii_uppercase())
                .count();
            assert!((2..=5).contains(&sentences), "{}: {sentences}", s.title);
        }
        let has = |f: &dyn Fn(&Step) -> bool| t.steps.iter().any(f);
        assert!(has(&|s| s.state.mode == Mode::Concepts
            && s.state.concepts.example
                == crate::app::concepts::Example::Cartesian));
        assert!(has(
            &|s| s.state.mode == Mode::Concepts && s.state.concepts.sweep
        ));
        let mut table3 = Settings::default();
        Preset::Table3.apply(&mut table3);
        assert!(has(&|s| s.state.settings.robot == table3.robot
            && s.state.settings.builtins.get("rpc3")
                == table3.builtins.get("rpc3")));
        let rpc3 = Shown::builtin_named("rpc3").unwrap();
        for a in [Actuation::Prismatic, Actuation::Revolute, Actuation::Mixed] {
            assert!(has(&|s| s.state.mode == Mode::Explore
                && s.state.settings.robot == rpc3
                && s.state.settings.variant("actuation") == Some(a.to_string())));
        }
        assert!(has(&|s| s.state.settings.robot
            == Shown::builtin_named("pu3rpr").unwrap()
            && s.state.mode == Mode::Explore));
        for n in [0.0, 1.0] {
            assert!(has(&|s| s.state.mode == Mode::Plan
                && s.run_plan
                && s.state.plan.n == n
                && s.state.plan.solvers == crate::planning::Solvers::Both));
        }
        assert!(has(&|s| s.state.settings.display.consistent));
        // The presenter's UI scale is never a step's.
        assert!(
            t.steps
                .iter()
                .all(|s| s.state.ui_scale == crate::app::UiScale::default())
        );
    }

    #[test]
    fn the_gmi_the_tour_cites_is_the_models() {
        // The GMI step quotes the paper's Table 2 beside this model's GMIs,
        // each rounded as the text writes it: the model's are computed here
        // (the paper's model, joint limits only, on the 41³ grid of `gmi`).
        let t = builtin().unwrap();
        let s = t.steps.iter().find(|s| s.text.contains("GMI")).unwrap();
        for printed in ["0.241", "0.238", "0.954"] {
            assert!(s.text.contains(printed), "{printed} in {:?}", s.text);
        }
        let robot = crate::robots::rpc3::Rpc3::default();
        for (a, digits) in [
            (Actuation::Prismatic, 3),
            (Actuation::Revolute, 3),
            (Actuation::Mixed, 2),
        ] {
            let g = crate::robots::rpc3::gmi(
                &robot,
                a,
                &a.default_limits(),
                crate::PolytopeKind::Sum,
                crate::robots::rpc3::WORKSPACE,
                [41, 41, 41],
                &|_, _| {},
            )
            .unwrap();
            let model = format!("{:.*}", digits, g.gmi);
            assert!(s.text.contains(&model), "{a}: {model} in {:?}", s.text);
        }
    }

    #[test]
    fn a_step_may_open_a_bundled_mechanism_file() {
        let t = parse(
            r#"{"steps": [{"title": "a", "text": "x", "mechanism": "3rps.toml", "state": {"settings": {"files": [{"pose": [0.5, 0.1, 0]}]}}}]}"#,
        )
        .unwrap();
        let s = &t.steps[0].state.settings;
        assert_eq!(s.robot, Shown::File(0));
        assert_eq!(&s.pose()[..], &[0.5, 0.1, 0.0]);
        assert!(s.mechanism().is_ok());
        let e = parse(r#"{"steps": [{"title": "a", "text": "x", "mechanism": "delta.toml"}]}"#)
            .unwrap_err();
        assert!(e.contains("unknown mechanism \"delta.toml\""), "{e}");
    }

    #[test]
    fn a_step_starts_from_the_defaults_or_its_preset() {
        let t = parse(
            r#"{"steps": [
                {"title": "a", "text": "x", "preset": "Table3", "state": {"settings": {"rpc3_pose": [0, 0, 0.5]}}},
                {"title": "b", "text": "y"}
            ]}"#,
        )
        .unwrap();
        let mut want = Settings::default();
        Preset::Table3.apply(&mut want);
        want.builtin_mut("rpc3").pose = Some(crate::pose::Pose::of([0.0, 0.0, 0.5]));
        assert_eq!(t.steps[0].state.settings, want);
        assert_eq!(t.steps[1].state, State::default());
    }

    #[test]
    fn bad_tours_are_one_line_errors_that_name_the_step() {
        let cases = [
            ("", "EOF"),
            ("[]", "a tour is a JSON object"),
            (r#"{"steps": []}"#, "1 to 200 steps"),
            (r#"{"steps": [{"title": "a"}]}"#, "missing field `text`"),
            (
                r#"{"steps": [{"title": "", "text": ""}]}"#,
                "step 1: a title",
            ),
            (
                r#"{"steps": [{"title": "a", "text": "", "preset": "Fig9"}]}"#,
                "step 1: unknown preset \"Fig9\"",
            ),
            (
                r#"{"steps": [{"title": "a", "text": ""}, {"title": "b", "text": "", "state": {"settings": {"rpc3_pse": [0, 0, 1]}}}]}"#,
                "step 2: the state has no field settings.rpc3_pse",
            ),
            (
                r#"{"steps": [{"title": "a", "text": "", "state": {"mode": "Fly"}}]}"#,
                "step 1: unknown variant `Fly`",
            ),
            (
                r#"{"steps": [{"title": "a", "text": "", "state": 3}]}"#,
                "not a JSON object",
            ),
            (
                r#"{"steps": [{"title": "a", "text": "", "colour": 3}]}"#,
                "unknown field `colour`",
            ),
        ];
        for (text, want) in cases {
            let e = parse(text).unwrap_err();
            assert!(e.contains(want), "{text}: {e}");
            assert!(!e.contains('\n') && e.len() <= 200, "{e}");
        }
        let long = format!(
            r#"{{"steps": [{{"title": "a", "text": "{}"}}]}}"#,
            "x".repeat(2001)
        );
        assert!(parse(&long).unwrap_err().contains("longer than 2000"));
        let many = format!(
            r#"{{"steps": [{}]}}"#,
            vec![r#"{"title": "a", "text": ""}"#; 201].join(",")
        );
        assert!(parse(&many).unwrap_err().contains("this one 201"));
        assert!(
            parse(&" ".repeat(MAX_BYTES + 1))
                .unwrap_err()
                .contains("bytes")
        );
    }

    #[test]
    fn fragments_name_steps_from_one() {
        assert_eq!(step_from_fragment("#tour=3"), Some(3));
        assert_eq!(step_from_fragment("tour=1"), Some(1));
        for bad in [
            "#tour=0",
            "#tour=",
            "#tour=-1",
            "#tour=x",
            "#s=%7B%7D",
            "",
            "#tour=99999999999999999999999",
        ] {
            assert_eq!(step_from_fragment(bad), None, "{bad}");
        }
    }

    #[test]
    fn a_saved_step_loads_back_as_the_same_state() {
        let mut state = State {
            mode: Mode::Plan,
            ..State::default()
        };
        state.settings.show_builtin("pu3rpr");
        state.ui_scale = crate::app::UiScale(2.0);
        let text = format!(r#"{{"steps": [{}]}}"#, step_json("t", "x. y.", &state));
        let t = parse(&text).unwrap();
        state.ui_scale = crate::app::UiScale::default();
        assert_eq!(t.steps[0].state, state);
    }
}
