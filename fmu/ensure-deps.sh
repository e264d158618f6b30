# Sourced by fmu/build.sh and tests/run.sh: makes sure the system packages the build
# needs are there, installing them with apt-get when run as root.
#   libclang-dev        fmi-sys generates its FMI 2.0 bindings with bindgen, which loads
#                       libclang at build time (through clang-sys)
#   fonts-dejavu-core   optional: the bench's PNG plots label their axes with DejaVu Sans
#   python3-venv        only when python3 cannot make a venv (the test command's fmpy venv)

# What clang-sys loads: libclang.so, libclang-<version>.so or libclang.so.<version>, in
# LIBCLANG_PATH or the usual library folders. LLVM's libclang-cpp.so.<version> (present on
# fresh images) is a different library and does not count.
have_libclang() {
    local dirs=(/usr/lib/llvm-*/lib /usr/lib/x86_64-linux-gnu /usr/lib64 /usr/lib /usr/local/lib)
    [ -n "${LIBCLANG_PATH:-}" ] && dirs=("$LIBCLANG_PATH" "${dirs[@]}")
    local d f
    for d in "${dirs[@]}"; do
        for f in "$d"/libclang.so "$d"/libclang-*.so "$d"/libclang.so.*; do
            [ -e "$f" ] && return 0
        done
    done
    return 1
}
can_apt() { command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; }

if ! have_libclang; then
    if can_apt; then
        echo "installing libclang-dev (needed by fmi-sys/bindgen)..."
        apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libclang-dev >/dev/null
    fi
    if ! have_libclang; then
        echo "libclang (libclang.so) is missing and could not be installed: install libclang-dev" \
            "(Debian/Ubuntu, as root) or set LIBCLANG_PATH to the folder holding libclang.so" >&2
        exit 1
    fi
fi
if [ ! -f /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf ] && [ -z "${RAILFMU_FONT:-}" ] && can_apt; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq fonts-dejavu-core >/dev/null 2>&1 || true
fi
command -v cargo >/dev/null 2>&1 || { echo "cargo is missing: install Rust (https://rustup.rs)" >&2; exit 1; }
