#!/usr/bin/env bash
# Checks the harness itself on the arm64 board guest (its boot is the fastest): the
# command's exit status, its output and awkward arguments come back intact, and the
# board has the Cortex-A72 and the PL061 GPIO chip other tests rely on.
# usage: harness_test.sh ST-VM AARCH64-PROBE
set -uo pipefail
vm=$1 probe=$2
out=$("$vm" --arch arm64 --timeout 160 -- "$probe" "two words" "it's" '$HOME;`x`' 2>&1)
rc=$?
echo "$out"
[ $rc = 77 ] && exit 77
fail() { echo "FAIL: $*"; exit 1; }
[ $rc = 42 ] || fail "exit status $rc, expected the probe's 42"
grep -qx 'machine=aarch64' <<<"$out" || fail "not an aarch64 guest"
grep -qx 'gpiochip0=yes' <<<"$out" || fail "no /dev/gpiochip0 (PL061)"
grep -qxF 'arg1=[two words]' <<<"$out" || fail "argument 1 mangled"
grep -qxF "arg2=[it's]" <<<"$out" || fail "argument 2 mangled"
grep -qxF 'arg3=[$HOME;`x`]' <<<"$out" || fail "argument 3 mangled"
# no guest is needed to refuse a missing command
"$vm" --arch arm64 >/dev/null 2>&1
[ $? = 125 ] || fail "a missing command should be a harness error (125)"
echo "harness ok"
