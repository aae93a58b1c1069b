//! The in-memory form of a trajectory file, as returned by [`crate::read_trajectory`].

use std::collections::BTreeMap;

use crate::TrajectoryMeta;

/// Everything read back from a trajectory file.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory {
    /// Key/values of the `"scenario"` metadata record (empty if the file has none).
    pub metadata: BTreeMap<String, String>,
    /// The scene keys of that record, parsed (absent or empty where not recorded).
    pub meta: TrajectoryMeta,
    /// The `library` string of the MCAP header, e.g. `"pm-io 0.1.0"`.
    pub library: String,
    /// Particle frames from `/particles`, in file order.
    pub frames: Vec<Frame>,
    /// Rows from `/observables`, in file order.
    pub observables: Vec<ObservableRow>,
    /// Events from every event topic, in file order.
    pub events: Vec<Event>,
    /// Every channel in the file, by ascending id, including any this crate does not decode.
    pub channels: Vec<ChannelInfo>,
}

impl Trajectory {
    /// The channel with the given topic, if any (the first one if several share it).
    pub fn channel(&self, topic: &str) -> Option<&ChannelInfo> {
        self.channels.iter().find(|c| c.topic == topic)
    }

    /// The events written to one topic, in file order.
    pub fn events_on<'a>(&'a self, topic: &'a str) -> impl Iterator<Item = &'a Event> + 'a {
        self.events.iter().filter(move |e| e.topic == topic)
    }
}

/// One particle frame (a `foxglove.PointCloud` message).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Frame {
    /// Simulation step (the message's MCAP sequence number).
    pub step: u64,
    /// Simulation time from the PointCloud timestamp (nanosecond resolution).
    pub time: f64,
    /// Particle positions, stored as f32.
    pub positions: Vec<[f32; 3]>,
    /// Species label of each particle.
    pub species: Vec<u16>,
    /// Speed of each particle, stored as f32.
    pub speed: Vec<f32>,
}

/// One message of the `/observables` channel.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ObservableRow {
    /// Simulation step.
    pub step: u64,
    /// Simulation time, exactly as written.
    pub time: f64,
    /// Observable values by name; values written as non-finite (stored as JSON `null`)
    /// read back as NaN.
    pub values: BTreeMap<String, f64>,
}

/// One discrete event, written with [`crate::TrajectoryWriter::write_event`].
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// Topic the event was written to.
    pub topic: String,
    /// Simulation step.
    pub step: u64,
    /// Simulation time, exactly as written.
    pub time: f64,
    /// The event object as passed to `write_event` (without `step` and `time`).
    pub payload: serde_json::Value,
}

/// Description of one MCAP channel, for checking a file's layout.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct ChannelInfo {
    /// MCAP channel id.
    pub id: u16,
    /// Topic, e.g. `"/particles"`.
    pub topic: String,
    /// Message encoding, e.g. `"protobuf"` or `"json"`.
    pub message_encoding: String,
    /// Schema name, e.g. `"foxglove.PointCloud"` (empty if the channel has no schema).
    pub schema_name: String,
    /// Schema encoding, e.g. `"protobuf"` or `"jsonschema"` (empty if none).
    pub schema_encoding: String,
    /// Number of messages read on this channel.
    pub message_count: u64,
}
