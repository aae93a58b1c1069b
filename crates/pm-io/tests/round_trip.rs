//! Write a trajectory, read it back, compare everything.

mod common;

use pm_io::{IoError, TrajectoryWriter, read_trajectory};
use serde_json::json;

const FRAMES: usize = 25;
const PARTICLES: usize = 64;
const DT: f64 = 0.005;

#[test]
fn frames_observables_events_and_metadata_round_trip() {
    let path = common::temp_path("round_trip.mcap");
    let metadata = common::metadata();
    let mut out = TrajectoryWriter::create(&path, &metadata).unwrap();
    for frame in 0..FRAMES {
        let step = 10 * frame as u64;
        let time = step as f64 * DT;
        let (positions, species, speed) = common::particles(frame, PARTICLES);
        out.write_frame(step, time, &positions, &species, &speed)
            .unwrap();
        out.write_observables(
            step,
            time,
            &[("kinetic_energy", 1.5 + time), ("temperature", 1.0)],
        )
        .unwrap();
        if frame % 10 == 3 {
            out.write_event(
                "/bond_breaks",
                step,
                time,
                &json!({"bond": [frame, frame + 1], "length": 1.6}),
            )
            .unwrap();
        }
    }
    out.finish().unwrap();

    let back = read_trajectory(&path).unwrap();
    assert_eq!(back.metadata, metadata);
    assert_eq!(back.library, format!("pm-io {}", env!("CARGO_PKG_VERSION")));
    assert_eq!(back.frames.len(), FRAMES);
    for (frame, got) in back.frames.iter().enumerate() {
        let step = 10 * frame as u64;
        assert_eq!(got.step, step);
        assert!(
            (got.time - step as f64 * DT).abs() < 1e-9,
            "{} vs {}",
            got.time,
            step as f64 * DT
        );
        let (positions, species, speed) = common::particles(frame, PARTICLES);
        assert_eq!(got.positions.len(), PARTICLES);
        for (g, want) in got.positions.iter().zip(&positions) {
            for axis in 0..3 {
                // Exactly the f32 rounding of the input, i.e. within f32 precision.
                assert_eq!(g[axis], want[axis] as f32);
                let tol = f64::from(f32::EPSILON) * want[axis].abs().max(1.0);
                assert!((f64::from(g[axis]) - want[axis]).abs() <= tol);
            }
        }
        assert_eq!(got.species, species);
        let speed_f32: Vec<f32> = speed.iter().map(|&v| v as f32).collect();
        assert_eq!(got.speed, speed_f32);
    }

    assert_eq!(back.observables.len(), FRAMES);
    let row = &back.observables[4];
    assert_eq!(row.step, 40);
    assert_eq!(row.time, 40.0 * DT);
    assert_eq!(
        row.values.keys().collect::<Vec<_>>(),
        ["kinetic_energy", "temperature"]
    );
    assert_eq!(row.values["kinetic_energy"], 1.5 + 40.0 * DT);

    let events: Vec<_> = back.events_on("/bond_breaks").collect();
    assert_eq!(events.len(), 3);
    assert_eq!((events[0].step, events[0].time), (30, 30.0 * DT));
    assert_eq!(events[0].payload, json!({"bond": [3, 4], "length": 1.6}));

    let layout: Vec<_> = back
        .channels
        .iter()
        .map(|c| {
            (
                c.topic.as_str(),
                c.message_encoding.as_str(),
                c.schema_name.as_str(),
                c.schema_encoding.as_str(),
                c.message_count,
            )
        })
        .collect();
    assert_eq!(
        layout,
        [
            (
                "/particles",
                "protobuf",
                "foxglove.PointCloud",
                "protobuf",
                FRAMES as u64
            ),
            (
                "/observables",
                "json",
                "pm_io.Observables",
                "jsonschema",
                FRAMES as u64
            ),
            ("/bond_breaks", "json", "pm_io.Event", "jsonschema", 3),
        ]
    );
}

#[test]
fn log_times_are_simulation_nanoseconds_and_chunks_are_zstd() {
    let path = common::temp_path("log_times.mcap");
    let mut out = TrajectoryWriter::create(&path, &common::metadata()).unwrap();
    let (positions, species, speed) = common::particles(0, 4);
    out.write_frame(7, 1.25, &positions, &species, &speed)
        .unwrap();
    out.write_observables(7, 1.25, &[("e", 0.0)]).unwrap();
    out.finish().unwrap();

    let bytes = std::fs::read(&path).unwrap();
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("finished files have a summary");
    assert!(!summary.chunk_indexes.is_empty());
    for chunk in &summary.chunk_indexes {
        assert_eq!(chunk.compression, "zstd");
    }
    let stats = summary.stats.unwrap();
    assert_eq!(
        (stats.message_start_time, stats.message_end_time),
        (1_250_000_000, 1_250_000_000)
    );
    let metadata_names: Vec<_> = summary
        .metadata_indexes
        .iter()
        .map(|m| m.name.as_str())
        .collect();
    assert_eq!(metadata_names, ["scenario"]);
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        let message = message.unwrap();
        assert_eq!(
            (message.sequence, message.log_time, message.publish_time),
            (7, 1_250_000_000, 1_250_000_000)
        );
    }
}

#[test]
fn large_frames_span_several_chunks() {
    // 60 000 particles x 20 bytes = 1.2 MB per frame, above the 1 MiB chunk target.
    let path = common::temp_path("large.mcap");
    let mut out = TrajectoryWriter::create(&path, &common::metadata()).unwrap();
    let (positions, species, speed) = common::particles(1, 60_000);
    for step in 0..3 {
        out.write_frame(step, step as f64, &positions, &species, &speed)
            .unwrap();
    }
    out.finish().unwrap();

    let bytes = std::fs::read(&path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    assert!(
        summary.chunk_indexes.len() >= 2,
        "{} chunks",
        summary.chunk_indexes.len()
    );
    let back = read_trajectory(&path).unwrap();
    assert_eq!(back.frames.len(), 3);
    assert_eq!(
        back.frames[2].positions[59_999],
        positions[59_999].map(|v| v as f32)
    );
}

#[test]
fn invalid_calls_are_rejected_and_leave_the_file_valid() {
    let path = common::temp_path("rejected.mcap");
    let mut out = TrajectoryWriter::create(&path, &common::metadata()).unwrap();
    let (positions, species, speed) = common::particles(0, 5);

    let err = out
        .write_frame(0, 0.0, &positions, &species[..4], &speed)
        .unwrap_err();
    assert!(
        matches!(
            err,
            IoError::LengthMismatch {
                field: "species",
                expected: 5,
                actual: 4
            }
        ),
        "{err}"
    );
    let err = out
        .write_frame(0, 0.0, &positions, &species, &speed[..2])
        .unwrap_err();
    assert!(
        matches!(err, IoError::LengthMismatch { field: "speed", .. }),
        "{err}"
    );
    let err = out
        .write_frame(0, f64::NAN, &positions, &species, &speed)
        .unwrap_err();
    assert!(matches!(err, IoError::InvalidTime { .. }), "{err}");
    let err = out
        .write_frame(1 << 32, 0.0, &positions, &species, &speed)
        .unwrap_err();
    assert!(
        matches!(
            err,
            IoError::StepOutOfRange {
                step: 4_294_967_296,
                ..
            }
        ),
        "{err}"
    );
    let err = out.write_observables(0, 0.0, &[("time", 1.0)]).unwrap_err();
    assert!(
        matches!(err, IoError::InvalidObservableName { .. }),
        "{err}"
    );
    let err = out
        .write_event("/particles", 0, 0.0, &json!({}))
        .unwrap_err();
    assert!(matches!(err, IoError::InvalidTopic { .. }), "{err}");
    let err = out
        .write_event("/bonds", 0, 0.0, &json!([1, 2]))
        .unwrap_err();
    assert!(matches!(err, IoError::InvalidEvent { .. }), "{err}");

    out.write_frame(u64::from(u32::MAX), 2.0, &positions, &species, &speed)
        .unwrap();
    out.write_observables(3, 2.0, &[("e", f64::INFINITY)])
        .unwrap();
    out.finish().unwrap();

    let back = read_trajectory(&path).unwrap();
    assert_eq!(back.frames.len(), 1);
    assert_eq!(back.frames[0].step, u64::from(u32::MAX));
    assert!(back.observables[0].values["e"].is_nan());
    // The rejected event created no channel.
    assert!(back.channel("/bonds").is_none());
    assert!(back.events.is_empty());
}

#[test]
fn missing_files_and_non_mcap_files_give_errors_with_the_path() {
    let path = common::temp_path("does-not-exist.mcap");
    let err = read_trajectory(&path).unwrap_err();
    assert!(
        matches!(&err, IoError::Read { path: p, .. } if *p == path),
        "{err}"
    );
    assert!(err.to_string().contains("does-not-exist.mcap"));

    let path = common::temp_path("not-mcap.mcap");
    std::fs::write(&path, b"definitely not an MCAP file").unwrap();
    let err = read_trajectory(&path).unwrap_err();
    assert!(matches!(err, IoError::Mcap { .. }), "{err}");

    let dir = common::temp_path("no-such-dir");
    let err = TrajectoryWriter::create(&dir.join("x.mcap"), &common::metadata()).unwrap_err();
    assert!(matches!(err, IoError::Create { .. }), "{err}");
}

#[test]
fn the_scene_metadata_is_stored_beside_the_callers_and_read_back_parsed() {
    let path = common::temp_path("meta.mcap");
    let meta = pm_io::TrajectoryMeta {
        dimension: Some(3),
        box_lengths: Some(vec![10.0, 12.5, 8.0]),
        species: vec!["fluid".into(), "wall".into()],
        frozen_ids: vec![0..4, 9..10],
    };
    TrajectoryWriter::create_with_meta(&path, &common::metadata(), &meta)
        .unwrap()
        .finish()
        .unwrap();
    let back = read_trajectory(&path).unwrap();
    assert_eq!(back.meta, meta);
    let mut record = common::metadata();
    record.extend([
        ("dimension".to_owned(), "3".to_owned()),
        ("box".to_owned(), "[10.0, 12.5, 8.0]".to_owned()),
        ("species".to_owned(), r#"["fluid","wall"]"#.to_owned()),
        ("frozen_ids".to_owned(), "[[0,4],[9,10]]".to_owned()),
    ]);
    assert_eq!(
        back.metadata, record,
        "the keys and values pm-cli run wrote"
    );

    let mut taken = common::metadata();
    taken.insert("box".to_owned(), "[1.0, 1.0]".to_owned());
    let err = TrajectoryWriter::create_with_meta(&common::temp_path("taken.mcap"), &taken, &meta)
        .unwrap_err();
    assert!(
        matches!(err, IoError::ReservedMetadataKey { key: "box" }),
        "{err:?}"
    );
}

#[test]
fn a_reversed_frozen_range_is_a_read_error() {
    let path = common::temp_path("reversed.mcap");
    let mut metadata = common::metadata();
    metadata.insert("frozen_ids".to_owned(), "[[5,2]]".to_owned());
    TrajectoryWriter::create(&path, &metadata)
        .unwrap()
        .finish()
        .unwrap();
    let err = read_trajectory(&path).unwrap_err();
    assert!(
        matches!(&err, IoError::BadMetadata { key: "frozen_ids", value, .. } if value == "[[5,2]]"),
        "{err:?}"
    );
}

/// Writes a trajectory with four channels and three schemas to `path`.
fn write_four_channels(path: &std::path::Path) {
    let mut out = TrajectoryWriter::create(path, &common::metadata()).unwrap();
    for frame in 0..3 {
        let (positions, species, speed) = common::particles(frame, 8);
        let time = frame as f64;
        out.write_frame(frame as u64, time, &positions, &species, &speed)
            .unwrap();
        out.write_observables(frame as u64, time, &[("kinetic_energy", time)])
            .unwrap();
        for topic in ["/bond_breaks", "/drops"] {
            out.write_event(topic, frame as u64, time, &json!({"n": frame}))
                .unwrap();
        }
    }
    out.finish().unwrap();
}

/// The mcap writer lists the summary's schemas and channels in a random order; pm-io sorts
/// them by id, so the same calls write the same bytes (and the file still reads back, its
/// summary CRC checked).
#[test]
fn the_same_trajectory_written_twice_is_the_same_bytes() {
    let (a, b) = (
        common::temp_path("same_a.mcap"),
        common::temp_path("same_b.mcap"),
    );
    write_four_channels(&a);
    write_four_channels(&b);
    assert!(
        std::fs::read(&a).unwrap() == std::fs::read(&b).unwrap(),
        "two writes of one trajectory differ"
    );
    let back = read_trajectory(&a).unwrap();
    let ids: Vec<u16> = back.channels.iter().map(|c| c.id).collect();
    assert_eq!(ids.len(), 4);
    assert_eq!(back.events.len(), 6);
}
