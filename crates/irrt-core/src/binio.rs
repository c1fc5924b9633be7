//! Little-endian binary writing and checked reading, for saved files.
//!
//! Numbers are fixed-width little-endian; a sequence is its element count
//! (`u64`) then its elements; a string is a byte sequence in UTF-8; an
//! optional value is a `u8` flag (0 absent, 1 present) then the value. The
//! reader never panics and never allocates more than the bytes left can
//! hold: a short or malformed input is an error saying what and where.

/// Appends values to a byte buffer.
#[derive(Debug, Default)]
pub struct ByteWriter {
    pub bytes: Vec<u8>,
}

impl ByteWriter {
    pub fn with_capacity(n: usize) -> Self {
        ByteWriter { bytes: Vec::with_capacity(n) }
    }

    pub fn u8(&mut self, v: u8) {
        self.bytes.push(v);
    }
    pub fn u32(&mut self, v: u32) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }
    pub fn u64(&mut self, v: u64) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }
    pub fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }
    pub fn bool(&mut self, v: bool) {
        self.u8(u8::from(v));
    }
    pub fn opt_f64(&mut self, v: Option<f64>) {
        self.bool(v.is_some());
        self.f64(v.unwrap_or(0.0));
    }
    pub fn opt_u64(&mut self, v: Option<u64>) {
        self.bool(v.is_some());
        self.u64(v.unwrap_or(0));
    }
    pub fn str(&mut self, s: &str) {
        self.u8s(s.as_bytes());
    }
    pub fn u8s(&mut self, v: &[u8]) {
        self.u64(v.len() as u64);
        self.bytes.extend_from_slice(v);
    }
    pub fn u32s(&mut self, v: &[u32]) {
        self.u64(v.len() as u64);
        self.bytes.reserve(v.len() * 4);
        v.iter().for_each(|x| self.bytes.extend_from_slice(&x.to_le_bytes()));
    }
    pub fn f32s(&mut self, v: &[f32]) {
        self.u64(v.len() as u64);
        self.bytes.reserve(v.len() * 4);
        v.iter().for_each(|x| self.bytes.extend_from_slice(&x.to_bits().to_le_bytes()));
    }
    pub fn f64s(&mut self, v: &[f64]) {
        self.u64(v.len() as u64);
        self.bytes.reserve(v.len() * 8);
        v.iter().for_each(|x| self.bytes.extend_from_slice(&x.to_bits().to_le_bytes()));
    }
}

/// Reads values back, checking every length; errors are messages.
pub struct ByteReader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

pub type ReadResult<T> = std::result::Result<T, String>;

impl<'a> ByteReader<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        ByteReader { bytes, pos: 0 }
    }

    pub fn position(&self) -> usize {
        self.pos
    }

    pub fn remaining(&self) -> usize {
        self.bytes.len() - self.pos
    }

    fn take(&mut self, n: usize, what: &str) -> ReadResult<&'a [u8]> {
        if n > self.remaining() {
            return Err(format!("{what}: needs {n} bytes at offset {}, only {} left", self.pos, self.remaining()));
        }
        let s = &self.bytes[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }

    fn array<const N: usize>(&mut self, what: &str) -> ReadResult<[u8; N]> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N, what)?);
        Ok(a)
    }

    pub fn u8(&mut self, what: &str) -> ReadResult<u8> {
        Ok(self.array::<1>(what)?[0])
    }
    pub fn u32(&mut self, what: &str) -> ReadResult<u32> {
        Ok(u32::from_le_bytes(self.array(what)?))
    }
    pub fn u64(&mut self, what: &str) -> ReadResult<u64> {
        Ok(u64::from_le_bytes(self.array(what)?))
    }
    pub fn f64(&mut self, what: &str) -> ReadResult<f64> {
        Ok(f64::from_bits(self.u64(what)?))
    }
    pub fn bool(&mut self, what: &str) -> ReadResult<bool> {
        match self.u8(what)? {
            0 => Ok(false),
            1 => Ok(true),
            v => Err(format!("{what}: flag {v} at offset {} is neither 0 nor 1", self.pos - 1)),
        }
    }
    pub fn opt_f64(&mut self, what: &str) -> ReadResult<Option<f64>> {
        let present = self.bool(what)?;
        let v = self.f64(what)?;
        Ok(present.then_some(v))
    }
    pub fn opt_u64(&mut self, what: &str) -> ReadResult<Option<u64>> {
        let present = self.bool(what)?;
        let v = self.u64(what)?;
        Ok(present.then_some(v))
    }

    /// The element count of a sequence of `width`-byte elements, checked against what is left.
    fn count(&mut self, width: usize, what: &str) -> ReadResult<usize> {
        let at = self.pos;
        let n = self.u64(what)?;
        match usize::try_from(n).ok().and_then(|n| n.checked_mul(width)) {
            Some(bytes) if bytes <= self.remaining() => Ok(bytes / width.max(1)),
            _ => Err(format!("{what}: {n} elements announced at offset {at}, only {} bytes left", self.remaining())),
        }
    }

    pub fn u8s(&mut self, what: &str) -> ReadResult<Vec<u8>> {
        let n = self.count(1, what)?;
        Ok(self.take(n, what)?.to_vec())
    }
    pub fn str(&mut self, what: &str) -> ReadResult<String> {
        String::from_utf8(self.u8s(what)?).map_err(|_| format!("{what}: not UTF-8"))
    }
    pub fn u32s(&mut self, what: &str) -> ReadResult<Vec<u32>> {
        let n = self.count(4, what)?;
        let raw = self.take(n * 4, what)?;
        Ok(raw.chunks_exact(4).map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect())
    }
    pub fn f32s(&mut self, what: &str) -> ReadResult<Vec<f32>> {
        Ok(self.u32s(what)?.into_iter().map(f32::from_bits).collect())
    }
    pub fn f64s(&mut self, what: &str) -> ReadResult<Vec<f64>> {
        let n = self.count(8, what)?;
        let raw = self.take(n * 8, what)?;
        Ok(raw
            .chunks_exact(8)
            .map(|c| f64::from_bits(u64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]])))
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_checked_reads() {
        let mut w = ByteWriter::default();
        w.u8(7);
        w.u32(0xDEAD_BEEF);
        w.opt_f64(Some(-0.0));
        w.opt_u64(None);
        w.str("σ");
        w.f64s(&[1.5, f64::from_bits(0x7FF8_0000_0000_0001)]);
        w.u32s(&[1, u32::MAX]);
        w.f32s(&[0.25]);
        let mut r = ByteReader::new(&w.bytes);
        assert_eq!(r.u8("a"), Ok(7));
        assert_eq!(r.u32("b"), Ok(0xDEAD_BEEF));
        assert_eq!(r.opt_f64("c").map(|v| v.map(f64::to_bits)), Ok(Some((-0.0f64).to_bits())));
        assert_eq!(r.opt_u64("d"), Ok(None));
        assert_eq!(r.str("e").as_deref(), Ok("σ"));
        let f = r.f64s("f").unwrap();
        assert_eq!(f[1].to_bits(), 0x7FF8_0000_0000_0001, "NaN payloads survive");
        assert_eq!(r.u32s("g"), Ok(vec![1, u32::MAX]));
        assert_eq!(r.f32s("h"), Ok(vec![0.25]));
        assert_eq!(r.remaining(), 0);
        assert!(r.u8("past the end").unwrap_err().contains("past the end"));
        // A huge announced count is an error, not an allocation.
        let mut w = ByteWriter::default();
        w.u64(u64::MAX / 2);
        let err = ByteReader::new(&w.bytes).f64s("states").unwrap_err();
        assert!(err.contains("states") && err.contains("elements announced"), "{err}");
        assert!(ByteReader::new(&[2]).bool("flag").is_err());
    }
}
