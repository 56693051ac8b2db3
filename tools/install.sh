#!/usr/bin/env bash
# Installs everything the build and the tests need on a fresh Debian machine (as root):
# the TeX engine and poppler from Debian's packages, the Python packages from PyPI.
set -euo pipefail
cd "$(dirname "$0")/.."
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends \
    latexmk texlive-latex-base texlive-latex-recommended texlive-fonts-recommended lmodern poppler-utils >/dev/null
python -m pip install -q -e '.[test]'
