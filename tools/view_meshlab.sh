#!/usr/bin/env bash
# Opens a .ply in Debian's MeshLab (2020.09) under Xvfb as a user would, and screenshots it twice:
# as MeshLab first shows it (<stem>_default.png), and after the two settings docs/viewing.md
# gives: Shading None (the baked colours not lit again), the view turned round by dragging
# (<stem>.png).
#   tools/view_meshlab.sh [--out DIR] [--turn PIXELS] FILE.ply
# Installs what it needs when missing with apt-get (as root, or through sudo): meshlab, xvfb,
# xdotool (the clicks and the drag) and imagemagick (the screenshot). Screenshots go to DIR
# (default out/view_meshlab). --turn: how far to drag the trackball (default 600 pixels, half a
# turn in MeshLab's default window: from behind the Cornell box to in front of it).
# The clicks are at positions in MeshLab's default window layout (682 x 724 without a window
# manager): the Shading None button of the layer dialog's render tab, then Ctrl+L hides the
# dialog and Shift+H the trackball. Exits 1 if MeshLab does not open the file.
set -euo pipefail

usage() {
  echo "usage: tools/view_meshlab.sh [--out DIR] [--turn PIXELS] FILE.ply" >&2
  exit 2
}
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$root/out/view_meshlab"
turn=600
file=""
while (($#)); do
  case "$1" in
    --out) (($# >= 2)) || usage; out="$2"; shift 2 ;;
    --turn) (($# >= 2)) || usage; turn="$2"; shift 2 ;;
    -h | --help) sed -n '2,13p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "view_meshlab: unknown option $1" >&2; usage ;;
    *) [[ -z "$file" ]] || usage; file="$1"; shift ;;
  esac
done
[[ -n "$file" ]] || usage
[[ -f "$file" ]] || { echo "view_meshlab: $file: no such file" >&2; exit 2; }
[[ "$turn" =~ ^[0-9]+$ ]] || { echo "view_meshlab: --turn wants a pixel count, got '$turn'" >&2; exit 2; }

missing=()
command -v meshlab >/dev/null || missing+=(meshlab)
command -v Xvfb >/dev/null || missing+=(xvfb)
command -v xdotool >/dev/null || missing+=(xdotool)
command -v import >/dev/null || missing+=(imagemagick)
if ((${#missing[@]})); then
  echo "view_meshlab: installing Debian's ${missing[*]} with apt-get" >&2
  sudo=()
  [[ $(id -u) -eq 0 ]] || sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

mkdir -p "$out"
stem="$(basename "${file%.*}")"
log="$out/$stem.meshlab.log"
# A display of our own, free: the first of :90..:99 without a lock file.
display=""
for n in 90 91 92 93 94 95 96 97 98 99; do
  [[ -e /tmp/.X$n-lock ]] || { display=":$n"; break; }
done
[[ -n "$display" ]] || { echo "view_meshlab: no free X display in :90-:99" >&2; exit 1; }
Xvfb "$display" -screen 0 1024x768x24 >/dev/null 2>&1 &
xvfb=$!
meshlab_pid=""
cleanup() {
  [[ -z "$meshlab_pid" ]] || kill "$meshlab_pid" 2>/dev/null || true
  kill "$xvfb" 2>/dev/null || true
}
trap cleanup EXIT
export DISPLAY="$display"
sleep 2
meshlab "$(realpath "$file")" >"$log" 2>&1 &
meshlab_pid=$!
# Wait for the file to be opened (MeshLab logs it), at most 60 s.
for _ in $(seq 1 60); do
  grep -q "All files opened" "$log" 2>/dev/null && break
  kill -0 "$meshlab_pid" 2>/dev/null || { echo "view_meshlab: MeshLab exited; see $log" >&2; exit 1; }
  sleep 1
done
grep -q "All files opened" "$log" || { echo "view_meshlab: MeshLab did not open $file in 60 s; see $log" >&2; exit 1; }
sleep 3
window=(-window root -crop 682x724+0+0 +repage)
import "${window[@]}" "$out/${stem}_default.png"
xdotool mousemove 530 414 click 1  # Shading: None
sleep 0.5
xdotool key ctrl+l                 # hide the layer dialog: the view takes the window
sleep 0.5
xdotool key shift+h                # hide the trackball's circles
sleep 0.5
# Drags of at most 300 pixels, each from the view's left: a longer one would leave the window.
left=$turn
while ((left > 0)); do
  chunk=$((left < 300 ? left : 300))
  xdotool mousemove 200 380 mousedown 1
  for _ in $(seq 1 $((chunk / 10))); do
    xdotool mousemove_relative 10 0
    sleep 0.02
  done
  xdotool mouseup 1
  left=$((left - chunk))
done
sleep 1
import "${window[@]}" "$out/$stem.png"
echo "view_meshlab: wrote $out/${stem}_default.png and $out/$stem.png"
