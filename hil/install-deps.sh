#!/bin/sh
# Install what `make -C hil check` needs on top of the firmware's AVR toolchain
# (../firmware/install-deps.sh): simavr's library and headers, libelf and pkg-config.
# As root, installs with apt-get; otherwise says what to install and exits 1.
set -eu
. "$(dirname "$0")/../tools/apt-ensure.sh"

PACKAGES="simavr libsimavr-dev libelf-dev pkg-config"

have_all() {
    [ -f /usr/include/simavr/sim_avr.h ] || return 1
    [ -f /usr/include/simavr/avr_ioport.h ] || return 1
    [ -f /usr/include/libelf.h ] || [ -f /usr/include/libelf/libelf.h ] || return 1
    command -v pkg-config >/dev/null 2>&1 || return 1
    pkg-config --exists simavr || return 1
    return 0
}

apt_ensure "hil" "$PACKAGES" have_all
