//! Stable hashes that tie results files and case ids to what made them.

use serde::Serialize;

/// FNV-1a (64-bit): tiny, and fixed by specification, so hashes stay equal across builds and
/// platforms (std's hashers promise neither). It guards against mix-ups, not forgery.
#[derive(Debug, Clone, Copy)]
pub struct Fnv1a(u64);

impl Default for Fnv1a {
    fn default() -> Self {
        Fnv1a(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv1a {
    /// Feeds one field; fields are separated, so `("ab", "c")` and `("a", "bc")` differ.
    pub fn write(&mut self, bytes: &[u8]) {
        self.update(bytes);
        // The trailing 0xff never occurs in UTF-8.
        self.update(&[0xff]);
    }

    /// The FNV-1a step over raw bytes.
    fn update(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }

    /// The hash as 16 hex digits.
    pub fn hex(&self) -> String {
        format!("{:016x}", self.0)
    }
}

/// The hash of anything serialisable, through its canonical JSON.
pub fn content_hash(value: &impl Serialize) -> String {
    let mut hash = Fnv1a::default();
    hash.write(
        serde_json::to_string(value)
            .expect("problem values serialise to JSON")
            .as_bytes(),
    );
    hash.hex()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn raw(bytes: &[u8]) -> String {
        let mut h = Fnv1a::default();
        h.update(bytes);
        h.hex()
    }

    #[test]
    fn raw_bytes_give_the_published_fnv1a_64_test_vectors() {
        // The FNV-1a 64-bit vectors of the FNV reference test suite (Fowler, Noll, Vo).
        assert_eq!(raw(b""), "cbf29ce484222325");
        assert_eq!(raw(b"a"), "af63dc4c8601ec8c");
        assert_eq!(raw(b"foobar"), "85944171f73967e8");
    }

    #[test]
    fn hex_is_sixteen_lowercase_digits_with_leading_zeros() {
        assert_eq!(Fnv1a(0xab).hex(), "00000000000000ab");
        assert_eq!(Fnv1a(u64::MAX).hex(), "ffffffffffffffff");
    }

    #[test]
    fn a_field_is_its_bytes_then_0xff_so_fields_are_separated() {
        let of = |parts: &[&str]| {
            let mut h = Fnv1a::default();
            for p in parts {
                h.write(p.as_bytes());
            }
            h.hex()
        };
        assert_eq!(of(&["foobar"]), raw(b"foobar\xff"));
        assert_eq!(of(&["ab", "c"]), raw(b"ab\xffc\xff"));
        assert_ne!(of(&["ab", "c"]), of(&["a", "bc"]));
    }
}
