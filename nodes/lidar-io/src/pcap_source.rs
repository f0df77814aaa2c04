//! Velodyne captures: pcap records → UDP payloads → VLP-16 packets → revolutions.
//!
//! [`PcapScans`] reads any `Read` (tests feed bytes in memory) and yields one [`Scan`]
//! per revolution; the payloads go through the [`Decoder`] that live UDP uses too.
//! Records that are not data packets are skipped and counted by reason for the summary;
//! a broken file or packet is an error naming the file, the record index and its byte
//! offset. A file that ends inside its last record (what stopping a capture leaves) ends
//! the stream with a warning, as if it ended before that record.
//!
//! The records are read here, not by a pcap crate, to tell that cut apart from a corrupt
//! record length (one larger than the snap length is an error, not a cut).

use crate::net::udp_in_ethernet;
use crate::scan::Scan;
pub use crate::velodyne::{Decoder, ScanOptions, Stats};
use std::io::{BufReader, ErrorKind, Read};

/// The VLP-16's position (GPS / NMEA) packets go to this port.
pub const POSITION_PORT: u16 = 8308;
const PCAP_HEADER_LEN: usize = 24;
const RECORD_HEADER_LEN: usize = 16;
const PCAPNG_MAGIC: [u8; 4] = [0x0A, 0x0D, 0x0D, 0x0A];
const LINK_ETHERNET: u32 = 1;
/// libpcap's own limit for a record when the snap length is smaller (or bogus).
const MAX_RECORD_LEN: u32 = 262_144;

/// What the magic number says: byte order and timestamp unit.
#[derive(Clone, Copy, Debug)]
struct Format {
    big_endian: bool,
    nanoseconds: bool,
}

impl Format {
    fn of(magic: &[u8]) -> Option<Format> {
        let (big_endian, nanoseconds) = match magic {
            [0xA1, 0xB2, 0xC3, 0xD4] => (true, false),
            [0xD4, 0xC3, 0xB2, 0xA1] => (false, false),
            [0xA1, 0xB2, 0x3C, 0x4D] => (true, true),
            [0x4D, 0x3C, 0xB2, 0xA1] => (false, true),
            _ => return None,
        };
        Some(Format {
            big_endian,
            nanoseconds,
        })
    }

    fn u32(self, bytes: &[u8], at: usize) -> u32 {
        let b: [u8; 4] = bytes[at..at + 4].try_into().expect("4 bytes");
        if self.big_endian {
            u32::from_be_bytes(b)
        } else {
            u32::from_le_bytes(b)
        }
    }
}

/// One step through the file.
enum Record {
    /// A whole record, now in `PcapScans::frame`, captured at this time.
    Frame {
        host_ns: u64,
    },
    End,
    /// The file ends inside the record: how much of it is there.
    Cut(String),
}

pub struct PcapScans<R: Read> {
    reader: BufReader<R>,
    format: Format,
    snap_len: u32,
    /// The current record's bytes (reused).
    frame: Vec<u8>,
    /// Byte offset of the next record.
    offset: u64,
    done: bool,
    /// Index of the record the file ends inside, if it does.
    cut: Option<u64>,
    decoder: Decoder,
}

fn describe_magic(magic: &[u8]) -> String {
    let hex: Vec<String> = magic.iter().map(|b| format!("{b:02X}")).collect();
    if magic == PCAPNG_MAGIC {
        format!(
            "starts {} (pcapng), which is not read; convert it with `editcap -F pcap in.pcapng out.pcap`",
            hex.join(" ")
        )
    } else {
        format!(
            "starts {}, not a libpcap magic number (A1 B2 C3 D4 / D4 C3 B2 A1, or the nanosecond variants): not a pcap file",
            hex.join(" ")
        )
    }
}

/// Reads until `buf` is full or the file ends; how many bytes it got.
fn read_full(reader: &mut impl Read, buf: &mut [u8]) -> std::io::Result<usize> {
    let mut got = 0;
    while got < buf.len() {
        match reader.read(&mut buf[got..]) {
            Ok(0) => break,
            Ok(n) => got += n,
            Err(e) if e.kind() == ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(got)
}

impl<R: Read> PcapScans<R> {
    /// Reads and checks the file header; `name` is used in every message.
    pub fn new(
        reader: R,
        name: impl Into<String>,
        options: ScanOptions,
    ) -> Result<PcapScans<R>, String> {
        let name = name.into();
        let mut reader = BufReader::with_capacity(64 * 1024, reader);
        let mut header = [0u8; PCAP_HEADER_LEN];
        let n =
            read_full(&mut reader, &mut header).map_err(|e| format!("{name}: cannot read: {e}"))?;
        match n {
            0 => return Err(format!("{name}: empty file (0 bytes), not a pcap capture")),
            n if n < 4 => return Err(format!("{name}: {n} bytes, not a pcap capture")),
            _ => {}
        }
        let magic = &header[..4];
        let format =
            Format::of(magic).ok_or_else(|| format!("{name}: {}", describe_magic(magic)))?;
        if n < PCAP_HEADER_LEN {
            return Err(format!(
                "{name}: {n} bytes, shorter than the 24-byte pcap file header"
            ));
        }
        // The low 16 bits are the link type; the high ones may flag an FCS length.
        let link = format.u32(&header, 20);
        if link & 0xFFFF != LINK_ETHERNET {
            return Err(format!(
                "{name}: link type {link}, only Ethernet (1) captures are read"
            ));
        }
        Ok(PcapScans {
            reader,
            format,
            snap_len: format.u32(&header, 16),
            frame: Vec::new(),
            offset: PCAP_HEADER_LEN as u64,
            done: false,
            cut: None,
            decoder: Decoder::new(name, options),
        })
    }

    /// The next revolution, `None` at the end of the capture.
    pub fn next_scan(&mut self) -> Result<Option<Scan>, String> {
        loop {
            if let Some(scan) = self.decoder.pop() {
                return Ok(Some(scan));
            }
            if self.done {
                return Ok(None);
            }
            let (index, at) = (self.decoder.stats.records, self.offset);
            let record = self.read_record();
            let place = |name: &str, e: String| format!("{name}: packet {index} at byte {at}: {e}");
            match record {
                Ok(Record::Frame { host_ns }) => {
                    self.decoder.stats.records += 1;
                    if let Err(e) = on_frame(&mut self.decoder, &self.frame, host_ns) {
                        self.done = true;
                        return Err(place(&self.decoder.name, e));
                    }
                }
                Ok(Record::End) => {
                    self.done = true;
                    self.decoder.finish();
                }
                Ok(Record::Cut(what)) => {
                    self.done = true;
                    self.cut = Some(index);
                    let warning = place(
                        &self.decoder.name,
                        format!(
                            "the file ends inside this record ({what}), as stopping a capture leaves it; \
                         the stream ends with the {index} records before it"
                        ),
                    );
                    self.decoder.warn(warning);
                    self.decoder.finish();
                }
                Err(e) => {
                    self.done = true;
                    return Err(place(&self.decoder.name, e));
                }
            }
        }
    }

    /// The next record into `self.frame`.
    fn read_record(&mut self) -> Result<Record, String> {
        let cannot = |e: std::io::Error| format!("cannot read: {e}");
        let mut header = [0u8; RECORD_HEADER_LEN];
        match read_full(&mut self.reader, &mut header).map_err(cannot)? {
            0 => return Ok(Record::End),
            RECORD_HEADER_LEN => {}
            n => return Ok(Record::Cut(format!("{n} bytes of its 16-byte header"))),
        }
        let f = self.format;
        let (seconds, fraction, captured) =
            (f.u32(&header, 0), f.u32(&header, 4), f.u32(&header, 8));
        if captured > self.snap_len.max(MAX_RECORD_LEN) {
            return Err(format!(
                "record says {captured} captured bytes, more than the snap length {} (or 262144): a corrupt file",
                self.snap_len
            ));
        }
        // Not resized to `captured` up front: a tiny file may claim 4 GB (snap length too).
        self.frame.clear();
        let got = (&mut self.reader)
            .take(captured as u64)
            .read_to_end(&mut self.frame)
            .map_err(cannot)?;
        if got < captured as usize {
            let whole = RECORD_HEADER_LEN + captured as usize;
            return Ok(Record::Cut(format!(
                "{} of its {whole} bytes",
                RECORD_HEADER_LEN + got
            )));
        }
        self.offset += (RECORD_HEADER_LEN + got) as u64;
        let fraction_ns = if f.nanoseconds {
            fraction as u64
        } else {
            fraction as u64 * 1000
        };
        Ok(Record::Frame {
            host_ns: seconds as u64 * 1_000_000_000 + fraction_ns,
        })
    }

    pub fn stats(&self) -> &Stats {
        self.decoder.stats()
    }

    /// Warnings since the last call (each kind is given once per file).
    pub fn take_warnings(&mut self) -> Vec<String> {
        self.decoder.take_warnings()
    }

    pub fn summary(&self) -> String {
        let cut = match self.cut {
            Some(index) => format!("; the file ends inside record {index} (a cut capture)"),
            None => String::new(),
        };
        format!("{}{cut}", self.decoder.summary("records", "records"))
    }
}

/// One captured frame: its UDP payload to `port` goes to the decoder; anything else is
/// skipped and counted by reason.
fn on_frame(decoder: &mut Decoder, frame: &[u8], host_ns: u64) -> Result<(), String> {
    let udp = match udp_in_ethernet(frame) {
        Ok(udp) => udp,
        Err(why) => {
            decoder.stats.skipped.add(why.reason());
            return Ok(());
        }
    };
    if udp.destination_port != decoder.options.port {
        decoder.stats.skipped.add(match udp.destination_port {
            POSITION_PORT => "position packets (port 8308)",
            _ => "packets to other UDP ports",
        });
        return Ok(());
    }
    decoder
        .on_payload(udp.payload, host_ns)
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// Builds and walks capture bytes (tests here and in the other modules).
#[cfg(test)]
pub mod build {
    use super::{Format, PCAP_HEADER_LEN, RECORD_HEADER_LEN};
    use std::ops::Range;

    pub const PCAP_SECONDS: u32 = 1_415_644_617;

    /// A libpcap file (microsecond timestamps, Ethernet) of `frames`, in either byte order,
    /// records 1327 µs apart.
    pub fn pcap(big_endian: bool, frames: &[Vec<u8>]) -> Vec<u8> {
        let u32b = |v: u32| {
            if big_endian {
                v.to_be_bytes()
            } else {
                v.to_le_bytes()
            }
        };
        let u16b = |v: u16| {
            if big_endian {
                v.to_be_bytes()
            } else {
                v.to_le_bytes()
            }
        };
        let mut f = u32b(0xA1B2_C3D4).to_vec();
        f.extend_from_slice(&u16b(2));
        f.extend_from_slice(&u16b(4));
        f.extend_from_slice(&[0; 8]);
        f.extend_from_slice(&u32b(65_535));
        f.extend_from_slice(&u32b(1));
        for (i, frame) in frames.iter().enumerate() {
            f.extend_from_slice(&u32b(PCAP_SECONDS));
            f.extend_from_slice(&u32b(i as u32 * 1327));
            f.extend_from_slice(&u32b(frame.len() as u32));
            f.extend_from_slice(&u32b(frame.len() as u32));
            f.extend_from_slice(frame);
        }
        f
    }

    /// Where each whole record (header included) lies in a well-formed capture.
    pub fn records(bytes: &[u8]) -> Vec<Range<usize>> {
        let format = Format::of(&bytes[..4]).expect("a pcap file");
        let (mut at, mut out) = (PCAP_HEADER_LEN, Vec::new());
        while at + RECORD_HEADER_LEN <= bytes.len() {
            let end = at + RECORD_HEADER_LEN + format.u32(bytes, at + 8) as usize;
            if end > bytes.len() {
                break;
            }
            out.push(at..end);
            at = end;
        }
        out
    }

    /// The captured frame of a record.
    pub fn frame(bytes: &[u8], record: &Range<usize>) -> Vec<u8> {
        bytes[record.start + RECORD_HEADER_LEN..record.end].to_vec()
    }

    /// The shared real capture (beside the repository, not in it), if it is there.
    pub fn shared_capture() -> Option<(std::path::PathBuf, Vec<u8>)> {
        let path = shared_capture_path()?;
        match std::fs::read(&path) {
            Ok(bytes) => Some((path, bytes)),
            Err(e) => panic!("{}: {e}", path.display()),
        }
    }

    /// The shared real capture's path, if the file is there. Missing: a skip said on
    /// stderr, or a failure when `RUNTIME_REQUIRE_SHARED_DATA` is set (CI sets it when
    /// `../shared/data` exists, so that a wrong path cannot pass as a skip).
    pub fn shared_capture_path() -> Option<std::path::PathBuf> {
        let path = std::path::PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/data/velodyne_vlp16.pcap"
        ));
        runtime_sdk::testing::shared_data::present_or_skip(
            path,
            std::path::Path::is_file,
            "not found",
        )
    }
}

#[cfg(test)]
mod tests;
