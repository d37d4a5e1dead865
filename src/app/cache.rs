//! The one cache type of the app's derived data: a value kept with the key
//! it was made from, made again only when the key changes (the Concepts
//! figure, the index map's, the atlas map's and the meshgrid's textures).

/// A value and the key it was made from.
pub struct Keyed<K, V>(Option<(K, V)>);

impl<K, V> Default for Keyed<K, V> {
    fn default() -> Self {
        Self(None)
    }
}

impl<K: PartialEq, V> Keyed<K, V> {
    /// The value, if any.
    pub fn get(&self) -> Option<&V> {
        self.0.as_ref().map(|(_, v)| v)
    }

    /// Whether the value is `key`'s.
    pub fn holds(&self, key: &K) -> bool {
        self.0.as_ref().is_some_and(|(k, _)| k == key)
    }

    /// The value of `key`: the one kept if it is that key's, else what
    /// `make` makes from the old value (so a texture is updated in place).
    pub fn get_or_update(&mut self, key: K, make: impl FnOnce(Option<V>) -> V) -> &V {
        if !self.holds(&key) {
            let old = self.0.take().map(|(_, v)| v);
            self.0 = Some((key, make(old)));
        }
        match &self.0 {
            Some((_, v)) => v,
            None => unreachable!("the value was just made"),
        }
    }

    /// Forget the value (a texture of a lost GPU).
    pub fn clear(&mut self) {
        self.0 = None;
    }
}

/// A heat map's texture and the range of the values its colours span.
pub struct Heat {
    /// The texture.
    pub texture: egui::TextureHandle,
    /// The values' range.
    pub range: (f64, f64),
}

/// Show `image` (its pixels and value range) as `key`'s heat map in `slot`:
/// the old texture's pixels replaced, or a texture named `name` made.
pub fn show_heat<K: PartialEq>(
    slot: &mut Keyed<K, Heat>,
    ctx: &egui::Context,
    name: &str,
    key: K,
    (image, lo, hi): (egui::ColorImage, f64, f64),
) {
    slot.get_or_update(key, |old| match old {
        Some(mut h) => {
            h.texture.set(image, egui::TextureOptions::NEAREST);
            h.range = (lo, hi);
            h
        }
        None => Heat {
            texture: ctx.load_texture(name, image, egui::TextureOptions::NEAREST),
            range: (lo, hi),
        },
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_value_is_made_again_only_when_its_key_changes() {
        let mut c: Keyed<u32, Vec<u32>> = Keyed::default();
        let mut made = 0;
        for key in [1, 1, 2, 2, 1] {
            c.get_or_update(key, |old| {
                made += 1;
                let mut v = old.unwrap_or_default();
                v.push(key);
                v
            });
        }
        assert_eq!(made, 3);
        assert_eq!(c.get(), Some(&vec![1, 2, 1]));
        assert!(c.holds(&1) && !c.holds(&2));
        c.clear();
        assert!(c.get().is_none());
    }
}
