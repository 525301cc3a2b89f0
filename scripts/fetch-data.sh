#!/usr/bin/env bash
# Fetch HVR's real test data from Debian packages into <repo>/.cache/data:
#   mricron-data: ch2better.nii.gz  (usr/share/mricron/templates/)
#   mayavi2:      fire_ug.vtu       (usr/share/doc/mayavi2/examples/mayavi/data/)
#                 disk_out_ref.ex2  (usr/lib/python3/dist-packages/mayavi/tests/data/)
# Idempotent: prints nothing when all files are already there. Each file is
# copied under a temporary name and renamed, so none is ever half-written.
# The .deb files and extracted trees live in a temp dir that is removed.
set -euo pipefail

cache="$(cd "$(dirname "$0")/.." && pwd)/.cache"
data="$cache/data"

# file -> package that ships it
declare -A pkg_of=(
  [ch2better.nii.gz]=mricron-data
  [fire_ug.vtu]=mayavi2
  [disk_out_ref.ex2]=mayavi2
)
files=(ch2better.nii.gz fire_ug.vtu disk_out_ref.ex2)

need_files=()
declare -A need_pkgs=()
for f in "${files[@]}"; do
  if [[ ! -s "$data/$f" ]]; then
    need_files+=("$f")
    need_pkgs["${pkg_of[$f]}"]=1
  fi
done
(( ${#need_files[@]} == 0 )) && exit 0

die() { echo "fetch-data: error: $*" >&2; exit 1; }

command -v apt-get >/dev/null 2>&1 || die "apt-get not found (needs Debian/Ubuntu)"
command -v dpkg >/dev/null 2>&1 || die "dpkg not found"

mkdir -p "$data"
tmp="$(mktemp -d "${TMPDIR:-/tmp}/hvr-fetch-data.XXXXXX")"
trap 'rm -rf "$tmp"; rm -f "$data"/.*.part.$$' EXIT
mkdir "$tmp/debs" "$tmp/root"
# As root, apt-get download drops to user _apt; let it write the .deb files.
if (( EUID == 0 )) && getent passwd _apt >/dev/null 2>&1; then
  chown _apt "$tmp/debs"
fi

pkgs=("${!need_pkgs[@]}")
download() {
  (cd "$tmp/debs" && apt-get download -q "${pkgs[@]}") >"$tmp/apt.log" 2>&1
}
if ! download; then
  # Often just stale/missing package lists: refresh once and retry.
  if (( EUID == 0 )); then
    apt-get update -qq >>"$tmp/apt.log" 2>&1 || true
  elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
    sudo -n apt-get update -qq >>"$tmp/apt.log" 2>&1 || true
  fi
  if ! download; then
    cat "$tmp/apt.log" >&2
    die "could not download Debian package(s): ${pkgs[*]} (apt-get download failed; try 'apt-get update')"
  fi
fi

for p in "${pkgs[@]}"; do
  deb=( "$tmp/debs/${p}_"*.deb )
  [[ -f "${deb[0]}" ]] || die "apt-get download produced no .deb for $p"
  dpkg -x "${deb[0]}" "$tmp/root/$p" || die "could not unpack ${deb[0]##*/}"
done

for f in "${need_files[@]}"; do
  p="${pkg_of[$f]}"
  mapfile -t found < <(find "$tmp/root/$p" -type f -name "$f")
  (( ${#found[@]} == 1 )) || die "expected one $f in package $p, found ${#found[@]}"
  [[ -s "${found[0]}" ]] || die "$f in package $p is empty"
  part="$data/.$f.part.$$"
  cp "${found[0]}" "$part" || { rm -f "$part"; die "could not copy $f into $data"; }
  mv -f "$part" "$data/$f"
done
