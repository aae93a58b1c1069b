//! Independent check with the official Python MCAP readers: writes a trajectory and an
//! expectations file, then runs `tests/python/check_mcap.py` (workspace root) on them.
//!
//! Needs `python3` with the packages of `tests/python/requirements.txt`; without them
//! this test FAILS (it never skips), telling how to install them.

mod common;

use std::path::PathBuf;
use std::process::Command;

use pm_io::TrajectoryWriter;
use serde_json::json;

const INSTALL_HINT: &str = "pip install mcap mcap-protobuf-support foxglove-schemas-protobuf \
    (pinned: pip install -r tests/python/requirements.txt)";

const FRAMES: usize = 12;
const PARTICLES: usize = 50;

#[test]
fn python_mcap_readers_accept_the_file() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let script = root.join("tests/python/check_mcap.py");
    assert!(script.is_file(), "missing {}", script.display());

    let path = common::temp_path("python_check.mcap");
    let metadata = common::metadata();
    let mut out = TrajectoryWriter::create(&path, &metadata).unwrap();
    let mut first_positions = None;
    for frame in 0..FRAMES {
        let step = 100 * frame as u64;
        let time = 0.01 * step as f64;
        let (positions, species, speed) = common::particles(frame, PARTICLES);
        out.write_frame(step, time, &positions, &species, &speed)
            .unwrap();
        out.write_observables(
            step,
            time,
            &[("kinetic_energy", 0.5 * time), ("pressure", 1.0)],
        )
        .unwrap();
        if frame % 4 == 1 {
            out.write_event("/bond_breaks", step, time, &json!({"bond": [1, 2]}))
                .unwrap();
        }
        first_positions.get_or_insert(positions);
    }
    out.finish().unwrap();

    let expect = json!({
        "frames": FRAMES,
        "particles": PARTICLES,
        "first_positions": first_positions.unwrap(),
        "observables": FRAMES,
        "observable_names": ["kinetic_energy", "pressure"],
        "events": {"/bond_breaks": 3},
        "metadata": {
            "scenario": metadata["scenario"],
            "program": metadata["program"],
            "seed": null,
        },
    });
    let expect_path = path.with_extension("expect.json");
    std::fs::write(&expect_path, serde_json::to_vec_pretty(&expect).unwrap()).unwrap();

    let output = match Command::new("python3")
        .arg(&script)
        .arg(&path)
        .arg(&expect_path)
        .output()
    {
        Ok(output) => output,
        Err(err) => {
            panic!("cannot run python3 ({err}): install Python 3, then run `{INSTALL_HINT}`")
        }
    };
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    match output.status.code() {
        Some(0) => {
            assert!(
                stdout.contains("check_mcap: OK"),
                "unexpected output:\n{stdout}\n{stderr}"
            );
            println!("{stdout}");
        }
        Some(2) => panic!(
            "check_mcap.py could not start: {stderr}{stdout}\nRun `{INSTALL_HINT}` and retry."
        ),
        _ => panic!(
            "check_mcap.py rejected {} ({}):\n{stdout}\n{stderr}",
            path.display(),
            output.status
        ),
    }
}

#[test]
fn checker_detects_a_wrong_expectation() {
    // Guards against a checker that passes everything.
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let path = common::temp_path("python_wrong.mcap");
    let mut out = TrajectoryWriter::create(&path, &common::metadata()).unwrap();
    let (positions, species, speed) = common::particles(0, 3);
    out.write_frame(0, 0.0, &positions, &species, &speed)
        .unwrap();
    out.finish().unwrap();
    let mut wrong = positions.clone();
    wrong[2][1] += 1e-3;
    let expect = json!({"frames": 2, "particles": 3, "first_positions": wrong});
    let expect_path = path.with_extension("expect.json");
    std::fs::write(&expect_path, serde_json::to_vec(&expect).unwrap()).unwrap();

    let output = Command::new("python3")
        .arg(root.join("tests/python/check_mcap.py"))
        .arg(&path)
        .arg(&expect_path)
        .output()
        .unwrap_or_else(|err| panic!("cannot run python3 ({err}): run `{INSTALL_HINT}`"));
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_ne!(
        output.status.code(),
        Some(2),
        "check_mcap.py could not start: {stderr}\nRun `{INSTALL_HINT}`."
    );
    assert_eq!(
        output.status.code(),
        Some(1),
        "wrong expectations must fail:\n{stdout}\n{stderr}"
    );
    assert!(
        stdout.contains("frame count: got 1, expected 2"),
        "{stdout}"
    );
    assert!(stdout.contains("first frame particle 2 y"), "{stdout}");
}

/// A writer killed before `finish` (the file copied while it is still open): Python's
/// stream reader and the mcap crate's recover every message but at most the last
/// `CHUNK_MESSAGES`, frames and observable rows alike.
#[test]
fn a_file_cut_before_finish_gives_back_all_but_the_last_chunk() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let path = common::temp_path("cut_source.mcap");
    let cut = common::temp_path("cut.mcap");
    let mut out = TrajectoryWriter::create(&path, &common::metadata()).unwrap();
    let frames = 300;
    for frame in 0..frames {
        let (positions, species, speed) = common::particles(frame, 20);
        let time = frame as f64;
        out.write_frame(frame as u64, time, &positions, &species, &speed)
            .unwrap();
        out.write_observables(frame as u64, time, &[("kinetic_energy", time)])
            .unwrap();
    }
    std::fs::copy(&path, &cut).unwrap();
    out.finish().unwrap();
    let written = 2 * frames;
    let least = written - (pm_io::CHUNK_MESSAGES - 1);

    let output = Command::new("python3")
        .arg(root.join("tests/python/recover_mcap.py"))
        .arg(&cut)
        .output()
        .unwrap_or_else(|err| panic!("cannot run python3 ({err}): run `{INSTALL_HINT}`"));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(0), "recover_mcap.py: {stderr}");
    let report: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(report["ended"], "cut", "{report}");
    let count = |topic: &str| report["messages"][topic].as_u64().unwrap_or(0) as usize;
    let (frames_back, rows_back) = (count("/particles"), count("/observables"));
    assert!(
        frames_back + rows_back >= least && frames_back + rows_back < written,
        "{frames_back} frames and {rows_back} rows of {written} messages recovered"
    );
    assert!(frames_back.abs_diff(rows_back) <= 1, "{report}");

    // The mcap crate's message stream, ignoring the missing end, recovers the same.
    let bytes = std::fs::read(&cut).unwrap();
    let stream =
        mcap::MessageStream::new_with_options(&bytes, mcap::read::Options::IgnoreEndMagic.into())
            .unwrap();
    let recovered = stream.take_while(Result::is_ok).count();
    assert_eq!(recovered, frames_back + rows_back);
}
