#!/usr/bin/env bash
# cmake --install of the build into a temporary prefix: the installed binary runs, and the shape
# library and documentation are where the README says.
set -euo pipefail
cmake=$1 build=$2
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
"$cmake" --install "$build" --prefix "$prefix" >/dev/null
version=$("$prefix/bin/cairn" --version)
[[ $version == "cairn "* ]] || { echo "installed cairn --version printed '$version'"; exit 1; }
for f in share/cairn/shapes/default.shape share/doc/cairn/README.md share/doc/cairn/SPEC.md; do
  [ -f "$prefix/$f" ] || { echo "missing $prefix/$f"; exit 1; }
done
# The installed binary works on the installed shapes, outside the build tree.
(cd "$prefix" && bin/cairn validate share/cairn/shapes/default.shape >/dev/null)
echo "installed into $prefix: $version"
