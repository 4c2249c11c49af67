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
        // The trailing 0xff never occurs in UTF-8.
        for &b in bytes.iter().chain(&[0xff]) {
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

    #[test]
    fn fields_are_separated_and_the_hash_is_fixed() {
        let of = |parts: &[&str]| {
            let mut h = Fnv1a::default();
            for p in parts {
                h.write(p.as_bytes());
            }
            h.hex()
        };
        assert_ne!(of(&["ab", "c"]), of(&["a", "bc"]));
        // FNV-1a of the single byte 0xff from the standard offset basis.
        assert_eq!(
            of(&[""]),
            format!(
                "{:016x}",
                (0xcbf2_9ce4_8422_2325u64 ^ 0xff).wrapping_mul(0x0100_0000_01b3)
            )
        );
    }
}
