# Sourced by st-vm. Unpacks Debian's kernel package for a guest architecture into the
# cache, runs depmod, and packs a small initramfs (static busybox, the virtio/9p modules
# that reach the host's file system, and guest-init.sh as /init). Done once per kernel
# version and architecture; later runs only check the stamp. Serialised with flock so
# that parallel ctest jobs do not race.

st_vm_fetch_hint="run scripts/install-deps.sh (its hook scripts/deps/vm.sh fetches the kernels)"

# st_vm_prepare CACHE DEB_ARCH -> prints the guest folder; exit 77 if the kernel is absent
st_vm_prepare() {
  local cache=$1 deb_arch=$2 here
  here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
  local deb
  deb=$(ls "$cache"/linux-image-[0-9]*_"$deb_arch".deb 2>/dev/null | sort -V | tail -n1 || true)
  if [ -z "$deb" ]; then
    echo "st-vm: SKIP: no Debian kernel package for $deb_arch in $cache; $st_vm_fetch_hint" >&2
    return 77
  fi
  local kver
  kver=$(basename "$deb" | sed -e 's/^linux-image-//' -e 's/_.*$//')
  # The folder is named for its inputs (package, init script, this file), so that
  # worktrees with other versions of the harness sharing the cache do not rebuild a
  # guest under each other's feet.
  local hash
  hash=$( (basename "$deb"; cat "$here/guest-init.sh" "$here/prepare.sh") | md5sum | cut -c1-8)
  local dir=$cache/guest-$kver-$hash stamp=$hash
  if [ -f "$dir/stamp" ] && [ "$(cat "$dir/stamp")" = "$stamp" ]; then
    touch "$dir/stamp"  # in use: keeps it from being pruned
    echo "$dir"
    return 0
  fi
  mkdir -p "$cache" || return 125
  (
    flock 9
    # guests of other harness versions unused for two days go (each is ~400 MB)
    local old
    for old in $(find "$cache" -mindepth 2 -maxdepth 2 -path "*/guest-*/stamp" -mtime +2 2>/dev/null); do
      rm -rf "$(dirname "$old")"
    done
    if [ -f "$dir/stamp" ] && [ "$(cat "$dir/stamp")" = "$stamp" ]; then exit 0; fi
    st_vm_build_guest "$cache" "$deb_arch" "$deb" "$kver" "$dir" "$here" "$stamp" >&2
  ) 9>"$cache/.lock-$deb_arch" || return 125
  echo "$dir"
}

st_vm_build_guest() {
  local cache=$1 deb_arch=$2 deb=$3 kver=$4 dir=$5 here=$6 stamp=$7
  set -e
  echo "st-vm: preparing the $deb_arch guest (kernel $kver) in $dir"
  command -v depmod >/dev/null || { echo "st-vm: depmod missing (package kmod)"; return 1; }
  command -v cpio >/dev/null || { echo "st-vm: cpio missing"; return 1; }
  rm -rf "$dir"
  mkdir -p "$dir/root"
  dpkg-deb -x "$deb" "$dir/root"
  # test modules built out of tree (vimc, tests/vm/build-vimc.sh) are kept beside it
  if ls "$cache/extra-$kver"/*.ko >/dev/null 2>&1; then
    mkdir -p "$dir/root/lib/modules/$kver/extra"
    cp "$cache/extra-$kver"/*.ko "$dir/root/lib/modules/$kver/extra/"
  fi
  depmod -b "$dir/root" "$kver"
  cp "$dir/root/boot/vmlinuz-$kver" "$dir/vmlinuz"

  local busybox
  if [ "$deb_arch" = amd64 ]; then
    busybox=/bin/busybox
    [ -x "$busybox" ] || { echo "st-vm: /bin/busybox missing (package busybox-static)"; return 1; }
  else
    local bdeb
    bdeb=$(ls "$cache"/busybox-static_*_"$deb_arch".deb 2>/dev/null | tail -n1)
    [ -n "$bdeb" ] || { echo "st-vm: no busybox-static $deb_arch package in $cache"; return 1; }
    mkdir -p "$dir/busybox"
    dpkg-deb -x "$bdeb" "$dir/busybox"
    busybox=$dir/busybox/bin/busybox
  fi

  local ird=$dir/initramfs
  mkdir -p "$ird"/{bin,dev,proc,sys,host,job,tmp,lib/modules/"$kver"}
  cp "$busybox" "$ird/bin/busybox"
  cp "$here/guest-init.sh" "$ird/init"
  chmod 755 "$ird/init" "$ird/bin/busybox"
  # only the modules the init needs to mount the host; the rest is loaded from the full
  # tree once the host file system is there
  local mdir=$dir/root/lib/modules/$kver
  cp "$mdir"/modules.{dep,alias,builtin,order} "$ird/lib/modules/$kver/" 2>/dev/null || true
  local m f
  for m in virtio_pci 9pnet_virtio 9p; do
    for f in $(modprobe -d "$dir/root" -S "$kver" --show-depends "$m" 2>/dev/null |
               awk '$1 == "insmod" { print $2 }'); do
      f=${f#"$dir/root"}
      mkdir -p "$ird$(dirname "$f")"
      cp "$dir/root$f" "$ird$f"
    done
  done
  echo "$kver" > "$ird/kernel-version"
  (cd "$ird" && find . | cpio -o -H newc --quiet | gzip -1) > "$dir/initrd.gz"
  echo "$kver" > "$dir/kernel-version"
  echo "$stamp" > "$dir/stamp"
}
