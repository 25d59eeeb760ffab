#!/usr/bin/env bash
# The test suites again on FreeCAD 1.0 (Debian 13 "trixie": Python 3.13, numpy 2), beside this machine's 0.20.
#
#   bash tests/freecad1/run.sh            (what `make test-freecad1` runs; needs root: debootstrap, mount, chroot)
#
# 1. A Debian 13 root with FreeCAD 1.0 is built once into a cache folder outside the checkout
#    ($CAGD_FREECAD1_CACHE, default /var/cache/cagd-wb) and reused while it is healthy. It is built in
#    <root>.partial and becomes <root> only after its smoke test passed and its marker file was written, so a
#    half-built root is never trusted; a marked root that fails the smoke test is rebuilt.
# 2. Everything that mounts runs in a private mount namespace (unshare --mount): /proc, /dev, the checkout
#    (read-only at /cagd) and a per-run /tmp are mounted there and unmounted by an EXIT trap; when the
#    namespace's last process ends the kernel drops whatever is left, so nothing stays mounted on the host.
# 3. Inside: tests/unit + tests/occ, the 0.20 -> 1.0 document restore check, the GUI tests under Xvfb; then
#    the 1.0 -> 0.20 restore check on this machine. Each phase is timed; the last line counts the tests.
#
# Settings (environment): CAGD_FREECAD1_CACHE (cache folder), CAGD_FREECAD1_MIRROR (Debian mirror; default: the
# first one in this machine's apt sources),
# CAGD_FREECAD1_REBUILD=1 (discard the cached root first), CAGD_FREECAD1_GUI=0 (skip the GUI phase, said so),
# CAGD_FREECAD1_KEEP=1 (keep the per-run folder with logs, documents, JUnit files), CAGD_FREECAD1_ONLY=build
# (build/check the root only), CAGD_FREECAD1_PHASE_TIMEOUT (seconds a phase in the root may take, default 900),
# PY (this machine's Python, default /usr/bin/python3). `run.sh --run CMD...` runs one command in the root
# (in /cagd, the checkout), e.g. `bash tests/freecad1/run.sh --run python3 -m pytest tests/occ -x`.
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
REPO="$(cd "$HERE/../.." && pwd)"
SELF="$HERE/run.sh"
PY="${PY:-/usr/bin/python3}"
CACHE="${CAGD_FREECAD1_CACHE:-/var/cache/cagd-wb}"
ROOT="$CACHE/trixie-freecad1"
PARTIAL="$ROOT.partial"
# The Debian mirror: the host's own apt sources (the first deb822 `URIs:` line, else the first `deb` line of
# sources.list), so the root comes from wherever this machine already gets its packages.
host_mirror() {
  local f u
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -r "$f" ] || continue
    u=$(awk 'tolower($1) == "uris:" { print $2; exit }' "$f")
    [ -n "$u" ] && { echo "$u"; return 0; }
  done
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [ -r "$f" ] || continue
    u=$(awk '$1 == "deb" { for (i = 2; i <= NF; i++) if ($i !~ /^\[/ && $i !~ /\]$/) { print $i; exit } }' "$f")
    [ -n "$u" ] && { echo "$u"; return 0; }
  done
  return 1
}
MIRROR="${CAGD_FREECAD1_MIRROR:-$(host_mirror || true)}"
SUITE=trixie
PKGS=(freecad freecad-python3 python3-numpy python3-pytest python3-hypothesis xvfb xauth openbox)
# What the marker promises. Change RECIPE (or PKGS) and every cached root is rebuilt once.
RECIPE="recipe=3 suite=$SUITE variant=minbase packages=${PKGS[*]}"
MARKER_NAME=.cagd-freecad1-ok
MIN_FREE_MB="${CAGD_FREECAD1_MIN_FREE_MB:-4500}"   # the root takes about 2.6 GB, apt's downloads another 0.5 GB
IN_ROOT_PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin

say() { printf 'freecad1: %s\n' "$*"; }
err() { printf 'freecad1: error: %s\n' "$*" >&2; }
now() { date +%s.%N; }
secs() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }

# ---------------------------------------------------------------------------------------------------------
# Inside the private mount namespace: mount, run one command in the root, unmount (trap).
#   run.sh __inside ROOT RUN_TMP [--build] -- command...
# ---------------------------------------------------------------------------------------------------------
if [ "${1:-}" = "__inside" ]; then
  root="$2"; run_tmp="$3"; shift 3
  build=0
  if [ "${1:-}" = "--build" ]; then build=1; shift; fi
  [ "${1:-}" = "--" ] && shift
  mounted=()
  unmount_all() {
    local i
    for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do
      umount -R "${mounted[$i]}" 2>/dev/null || umount -l "${mounted[$i]}" 2>/dev/null || true
    done
    mounted=()
  }
  trap unmount_all EXIT
  trap 'exit 130' INT
  trap 'exit 143' TERM HUP
  # Nothing done here may reach the host's mount table, even if a mount is shared there.
  mount --make-rprivate / 2>/dev/null || true
  mount --bind /proc "$root/proc"; mounted+=("$root/proc")   # freecadcmd crashes at start without /proc
  mount --rbind /dev "$root/dev"; mounted+=("$root/dev")     # /dev/null, urandom, shm (Xvfb), pts
  if [ "$build" = 0 ]; then
    mkdir -p "$root/cagd"
    mount --bind "$REPO" "$root/cagd"; mounted+=("$root/cagd")
    mount -o remount,bind,ro "$root/cagd"                      # the 1.0 run never writes into the checkout
    if [ -d "$REPO/../shared" ]; then                            # the shared test data beside the checkout
      mkdir -p "$root/shared"
      mount --bind "$REPO/../shared" "$root/shared"; mounted+=("$root/shared")
      mount -o remount,bind,ro "$root/shared"
    fi
    mount --bind "$run_tmp" "$root/tmp"; mounted+=("$root/tmp")
  fi
  set +e
  chroot "$root" /usr/bin/env -i PATH="$IN_ROOT_PATH" LANG=C.UTF-8 LC_ALL=C.UTF-8 HOME=/tmp/home \
    XDG_RUNTIME_DIR=/tmp/runtime DEBIAN_FRONTEND=noninteractive FREECAD_LIB=/usr/lib/freecad/lib \
    QTWEBENGINE_DISABLE_SANDBOX=1 PYTHONDONTWRITEBYTECODE=1 HYPOTHESIS_STORAGE_DIRECTORY=/tmp/hypothesis \
    CAGD_SCREENSHOTS=/tmp/screenshots \
    CI="${CI:-}" CAGD_RESTORE_DOC="${CAGD_RESTORE_DOC:-}" CAGD_SAVE_DOC="${CAGD_SAVE_DOC:-}" "$@"
  rc=$?
  set -e
  exit "$rc"
fi

# ---------------------------------------------------------------------------------------------------------
# Outside: preflight, the cached root, the phases.
# ---------------------------------------------------------------------------------------------------------
T_START=$(now)
PHASES=()        # "name|seconds|status"
record() { PHASES+=("$1|$2|$3"); }

if [ "$(id -u)" != 0 ]; then
  err "the FreeCAD 1.0 suite needs root (debootstrap, mount namespaces, chroot); run it as root" \
      "(sudo make test-freecad1), or run only this machine's FreeCAD with make test-core"
  exit 1
fi
for tool in unshare chroot mount findmnt flock; do
  command -v "$tool" >/dev/null || { err "$tool not found (util-linux / coreutils); install it and retry"; exit 1; }
done

mkdir -p "$CACHE"
# Runs share the root (shared lock); only a build takes it alone (exclusive lock).
exec 9>"$CACHE/.lock"
if ! flock -n -s 9; then
  say "waiting for the root build of another run ($CACHE/.lock)"
  flock -s 9
fi

# Paths under which something is mounted in this (the host's) namespace.
mounts_under() { findmnt -rn -o TARGET | awk -v p="$1" 'index($0, p) == 1' || true; }

# Remove a root folder, but never through a mount (a bind of the checkout would be deleted with it).
safe_remove() {
  local dir="$1" left
  [ -e "$dir" ] || return 0
  left="$(mounts_under "$dir")"
  if [ -n "$left" ]; then
    say "unmounting leftovers under $dir: $(echo $left)"
    while read -r m; do umount -R "$m" 2>/dev/null || umount -l "$m" 2>/dev/null || true; done <<<"$(echo "$left" | sort -r)"
    left="$(mounts_under "$dir")"
    if [ -n "$left" ]; then
      err "still mounted under $dir: $(echo $left); unmount them (umount -R PATH) and retry"
      exit 1
    fi
  fi
  rm -rf --one-file-system "$dir"
}

in_root() {  # in_root ROOT [--build] -- cmd...: one command in the root, inside a private mount namespace
  local root="$1"; shift
  unshare --mount --propagation private -- bash "$SELF" __inside "$root" "${RUN_TMP:-/nonexistent}" "$@"
}

SMOKE='import sys
sys.path.append("/usr/lib/freecad/lib")
import FreeCAD, Part, numpy, pytest, hypothesis
assert abs(Part.makeBox(1, 2, 3).Volume - 6.0) < 1e-12
print("FreeCAD %s, Python %d.%d.%d, numpy %s, pytest %s, hypothesis %s" % (".".join(FreeCAD.Version()[:3]),
      *sys.version_info[:3], numpy.__version__, pytest.__version__, hypothesis.__version__))'

smoke() {  # smoke ROOT: FreeCAD from python3 and from freecadcmd; prints the versions line
  local root="$1"
  in_root "$root" --build -- python3 -c "$SMOKE" || return 1
  in_root "$root" --build -- freecadcmd -c 'import FreeCAD, Part; assert Part.makeSphere(1).isValid()' \
    >/dev/null || return 1
}

build_failed() {  # build_failed STEP RC LOG
  err "building the Debian 13 root failed at: $1 (exit $2)"
  if [ -f "$3" ]; then
    echo "---- last lines of $3 ----" >&2
    tail -n 15 "$3" >&2
    echo "----" >&2
  fi
  local free_mb
  free_mb=$(df -Pm "$CACHE" | awk 'NR == 2 { print $4 }')
  err "free space in $CACHE: ${free_mb} MB (needs about $MIN_FREE_MB MB); mirror: $MIRROR"
  err "likely causes: no network to the Debian mirror, a full disk, or a renamed package; fix that and retry" \
      "with: make test-freecad1 (the half-built $PARTIAL is discarded and never used; the full log is $3)"
  safe_remove "$PARTIAL"
  exit 1
}

build_root() {
  local log="$CACHE/build.log" t0 t1 rc free_mb
  : >"$log"
  safe_remove "$PARTIAL"
  if [ -z "$MIRROR" ]; then
    err "no Debian mirror: this machine's apt sources name none (/etc/apt/sources.list.d/*.sources URIs:," \
        "/etc/apt/sources.list deb); set CAGD_FREECAD1_MIRROR and retry with: make test-freecad1"
    exit 1
  fi
  free_mb=$(df -Pm "$CACHE" | awk 'NR == 2 { print $4 }')
  if [ "$free_mb" -lt "$MIN_FREE_MB" ]; then
    err "not enough disk space in $CACHE: ${free_mb} MB free, the root needs about $MIN_FREE_MB MB;" \
        "free some space (or set CAGD_FREECAD1_CACHE to a larger disk) and retry with: make test-freecad1"
    exit 1
  fi
  if ! command -v debootstrap >/dev/null; then
    say "installing debootstrap (apt-get)"
    t0=$(now)
    { DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends debootstrap ||
      { apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends debootstrap; }
    } >>"$log" 2>&1 || build_failed "apt-get install debootstrap (on this machine)" $? "$log"
    record "install debootstrap" "$(secs "$t0" "$(now)")" ok
  fi

  say "building a Debian 13 root with FreeCAD 1.0 in $ROOT (once; about 2 minutes and 2.6 GB)"
  t0=$(now)
  set +e
  unshare --mount --propagation private -- debootstrap --variant=minbase "$SUITE" "$PARTIAL" "$MIRROR" >>"$log" 2>&1
  rc=$?
  set -e
  [ "$rc" = 0 ] || build_failed "debootstrap --variant=minbase $SUITE" "$rc" "$log"
  t1=$(now); record "root: debootstrap" "$(secs "$t0" "$t1")" ok

  # Make apt quiet and small inside: no services started, no docs/man pages/locales, no recommends.
  cp -L /etc/resolv.conf "$PARTIAL/etc/resolv.conf"
  printf '#!/bin/sh\nexit 101\n' >"$PARTIAL/usr/sbin/policy-rc.d"; chmod 755 "$PARTIAL/usr/sbin/policy-rc.d"
  printf 'APT::Install-Recommends "false";\nAPT::Install-Suggests "false";\n' >"$PARTIAL/etc/apt/apt.conf.d/90cagd"
  cat >"$PARTIAL/etc/dpkg/dpkg.cfg.d/90cagd-nodoc" <<'EOF'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/info/*
path-exclude /usr/share/locale/*
path-include /usr/share/locale/locale.alias
EOF
  t0=$(now)
  set +e
  in_root "$PARTIAL" --build -- apt-get update -q >>"$log" 2>&1
  rc=$?
  [ "$rc" = 0 ] || { set -e; build_failed "apt-get update (in the root)" "$rc" "$log"; }
  in_root "$PARTIAL" --build -- apt-get install -y -q --no-install-recommends "${PKGS[@]}" >>"$log" 2>&1
  rc=$?
  set -e
  [ "$rc" = 0 ] || build_failed "apt-get install ${PKGS[*]} (in the root)" "$rc" "$log"
  in_root "$PARTIAL" --build -- apt-get clean >>"$log" 2>&1 || true
  t1=$(now); record "root: apt-get install" "$(secs "$t0" "$t1")" ok

  t0=$(now)
  local versions
  versions="$(smoke "$PARTIAL" 2>>"$log")" || build_failed "smoke test (FreeCAD 1.0 in the new root)" 1 "$log"
  record "root: smoke test" "$(secs "$t0" "$(now)")" ok
  say "new root: $versions"
  { echo "$RECIPE"; echo "built $(date -u +%FT%TZ) from $MIRROR"; echo "$versions"; } >"$PARTIAL/$MARKER_NAME"
  safe_remove "$ROOT"
  mv "$PARTIAL" "$ROOT"
}

root_healthy() {  # root_healthy: the marker matches this recipe and the smoke test passes
  local versions
  [ -f "$ROOT/$MARKER_NAME" ] && [ "$(head -n 1 "$ROOT/$MARKER_NAME")" = "$RECIPE" ] || return 1
  versions="$(smoke "$ROOT" 2>"$RUN_TMP/smoke.log")" || return 2
  say "cached root $ROOT: $versions"
}

ensure_root() {
  local t0 why=0
  t0=$(now)
  if [ "${CAGD_FREECAD1_REBUILD:-0}" != 1 ]; then
    root_healthy && { record "root: cached, smoke test" "$(secs "$t0" "$(now)")" ok; return 0; } || why=$?
  fi
  # Rebuild, alone: wait until no other run uses the root, then look again (another run may have built it).
  flock -u 9
  if ! flock -n -x 9; then
    say "waiting for the other runs using $ROOT to finish before rebuilding it"
    flock -x 9
  fi
  safe_remove "$PARTIAL"                                        # an interrupted build never counts
  if [ "${CAGD_FREECAD1_REBUILD:-0}" = 1 ]; then
    say "CAGD_FREECAD1_REBUILD=1: discarding $ROOT"
  elif root_healthy; then
    record "root: cached (built by another run)" "$(secs "$t0" "$(now)")" ok
    flock -s 9
    return 0
  else
    why=$?
    if [ "$why" = 2 ]; then
      say "the cached root $ROOT fails its smoke test: rebuilding it; the smoke test said:"
      tail -n 5 "$RUN_TMP/smoke.log" | sed 's/^/    /'
    elif [ -e "$ROOT" ]; then
      say "$ROOT has no valid marker (half-built or an older recipe): rebuilding it"
    fi
  fi
  safe_remove "$ROOT"
  build_root
  flock -s 9        # the root is healthy: let other runs use it too
}

# --- per-run folder (the root's /tmp), removed at exit ------------------------------------------------------
RUN_TMP="$(mktemp -d /tmp/cagd-freecad1.XXXXXX)"
chmod 1777 "$RUN_TMP"   # the root's /tmp
cleanup() {
  local rc=$?
  if [ -n "$(mounts_under "$ROOT")" ] || [ -n "$(mounts_under "$PARTIAL")" ]; then
    err "something is still mounted under $ROOT (this should never happen): $(mounts_under "$ROOT" | tr '\n' ' ')"
  fi
  if [ "${CAGD_FREECAD1_KEEP:-0}" = 1 ]; then
    say "kept the run folder $RUN_TMP"
  elif [ -n "$(mounts_under "$RUN_TMP")" ]; then
    err "not removing $RUN_TMP: something is mounted under it"
  else
    rm -rf --one-file-system "$RUN_TMP"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM HUP

ensure_root
if [ "${CAGD_FREECAD1_ONLY:-}" = build ]; then
  say "root ready ($ROOT)"
  exit 0
fi

mkdir -p "$RUN_TMP/home" "$RUN_TMP/hypothesis" "$RUN_TMP/junit" "$RUN_TMP/docs"
install -d -m 700 "$RUN_TMP/runtime"

if [ "${1:-}" = "--run" ]; then   # run.sh --run CMD...: one command in the root, in /cagd (the checkout)
  shift
  [ $# -gt 0 ] || set -- bash
  cmd="cd /cagd && exec"; for a in "$@"; do cmd+=" $(printf '%q' "$a")"; done
  set +e
  in_root "$ROOT" -- bash -c "$cmd"
  rc=$?
  set -e
  exit "$rc"
fi
FAILED=0

CRASHED=0
phase() {  # phase NAME JUNIT -- cmd... : time it, record ok / FAILED (pytest's exit 5, no tests: said so)
  local name="$1" junit="$2" t0 rc status
  shift 3
  say "---- $name ----"
  t0=$(now)
  set +e
  "$@"
  rc=$?
  set -e
  case "$rc" in
    0) status=ok ;;
    5) status="no tests collected" ;;
    124|137) status="FAILED (timed out after ${PHASE_TIMEOUT} s)"; FAILED=1 ;;
    *) status="FAILED (exit $rc)"; FAILED=1 ;;
  esac
  if [ "$rc" != 0 ] && [ "$rc" != 5 ] && [ "$junit" != - ] && [ ! -s "$RUN_TMP/junit/$junit.xml" ]; then
    status="$status, crashed before writing its results"   # counted below as one failed test
    CRASHED=$((CRASHED + 1))
  fi
  record "$name" "$(secs "$t0" "$(now)")" "$status"
}

# A hung test must not eat CI's 90 minutes: each phase inside the root is killed after PHASE_TIMEOUT.
PHASE_TIMEOUT="${CAGD_FREECAD1_PHASE_TIMEOUT:-900}"
PYTEST_IN=(timeout -k 10 "$PHASE_TIMEOUT" python3 -m pytest -p no:cacheprovider)
cd "$REPO"

# 0.20 writes the document that 1.0 restores.
phase "0.20: save the fixture document" - -- \
  "$PY" "$HERE/cagd_fc1_fixture.py" save "$RUN_TMP/docs/saved-by-0.20.FCStd"

phase "1.0: tests/unit tests/occ" unit-occ -- \
  in_root "$ROOT" -- sh -c "cd /cagd && exec ${PYTEST_IN[*]} --junitxml=/tmp/junit/unit-occ.xml tests/unit tests/occ"

phase "1.0: restore the 0.20 document, save one" restore10 -- \
  env CAGD_RESTORE_DOC=/tmp/docs/saved-by-0.20.FCStd CAGD_SAVE_DOC=/tmp/docs/saved-by-1.0.FCStd \
  unshare --mount --propagation private -- bash "$SELF" __inside "$ROOT" "$RUN_TMP" -- sh -c \
  "cd /cagd && exec ${PYTEST_IN[*]} --junitxml=/tmp/junit/restore10.xml tests/freecad1/restore_check.py"

if [ "${CAGD_FREECAD1_GUI:-1}" = 0 ]; then
  record "1.0: tests/gui" 0 "skipped (CAGD_FREECAD1_GUI=0)"
else
  phase "1.0: GUI smoke (Xvfb in the root)" - -- \
    in_root "$ROOT" -- sh -c "cd /tmp && exec timeout 180 python3 /cagd/tests/freecad1/gui_smoke.py"
  if [ "${PHASES[-1]##*|}" = ok ]; then
    phase "1.0: tests/gui" gui -- \
      in_root "$ROOT" -- sh -c "cd /cagd && exec ${PYTEST_IN[*]} --junitxml=/tmp/junit/gui.xml tests/gui"
  else
    record "1.0: tests/gui" 0 "FAILED: not run, the GUI smoke test failed (Xvfb/FreeCAD GUI in the root)"
    CRASHED=$((CRASHED + 1))
  fi
fi

if [ ! -f "$RUN_TMP/docs/saved-by-1.0.FCStd" ]; then
  record "0.20: restore the 1.0 document" 0 "FAILED: not run, FreeCAD 1.0 saved no document"
  FAILED=1; CRASHED=$((CRASHED + 1))
else
phase "0.20: restore the 1.0 document" restore020 -- \
  env CAGD_RESTORE_DOC="$RUN_TMP/docs/saved-by-1.0.FCStd" \
  "$PY" -m pytest -p no:cacheprovider --junitxml="$RUN_TMP/junit/restore020.xml" "$HERE/restore_check.py"
fi

# --- summary ------------------------------------------------------------------------------------------------
T_END=$(now)
echo
say "phase times (seconds):"
for p in "${PHASES[@]}"; do
  IFS='|' read -r n s st <<<"$p"
  printf '  %-44s %7s  %s\n' "$n" "$s" "$st"
done
printf '  %-44s %7s\n' "total" "$(secs "$T_START" "$T_END")"
if [ -n "$(mounts_under "$ROOT")" ]; then
  err "mounts left under $ROOT: $(mounts_under "$ROOT" | tr '\n' ' ')"; FAILED=1
else
  say "nothing left mounted under $ROOT"
fi
counts="$("$PY" "$HERE/junit_counts.py" --crashed "$CRASHED" "$RUN_TMP"/junit/*.xml)"
[ "$FAILED" = 0 ] || say "some phases FAILED (see above)"
echo "freecad1: $counts"
exit "$FAILED"
