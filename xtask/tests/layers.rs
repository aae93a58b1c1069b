//! The layering of `docs/ARCHITECTURE.md`, checked against `cargo metadata`: which
//! workspace crate may depend on which, and which outside crates the core may use.

use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

fn metadata() -> Value {
    let out = Command::new(env!("CARGO"))
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .current_dir(xtask::workspace_root())
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "cargo metadata failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("metadata is JSON")
}

/// The workspace dependencies of every workspace package of one kind (`None`: normal,
/// `Some("dev")`: dev-dependencies), by name.
fn dependencies_of_kind(kind: Option<&str>) -> BTreeMap<String, BTreeSet<String>> {
    let meta = metadata();
    meta["packages"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let deps = p["dependencies"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|d| d["kind"].as_str() == kind)
                .map(|d| d["name"].as_str().unwrap().to_owned())
                .collect();
            (p["name"].as_str().unwrap().to_owned(), deps)
        })
        .collect()
}

/// Normal (non-dev) dependencies of every workspace package, by name.
fn dependencies() -> BTreeMap<String, BTreeSet<String>> {
    dependencies_of_kind(None)
}

const ENGINES: [&str; 4] = ["pm-md", "pm-dpd", "pm-sph", "pm-walls"];

/// The normal dependencies each workspace crate may have among the workspace's crates.
/// `pm-analysis` and `pm-render` have their place before they exist.
fn allowed() -> BTreeMap<&'static str, &'static [&'static str]> {
    BTreeMap::from([
        ("pmcore", &[][..]),
        ("pm-md", &["pmcore"][..]),
        ("pm-dpd", &["pmcore"][..]),
        ("pm-sph", &["pmcore"][..]),
        ("pm-walls", &["pmcore"][..]),
        ("pm-io", &["pmcore"][..]),
        // The analyses: on the core only, so a library user of one engine can have them.
        ("pm-analysis", &["pmcore"][..]),
        // Pictures of trajectories.
        ("pm-render", &["pm-io", "pmcore"][..]),
        (
            "pm-cli",
            &[
                "pmcore",
                "pm-md",
                "pm-dpd",
                "pm-sph",
                "pm-walls",
                "pm-io",
                "pm-analysis",
                "pm-render",
            ][..],
        ),
        ("xtask", &["pm-cli", "pm-analysis", "pm-render"][..]),
        // Test support: a dev-dependency of the others, never a normal one.
        ("pm-testkit", &["pmcore"][..]),
    ])
}

#[test]
fn workspace_crates_respect_the_layers() {
    let deps = dependencies();
    let workspace: BTreeSet<&str> = deps.keys().map(String::as_str).collect();
    let allowed = allowed();
    // Every crate the layers place is in the workspace.
    for &c in allowed.keys() {
        assert!(
            workspace.contains(c),
            "crate {c} is missing from the workspace"
        );
    }
    for (krate, ds) in &deps {
        let Some(ok) = allowed.get(krate.as_str()) else {
            panic!("crate {krate} has no place in the layers of docs/ARCHITECTURE.md");
        };
        for d in ds.iter().filter(|d| workspace.contains(d.as_str())) {
            assert!(
                ok.contains(&d.as_str()),
                "{krate} must not depend on {d} (allowed: {ok:?})"
            );
        }
    }
}

/// The rule for dev-dependencies (tests, examples, benches): what the crate may depend on
/// normally, plus `pm-testkit` (test support) and `pm-analysis` (statistics of samples),
/// plus, for an engine, a sibling engine whose physics a test or example needs (pm-walls'
/// tests and channel example run pm-dpd's fluid between the walls), and for pm-analysis the
/// engines (its per-particle virial test sums the shares of every engine's pair terms,
/// which the analyses read). Never a crate of a
/// higher layer: no library crate's tests use pm-io, pm-render, pm-cli or xtask unless it
/// may depend on them anyway.
#[test]
fn dev_dependencies_respect_the_layers() {
    let dev = dependencies_of_kind(Some("dev"));
    let workspace: BTreeSet<&str> = dev.keys().map(String::as_str).collect();
    let allowed = allowed();
    for (krate, ds) in &dev {
        let Some(normal) = allowed.get(krate.as_str()) else {
            panic!("crate {krate} has no place in the layers of docs/ARCHITECTURE.md");
        };
        let mut ok: Vec<&str> = normal.to_vec();
        ok.extend(["pm-testkit", "pm-analysis"]);
        if ENGINES.contains(&krate.as_str()) || krate == "pm-analysis" {
            ok.extend(ENGINES.iter().copied().filter(|e| *e != krate.as_str()));
        }
        for d in ds.iter().filter(|d| workspace.contains(d.as_str())) {
            assert!(
                ok.contains(&d.as_str()),
                "{krate}'s tests must not depend on {d} (allowed as dev-dependencies: {ok:?})"
            );
        }
    }
    // The rule is applied: pm-walls' tests use pm-dpd, and that is a dev-dependency only.
    assert!(dev["pm-walls"].contains("pm-dpd"));
    assert!(!dependencies()["pm-walls"].contains("pm-dpd"));
}

#[test]
fn the_core_does_no_io_and_knows_no_formats() {
    let deps = dependencies();
    let core = &deps["pmcore"];
    let permitted = [
        "glam",
        "rayon",
        "rand",
        "rand_xoshiro",
        "rand_distr",
        "thiserror",
        // Portable SIMD lanes of the pair loop (arithmetic only).
        "wide",
    ];
    for d in core {
        assert!(
            permitted.contains(&d.as_str()),
            "pmcore depends on {d}; it may use only {permitted:?}"
        );
    }
    for engine in ENGINES {
        for format in ["ron", "serde", "clap", "mcap", "serde_json"] {
            assert!(
                !deps[engine].contains(format),
                "{engine} must not know the {format} format"
            );
        }
    }
}

#[test]
fn the_pictures_know_no_command_line() {
    let deps = dependencies();
    for cli in ["clap", "miette", "ron", "indicatif"] {
        assert!(
            !deps["pm-render"].contains(cli),
            "pm-render is a library for any program: it must not use {cli}"
        );
    }
}
