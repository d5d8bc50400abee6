#!/bin/bash
# viewport-drag.sh BIN SCENE [LOG]: how fast the app's viewport follows a dragged slider.
# Starts BIN (the release binary) on SCENE in a 1280x800 window on a private Xvfb screen,
# drags the exposure slider back and forth within its range with one xdotool process (400
# moves 17 ms apart: about 54 a second, like a mouse; a process per move took a tenth of
# the machine), and counts the pictures the app logs (--frame-log) from 1 s after the press
# to 0.5 s before the release. Prints the moves a second, the updates a second (new
# pictures shown), the UI frames a second, the drafts' median milliseconds and sizes, and
# how long after the release the sharp (full) frame came.
# Needs Xvfb and xdotool (Debian: xvfb xdotool).
set -eu
bin=${1:?usage: viewport-drag.sh BIN SCENE [LOG]}
scene=${2:?usage: viewport-drag.sh BIN SCENE [LOG]}
log=${3:-$(mktemp)}
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp/xdg-runtime-$(id -u)}
mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
dfile=$(mktemp)
Xvfb -displayfd 3 -screen 0 1400x900x24 -nolisten tcp 3>"$dfile" 2>/dev/null &
xvfb=$!
trap 'kill "$xvfb" 2>/dev/null; rm -f "$dfile"' EXIT
for _ in $(seq 100); do [ -s "$dfile" ] && break; sleep 0.1; done
export DISPLAY=":$(head -n1 "$dfile")"
rm -f "$log"
launch=$(date +%s.%N)
"$bin" --scene "$scene" --frame-log "$log" >/dev/null 2>&1 &
app=$!
sleep 14 # the window, the pipelines and the first full frame
# The exposure slider's handle in the panel of a 1280x800 window (the panel's layout: the
# model, shading and terms rows above it).
moves=()
for i in $(seq 1 400); do
  k=$((i % 80)); [ $k -ge 40 ] && k=$((80 - k))
  moves+=(mousemove $((100 + k)) 182 sleep 0.017)
done
xdotool mousemove 120 182 mousedown 1
start=$(date +%s.%N)
xdotool "${moves[@]}"
xdotool mouseup 1
end=$(date +%s.%N)
sleep 2
kill "$app"; wait "$app" 2>/dev/null || true
a=$(echo "$start - $launch + 1" | bc); b=$(echo "$end - $launch - 0.5" | bc)
window=$(awk -v a="$a" -v b="$b" '$1 >= a && $1 <= b' "$log")
updates=$(echo "$window" | awk '$2 != "Ui"' | grep -c . || true)
frames=$(echo "$window" | awk '$2 == "Ui"' | grep -c . || true)
median=$(echo "$window" | awk '$2 != "Ui" { print $4 }' | sort -n | awk '{ v[NR] = $1 } END { print (NR ? v[int((NR + 1) / 2)] : "-") }')
sizes=$(echo "$window" | awk '$2 != "Ui" { print $3 }' | sort -u | tr '\n' ' ')
released=$(echo "$end - $launch" | bc)
sharp=$(awk -v r="$released" '$1 >= r && $2 == "Full" { printf "%.0f", 1000 * ($1 - r); exit }' "$log")
echo "moves/s $(echo "scale=1; 400 / ($end - $start)" | bc)  updates/s $(echo "scale=1; $updates / ($b - $a)" | bc)  ui frames/s $(echo "scale=1; $frames / ($b - $a)" | bc)  draft ms median $median  sizes $sizes  sharp ${sharp:--} ms after the release"
