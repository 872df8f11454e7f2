//! Records the git commit the binary is built from, when it is built from a checkout, for the
//! provenance in each run's run.json (`SOLIDPEND_GIT_COMMIT`; absent outside a checkout).

fn main() {
    // A commit moves the branch's ref (or packed-refs), a checkout moves HEAD.
    for path in [".git/HEAD", ".git/refs/heads", ".git/packed-refs"] {
        println!("cargo:rerun-if-changed={path}");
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
