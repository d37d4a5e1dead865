//! Names kept for the program's life, each distinct value once.
//!
//! The [`crate::mechanism::Mechanism`] trait hands out `'static` names (the
//! built-ins' are constants). A described mechanism's names come from its
//! file; they are leaked once per distinct value and found again by
//! equality, so rebuilding a mechanism with the same names (a parameter
//! change, an atlas cell, a re-evaluation in the editor) keeps nothing
//! new. What is kept grows only with the distinct names a session sees.

use std::any::Any;
use std::collections::HashSet;
use std::sync::{Mutex, PoisonError};

static STRINGS: Mutex<Option<HashSet<&'static str>>> = Mutex::new(None);
static SLICES: Mutex<Vec<&'static (dyn Any + Send + Sync)>> = Mutex::new(Vec::new());

/// `s`, kept.
pub fn str(s: &str) -> &'static str {
    let mut set = STRINGS.lock().unwrap_or_else(PoisonError::into_inner);
    let set = set.get_or_insert_with(HashSet::new);
    if let Some(&k) = set.get(s) {
        return k;
    }
    let k: &'static str = Box::leak(s.to_owned().into_boxed_str());
    set.insert(k);
    k
}

fn keep<T: PartialEq + Send + Sync + 'static>(v: T) -> &'static T {
    let mut all = SLICES.lock().unwrap_or_else(PoisonError::into_inner);
    for x in all.iter() {
        if let Some(y) = x.downcast_ref::<T>()
            && *y == v
        {
            return y;
        }
    }
    let k: &'static T = Box::leak(Box::new(v));
    all.push(k);
    k
}

/// How many distinct names and values are kept: what an edit of a file
/// adds (a number typed in the editor: nothing).
pub fn kept() -> (usize, usize) {
    let strings = STRINGS
        .lock()
        .unwrap_or_else(PoisonError::into_inner)
        .as_ref()
        .map_or(0, HashSet::len);
    let values = SLICES.lock().unwrap_or_else(PoisonError::into_inner).len();
    (strings, values)
}

/// `v`, kept.
pub fn slice<T: PartialEq + Send + Sync + 'static>(v: Vec<T>) -> &'static [T] {
    keep(v).as_slice()
}

/// A mechanism's names, kept.
pub(super) fn meta(m: super::Meta) -> &'static super::Meta {
    keep(m)
}

#[cfg(test)]
mod tests {
    #[test]
    fn equal_values_are_kept_once() {
        let a = super::str("leg 1 of a test");
        let b = super::str(&format!("leg {} of a test", 1));
        assert!(std::ptr::eq(a, b));
        let x = super::slice(vec![(1u8, 2u8)]);
        let y = super::slice(vec![(1u8, 2u8)]);
        assert!(std::ptr::eq(x, y));
    }
}
