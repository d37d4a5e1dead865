//! The persisted state ([`State`]: everything the user sets, and nothing
//! else) and its one reader ([`read`], [`read_value`]): shared links and
//! the saved state read it leniently, a settings file given on the command
//! line and a tour's steps strictly ([`Keys`]); which keys make a whole
//! state is taken from the type.

use serde::{Deserialize, Serialize};

use super::camera::OrbitCamera;
use super::model::Settings;
use super::{atlas, concepts};
use crate::planning::PlanSpec;

/// How the reader takes a key that the state does not have.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Keys {
    /// Ignored: a shared link or the saved state, which another version may
    /// have written.
    Ignore,
    /// Refused, named as a dotted path: a settings file given on the command
    /// line or a tour's step, where a misspelt key would otherwise do
    /// nothing.
    Refuse,
}

/// Why a state could not be read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ReadError {
    /// Too long, not JSON, or not a state, in one line.
    Invalid(String),
    /// A key the state has not ([`Keys::Refuse`]), as a dotted path.
    UnknownKey(String),
}

/// The keys that make a JSON object a whole state rather than its
/// settings: the state's own fields, taken from the type.
fn is_whole(v: &serde_json::Value) -> bool {
    let fields = serde_json::to_value(State::default()).unwrap_or_default();
    fields
        .as_object()
        .is_some_and(|f| f.keys().any(|k| v.get(k).is_some()))
}

/// The one reader of a state's JSON value, for links, settings files, the
/// saved state and tours: the whole persisted state (`{"settings": …,
/// "mode": …, "plan": …}`, what the browser puts in a shared link) or just
/// its settings object; missing fields take their defaults.
///
/// # Errors
/// Not a state, or (with [`Keys::Refuse`]) a key it does not have.
pub fn read_value(given: &serde_json::Value, keys: Keys) -> Result<State, ReadError> {
    let invalid = |e: serde_json::Error| ReadError::Invalid(one_line(&e.to_string()));
    let whole = is_whole(given);
    let state = if whole {
        State::deserialize(given).map_err(invalid)?
    } else {
        let settings = Settings::deserialize(given).map_err(invalid)?;
        State {
            settings,
            ..State::default()
        }
    };
    if keys == Keys::Refuse {
        if !given.is_object() {
            return Err(ReadError::Invalid("not a JSON object".into()));
        }
        let back = serde_json::to_value(&state).map_err(invalid)?;
        let back = if whole {
            back
        } else {
            back.get("settings").cloned().unwrap_or_default()
        };
        // The settings' fields of the versions before are read (legacy.rs),
        // not written back: they are known keys.
        let mut given = given.clone();
        let settings = if whole {
            given.get_mut("settings")
        } else {
            Some(&mut given)
        };
        if let Some(serde_json::Value::Object(m)) = settings {
            for k in super::model::legacy::FIELDS {
                m.remove(k);
            }
        }
        if let Some(path) = unknown_key(&given, &back, "") {
            return Err(ReadError::UnknownKey(path));
        }
    }
    Ok(state)
}

/// [`read_value`] of a state's text, within [`MAX_STATE_BYTES`].
///
/// # Errors
/// Too long, not JSON, or as [`read_value`], in one line.
pub fn read(text: &str, keys: Keys) -> Result<State, String> {
    read_within(text, MAX_STATE_BYTES, keys)
}

/// [`read`] within `bound` bytes.
fn read_within(text: &str, bound: usize, keys: Keys) -> Result<State, String> {
    read_value(&state_value(text, bound)?, keys).map_err(|e| match e {
        ReadError::Invalid(e) => e,
        ReadError::UnknownKey(path) => format!("no such field: {path}"),
    })
}

/// A state from JSON, leniently ([`Keys::Ignore`]): a link's or a
/// saved one.
///
/// # Errors
/// Not JSON, or not a state.
pub fn parse_state(text: &str) -> Result<State, String> {
    read(text, Keys::Ignore)
}

/// A state's text as JSON, within `bound` bytes.
fn state_value(text: &str, bound: usize) -> Result<serde_json::Value, String> {
    if text.len() > bound {
        return Err(format!(
            "the state is {} bytes, at most {bound}",
            text.len()
        ));
    }
    serde_json::from_str(text).map_err(|e| one_line(&e.to_string()))
}

/// A state from JSON, strictly ([`Keys::Refuse`]): a settings file given
/// on the command line.
///
/// # Errors
/// As [`parse_state`], and the first unknown key as a dotted path.
pub fn parse_state_strict(text: &str) -> Result<State, String> {
    read(text, Keys::Refuse)
}

/// The first key of `given` that the state read from it does not write
/// back (a field it does not have), as a dotted path.
fn unknown_key(given: &serde_json::Value, back: &serde_json::Value, at: &str) -> Option<String> {
    use serde_json::Value;
    let (Value::Object(g), Value::Object(b)) = (given, back) else {
        return None;
    };
    g.iter().find_map(|(k, v)| {
        let path = if at.is_empty() {
            k.clone()
        } else {
            format!("{at}.{k}")
        };
        match b.get(k) {
            None => Some(path),
            Some(w) => unknown_key(v, w, &path),
        }
    })
}

/// Longest state text read from a file or a link: 1 MB. A full state
/// without mechanism files is about 7 KB; a saved state names its files'
/// texts by their id (app/persist.rs), a link carries them within
/// [`super::persist::MAX_LINK_CHARS`].
pub const MAX_STATE_BYTES: usize = 1_000_000;

/// Longest saved state read: one that carries its files' texts (an older
/// version saved them in it, and a store that refuses a text leaves it
/// there) fits: [`MAX_STATE_BYTES`] and [`super::model::MAX_FILES`] files
/// of [`crate::described::MAX_FILE`] bytes, each at most twice as long
/// as a JSON string.
pub const MAX_SAVED_STATE_BYTES: usize =
    MAX_STATE_BYTES + 2 * super::model::MAX_FILES * crate::described::MAX_FILE;

/// The saved state, checked like a loaded one but within
/// [`MAX_SAVED_STATE_BYTES`]: JSON (what the app saves), or on the desktop
/// the RON an older version saved. Its files' texts named by their id
/// are taken from the store by [`super::model::Settings::resolve_files`].
///
/// # Errors
/// Too long, or not a state, in one line.
pub fn saved_state(text: &str) -> Result<State, String> {
    #[cfg(not(target_arch = "wasm32"))]
    if text.len() <= MAX_SAVED_STATE_BYTES && !text.trim_start().starts_with('{') {
        return ron::from_str(text).map_err(|e| one_line(&e.to_string()));
    }
    read_within(text, MAX_SAVED_STATE_BYTES, Keys::Ignore)
}

/// The setup in a page's URL fragment (`#s=<JSON, URI-encoded>`, what the
/// browser's share writes): `None` when the fragment holds none.
///
/// # Errors
/// Bad percent-encoding, text that is not UTF-8, too long, or not a state.
pub fn state_from_fragment(hash: &str) -> Option<Result<State, String>> {
    let encoded = hash.strip_prefix('#').unwrap_or(hash).strip_prefix("s=")?;
    Some(percent_decode(encoded).and_then(|json| parse_state(&json)))
}

/// `decodeURIComponent`: `%XX` escapes to bytes, then UTF-8.
fn percent_decode(s: &str) -> Result<String, String> {
    if s.len() > 3 * MAX_STATE_BYTES {
        return Err(format!(
            "the link's setup is {} bytes, at most {}",
            s.len(),
            3 * MAX_STATE_BYTES
        ));
    }
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = b
                .get(i + 1..i + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("bad percent-escape at byte {i} of the link's setup"))?;
            out.push(hex);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| "the link's setup is not UTF-8".to_owned())
}

/// An error message as one line of at most 200 characters.
fn one_line(s: &str) -> String {
    crate::error::one_line(s, 200)
}

/// Key of the persisted state (JSON): in eframe's storage on the desktop,
/// in the page's localStorage in the browser.
pub const STORAGE_KEY: &str = "manipulab-v2";

/// Key of the state an older version saved (RON; read on the desktop when
/// there is no newer one).
#[cfg(not(target_arch = "wasm32"))]
pub(super) const LEGACY_STORAGE_KEY: &str = "manipulab-v1";

/// The persisted state: everything the user sets, and nothing else. Saved
/// by eframe, put in the page's URL, loaded with `--settings`, restored by
/// *Reset to defaults* — always as one value. Missing fields take their
/// defaults (`#[serde(default)]`), so older files still load.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct State {
    /// Robot, pose, limits, geometry and the velocity view's toggles.
    pub settings: Settings,
    /// Robot-view camera (`None`: the default view).
    pub robot_camera: Option<OrbitCamera>,
    /// Velocity-view camera (`None`: framed to the polytope on the first
    /// frame).
    pub velocity_camera: Option<OrbitCamera>,
    /// Concepts, Explore or Plan.
    pub mode: Mode,
    /// The planning setup.
    pub plan: PlanSpec,
    /// The Concepts view's example and its settings.
    pub concepts: concepts::ConceptSettings,
    /// The design atlas's setup (and whether its window is open).
    pub atlas: atlas::AtlasSetup,
    /// The UI scale (egui's zoom factor; also Ctrl +/−), for projectors.
    pub ui_scale: UiScale,
    /// Light, dark, or the system's.
    pub theme: Theme,
    /// Whether the sweeps play on their own: the system's wish (the
    /// browser's `prefers-reduced-motion`), or chosen.
    pub motion: Motion,
}

/// Motion: the sweeps' autoplay (and a tour step's) follows the system's
/// `prefers-reduced-motion` until one is chosen. Natively there is no
/// portable query of that wish: `System` plays.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Motion {
    /// Follow the system (the browser's `prefers-reduced-motion`).
    #[default]
    System,
    /// Nothing moves on its own: a sweep plays when its "play" is checked.
    Reduced,
    /// The sweeps play when shown.
    Full,
}

/// The colour theme: the system's until one is chosen.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Theme {
    /// Follow the system (the browser's `prefers-color-scheme`).
    #[default]
    System,
    /// Light.
    Light,
    /// Dark.
    Dark,
}

impl Theme {
    pub(super) fn preference(self) -> egui::ThemePreference {
        match self {
            Self::System => egui::ThemePreference::System,
            Self::Light => egui::ThemePreference::Light,
            Self::Dark => egui::ThemePreference::Dark,
        }
    }
}

/// The UI scale: egui's zoom factor, within [`UiScale::RANGE`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct UiScale(pub f32);

impl Default for UiScale {
    fn default() -> Self {
        Self(1.0)
    }
}

impl UiScale {
    /// The scales offered: half to three times the default size.
    pub const RANGE: std::ops::RangeInclusive<f32> = 0.5..=3.0;

    /// In range; a non-finite scale (from a file or a link) is the default.
    pub fn repaired(self) -> Self {
        if self.0.is_finite() {
            Self(self.0.clamp(*Self::RANGE.start(), *Self::RANGE.end()))
        } else {
            Self::default()
        }
    }
}

/// The app's modes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    /// The planar examples of the paper's sec. 3 (Fig. 1–2).
    Concepts,
    /// Both mechanisms, their polytopes and indices.
    #[default]
    Explore,
    /// The PU-3RPR's trajectory planning (DP, GA-DP).
    Plan,
}
