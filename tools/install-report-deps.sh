#!/bin/sh
# Install what the report's tests need: Debian's Chromium and its ChromeDriver (the browser
# test) and ffmpeg (MP4 animations).
# As root, installs with apt-get; otherwise says what to install and exits 1.
set -eu
. "$(dirname "$0")/apt-ensure.sh"
PACKAGES="chromium chromium-driver ffmpeg"
have_all() {
    command -v chromium >/dev/null 2>&1 && command -v chromedriver >/dev/null 2>&1 &&
        command -v ffmpeg >/dev/null 2>&1
}

apt_ensure "report" "$PACKAGES" have_all
