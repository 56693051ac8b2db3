#!/usr/bin/env bash
# `python build.py check` on more than one numeric machine (issue 19 item 5): the same derivations
# under other OpenBLAS kernels, with numpy's wider SIMD paths disabled, and with the lowest
# supported library versions (tools/lowest.txt) in a fresh virtual environment.  Each run must pass
# with every cross-check's ratio at most 0.01 (build.py check exits 1 otherwise).  The runs are
# cold (--no-cache: a cached result would test nothing) and go two at a time, one per core.
#
#   bash tools/check_machines.sh             every machine below
#   bash tools/check_machines.sh --list      the machines' names and settings, one per line
set -euo pipefail
cd "$(dirname "$0")/.."

# the SIMD groups numpy dispatches to on this processor beyond its baseline (names differ
# between numpy versions: AVX2 FMA3 AVX512F ... before 2.4, X86_V3 X86_V4 ... since)
simd=$(python - <<'PY'
try:
    from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__
except ImportError:
    from numpy.core._multiarray_umath import __cpu_dispatch__, __cpu_features__
print(" ".join(f for f in __cpu_dispatch__ if __cpu_features__.get(f)))
PY
)
machines=(
    "openblas-prescott|OPENBLAS_CORETYPE=Prescott"
    "openblas-haswell|OPENBLAS_CORETYPE=Haswell"
    "numpy-baseline-simd|NPY_DISABLE_CPU_FEATURES=$simd"
    "lowest-versions|LOWEST=1"
)
if [[ "${1:-}" == "--list" ]]; then
    printf '%s\n' "${machines[@]}"
    exit 0
fi

logs=$(mktemp -d "${TMPDIR:-/tmp}/check-machines.XXXXXX")
lowest_python() {
    local venv="$logs/lowest-venv"
    python -m venv "$venv"
    "$venv/bin/python" -m pip install -q -c tools/lowest.txt -e . >"$logs/lowest-install.log" 2>&1
    echo "$venv/bin/python"
}

run_one() {  # name, setting
    local name=$1 setting=$2 interpreter=python
    if [[ $setting == LOWEST=1 ]]; then
        interpreter=$(lowest_python) || { echo "$name: installing tools/lowest.txt failed ($logs/lowest-install.log)"; return 1; }
        setting=
    fi
    local command=("$interpreter" build.py check --no-cache --quiet)
    [[ -n $setting ]] && command=(env "$setting" "${command[@]}")
    if "${command[@]}" >"$logs/$name.log" 2>&1; then
        echo "$name: $(grep '^worst cross-check ratio' "$logs/$name.log" | cut -d';' -f1)"
    else
        echo "$name: FAILED ($logs/$name.log):"; tail -n 5 "$logs/$name.log" | sed 's/^/    /'
        return 1
    fi
}

status=0
pids=()
for k in "${!machines[@]}"; do
    IFS='|' read -r name setting <<<"${machines[$k]}"
    run_one "$name" "$setting" >"$logs/$name.summary" 2>&1 &
    pids+=($!)
    if (( ${#pids[@]} == 2 )); then
        for pid in "${pids[@]}"; do wait "$pid" || status=1; done
        pids=()
    fi
done
for pid in "${pids[@]}"; do wait "$pid" || status=1; done
for k in "${!machines[@]}"; do
    IFS='|' read -r name _ <<<"${machines[$k]}"
    cat "$logs/$name.summary"
done
exit $status
