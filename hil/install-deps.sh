#!/bin/sh
# Install what `make -C hil check` needs on top of the firmware's AVR toolchain
# (../firmware/install-deps.sh): simavr's library and headers, libelf and pkg-config.
# As root, installs with apt-get; otherwise says what to install and exits 1.
set -eu

PACKAGES="simavr libsimavr-dev libelf-dev pkg-config"

have_all() {
    [ -f /usr/include/simavr/sim_avr.h ] || return 1
    [ -f /usr/include/simavr/avr_ioport.h ] || return 1
    [ -f /usr/include/libelf.h ] || [ -f /usr/include/libelf/libelf.h ] || return 1
    command -v pkg-config >/dev/null 2>&1 || return 1
    pkg-config --exists simavr || return 1
    return 0
}

if have_all; then
    exit 0
fi

if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "install-deps: installing $PACKAGES"
    apt-get update
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $PACKAGES
    have_all || { echo "install-deps: still missing simavr files after apt-get" >&2; exit 1; }
    exit 0
fi

echo "install-deps: the HIL harness needs these Debian packages:" >&2
echo "    sudo apt-get install -y $PACKAGES" >&2
exit 1
