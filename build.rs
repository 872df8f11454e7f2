//! Records the git commit the binary is built from, when it is built from a checkout, for the
//! provenance in each run's run.json (`SOLIDPEND_GIT_COMMIT`; absent outside a checkout). With
//! the `mujoco` feature, also makes every binary, test and example find MuJoCo's shared
//! library without LD_LIBRARY_PATH (an rpath to the folder `deploy/mujoco/fetch.sh` fills),
//! and stops the build with what to do when the library is not there.

use std::path::{Path, PathBuf};

fn main() {
    // A commit moves the branch's ref (or packed-refs), a checkout moves HEAD. Only paths
    // that exist are named: Cargo reruns a build script whose named path is missing on every
    // build, which would recompile the crate each time. Outside a checkout, build.rs itself.
    println!("cargo:rerun-if-changed=build.rs");
    for path in [".git/HEAD", ".git/refs/heads", ".git/packed-refs"] {
        if std::path::Path::new(path).exists() {
            println!("cargo:rerun-if-changed={path}");
        }
    }
    let commit = std::process::Command::new("git")
        .args(["rev-parse", "HEAD"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    if let Some(c) = commit {
        println!("cargo:rustc-env=SOLIDPEND_GIT_COMMIT={c}");
    }
    if std::env::var_os("CARGO_FEATURE_MUJOCO").is_some() {
        mujoco_rpath();
    }
}

/// The library's folder: `MUJOCO_DYNAMIC_LINK_DIR` (which `.cargo/config.toml` sets to
/// `<repo>/target/mujoco` unless it is already exported, and which mujoco-rs links from),
/// else that same default. mujoco-rs sets no rpath, so without this line the binary exits 127
/// ("cannot open shared object file") unless LD_LIBRARY_PATH names the folder.
fn mujoco_rpath() {
    println!("cargo:rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    let dir = std::env::var_os("MUJOCO_DYNAMIC_LINK_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("target")
                .join("mujoco")
        });
    let lib = dir.join("libmujoco.so");
    if !lib.is_file() {
        // Cargo prints a failing build script's stderr under "--- stderr".
        eprintln!(
            "the `mujoco` feature needs MuJoCo 3.17.0's shared library at {}: run \
             `deploy/mujoco/fetch.sh` first (it downloads the `mujoco` wheel from PyPI), \
             then build again",
            lib.display()
        );
        std::process::exit(1);
    }
    println!("cargo:rerun-if-changed={}", lib.display());
    println!("cargo::rustc-link-arg=-Wl,-rpath,{}", dir.display());
}
