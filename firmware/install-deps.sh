#!/bin/sh
# Install what `make -C firmware check` needs: gcc and make for the host tests, and
# Debian's AVR toolchain and Arduino core for the ATmega328P builds.
# As root, installs with apt-get; otherwise says what to install and exits 1.
set -eu

PACKAGES="gcc make gcc-avr avr-libc binutils-avr arduino-core-avr"
ARDUINO_AVR="${ARDUINO_AVR:-/usr/share/arduino/hardware/arduino/avr}"

have_all() {
    for tool in gcc make avr-gcc avr-g++ avr-size avr-gcc-ar; do
        command -v "$tool" >/dev/null 2>&1 || return 1
    done
    [ -f "$ARDUINO_AVR/cores/arduino/Arduino.h" ] || return 1
    [ -f /usr/lib/avr/include/avr/io.h ] || [ -f /usr/avr/include/avr/io.h ] || return 1
    return 0
}

if have_all; then
    exit 0
fi

if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "install-deps: installing $PACKAGES"
    apt-get update
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $PACKAGES
    have_all || { echo "install-deps: still missing tools after apt-get" >&2; exit 1; }
    exit 0
fi

echo "install-deps: the firmware build needs these Debian packages:" >&2
echo "    sudo apt-get install -y $PACKAGES" >&2
echo "(the Arduino core is expected under $ARDUINO_AVR; set ARDUINO_AVR to override)" >&2
exit 1
