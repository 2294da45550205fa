# amd64 .deb: built with CPack from the host release build, installed with dpkg on this
# machine, run from the installed paths (--version, demo, the default configuration,
# systemd-analyze verify of the installed unit), then removed and purged cleanly.
set -euo pipefail
build=build/release
cmake --preset release -DCMAKE_CXX_COMPILER_LAUNCHER=ccache >/dev/null
cmake --build --preset release -j"$(nproc)" --target stereotrackd stereotrack
rm -f $build/stereotrack_*_amd64.deb
(cd $build && cpack -G DEB >/dev/null)
deb=$(ls $build/stereotrack_*_amd64.deb)
[ "$(dpkg-deb -f "$deb" Architecture)" = amd64 ]
if dpkg-query -W stereotrack >/dev/null 2>&1; then dpkg -P stereotrack >/dev/null; fi
dpkg -i "$deb"
trap 'dpkg -P stereotrack >/dev/null 2>&1 || true' EXIT
[ "$(command -v stereotrack)" = /usr/bin/stereotrack ]
/usr/bin/stereotrack --version
/usr/sbin/stereotrackd --version
/usr/bin/stereotrack demo --frames 30 > "$build/installed-demo.jsonl"
[ "$(wc -l < "$build/installed-demo.jsonl")" -eq 30 ]
head -c 300 "$build/installed-demo.jsonl"; echo
/usr/sbin/stereotrackd --check --config /etc/stereotrack/stereotrackd.toml
/usr/bin/stereotrack check-config /etc/stereotrack/stereotrackd.toml
systemd-analyze verify --man=no /usr/lib/systemd/system/stereotrackd.service
getent passwd stereotrack >/dev/null  # postinst made the service user
dpkg -r stereotrack
[ ! -e /usr/bin/stereotrack ] && [ ! -e /usr/sbin/stereotrackd ] && [ ! -e /usr/lib/systemd/system/stereotrackd.service ]
[ -e /etc/stereotrack/stereotrackd.toml ]  # conffiles stay until purge
dpkg -P stereotrack
[ ! -e /etc/stereotrack ]
! dpkg-query -W stereotrack >/dev/null 2>&1
trap - EXIT
echo "amd64 package installed, ran and removed cleanly: $(basename "$deb")"
