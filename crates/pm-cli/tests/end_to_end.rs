//! End to end: a scenario runs to an MCAP file; the run is bitwise identical on 1 and 2
//! threads; the file reads back with our reader and with the independent Python readers,
//! whose decoded first frame equals the simulation's initial positions.

use pm_cli::{RunOptions, Status, load_str, run};
use pmcore::{DVec2, Vector};
use std::path::PathBuf;
use std::process::Command;

const STEPS: u64 = 300;

fn demo() -> pm_cli::Loaded {
    load_str(pm_cli::DEMO_SCENARIO, "demo").unwrap()
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pm-cli-e2e-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn opts(threads: usize, out: Option<PathBuf>) -> RunOptions {
    RunOptions {
        threads,
        out,
        steps: Some(STEPS),
        equilibration: Some(100),
        progress: false,
    }
}

#[test]
fn one_and_two_threads_give_identical_runs() {
    let loaded = demo();
    let (a, b) = (temp("t1.mcap"), temp("t2.mcap"));
    let s1 = run(&loaded, &opts(1, Some(a.clone()))).unwrap();
    let s2 = run(&loaded, &opts(2, Some(b.clone()))).unwrap();
    assert_eq!((s1.threads, s2.threads), (1, 2));
    assert_eq!(s1.status, Status::Completed);
    for (name, e1) in &s1.observables {
        let e2 = &s2.observables[name];
        assert_eq!(
            e1.mean.to_bits(),
            e2.mean.to_bits(),
            "{name} differs between 1 and 2 threads"
        );
    }
    let (t1, t2) = (
        pm_io::read_trajectory(&a).unwrap(),
        pm_io::read_trajectory(&b).unwrap(),
    );
    assert_eq!(t1.frames.len(), t2.frames.len());
    for (f1, f2) in t1.frames.iter().zip(&t2.frames) {
        assert_eq!(
            f1.positions, f2.positions,
            "frame at step {} differs",
            f1.step
        );
        assert_eq!(f1.speed, f2.speed, "speeds at step {} differ", f1.step);
    }
}

#[test]
fn trajectory_reads_back_with_our_reader_and_the_python_readers() {
    let loaded = demo();
    let path = temp("demo.mcap");
    let summary = run(&loaded, &opts(2, Some(path.clone()))).unwrap();
    let t = pm_io::read_trajectory(&path).unwrap();
    let frame_every = loaded.scenario().run.frame_every;
    let sample_every = loaded.scenario().run.sample_every;
    assert_eq!(
        t.frames.len() as u64,
        STEPS / frame_every + 1,
        "frames at 0, {frame_every}, .."
    );
    assert_eq!(t.observables.len() as u64, STEPS / sample_every + 1);
    assert_eq!(t.frames[0].positions.len(), summary.particles);
    assert_eq!(t.metadata["scenario"], loaded.text);
    assert!(t.metadata["program"].starts_with("pm-cli "));

    // The simulation's own initial positions, ordered by id and wrapped as written.
    let scene = pm_cli::build::build_scene::<DVec2>(loaded.checked()).unwrap();
    let p = scene.particles();
    let initial: Vec<[f64; 3]> = p
        .slots_by_id()
        .iter()
        .map(|&s| scene.system.bx.wrap(p.pos[s as usize]).to_array3())
        .collect();
    for (ours, sim) in t.frames[0].positions.iter().zip(&initial) {
        for a in 0..3 {
            assert_eq!(ours[a], sim[a] as f32);
        }
    }

    let expect = serde_json::json!({
        "frames": t.frames.len(),
        "particles": summary.particles,
        "first_positions": initial,
        "observables": t.observables.len(),
        "observable_names": ["temperature", "pressure", "potential_energy", "kinetic_energy"],
        "metadata": { "scenario": loaded.text, "program": null },
    });
    let expect_path = temp("demo_expect.json");
    std::fs::write(&expect_path, expect.to_string()).unwrap();
    let script = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/python/check_mcap.py");
    let out = Command::new("python3")
        .arg(&script)
        .arg(&path)
        .arg(&expect_path)
        .output()
        .expect("python3 must be installed (pip install -r tests/python/requirements.txt)");
    assert!(
        out.status.success(),
        "the Python MCAP readers rejected the file (pip install -r tests/python/requirements.txt):\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn an_unstable_run_stops_with_the_step_and_particle_and_leaves_a_readable_file() {
    // dt = 0.05 is ten times the usual LJ step: the hot liquid's particles overshoot.
    let text = pm_cli::DEMO_SCENARIO
        .replace("dt: 0.005", "dt: 0.05")
        .replace("kt: 0.8)", "kt: 3.0)");
    let loaded = load_str(&text, "unstable demo").unwrap();
    let path = temp("unstable.mcap");
    let summary = run(
        &loaded,
        &RunOptions {
            threads: 2,
            out: Some(path.clone()),
            steps: Some(2000),
            equilibration: Some(0),
            progress: false,
        },
    )
    .unwrap();
    let Status::Failed(message) = &summary.status else {
        panic!(
            "expected the guard to stop the run, got {:?}",
            summary.status
        )
    };
    assert!(
        message.starts_with(&format!("step {}:", summary.steps)),
        "{message}"
    );
    assert!(message.contains("particle"), "{message}");
    assert!(
        message.contains("dt"),
        "the message suggests a time step: {message}"
    );
    assert!(summary.steps < 2000);
    let t = pm_io::read_trajectory(&path).expect("the file written before the stop is readable");
    let last = t.frames.last().unwrap();
    assert_eq!(last.step, summary.steps, "the last state is in the file");
    assert!(
        last.positions.iter().flatten().all(|x| x.is_finite()),
        "no NaN is written"
    );
}

#[test]
fn ctrl_c_stops_cleanly_with_everything_written() {
    let dir = temp("interrupt");
    std::fs::create_dir_all(&dir).unwrap();
    let (mcap, json) = (dir.join("run.mcap"), dir.join("summary.json"));
    let scenario = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/lj_liquid.ron");
    let mut child = Command::new(env!("CARGO_BIN_EXE_pm-cli"))
        .arg("run")
        .arg(&scenario)
        .args(["--quiet", "--threads", "1", "--out"])
        .arg(&mcap)
        .arg("--summary")
        .arg(&json)
        .spawn()
        .unwrap();
    // Let it start stepping (the full run takes tens of seconds), then interrupt.
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "interrupted runs exit with 130");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(summary["status"]["kind"], "interrupted");
    let steps = summary["steps"].as_u64().unwrap();
    assert!(steps > 0 && steps < 40000, "stopped part way: {steps}");
    let t = pm_io::read_trajectory(&mcap).expect("the interrupted run's file is readable");
    assert_eq!(t.frames.last().unwrap().step, steps);
}
