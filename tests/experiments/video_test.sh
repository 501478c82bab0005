#!/usr/bin/env bash
# swarmsim video: a 2 s episode of tiny.yaml at 64 px; ffprobe counts the frames and the duration
# at x1 (every tick) and x8 (past the 30 fps cap: every 3rd tick). Without ffmpeg on PATH the
# command must fail clearly (exit 2); the rest is skipped (77) when ffmpeg/ffprobe are absent.
set -euo pipefail
swarmsim=$1 root=$2 out=$3
rm -rf "$out" && mkdir -p "$out"
exp="$root/tests/experiments/tiny.yaml"

# Without ffmpeg on PATH: exit 2 and a message naming it.
set +e
PATH=/nonexistent "$swarmsim" video "$exp" --policy goal --seed 1 --set sim.t_max=0.5 --size 64 \
  --out "$out/none.mp4" 2> "$out/none.err"
rc=$?
set -e
if [ "$rc" -ne 2 ] || ! grep -q "ffmpeg is not on PATH" "$out/none.err"; then
  echo "expected exit 2 and 'ffmpeg is not on PATH' without ffmpeg, got $rc:"; cat "$out/none.err"; exit 1
fi
[ ! -e "$out/none.mp4" ] || { echo "a video was written without ffmpeg"; exit 1; }

command -v ffmpeg >/dev/null && command -v ffprobe >/dev/null || { echo "ffmpeg/ffprobe not installed: skipped"; exit 77; }

# frames and duration of FILE as "frames seconds"
probe() {
  ffprobe -v error -select_streams v:0 -count_frames -show_entries stream=nb_read_frames,width,height \
    -show_entries format=duration -of default=noprint_wrappers=1 "$1"
}
check() {  # FILE SPEED FRAMES SECONDS
  "$swarmsim" video "$exp" --policy goal --seed 1 --set sim.t_max=2 --set sim.stop_on_crash=false \
    --size 64 --speed "$2" --no-progress --out "$1" > "$out/stdout.txt"
  local info; info=$(probe "$1")
  echo "$info"
  grep -qx "nb_read_frames=$3" <<< "$info" || { echo "$1: expected $3 frames"; exit 1; }
  grep -qx "width=128" <<< "$info" && grep -qx "height=64" <<< "$info" || { echo "$1: expected 128x64"; exit 1; }
  local dur; dur=$(sed -n 's/^duration=//p' <<< "$info")
  awk -v d="$dur" -v want="$4" 'BEGIN { exit !(d > want - 0.11 && d < want + 0.11) }' ||
    { echo "$1: duration $dur, expected $4 s"; exit 1; }
}
# x1: every one of the 20 ticks of 2 s, at 10 fps: 2 s of video.
check "$out/x1.mp4" 1 20 2.0
# x8: 80 ticks per video second exceed 30 fps, so every 3rd tick at 26.7 fps: 7 frames, 0.26 s.
check "$out/x8.mp4" 8 7 0.2625
ls "$out"/*.tmp 2>/dev/null && { echo "temporary files left behind"; exit 1; }
echo "video_test: ok"
