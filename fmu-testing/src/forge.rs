//! What a forger does to an FMU state, for the tests of the model crates:
//! change the payload of sealed bytes and seal them again (the checksum
//! recomputed, so the values are reached, not only the checksum), find a
//! section by its tag, and mutate blobs at random from a seed (the fuzz
//! test of the restore checks).

use fmu_core::snapshot::{open, seal};

/// `blob` (sealed for `guid`) with its payload changed by `edit`, sealed again.
pub fn reseal(guid: &str, blob: &[u8], edit: impl FnOnce(&mut Vec<u8>)) -> Vec<u8> {
    let mut payload = open(guid, blob).expect("an intact FMU state").to_vec();
    edit(&mut payload);
    seal(guid, &payload)
}

/// The offsets just after each tag `name` (a length-prefixed name) in `bytes`.
pub fn sections(bytes: &[u8], name: &str) -> Vec<usize> {
    let mut tag = (name.len() as u64).to_le_bytes().to_vec();
    tag.extend_from_slice(name.as_bytes());
    (bytes.windows(tag.len()).enumerate())
        .filter(|(_, w)| *w == tag)
        .map(|(i, _)| i + tag.len())
        .collect()
}

/// The offset of the first number of the run of numbers (`reals`, `words`)
/// or the count of section `name`: `index` numbers past its length
/// prefix; for a `count` section use `index` = `None`.
pub fn number_at(bytes: &[u8], name: &str, index: Option<usize>) -> usize {
    let at = *sections(bytes, name)
        .first()
        .unwrap_or_else(|| panic!("no section {name}"));
    match index {
        Some(i) => at + 8 + 8 * i,
        None => at,
    }
}

/// Number `index` of the first section `name` (a run of numbers) set to `x`.
pub fn set_real(bytes: &mut [u8], name: &str, index: usize, x: f64) {
    let at = number_at(bytes, name, Some(index));
    put_f64(bytes, at, x);
}

/// The first `count` section `name` set to `n`.
pub fn set_count(bytes: &mut [u8], name: &str, n: u64) {
    let at = number_at(bytes, name, None);
    put_u64(bytes, at, n);
}

/// Overwrite the 8 bytes at `at` with `x`.
pub fn put_f64(bytes: &mut [u8], at: usize, x: f64) {
    bytes[at..at + 8].copy_from_slice(&x.to_le_bytes());
}

pub fn put_u64(bytes: &mut [u8], at: usize, x: u64) {
    bytes[at..at + 8].copy_from_slice(&x.to_le_bytes());
}

/// A small seeded generator (splitmix64), so a failing case can be replayed by its seed.
pub struct Rng(pub u64);

impl Rng {
    pub fn word(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in 0..n.
    pub fn below(&mut self, n: usize) -> usize {
        (self.word() % n.max(1) as u64) as usize
    }
}

/// Numbers a forger tries: the edges of the types and of physics.
const F64S: &[f64] = &[
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    1e300,
    -1e300,
    1e15,
    -1e9,
    -1e5,
    1e100,
    f64::MIN_POSITIVE,
    f64::EPSILON,
    f64::MAX,
    2147483648.0,
    -2147483649.0,
    9007199254740993.0,
];
const U64S: &[u64] = &[
    0,
    1,
    2,
    3,
    4,
    u64::MAX,
    1 << 31,
    1 << 32,
    1 << 53,
    1 << 63,
    1000,
];

/// One mutation of `payload` in place, aimed at the numbers after a tag
/// (every section starts with one) or at the whole: an f64 or u64 replaced
/// by an edge value, scaled, negated or given random bits, a byte flipped,
/// a flag set to 2, bytes cut or inserted (which the length prefixes catch).
/// `tags` are the offsets after the tags of `payload` (`all_tags`).
pub fn mutate(rng: &mut Rng, payload: &mut Vec<u8>, tags: &[usize]) {
    let n = payload.len();
    // Where: after a tag (its length prefix or its numbers), or anywhere.
    let at = match tags.is_empty() || rng.below(4) == 0 {
        true => rng.below(n),
        false => tags[rng.below(tags.len())] + 8 * rng.below(6),
    };
    let at = at.min(n.saturating_sub(8));
    let word = |b: &[u8]| u64::from_le_bytes(b[at..at + 8].try_into().expect("8 bytes"));
    match rng.below(10) {
        0..=2 => put_f64(payload, at, F64S[rng.below(F64S.len())]),
        3 => {
            let x = f64::from_bits(word(payload));
            let scale = [-1.0, 1e6, 1e-6, 2.0, 1.0 + 1e-9][rng.below(5)];
            put_f64(payload, at, x * scale);
        }
        4 => put_u64(payload, at, U64S[rng.below(U64S.len())]),
        5 => {
            let x = word(payload);
            put_u64(payload, at, x.wrapping_add(1 + rng.below(3) as u64));
        }
        6 => put_u64(payload, at, rng.word()),
        7 => payload[at] ^= 1 << rng.below(8),
        8 => payload[at] = 2,
        _ => match rng.below(2) {
            0 => {
                payload.drain(at..(at + 1 + rng.below(16)).min(n));
            }
            _ => {
                let b = rng.word().to_le_bytes();
                payload.splice(at..at, b);
            }
        },
    }
}

/// The offsets after every plausible tag of `payload`: a length of 1 to 40
/// followed by that many identifier characters.
pub fn all_tags(payload: &[u8]) -> Vec<usize> {
    let ident = |b: u8| b.is_ascii_alphanumeric() || b == b'_';
    (0..payload.len().saturating_sub(8))
        .filter(|&i| {
            let len = u64::from_le_bytes(payload[i..i + 8].try_into().expect("8 bytes")) as usize;
            (1..=40).contains(&len)
                && i + 8 + len <= payload.len()
                && payload[i + 8..i + 8 + len].iter().all(|&b| ident(b))
                && payload[i + 8].is_ascii_alphabetic()
        })
        .map(|i| {
            let len = payload[i] as usize;
            i + 8 + len
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmu_core::snapshot::StateWriter;

    #[test]
    fn a_resealed_blob_opens_and_its_sections_are_found() {
        let mut w = StateWriter::default();
        w.real("start_time", 2.0);
        w.count("samples", 7);
        let blob = seal("{g}", &w.into_bytes());
        let forged = reseal("{g}", &blob, |p| {
            set_real(p, "start_time", 0, -1e5);
            set_count(p, "samples", u64::MAX);
        });
        let p = open("{g}", &forged).unwrap();
        let mut r = fmu_core::StateReader::new(p);
        assert_eq!(r.real("start_time"), Ok(-1e5));
        assert_eq!(r.count("samples"), Ok(u64::MAX));
        let tags = all_tags(p);
        assert_eq!(
            tags,
            sections(p, "start_time")
                .into_iter()
                .chain(sections(p, "samples"))
                .collect::<Vec<_>>()
        );
    }
}
