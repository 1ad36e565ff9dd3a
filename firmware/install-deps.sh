#!/bin/sh
# Install what `make -C firmware check` needs: gcc and make for the host tests, Debian's
# AVR toolchain and Arduino core for the ATmega328P builds, and arduino-builder (the
# Arduino IDE's build engine) to compile the examples exactly as the IDE does.
# As root, installs with apt-get; otherwise says what to install and exits 1.
set -eu
. "$(dirname "$0")/../tools/apt-ensure.sh"

PACKAGES="gcc make gcc-avr avr-libc binutils-avr arduino-core-avr arduino-builder"
ARDUINO_AVR="${ARDUINO_AVR:-/usr/share/arduino/hardware/arduino/avr}"

have_all() {
    for tool in gcc make avr-gcc avr-g++ avr-size avr-gcc-ar avr-objcopy arduino-builder; do
        command -v "$tool" >/dev/null 2>&1 || return 1
    done
    [ -f "$ARDUINO_AVR/cores/arduino/Arduino.h" ] || return 1
    [ -f /usr/lib/avr/include/avr/io.h ] || [ -f /usr/avr/include/avr/io.h ] || return 1
    return 0
}

apt_ensure "firmware" "$PACKAGES" have_all
