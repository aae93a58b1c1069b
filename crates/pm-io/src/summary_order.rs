//! Byte-identical files for identical runs: the `mcap` writer (0.24) repeats the schemas and
//! channels in the summary section in the iteration order of a `HashMap` with a random seed,
//! so two writes of the same trajectory differ there. [`order_summary`] sorts each of those
//! groups by id in place after the writer finished: the groups keep their byte lengths and
//! positions, so the summary offsets stay valid, and the summary CRC of the footer is
//! recomputed.
//!
//! MCAP layout used (<https://mcap.dev/spec>): a record is an opcode byte, a little-endian
//! u64 length and the body; a Schema (opcode 0x03) or Channel (0x04) body starts with its
//! u16 id. The file ends with the Footer record (opcode 0x02, 20 bytes: `summary_start` u64,
//! `summary_offset_start` u64, `summary_crc` u32) and the 8-byte magic. The summary CRC is
//! the CRC-32 of the bytes from the summary start up to the CRC field; 0 means none.

use std::fs::File;
use std::io::{self, Read, Seek, SeekFrom, Write};

const SCHEMA: u8 = 0x03;
const CHANNEL: u8 = 0x04;
/// Footer record (1 + 8 + 20 bytes) and magic (8 bytes).
const TAIL: u64 = 37;

/// Sorts the schema and channel groups of the summary section of the finished MCAP file
/// `file` by id and rewrites the footer's summary CRC.
pub(crate) fn order_summary(file: &mut File) -> io::Result<()> {
    let len = file.seek(SeekFrom::End(0))?;
    let mut tail = [0u8; TAIL as usize];
    file.seek(SeekFrom::Start(len - TAIL))?;
    file.read_exact(&mut tail)?;
    let summary_start = u64::from_le_bytes(tail[9..17].try_into().expect("8 bytes"));
    if summary_start == 0 {
        return Ok(());
    }
    let footer_start = len - TAIL;
    let mut summary = vec![0u8; (footer_start - summary_start) as usize];
    file.seek(SeekFrom::Start(summary_start))?;
    file.read_exact(&mut summary)?;
    let sorted = sorted_groups(&summary)?;
    file.seek(SeekFrom::Start(summary_start))?;
    file.write_all(&sorted)?;
    let stored_crc = u32::from_le_bytes(tail[25..29].try_into().expect("4 bytes"));
    if stored_crc != 0 {
        let mut crc = crc32fast::Hasher::new();
        crc.update(&sorted);
        crc.update(&tail[..25]);
        file.seek(SeekFrom::Start(footer_start + 25))?;
        file.write_all(&crc.finalize().to_le_bytes())?;
    }
    Ok(())
}

/// The summary records with each run of schema or channel records sorted by id.
fn sorted_groups(summary: &[u8]) -> io::Result<Vec<u8>> {
    let malformed = || io::Error::new(io::ErrorKind::InvalidData, "malformed MCAP summary record");
    let mut records: Vec<(u8, &[u8])> = Vec::new();
    let mut at = 0;
    while at < summary.len() {
        let header = summary.get(at..at + 9).ok_or_else(malformed)?;
        let body_len = u64::from_le_bytes(header[1..9].try_into().expect("8 bytes"));
        let end = usize::try_from(body_len)
            .ok()
            .and_then(|l| (at + 9).checked_add(l))
            .filter(|&end| end <= summary.len())
            .ok_or_else(malformed)?;
        records.push((header[0], &summary[at..end]));
        at = end;
    }
    let id = |record: &[u8]| u16::from_le_bytes([record[9], record[10]]);
    let mut out = Vec::with_capacity(summary.len());
    for group in records.chunk_by_mut(|a, b| a.0 == b.0) {
        if matches!(group[0].0, SCHEMA | CHANNEL) {
            if group.iter().any(|(_, r)| r.len() < 11) {
                return Err(malformed());
            }
            group.sort_by_key(|(_, r)| id(r));
        }
        group.iter().for_each(|(_, r)| out.extend_from_slice(r));
    }
    Ok(out)
}
