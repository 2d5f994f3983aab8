#!/usr/bin/env bash
# The main job: the whole experiment on one bag (default: the bundled bags/leapfrog).
#
#   experiment.sh [BAG] [--rate R] [--results DIR] [--placements N]
#
# Starts the node graph the bag needs (tracker and gaze controller for stereo images, the human
# model for mocap markers; pool, selector and reproduction always), replays the bag with
# bag_play, records every output topic with bag_record, waits for the graph to settle, and
# writes the report. Results go to DIR/<bag>-<time>/ (default DIR: results/ in the workspace):
# bag/ (MCAP), report.md with figures/, summary.json. The folder is built as
# <run>.partial and renamed when complete, so an interrupted run leaves a marked partial folder
# and never touches an earlier run.
set -eo pipefail
# shellcheck disable=SC1091
source "$(dirname "$(readlink -f "${BASH_SOURCE[0]}")")/lib.sh"
workspace="$(cd "$TS_LAUNCH_DIR/../../.." && pwd)"
t_start=$(date +%s.%N)

bag="" rate="1.0" results="$workspace/results" placements="5"
while [ $# -gt 0 ]; do
  case "$1" in
    --rate) rate="$2"; shift 2 ;;
    --results) results="$2"; shift 2 ;;
    --placements) placements="$2"; shift 2 ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    -*) echo "experiment: unknown option $1 (see experiment.sh --help)" >&2; exit 2 ;;
    *) [ -z "$bag" ] || { echo "experiment: one bag only, got $bag and $1" >&2; exit 2; }
       bag="$1"; shift ;;
  esac
done
bag="${bag:-$workspace/bags/leapfrog}"
progress() { printf '[experiment %5.1fs] %s\n' "$(echo "$(date +%s.%N) - $t_start" | bc)" "$*" >&2; }

mkdir -p "$results"
run="$(basename "$(readlink -f "$bag" 2>/dev/null || echo "$bag")")-$(date +%Y%m%d-%H%M%S)"
n=1; base="$run"
while [ -e "$results/$run" ] || [ -e "$results/$run.partial" ]; do n=$((n + 1)); run="$base-$n"; done
work="$results/$run.partial"
mkdir -p "$work"
export TS_LOG_DIR="$work/logs"
mkdir -p "$TS_LOG_DIR"
echo "interrupted or failed before the report was written" > "$work/PARTIAL"

finish_partial() {
  local rc=$?
  ts_stop_all
  if [ -d "$work" ]; then
    progress "run did not complete (exit $rc); partial results kept in $work"
  fi
  exit "$rc"
}
trap finish_partial EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# What the bag holds decides the graph; a bag that cannot be read still gets a report.
problems=()
if ! topics="$(bag_info "$bag" 2>"$work/bag_error.txt")"; then
  problems+=("$(cat "$work/bag_error.txt")")
  progress "cannot read the bag: ${problems[0]}"
  report --results "$work" --bag "$bag" --wall-start "$t_start" --problem "${problems[0]}" >&2 || true
  rm -f "$work/PARTIAL"; mv "$work" "$results/$run"; work=""
  echo "experiment: ${problems[0]}" >&2
  echo "experiment: report in $results/$run/report.md" >&2
  exit 2
fi
has() { grep -qE "^  $1 " <<<"$topics"; }
nodes=() inputs=()
if has /stereo/left/image_raw/compressed || has /stereo/left/image_raw; then
  nodes+=(tracker gaze_controller)
  for t in /stereo/left/image_raw/compressed /stereo/right/image_raw/compressed \
           /stereo/left/image_raw /stereo/right/image_raw /stereo/left/camera_info \
           /stereo/right/camera_info /head/joint_states; do has "$t" && inputs+=("$t"); done
elif has /tracker/objects; then
  inputs+=(/tracker/objects)
  has /attention/salient_object && inputs+=(/attention/salient_object)
fi
if has /mocap/markers; then nodes+=(human_model); inputs+=(/mocap/markers); fi
if [ "${#inputs[@]}" -eq 0 ] || ! has /demonstration/index; then
  data_missing=1
else
  data_missing=0
fi
has /demonstration/boundary && inputs+=(/demonstration/boundary)
has /demonstration/index && inputs+=(/demonstration/index)
if [ "$data_missing" -eq 1 ]; then
  problems+=("bag $bag has neither stereo images, /tracker/objects nor /mocap/markers with /demonstration/index: nothing to learn from")
fi
if [ "${#problems[@]}" -gt 0 ]; then
  progress "${problems[0]}"
  report --results "$work" --bag "$bag" --wall-start "$t_start" --problem "${problems[0]}" >&2 || true
  rm -f "$work/PARTIAL"; mv "$work" "$results/$run"; work=""
  echo "experiment: ${problems[0]}" >&2
  exit 2
fi
nodes+=(pool selector reproduction)

config_of() {
  case "$1" in
    tracker|gaze_controller) echo "$workspace/src/ts_tracker/config/$1.yaml" ;;
    human_model) echo "$workspace/src/ts_human_model/config/$1.yaml" ;;
    pool) echo "$workspace/src/ts_pool/config/$1.yaml" ;;
    selector) echo "$workspace/src/ts_selector/config/$1.yaml" ;;
    reproduction) echo "$workspace/src/ts_reproduction/config/$1.yaml" ;;
  esac
}

outputs=(/tracker/objects /attention/salient_object /attention/saliency /head_controller/commands
         /demonstration/boundary /demonstration/index /task_space_pool/demonstrations /task_space_pool/description
         /task_space_selector/scores /task_space_selector/selection /task_space_selector/blending
         /human_model/joint_states /human_model/costs /reproduction/joint_trajectory
         /reproduction/task_path)
progress "starting ${#nodes[@]} nodes and the recorder"
ts_start recorder bag_record -o "$work/bag" --topics "${outputs[@]}"
for node in "${nodes[@]}"; do
  extra=()
  # The pool keeps its closed demonstrations in the run's folder, so a pool restarted during
  # the run gets them back (docs/robustness.md).
  [ "$node" = pool ] && extra=(-p "state_dir:=$work/pool_state")
  ts_start "$node" "$node" --ros-args --params-file "$(config_of "$node")" "${extra[@]}"
done
ts_wait_log recorder "recording to" 20
node_args=(); for node in "${nodes[@]}"; do node_args+=(--node "$node"); done
ts_graph_wait "${node_args[@]}" --timeout 30
progress "graph up: ${nodes[*]} (domain $ROS_DOMAIN_ID); replaying $(basename "$bag") at rate $rate"

# The watcher listens from before the replay (the reproduction's trajectory is not latched) and
# counts quiet time from the end of the replay on.
settle=(/task_space_pool/description /task_space_selector/scores)
# The reproduction works on objects; with mocap markers only (hand task spaces) it has no
# scene to reproduce in, so the run does not wait for it.
[ "${nodes[0]}" = tracker ] || has /tracker/objects && settle+=(/reproduction/joint_trajectory)
ts_start settle ts_graph_wait --settle "${settle[@]}" --quiet 2.0 --after "$TS_LOG_DIR/played" \
  --within 20 --timeout 600
# Wait for a subscriber on every input, not only the first: a volatile topic's messages
# published before its subscriber is there are lost (the tracker once got its images before its
# head states and tracked the first pairs with the wrong head pose; the salient object of a
# demonstration changed). The head states go to the tracker and the gaze controller.
waits=()
for t in "${inputs[@]}"; do
  if [ "$t" = /head/joint_states ]; then waits+=("$t:2"); else waits+=("$t"); fi
done
bag_play "$bag" --rate "$rate" --topics "${inputs[@]}" --wait-for-subscribers "${waits[@]}" \
  >"$TS_LOG_DIR/bag_play.log" 2>&1 || { cat "$TS_LOG_DIR/bag_play.log" >&2; exit 1; }
touch "$TS_LOG_DIR/played"
progress "$(grep 'bag_play: played' "$TS_LOG_DIR/bag_play.log")"
progress "waiting for the pool, the selection and the reproduction to settle"
if ! wait "$(ts_pid settle)"; then
  if grep -q "a message on /task_space_pool/description" "$TS_LOG_DIR/settle.log"; then
    problems+=("the pool published no demonstration: no object of the bag was tracked or no demonstration was complete (see $TS_LOG_DIR/pool.log)")
  else
    problems+=("$(grep ts_graph_wait "$TS_LOG_DIR/settle.log" | tail -n 1)")
  fi
fi
kill -INT "$(ts_pid recorder)" 2>/dev/null || true
wait "$(ts_pid recorder)" 2>/dev/null || true
progress "$(grep 'bag_record: wrote' "$TS_LOG_DIR/recorder.log" || echo 'recorder wrote nothing')"
ts_stop_all &   # the nodes shut down while the report is written
stopping=$!

progress "writing the report"
report_args=(--results "$work" --final-results "$results/$run" --bag "$bag" --wall-start "$t_start"
             --placements "$placements")
for p in "${problems[@]}"; do report_args+=(--problem "$p"); done
report "${report_args[@]}"
wait "$stopping" 2>/dev/null || true
rm -f "$work/PARTIAL"
mv "$work" "$results/$run"
work=""
progress "done: $results/$run/report.md"
trap - EXIT
