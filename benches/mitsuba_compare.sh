#!/usr/bin/env bash
# A large OBJ end to end against Mitsuba 3 (issue 39, item 6): the teapot at tessellation n
# exported by chapter 5 (--export-obj), then loaded, built and rendered by both, alternating
# which goes first: 640 x 480, 4 samples a pixel, chapter 5's camera, two point lights and a
# ground. smoothray's figures are chapter 5's own (--json: load_ms, scene_ms, render_ms, the
# smooth render); Mitsuba's are benches/mitsuba/mitsuba_side.py's (variant scalar_rgb, whose
# hierarchy is Embree's), each timed inside its process.
#
#   benches/mitsuba_compare.sh [ROUNDS] [TESSELLATIONS ...]   (default: 3 rounds; 64 128)
#
# Mitsuba 3.9.1 is installed from PyPI into target/mitsuba-venv when missing. Both pictures of
# each size are left in target/mitsuba_compare/ to look at.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-3}
shift || true
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(64 128)
width=640 height=480 samples=2 threads=${THREADS:-2}
target_dir=${CARGO_TARGET_DIR:-target}
venv=$target_dir/mitsuba-venv
if ! "$venv/bin/python" -c "import mitsuba" 2>/dev/null; then
  echo "installing Mitsuba 3.9.1 from PyPI into $venv" >&2
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q mitsuba==3.9.1 >&2
fi
cargo build --release --locked --bin ch05_smooth_shading >&2
ch05=$target_dir/release/ch05_smooth_shading
pictures=$target_dir/mitsuba_compare
mkdir -p "$pictures"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
log=$work/rounds.jsonl

for n in "${sizes[@]}"; do
  obj=$work/teapot_$n.obj
  "$ch05" --tessellation "$n" --width 64 --height 48 --out "$work/export.png" --export-obj "$obj" --json >/dev/null
  echo "n = $n: $(du -m "$obj" | cut -f1) MB of OBJ" >&2
  for round in $(seq 1 "$rounds"); do
    ours() {
      RAYON_NUM_THREADS=$threads "$ch05" --mesh "$obj" --width $width --height $height \
        --samples $samples --out "$pictures/teapot_${n}_smoothray.png" --json
    }
    theirs() {
      "$venv/bin/python" benches/mitsuba/mitsuba_side.py "$obj" "$scene" $width $height $((samples * samples)) \
        "$pictures/teapot_${n}_mitsuba.png"
    }
    o=$(ours)
    scene=$(python3 -c 'import json,sys; d=json.load(sys.stdin); print(json.dumps({k: d[k] for k in ("camera","lights","ground_height")}))' <<<"$o")
    if [ $((round % 2)) -eq 0 ]; then m=$(theirs); o=$(ours); else m=$(theirs); fi
    python3 - "$n" "$round" "$o" "$m" <<'PY' | tee -a "$log"
import json, sys
n, round_, o, m = sys.argv[1], sys.argv[2], json.loads(sys.argv[3]), json.loads(sys.argv[4])
ours = {"load_ms": o["load_ms"], "build_ms": o["scene_ms"], "render_ms": o["render_ms"]}
ours["total_ms"] = sum(ours.values())
print(json.dumps({"n": int(n), "round": int(round_), "triangles": o["triangles_traced"], "smoothray": ours, "mitsuba": m,
                  "end_to_end_ratio": m["total_ms"] / ours["total_ms"],
                  "render_ratio": m["render_ms"] / ours["render_ms"]}))
PY
  done
done
python3 - "$log" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
print("\n  n  triangles  smoothray load / build / render / total (ms)   mitsuba load / render / total   end to end   render")
for r in rows:
    s, m = r["smoothray"], r["mitsuba"]
    print(f"{r['n']:>4} {r['triangles']:>9}  {s['load_ms']:8.0f} {s['build_ms']:7.0f} {s['render_ms']:7.0f} {s['total_ms']:8.0f}"
          f"   {m['load_ms']:8.0f} {m['render_ms']:7.0f} {m['total_ms']:8.0f}   {r['end_to_end_ratio']:6.2f}x  {r['render_ratio']:6.2f}x")
for n in sorted({r["n"] for r in rows}):
    e = sorted(r["end_to_end_ratio"] for r in rows if r["n"] == n)
    verdict = "met" if e[0] >= 1.5 else "missed"
    print(f"n = {n}: end to end {e[0]:.2f}-{e[-1]:.2f}x Mitsuba (target 1.5x in every round: {verdict})")
PY
