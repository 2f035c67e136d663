#!/usr/bin/env bash
# Side by side: cdsr-slam-replay and MRPT's icp-slam (Levenberg-Marquardt
# ICP, Debian's mrpt-apps with its shipped icp-slam_demo_LM.ini) on simul,
# on the logs cdsr-slam-noise derives from it (levels 1, 3, 10), and on a
# cluttered simulated room (classroom-hall40's 40 desks and 80 chairs,
# cdsr-sim's laser noise tripled, 5% of beams dropped, odometry noise x3;
# recorded by cdsr-slam-eval --write-scans), ATE by cdsr-slam-ate for both. Needs mrpt-apps and libmrpt-dev (for the
# converter, tools/mrpt/scans2rawlog.cpp); neither is a cdsr dependency.
# usage: tools/mrpt/icp-slam-compare.sh [OUTDIR] [LEVEL...]   (from the repository root)
# Prints 'log cdsr_ate_m icp_slam_ate_m' lines. Exit: 0, 1 a step failed.
set -euo pipefail
OUT=${1:-build/mrpt}
shift || true
LEVELS=${*:-1 3 10}
D=${CDSR_DATASETS:-../shared/datasets}
[ -d "$D" ] || D=/work/shared/datasets
INI=/usr/share/mrpt/config_files/icp-slam/icp-slam_demo_LM.ini
command -v icp-slam >/dev/null || { echo "icp-slam not found: apt-get install mrpt-apps" >&2; exit 1; }
mkdir -p "$OUT"
CONV=$OUT/scans2rawlog
if [ ! -x "$CONV" ] || [ tools/mrpt/scans2rawlog.cpp -nt "$CONV" ]; then
  g++ -O1 -std=c++17 tools/mrpt/scans2rawlog.cpp -o "$CONV" $(for m in /usr/include/mrpt/*/include; do echo "-I$m"; done) \
    $(pkg-config --cflags eigen3) -lmrpt-obs -lmrpt-poses -lmrpt-io -lmrpt-serialization -lmrpt-core -lmrpt-system \
    -lmrpt-math -lmrpt-rtti -lmrpt-img -lmrpt-config
fi
GT=$D/simul.gt.txt
run() { # NAME SCANS [GT]
  local name=$1 scans=$2 gt=${3:-$GT} dir=$OUT/icp_$1
  "$CONV" "$scans" "$OUT/$name.rawlog" 2>/dev/null
  sed -e "s|^rawlog_file=.*|rawlog_file=$OUT/$name.rawlog|" -e "s|^logOutput_dir=.*|logOutput_dir=$dir|" \
      -e "s|^SHOW_PROGRESS_3D_REAL_TIME=.*|SHOW_PROGRESS_3D_REAL_TIME=false|" -e "s|^SAVE_3D_SCENE=.*|SAVE_3D_SCENE=0|" \
      -e "s|^LOG_FREQUENCY=.*|LOG_FREQUENCY=0|" "$INI" > "$OUT/$name.ini"
  icp-slam "$OUT/$name.ini" > "$OUT/$name.icp-slam.log" 2>&1
  # icp-slam numbers its poses by step: put the scans' times back.
  grep -v '^#' "$gt" | awk '{print $1}' | paste -d' ' - <(awk '{print $2, $3, $4}' "$dir/log_estimated_path.txt") > "$OUT/$name.icp.txt"
  local ours theirs
  ours=$(build/bin/cdsr-slam-replay "$scans" --gt "$gt" | sed -n 's/^slam_ate_m \([^ ]*\).*/\1/p')
  theirs=$(build/bin/cdsr-slam-ate "$OUT/$name.icp.txt" "$gt" | sed -n 's/^ate_m \([^ ]*\).*/\1/p')
  echo "$name $ours $theirs"
}
echo "log cdsr_ate_m icp_slam_ate_m"
run simul "$D/simul.scans.txt"
for l in $LEVELS; do
  build/bin/cdsr-slam-noise "$D/simul.scans.txt" "$OUT/simul-n$l.scans.txt" --level "$l"
  run "simul-n$l" "$OUT/simul-n$l.scans.txt"
done
build/bin/cdsr-slam-eval --run --world data/worlds/classroom-hall40.world --laser-sigma 0.03 --laser-dropout 0.05 \
  --odom-noise 3 --write-scans "$OUT/hall40-cluttered" > "$OUT/hall40-cluttered.eval.txt"
run hall40-cluttered "$OUT/hall40-cluttered.scans.txt" "$OUT/hall40-cluttered.gt.txt"
