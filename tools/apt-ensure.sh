#!/bin/sh
# Make sure some Debian packages are installed.
#
#   . tools/apt-ensure.sh        then   apt_ensure "WHAT" "PACKAGE ..." have_all
#
# have_all is a shell function of the caller that succeeds when everything is in place. As
# root, missing packages are installed with apt-get; otherwise the exact apt-get line is
# printed and the call fails (exit 1): nothing is skipped silently.

apt_ensure() {
    what=$1
    packages=$2
    check=$3
    if "$check"; then
        return 0
    fi
    if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null 2>&1; then
        echo "$what: installing $packages"
        apt-get update
        # shellcheck disable=SC2086  # the package list is meant to split
        DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $packages
        "$check" || { echo "$what: still missing after apt-get install $packages" >&2; exit 1; }
        return 0
    fi
    echo "$what: these Debian packages are needed:" >&2
    echo "    sudo apt-get install -y $packages" >&2
    exit 1
}
