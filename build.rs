//! Records the git commit the binary is built from, when it is built from a checkout, for the
//! provenance in each run's run.json (`SOLIDPEND_GIT_COMMIT`; absent outside a checkout).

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
}
