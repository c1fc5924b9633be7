//! The saved-session file (docs/session-format.md is the reference):
//!
//! ```text
//! header (40 bytes): magic "IRRTSESS" · format version u32 · flags u32 (0)
//!                    · problem fingerprint u64 · payload length u64 · payload XXH64 u64
//! payload:           label, meta, widths, config, counters, rng, forces, user,
//!                    sampler, L_near, tree (columns), user model
//! ```
//!
//! The payload's layout is `session_payload`'s. All numbers little-endian, sequences length-prefixed (`binio`). A file is
//! refused — with an error naming it — when it is not a session file, has a
//! newer format version, is truncated or damaged (length or checksum), or
//! was saved for another problem (fingerprint, `Problem::fingerprint`).

use std::path::Path;

use super::session_payload;
use super::snapshot::SessionSnapshot;
use crate::binio::{ByteReader, ByteWriter};
use crate::error::{IrrtError, Result, SessionFileIssue};
use crate::hash::xxh64;
use crate::problem::Problem;
use crate::space::StateSpace;

pub const MAGIC: [u8; 8] = *b"IRRTSESS";
/// The format this irrt writes and the newest it reads.
/// 2: the config gained the rotational σ, k, the collision cost, the
/// adaptive flag and the `Fu` unit (and lost the CS fraction), and the
/// payload ends with the adaptive mode's user meter. Version-1 files are
/// read with those at their defaults; they continue with this irrt's
/// algorithm (normalised forces, directional sampling), not bit for bit.
/// 3: I-RRT-Connect's state; 4: its computer's own random stream.
pub const FORMAT_VERSION: u32 = 4;
pub const HEADER_LEN: usize = 40;

/// A session file read back (not yet checked against a problem).
#[derive(Clone, Debug)]
pub struct SavedSession {
    pub path: String,
    pub version: u32,
    /// `Problem::fingerprint` of the problem it was saved for.
    pub fingerprint: u64,
    /// Free text naming the problem (e.g. "labyrinth"), for messages.
    pub label: String,
    /// Free text from the caller (irrt's Python layer writes JSON).
    pub meta: String,
    pub snapshot: SessionSnapshot,
}

fn error(path: &str, issue: SessionFileIssue, message: impl Into<String>) -> IrrtError {
    IrrtError::SessionFile { path: path.to_string(), issue, message: message.into() }
}

impl SavedSession {
    /// Refuses a file saved for another problem, or whose state does not fit this one.
    pub fn check_problem(&self, problem: &Problem) -> Result<()> {
        let current = problem.fingerprint();
        if self.fingerprint != current {
            let saved = if self.label.is_empty() { String::new() } else { format!(" '{}'", self.label) };
            return Err(error(
                &self.path,
                SessionFileIssue::OtherProblem,
                format!(
                    "this session was saved for another problem{saved}: the problem given differs \
                     (its fingerprint is {current:016x}, the file's {:016x}); resume it on the problem it was saved for",
                    self.fingerprint
                ),
            ));
        }
        let space = &problem.si.space;
        let corrupt = |e: IrrtError| error(&self.path, SessionFileIssue::Corrupt, format!("damaged session: {e}"));
        self.snapshot.planner.check(space.state_len(), space.dimension()).map_err(corrupt)?;
        if let Some(u) = &self.snapshot.user {
            u.clone().restore(space).map_err(corrupt)?;
        }
        Ok(())
    }
}

/// Reads `path` and checks it against `problem`.
pub fn load(path: &Path, problem: &Problem) -> Result<SavedSession> {
    let saved = read(path)?;
    saved.check_problem(problem)?;
    Ok(saved)
}

/// Reads and decodes `path` (magic, version, length, checksum, structure).
pub fn read(path: &Path) -> Result<SavedSession> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path)
        .map_err(|e| error(&name, SessionFileIssue::Io, format!("cannot read the session file: {e}")))?;
    decode(&name, &bytes)
}

/// Writes the session file atomically (a temporary file renamed over
/// `path`, so a failed save never leaves half a file); returns its size.
pub fn write(path: &Path, snapshot: &SessionSnapshot, fingerprint: u64, label: &str, meta: &str) -> Result<u64> {
    let name = path.display().to_string();
    let bytes = encode(snapshot, fingerprint, label, meta);
    // A name of its own per save, so two saves to one path never share a temporary file.
    static SAVES: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let k = SAVES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(format!(".tmp{}-{k}", std::process::id()));
    let io = |e: std::io::Error| error(&name, SessionFileIssue::Io, format!("cannot write the session file: {e}"));
    std::fs::write(&tmp, &bytes).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(e)
    })?;
    Ok(bytes.len() as u64)
}

/// The file's bytes: header, then payload.
pub fn encode(s: &SessionSnapshot, fingerprint: u64, label: &str, meta: &str) -> Vec<u8> {
    let p = &s.planner;
    let approx = HEADER_LEN
        + label.len()
        + meta.len()
        + 1024
        + p.states.len() * 8
        + p.parents.len() * 13
        + p.user_trace.len() * 8;
    let mut w = ByteWriter::with_capacity(approx);
    w.bytes.resize(HEADER_LEN, 0);
    session_payload::put(&mut w, s, label, meta);
    let payload_len = (w.bytes.len() - HEADER_LEN) as u64;
    let checksum = xxh64(&w.bytes[HEADER_LEN..], 0);
    let mut header = ByteWriter::with_capacity(HEADER_LEN);
    header.bytes.extend_from_slice(&MAGIC);
    header.u32(FORMAT_VERSION);
    header.u32(0);
    header.u64(fingerprint);
    header.u64(payload_len);
    header.u64(checksum);
    w.bytes[..HEADER_LEN].copy_from_slice(&header.bytes);
    w.bytes
}

/// Decodes a whole file's bytes; `name` goes into the errors.
pub fn decode(name: &str, bytes: &[u8]) -> Result<SavedSession> {
    let corrupt = |m: String| error(name, SessionFileIssue::Corrupt, m);
    if bytes.len() < MAGIC.len() || bytes[..MAGIC.len()] != MAGIC {
        if bytes.len() < MAGIC.len() && MAGIC.starts_with(bytes) && !bytes.is_empty() {
            return Err(corrupt(format!("truncated: {} bytes, shorter than a session header", bytes.len())));
        }
        return Err(error(name, SessionFileIssue::NotASession, "not an irrt session file (no IRRTSESS header)"));
    }
    let mut r = ByteReader::new(&bytes[MAGIC.len()..]);
    let header = |e: String| corrupt(format!("truncated header: {e}"));
    let version = r.u32("format version").map_err(header)?;
    if version > FORMAT_VERSION {
        return Err(error(
            name,
            SessionFileIssue::Version,
            format!("written in session format version {version}, newer than this irrt reads (version {FORMAT_VERSION}): upgrade irrt to resume it"),
        ));
    }
    if version == 0 {
        return Err(error(
            name,
            SessionFileIssue::Version,
            "session format version 0 does not exist (damaged header?)",
        ));
    }
    let _flags = r.u32("flags").map_err(header)?;
    let fingerprint = r.u64("problem fingerprint").map_err(header)?;
    let payload_len = r.u64("payload length").map_err(header)?;
    let checksum = r.u64("payload checksum").map_err(header)?;
    let payload = &bytes[HEADER_LEN..];
    if (payload.len() as u64) < payload_len {
        return Err(corrupt(format!("truncated: {} of the {payload_len} bytes of session data", payload.len())));
    }
    if (payload.len() as u64) > payload_len {
        return Err(corrupt(format!("{} unexpected bytes after the session data", payload.len() as u64 - payload_len)));
    }
    if xxh64(payload, 0) != checksum {
        return Err(corrupt("damaged: the checksum of the session data does not match".into()));
    }
    let (label, meta, snapshot) =
        session_payload::get(payload, version).map_err(|e| corrupt(format!("damaged session data: {e}")))?;
    Ok(SavedSession { path: name.to_string(), version, fingerprint, label, meta, snapshot })
}
