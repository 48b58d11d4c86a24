#!/usr/bin/env bash
# Runs a command under a private Xvfb that this script starts and stops, so no
# test depends on a display being there. Xvfb picks a free display number
# itself (-displayfd), which keeps parallel tests apart.
set -u
if ! command -v Xvfb >/dev/null 2>&1; then
  echo "with-xvfb.sh: Xvfb is not installed (apt-get install xvfb)" >&2
  exit 2
fi
displayfile=$(mktemp)
Xvfb -displayfd 9 -screen 0 1280x1024x24 -nolisten tcp -noreset 9>"$displayfile" 2>/dev/null &
xvfb_pid=$!
trap 'kill "$xvfb_pid" 2>/dev/null; wait "$xvfb_pid" 2>/dev/null; rm -f "$displayfile"' EXIT
for _ in $(seq 1 100); do
  [ -s "$displayfile" ] && break
  if ! kill -0 "$xvfb_pid" 2>/dev/null; then
    echo "with-xvfb.sh: Xvfb failed to start" >&2
    exit 2
  fi
  sleep 0.1
done
if [ ! -s "$displayfile" ]; then
  echo "with-xvfb.sh: Xvfb did not report a display" >&2
  exit 2
fi
export DISPLAY=":$(head -n 1 "$displayfile")"
# llvmpipe: Mesa's software OpenGL 4.5, the same on every machine.
export LIBGL_ALWAYS_SOFTWARE=1
"$@"
