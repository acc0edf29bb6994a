#!/usr/bin/env bash
# tests/cli/md_movie_test.sh AGINGSHEAR -- md movie end to end on a tiny run (240 disks, a few
# snapshots): movie.mp4 is an H.264 video, the first and last frames are PNGs; a folder without
# snapshots, a bad key and a missing ffmpeg exit 2 with one line and write nothing.
set -u
source "$(dirname "$0")/harness.sh"
json() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['results'][sys.argv[2]])" "$@"; }

"$bin" md prepare --quiet --no-plot --out "$tmp/prep" --set md.n=240 2>/dev/null
"$bin" md shear --quiet --no-plot --from "$tmp/prep" --out "$tmp/run" --set md.rate=0.01 --set md.strain=0.05 \
  --set md.snapshot_every=100 2>/dev/null
check "the run has snapshots" test "$(ls "$tmp"/run/snap_*.xyz | wc -l)" -ge 4

if command -v ffmpeg >/dev/null && /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  "$bin" md movie --quiet --in "$tmp/run" --set movie.fps=5 2>"$tmp/mv.err"; rc=$?
  check "md movie exits 0" test "$rc" -eq 0
  mp4=$tmp/run/movie/movie.mp4
  check "movie.mp4 written" test -s "$mp4"
  check "movie.mp4 has the mp4 'ftyp' box" bash -c "head -c 12 '$mp4' | tail -c 8 | grep -q '^ftyp'"
  if command -v ffprobe >/dev/null; then
    info=$(ffprobe -v error -select_streams v:0 -show_entries stream=codec_name,pix_fmt,width,height \
      -of default=nw=1 "$mp4")
    check "ffprobe: an H.264 video" grep -q "codec_name=h264" <<<"$info"
    check "ffprobe: yuv420p" grep -q "pix_fmt=yuv420p" <<<"$info"
    w=$(sed -n 's/^width=//p' <<<"$info"); h=$(sed -n 's/^height=//p' <<<"$info")
    check "even frame size" test $((w % 2)) -eq 0 -a $((h % 2)) -eq 0
  fi
  check "movie_first.png and movie_last.png" test -s "$tmp/run/movie/movie_first.png" -a -s "$tmp/run/movie/movie_last.png"
  check "a frame per snapshot" test "$(json "$tmp/run/movie/run.json" frames)" = "$(ls "$tmp"/run/snap_*.xyz | wc -l)"
  check "frames.csv: a row per frame" test "$(wc -l <"$tmp/run/movie/frames.csv")" -eq $(($(json "$tmp/run/movie/run.json" frames) + 1))
  check "no frames folder left" test ! -e "$tmp/run/movie/frames.tmp"
  "$bin" md movie --quiet --in "$tmp/run" --out "$tmp/thin" --set movie.max_frames=2 2>/dev/null
  check "movie.max_frames=2: two frames" test "$(json "$tmp/thin/run.json" frames)" = 2
else
  echo "skip: ffmpeg or matplotlib missing (./run.sh deps installs them)"
fi
"$bin" md movie --quiet --no-plot --in "$tmp/run" --out "$tmp/np" 2>/dev/null
check "--no-plot: frames.csv, no movie" test -s "$tmp/np/frames.csv" -a ! -e "$tmp/np/movie.mp4"

bad() {  # bad NAME ARGS...: exit 2, one line, nothing written
  local name=$1; shift
  "$bin" md movie --quiet --out "$tmp/bad" "$@" 2>"$tmp/bad.err"; local rc=$?
  check "$name exits 2 with one line" bash -c "test $rc -eq 2 && test \$(wc -l <'$tmp/bad.err') -eq 1"
  check "$name writes nothing" test ! -e "$tmp/bad"
}
bad "a folder without snapshots" --in "$tmp/prep"
check "the message says no snapshots" grep -q "no snap_" "$tmp/bad.err"
bad "movie.fps = 0" --in "$tmp/run" --set movie.fps=0
check "the message names movie.fps" grep -q "movie.fps" "$tmp/bad.err"
bad "an unknown key" --in "$tmp/run" --set movie.speed=2
check "the message names movie.speed" grep -q "movie.speed" "$tmp/bad.err"
AGINGSHEAR_FFMPEG=/nonexistent/ffmpeg bad "ffmpeg missing" --in "$tmp/run"
check "the message says how to install ffmpeg" grep -q "apt-get install.*ffmpeg" "$tmp/bad.err"
finish
