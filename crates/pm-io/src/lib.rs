//! Particle trajectories as [MCAP](https://mcap.dev) files that Foxglove and any MCAP
//! reader open without plugins.
//!
//! A file written by [`TrajectoryWriter`] holds:
//!
//! | what | topic | encoding | schema |
//! |------|-------|----------|--------|
//! | particle frames | `/particles` ([`PARTICLES_TOPIC`]) | `protobuf` | `foxglove.PointCloud` (a FileDescriptorSet) |
//! | observables | `/observables` ([`OBSERVABLES_TOPIC`]) | `json` | `pm_io.Observables` (jsonschema) |
//! | discrete events | caller's topics, e.g. `/bond_breaks` | `json` | `pm_io.Event` (jsonschema) |
//! | run description | metadata record `"scenario"` ([`METADATA_NAME`]) | | |
//! | the scene: dimension, box, species names, frozen ids | keys of that record ([`TrajectoryMeta`]) | | |
//!
//! Frames are PointClouds in frame `"world"` with fields `x`, `y`, `z` (FLOAT32),
//! `species` (UINT16) and `speed` (FLOAT32), 20 bytes per particle; see the
//! `point_cloud` module source for the layout. Every message's log time is the
//! simulation time in nanoseconds; a frame's MCAP sequence number is its step,
//! observables and events carry `step` and `time` in their JSON. Chunks are
//! zstd-compressed and closed every 1 MiB of data or [`CHUNK_MESSAGES`] messages, whichever
//! comes first, and flushed to the operating system when closed: after a crash (kill -9) a
//! stream reader recovers every message but at most the last `CHUNK_MESSAGES`.
//!
//! In Foxglove: open the file, add a 3D panel (the `/particles` topic, colour by
//! `species` or `speed`) and a Plot panel (`/observables.<name>`).
//!
//! ```no_run
//! use std::collections::BTreeMap;
//! # fn main() -> Result<(), pm_io::IoError> {
//! let metadata = BTreeMap::from([
//!     ("scenario".to_owned(), "name = \"lj\"\n...".to_owned()),
//!     ("program".to_owned(), "pm-cli 0.1.0".to_owned()),
//! ]);
//! let mut out = pm_io::TrajectoryWriter::create("run.mcap".as_ref(), &metadata)?;
//! out.write_frame(0, 0.0, &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]], &[0, 1], &[0.0, 0.5])?;
//! out.write_observables(0, 0.0, &[("kinetic_energy", 0.125)])?;
//! out.write_event("/bond_breaks", 0, 0.0, &serde_json::json!({"bond": [0, 1]}))?;
//! out.finish()?; // always, also when the run stops early
//! let back = pm_io::read_trajectory("run.mcap")?;
//! assert_eq!(back.frames.len(), 1);
//! # Ok(()) }
//! ```
//!
//! # Why `mcap` + `prost` rather than the `foxglove` SDK crate
//!
//! The official `foxglove` crate (0.30, `default-features = false`) would give typed
//! schemas and an MCAP writer, but it
//! * depends on `mcap` 0.26 while the workspace pins `mcap` 0.24, so both versions
//!   would be compiled (and reading still needs `mcap` directly, as the SDK only writes);
//! * pulls `parking_lot`, `tracing`, `arc-swap`, `smallbytes`, `delegate` and a large
//!   crate of generated schemas for the ~6 messages used here, and is built around a
//!   process-global logging context, a poor fit for a library writing several files;
//! * does not build faster: both dependency trees took 25-50 s from scratch on 2 cores,
//!   dominated by zstd's C library and the proc-macro crates they share.
//!
//! This crate therefore uses `mcap` 0.24 for the container, `prost` for the
//! PointCloud messages (six small structs written out in `point_cloud.rs`), and
//! `prost-types` to build the schema's FileDescriptorSet in code (`descriptor.rs`).
//! No network stack is involved; the C part of the build is zstd (and lz4, a default
//! feature of the workspace's `mcap`). The Python test `tests/python/check_mcap.py`
//! checks the descriptors against the official `foxglove-schemas-protobuf` package.
//!
//! # Early stops
//!
//! Call [`TrajectoryWriter::finish`] on every path, including errors: it writes the
//! summary and footer. Dropping a writer finishes it best-effort too.

#![warn(missing_docs)]

mod descriptor;
mod error;
mod events;
mod json_message;
mod observables;
mod point_cloud;
mod reader;
mod sim_time;
mod summary_order;
mod trajectory;
pub mod trajectory_meta;
mod writer;

pub use error::IoError;
pub use reader::read_trajectory;
pub use trajectory::{ChannelInfo, Event, Frame, ObservableRow, Trajectory};
pub use trajectory_meta::TrajectoryMeta;
pub use writer::{CHUNK_MESSAGES, TrajectoryWriter};

/// Topic of the particle frames (`foxglove.PointCloud`, protobuf).
pub const PARTICLES_TOPIC: &str = "/particles";

/// Topic of the observables time series (JSON).
pub const OBSERVABLES_TOPIC: &str = "/observables";

/// Schema name of the particle frames, which Foxglove's 3D panel recognises.
pub const POINT_CLOUD_SCHEMA_NAME: &str = "foxglove.PointCloud";

/// Frame id of every PointCloud; Foxglove uses it as the 3D panel's display frame.
pub const FRAME_ID: &str = "world";

/// Name of the metadata record holding the caller's key/values.
pub const METADATA_NAME: &str = "scenario";
