#!/bin/sh
# Install what `pip install .` needs to compile the firmware extension (diffdrive.embedded._ddc):
# a C compiler and the headers of the Python it is built for.
#   sh tools/install-build-deps.sh [PYTHON]
# As root, installs with apt-get; otherwise says what to install and exits 1.
set -eu
. "$(dirname "$0")/apt-ensure.sh"

PYTHON=${1:-python3}

have_all() {
    command -v "${CC:-gcc}" >/dev/null 2>&1 || command -v cc >/dev/null 2>&1 || return 1
    "$PYTHON" -c 'import os, sysconfig, sys
sys.exit(not os.path.isfile(os.path.join(sysconfig.get_paths()["include"], "Python.h")))'
}

apt_ensure "firmware extension" "gcc python3-dev" have_all
