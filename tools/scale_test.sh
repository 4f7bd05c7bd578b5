#!/usr/bin/env bash
# Scale test: generates a scene of TRIANGLES input triangles (default one million) and refines
# it end to end, printing time and peak memory from radmesh's own report.
#   tools/scale_test.sh [TRIANGLES] [extra refine options...]   ($RADMESH: another radmesh binary)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
triangles="${1:-1000000}"
shift || true
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 "$root/tools/scenes/make_large_scene.py" "$work/large.obj" "$triangles"
"${RADMESH:-$root/build/release/tools/radmesh/radmesh}" refine "$work/large.obj" -o "$work/large.ply" \
  --oracle power --report "$work/report.json" "$@"
/usr/bin/python3 - "$work/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
c, t = r["counts"], r["seconds"]
print(f"scale test: {c['patches']} patches -> {c['leaves']} leaves, {c['radiosity_rays']} radiosity rays; "
      f"total {t['total']:.2f} s (read {t['read']:.2f}, build {t['build']:.2f}, solve {t['solve']:.2f}, write {t['write']:.2f}); "
      f"peak RSS {r['peak_rss_bytes'] / 2**20:.0f} MiB")
PY
