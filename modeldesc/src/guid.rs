//! The GUID of a model description: FNV-1a (128 bit) of its content,
//! written as a UUID. The same description always gives the same GUID, and
//! any change to a variable, unit or capability gives another.

const FNV128_OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
const FNV128_PRIME: u128 = 0x0000000001000000000000000000013B;

/// FNV-1a, 128 bit.
pub fn fnv1a_128(bytes: &[u8]) -> u128 {
    bytes.iter().fold(FNV128_OFFSET, |h, &b| {
        (h ^ u128::from(b)).wrapping_mul(FNV128_PRIME)
    })
}

/// `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}` from the hash of the content.
pub fn from_hash(hash: u128) -> String {
    let h = format!("{hash:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_128_matches_the_published_test_vectors() {
        // Empty input hashes to the offset basis; "a" is the reference value
        // of the FNV authors' test suite.
        assert_eq!(fnv1a_128(b""), FNV128_OFFSET);
        assert_eq!(fnv1a_128(b"a"), 0xd228cb696f1a8caf78912b704e4a8964);
    }

    #[test]
    fn guid_has_uuid_shape_and_depends_on_content() {
        let g = from_hash(fnv1a_128(b"x"));
        assert_eq!(g.len(), 38);
        assert_eq!(g.matches('-').count(), 4);
        assert_ne!(g, from_hash(fnv1a_128(b"y")));
    }
}
