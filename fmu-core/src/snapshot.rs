//! FMU state as versioned plain bytes (no pointers): a header naming the
//! format and the model's GUID, the payload, and a checksum, so corrupted or
//! foreign bytes are refused instead of being loaded. A model writes its
//! state as named sections (`reals`, `flag`, `count`, `words`, nested
//! `part`s); reading one checks its name, its length and that its numbers
//! are finite, and an error names the section (`identification.rls.theta`).

use modeldesc::guid::fnv1a_128;

use crate::logger::echo;

const MAGIC: &[u8; 8] = b"CRANEFMU";
/// Bump when the payload layout changes.
pub const FORMAT_VERSION: u32 = 3;

/// Appends plain little-endian values.
#[derive(Default)]
pub struct StateWriter {
    bytes: Vec<u8>,
}

impl StateWriter {
    pub fn f64(&mut self, x: f64) {
        self.bytes.extend_from_slice(&x.to_le_bytes());
    }

    pub fn u64(&mut self, x: u64) {
        self.bytes.extend_from_slice(&x.to_le_bytes());
    }

    pub fn bool(&mut self, b: bool) {
        self.bytes.push(b as u8);
    }

    /// A length-prefixed run of f64.
    pub fn f64s(&mut self, xs: &[f64]) {
        self.u64(xs.len() as u64);
        xs.iter().for_each(|&x| self.f64(x));
    }

    pub fn bytes(&mut self, b: &[u8]) {
        self.u64(b.len() as u64);
        self.bytes.extend_from_slice(b);
    }

    pub fn into_bytes(self) -> Vec<u8> {
        self.bytes
    }

    fn tag(&mut self, name: &str) {
        self.bytes(name.as_bytes());
    }

    /// The section `name`: a run of numbers.
    pub fn reals(&mut self, name: &str, xs: &[f64]) {
        self.tag(name);
        self.f64s(xs);
    }

    /// The section `name`: one number.
    pub fn real(&mut self, name: &str, x: f64) {
        self.reals(name, &[x]);
    }

    /// The section `name`: a flag.
    pub fn flag(&mut self, name: &str, b: bool) {
        self.tag(name);
        self.bool(b);
    }

    /// The section `name`: a count.
    pub fn count(&mut self, name: &str, n: u64) {
        self.tag(name);
        self.u64(n);
    }

    /// The section `name`: words of a generator's state.
    pub fn words(&mut self, name: &str, xs: &[u64]) {
        self.tag(name);
        self.u64(xs.len() as u64);
        xs.iter().for_each(|&x| self.u64(x));
    }

    /// The section `name`: the sections `f` writes (a part of the model).
    pub fn part(&mut self, name: &str, f: impl FnOnce(&mut StateWriter)) {
        let mut inner = StateWriter::default();
        f(&mut inner);
        self.tag(name);
        self.bytes(&inner.bytes);
    }
}

/// Reads what `StateWriter` wrote; every read is bounds-checked.
pub struct StateReader<'a> {
    bytes: &'a [u8],
    /// The names of the parts being read, for messages: `a.b.`.
    path: String,
}

impl<'a> StateReader<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        StateReader {
            bytes,
            path: String::new(),
        }
    }

    fn error(&self, name: &str, what: impl std::fmt::Display) -> String {
        format!("FMU state section {}{name}: {what}", self.path)
    }

    /// The tag of section `name`, or what stands there instead.
    fn tag(&mut self, name: &str) -> Result<(), String> {
        let found = self.bytes().map_err(|e| self.error(name, e))?;
        if found != name.as_bytes() {
            return Err(self.error(
                name,
                format!(
                    "found section {} in its place",
                    echo(&String::from_utf8_lossy(found))
                ),
            ));
        }
        Ok(())
    }

    /// The numbers of section `name`, each finite.
    pub fn reals_any(&mut self, name: &str) -> Result<Vec<f64>, String> {
        self.tag(name)?;
        let xs = self.f64s().map_err(|e| self.error(name, e))?;
        if let Some(i) = xs.iter().position(|x| !x.is_finite()) {
            return Err(self.error(name, format!("number {i} is {}", xs[i])));
        }
        Ok(xs)
    }

    /// The `N` numbers of section `name`, each finite.
    pub fn reals<const N: usize>(&mut self, name: &str) -> Result<[f64; N], String> {
        let xs = self.reals_any(name)?;
        xs.as_slice()
            .try_into()
            .map_err(|_| self.error(name, format!("{} numbers where {N} belong", xs.len())))
    }

    /// The one number of section `name`, finite.
    pub fn real(&mut self, name: &str) -> Result<f64, String> {
        Ok(self.reals::<1>(name)?[0])
    }

    pub fn flag(&mut self, name: &str) -> Result<bool, String> {
        self.tag(name)?;
        self.bool().map_err(|e| self.error(name, e))
    }

    pub fn count(&mut self, name: &str) -> Result<u64, String> {
        self.tag(name)?;
        self.u64().map_err(|e| self.error(name, e))
    }

    /// The `N` words of section `name`.
    pub fn words<const N: usize>(&mut self, name: &str) -> Result<[u64; N], String> {
        self.tag(name)?;
        let n = self.len(8).map_err(|e| self.error(name, e))?;
        if n != N {
            return Err(self.error(name, format!("{n} words where {N} belong")));
        }
        let mut out = [0; N];
        for w in &mut out {
            *w = self.u64().map_err(|e| self.error(name, e))?;
        }
        Ok(out)
    }

    /// The part `name`: `f` reads its sections, all of them.
    pub fn part<T>(
        &mut self,
        name: &str,
        f: impl FnOnce(&mut StateReader<'a>) -> Result<T, String>,
    ) -> Result<T, String> {
        self.tag(name)?;
        let bytes = self.bytes().map_err(|e| self.error(name, e))?;
        let mut inner = StateReader {
            bytes,
            path: format!("{}{name}.", self.path),
        };
        // A part's own check that names no section names the part.
        let out = f(&mut inner).map_err(|e| match e.starts_with("FMU state") {
            true => e,
            false => self.error(name, e),
        })?;
        if !inner.bytes.is_empty() {
            return Err(self.error(name, "has more sections than this library reads"));
        }
        Ok(out)
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if self.bytes.len() < n {
            return Err("FMU state is truncated".into());
        }
        let (head, rest) = self.bytes.split_at(n);
        self.bytes = rest;
        Ok(head)
    }

    pub fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }

    pub fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }

    pub fn bool(&mut self) -> Result<bool, String> {
        match self.take(1)?[0] {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(format!("FMU state holds {b} where a Boolean belongs")),
        }
    }

    fn len(&mut self, item: usize) -> Result<usize, String> {
        let n = self.u64()?;
        if n > (self.bytes.len() / item) as u64 {
            return Err("FMU state is truncated".into());
        }
        Ok(n as usize)
    }

    pub fn f64s(&mut self) -> Result<Vec<f64>, String> {
        let n = self.len(8)?;
        (0..n).map(|_| self.f64()).collect()
    }

    pub fn bytes(&mut self) -> Result<&'a [u8], String> {
        let n = self.len(1)?;
        self.take(n)
    }

    /// Whether sections are left to read (a part's optional last section).
    pub fn has_more(&self) -> bool {
        !self.bytes.is_empty()
    }

    /// Succeeds only when everything was read.
    pub fn finish(&self) -> Result<(), String> {
        if self.bytes.is_empty() {
            Ok(())
        } else {
            Err("FMU state has trailing bytes".into())
        }
    }
}

/// The bytes `save` writes.
pub fn to_bytes(save: impl FnOnce(&mut StateWriter)) -> Vec<u8> {
    let mut w = StateWriter::default();
    save(&mut w);
    w.into_bytes()
}

/// What `load` reads from `bytes`, all of them.
pub fn from_bytes<T>(
    bytes: &[u8],
    load: impl FnOnce(&mut StateReader) -> Result<T, String>,
) -> Result<T, String> {
    let mut r = StateReader::new(bytes);
    let out = load(&mut r)?;
    r.finish()?;
    Ok(out)
}

/// Wrap `payload` with the header and checksum.
pub fn seal(guid: &str, payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(payload.len() + 80);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    let mut w = StateWriter::default();
    w.bytes(guid.as_bytes());
    w.bytes(payload);
    out.extend_from_slice(&w.into_bytes());
    let sum = fnv1a_128(&out);
    out.extend_from_slice(&sum.to_le_bytes());
    out
}

/// The payload of sealed bytes, if they are intact, of this format and of this model.
pub fn open<'a>(guid: &str, bytes: &'a [u8]) -> Result<&'a [u8], String> {
    if bytes.len() < MAGIC.len() + 4 + 16 || &bytes[..MAGIC.len()] != MAGIC {
        return Err("not an FMU state of this library (bad header)".into());
    }
    let (body, sum) = bytes.split_at(bytes.len() - 16);
    if fnv1a_128(body).to_le_bytes() != sum {
        return Err("FMU state is corrupted (checksum mismatch)".into());
    }
    let version = u32::from_le_bytes(body[8..12].try_into().expect("4 bytes"));
    if version != FORMAT_VERSION {
        return Err(format!(
            "FMU state format version {version}, this library reads {FORMAT_VERSION}"
        ));
    }
    let mut r = StateReader::new(&body[12..]);
    let theirs = r.bytes()?;
    if theirs != guid.as_bytes() {
        return Err(format!(
            "FMU state belongs to another model (GUID {}, this is {guid})",
            echo(&String::from_utf8_lossy(theirs))
        ));
    }
    let payload = r.bytes()?;
    r.finish()?;
    Ok(payload)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sealed_bytes_round_trip_and_every_single_bit_flip_is_refused() {
        let sealed = seal("{g}", b"payload");
        assert_eq!(open("{g}", &sealed).unwrap(), b"payload");
        assert!(
            open("{other}", &sealed)
                .unwrap_err()
                .contains("another model")
        );
        for i in 0..sealed.len() * 8 {
            let mut bad = sealed.clone();
            bad[i / 8] ^= 1 << (i % 8);
            assert!(open("{g}", &bad).is_err(), "flip of bit {i} accepted");
        }
        assert!(open("{g}", &sealed[..sealed.len() - 1]).is_err());
        assert!(open("{g}", b"").is_err());
    }

    #[test]
    fn sections_are_checked_by_name_length_and_value() {
        let mut w = StateWriter::default();
        w.part("filter", |w| {
            w.reals("z", &[1.0, 2.0]);
            w.flag("started", true);
        });
        w.count("samples", 7);
        w.words("rng", &[1, 2]);
        let bytes = w.into_bytes();
        let read = |r: &mut StateReader| -> Result<_, String> {
            let z = r.part("filter", |r| Ok((r.reals::<2>("z")?, r.flag("started")?)))?;
            Ok((z, r.count("samples")?, r.words::<2>("rng")?))
        };
        let mut r = StateReader::new(&bytes);
        assert_eq!(read(&mut r), Ok((([1.0, 2.0], true), 7, [1, 2])));
        r.finish().unwrap();
        // Another length, another name, a non-finite number: refused, named.
        let mut r = StateReader::new(&bytes);
        let e = r.part("filter", |r| r.reals::<3>("z")).unwrap_err();
        assert_eq!(e, "FMU state section filter.z: 2 numbers where 3 belong");
        let mut r = StateReader::new(&bytes);
        let e = r.part("filter", |r| r.reals::<2>("y")).unwrap_err();
        assert!(
            e.starts_with("FMU state section filter.y: found section \"z\""),
            "{e}"
        );
        let mut w = StateWriter::default();
        w.reals("x", &[0.0, f64::NAN]);
        let bytes = w.into_bytes();
        let e = StateReader::new(&bytes).reals::<2>("x").unwrap_err();
        assert_eq!(e, "FMU state section x: number 1 is NaN");
        // A part with more sections than are read.
        let mut w = StateWriter::default();
        w.part("p", |w| {
            w.real("a", 1.0);
            w.real("b", 2.0);
        });
        let bytes = w.into_bytes();
        let e = StateReader::new(&bytes)
            .part("p", |r| r.real("a"))
            .unwrap_err();
        assert!(e.contains("more sections"), "{e}");
    }

    #[test]
    fn reader_refuses_truncation_and_trailing_bytes() {
        let mut w = StateWriter::default();
        w.f64s(&[1.0, 2.0]);
        w.bool(true);
        let bytes = w.into_bytes();
        let mut r = StateReader::new(&bytes);
        assert_eq!(r.f64s().unwrap(), vec![1.0, 2.0]);
        assert!(r.bool().unwrap());
        r.finish().unwrap();
        let mut short = StateReader::new(&bytes[..bytes.len() - 2]);
        assert!(short.f64s().is_err());
        let mut huge = StateReader::new(&[255u8; 8]);
        assert!(huge.f64s().is_err());
    }
}
