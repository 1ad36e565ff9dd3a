#!/bin/sh
# Compile one example with Debian's arduino-builder, as the Arduino IDE does (only the
# library's src/ on the include path, src/ compiled recursively), and fail on any warning
# from the library's or the sketch's own files (the Arduino core's own warnings are its own).
#
#   scripts/arduino-compile.sh LIBRARY_DIR EXAMPLE FQBN BUILD_DIR
#
# LIBRARY_DIR is the library as a user installs it (its folder name is the library name);
# the example is LIBRARY_DIR/examples/EXAMPLE/EXAMPLE.ino. Writes BUILD_DIR/EXAMPLE.ino.hex.
set -eu
lib=$1 example=$2 fqbn=$3 build=$4
hardware=${ARDUINO_HARDWARE:-/usr/share/arduino/hardware}
builder_platform=${ARDUINO_BUILDER_PLATFORM:-/usr/share/arduino-builder}
core=$hardware/arduino/avr

command -v arduino-builder >/dev/null 2>&1 || {
    echo "arduino-builder not found: run firmware/install-deps.sh (as root) or" >&2
    echo "    sudo apt-get install -y arduino-builder arduino-core-avr" >&2
    exit 1
}
mkdir -p "$build"
libs=$(cd "$(dirname "$lib")" && pwd)
log=$build/build.log
# Debian's avr-gcc 5.4 lacks DECIMAL_DIG, which the core's WString.cpp needs; this is the
# same workaround as the Makefile's own build, and it touches no library file.
if ! arduino-builder -compile -hardware "$hardware" -hardware "$builder_platform" \
    -tools /usr/bin -libraries "$libs" -fqbn "$fqbn" -build-path "$(cd "$build" && pwd)" \
    -warnings all -prefs=compiler.cpp.extra_flags=-DDECIMAL_DIG=__DECIMAL_DIG__ \
    "$lib/examples/$example/$example.ino" >"$log" 2>&1; then
    cat "$log" >&2
    echo "$example ($fqbn): arduino-builder failed" >&2
    exit 1
fi
ours=$(grep -E '(warning|error):' "$log" | grep -v "^$core/" || true)
if [ -n "$ours" ]; then
    echo "$ours" >&2
    echo "$example ($fqbn): warnings from the library or the sketch (above)" >&2
    exit 1
fi
grep -E '^(Sketch uses|Global variables use)' "$log" | sed "s|^|$example ($fqbn): |"
