#!/usr/bin/env bash
# Run inside an X server (xvfb-run): opens FILES in pcl_viewer, waits (up to 20 s) for its
# window, then takes screenshots of the window (ImageMagick import, cropped to the window)
# into OUT.png, pressing KEY in the window before each (none: no key), until more than
# MIN_SHARE of the window is not black or 20 s have passed; ends the viewer. Exit 0 with
# OUT.png written, 2 when no window showed, 3 when no screenshot could be taken.
#   screenshot_pcl_viewer.sh OUT.png KEY MIN_SHARE FILES...
set -u
out=$1 key=$2 min_share=$3
shift 3
pcl_viewer "$@" > "${out%.png}.log" 2>&1 &
viewer=$!
trap 'kill "$viewer" 2> /dev/null; wait "$viewer" 2> /dev/null' EXIT

deadline=$((SECONDS + 20))
window=""
while [ -z "$window" ] && [ $SECONDS -lt $deadline ]; do
  window=$(xdotool search --onlyvisible --name 'PCD viewer' 2> /dev/null | head -n 1)
  [ -n "$window" ] || sleep 0.2
done
[ -n "$window" ] || { echo "no pcl_viewer window within 20 s" >&2; exit 2; }

eval "$(xdotool getwindowgeometry --shell "$window")"  # X, Y, WIDTH, HEIGHT
deadline=$((SECONDS + 20))
taken=0
while [ $SECONDS -lt $deadline ]; do
  [ "$key" = none ] || xdotool key --window "$window" "$key" 2> /dev/null
  sleep 0.5
  if import -window root -crop "${WIDTH}x${HEIGHT}+${X}+${Y}" +repage "$out" 2> /dev/null; then
    taken=1
    lit=$(convert "$out" -fill white +opaque black -colorspace Gray -format '%[fx:mean]' info:)
    awk -v lit="$lit" -v min="$min_share" 'BEGIN { exit !(lit > min) }' && break
  fi
done
[ $taken -eq 1 ] || { echo "no screenshot of the pcl_viewer window" >&2; exit 3; }
