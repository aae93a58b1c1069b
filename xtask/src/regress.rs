//! `cargo xtask regress`: runs the short version of every scenario in `scenarios/` and
//! compares rounded observables against insta snapshots in `xtask/snapshots/`.
//!
//! The snapshot of a scenario holds, for each observable, the mean over the short run's
//! production part rounded to 6 significant digits, plus the step count (and, for a scene
//! with bonds, the broken-bond counts at the end). Runs are bitwise
//! deterministic for any thread count, so a changed digit means changed physics or
//! numerics: review it (`cargo insta review`) rather than accept it blindly.

use pm_cli::{RunOptions, Status, load_file};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Scenario files in `scenarios/`, sorted.
pub fn scenario_files() -> Vec<PathBuf> {
    let dir = crate::workspace_root().join("scenarios");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    files.sort();
    files
}

/// `x` rounded to `digits` significant digits, printed without trailing noise.
pub fn round_sig(x: f64, digits: i32) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let magnitude = x.abs().log10().floor() as i32;
    let decimals = (digits - 1 - magnitude).max(0) as usize;
    let scale = 10f64.powi(digits - 1 - magnitude);
    let r = (x * scale).round() / scale;
    if r == 0.0 {
        "0".to_owned()
    } else {
        format!("{r:.decimals$}")
    }
}

/// Observables whose mean is round-off (momentum): snapshotting their digits would only
/// record noise.
fn is_noise(name: &str) -> bool {
    name.starts_with("momentum_")
}

/// The snapshot text of one scenario's short run.
pub fn snapshot_of(path: &std::path::Path, threads: usize) -> (String, String) {
    let loaded = load_file(path).unwrap_or_else(|e| panic!("{e}"));
    let short = loaded.scenario().run.regress;
    let opts = RunOptions {
        threads,
        out: None,
        steps: short.map(|s| s.steps),
        equilibration: short.map(|s| s.equilibration),
        progress: false,
    };
    let summary = pm_cli::run(&loaded, &opts).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(
        summary.status,
        Status::Completed,
        "{}: run did not complete",
        path.display()
    );
    let mut text = String::new();
    writeln!(text, "scenario: {}", summary.scenario).unwrap();
    writeln!(text, "particles: {}", summary.particles).unwrap();
    writeln!(
        text,
        "steps: {} (statistics from step {})",
        summary.steps, summary.equilibration
    )
    .unwrap();
    for (name, e) in summary.observables.iter().filter(|(n, _)| !is_noise(n)) {
        writeln!(text, "{name}: {}", round_sig(e.mean, 6)).unwrap();
    }
    if let Some(b) = &summary.bonds {
        writeln!(
            text,
            "bond breaks: {} of {} ({} at an edge, {} inside); largest fragment {}, {} detached",
            b.breaks,
            b.initial,
            b.edge_breaks,
            b.interior_breaks,
            b.largest_fragment,
            b.detached_nodes
        )
        .unwrap();
    }
    (summary.scenario, text)
}

/// Runs every scenario's short version and checks it against its snapshot.
pub fn regress(threads: usize) {
    for path in scenario_files() {
        let (name, text) = snapshot_of(&path, threads);
        eprintln!("regress: {name} ok");
        insta::with_settings!({ snapshot_path => crate::workspace_root().join("xtask/snapshots"), prepend_module_to_snapshot => false, omit_expression => true }, {
            insta::assert_snapshot!(name, text);
        });
    }
}

#[cfg(test)]
mod tests {
    use super::round_sig;

    #[test]
    fn rounding_keeps_significant_digits() {
        assert_eq!(round_sig(-5.538612345, 6), "-5.53861");
        assert_eq!(round_sig(0.000123456789, 3), "0.000123");
        assert_eq!(round_sig(23640.4, 3), "23600");
    }
}
