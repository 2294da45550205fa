# systemd units: `systemd-analyze verify` passes, the service's hardening is rated
# <= 2.0 by `systemd-analyze security --offline=yes`, and the sysusers.d / tmpfiles.d
# files apply cleanly to a scratch root. Needs the host release build (stage 10).
set -euo pipefail
build=build/release
[ -x $build/src/app/stereotrackd ] || { cmake --preset release >/dev/null; cmake --build --preset release -j"$(nproc)" --target stereotrackd; }
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
# The unit names its installed paths; point them at the build tree for verify.
sed "s#/usr/sbin/stereotrackd#$PWD/$build/src/app/stereotrackd#g" systemd/stereotrackd.service \
  > "$scratch/stereotrackd.service"
systemd-analyze verify --man=no "$scratch/stereotrackd.service"
report=$(systemd-analyze security --offline=yes --no-pager systemd/stereotrackd.service)
score=$(sed -n 's/.*Overall exposure level for stereotrackd.service: \([0-9.]*\).*/\1/p' <<<"$report")
echo "stereotrackd.service exposure: $score (limit 2.0)"
awk -v s="$score" 'BEGIN { exit !(s != "" && s <= 2.0) }' || { echo "$report"; exit 1; }

mkdir -p "$scratch/root/etc" "$scratch/root/usr/lib"
cp /etc/passwd /etc/group "$scratch/root/etc/"
systemd-sysusers --root="$scratch/root" - < systemd/stereotrack.sysusers.conf
grep -q '^stereotrack:' "$scratch/root/etc/passwd"
grep -q '^video:.*stereotrack' "$scratch/root/etc/group"
systemd-tmpfiles --root="$scratch/root" --create - < systemd/stereotrack.tmpfiles.conf
[ -d "$scratch/root/var/lib/stereotrack/recordings" ]
echo "systemd units, sysusers.d and tmpfiles.d OK"
