//! Recovering a recording that was cut short: a process killed outright (`SIGKILL`, a
//! power loss) leaves an MCAP file with no data end, summary or footer — a prefix of
//! the file it would have written, possibly ending inside a record.
//!
//! [`recover`] reads such a file record by record from its start and writes every
//! complete record again into a new, finished and indexed file: schemas and channels
//! (with their ids), messages outside chunks, every chunk that is whole and whose
//! checksum holds (its messages, schemas and channels), metadata and attachments. It
//! stops at the first record that is cut or damaged, at the data end, or at the end of
//! the file. What lay in the last, unfinished chunk is lost: the recorder keeps up to
//! one chunk ([`RecordOptions::chunk_size`](super::RecordOptions::chunk_size), 1 MiB by
//! default) in memory before it reaches the file.
//!
//! # Examples
//! ```
//! use formation_sim::record::{self, RecordOptions, Recorder, recover};
//! use formation_sim::runner::Runner;
//! use formation_sim::scenario::{Scenario, bundled};
//!
//! let mut scenario = Scenario::from_toml(bundled("tree13").unwrap())?;
//! scenario.duration = 0.5;
//! let runner = Runner::new(scenario)?;
//! let dir = tempfile::tempdir()?;
//! let path = dir.path().join("run.mcap");
//! let options = RecordOptions { chunk_size: 16 * 1024, ..RecordOptions::default() };
//! let mut recorder = Recorder::for_scenario(&path, runner.scenario(), &options)?;
//! runner.run(&mut recorder)?;
//! let written = recorder.finish()?.messages;
//!
//! // Cut the file in the middle, as a killed process leaves it …
//! let bytes = std::fs::read(&path)?;
//! let cut = dir.path().join("cut.mcap");
//! std::fs::write(&cut, &bytes[..bytes.len() / 2])?;
//! assert!(record::read(&cut).is_err());
//!
//! // … and write what it holds into a finished file.
//! let out = dir.path().join("recovered.mcap");
//! let kept = recover(&cut, &out)?;
//! assert!(!kept.complete);
//! assert!(kept.messages > 0 && kept.messages < written);
//! let summary = mcap::Summary::read(&std::fs::read(&out)?)?.expect("indexed");
//! assert_eq!(summary.stats.map(|s| s.message_count), Some(kept.messages));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::borrow::Cow;
use std::fs::File;
use std::io::{BufWriter, Read};
use std::path::Path;

use mcap::records::Record;
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};

use super::{RecordError, RecordErrorKind};

/// What [`recover`] kept.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Recovered {
    /// Messages written to the new file.
    pub messages: u64,
    /// Whole chunks read from the damaged file.
    pub chunks: u64,
    /// Schemas and channels written.
    pub channels: u64,
    /// Bytes of the damaged file read up to the last complete record.
    pub bytes_kept: u64,
    /// Size of the damaged file \[bytes\].
    pub bytes_total: u64,
    /// Whether the file was whole up to its data end (nothing was lost).
    pub complete: bool,
}

impl std::fmt::Display for Recovered {
    /// `N messages in C chunks, K of T bytes (complete | cut short …)`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} messages in {} chunks, {} of {} bytes ({})",
            self.messages,
            self.chunks,
            self.bytes_kept,
            self.bytes_total,
            if self.complete {
                "complete"
            } else {
                "cut short: the records after the last complete one are lost"
            }
        )
    }
}

/// Rewrites every complete record of the possibly cut MCAP file `input` into a finished,
/// indexed MCAP file at `output`, as the module docs say.
///
/// # Errors
/// [`RecordErrorKind::Io`] if `input` cannot be read or `output` written,
/// [`RecordErrorKind::Mcap`] if `input` does not start as an MCAP file (its magic and
/// header record are not whole) or the writer fails.
pub fn recover(
    input: impl AsRef<Path>,
    output: impl AsRef<Path>,
) -> Result<Recovered, RecordError> {
    let (input, output) = (input.as_ref(), output.as_ref());
    let mut file = File::open(input).map_err(|e| RecordError::new(input, e))?;
    let total = file
        .metadata()
        .map_err(|e| RecordError::new(input, e))?
        .len();
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default()
            .with_skip_end_magic(true)
            .with_emit_chunks(true)
            // A length field past the end of the file is damage, not a record to wait for.
            .with_record_length_limit(usize::try_from(total).unwrap_or(usize::MAX)),
    );
    let mut state = Rewrite {
        writer: None,
        output,
        kept: Recovered {
            bytes_total: total,
            ..Recovered::default()
        },
        read: 0,
    };
    while let Some(event) = reader.next_event() {
        match event {
            Ok(LinearReadEvent::ReadRequest(need)) => {
                let n = file
                    .read(reader.insert(need))
                    .map_err(|e| RecordError::new(input, e))?;
                state.read += n as u64;
                reader.notify_read(n);
            }
            Ok(LinearReadEvent::Record { opcode, data }) => {
                let Ok(record) = mcap::parse_record(opcode, data) else {
                    break;
                };
                match state.take(record) {
                    Ok(Step::Go) => {}
                    Ok(Step::End) => {
                        state.kept.complete = true;
                        break;
                    }
                    Err(Damage::Record) => break,
                    Err(Damage::Write(kind)) => return Err(RecordError::new(output, kind)),
                }
                // Everything read so far is whole records (the reader asks for a record's
                // bytes only once it has the previous one).
                state.kept.bytes_kept = state.read;
            }
            // A record cut short or damaged: everything before it is kept.
            Err(_) => break,
        }
    }
    let Some(mut writer) = state.writer.take() else {
        return Err(RecordError::new(
            input,
            RecordErrorKind::Mcap(mcap::McapError::BadMagic),
        ));
    };
    writer.finish().map_err(|e| RecordError::new(output, e))?;
    Ok(state.kept)
}

type McapWriter = mcap::Writer<BufWriter<File>>;

/// The largest uncompressed chunk \[bytes\] a recording is believed to hold (the
/// recorder's chunks are about [`RecordOptions::chunk_size`](super::RecordOptions),
/// 1 MiB by default): a chunk header claiming more is damaged.
const MAX_CHUNK: u64 = 1 << 30;

/// The records of a chunk, decompressed and checked against its checksum; `None` if
/// its size, compression or checksum says it is damaged.
fn decompressed(header: &mcap::records::ChunkHeader, data: &[u8]) -> Option<Vec<u8>> {
    if header.uncompressed_size > MAX_CHUNK {
        return None;
    }
    let size = usize::try_from(header.uncompressed_size).ok()?;
    let bytes = match header.compression.as_str() {
        "" => data.to_vec(),
        "zstd" => zstd::bulk::decompress(data, size).ok()?,
        _ => return None,
    };
    let crc_holds =
        header.uncompressed_crc == 0 || crc32fast::hash(&bytes) == header.uncompressed_crc;
    (bytes.len() == size && crc_holds).then_some(bytes)
}

/// The rewriting in progress.
struct Rewrite<'p> {
    /// Created at the header record, with its profile and library.
    writer: Option<McapWriter>,
    output: &'p Path,
    kept: Recovered,
    read: u64,
}

/// Whether to go on after a record.
enum Step {
    Go,
    /// The data end: the rest is summary.
    End,
}

/// Why the rewriting stops.
enum Damage {
    /// A record of the input is damaged (a chunk whose checksum fails, a message of a
    /// channel never declared): everything before it is kept.
    Record,
    /// Writing the output failed.
    Write(RecordErrorKind),
}

impl From<mcap::McapError> for Damage {
    fn from(e: mcap::McapError) -> Self {
        Self::Write(e.into())
    }
}

impl Rewrite<'_> {
    fn writer(&mut self) -> Result<&mut McapWriter, Damage> {
        // A file without its header record is not an MCAP file to recover.
        self.writer.as_mut().ok_or(Damage::Record)
    }

    fn take(&mut self, record: Record<'_>) -> Result<Step, Damage> {
        match record {
            Record::Header(h) => {
                if self.writer.is_some() {
                    return Err(Damage::Record);
                }
                let file = File::create(self.output).map_err(|e| Damage::Write(e.into()))?;
                let writer = mcap::WriteOptions::new()
                    .profile(h.profile)
                    .library(h.library)
                    .compression(Some(mcap::Compression::Zstd))
                    .compression_threads(0)
                    .create(BufWriter::new(file))?;
                self.writer = Some(writer);
            }
            Record::Chunk { header, data } => {
                // Decoded whole before anything is written: a chunk counts only if its
                // every record is intact and its checksum holds.
                let bytes = decompressed(&header, &data).ok_or(Damage::Record)?;
                let records = mcap::read::LinearReader::sans_magic(&bytes)
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(|_| Damage::Record)?;
                self.writer()?;
                for r in records {
                    if matches!(r, Record::Chunk { .. } | Record::Header(_)) {
                        return Err(Damage::Record);
                    }
                    self.take(r)?;
                }
                self.kept.chunks += 1;
            }
            Record::Schema { header, data } => {
                self.writer()?
                    .add_schema_with_id(header.id, &header.name, &header.encoding, &data)
                    .map_err(|_| Damage::Record)?;
                self.kept.channels += 1;
            }
            Record::Channel(c) => {
                self.writer()?
                    .add_channel_with_id(
                        c.id,
                        c.schema_id,
                        &c.topic,
                        &c.message_encoding,
                        &c.metadata,
                    )
                    .map_err(|_| Damage::Record)?;
                self.kept.channels += 1;
            }
            Record::Message { header, data } => {
                self.writer()?
                    .write_to_known_channel(&header, &data)
                    .map_err(|_| Damage::Record)?;
                self.kept.messages += 1;
            }
            Record::Metadata(m) => self.writer()?.write_metadata(&m)?,
            Record::Attachment { header, data, .. } => {
                self.writer()?.attach(&mcap::Attachment {
                    log_time: header.log_time,
                    create_time: header.create_time,
                    name: header.name,
                    media_type: header.media_type,
                    data: Cow::Borrowed(&data),
                })?;
            }
            Record::DataEnd(_) | Record::Footer(_) => return Ok(Step::End),
            // Indexes and summary records are written anew; unknown records are skipped.
            _ => {}
        }
        Ok(Step::Go)
    }
}
