//! A mechanism file's text as the app holds it ([`FileText`]): shared,
//! never copied, and known by an id computed once, so that a file's size
//! costs nothing per frame or per plot sample (issue #34). The settings,
//! the derived state's keys and the plot jobs' keys are clones of one
//! another: each clone of a text is a pointer, each comparison of two
//! texts is of their pointers, and the compiled mechanisms are looked up by
//! the text's identity (`model.rs`), not by its contents.
//!
//! Each distinct text is held once: [`FileText::new`] hashes the text and
//! hands out the one already held when its contents are the same (a
//! collision of the hash is told apart by comparing the texts, there).

use std::cell::Cell;
use std::fmt;
use std::sync::{Arc, Mutex, OnceLock, PoisonError, Weak};

use serde::{Deserialize, Deserializer, Serialize, Serializer};

struct Inner {
    text: Box<str>,
    hash: u64,
    /// The characters of the text in a link: its JSON string,
    /// URI-encoded ([`FileText::link_chars`]), computed when first asked.
    link_chars: OnceLock<usize>,
}

/// A mechanism file's text, shared: a clone is a pointer, equality is
/// first of pointers, and [`FileText::id`] names it by a 64-bit hash of its
/// contents and its length. Serialised as the string itself.
#[derive(Clone)]
pub struct FileText(Arc<Inner>);

thread_local! {
    /// Reads of a whole text on this thread (hashing, comparing contents,
    /// serialising, measuring for a link): what the tests count.
    static READS: Cell<u64> = const { Cell::new(0) };
}

fn read_once() {
    READS.with(|r| r.set(r.get() + 1));
}

/// The texts held, to hand out the same one for the same contents.
static HELD: Mutex<Vec<Weak<Inner>>> = Mutex::new(Vec::new());

/// FNV-1a, 64 bits: the same id on every platform and in every build
/// (about 1 ms for 1 MB, once per text).
fn hash(text: &str) -> u64 {
    const PRIME: u64 = 0x0100_0000_01b3;
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.as_bytes() {
        h = (h ^ u64::from(*b)).wrapping_mul(PRIME);
    }
    h
}

impl FileText {
    /// The text, hashed once and shared with any other of the same
    /// contents.
    pub fn new(text: impl Into<String>) -> Self {
        let text: String = text.into();
        if text.is_empty() {
            return Self::default();
        }
        read_once();
        let h = hash(&text);
        let mut held = HELD.lock().unwrap_or_else(PoisonError::into_inner);
        held.retain(|w| w.strong_count() > 0);
        for w in held.iter() {
            if let Some(t) = w.upgrade()
                && t.hash == h
                && t.text.len() == text.len()
            {
                read_once();
                if *t.text == *text {
                    return Self(t);
                }
            }
        }
        let inner = Arc::new(Inner {
            text: text.into_boxed_str(),
            hash: h,
            link_chars: OnceLock::new(),
        });
        held.push(Arc::downgrade(&inner));
        Self(inner)
    }

    /// The text (counted as a read of it: nothing per frame asks for it).
    pub fn as_str(&self) -> &str {
        read_once();
        &self.0.text
    }

    /// Its length in bytes (not a read of it).
    pub fn len(&self) -> usize {
        self.0.text.len()
    }

    /// Whether it is empty (not a read of it).
    pub fn is_empty(&self) -> bool {
        self.0.text.is_empty()
    }

    /// Its name in a store: the hash of its contents and its length
    /// (`0123456789abcdef-4081`).
    pub fn id(&self) -> String {
        format!("{:016x}-{}", self.0.hash, self.0.text.len())
    }

    /// Whether `id` is of a text with these contents: the store's check
    /// of what it read (the hash, recomputed, and the length).
    pub fn has_id(text: &str, id: &str) -> bool {
        read_once();
        format!("{:016x}-{}", hash(text), text.len()) == id
    }

    /// Whether both are the one text held (what every lookup compares).
    pub fn same(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }

    /// The characters its JSON string takes in a link (URI-encoded as
    /// `encodeURIComponent` does), measured once.
    pub fn link_chars(&self) -> usize {
        *self.0.link_chars.get_or_init(|| {
            read_once();
            let json = serde_json::to_string(&*self.0.text).unwrap_or_default();
            uri_component_chars(&json)
        })
    }

    /// How many times this thread has read a whole text (hashed it,
    /// compared it with another, serialised or measured it, or asked for
    /// it: [`Self::as_str`], `Deref`).
    pub fn reads_on_this_thread() -> u64 {
        READS.with(Cell::get)
    }
}

/// The length of `s` URI-encoded as JavaScript's `encodeURIComponent`
/// does: ASCII letters, digits and `-_.!~*'()` as they are, every other
/// byte of its UTF-8 as `%XX`.
pub fn uri_component_chars(s: &str) -> usize {
    s.bytes()
        .map(|b| {
            if b.is_ascii_alphanumeric() || b"-_.!~*'()".contains(&b) {
                1
            } else {
                3
            }
        })
        .sum()
}

impl Default for FileText {
    /// The empty text (one, shared).
    fn default() -> Self {
        static EMPTY: OnceLock<FileText> = OnceLock::new();
        EMPTY
            .get_or_init(|| {
                Self(Arc::new(Inner {
                    text: Box::from(""),
                    hash: hash(""),
                    link_chars: OnceLock::new(),
                }))
            })
            .clone()
    }
}

impl std::ops::Deref for FileText {
    type Target = str;
    fn deref(&self) -> &str {
        self.as_str()
    }
}

impl AsRef<str> for FileText {
    fn as_ref(&self) -> &str {
        self.as_str()
    }
}

impl From<&str> for FileText {
    fn from(s: &str) -> Self {
        Self::new(s)
    }
}

impl From<String> for FileText {
    fn from(s: String) -> Self {
        Self::new(s)
    }
}

impl PartialEq for FileText {
    fn eq(&self, other: &Self) -> bool {
        if self.same(other) {
            return true;
        }
        if self.0.hash != other.0.hash || self.0.text.len() != other.0.text.len() {
            return false;
        }
        read_once();
        self.0.text == other.0.text
    }
}

impl PartialEq<str> for FileText {
    fn eq(&self, other: &str) -> bool {
        if self.0.text.len() != other.len() {
            return false;
        }
        read_once();
        *self.0.text == *other
    }
}

impl PartialEq<String> for FileText {
    fn eq(&self, other: &String) -> bool {
        *self == **other
    }
}

impl PartialEq<&str> for FileText {
    fn eq(&self, other: &&str) -> bool {
        *self == **other
    }
}

impl fmt::Debug for FileText {
    /// Its id, not its text (a state's `Debug` stays short).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "FileText({})", self.id())
    }
}

impl fmt::Display for FileText {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl Serialize for FileText {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        read_once();
        s.serialize_str(&self.0.text)
    }
}

impl<'de> Deserialize<'de> for FileText {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        String::deserialize(d).map(Self::new)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_contents_are_one_text_and_clones_read_nothing() {
        let a = FileText::new("name = \"a\"\n".repeat(1000));
        let b = FileText::new("name = \"a\"\n".repeat(1000));
        assert!(a.same(&b), "two texts of the same contents are held once");
        let c = FileText::new("name = \"b\"\n".repeat(1000));
        assert!(!a.same(&c) && a != c);
        assert_eq!(a.id(), b.id());
        assert_ne!(a.id(), c.id());
        assert!(FileText::has_id(&a, &a.id()));
        assert!(!FileText::has_id(&c, &a.id()));
        let before = FileText::reads_on_this_thread();
        let d = a.clone();
        assert!(d == a && d.same(&a));
        assert_eq!(FileText::reads_on_this_thread(), before);
        assert!(format!("{a:?}").len() < 40);
    }

    #[test]
    fn the_link_length_is_encode_uri_components() {
        assert_eq!(uri_component_chars("a-b_c.d!e~f*g'h(i)j"), 19);
        assert_eq!(
            uri_component_chars("a b=\"c\"\n"),
            1 + 3 + 1 + 3 + 3 + 1 + 3 + 3
        );
        assert_eq!(uri_component_chars("φ"), 6);
        // The JSON string's quotes and escapes count: "a\nb" is 6
        // characters, the quotes and the backslash encoded.
        assert_eq!(FileText::new("a\nb").link_chars(), 3 + 1 + 3 + 1 + 1 + 3);
    }

    #[test]
    fn it_serialises_as_its_string() {
        let t = FileText::new("x = 1\n");
        let json = serde_json::to_string(&t).unwrap();
        assert_eq!(json, "\"x = 1\\n\"");
        let back: FileText = serde_json::from_str(&json).unwrap();
        assert!(back.same(&t));
    }
}
