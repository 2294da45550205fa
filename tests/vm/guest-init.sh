#!/bin/busybox sh
# /init of the st-vm guest (initramfs). Mounts the host's root file system (read-only)
# and the job folder over virtio-9p, then runs the job: modules, setup, and the command
# chrooted into the host root. Writes the command's exit status to /job/rc.
/bin/busybox --install -s /bin
export PATH=/bin
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev
mkdir -p /dev/pts /dev/shm
mount -t devpts devpts /dev/pts
mount -t tmpfs shm /dev/shm
# the kernel's module autoloading (sockets of a protocol family, aliases) uses busybox
echo /bin/modprobe > /proc/sys/kernel/modprobe
kver=$(cat /kernel-version)
for m in virtio_pci 9pnet_virtio 9p; do
  modprobe "$m" || echo "st-vm guest: modprobe $m failed"
done
opts=trans=virtio,version=9p2000.L,msize=512000
mount -t 9p -o "$opts,ro" hostroot /host || echo "st-vm guest: cannot mount the host root"
mount -t 9p -o "$opts" job /job || echo "st-vm guest: cannot mount the job folder"

finish() {
  echo "$1" > /job/rc
  [ "${st_dmesg:-0}" = 1 ] && dmesg
  sync
  poweroff -f
}
[ -f /job/job.sh ] || finish 125
. /job/job.sh
# the whole module tree of this kernel (and out-of-tree ones such as vimc) from the host
mount --bind "/host$modtree" /lib/modules || finish 125
st_load_modules || finish 125
st_setup || finish 125

# the chroot: the host's root with this guest's devices, kernel views and scratch space
mount --bind /dev /host/dev
mount -t proc proc /host/proc
mount -t sysfs sysfs /host/sys
mount -t tmpfs tmp /host/tmp
mount -t tmpfs run /host/run
i=0
for d in $st_rw_dirs; do
  mkdir -p "/host$d" 2>/dev/null
  mount -t 9p -o "$opts" "rw$i" "/host$d" || finish 125
  i=$((i + 1))
done
mkdir -p /host/tmp/.st-vm
cp /bin/busybox /host/tmp/.st-vm/busybox
chroot /host /tmp/.st-vm/busybox sh -c "$st_cmd"
finish $?
