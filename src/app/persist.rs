//! Where the saved state's mechanism files live, and what happens to a
//! saved state that cannot be read (issue #34).
//!
//! The saved state is small: it names each file's text by its id
//! ([`FileText::id`], a hash of the contents and their length) and the
//! texts are stored once each beside it, in a [`TextStore`] (`store.rs`):
//! natively a folder next to eframe's `app.ron` (`DirStore`), in the
//! browser the page's localStorage (web/src/lib.rs). A text read back is
//! checked against its id. The store keeps at most [`MAX_STORED`] texts
//! and [`MAX_STORED_BYTES`] bytes, the least recently used going first,
//! never one the state being saved names.
//!
//! A link carries a file's text only while the whole link stays within
//! [`MAX_LINK_CHARS`]; a file that does not fit is named by its id (the
//! browser that stored it opens it again), and the robot panel says so and
//! offers the file itself.
//!
//! Natively, a saved state that cannot be read is renamed beside it
//! (`app.ron.unreadable-<seconds since 1970>`, [`keep_unreadable_aside`])
//! before eframe opens it, so that the next save does not overwrite it,
//! and the notice says where it went.

use super::file_text::{FileText, uri_component_chars};
use super::state::State;

/// The longest link's setup (`#s=…`, URI-encoded characters) that carries
/// files' texts: far inside Chromium's 2 MiB address, and short enough to
/// paste into a message. A file that would take the link beyond it is
/// named by its id instead.
pub const MAX_LINK_CHARS: usize = 64 * 1024;

/// How many unreadable saved states are kept aside: the newest.
pub const MAX_ASIDE: usize = 5;

#[cfg(not(target_arch = "wasm32"))]
pub use super::store::DirStore;
pub use super::store::{
    MAX_STORED, MAX_STORED_BYTES, MemoryStore, Stored, TextStore, evict, is_id, keep_texts,
};

/// The state as JSON with the texts of the files for which `carry` is
/// false named by their id ([`super::model::MechanismFile::text_id`])
/// instead of carried. Reads no text it does not carry (a clone of the
/// state shares the texts).
pub fn state_json(state: &State, carry: impl Fn(usize, &FileText) -> bool) -> String {
    let mut s = state.clone();
    for (k, f) in s.settings.files.iter_mut().enumerate() {
        if !carry(k, &f.text) {
            f.text_id = f.text.id();
            f.text = FileText::default();
        }
    }
    serde_json::to_string(&s).unwrap_or_default()
}

/// A link's setup: the state with every file's text that fits within
/// [`MAX_LINK_CHARS`] (URI-encoded, in the files' order), the others named
/// by their id; and the files left out (their index, and the characters
/// each would take).
pub fn link_json(state: &State) -> (String, Vec<(usize, usize)>) {
    let files = &state.settings.files;
    let named = state_json(state, |_, _| false);
    // Each carried text takes its own characters and `,"text":` in
    // place of its id (`"text_id":"…",`, longer), so this is an upper
    // bound of what it adds.
    let mut room = MAX_LINK_CHARS.saturating_sub(uri_component_chars(&named));
    let mut carried = vec![false; files.len()];
    let mut left = Vec::new();
    for (k, f) in files.iter().enumerate() {
        let cost = f.text.link_chars() + uri_component_chars(",\"text\":");
        if cost <= room {
            room -= cost;
            carried[k] = true;
        } else {
            left.push((k, cost));
        }
    }
    if left.len() == files.len() {
        return (named, left);
    }
    (state_json(state, |k, _| carried[k]), left)
}

/// Seconds since 1970 (0 before it).
#[cfg(not(target_arch = "wasm32"))]
fn seconds_now() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs())
}

/// The most bytes of eframe's `app.ron` read: the saved state at its
/// bound twice (RON escapes the JSON's quotes once more) and 1 MB for
/// egui's memory and the window.
#[cfg(not(target_arch = "wasm32"))]
pub const MAX_SAVED_FILE_BYTES: usize = 2 * super::state::MAX_SAVED_STATE_BYTES + 1_000_000;

/// Before eframe reads `app.ron` (its storage, at `path`): when the file
/// or the state in it cannot be read, rename it beside itself
/// (`app.ron.unreadable-<seconds since 1970>`; the [`MAX_ASIDE`] newest
/// are kept) so that the app's next save does not overwrite it. The
/// notice line for it, or `None` when there is nothing to say (no file,
/// or a state that reads).
#[cfg(not(target_arch = "wasm32"))]
pub fn keep_unreadable_aside(path: &std::path::Path) -> Option<String> {
    if !path.exists() {
        return None;
    }
    let why = unreadable(path)?;
    let name = path.file_name()?.to_string_lossy().into_owned();
    let stem = format!("{name}.unreadable-");
    let secs = seconds_now();
    let mut aside = path.with_file_name(format!("{stem}{secs}"));
    let mut n = 1;
    while aside.exists() && n < 100 {
        aside = path.with_file_name(format!("{stem}{secs}-{n}"));
        n += 1;
    }
    if let Err(e) = std::fs::rename(path, &aside) {
        return Some(format!(
            "⚠ the saved state could not be read ({why}) nor kept aside ({e}); started from the defaults"
        ));
    }
    prune_aside(path, &stem);
    Some(format!(
        "⚠ the saved state could not be read ({why}); it is kept as {}; started from the defaults",
        aside.display()
    ))
}

/// Why the saved state at `path` cannot be read, if it cannot.
#[cfg(not(target_arch = "wasm32"))]
fn unreadable(path: &std::path::Path) -> Option<String> {
    let text = match crate::textfile::read_bounded(path, MAX_SAVED_FILE_BYTES) {
        Ok(t) => t,
        Err(e) => return Some(e),
    };
    let kv: std::collections::HashMap<String, String> = match ron::from_str(&text) {
        Ok(kv) => kv,
        Err(e) => {
            let e = crate::error::one_line(&e.to_string(), 200);
            return Some(format!("not eframe's storage: {e}"));
        }
    };
    let state = kv
        .get(super::state::STORAGE_KEY)
        .or_else(|| kv.get(super::state::LEGACY_STORAGE_KEY))?;
    super::state::saved_state(state).err()
}

/// Keep the [`MAX_ASIDE`] newest states kept aside beside `path`.
#[cfg(not(target_arch = "wasm32"))]
fn prune_aside(path: &std::path::Path, stem: &str) {
    let Some(dir) = path.parent() else { return };
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut aside: Vec<(std::time::SystemTime, std::path::PathBuf)> = entries
        .filter_map(|e| {
            let e = e.ok()?;
            let name = e.file_name().into_string().ok()?;
            if !name.starts_with(stem) {
                return None;
            }
            Some((e.metadata().ok()?.modified().ok()?, e.path()))
        })
        .collect();
    aside.sort();
    let extra = aside.len().saturating_sub(MAX_ASIDE);
    for (_, p) in aside.into_iter().take(extra) {
        let _ = std::fs::remove_file(p);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(k: usize, bytes: usize) -> FileText {
        FileText::new(format!("# {k}\n{}", "x".repeat(bytes)))
    }

    #[test]
    fn a_link_carries_the_texts_that_fit_and_names_the_others() {
        let mut state = State::default();
        state.settings.files = vec![
            super::super::model::MechanismFile {
                name: "small.toml".into(),
                text: text(1, 1000),
                ..Default::default()
            },
            super::super::model::MechanismFile {
                name: "big.toml".into(),
                text: text(2, 200_000),
                ..Default::default()
            },
        ];
        let (link, left) = link_json(&state);
        assert_eq!(left.len(), 1);
        assert_eq!(left[0].0, 1);
        assert!(uri_component_chars(&link) <= MAX_LINK_CHARS);
        let back: State = serde_json::from_str(&link).unwrap();
        assert_eq!(back.settings.files[0].text, state.settings.files[0].text);
        assert!(back.settings.files[1].text.is_empty());
        assert_eq!(
            back.settings.files[1].text_id,
            state.settings.files[1].text.id()
        );
    }
}
