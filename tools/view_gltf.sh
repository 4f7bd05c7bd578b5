#!/usr/bin/env bash
# Checks .glb files in a real glTF viewer: Khronos glTF validator (0 errors and 0 warnings), then
# three.js' GLTFLoader in headless Chromium, one PNG screenshot per file.
#   tools/view_gltf.sh [--out DIR] [--size WxH] [--from DX,DY,DZ] FILE.glb...
# Installs what it needs when missing: the npm packages three, gltf-validator and playwright-core
# (pinned versions) into $RADMESH_NPM_DIR (default ~/.cache/radmesh/npm, outside the repository),
# and Debian's chromium (and nodejs, npm) with apt-get (as root, or through sudo). The page is served on 127.0.0.1
# only. Without a camera in the glb, the view frames the bounding box from direction --from
# (default 0,0.35,-1: in front, a little above). Screenshots go to DIR (default out/view_gltf)
# as <file stem>.png. Prints one PASS/FAIL line per file; exits 1 if any file fails, 2 on bad
# usage.
set -euo pipefail

usage() {
  echo "usage: tools/view_gltf.sh [--out DIR] [--size WxH] [--from DX,DY,DZ] FILE.glb..." >&2
  exit 2
}

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$root/out/view_gltf"
size=800x600
from=0,0.35,-1
files=()
while (($#)); do
  case "$1" in
    --out) (($# >= 2)) || usage; out="$2"; shift 2 ;;
    --size) (($# >= 2)) || usage; size="$2"; shift 2 ;;
    --from) (($# >= 2)) || usage; from="$2"; shift 2 ;;
    -h | --help) sed -n '2,11p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "view_gltf: unknown option $1" >&2; usage ;;
    *) files+=("$1"); shift ;;
  esac
done
((${#files[@]})) || usage
[[ "$size" =~ ^[1-9][0-9]*x[1-9][0-9]*$ ]] || { echo "view_gltf: --size wants WxH, got '$size'" >&2; exit 2; }
num='-?([0-9]+\.?[0-9]*|\.[0-9]+)'
[[ "$from" =~ ^$num,$num,$num$ && "$from" =~ [1-9] ]] || { echo "view_gltf: --from wants a direction DX,DY,DZ, got '$from'" >&2; exit 2; }
for f in "${files[@]}"; do
  [[ -f "$f" ]] || { echo "view_gltf: $f: no such file" >&2; exit 2; }
done

# Debian packages it needs, installed when missing (none of the ctest suite needs them, so they
# are not in tools/bootstrap.sh): node and npm for the packages below, chromium for the page.
apt_missing=()
command -v node >/dev/null || apt_missing+=(nodejs)
command -v npm >/dev/null || apt_missing+=(npm)
command -v chromium >/dev/null || apt_missing+=(chromium)
if ((${#apt_missing[@]})); then
  echo "view_gltf: installing Debian's ${apt_missing[*]} with apt-get" >&2
  sudo=()
  [[ $(id -u) -eq 0 ]] || sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${apt_missing[@]}" >&2
fi
chromium="$(command -v chromium)"

# The versions this script was checked with (three r187 is the release issue 12 was found with).
npm_dir="${RADMESH_NPM_DIR:-$HOME/.cache/radmesh/npm}"
packages=(three@0.187.0 gltf-validator@2.0.0-dev.3.10 playwright-core@1.66.0)
need=()
for p in "${packages[@]}"; do
  name="${p%@*}" version="${p##*@}"
  installed="$(node -p "require('$npm_dir/node_modules/$name/package.json').version" 2>/dev/null || true)"
  [[ "$installed" == "$version" ]] || need+=("$p")
done
if ((${#need[@]})); then
  echo "view_gltf: installing ${need[*]} into $npm_dir" >&2
  mkdir -p "$npm_dir"
  [[ -f "$npm_dir/package.json" ]] || echo '{"private": true}' >"$npm_dir/package.json"
  (cd "$npm_dir" && npm install --no-audit --no-fund --loglevel=error "${need[@]}" >&2)
fi

mkdir -p "$out"
abs=()
for f in "${files[@]}"; do abs+=("$(cd "$(dirname "$f")" && pwd)/$(basename "$f")"); done
exec node "$root/tools/view_gltf.mjs" "$npm_dir" "$out" "$chromium" "$size" "$from" "${abs[@]}"
