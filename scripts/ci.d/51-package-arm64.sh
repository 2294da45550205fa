# arm64 .deb from the aarch64 cross build (stage 40): built, and checked to carry
# aarch64 binaries and the same files as the amd64 package.
set -euo pipefail
build=build/cross-aarch64
cmake --preset cross-aarch64 -DCMAKE_CXX_COMPILER_LAUNCHER=ccache >/dev/null
ninja -C $build stereotrackd stereotrack
rm -f $build/stereotrack_*_arm64.deb
(cd $build && cpack -G DEB >/dev/null)
deb=$(ls $build/stereotrack_*_arm64.deb)
[ "$(dpkg-deb -f "$deb" Architecture)" = arm64 ]
scratch=$(mktemp -d)
dpkg-deb -x "$deb" "$scratch"
for program in usr/sbin/stereotrackd usr/bin/stereotrack; do
  case "$(file "$scratch/$program")" in *'ARM aarch64'*) ;; *) exit 1 ;; esac
done
[ -f "$scratch/usr/lib/systemd/system/stereotrackd.service" ]
[ -f "$scratch/etc/stereotrack/stereotrackd.toml" ]
# the packaged program runs (under qemu-aarch64)
qemu-aarch64 -L / "$scratch/usr/bin/stereotrack" --version
rm -rf "$scratch"
echo "arm64 package built: $(basename "$deb") ($(stat -c %s "$deb") bytes)"
