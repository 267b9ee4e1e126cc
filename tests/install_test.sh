#!/usr/bin/env bash
# cmake --install of the build into a temporary prefix: the installed binary runs, the shape
# library and documentation are where the README says, and the installed Python package imports
# with nothing from the build tree on the path.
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

# Neither binary's run path has an empty entry: the loader reads one as the current directory,
# so a library planted where cairn is started from would be loaded (readelf: Debian binutils,
# which the compiler brings).
for bin in "$build/cairn" "$prefix/bin/cairn"; do
  paths=$(readelf -d "$bin" | sed -n 's/.*(\(RUNPATH\|RPATH\)).*\[\(.*\)\]$/\2/p')
  case ":$paths:" in
    ::) ;;  # no run path at all
    *::*) echo "$bin: run path '$paths' has an empty entry"; exit 1 ;;
  esac
done

# The Python package, when the build has it (python/CMakeLists.txt): from the prefix alone, run
# from the prefix so that no source or build folder is found by accident.
cache() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt"; }
site=$(cache CAIRN_PYTHON_INSTALL_DIR)
python=$(cache Python3_EXECUTABLE)
if ls "$build"/python/cairn/_cairn*.so >/dev/null 2>&1; then
  [ -n "$site" ] && [ -d "$prefix/$site/cairn" ] || { echo "no Python package under $prefix/$site"; exit 1; }
  out=$(cd "$prefix" && env -u PYTHONHOME PYTHONPATH="$prefix/$site" PYTHONNOUSERSITE=1 "$python" -c "
import cairn, sys
assert cairn.__file__.startswith('$prefix/'), cairn.__file__
assert not any('$build' in p for p in sys.path if p)
s = cairn.Shape.from_file('share/cairn/shapes/default.shape')
print(cairn.__version__, cairn.verify(s, rules='row').verdict)")
  [ "$out" = "${version#cairn } correct" ] || { echo "installed module printed '$out'"; exit 1; }
  echo "installed Python package in $prefix/$site: cairn $out"
fi
echo "installed into $prefix: $version"
