#!/usr/bin/env bash
# Chapter 8 against Embree 3, side by side in one run: the same bench torus, the same camera,
# the same machine, at each triangle count. The Embree side is benches/embree/embree_side.c,
# built here against Debian's libembree-dev (installed when missing); the crate never links
# Embree, so the default build does not need it.
#
#   benches/embree_compare.sh [ROUNDS] [TRIANGLES ...]     (default: 3 rounds; 4096 100000 1000000)
#
# Each round runs both tracers (alternating which goes first) and prints their figures and the
# ratios issue 39 is judged on: single rays and packets (smoothray / Embree, higher is better;
# packets against the better of Embree's 16-ray packets, emulated on AVX2, and its native 8-ray
# ones), build time, peak memory and hierarchy bytes per triangle (lower is better). A summary
# at the end gives each figure's range over the rounds, per size.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-3}
shift || true
counts=("$@")
[ ${#counts[@]} -gt 0 ] || counts=(4096 100000 1000000)
width=1024 height=768 reps=5 threads=${THREADS:-2}

if ! dpkg -s libembree-dev >/dev/null 2>&1; then
  echo "installing Debian's libembree-dev (Embree 3) for the comparison" >&2
  sudo=$([ "$(id -u)" -eq 0 ] || echo sudo)
  ($sudo apt-get update -qq && $sudo apt-get install -y -qq libembree-dev) >&2
fi
# Cargo's target folder: CARGO_TARGET_DIR when it is set, as cargo itself honours it.
target_dir=${CARGO_TARGET_DIR:-target}
embree=$target_dir/embree_side
if [ ! -x "$embree" ] || [ benches/embree/embree_side.c -nt "$embree" ]; then
  mkdir -p "$target_dir"
  cc -O3 -march=native -std=c11 -D_GNU_SOURCE -Wall -Wextra -o "$embree" \
    benches/embree/embree_side.c -lembree3 -lpthread -lm
fi
cargo build --release --locked --bin ch08_acceleration >&2
# Every round's two JSON objects, one line each, for the summary at the end.
rounds_log=$(mktemp)
trap 'rm -f "$rounds_log"' EXIT

for tris in "${counts[@]}"; do
  for round in $(seq 1 "$rounds"); do
    run_embree() { "$embree" --triangles "$tris" --width $width --height $height --reps $reps --threads "$threads"; }
    run_ours() {
      RAYON_NUM_THREADS=$threads "$target_dir/release/ch08_acceleration" --mesh bench-torus \
        --triangles "$tris" --width $width --height $height --primary-only --reps $reps --json
    }
    if [ $((round % 2)) -eq 1 ]; then e=$(run_embree); o=$(run_ours); else o=$(run_ours); e=$(run_embree); fi
    printf '%s\n%s\n' "$(tr -d '\n' <<<"$e")" "$(tr -d '\n' <<<"$o")" >>"$rounds_log"
    python3 - "$e" "$o" "$round" <<'PY'
import json, sys
e, o, round_ = json.loads(sys.argv[1]), json.loads(sys.argv[2]), sys.argv[3]
# Embree's better packets: its 16-wide ones are emulated on AVX2, its 8-wide ones native.
e["mrays_per_s_packet_best"] = max(e.get("mrays_per_s_packet", 0), e.get("mrays_per_s_packet8", 0))
o["mrays_per_s_packet_best"] = o.get("mrays_per_s_packet")
def get(d, k):
    v = d.get(k)
    return v if isinstance(v, (int, float)) else None
rows = [
    # figure, key, higher is better, target ratio (smoothray / embree)
    ("single rays, Mrays/s", "mrays_per_s", True, 1.1),
    ("single rays, 1 thread", "mrays_per_s_1t", True, 1.1),
    ("packets (16 rays, both)", "mrays_per_s_packet", True, None),
    ("packets, embree's 8 rays", "mrays_per_s_packet8", True, None),
    ("packets, embree's better", "mrays_per_s_packet_best", True, 1.2),
    ("build, ms", "build_ms", False, 1.0),
    ("peak memory, MB", "peak_memory_bytes", False, 1.0),
    ("hierarchy bytes / triangle", "accel_bytes_per_triangle", False, None),
]
print(f"{o['triangles']:,} triangles, {o['width']}x{o['height']}, {o['threads']} threads, "
      f"round {round_} ({e['engine']})")
print(f"  {'figure':28} {'embree':>10} {'smoothray':>10} {'ratio':>7}  target")
for name, key, higher, target in rows:
    a, b = get(e, key), get(o, key)
    scale = 1e-6 if key == "peak_memory_bytes" else 1.0
    fa = f"{a * scale:10.1f}" if a is not None else f"{'-':>10}"
    fb = f"{b * scale:10.1f}" if b is not None else f"{'none':>10}"
    ratio = f"{b / a:7.2f}" if a and b is not None else f"{'-':>7}"
    goal = "" if target is None else (f">= {target}" if higher else f"<= {target}")
    if key == "accel_bytes_per_triangle":
        goal = f"<= {a:.1f} (embree's)"
    print(f"  {name:28} {fa} {fb} {ratio}  {goal}")
eh, oh = e["checksum"]["hits"], o["checksum"]["hits"]
e8 = e.get("packet8_checksum", {}).get("hits")
print(f"  hits: embree {eh} (8-ray packets {e8}), smoothray {oh}"
      + ("" if eh == oh == e8 else "  (DIFFERENT)"))
PY
  done
done

# Each figure over the rounds, per size: the ratio's range and median, how many rounds met the
# issue's target, and both tracers' ranges.
python3 - "$rounds_log" <<'PY'
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
pairs = list(zip(lines[0::2], lines[1::2]))
for e, o in pairs:
    e["mrays_per_s_packet_best"] = max(e.get("mrays_per_s_packet", 0), e.get("mrays_per_s_packet8", 0))
    o["mrays_per_s_packet_best"] = o.get("mrays_per_s_packet")
# figure, key, target: (ratio, higher is better, sizes it applies to; None = every size)
figures = [
    ("single rays, Mrays/s", "mrays_per_s", (1.1, True, None)),
    ("single rays, 1 thread", "mrays_per_s_1t", (1.1, True, None)),
    ("packets (16 rays, both)", "mrays_per_s_packet", None),
    ("packets, embree's better", "mrays_per_s_packet_best", (1.2, True, None)),
    ("build, ms", "build_ms", (1.0, False, {1_000_000})),
    ("peak memory, MB", "peak_memory_bytes", (1.0, False, {1_000_000})),
]
span = lambda v, f: f"{f(min(v))}-{f(max(v))}" if v else "-"
median = lambda v: sorted(v)[len(v) // 2] if v else float("nan")
for tris in sorted({o["triangles"] for _, o in pairs}):
    these = [(e, o) for e, o in pairs if o["triangles"] == tris]
    print(f"summary, {tris:,} triangles, {len(these)} rounds: ratio (smoothray / embree) range, "
          f"median, rounds meeting the target; smoothray, embree")
    for name, key, target in figures:
        scale = 1e-6 if key == "peak_memory_bytes" else 1.0
        got = [(e.get(key), o.get(key)) for e, o in these]
        got = [(a * scale, b * scale) for a, b in got if isinstance(a, (int, float)) and isinstance(b, (int, float))]
        ratios = [b / a for a, b in got if a]
        met = ""
        if target is not None and (target[2] is None or tris in target[2]):
            goal, higher, _ = target
            n = sum(r >= goal if higher else r <= goal for r in ratios)
            met = f"{n}/{len(ratios)} {'>=' if higher else '<='} {goal}"
        one = lambda x: f"{x:.1f}"
        print(f"  {name:28} {span(ratios, lambda x: f'{x:.2f}'):>11} {median(ratios):5.2f} {met:>11}"
              f"  {span([b for _, b in got], one):>13}  {span([a for a, _ in got], one):>13}")
PY
