//! Text files read through a bounded reader: at most a given number of
//! bytes is ever read, whatever the file says its size is (a device such
//! as `/dev/zero` reports 0 and never ends).

use std::io::Read as _;

/// The text of the file at `path`, if it holds at most `max` bytes of
/// UTF-8.
///
/// # Errors
/// One line: the file cannot be opened or read, is longer than `max`
/// bytes (reading stops at `max + 1`), or is not UTF-8.
pub fn read_bounded(path: &std::path::Path, max: usize) -> Result<String, String> {
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut bytes = Vec::new();
    let limit = u64::try_from(max).unwrap_or(u64::MAX).saturating_add(1);
    file.take(limit)
        .read_to_end(&mut bytes)
        .map_err(|e| e.to_string())?;
    if bytes.len() > max {
        return Err(format!("longer than {max} bytes, the most read"));
    }
    String::from_utf8(bytes).map_err(|e| format!("not UTF-8 text ({e})"))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn devices_and_long_files_stop_at_the_bound() {
        #[cfg(unix)]
        for dev in ["/dev/zero", "/dev/urandom"] {
            let e = read_bounded(std::path::Path::new(dev), 1000).unwrap_err();
            assert!(
                e.contains("longer than 1000 bytes, the most read"),
                "{dev}: {e}"
            );
        }
        let dir = std::env::temp_dir().join(format!("manipulab-textfile-{}", std::process::id()));
        std::fs::write(&dir, "x".repeat(1001)).unwrap();
        assert!(read_bounded(&dir, 1000).is_err());
        assert_eq!(read_bounded(&dir, 1001).unwrap().len(), 1001);
        std::fs::write(&dir, [0xff, 0xfe]).unwrap();
        assert!(read_bounded(&dir, 10).unwrap_err().contains("UTF-8"));
        std::fs::remove_file(&dir).unwrap();
        assert!(read_bounded(&dir, 10).is_err());
    }
}
