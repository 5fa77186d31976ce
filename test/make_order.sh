#!/bin/sh
# On a fresh machine `make demo` and `make test` first run `deps`, which
# installs swipl and libclang. This checks that the Makefile runs no tool
# before that: stand-ins for swipl and cargo that record each call are put
# first on PATH, and parsing the Makefile for `deps` must call neither.
# Prints "N passed, N failed" for the summary of `make test`.
set -u
top=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

mkdir "$work/bin"
for tool in swipl cargo; do
    printf '#!/bin/sh\necho "%s $*" >> "%s/calls"\nexit 1\n' "$tool" "$work" > "$work/bin/$tool"
    chmod +x "$work/bin/$tool"
done

passed=0; failed=0
if (cd "$top" && env -u SWIPL -u SWIARCH -u PACKSODIR PATH="$work/bin:$PATH" \
        make --no-print-directory -n deps > "$work/out" 2>&1); then
    if [ -s "$work/calls" ]; then
        failed=$((failed + 1))
        echo "make order test failed: parsing the Makefile ran tools before deps:" >&2
        cat "$work/calls" >&2
    else
        passed=$((passed + 1))
    fi
else
    failed=$((failed + 1))
    echo "make order test failed: make -n deps did not run:" >&2
    cat "$work/out" >&2
fi
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
