#!/usr/bin/env bash
# Regenerates the results page, results/README.md, and every table and plot image it shows, from
# the project's own tools: the paper's manoeuvres in the in-process simulation, the open-loop
# runs (Fig. 4-5), slip-curve identification from recorded bus runs (Fig. 11), a tuning run,
# the comparison against the paper's controller and the baselines, and the system and vision
# benchmarks. Installs what is missing and builds first. Takes about 10 minutes on 2 cores.
#
#   deploy/results.sh [--quick]     --quick: skip the benchmarks that run the stack in real time
#
# Writes into results.new/ and swaps it for results/ only when every step succeeded, so a failed
# run leaves the last page as it was.
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
quick=0
for a in "$@"; do
  case "$a" in
    --quick) quick=1 ;;
    -h | --help) sed -n '2,11p' "$0"; exit 0 ;;
    *) echo "results: unknown option '$a' (try --help)" >&2; exit 2 ;;
  esac
done

bash "$top/deploy/install-deps.sh"
bash "$top/deploy/build.sh"
bin="${TP_BUILD_DIR:-$top/build}/bin"
out="$top/results.new"
rm -rf "$out"
mkdir -p "$out"
cfg=(--config "$top/deploy/config/vehicle.yaml" --config "$top/deploy/config/sim.yaml")
paper=(lane_change_0p05 turn_lane_change_0p1 lane_change_0p1 double_lane_change_0p1 circle_r1_0p1
       circle_r1_0p1_paper)
steps=9
n=0
step() {
  n=$((n + 1))
  echo "results: [$n/$steps] $*"
}
t0=$(date +%s)

step "the paper's manoeuvres in the in-process simulation (tp-sil)"
missions=()
for m in "${paper[@]}"; do missions+=("$top/deploy/missions/$m.yaml"); done
mkdir -p "$out/sil"
"$bin/tp-sil" "${cfg[@]}" --out "$out/sil" "${missions[@]}" > "$out/sil/tp-sil.txt" 2>&1 ||
  { cat "$out/sil/tp-sil.txt"; exit 1; }
rm -f "$out"/sil/*/trajectory.csv  # large; summary.json and the plots are kept

step "open-loop validation, Fig. 4-5 (tp-open-loop)"
"$bin/tp-open-loop" "${cfg[@]}" --out "$out/open_loop"

step "slip-curve identification from recorded bus runs, Fig. 11 (deploy/ident-runs.sh)"
bash "$top/deploy/ident-runs.sh" --out "$out/ident"
rm -rf "$out/ident/runs" "$out/ident/logs"  # the recordings (~10 MB): regenerated, not kept

step "gain tuning around the committed tuned set (tp-tune, both cores)"
"$bin/tp-tune" "${cfg[@]}" --law trackpilot --start "$top/sim/bench/tuned/trackpilot.sets" \
  --robust "noise x3" --robust "hose 100 N sway" --robust "soil R +50%" --step 0.1 \
  --max-evals 16 --threads 2 --out "$out/tune"

step "the paper's controller, trackpilot and the baselines side by side (tp-compare)"
tuned=()
for l in trackpilot rpp stanley los_kinematic; do tuned+=(--tuned "$top/sim/bench/tuned/$l.sets"); done
"$bin/tp-compare" "${cfg[@]}" "${tuned[@]}" --seeds 10 --threads 2 --out "$out/compare"

step "vision step vs bare AprilTag detector (bench_vision)"
"$bin/bench_vision" --frames 30 > "$out/bench_vision.txt"
cat "$out/bench_vision.txt"

if [ "$quick" -eq 0 ]; then
  step "vision: frame capture to fused state, stack at 1x (bench_vision_latency)"
  "$bin/bench_vision_latency" --out "$out/bench_vision_latency.md"
  step "bus latency chain vs bare Fast DDS, and under DDS Security (bench_bus_chain --secure)"
  "$bin/bench_bus_chain" --secure --out "$out/bench_bus_chain.md"
  step "DDS Security crypto per sample: sign vs encrypt (bench_crypto)"
  "$bin/bench_crypto" --out "$out/bench_crypto.md"
  if [ "$(id -u)" -eq 0 ]; then
    step "DDS Security across the tether: discovery and CPU, plain vs secured (bench_security)"
    "$bin/bench_security" --out "$out/bench_security.md"
  else
    echo "results: not root: bench_security (network namespaces) skipped"
  fi
  step "control-loop jitter, simulation speed, memory, CPU and start-up (system benchmarks)"
  "$bin/bench_loop_jitter" --out "$out/bench_loop_jitter.md"
  "$bin/bench_system" --out "$out/bench_system.md"
else
  echo "results: --quick: real-time benchmarks skipped"
fi

# Kept from the last long runs (fault-repeat.sh, fuzz.sh, bench_soak): not regenerated here.
if [ -d "$top/results/failsafes" ]; then cp -r "$top/results/failsafes" "$out/"; fi
python3 "$top/deploy/results_page.py" "$out" "$(( $(date +%s) - t0 ))"
rm -rf "$top/results"
mv "$out" "$top/results"
echo "results: wrote $top/results/README.md in $(( $(date +%s) - t0 )) s"
