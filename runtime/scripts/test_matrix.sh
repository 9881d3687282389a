#!/usr/bin/env bash
# Build and test the C runtime variant matrix {double, float} x {-O0, -O2} plus ASan+UBSan
# (double and float), each in its own build directory under ROOT, and run CTest in each.
#
#   runtime/scripts/test_matrix.sh [ROOT]      (default ROOT: runtime/build-matrix)
#
# Environment: PYTHON (interpreter with numpy for the python_smoke test; default: the project's
# .venv if present), CC (compiler), JOBS (parallel build jobs).
# Exits non-zero if any configure, build or test fails; prints each variant's CTest summary.
set -u

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
src="$(cd "${here}/.." && pwd)"
root="${1:-${src}/build-matrix}"
mkdir -p "${root}"
root="$(cd "${root}" && pwd)"
jobs="${JOBS:-$(getconf _NPROCESSORS_ONLN 2>/dev/null || echo 2)}"

python="${PYTHON:-}"
if [ -z "${python}" ] && [ -x "${src}/../.venv/bin/python" ]; then
    python="${src}/../.venv/bin/python"
fi
py_args=()
if [ -n "${python}" ]; then
    py_args=("-DPython3_EXECUTABLE=${python}")
fi
gen_args=()
if command -v ninja >/dev/null 2>&1; then
    gen_args=(-G Ninja)
fi

# name | FSMC_USE_FLOAT | CMAKE_C_FLAGS | FSMC_SANITIZE
variants=(
    "double-O0|OFF|-O0 -g|OFF"
    "double-O2|OFF|-O2|OFF"
    "float-O0|ON|-O0 -g|OFF"
    "float-O2|ON|-O2|OFF"
    "asan-ubsan-double|OFF|-O1 -g|ON"
    "asan-ubsan-float|ON|-O1 -g|ON"
)

failures=0
summary=()
for v in "${variants[@]}"; do
    IFS='|' read -r name use_float cflags sanitize <<<"${v}"
    dir="${root}/${name}"
    log="${dir}.log"
    echo "=== ${name}: FSMC_USE_FLOAT=${use_float} CFLAGS='${cflags}' SANITIZE=${sanitize}"
    status="ok"
    if ! cmake -S "${src}" -B "${dir}" "${gen_args[@]}" "${py_args[@]}" \
        -DCMAKE_BUILD_TYPE= -DCMAKE_C_FLAGS="${cflags}" \
        -DFSMC_USE_FLOAT="${use_float}" -DFSMC_SANITIZE="${sanitize}" \
        -DFSMC_BUILD_SHARED_SIM=ON -DFSMC_BUILD_TESTS=ON >"${log}" 2>&1; then
        status="configure failed (see ${log})"
    elif ! cmake --build "${dir}" -j "${jobs}" >>"${log}" 2>&1; then
        status="build failed (see ${log})"
    else
        out="$(cd "${dir}" && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
            ctest -V --output-on-failure 2>&1)"
        rc=$?
        echo "${out}" >>"${log}"
        # the per-program summary lines ("fis: 42 passed, 0 failed") and CTest's own summary
        echo "${out}" | grep -E '^([0-9]+: )?[a-z_]+: [0-9]+ passed, [0-9]+ failed' |
            sed -E 's/^([0-9]+: )?/    /' | awk '!seen[$0]++'
        echo "${out}" | grep -E 'tests passed|tests failed' | sed 's/^/    /'
        if [ ${rc} -ne 0 ]; then
            status="tests failed (see ${log})"
        fi
    fi
    if [ "${status}" != "ok" ]; then
        failures=$((failures + 1))
        echo "    ${status}"
    fi
    summary+=("${name}: ${status}")
done

echo "=== summary"
for line in "${summary[@]}"; do
    echo "    ${line}"
done
if [ ${failures} -ne 0 ]; then
    echo "${failures} variant(s) failed"
    exit 1
fi
echo "all variants passed"
