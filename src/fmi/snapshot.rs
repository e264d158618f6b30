//! Serialized FMU state: plain numbers behind a header, never memory images.
//!
//! Layout (little endian):
//! `magic[8] = "RAILFMU\0"`, `version: u32`, `guid_len: u32`, `guid bytes`,
//! `count: u64`, `count × f64` payload, `checksum: u64` (FNV-1a 64 of all bytes before it).
//! A buffer with another magic, version or GUID (another model), a wrong length or a
//! bad checksum is rejected.

use crate::hash::fnv1a_64;

const MAGIC: &[u8; 8] = b"RAILFMU\0";
/// Bump when the payload layout changes.
pub const FORMAT_VERSION: u32 = 1;

/// Encodes a payload for the model with `guid`.
pub fn encode(guid: &str, payload: &[f64]) -> Vec<u8> {
    let mut out = Vec::with_capacity(8 + 4 + 4 + guid.len() + 8 + 8 * payload.len() + 8);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    for x in payload {
        out.extend_from_slice(&x.to_le_bytes());
    }
    let sum = fnv1a_64(&out);
    out.extend_from_slice(&sum.to_le_bytes());
    out
}

/// Decodes a buffer made by [`encode`] for the model with `guid`.
pub fn decode(guid: &str, bytes: &[u8]) -> Result<Vec<f64>, String> {
    let mut r = Reader { bytes, pos: 0 };
    if r.take(8)? != MAGIC {
        return Err("not a railfmu FMU state (bad magic)".into());
    }
    let version = u32::from_le_bytes(r.take(4)?.try_into().unwrap_or_default());
    if version != FORMAT_VERSION {
        return Err(format!("FMU state format version {version}, this binary reads {FORMAT_VERSION}"));
    }
    let glen = u32::from_le_bytes(r.take(4)?.try_into().unwrap_or_default()) as usize;
    let g = r.take(glen)?;
    if g != guid.as_bytes() {
        return Err(format!("FMU state belongs to another model (GUID {}, expected {guid})", String::from_utf8_lossy(g)));
    }
    let count = u64::from_le_bytes(r.take(8)?.try_into().unwrap_or_default()) as usize;
    let expected = r.pos.checked_add(count.checked_mul(8).ok_or("length overflow")?).and_then(|n| n.checked_add(8));
    if expected != Some(bytes.len()) {
        return Err(format!("FMU state has {} bytes, its header announces {:?}", bytes.len(), expected));
    }
    let mut payload = Vec::with_capacity(count);
    for _ in 0..count {
        payload.push(f64::from_le_bytes(r.take(8)?.try_into().unwrap_or_default()));
    }
    let body = r.pos;
    let sum = u64::from_le_bytes(r.take(8)?.try_into().unwrap_or_default());
    if sum != fnv1a_64(&bytes[..body]) {
        return Err("FMU state checksum mismatch (corrupted buffer)".into());
    }
    Ok(payload)
}

struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self.pos.checked_add(n).filter(|&e| e <= self.bytes.len());
        let end = end.ok_or_else(|| format!("FMU state truncated: {} bytes", self.bytes.len()))?;
        let s = &self.bytes[self.pos..end];
        self.pos = end;
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_rejections() {
        let p = [1.0, -2.5, f64::MIN_POSITIVE, 1e300];
        let b = encode("{g}", &p);
        assert_eq!(decode("{g}", &b).unwrap(), p);
        assert!(decode("{other}", &b).unwrap_err().contains("another model"));
        for n in [0, 7, 20, b.len() - 1] {
            assert!(decode("{g}", &b[..n]).is_err(), "truncated to {n}");
        }
        for i in 0..b.len() {
            let mut c = b.clone();
            c[i] ^= 0x10;
            assert!(decode("{g}", &c).is_err(), "flipped byte {i}");
        }
        let mut longer = b.clone();
        longer.push(0);
        assert!(decode("{g}", &longer).is_err());
    }
}
