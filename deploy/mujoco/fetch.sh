#!/usr/bin/env bash
# Lays out MuJoCo 3.17.0's shared library for `cargo build --features mujoco`, from the one
# place this project may download from besides crates.io: PyPI. The `mujoco==3.17.0` wheel
# ships `mujoco/libmujoco.so.3.17.0` (it needs only glibc); this script downloads one pinned
# wheel with pip, checks the wheel's SHA-256 and the library's, extracts only the library and
# writes
#
#     target/mujoco/libmujoco.so.3.17.0
#     target/mujoco/libmujoco.so -> libmujoco.so.3.17.0
#
# under the repository (build.rs and .cargo/config.toml look there). The wheel is named by
# explicit tags (cp311, manylinux_2_28_x86_64) rather than by whatever python3 runs pip, so
# the same file is fetched on every machine; the library inside is byte-identical across the
# wheels' Python versions (measured: cp311 and cp312 give the same SHA-256 below), so the
# choice of wheel does not matter for the build. Idempotent: a second run checks the
# library's hash and stops. Each file is written under a temporary name and renamed, so an
# interrupted run leaves nothing half-written. `cargo clean` removes target/, and with it the
# library: run this again after it.
set -euo pipefail

VERSION=3.17.0
WHEEL=mujoco-3.17.0-cp311-cp311-manylinux_2_27_x86_64.manylinux_2_28_x86_64.whl
WHEEL_SHA256=d66928d86a2d1b601bbaa4dc11db50214d17d5301bb8afd84721313b67ff0874
LIB=libmujoco.so.$VERSION
LIB_SHA256=23496b023ee80fb61ab71167e94bc649f9941710fde96b18bb8204fb332523ad

die() {
    echo "deploy/mujoco/fetch.sh: $*" >&2
    exit 1
}

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
dest=$repo/target/mujoco

sha_of() { sha256sum "$1" | cut -d' ' -f1; }

# Already done: the library with the right hash and the link beside it.
if [[ -f $dest/$LIB && -L $dest/libmujoco.so && $(readlink "$dest/libmujoco.so") == "$LIB" ]] &&
    [[ $(sha_of "$dest/$LIB") == "$LIB_SHA256" ]]; then
    echo "MuJoCo $VERSION already in $dest"
    exit 0
fi

[[ $(uname -s) == Linux && $(uname -m) == x86_64 ]] ||
    die "the pinned wheel is for Linux x86_64; this is $(uname -s) $(uname -m)"
command -v python3 >/dev/null || die "python3 not found (pip downloads the wheel)"
python3 -m pip --version >/dev/null 2>&1 || die "python3 has no pip (pip downloads the wheel)"
command -v sha256sum >/dev/null || die "sha256sum not found"

mkdir -p "$dest"
work=$(mktemp -d "$dest/.fetch.XXXXXX")
trap 'rm -rf "$work"' EXIT

echo "Downloading $WHEEL from PyPI"
python3 -m pip download --quiet --no-deps --only-binary=:all: \
    --implementation cp --python-version 3.11 --abi cp311 --platform manylinux_2_28_x86_64 \
    "mujoco==$VERSION" -d "$work" ||
    die "pip could not download mujoco==$VERSION (is PyPI reachable?)"
[[ -f $work/$WHEEL ]] || die "pip fetched $(ls "$work"), not $WHEEL"
got=$(sha_of "$work/$WHEEL")
[[ $got == "$WHEEL_SHA256" ]] ||
    die "$WHEEL has SHA-256 $got, expected $WHEEL_SHA256: refusing to use it"

# A wheel is a zip archive; Python's zipfile needs nothing else installed.
python3 - "$work/$WHEEL" "mujoco/$LIB" "$work/$LIB" <<'EOF' || die "could not extract mujoco/$LIB"
import shutil, sys, zipfile
wheel, member, out = sys.argv[1:]
with zipfile.ZipFile(wheel) as z, z.open(member) as src, open(out, "wb") as dst:
    shutil.copyfileobj(src, dst)
EOF
got=$(sha_of "$work/$LIB")
[[ $got == "$LIB_SHA256" ]] || die "mujoco/$LIB has SHA-256 $got, expected $LIB_SHA256"
chmod 0755 "$work/$LIB"

# Library first, then the link: the link never points at a missing or partial file.
mv -f "$work/$LIB" "$dest/$LIB"
ln -sfn "$LIB" "$work/libmujoco.so"
mv -fT "$work/libmujoco.so" "$dest/libmujoco.so"
echo "MuJoCo $VERSION in $dest"
