#!/usr/bin/env bash
# Chapter 8 against Embree 3, side by side in one run: the same 1M-triangle torus, the same
# camera, the same machine. The Embree side is a small C benchmark of Embree 3's rtcIntersect1
# (built against Debian's libembree-dev) that prints one `RESULT,embree,...` line per mode;
# this repository does not ship it yet: point EMBREE_BENCH at its launcher script.
#   EMBREE_BENCH=path/to/embree-bench.sh benches/embree_compare.sh [TRIANGLES] [ROUNDS]
# Prints both tracers' figures per round and the ratios the target is judged on:
# primary-ray throughput on all threads >= 0.5x Embree's rtcIntersect1, build <= 3x Embree's
# medium-quality build.
set -euo pipefail
cd "$(dirname "$0")/.."
tris=${1:-1000000}
rounds=${2:-3}
anchor=${EMBREE_BENCH:-}
[ -n "$anchor" ] && [ -f "$anchor" ] || {
  echo "error: set EMBREE_BENCH to the Embree 3 primary-ray benchmark's launcher script" >&2
  exit 1
}
cargo build --release --locked --bin ch08_acceleration >&2
for round in $(seq 1 "$rounds"); do
  embree=$(bash "$anchor" --tris "$tris" --w 1024 --h 768 --reps 5 --threads 2 \
    --quality medium --modes 1 | grep '^RESULT,embree,medium,single')
  ours=$(./target/release/ch08_acceleration --mesh bench-torus --triangles "$tris" \
    --width 1024 --height 768 --primary-only --reps 5 --json)
  python3 - "$embree" "$ours" "$round" <<'PY'
import json, sys
e = sys.argv[1].split(",")
keys = "tag engine variant mode tris build_ms_1t build_ms_nt mrays_1t mrays_nt hit_frac hits sum_prim sum_t accel_bytes threads".split()
e = dict(zip(keys, e))
o = json.loads(sys.argv[2])
c = o["checksum"]
print(f"round {sys.argv[3]}: {int(e['tris']):,} triangles, 1024x768, {o['threads']} threads")
print(f"  {'':10} {'build 1t ms':>12} {'build ms':>9} {'Mrays/s 1t':>11} {'Mrays/s':>8} {'hits':>8} {'sum_prim':>14} {'sum_t':>16}")
print(f"  {'embree':10} {float(e['build_ms_1t']):12.1f} {float(e['build_ms_nt']):9.1f} {float(e['mrays_1t']):11.2f} {float(e['mrays_nt']):8.2f} {int(e['hits']):8d} {int(e['sum_prim']):14d} {float(e['sum_t']):16.3f}")
print(f"  {'smoothray':10} {o['build_ms_1t']:12.1f} {o['build_ms']:9.1f} {o['mrays_per_s_1t']:11.2f} {o['mrays_per_s']:8.2f} {c['hits']:8d} {c['sum_prim']:14d} {c['sum_t']:16.3f}")
print(f"  throughput ratio {o['mrays_per_s'] / float(e['mrays_nt']):.3f} (target >= 0.5), "
      f"build ratio {o['build_ms'] / float(e['build_ms_nt']):.2f} (target <= 3), "
      f"same hits: {c['hits'] == int(e['hits'])}, "
      f"memory {o['accel_bytes_per_triangle']:.1f} B/tri (embree {int(e['accel_bytes']) / int(e['tris']):.1f})")
PY
done
