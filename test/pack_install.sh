#!/bin/sh
# Installs the checkout as a pack into a fresh pack directory, exactly as a
# user would with pack_install/2, then loads it from another directory.
# Prints "N passed, N failed" for the summary of `make test`.
#
# The checkout's files are staged without its build outputs (lib/, target/),
# so that the pack really builds its native part through the Makefile;
# CARGO_TARGET_DIR points cargo at the checkout's cache to keep it quick.
set -u
top=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

mkdir -p "$work/src/proloop" "$work/packs" "$work/elsewhere"
(cd "$top" && git ls-files -co --exclude-standard -z 2>/dev/null \
     | xargs -0 cp --parents -t "$work/src/proloop" 2>/dev/null) \
  || (cd "$top" && tar --exclude=./target --exclude=./lib --exclude=./out --exclude=./.git -cf - . \
     | tar -C "$work/src/proloop" -xf -)

export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$top/target}"
case "$CARGO_TARGET_DIR" in /*) ;; *) CARGO_TARGET_DIR="$top/$CARGO_TARGET_DIR" ;; esac

passed=0; failed=0
check() {
    if "$@" > "$work/log" 2>&1; then
        passed=$((passed + 1))
    else
        failed=$((failed + 1))
        echo "pack install test failed: $*" >&2
        cat "$work/log" >&2
    fi
}

check swipl -q -g "pack_install('file://$work/src/proloop',
                     [ package_directory('$work/packs'),
                       inquiry(false), interactive(false), silent(true) ]),
                   halt" -t 'halt(1)'
check test -f "$work/packs/proloop/lib/$(swipl -q -g "current_prolog_flag(arch,A),write(A)" -t halt)/proloop_native.so"
cd "$work/elsewhere"
check swipl -q -g "attach_packs('$work/packs', []),
                   use_module(library(proloop/kinematics)),
                   rvm1_forward(joints(0,0,0,0,0), pose(X,_,_,_,_)),
                   X =:= 589, halt" -t 'halt(1)'
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
