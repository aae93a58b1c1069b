//! [`read_trajectory`]: reads a file written by [`crate::TrajectoryWriter`] back into memory.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use mcap::records::Record;

use crate::json_message::JsonContext;
use crate::point_cloud::{self, MessageContext};
use crate::trajectory::{ChannelInfo, Frame, Trajectory};
use crate::{IoError, TrajectoryMeta, events, observables};

/// What a channel holds, decided from its topic, schema name and encodings.
#[derive(Clone, Copy)]
enum Kind {
    Frames,
    Observables,
    Events,
    /// Written by someone else: listed in [`Trajectory::channels`] but not decoded.
    Other,
}

/// Reads a whole trajectory file into memory.
///
/// The file must be a complete MCAP file (a writer that was finished, explicitly or on
/// drop); chunk, data-section and summary CRCs are verified, and so are the message
/// counts in the summary. Channels this crate does not write are listed in
/// [`Trajectory::channels`] but otherwise skipped. The scene keys of the metadata
/// ([`TrajectoryMeta`]) are parsed: a malformed one is an [`IoError::BadMetadata`].
///
/// The whole file is loaded into memory, which suits tests and post-processing of
/// moderate runs.
pub fn read_trajectory(path: impl AsRef<Path>) -> Result<Trajectory, IoError> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|source| IoError::Read {
        path: path.to_owned(),
        source,
    })?;
    let mcap_err = |source| IoError::Mcap {
        path: path.to_owned(),
        operation: "reading records",
        source,
    };

    let mut trajectory = Trajectory::default();
    // Schema id -> (name, encoding).
    let mut schemas: HashMap<u16, (String, String)> = HashMap::new();
    let mut channels: BTreeMap<u16, (ChannelInfo, Kind)> = BTreeMap::new();
    let mut summary_counts: Option<BTreeMap<u16, u64>> = None;

    for record in mcap::read::ChunkFlattener::new(&bytes).map_err(mcap_err)? {
        match record.map_err(mcap_err)? {
            Record::Header(header) => trajectory.library = header.library,
            Record::Schema { header, .. } => {
                schemas.insert(header.id, (header.name, header.encoding));
            }
            Record::Channel(channel) => {
                // The summary section repeats channels; keep the first (counted) entry.
                channels.entry(channel.id).or_insert_with(|| {
                    let (schema_name, schema_encoding) =
                        schemas.get(&channel.schema_id).cloned().unwrap_or_default();
                    let kind = classify(&channel.topic, &channel.message_encoding, &schema_name);
                    let info = ChannelInfo {
                        id: channel.id,
                        topic: channel.topic,
                        message_encoding: channel.message_encoding,
                        schema_name,
                        schema_encoding,
                        message_count: 0,
                    };
                    (info, kind)
                });
            }
            Record::Metadata(metadata) if metadata.name == crate::METADATA_NAME => {
                trajectory.metadata = metadata.metadata;
            }
            Record::Statistics(stats) => summary_counts = Some(stats.channel_message_counts),
            Record::Message { header, data } => {
                let Some((info, kind)) = channels.get_mut(&header.channel_id) else {
                    return Err(mcap_err(mcap::McapError::UnknownChannel(
                        header.sequence,
                        header.channel_id,
                    )));
                };
                info.message_count += 1;
                match kind {
                    Kind::Frames => {
                        let ctx = MessageContext {
                            path,
                            topic: &info.topic,
                            log_time: header.log_time,
                        };
                        let decoded = point_cloud::decode_frame(&data, &ctx)?;
                        trajectory.frames.push(Frame {
                            step: u64::from(header.sequence),
                            time: decoded.time,
                            positions: decoded.positions,
                            species: decoded.species,
                            speed: decoded.speed,
                        });
                    }
                    Kind::Observables => {
                        let ctx = JsonContext {
                            path,
                            topic: &info.topic,
                            log_time: header.log_time,
                        };
                        trajectory
                            .observables
                            .push(observables::decode(&data, &ctx)?);
                    }
                    Kind::Events => {
                        let ctx = JsonContext {
                            path,
                            topic: &info.topic,
                            log_time: header.log_time,
                        };
                        trajectory.events.push(events::decode(&data, &ctx)?);
                    }
                    Kind::Other => {}
                }
            }
            _ => {}
        }
    }

    if let Some(summary_counts) = summary_counts {
        for (id, (info, _)) in &channels {
            let in_summary = summary_counts.get(id).copied().unwrap_or(0);
            if in_summary != info.message_count {
                return Err(IoError::SummaryMismatch {
                    path: path.to_owned(),
                    channel_id: *id,
                    in_summary,
                    counted: info.message_count,
                });
            }
        }
    }
    trajectory.meta = TrajectoryMeta::parse(&trajectory.metadata, path)?;
    trajectory.channels = channels.into_values().map(|(info, _)| info).collect();
    Ok(trajectory)
}

fn classify(topic: &str, message_encoding: &str, schema_name: &str) -> Kind {
    match (message_encoding, schema_name) {
        ("protobuf", crate::POINT_CLOUD_SCHEMA_NAME) if topic == crate::PARTICLES_TOPIC => {
            Kind::Frames
        }
        ("json", observables::SCHEMA_NAME) if topic == crate::OBSERVABLES_TOPIC => {
            Kind::Observables
        }
        ("json", events::SCHEMA_NAME) => Kind::Events,
        _ => Kind::Other,
    }
}
