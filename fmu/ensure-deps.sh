# Sourced by fmu/build.sh and tests/run.sh: makes sure the one system library the
# build needs is there. fmi-sys generates its FMI 2.0 bindings with bindgen, which
# needs libclang; on Debian/Ubuntu it is the libclang-dev package.
have_libclang() {
    [ -n "${LIBCLANG_PATH:-}" ] && return 0
    ls /usr/lib/llvm-*/lib/libclang*.so* /usr/lib/x86_64-linux-gnu/libclang*.so* >/dev/null 2>&1
}
if ! have_libclang; then
    if command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; then
        echo "installing libclang-dev (needed by fmi-sys/bindgen)..."
        apt-get update -qq && apt-get install -y -qq libclang-dev >/dev/null
    else
        echo "libclang is missing: install libclang-dev (Debian/Ubuntu) or set LIBCLANG_PATH" >&2
        exit 1
    fi
fi
# The bench's PNG plots label their axes with DejaVu Sans (optional: no plots without it).
if [ ! -f /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf ] && [ -z "${RAILFMU_FONT:-}" ] \
    && command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; then
    apt-get install -y -qq fonts-dejavu-core >/dev/null 2>&1 || true
fi
command -v cargo >/dev/null 2>&1 || { echo "cargo is missing: install Rust (https://rustup.rs)" >&2; exit 1; }
