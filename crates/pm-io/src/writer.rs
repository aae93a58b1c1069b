//! [`TrajectoryWriter`]: writes frames, observables, events and metadata to an MCAP file.

use std::collections::{BTreeMap, HashMap};
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use mcap::records::{MessageHeader, Metadata};
use mcap::{Compression, WriteOptions};

use crate::point_cloud::FrameEncoder;
use crate::{IoError, TrajectoryMeta, descriptor, events, observables, sim_time, summary_order};

/// Target uncompressed chunk size: chunks are compressed and written out when they
/// pass this size, so a long run reaches disk every MiB of data or so.
const CHUNK_SIZE: u64 = 1024 * 1024;

/// Most messages in one chunk: a chunk is also closed, compressed and flushed to the
/// operating system after this many messages, so that a killed process loses at most the
/// last `CHUNK_MESSAGES` messages (or the last 1 MiB of data, whichever is fewer). A count,
/// not a wall-clock time, so that identical runs still write identical files.
pub const CHUNK_MESSAGES: usize = 256;

type McapWriter = mcap::Writer<BufWriter<File>>;

/// Writes one trajectory file.
///
/// Create it with [`TrajectoryWriter::create`], write frames, observables and events
/// in simulation order, then **call [`TrajectoryWriter::finish`]**, also on error paths
/// (e.g. when the simulation stops early): `finish` writes the summary and footer that
/// make the file a complete, indexed MCAP file and reports any I/O error.
///
/// Dropping an unfinished writer finishes it on a best-effort basis, so an early
/// return or a panic that unwinds still leaves a valid file; errors there cannot be
/// returned and are printed to stderr. A process that is killed leaves a file without
/// summary: every message but at most the last [`CHUNK_MESSAGES`] is in a complete chunk
/// that a stream reader reads (or `mcap recover` salvages).
///
/// Every message's MCAP log time (and publish time) is the simulation time in
/// nanoseconds, `round(time * 1e9)`; times must be finite and non-negative.
pub struct TrajectoryWriter {
    path: PathBuf,
    /// `None` once finished.
    mcap: Option<McapWriter>,
    /// Messages written since the writer last closed a chunk itself.
    in_chunk: usize,
    particles_channel: u16,
    /// Created by the first `write_observables`, with a schema naming its observables.
    observables_channel: Option<u16>,
    event_schema: Option<u16>,
    event_channels: HashMap<String, u16>,
    frames: FrameEncoder,
}

impl TrajectoryWriter {
    /// Creates (or truncates) the file at `path` and writes the header, the
    /// `"scenario"` metadata record and the `/particles` channel.
    ///
    /// `metadata` is stored as given; by convention it holds `"scenario"` (the scenario
    /// text) and `"program"` (e.g. `"pm-cli 0.1.0"`), plus any other keys. The MCAP
    /// header's `library` field is set to `"pm-io <version>"`.
    pub fn create(path: &Path, metadata: &BTreeMap<String, String>) -> Result<Self, IoError> {
        Self::create_record(path, metadata)
    }

    /// [`TrajectoryWriter::create`] with the scene's [`TrajectoryMeta`] stored beside
    /// `metadata` in the same record (its keys, [`TrajectoryMeta::entries`]), so that a
    /// picture of the frames knows the box, the species names and the walls
    /// (`pm-cli render`, `pm_render::render`).
    ///
    /// `metadata` must not hold those keys ([`IoError::ReservedMetadataKey`]).
    pub fn create_with_meta(
        path: &Path,
        metadata: &BTreeMap<String, String>,
        meta: &TrajectoryMeta,
    ) -> Result<Self, IoError> {
        let mut record = metadata.clone();
        for (key, value) in meta.entries() {
            if record.insert(key.to_owned(), value).is_some() {
                return Err(IoError::ReservedMetadataKey { key });
            }
        }
        Self::create_record(path, &record)
    }

    /// Creates the file with `metadata` as the whole `"scenario"` record.
    fn create_record(path: &Path, metadata: &BTreeMap<String, String>) -> Result<Self, IoError> {
        // Readable too: `finish` reads the summary back to order it.
        let file = File::options()
            .read(true)
            .write(true)
            .create(true)
            .truncate(true)
            .open(path)
            .map_err(|source| IoError::Create {
                path: path.to_owned(),
                source,
            })?;
        let mcap_err = |operation| {
            move |source| IoError::Mcap {
                path: path.to_owned(),
                operation,
                source,
            }
        };
        let options = WriteOptions::new()
            .compression(Some(Compression::Zstd))
            .chunk_size(Some(CHUNK_SIZE))
            // Compress on the calling thread: no helper threads competing with the
            // simulation's own, and 1 MiB chunks compress in a few milliseconds.
            .compression_threads(0)
            .library(format!("pm-io {}", env!("CARGO_PKG_VERSION")));
        let mut mcap = options
            .create(BufWriter::new(file))
            .map_err(mcap_err("writing the MCAP header"))?;
        mcap.write_metadata(&Metadata {
            name: crate::METADATA_NAME.to_owned(),
            metadata: metadata.clone(),
        })
        .map_err(mcap_err("writing the scenario metadata"))?;
        let schema = mcap
            .add_schema(
                crate::POINT_CLOUD_SCHEMA_NAME,
                "protobuf",
                &descriptor::point_cloud_descriptor_set(),
            )
            .map_err(mcap_err("adding the PointCloud schema"))?;
        let particles_channel = mcap
            .add_channel(schema, crate::PARTICLES_TOPIC, "protobuf", &BTreeMap::new())
            .map_err(mcap_err("adding the /particles channel"))?;
        Ok(Self {
            path: path.to_owned(),
            mcap: Some(mcap),
            in_chunk: 0,
            particles_channel,
            observables_channel: None,
            event_schema: None,
            event_channels: HashMap::new(),
            frames: FrameEncoder::new(),
        })
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Writes one particle frame as a `foxglove.PointCloud` on `/particles`.
    ///
    /// `species` and `speed` must have one entry per position. Positions and speeds
    /// are stored as f32. The step is stored as the message's sequence number, which is
    /// 32 bits wide: steps above `u32::MAX` are rejected.
    pub fn write_frame(
        &mut self,
        step: u64,
        time: f64,
        positions: &[[f64; 3]],
        species: &[u16],
        speed: &[f64],
    ) -> Result<(), IoError> {
        for (field, len) in [("species", species.len()), ("speed", speed.len())] {
            if len != positions.len() {
                return Err(IoError::LengthMismatch {
                    field,
                    expected: positions.len(),
                    actual: len,
                });
            }
        }
        let sequence = u32::try_from(step).map_err(|_| IoError::StepOutOfRange {
            step,
            max: u64::from(u32::MAX),
        })?;
        let log_time = sim_time::to_nanos(time)?;
        let data = self.frames.encode(log_time, positions, species, speed);
        write_message(
            &mut self.mcap,
            &mut self.in_chunk,
            &self.path,
            header(self.particles_channel, sequence, log_time),
            data,
            "writing a frame",
        )
    }

    /// Writes one row of observables on `/observables`:
    /// `{"step": step, "time": time, "<name>": value, ...}`.
    ///
    /// Names must be non-empty, unique, and not `step` or `time`. The channel's JSON
    /// Schema lists the names of the first row, so use the same names in every row.
    /// Non-finite values are written as `null`.
    pub fn write_observables(
        &mut self,
        step: u64,
        time: f64,
        values: &[(&str, f64)],
    ) -> Result<(), IoError> {
        observables::validate_names(values)?;
        let log_time = sim_time::to_nanos(time)?;
        let data = observables::encode(step, time, values)?;
        let channel_id = match self.observables_channel {
            Some(id) => id,
            None => {
                let names: Vec<&str> = values.iter().map(|(n, _)| *n).collect();
                let id = self.add_json_channel(
                    observables::SCHEMA_NAME,
                    &observables::schema(&names),
                    crate::OBSERVABLES_TOPIC,
                    "adding the /observables channel",
                )?;
                *self.observables_channel.insert(id)
            }
        };
        self.write_json(channel_id, step, log_time, &data, "writing observables")
    }

    /// Writes one discrete event on `topic` (created on first use):
    /// the keys of `event` with `step` and `time` added.
    ///
    /// `topic` must start with `/` and must not be `/particles` or `/observables`;
    /// `event` must be a JSON object without `step` or `time` keys.
    pub fn write_event(
        &mut self,
        topic: &str,
        step: u64,
        time: f64,
        event: &serde_json::Value,
    ) -> Result<(), IoError> {
        let log_time = sim_time::to_nanos(time)?;
        if !self.event_channels.contains_key(topic) {
            events::validate_topic(topic)?;
        }
        // Encode before creating a channel so that a rejected event leaves no trace.
        let data = events::encode(topic, step, time, event)?;
        let channel_id = match self.event_channels.get(topic) {
            Some(&id) => id,
            None => {
                let id = self.add_json_channel(
                    events::SCHEMA_NAME,
                    &events::schema(),
                    topic,
                    "adding an event channel",
                )?;
                self.event_channels.insert(topic.to_owned(), id);
                id
            }
        };
        self.write_json(channel_id, step, log_time, &data, "writing an event")
    }

    /// Compresses and writes out the current chunk and flushes it to the operating
    /// system, so that everything written so far survives a crash (recoverable with
    /// `mcap recover` or a stream reader). Not needed for correctness; chunks are written
    /// every 1 MiB or [`CHUNK_MESSAGES`] messages anyway.
    pub fn flush(&mut self) -> Result<(), IoError> {
        let mcap = self
            .mcap
            .as_mut()
            .expect("a TrajectoryWriter is only finished by finish or drop");
        flush_chunk(mcap, &mut self.in_chunk, &self.path)
    }

    /// Writes the last chunk, the summary section and the footer, then syncs the file
    /// to disk. Always call this, also when stopping early. The same calls give the same
    /// bytes: the summary lists schemas and channels by ascending id.
    pub fn finish(mut self) -> Result<(), IoError> {
        self.finish_in_place()
    }

    fn finish_in_place(&mut self) -> Result<(), IoError> {
        let Some(mut mcap) = self.mcap.take() else {
            return Ok(());
        };
        mcap.finish().map_err(|source| IoError::Mcap {
            path: self.path.clone(),
            operation: "finishing (writing the summary and footer)",
            source,
        })?;
        let flush_err = |source| IoError::Flush {
            path: self.path.clone(),
            operation: "finishing",
            source,
        };
        let mut file = mcap
            .into_inner()
            .into_inner()
            .map_err(|e| flush_err(e.into_error()))?;
        summary_order::order_summary(&mut file).map_err(|source| IoError::Flush {
            path: self.path.clone(),
            operation: "ordering the summary section",
            source,
        })?;
        file.sync_all().map_err(flush_err)
    }

    fn add_json_channel(
        &mut self,
        schema_name: &str,
        schema: &[u8],
        topic: &str,
        operation: &'static str,
    ) -> Result<u16, IoError> {
        let mcap = self
            .mcap
            .as_mut()
            .expect("a TrajectoryWriter is only finished by finish or drop");
        let path = &self.path;
        let mcap_err = |source| IoError::Mcap {
            path: path.clone(),
            operation,
            source,
        };
        let schema_id = if schema_name == events::SCHEMA_NAME {
            match self.event_schema {
                Some(id) => id,
                None => *self.event_schema.insert(
                    mcap.add_schema(schema_name, "jsonschema", schema)
                        .map_err(mcap_err)?,
                ),
            }
        } else {
            mcap.add_schema(schema_name, "jsonschema", schema)
                .map_err(mcap_err)?
        };
        mcap.add_channel(schema_id, topic, "json", &BTreeMap::new())
            .map_err(mcap_err)
    }

    fn write_json(
        &mut self,
        channel_id: u16,
        step: u64,
        log_time: u64,
        data: &[u8],
        operation: &'static str,
    ) -> Result<(), IoError> {
        // The JSON carries the full step; the sequence keeps its low 32 bits.
        write_message(
            &mut self.mcap,
            &mut self.in_chunk,
            &self.path,
            header(channel_id, step as u32, log_time),
            data,
            operation,
        )
    }
}

/// Writes one message on a known channel: the one place that talks to the MCAP writer.
/// A free function over the two fields it needs, so that a frame encoded into the writer's
/// own buffer can be passed while that buffer is borrowed.
/// Closes a chunk after [`CHUNK_MESSAGES`] messages.
fn write_message(
    mcap: &mut Option<McapWriter>,
    in_chunk: &mut usize,
    path: &std::path::Path,
    header: MessageHeader,
    data: &[u8],
    operation: &'static str,
) -> Result<(), IoError> {
    let mcap = mcap
        .as_mut()
        .expect("a TrajectoryWriter is only finished by finish or drop");
    mcap.write_to_known_channel(&header, data)
        .map_err(|source| IoError::Mcap {
            path: path.to_owned(),
            operation,
            source,
        })?;
    *in_chunk += 1;
    if *in_chunk >= CHUNK_MESSAGES {
        flush_chunk(mcap, in_chunk, path)?;
    }
    Ok(())
}

/// The header of a message on `channel_id`, published at its log time.
fn header(channel_id: u16, sequence: u32, log_time: u64) -> MessageHeader {
    MessageHeader {
        channel_id,
        sequence,
        log_time,
        publish_time: log_time,
    }
}

/// Closes, compresses and writes out the current chunk and flushes the file's buffer to the
/// operating system (a write error, e.g. a full disk, carries the OS error as its source).
fn flush_chunk(mcap: &mut McapWriter, in_chunk: &mut usize, path: &Path) -> Result<(), IoError> {
    *in_chunk = 0;
    mcap.flush().map_err(|source| IoError::Mcap {
        path: path.to_owned(),
        operation: "flushing the current chunk",
        source,
    })
}

impl Drop for TrajectoryWriter {
    /// Finishes the file if [`TrajectoryWriter::finish`] was not called.
    fn drop(&mut self) {
        if self.mcap.is_some()
            && let Err(err) = self.finish_in_place()
        {
            let mut message = err.to_string();
            let mut source = std::error::Error::source(&err);
            while let Some(cause) = source {
                message.push_str(": ");
                message.push_str(&cause.to_string());
                source = cause.source();
            }
            eprintln!("pm-io: could not finish the trajectory file on drop: {message}");
        }
    }
}

impl std::fmt::Debug for TrajectoryWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TrajectoryWriter")
            .field("path", &self.path)
            .field("finished", &self.mcap.is_none())
            .field(
                "event_topics",
                &self.event_channels.keys().collect::<Vec<_>>(),
            )
            .finish_non_exhaustive()
    }
}
