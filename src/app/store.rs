//! The store of the saved state's mechanism file texts ([`TextStore`]),
//! each kept once under its [`FileText::id`]: natively a folder beside
//! eframe's `app.ron` ([`DirStore`]), in the browser the page's
//! localStorage (web/src/lib.rs), in memory for tests ([`MemoryStore`]);
//! and its bounds: at most [`MAX_STORED`] texts and [`MAX_STORED_BYTES`],
//! the least recently used going first, never one the state being saved
//! names ([`keep_texts`]). What the saved state and the link hold is in
//! `persist.rs`.

use super::file_text::FileText;

/// The most texts a store keeps: the app's 16 files
/// ([`super::model::MAX_FILES`]) twice over (other windows or tabs, other
/// states' files).
pub const MAX_STORED: usize = 32;

/// The most bytes a store keeps: [`MAX_STORED`] files of the largest size.
pub const MAX_STORED_BYTES: u64 = MAX_STORED as u64 * crate::described::MAX_FILE as u64;

/// A text in a store: its id, its size and when it was last used (any
/// clock that only grows; seconds or milliseconds since 1970).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Stored {
    /// Its [`FileText::id`].
    pub id: String,
    /// Its size (bytes, or characters in the browser).
    pub bytes: u64,
    /// When it was last stored or used.
    pub used: u64,
}

/// Where the texts of the files a saved state names are kept, each under
/// its [`FileText::id`].
pub trait TextStore {
    /// Where it is, in words (a folder, "this browser's storage").
    fn place(&self) -> String;
    /// The text stored under `id`, if any.
    ///
    /// # Errors
    /// Not an id, or the store cannot be read, in one line.
    fn get(&self, id: &str) -> Result<Option<String>, String>;
    /// Whether a text is stored under `id`.
    fn has(&self, id: &str) -> bool;
    /// Store `text` under `id`.
    ///
    /// # Errors
    /// The store is full or cannot be written, in one line.
    fn put(&mut self, id: &str, text: &str) -> Result<(), String>;
    /// Mark the text under `id` as used now.
    fn touch(&mut self, id: &str);
    /// Forget the text under `id`.
    fn remove(&mut self, id: &str);
    /// Everything stored.
    fn list(&self) -> Vec<Stored>;
}

/// Whether `id` has the shape of a [`FileText::id`]: 16 hexadecimal
/// digits, `-`, the length in decimal (so that an id from a link or a
/// hand-edited state never names a path).
pub fn is_id(id: &str) -> bool {
    let Some((h, n)) = id.split_once('-') else {
        return false;
    };
    h.len() == 16
        && h.bytes()
            .all(|b| b.is_ascii_hexdigit() && !b.is_ascii_uppercase())
        && (1..=8).contains(&n.len())
        && n.bytes().all(|b| b.is_ascii_digit())
}

/// Keep `texts` in `store` (each stored once; a stored one marked as
/// used), then keep the store within its bounds. A text the store refuses
/// (full) is retried once the least recently used others are gone. The
/// ids kept and, for each text that could not be, its id and why.
pub fn keep_texts(
    store: &mut dyn TextStore,
    texts: &[&FileText],
) -> (Vec<String>, Vec<(String, String)>) {
    let keep: Vec<String> = texts.iter().map(|t| t.id()).collect();
    let mut kept = Vec::new();
    let mut failed = Vec::new();
    for (t, id) in texts.iter().zip(&keep) {
        if store.has(id) {
            store.touch(id);
            kept.push(id.clone());
            continue;
        }
        let mut outcome = store.put(id, t);
        // Full (the browser's quota): make room, oldest first.
        while outcome.is_err() {
            let all = store.list();
            let Some(k) = oldest(&all, &keep) else { break };
            store.remove(&all[k].id);
            outcome = store.put(id, t);
        }
        match outcome {
            Ok(()) => kept.push(id.clone()),
            Err(e) => failed.push((id.clone(), e)),
        }
    }
    evict(store, &keep);
    (kept, failed)
}

/// The least recently used of `all` that is not one of `keep`.
fn oldest(all: &[Stored], keep: &[String]) -> Option<usize> {
    all.iter()
        .enumerate()
        .filter(|(_, s)| !keep.contains(&s.id))
        .min_by(|(_, a), (_, b)| a.used.cmp(&b.used).then_with(|| a.id.cmp(&b.id)))
        .map(|(k, _)| k)
}

/// Forget the least recently used texts, never one of `keep`, until the
/// store holds at most [`MAX_STORED`] texts and [`MAX_STORED_BYTES`].
pub fn evict(store: &mut dyn TextStore, keep: &[String]) {
    let mut all = store.list();
    let mut bytes: u64 = all.iter().map(|s| s.bytes).sum();
    while all.len() > MAX_STORED || bytes > MAX_STORED_BYTES {
        let Some(k) = oldest(&all, keep) else { break };
        let s = all.swap_remove(k);
        store.remove(&s.id);
        bytes = bytes.saturating_sub(s.bytes);
    }
}

/// A store in memory (tests; a host without storage).
#[derive(Default)]
pub struct MemoryStore {
    texts: std::collections::BTreeMap<String, (String, u64)>,
    clock: u64,
}

impl TextStore for MemoryStore {
    fn place(&self) -> String {
        "the memory store".into()
    }
    fn get(&self, id: &str) -> Result<Option<String>, String> {
        Ok(self.texts.get(id).map(|(t, _)| t.clone()))
    }
    fn has(&self, id: &str) -> bool {
        self.texts.contains_key(id)
    }
    fn put(&mut self, id: &str, text: &str) -> Result<(), String> {
        self.clock += 1;
        self.texts
            .insert(id.to_owned(), (text.to_owned(), self.clock));
        Ok(())
    }
    fn touch(&mut self, id: &str) {
        self.clock += 1;
        if let Some(e) = self.texts.get_mut(id) {
            e.1 = self.clock;
        }
    }
    fn remove(&mut self, id: &str) {
        self.texts.remove(id);
    }
    fn list(&self) -> Vec<Stored> {
        self.texts
            .iter()
            .map(|(id, (t, used))| Stored {
                id: id.clone(),
                bytes: t.len() as u64,
                used: *used,
            })
            .collect()
    }
}

/// The texts in a folder, one file `<id>.toml` each (natively: beside
/// eframe's `app.ron`).
#[cfg(not(target_arch = "wasm32"))]
pub struct DirStore {
    dir: std::path::PathBuf,
}

#[cfg(not(target_arch = "wasm32"))]
impl DirStore {
    /// The store in `dir` (made when the first text is stored).
    pub fn new(dir: impl Into<std::path::PathBuf>) -> Self {
        Self { dir: dir.into() }
    }

    /// The folder beside eframe's storage of the app `app_id`
    /// (`~/.local/share/manipulab/mechanism-files` on Linux).
    pub fn beside(storage: &std::path::Path) -> Self {
        Self::new(storage.join("mechanism-files"))
    }

    fn path(&self, id: &str) -> Result<std::path::PathBuf, String> {
        if is_id(id) {
            Ok(self.dir.join(format!("{id}.toml")))
        } else {
            Err(format!(
                "{:?} is not a text's id",
                crate::error::one_line(id, 40)
            ))
        }
    }
}

#[cfg(not(target_arch = "wasm32"))]
impl TextStore for DirStore {
    fn place(&self) -> String {
        self.dir.display().to_string()
    }

    fn get(&self, id: &str) -> Result<Option<String>, String> {
        let path = self.path(id)?;
        if !path.is_file() {
            return Ok(None);
        }
        crate::textfile::read_bounded(&path, crate::described::MAX_FILE)
            .map(Some)
            .map_err(|e| format!("{}: {e}", path.display()))
    }

    fn has(&self, id: &str) -> bool {
        self.path(id).is_ok_and(|p| p.is_file())
    }

    fn put(&mut self, id: &str, text: &str) -> Result<(), String> {
        let path = self.path(id)?;
        let err = |e: std::io::Error| format!("cannot store {}: {e}", path.display());
        std::fs::create_dir_all(&self.dir).map_err(err)?;
        // Written whole, then renamed: a text is there complete or not at
        // all.
        let part = self.dir.join(format!(".{id}.part"));
        std::fs::write(&part, text).map_err(err)?;
        std::fs::rename(&part, &path).map_err(err)
    }

    fn touch(&mut self, id: &str) {
        if let Ok(p) = self.path(id)
            && let Ok(f) = std::fs::File::options().append(true).open(p)
        {
            let _ = f.set_modified(std::time::SystemTime::now());
        }
    }

    fn remove(&mut self, id: &str) {
        if let Ok(p) = self.path(id) {
            let _ = std::fs::remove_file(p);
        }
    }

    fn list(&self) -> Vec<Stored> {
        let Ok(entries) = std::fs::read_dir(&self.dir) else {
            return Vec::new();
        };
        entries
            .filter_map(|e| {
                let e = e.ok()?;
                let name = e.file_name().into_string().ok()?;
                let id = name.strip_suffix(".toml")?;
                if !is_id(id) {
                    return None;
                }
                let meta = e.metadata().ok()?;
                let used = meta
                    .modified()
                    .ok()
                    .and_then(|t| t.duration_since(std::time::UNIX_EPOCH).ok())
                    .map_or(0, |d| d.as_secs());
                Some(Stored {
                    id: id.to_owned(),
                    bytes: meta.len(),
                    used,
                })
            })
            .take(4 * MAX_STORED)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(k: usize, bytes: usize) -> FileText {
        FileText::new(format!("# {k}\n{}", "x".repeat(bytes)))
    }

    #[test]
    fn the_bound_is_twice_the_apps_files() {
        assert_eq!(MAX_STORED, 2 * super::super::model::MAX_FILES);
    }

    #[test]
    fn ids_are_checked_before_they_name_a_file() {
        let t = text(0, 10);
        assert!(is_id(&t.id()));
        for bad in [
            "",
            "../app.ron",
            "0123456789abcdef",
            "0123456789ABCDEF-1",
            "0123456789abcdef-",
        ] {
            assert!(!is_id(bad), "{bad}");
        }
    }

    #[test]
    fn the_store_keeps_the_states_texts_and_forgets_the_oldest_beyond_its_bound() {
        let mut store = MemoryStore::default();
        let all: Vec<FileText> = (0..MAX_STORED + 5).map(|k| text(k, 10)).collect();
        for t in &all {
            let (kept, failed) = keep_texts(&mut store, &[t, &all[0]]);
            assert!(failed.is_empty());
            assert_eq!(kept.len(), 2);
        }
        let ids: Vec<String> = store.list().into_iter().map(|s| s.id).collect();
        assert_eq!(ids.len(), MAX_STORED);
        // The first, used by every state, stays; the oldest others go.
        assert!(ids.contains(&all[0].id()));
        assert!(!ids.contains(&all[1].id()));
        assert!(ids.contains(&all[MAX_STORED + 4].id()));
        // Stored once: keeping it again writes nothing new.
        let n = store.list().len();
        keep_texts(&mut store, &[&all[0]]);
        assert_eq!(store.list().len(), n);
    }
}
