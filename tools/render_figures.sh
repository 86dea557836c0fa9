#!/usr/bin/env bash
# Runs every shipped case, plots it with `owc plot` and rasterizes each SVG to PNG, so that the
# figures can be looked at (docs/PLOTS.md, "Checking the figures by eye").
#
#   tools/render_figures.sh [OUT_DIR]        # default: output/figures-check
#
# Environment: OWC (the binary, default target/ci/owc). The PNGs have the SVGs' size (960 px
# wide). The rasterizer is the first of: rsvg-convert (Debian librsvg2-bin), cairosvg
# (pip install cairosvg; looked for on PATH and in .venv-render/), ImageMagick's convert with
# an SVG delegate. OWC_DOCS_FIGURES=1 also regenerates the shipped SVGs of docs/figures/.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/output/figures-check}"
owc="${OWC:-$root/target/ci/owc}"
[ -x "$owc" ] || { echo "error: no owc binary at $owc (cargo build --profile ci --workspace --exclude owc-benches --bins, or set OWC)" >&2; exit 2; }

rasterize() { # svg png
    if command -v rsvg-convert >/dev/null; then
        rsvg-convert "$1" -o "$2"
    elif command -v cairosvg >/dev/null; then
        cairosvg "$1" -o "$2"
    elif [ -x "$root/.venv-render/bin/cairosvg" ]; then
        "$root/.venv-render/bin/cairosvg" "$1" -o "$2"
    elif convert -list format 2>/dev/null | grep -qi '^ *SVG'; then
        convert "$1" "$2"
    else
        echo "error: no SVG rasterizer: apt-get install librsvg2-bin, or pip install cairosvg" >&2
        exit 2
    fi
}

mkdir -p "$out"
for case in "$root"/cases/*.toml; do
    name="$(basename "$case" .toml)"
    run="$out/$name"
    rm -rf "$run"
    "$owc" run "$case" --output "$run" --quiet > "$out/$name.log"
    "$owc" plot "$run" --output "$run/figures" >> "$out/$name.log"
    for svg in "$run"/figures/*.svg; do
        rasterize "$svg" "${svg%.svg}.png"
    done
    echo "$name: $(ls "$run"/figures/*.png | wc -l) figures in $run/figures"
done

# The shipped figures (docs/PLOTS.md): the default case, the orifice case, the annular buoy.
if [ "${OWC_DOCS_FIGURES:-0}" = 1 ]; then
    for pair in bbdb_basin:bbdb_basin bbdb_basin_orifice:bbdb_basin_orifice lab_buoy:.; do
        name="${pair%%:*}"; target="$root/docs/figures/${pair#*:}"
        find "$target" -maxdepth 1 -name '*.svg' -delete
        cp "$out/$name"/figures/*.svg "$target/"
        echo "docs/figures/${pair#*:}: $(ls "$target"/*.svg | wc -l) SVGs from cases/$name.toml"
    done
fi
