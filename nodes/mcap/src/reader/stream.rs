//! Reading the stored messages: through the chunk indexes or record by record, the
//! summary, and what an MCAP read error means for the user.

use super::channels::ChannelInfo;
use mcap::sans_io::{
    IndexedReadEvent, IndexedReader, SummaryReadEvent, SummaryReader, SummaryReaderOptions,
};
use mcap::{McapError, Summary};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufReader, Read, Seek, SeekFrom};
use std::path::Path;

/// One message as stored: its channel, log time and data (JSON text).
pub struct Raw {
    pub channel: u16,
    pub log_time: u64,
    pub data: Vec<u8>,
}

pub(super) enum Stream {
    /// Through the summary's chunk indexes, in log-time order.
    Indexed {
        file: File,
        reader: Box<IndexedReader>,
        buf: Vec<u8>,
    },
    /// Record by record, in file order.
    Linear {
        reader: Box<mcap::io::MessageReader<BufReader<File>>>,
    },
}

impl Stream {
    pub(super) fn next(&mut self) -> Result<Option<Raw>, McapError> {
        match self {
            Stream::Indexed { file, reader, buf } => loop {
                let event = match reader.next_event() {
                    None => return Ok(None),
                    Some(event) => event?,
                };
                match event {
                    IndexedReadEvent::ReadChunkRequest { offset, length } => {
                        file.seek(SeekFrom::Start(offset))?;
                        buf.resize(length, 0);
                        file.read_exact(buf).map_err(|e| match e.kind() {
                            std::io::ErrorKind::UnexpectedEof => McapError::UnexpectedEof,
                            _ => e.into(),
                        })?;
                        reader.insert_chunk_record_data(offset, buf)?;
                    }
                    IndexedReadEvent::Message { header, data } => {
                        return Ok(Some(Raw {
                            channel: header.channel_id,
                            log_time: header.log_time,
                            data: data.to_vec(),
                        }));
                    }
                }
            },
            Stream::Linear { reader } => match reader.next() {
                None => Ok(None),
                Some(Err(e)) => Err(e),
                Some(Ok(m)) => Ok(Some(Raw {
                    channel: m.channel.id,
                    log_time: m.log_time,
                    data: m.data.into_owned(),
                })),
            },
        }
    }
}

pub(super) fn open_file(path: &Path) -> Result<File, String> {
    File::open(path).map_err(|e| {
        format!(
            "config.path: cannot open {} for reading: {e}",
            path.display()
        )
    })
}

/// Read the summary section, if the file has a footer that points to one.
pub(super) fn read_summary(file: &mut File, size: u64) -> Result<Option<Summary>, McapError> {
    let mut reader =
        SummaryReader::new_with_options(SummaryReaderOptions::default().with_file_size(size));
    while let Some(event) = reader.next_event() {
        match event? {
            SummaryReadEvent::ReadRequest(n) => {
                let got = file.read(reader.insert(n))?;
                reader.notify_read(got);
            }
            SummaryReadEvent::SeekRequest(to) => {
                let pos = file.seek(to)?;
                reader.notify_seeked(pos);
            }
        }
    }
    Ok(reader.finish())
}

pub(super) fn describe_mcap_error(e: &McapError) -> String {
    match e {
        McapError::UnexpectedEof => "it ends in the middle of a record (cut off?)".into(),
        McapError::BadMagic => {
            "it does not end with the MCAP magic bytes (cut off, or not closed?)".into()
        }
        McapError::BadFooter => "it has no footer record before its end magic".into(),
        McapError::UnsupportedCompression(c) => format!(
            "its chunks are compressed with `{c}`, and this mcap-source is built without compression (`runtime record` writes uncompressed chunks)"
        ),
        McapError::Io(io) => format!("{e}: {io}"),
        McapError::RecordTooLarge { opcode, len } => {
            format!(
                "a record (opcode {opcode:#04x}) claims {len} bytes, more than the file has (corrupt?)"
            )
        }
        other => other.to_string(),
    }
}

/// Fill `buf` as far as the file goes.
pub(super) fn read_up_to(file: &mut File, buf: &mut [u8]) -> std::io::Result<usize> {
    let mut got = 0;
    while got < buf.len() {
        match file.read(&mut buf[got..]) {
            Ok(0) => break,
            Ok(n) => got += n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(got)
}

/// No record is longer than the file: a corrupt length is an error, not a huge allocation
/// (or, in mcap 0.26, an overflowing slice index).
pub(super) fn size_limit(size: u64) -> usize {
    usize::try_from(size).unwrap_or(usize::MAX)
}

/// A reader of the whole file, record by record.
pub(super) fn linear(path: &Path) -> Result<mcap::io::MessageReader<BufReader<File>>, String> {
    let file = open_file(path)?;
    let size = file
        .metadata()
        .map_err(|e| format!("{}: {e}", path.display()))?
        .len();
    let options =
        mcap::sans_io::LinearReaderOptions::default().with_record_length_limit(size_limit(size));
    Ok(mcap::io::MessageReader::new_with_options(
        BufReader::new(file),
        options,
    ))
}

/// A file without a usable summary: find its channels (those with messages) and count
/// their messages by reading it once; also returns the error that stopped the reading.
pub(super) fn scan(path: &Path) -> Result<(Vec<ChannelInfo>, Option<McapError>), String> {
    let mut channels: BTreeMap<u16, ChannelInfo> = BTreeMap::new();
    let mut error = None;
    for m in linear(path)? {
        match m {
            Ok(m) => {
                channels
                    .entry(m.channel.id)
                    .or_insert_with(|| ChannelInfo::of(&m.channel))
                    .messages += 1
            }
            Err(e) => {
                error = Some(e);
                break;
            }
        }
    }
    Ok((channels.into_values().collect(), error))
}
