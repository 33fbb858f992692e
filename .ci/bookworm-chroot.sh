#!/usr/bin/env bash
# bin/system-deps checked in a fresh Debian 12 (bookworm) root file system, for machines
# without a container engine: debootstrap (minbase, the variant Docker's debian:bookworm
# image is built from, with its bookworm-updates and bookworm-security sources) + chroot.
#   .ci/bookworm-chroot.sh ROOT [deps|setup|slurm|tests ...]
# ROOT: a folder for the root file system (kept between calls; its pristine tarball
# ROOT.tar is made once and unpacked anew on every call, so each call starts fresh).
# Steps (default: deps setup slurm):
#   deps   install only python3 and gcc (the fresh machine .ci/run assumes), run
#          bin/system-deps, then check every command, header and library .ci/run uses
#   setup  bin/setup (the venv and the pinned Python packages) and `pip check`
#   slurm  tests/slurm/cluster.sh start + a one-line sbatch job + stop (munge, slurmctld
#          and slurmd as root, the generated slurm.conf's proctrack/linuxproc, task/none)
#   tests  the tests that need system packages (browser, PDF, FMU importers, OMPL; test_ci
#          skips with its reason: Debian 12 has no Go new enough, none is installed)
# Needs root, debootstrap and Debian's package mirror.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
root=${1:?usage: .ci/bookworm-chroot.sh ROOT [deps|setup|slurm|tests ...]}; shift
steps=("$@"); [ ${#steps[@]} -gt 0 ] || steps=(deps setup slurm)
[ "$(id -u)" -eq 0 ] || { echo "needs root (debootstrap, chroot)" >&2; exit 1; }
command -v debootstrap >/dev/null || { echo "needs debootstrap (apt-get install debootstrap)" >&2; exit 1; }
mirror=http://deb.debian.org/debian

umount_all() { for m in dev/pts dev proc sys; do umount -l "$root/$m" 2>/dev/null || true; done; }
if [ ! -f "$root.tar" ]; then
  echo "[chroot] debootstrap --variant=minbase bookworm $root"
  rm -rf "$root"; debootstrap --variant=minbase bookworm "$root" "$mirror" > "$root.debootstrap.log"
  cat > "$root/etc/apt/sources.list" <<SRC
deb $mirror bookworm main
deb $mirror bookworm-updates main
deb http://deb.debian.org/debian-security bookworm-security main
SRC
  tar -C "$root" -cf "$root.tar" .
fi
# A fresh root on every call, unless the previous call's steps are to be built upon (KEEP=1).
if [ "${KEEP:-0}" != 1 ]; then
  umount_all; rm -rf "$root"; mkdir -p "$root"; tar -C "$root" -xf "$root.tar"
fi
umount_all; trap umount_all EXIT
mount -t proc proc "$root/proc"; mount -t sysfs sys "$root/sys"
mount --bind /dev "$root/dev"; mount --bind /dev/pts "$root/dev/pts"
cp /etc/resolv.conf "$root/etc/resolv.conf"
# pip in the root reaches the package index as the host's pip does (its pip.conf and the
# certificate bundle that names, where the host has them).
if [ -f /etc/pip.conf ]; then
  cp /etc/pip.conf "$root/etc/pip.conf"
  cert=$(sed -n 's/^ *cert *= *//p' /etc/pip.conf | head -1)
  if [ -n "$cert" ] && [ -f "$cert" ]; then mkdir -p "$root$(dirname "$cert")"; cp "$cert" "$root$cert"; fi
fi
# The repository as a clean clone holds it, with this work tree's uncommitted changes on top.
rm -rf "$root/repo"; git clone -q "$repo" "$root/repo"
(cd "$repo" && git ls-files -co --exclude-standard | tar -cf - -T -) | tar -xf - -C "$root/repo"
in_root() { chroot "$root" env -i HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
  LANG=C.UTF-8 CI=true bash -c "cd /repo && $1"; }

for s in "${steps[@]}"; do case "$s" in
deps)
  echo "[chroot] the fresh machine: Python 3.11 and gcc from apt, nothing else"
  in_root 'apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3 gcc >/dev/null'
  in_root 'python3 --version; gcc --version | head -1'
  echo "[chroot] bin/system-deps (first call: installs what is missing)"
  in_root 'bash bin/system-deps'
  echo "[chroot] bin/system-deps (second call: must find nothing missing)"
  in_root 'bash bin/system-deps | tee /tmp/second; grep -q "nothing missing" /tmp/second'
  echo "[chroot] what .ci/run uses, present:"
  in_root 'set -e; for c in python3.11 gcc g++ git cmake unzip pdftoppm pdftotext chromium; do printf "  %-10s %s\n" $c "$(command -v $c)"; done
    chromium --headless --no-sandbox --version 2>/dev/null || chromium --version
    ls /usr/lib/chromium/chromedriver /usr/bin/chromedriver 2>/dev/null | head -1
    python3.11 -c "import venv, ensurepip; print(\"  venv + ensurepip\")"
    ls -d /usr/include/ompl-*/ompl /usr/include/eigen3 /usr/share/fonts/truetype/dejavu
    for l in libompl.so libpango-1.0.so.0 libpangoft2-1.0.so.0 libharfbuzz-subset.so.0 libtbb.so.12; do ldconfig -p | grep -m1 -F "$l"; done' ;;
setup)
  echo "[chroot] bin/setup"
  in_root 'bash bin/setup && .venv/bin/python -m pip check' ;;
slurm)
  echo "[chroot] tests/slurm/cluster.sh start, one sbatch job, stop"
  in_root 'set -e; d=$(mktemp -d); trap "bash tests/slurm/cluster.sh stop $d" EXIT
    bash tests/slurm/cluster.sh start $d
    out=$(mktemp -d)/job.out; chmod 777 $(dirname $out)
    id=$(sbatch --parsable -o $out --wrap "echo job ran on \$(hostname) as \$(id -un)")
    for _ in $(seq 60); do [ -s $out ] && break; sleep 1; done
    echo "  job $id: $(cat $out)"; test -s $out' ;;
tests)
  echo "[chroot] the tests that need system packages: browser and PDF (chromium, poppler, pango),"
  echo "         FMU importers (libtbb, cmake), OMPL planners (libompl-dev, g++), the workflow lint (go, if any)"
  in_root 'bash bin/setup >/dev/null && .venv/bin/python -m pytest -q -p no:cacheprovider -rs -n 2 --dist loadscope \
    tests/test_report_workflow.py tests/test_report_pdf.py tests/test_fmu_interop.py tests/test_vine_prune_planning.py tests/test_ci.py' ;;
*) echo "unknown step $s" >&2; exit 2 ;;
esac; done
echo "[chroot] done: ${steps[*]}"
