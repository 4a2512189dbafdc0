#!/bin/sh
# A full file system: a 64 KiB tmpfs (needs root, as in CI; exit 77 = skipped where mounting is
# not possible). Every write that does not fit fails with one line naming the file, exit 2, and
# leaves nothing in the file system.   full_tmpfs.sh PLATEAU WORKDIR
plateau=$1
dir=$2
umount "$dir/mnt" 2>/dev/null  # left by a run that was killed
rm -rf "$dir" && mkdir -p "$dir/mnt" || exit 1
mount -t tmpfs -o size=64k plateau-full "$dir/mnt" 2>/dev/null || { echo "cannot mount a tmpfs: skipped"; exit 77; }
trap 'umount "$dir/mnt" 2>/dev/null' EXIT INT TERM
fail=0
check() {  # check NAME COMMAND...: expects exit 2, one stderr line, an empty file system
  name=$1
  shift
  "$@" >"$dir/out.txt" 2>"$dir/err.txt"
  rc=$?
  lines=$(wc -l <"$dir/err.txt")
  left=$(ls -A "$dir/mnt")
  if [ "$rc" -ne 2 ] || [ "$lines" -ne 1 ] || [ -n "$left" ]; then
    echo "FAIL $name: exit $rc, $lines stderr lines, left: '$left'"
    cat "$dir/err.txt"
    fail=1
  else
    echo "ok   $name: $(cat "$dir/err.txt")"
  fi
}
check vtp_ascii "$plateau" cluster export 120cell --vtp "$dir/mnt/e.vtp" --ascii
check vtp_binary "$plateau" cluster export 120cell --vtp "$dir/mnt/e.vtp"
check render "$plateau" render --preset 5cell --size 640x360 --quiet --out "$dir/mnt" --set output.ocio=plateau.ocio
check chart "$plateau" chart --thickness 0:1500:5 --csv "$dir/mnt/c.csv" --exr "$dir/mnt/c.exr"
exit $fail
