//! `pm-cli render` through the binary: a real run's frames and strip (what `run` records is
//! what `render` reads), the file list printed, refusals with exit code 1 naming what was
//! expected: missing files, foreign files, times outside the run, a plane a 2D run lacks. The
//! drawing itself is tested in pm-render.

use pm_render::Picture;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::{Command, Output};

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pm-cli-render-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn pm_cli(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pm-cli"))
        .args(args)
        .output()
        .unwrap()
}

fn ok(out: Output) -> Output {
    assert!(
        out.status.success(),
        "pm-cli failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// A real run of the built-in demo (2D, 20 x 20 cells): frames in a directory, a strip of
/// three frames as wide as three frames, their times written under them.
#[test]
fn a_demo_run_renders_frames_and_a_strip() {
    let traj = temp("demo.mcap");
    ok(pm_cli(&[
        "run",
        "--steps",
        "200",
        "--quiet",
        "--out",
        traj.to_str().unwrap(),
    ]));
    // `run` records what render reads beside the box: the species names, no frozen particles.
    let meta = pm_io::read_trajectory(&traj).unwrap().metadata;
    assert_eq!(
        (meta["species"].as_str(), meta["frozen_ids"].as_str()),
        (r#"["A"]"#, "[]")
    );
    let dir = temp("demo_frames");
    let strip = temp("demo_strip.png");
    let out = ok(pm_cli(&[
        "render",
        traj.to_str().unwrap(),
        "--times",
        "0,0.5,1",
        "--size",
        "240",
        "--out",
        dir.to_str().unwrap(),
        "--strip",
        strip.to_str().unwrap(),
        "--quiet",
    ]));
    // frame_every 50 at dt 0.005: frames at t = 0, 0.25, .., 1 (steps 0, 50, .., 200).
    let listed = String::from_utf8(out.stdout).unwrap();
    let frames: Vec<PathBuf> = ["00000000", "00000100", "00000200"]
        .iter()
        .map(|s| dir.join(format!("demo_{s}.png")))
        .collect();
    for f in &frames {
        assert!(
            listed.contains(f.to_str().unwrap()),
            "{} listed",
            f.display()
        );
    }
    let pictures: Vec<Picture> = frames
        .iter()
        .map(|f| Picture::read_png(f).unwrap())
        .collect();
    let s = Picture::read_png(&strip).unwrap();
    assert_eq!(
        pictures[0].width, 240,
        "square box: the frame is --size wide"
    );
    assert_eq!(
        s.width,
        3 * pictures[0].width,
        "the strip is three frames wide"
    );
    assert_eq!(s.height, pictures[0].height);
    assert_eq!(
        Picture::side_by_side(&pictures),
        s,
        "the strip is the frames side by side"
    );
    // 800 particles in a 33.8-wide box at 6.8 pixels per unit: discs of radius 3 pixels.
    // Square box: the plot ends one margin (240 / 50, rounded) above the caption.
    let bottom = 240 - 5;
    let fluid = pm_render::render::species_colour(0);
    assert!(pictures[1].count(0..240, 0..bottom, fluid) > 800 * 10);
    // The captions (t = 0.0, 0.5, 1.0) are drawn: dark text pixels, different per frame.
    let caption = |p: &Picture| -> Vec<[u8; 3]> {
        (bottom + 2..p.height)
            .flat_map(|y| (0..p.width).map(move |x| (x, y)))
            .map(|(x, y)| p.pixel(x, y))
            .collect()
    };
    for p in &pictures {
        let dark = caption(p)
            .iter()
            .filter(|c| c.iter().all(|&v| v < 64))
            .count();
        assert!(dark > 20, "text under the frame: {dark} dark pixels");
    }
    assert_ne!(
        caption(&pictures[0]),
        caption(&pictures[1]),
        "t = 0.0 vs t = 0.5"
    );

    // A time beyond the run is refused with the run's span.
    let beyond = pm_cli(&["render", traj.to_str().unwrap(), "--times", "0,7"]);
    assert_eq!(beyond.status.code(), Some(1));
    let err = String::from_utf8_lossy(&beyond.stderr);
    assert!(
        err.contains("time 7 is outside the run") && err.contains("t = 0 to 1"),
        "{err}"
    );
    // A 2D run has no xz plane.
    let plane = pm_cli(&["render", traj.to_str().unwrap(), "--plane", "xz"]);
    assert!(String::from_utf8_lossy(&plane.stderr).contains("the run is 2D"));
}

#[test]
fn missing_and_foreign_files_are_refused_with_what_was_expected() {
    let missing = pm_cli(&["render", "no/such/run.mcap"]);
    assert_eq!(missing.status.code(), Some(1));
    let err = String::from_utf8_lossy(&missing.stderr);
    assert!(
        err.contains("no/such/run.mcap does not exist")
            && err.contains("expected an MCAP trajectory written by `pm-cli run`"),
        "{err}"
    );
    let foreign = temp("foreign.mcap");
    std::fs::write(&foreign, "not an MCAP file").unwrap();
    let out = pm_cli(&["render", foreign.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("expected an MCAP trajectory"), "{err}");
    // An MCAP file without particle frames (observables only).
    let empty = temp("no_frames.mcap");
    let mut w = pm_io::TrajectoryWriter::create(&empty, &BTreeMap::new()).unwrap();
    w.write_observables(0, 0.0, &[("kinetic_energy", 1.0)])
        .unwrap();
    w.finish().unwrap();
    let out = pm_cli(&["render", empty.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(
            "holds no particle frames on /particles (its channels: /particles (0 messages), /observables (1 messages))"
        ),
        "{err}"
    );
}
