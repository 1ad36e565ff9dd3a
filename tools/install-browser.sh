#!/bin/sh
# Install what the report's browser test needs: Debian's Chromium and its ChromeDriver.
# As root, installs with apt-get; otherwise says what to install and exits 1.
set -eu
PACKAGES="chromium chromium-driver"
have_all() {
    command -v chromium >/dev/null 2>&1 && command -v chromedriver >/dev/null 2>&1
}
if have_all; then
    exit 0
fi
if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "install-browser: installing $PACKAGES"
    apt-get update
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $PACKAGES
    have_all || { echo "install-browser: chromium or chromedriver still missing" >&2; exit 1; }
    exit 0
fi
echo "install-browser: the report's browser test needs these Debian packages:" >&2
echo "    sudo apt-get install -y $PACKAGES" >&2
exit 1
