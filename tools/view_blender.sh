#!/usr/bin/env bash
# Opens a .glb in Debian's Blender (3.4) in background mode as docs/viewing.md tells a user to:
# first with the glTF importer's default options (which fail with Debian's numpy: the script
# says so), then with its Shading option set to Smooth, rendered with Cycles in View Transform
# Standard (<stem>.png) and in the default Filmic (<stem>_filmic.png), 640 x 480.
#   tools/view_blender.sh [--out DIR] FILE.glb
# Installs Debian's blender with apt-get (as root, or through sudo) when missing. Screenshots go
# to DIR (default out/view_blender). The view is the glb's camera, or glTF's -z side framing the
# meshes (radmesh writes no camera into the glb). Exits 1 if the Smooth import or a render fails.
set -euo pipefail

usage() {
  echo "usage: tools/view_blender.sh [--out DIR] FILE.glb" >&2
  exit 2
}
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$root/out/view_blender"
file=""
while (($#)); do
  case "$1" in
    --out) (($# >= 2)) || usage; out="$2"; shift 2 ;;
    -h | --help) sed -n '2,9p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "view_blender: unknown option $1" >&2; usage ;;
    *) [[ -z "$file" ]] || usage; file="$1"; shift ;;
  esac
done
[[ -n "$file" ]] || usage
[[ -f "$file" ]] || { echo "view_blender: $file: no such file" >&2; exit 2; }
if ! command -v blender >/dev/null; then
  echo "view_blender: installing Debian's blender with apt-get" >&2
  sudo=()
  [[ $(id -u) -eq 0 ]] || sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends blender >&2
fi
mkdir -p "$out"
stem="$(basename "${file%.*}")"
glb="$(realpath "$file")"
script="$root/tools/view_blender.py"
render() {  # render SHADING VIEW_TRANSFORM PNG LOG
  blender -b --python-exit-code 1 --python "$script" -- "$glb" "$3" "$1" "$2" >"$4" 2>&1
}
if render default Filmic "$out/${stem}_default_import.png" "$out/$stem.default.log"; then
  echo "view_blender: the importer's default options imported $file"
else
  echo "view_blender: the importer's default options fail: $(grep -m1 -E '^[A-Za-z]+Error: ' "$out/$stem.default.log" || echo 'see the log') ($out/$stem.default.log)"
fi
render SMOOTH Standard "$out/$stem.png" "$out/$stem.log" || { echo "view_blender: Blender failed; see $out/$stem.log" >&2; exit 1; }
render SMOOTH Filmic "$out/${stem}_filmic.png" "$out/$stem.filmic.log" || { echo "view_blender: Blender failed; see $out/$stem.filmic.log" >&2; exit 1; }
echo "view_blender: wrote $out/$stem.png (Standard) and $out/${stem}_filmic.png (Filmic)"
