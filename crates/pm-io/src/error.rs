//! The crate's single error type, [`IoError`].

use std::path::PathBuf;

/// Everything that can go wrong while writing or reading a trajectory file.
///
/// Each variant carries the data needed to say what failed: the file's path,
/// the operation or topic, and the offending value. New variants may be added
/// in minor releases, hence `#[non_exhaustive]`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum IoError {
    /// The output file could not be created.
    #[error("cannot create trajectory file {}", path.display())]
    Create {
        /// File that was to be created.
        path: PathBuf,
        /// Underlying operating-system error.
        #[source]
        source: std::io::Error,
    },

    /// The input file could not be read.
    #[error("cannot read trajectory file {}", path.display())]
    Read {
        /// File that was to be read.
        path: PathBuf,
        /// Underlying operating-system error.
        #[source]
        source: std::io::Error,
    },

    /// Flushing buffered bytes to the file or syncing it to disk failed.
    #[error("cannot flush trajectory file {} to disk while {operation}", path.display())]
    Flush {
        /// File being written.
        path: PathBuf,
        /// What the writer was doing, e.g. "finishing".
        operation: &'static str,
        /// Underlying operating-system error.
        #[source]
        source: std::io::Error,
    },

    /// The MCAP library reported an error (I/O, malformed records, CRC mismatch...).
    #[error("MCAP error in {} while {operation}", path.display())]
    Mcap {
        /// File being written or read.
        path: PathBuf,
        /// What was being done, e.g. "writing a frame" or "reading records".
        operation: &'static str,
        /// Error from the `mcap` crate.
        #[source]
        source: mcap::McapError,
    },

    /// A per-particle slice does not have one entry per particle.
    #[error("{field} has {actual} entries but positions has {expected}")]
    LengthMismatch {
        /// Name of the argument whose length is wrong (`"species"` or `"speed"`).
        field: &'static str,
        /// Number of positions, i.e. the required length.
        expected: usize,
        /// Length that was passed.
        actual: usize,
    },

    /// A simulation time cannot be stored as an MCAP log time (u64 nanoseconds).
    #[error(
        "simulation time {time} must be finite, >= 0 and below 1.8e10 s to be stored as nanoseconds"
    )]
    InvalidTime {
        /// The offending time in seconds (simulation units).
        time: f64,
    },

    /// A frame's step does not fit the 32-bit MCAP message sequence field that carries it.
    #[error(
        "frame step {step} exceeds {max}, the largest step a frame's MCAP sequence number can carry"
    )]
    StepOutOfRange {
        /// The offending step.
        step: u64,
        /// Largest step accepted (`u32::MAX`).
        max: u64,
    },

    /// An observable name is empty, reserved (`step`, `time`) or repeated.
    #[error("invalid observable name {name:?}: {reason}")]
    InvalidObservableName {
        /// The offending name.
        name: String,
        /// Why it was rejected.
        reason: &'static str,
    },

    /// An event topic is empty, does not start with `/`, or is one of the reserved topics.
    #[error("invalid event topic {topic:?}: {reason}")]
    InvalidTopic {
        /// The offending topic.
        topic: String,
        /// Why it was rejected.
        reason: &'static str,
    },

    /// An event payload is not a JSON object, or uses a reserved key.
    #[error("invalid event on {topic}: {reason}")]
    InvalidEvent {
        /// Topic the event was written to.
        topic: String,
        /// Why it was rejected.
        reason: &'static str,
    },

    /// Serialising a JSON message failed (not expected for `serde_json::Value`).
    #[error("cannot encode JSON message for {topic}")]
    EncodeJson {
        /// Topic of the message.
        topic: String,
        /// Error from `serde_json`.
        #[source]
        source: serde_json::Error,
    },

    /// A PointCloud message could not be decoded as protobuf.
    #[error("cannot decode foxglove.PointCloud on {topic} at log time {log_time} ns in {}", path.display())]
    DecodePointCloud {
        /// File being read.
        path: PathBuf,
        /// Topic of the message.
        topic: String,
        /// The message's log time in nanoseconds.
        log_time: u64,
        /// Error from `prost`.
        #[source]
        source: prost::DecodeError,
    },

    /// A PointCloud lacks a field this crate writes, or has it with another type.
    #[error("PointCloud at log time {log_time} ns in {} has no field {field:?} of numeric type {expected_type} (found type {found_type:?})", path.display())]
    MissingPointField {
        /// File being read.
        path: PathBuf,
        /// The message's log time in nanoseconds.
        log_time: u64,
        /// Name of the missing field (`x`, `y`, `z`, `species`, `speed`).
        field: &'static str,
        /// Required `PackedElementField.NumericType` value.
        expected_type: i32,
        /// Type found under that name, if the name exists.
        found_type: Option<i32>,
    },

    /// A PointCloud's data length or stride is inconsistent with its fields.
    #[error("PointCloud at log time {log_time} ns in {} has {data_len} data bytes, point_stride {point_stride} and a field ending at byte {field_end}", path.display())]
    BadPointData {
        /// File being read.
        path: PathBuf,
        /// The message's log time in nanoseconds.
        log_time: u64,
        /// Length of the `data` field.
        data_len: usize,
        /// The message's `point_stride`.
        point_stride: u32,
        /// One past the last byte of the widest field within a point.
        field_end: usize,
    },

    /// The file's summary statistics disagree with the messages found in its data section.
    #[error("{} says channel {channel_id} has {in_summary} messages, but its data section has {counted}", path.display())]
    SummaryMismatch {
        /// File being read.
        path: PathBuf,
        /// MCAP channel id.
        channel_id: u16,
        /// Count in the summary's Statistics record.
        in_summary: u64,
        /// Messages actually read.
        counted: u64,
    },

    /// A JSON message could not be parsed.
    #[error("cannot parse JSON message on {topic} at log time {log_time} ns in {}", path.display())]
    DecodeJson {
        /// File being read.
        path: PathBuf,
        /// Topic of the message.
        topic: String,
        /// The message's log time in nanoseconds.
        log_time: u64,
        /// Error from `serde_json`.
        #[source]
        source: serde_json::Error,
    },

    /// A JSON message parsed but lacks a key or has a value of the wrong type.
    #[error("JSON message on {topic} at log time {log_time} ns in {}: key {key:?} must be {expected}", path.display())]
    MalformedJson {
        /// File being read.
        path: PathBuf,
        /// Topic of the message.
        topic: String,
        /// The message's log time in nanoseconds.
        log_time: u64,
        /// The key that is missing or wrong (empty for the message itself).
        key: String,
        /// What the value should have been, e.g. "an unsigned integer".
        expected: &'static str,
    },

    /// A scene key of the metadata record ([`crate::TrajectoryMeta`]) holds a value that
    /// cannot be parsed.
    #[error("metadata key {key:?} of {} is {value:?}: expected {expected}", path.display())]
    BadMetadata {
        /// File being read.
        path: PathBuf,
        /// The key, e.g. `"frozen_ids"`.
        key: &'static str,
        /// The value found.
        value: String,
        /// What the value should be.
        expected: &'static str,
    },

    /// The caller's metadata holds a key that [`crate::TrajectoryMeta`] writes.
    #[error(
        "metadata key {key:?} is written by pm-io from the TrajectoryMeta; remove it from the caller's metadata"
    )]
    ReservedMetadataKey {
        /// The key.
        key: &'static str,
    },
}
