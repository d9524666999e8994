#!/usr/bin/env bash
# Slip-curve identification on the simulated plant, the way Hong et al. did it on their test bed
# (Section 5, Fig. 11): straight runs under different loads, recorded from the bus, then
# identified. For each load F: tp-plant with its hose pulling straight back with F (forward for a
# negative F), an open-loop track-speed source (tp-drive-schedule, the straight-run schedule) and
# tp-record, on one DDS domain; then tp-slip-ident on the run files, against the plant's true
# curve (tp-soil-curve). Writes into OUT: runs/load_*.db, slip_curve_true.yaml,
# slip_curve_identified.yaml, slip_ident.png, slip_ident.md, slip_ident_points.csv, logs/.
#
#   deploy/ident-runs.sh [--out DIR] [--loads -100,0,100,200,300,400,500] [--rtf 20]
#                        [--domain N] [--bin DIR] [--schedule FILE] [--seed N] [--set NAME=VALUE]...
# Run k (from 0) uses sensor seed N + k (default N = 1), so each run has its own noise, as on a
# real rig. --set goes to tp-plant, e.g. --set sensors.fix_position_std_m=0.02.
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$top/out/ident"
loads="-100,0,100,200,300,400,500"
rtf=20
domain="${TP_DOMAIN:-$(( (RANDOM % 150) + 50 ))}"
bin="$top/build/bin"
schedule="$top/deploy/missions/open_loop_ident_straight.yaml"
plant_sets=()
seed=1
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --loads) loads="$2"; shift 2 ;;
    --rtf) rtf="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --bin) bin="$2"; shift 2 ;;
    --schedule) schedule="$(realpath "$2")"; shift 2 ;;
    --set) plant_sets+=(--set "$2"); shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    -h|--help) sed -n 2,14p "$0"; exit 0 ;;
    *) echo "ident-runs: unknown option $1" >&2; exit 2 ;;
  esac
done
for b in tp-plant tp-record tp-drive-schedule tp-slip-ident tp-soil-curve; do
  [ -x "$bin/$b" ] || { echo "ident-runs: $bin/$b missing (build first: deploy/build.sh)" >&2; exit 2; }
done
profile="$top/deploy/dds/trackpilot.xml"
vehicle_cfg="$top/deploy/config/vehicle.yaml"
sim_cfg="$top/deploy/config/sim.yaml"
mkdir -p "$out/runs" "$out/logs"
rm -f "$out"/runs/load_*.db
common=(--domain "$domain" --profile "$profile")

pids=()
cleanup() {
  for p in "${pids[@]:-}"; do [ -n "$p" ] && kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]:-}"; do [ -n "$p" ] && wait "$p" 2>/dev/null || true; done
}
trap cleanup EXIT
trap "exit 143" TERM INT

# Waits up to $2 seconds for pid $1 to exit; returns its exit code (124 on timeout).
wait_for() {
  local pid=$1 limit=$2 t=0
  while kill -0 "$pid" 2>/dev/null; do
    sleep 0.1; t=$((t + 1))
    if [ "$t" -ge $((limit * 10)) ]; then return 124; fi
  done
  wait "$pid"
}

"$bin/tp-soil-curve" --config "$vehicle_cfg" --points 200 --slip-max 0.95 --out "$out/slip_curve_true.yaml"
echo "ident-runs: DDS domain $domain, ${rtf}x real time, schedule $(basename "$schedule"), loads $loads N"
IFS=',' read -r -a load_list <<< "$loads"
runs=()
start=$(date +%s)
for f in "${load_list[@]}"; do
  mag=$(awk -v f="$f" 'BEGIN { print (f < 0 ? -f : f) }')
  dir=$(awk -v f="$f" 'BEGIN { print (f < 0 ? 0 : 3.141592653589793) }')
  db="$out/runs/load_${f}.db"
  log="$out/logs/load_${f}"
  "$bin/tp-record" "${common[@]}" --out "$db" --overwrite \
    --topics tp/hw/drive_feedback,tp/hw/motor_drive,tp/nav/pose_fix,tp/test_rig/drawbar_pull,tp/sim/truth \
    > "$log.record.log" 2>&1 &
  rec=$!; pids=("$rec")
  "$bin/tp-plant" "${common[@]}" --config "$vehicle_cfg" --config "$sim_cfg" --rtf "$rtf" \
    --set hose.force_n="$mag" --set hose.direction_rad="$dir" --set hose.attach_x_m=-0.3 \
    --set plant.drive_timeout_s=5 --set plant.clock_period_s=0.02 --set plant.start_x_m=0.5 --set plant.start_y_m=1.85 \
    --set plant.start_yaw_rad=0 --set sensors.seed=$((seed + ${#runs[@]})) "${plant_sets[@]}" > "$log.plant.log" 2>&1 &
  plant=$!; pids=("$rec" "$plant")
  # Starts when both the plant and the recorder read MotorDrive.
  if ! "$bin/tp-drive-schedule" "${common[@]}" --schedule "$schedule" --wait-readers 2 \
      --wait-timeout 30 --settle 0.2 > "$log.drive.log" 2>&1; then
    echo "ident-runs: load $f N: the drive schedule failed:" >&2; tail -5 "$log.drive.log" >&2
    exit 1
  fi
  kill -INT "$rec"
  wait_for "$rec" 20 || { echo "ident-runs: recorder did not finish, see $log.record.log" >&2; exit 1; }
  kill -TERM "$plant"; wait_for "$plant" 10 || true
  pids=()
  runs+=("$db")
  echo "ident-runs: load $f N recorded ($(du -k "$db" | cut -f1) kB, $(( $(date +%s) - start )) s so far)"
done
"$bin/tp-slip-ident" "${runs[@]}" --config "$vehicle_cfg" --reference "$out/slip_curve_true.yaml" \
  --out "$out"
echo "ident-runs: done in $(( $(date +%s) - start )) s; see $out/slip_ident.md and $out/slip_ident.png"
