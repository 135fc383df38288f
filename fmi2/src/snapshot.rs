//! FMU state as versioned plain bytes (no pointers): a header naming the
//! format and the model's GUID, the payload, and a checksum, so corrupted or
//! foreign bytes are refused instead of being loaded.

use modeldesc::guid::fnv1a_128;

const MAGIC: &[u8; 8] = b"CRANEFMU";
/// Bump when the payload layout changes.
pub const FORMAT_VERSION: u32 = 1;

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
}

/// Reads what `StateWriter` wrote; every read is bounds-checked.
pub struct StateReader<'a> {
    bytes: &'a [u8],
}

impl<'a> StateReader<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        StateReader { bytes }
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

    /// Succeeds only when everything was read.
    pub fn finish(&self) -> Result<(), String> {
        if self.bytes.is_empty() {
            Ok(())
        } else {
            Err("FMU state has trailing bytes".into())
        }
    }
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
            String::from_utf8_lossy(theirs)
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
