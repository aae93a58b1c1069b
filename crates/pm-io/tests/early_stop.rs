//! A run that stops early must still leave a valid, readable file.

mod common;

use pm_io::{IoError, TrajectoryWriter, read_trajectory};

fn write_frames(out: &mut TrajectoryWriter, frames: usize) {
    for frame in 0..frames {
        let (positions, species, speed) = common::particles(frame, 16);
        out.write_frame(
            frame as u64,
            frame as f64 * 0.1,
            &positions,
            &species,
            &speed,
        )
        .unwrap();
        out.write_observables(frame as u64, frame as f64 * 0.1, &[("e", frame as f64)])
            .unwrap();
    }
}

/// The summary and footer must be there, with correct counts.
fn assert_complete(path: &std::path::Path, frames: usize) {
    let bytes = std::fs::read(path).unwrap();
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("summary section present");
    assert_eq!(summary.stats.unwrap().message_count, 2 * frames as u64);
    let back = read_trajectory(path).unwrap();
    assert_eq!(back.frames.len(), frames);
    assert_eq!(back.observables.len(), frames);
    assert_eq!(back.metadata, common::metadata());
    assert_eq!(back.frames.last().unwrap().step, frames as u64 - 1);
}

#[test]
fn file_finished_after_a_few_frames_is_readable() {
    let path = common::temp_path("few_frames.mcap");
    let mut out = TrajectoryWriter::create(&path, &common::metadata()).unwrap();
    write_frames(&mut out, 3);
    out.finish().unwrap();
    assert_complete(&path, 3);
}

#[test]
fn file_with_no_frames_is_readable() {
    let path = common::temp_path("no_frames.mcap");
    TrajectoryWriter::create(&path, &common::metadata())
        .unwrap()
        .finish()
        .unwrap();
    let back = read_trajectory(&path).unwrap();
    assert!(back.frames.is_empty());
    assert_eq!(back.metadata, common::metadata());
    assert_eq!(back.channel("/particles").unwrap().message_count, 0);
}

/// A simulation that fails after a few frames and returns its error with `?`,
/// without calling `finish`: the drop finishes the file.
fn run_that_fails(path: &std::path::Path) -> Result<(), IoError> {
    let mut out = TrajectoryWriter::create(path, &common::metadata())?;
    write_frames(&mut out, 4);
    let (positions, species, speed) = common::particles(0, 16);
    out.write_frame(4, f64::NAN, &positions, &species, &speed)?; // fails: NaN time
    out.finish()
}

#[test]
fn early_return_without_finish_is_finished_on_drop() {
    let path = common::temp_path("early_return.mcap");
    let err = run_that_fails(&path).unwrap_err();
    assert!(matches!(err, IoError::InvalidTime { .. }));
    assert_complete(&path, 4);
}

#[test]
fn panic_unwinding_finishes_on_drop() {
    let path = common::temp_path("panic.mcap");
    let inner = path.clone();
    let result = std::panic::catch_unwind(move || {
        let mut out = TrajectoryWriter::create(&inner, &common::metadata()).unwrap();
        write_frames(&mut out, 2);
        panic!("simulation blew up");
    });
    assert!(result.is_err());
    assert_complete(&path, 2);
}

#[test]
fn unfinished_file_is_reported_not_misread() {
    // A writer that is never finished nor dropped (as if the process were killed),
    // after an explicit flush: the data is on disk but the summary and footer are not.
    let path = common::temp_path("killed.mcap");
    let mut out = TrajectoryWriter::create(&path, &common::metadata()).unwrap();
    write_frames(&mut out, 2);
    out.flush().unwrap();
    std::mem::forget(out);
    let err = read_trajectory(&path).unwrap_err();
    assert!(matches!(err, IoError::Mcap { .. }), "{err}");
    // The flushed chunk is intact: a lenient reader (as `mcap recover` uses) finds it.
    let bytes = std::fs::read(&path).unwrap();
    let options = mcap::read::Options::IgnoreEndMagic.into();
    let messages = mcap::MessageStream::new_with_options(&bytes, options)
        .unwrap()
        .take_while(Result::is_ok)
        .count();
    assert_eq!(messages, 4);
}

/// A full disk (Linux's /dev/full) is an error with the operating system's reason in its
/// chain: here already from `create`, whose header, metadata and schema overflow the write
/// buffer.
#[cfg(target_os = "linux")]
#[test]
fn a_full_disk_is_an_error_with_the_os_reason() {
    let err = TrajectoryWriter::create("/dev/full".as_ref(), &common::metadata()).unwrap_err();
    let mut chain = err.to_string();
    let mut source = std::error::Error::source(&err);
    while let Some(cause) = source {
        chain.push_str(&format!(": {cause}"));
        source = cause.source();
    }
    assert!(chain.contains("No space left on device"), "{chain}");
}
