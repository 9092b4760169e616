#!/usr/bin/env bash
# A video of a flight for talks and the README: the view.html page rendered frame by frame in
# headless Chromium, encoded by ffmpeg (both from Debian).
#
#   scripts/make_flight_video.sh RUN_DIR OUT.mp4|OUT.gif [--from S] [--to S] [--fps N] [--speed X]
#                                [--width W] [--height H] [--cam follow|overview|top] [--plots 0|1]
#
# Defaults: the whole flight at 1x, 12 frames/s, 960x540, follow camera, plots shown. A GIF is
# scaled to 720 px wide with a 128-colour palette to stay small.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
if [ $# -lt 2 ]; then sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 2; fi
run_dir="$1"; out="$2"; shift 2
fps=12
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --fps) fps="$2"; args+=("$1" "$2"); shift 2 ;;
    --from|--to|--speed|--width|--height|--cam|--plots) args+=("$1" "$2"); shift 2 ;;
    *) echo "make_flight_video: unknown option '$1'" >&2; exit 2 ;;
  esac
done
case "$out" in
  *.mp4|*.gif) ;;
  *) echo "make_flight_video: OUT must end in .mp4 or .gif, got '$out'" >&2; exit 2 ;;
esac
command -v ffmpeg >/dev/null || { echo "make_flight_video: ffmpeg is missing: apt-get install ffmpeg" >&2; exit 2; }
rotorftc="${ROTORFTC:-$here/build/src/app/rotorftc}"
[ -x "$rotorftc" ] || { echo "make_flight_video: no $rotorftc; build it (scripts/build.sh release) or set ROTORFTC" >&2; exit 2; }

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$rotorftc" view "$run_dir" --out "$tmp/view.html" >/dev/null
node "$here/web/tools/render_frames.mjs" --page "$tmp/view.html" --out "$tmp/frames" "${args[@]}"
if [[ "$out" == *.gif ]]; then
  ffmpeg -loglevel error -y -framerate "$fps" -i "$tmp/frames/%05d.png" \
    -vf "scale=720:-1:flags=lanczos,split[a][b];[a]palettegen=max_colors=128:stats_mode=diff[p];[b][p]paletteuse=dither=bayer:bayer_scale=4:diff_mode=rectangle" \
    "$out"
else
  ffmpeg -loglevel error -y -framerate "$fps" -i "$tmp/frames/%05d.png" \
    -c:v libx264 -pix_fmt yuv420p -crf 23 -movflags +faststart "$out"
fi
echo "make_flight_video: wrote $out ($(du -h "$out" | cut -f1))"
