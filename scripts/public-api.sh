#!/usr/bin/env bash
# The library's public API, counted by kind (the figures issue 21 asks for before and after).
# Needs cargo-public-api (`cargo install cargo-public-api`) and a nightly toolchain installed
# (it reads rustdoc's JSON). Usage: scripts/public-api.sh [--list]  (--list prints every item)
set -euo pipefail
cd "$(dirname "$0")/.."
command -v cargo-public-api >/dev/null || {
    echo "cargo-public-api is not installed: cargo install cargo-public-api" >&2
    exit 1
}
items=$(cargo public-api -sss --no-default-features 2>/dev/null)
if [[ "${1:-}" == --list ]]; then
    echo "$items"
    exit 0
fi
echo "$items" | awk '
    /^#\[non_exhaustive\] / { k["of them #[non_exhaustive]"]++; sub(/^#\[non_exhaustive\] /, "") }
    /^pub mod /                  { k["modules"]++; next }
    /^pub struct /               { k["structs"]++; next }
    /^pub enum /                 { k["enums"]++; next }
    /^pub trait /                { k["traits"]++; next }
    /^pub type /                 { k["type aliases"]++; next }
    /^pub const /                { k["constants"]++; next }
    /^pub (const |unsafe )?fn [^(]*::[A-Z][A-Za-z0-9_]*::[a-z_0-9]+[<(]/ { k["methods"]++; next }
    /^pub (const |unsafe )?fn /  { k["functions"]++; next }
    /^pub [^ ]*::[a-z_][a-z0-9_]*: / { k["fields"]++; next }
    /^pub [^ ]*::[A-Z][A-Za-z0-9]*(\(|$| \{)/ { k["variants"]++; next }
    /^impl/                      { k["trait impls and impl blocks"]++; next }
    { k["other lines"]++ }
    END { for (x in k) printf "%6d %s\n", k[x], x }' | sort -rn
echo "$items" | grep -Ecv '^(impl|#\[)' | awk '{printf "%6d public paths in all (cargo-public-api lists a re-exported item once more under its re-export)\n", $1}'
