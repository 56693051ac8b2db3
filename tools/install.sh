#!/usr/bin/env bash
# Installs everything the build and the tests need on a fresh Debian machine (as root):
# the TeX engine, its fonts (lmodern) and poppler from Debian's packages, the Python
# packages from PyPI into the interpreter `python` (an active virtual environment if
# there is one).
#
# Without root, the Debian packages are skipped with one line saying what to install;
# the Python packages are still installed (use a virtual environment), and
# `python build.py` then writes the HTML and says in one line that the PDF needs TeX.
#
#   bash tools/install.sh            install
#   bash tools/install.sh --dry-run  print the commands instead (tests/test_install.py reads them)
set -euo pipefail
cd "$(dirname "$0")/.."

# The Debian packages the PDF needs; derivations/report/render.py TEX_PACKAGES names the
# same TeX ones for its install hint, and tests/test_install.py checks that they provide
# every LaTeX package the templates load.
TEX_PACKAGES=(latexmk texlive-latex-base texlive-latex-recommended texlive-fonts-recommended lmodern)
# poppler for pdfinfo/pdftoppm; Debian's Chromium and its WebDriver for the browser test
# (tests/test_browser.py loads report.html headless, offline).
OTHER_PACKAGES=(poppler-utils chromium chromium-driver)
# Debian's Python, where `python` (>= 3.11) is missing.
PYTHON_PACKAGES=(python3 python3-pip python3-venv python-is-python3)

dry_run=0
[[ "${1:-}" == "--dry-run" ]] && dry_run=1
run() {
    if (( dry_run )); then printf '%s\n' "$*"; else "$@"; fi
}
has_python() {
    command -v python >/dev/null 2>&1 && python -c 'import sys; sys.exit(sys.version_info < (3, 11))'
}

packages=("${TEX_PACKAGES[@]}" "${OTHER_PACKAGES[@]}")
has_python || packages+=("${PYTHON_PACKAGES[@]}")

if [[ $(id -u) -eq 0 ]] || (( dry_run )); then
    export DEBIAN_FRONTEND=noninteractive
    run apt-get update -qq
    run apt-get install -y -qq --no-install-recommends "${packages[@]}"
else
    echo "tools/install.sh: not root, Debian packages skipped (as root: apt-get install ${packages[*]}); without them report.pdf is not built" >&2
fi

if ! has_python && (( ! dry_run )); then
    echo "tools/install.sh: needs python >= 3.11 as \`python\` (as root: apt-get install ${PYTHON_PACKAGES[*]})" >&2
    exit 2
fi

# Debian marks its own Python "externally managed" (PEP 668): pip refuses to install into
# it unless told to.  Outside a virtual environment on Debian's Python, this machine is
# given to the toolkit, so say so explicitly; inside one, pip installs into it as usual.
pip_args=(-q)
if [[ -z "${VIRTUAL_ENV:-}" ]] && has_python && python - <<'EOF'
import os, sys, sysconfig
sys.exit(not os.path.exists(os.path.join(sysconfig.get_path("stdlib"), "EXTERNALLY-MANAGED"))
         or sys.prefix != sys.base_prefix)
EOF
then
    pip_args+=(--break-system-packages)
fi
run python -m pip install "${pip_args[@]}" -e '.[test,jsbsim]'
