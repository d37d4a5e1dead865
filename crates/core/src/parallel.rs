//! How work spreads over cores, chosen in one place: on every core (rayon)
//! with the `parallel` feature (native builds), on the calling thread
//! without it (the browser: a Web Worker has one thread; the worker client
//! spreads jobs instead).

/// `f` over `range`, in order: on every core when `spread`, else on the
/// calling thread.
pub fn map<T: Send>(
    range: std::ops::Range<usize>,
    spread: bool,
    f: impl Fn(usize) -> T + Sync + Send,
) -> Vec<T> {
    #[cfg(feature = "parallel")]
    if spread {
        use rayon::prelude::*;
        return range.into_par_iter().map(f).collect();
    }
    let _ = spread;
    range.map(f).collect()
}

/// [`map`] over the items of a slice.
pub fn map_slice<I: Sync, T: Send>(
    items: &[I],
    spread: bool,
    f: impl Fn(&I) -> T + Sync + Send,
) -> Vec<T> {
    map(0..items.len(), spread, |i| f(&items[i]))
}
