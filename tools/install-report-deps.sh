#!/bin/sh
# Install what the report's tests need: Debian's Chromium and its ChromeDriver (the browser
# test) and ffmpeg (MP4 animations).
# As root, installs with apt-get; otherwise says what to install and exits 1.
set -eu
PACKAGES="chromium chromium-driver ffmpeg"
have_all() {
    command -v chromium >/dev/null 2>&1 && command -v chromedriver >/dev/null 2>&1 &&
        command -v ffmpeg >/dev/null 2>&1
}
if have_all; then
    exit 0
fi
if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "install-report-deps: installing $PACKAGES"
    apt-get update
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $PACKAGES
    have_all || { echo "install-report-deps: chromium, chromedriver or ffmpeg still missing" >&2; exit 1; }
    exit 0
fi
echo "install-report-deps: the report's tests need these Debian packages:" >&2
echo "    sudo apt-get install -y $PACKAGES" >&2
exit 1
